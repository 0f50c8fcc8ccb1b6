// A light path as the optics core sees it: an ordered list of events (propagate, refract, reflect,
// record) produced by compiler/paths from a LensSystem, consumed by the templated transfer code.
#pragma once
#include "compiler/optics/thin_film.h"

#include <array>
#include <string>
#include <vector>

namespace polyc {
struct Dispersion; // frontend/dispersion.h: n(λ) for any scalar type
}

namespace polyc::optics {

enum class EventKind {
  Propagate, // free flight between two planes in one homogeneous medium
  Refract,   // interface: vertex plane -> same plane (virtual intersection, paper Fig. 2)
  Reflect,   // interface, reflection: flips the sign of dz
  Record,    // remember the ray at this plane (stop passes, sensor) as an output
};

enum class Shape {
  Spherical,
  Flat,
  CylinderX, // cylinder axis along x: straight in x, curved in y (paper Table 1 "oriented in x")
  CylinderY, // cylinder axis along y: curved in x
  Asphere,   // even asphere: conic + A4..A10, rotationally symmetric
};

struct AsphereCoefficients {
  double conic = 0.0;
  std::array<double, 4> a{}; // A4, A6, A8, A10 (sag += A4 r^4 + ... )
};

// Semantics (docs/optics.md): mm, +z towards the sensor, reduced rays (x, y, dx, dy) at planes.
// The optics core reads only the fields of the event's kind; Event stays plain data.
struct Event {
  EventKind kind = EventKind::Propagate;
  // 0-based index of the surface in the lens file (front to back, the stop included), -1 if none.
  // User-facing text (trace status "vignetted:K", messages) prints it 1-based.
  int surface = -1;

  // Propagate: signed axial distance z_to - z_from in mm (negative while travelling towards -z).
  // With a zoom variable t in [0, 1] it is distance + distance_t1 t + distance_t2 t^2.
  double distance = 0.0;
  double distance_t1 = 0.0, distance_t2 = 0.0;

  // Refract / Reflect: the surface, its clear semi-aperture, and the media on either side in the
  // order the light meets them (for Reflect, `after` is the same medium as `before`).
  Shape shape = Shape::Flat;
  double radius = 0.0; // signed, mm; > 0: centre of curvature on the +z side; 0 for Flat
  AsphereCoefficients asphere;
  // mm; 0 = unlimited. The exact tracer reports "vignetted" when the true hit point of a
  // Refract/Reflect, or the recorded ray of a Record (a stop pass: its hit), lies outside it
  // (optics::outside_semi_aperture).
  double semi_aperture = 0.0;
  const Dispersion* before = nullptr;
  const Dispersion* after = nullptr;
  // Single-layer quarter-wave coating on this surface (for the transmittance), if any.
  bool coated = false;
  double coating_index = 1.38, coating_design_nm = 550.0;
  std::vector<ThinFilm> coating_layers; // a multi-layer stack instead (air side first), if not empty

  // Record: what is recorded here — stop_label(K) for the K-th stop pass, kSensorLabel at the end
  // of a path (see is_stop_pass below). at_hit: the record follows the interface event of its
  // surface (a stop that is a surface, curved or between two media) and holds the ray at that
  // event's true hit point — (x, y) on the surface, the direction after it — rather than at the
  // vertex plane, so that a stop pass is where the light meets the stop.
  std::string label;
  bool at_hit = false;
};

// Record labels. The K-th pass through the aperture stop (K = 1..) is labelled "stopK", the end of
// every path "sensor". A stop pass is recorded as an output (the paths stage's stopK_x/_y); its
// plane counts as a surface of the lens for first-order data, its semi_aperture is the stop radius.
inline const std::string kSensorLabel = "sensor";
inline const std::string kStopLabelPrefix = "stop";
inline std::string stop_label(int pass) { return kStopLabelPrefix + std::to_string(pass); }
inline bool is_stop_pass(const Event& e) {
  return e.kind == EventKind::Record && e.label.compare(0, kStopLabelPrefix.size(), kStopLabelPrefix) == 0;
}

struct Path {
  std::string name; // "image", "ghost_3_7"
  std::vector<Event> events;
  int first_reflection = -1, second_reflection = -1; // surface indices for ghosts, -1 otherwise
};

} // namespace polyc::optics
