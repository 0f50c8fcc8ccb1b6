// Sensor focus: place the sensor at the paraxial image of an object at a given distance, and
// the reverse, the object distance a lens as given is focused at. The y–nu engine of
// frontend/paraxial.h (the y meridian, as the .fx `BFL`); every zoom position on its own.
#pragma once

#include "frontend/lens_system.h"

#include <string>
#include <vector>

namespace polyc::frontend {

struct FocusResult {
  bool ok = false;
  std::string problem;                 // why there is no sensor position (ok == false)
  std::vector<double> sensor_distance; // last vertex → sensor, per zoom position (mm)
};

// The sensor distance (the last thickness) that images an axial object `object_distance_mm`
// in front of the first vertex (+infinity: at infinity) onto the sensor, per zoom position.
// Fails (lens unchanged) where the image is virtual (in front of the last vertex) or at
// infinity (the object in the front focal plane), or the lens is afocal.
FocusResult sensor_for_object(const LensSystem& lens, double object_distance_mm);

// The same, written into the lens (the last surface's thickness; one value when every zoom
// position gets the same).
FocusResult focus_sensor(LensSystem& lens, double object_distance_mm);

// The axial object distance (in front of the first vertex, mm) that the lens as given images
// onto its sensor at `zoom`: +infinity when focused at infinity, negative for an object behind
// the first vertex (a virtual object: converging light); NaN for a lens without surfaces.
double in_focus_distance(const LensSystem& lens, int zoom = 0);

// A focus distance as the user writes it: "infinity" (or "inf"), or a positive length with an
// optional unit mm, cm, m or in ("2m", "1500", "1500 mm"; a bare number is mm). Throws
// std::invalid_argument saying what is accepted.
double parse_focus_distance(const std::string& text);

// "infinity", "1500 mm": distances in messages.
std::string format_distance(double mm);

} // namespace polyc::frontend
