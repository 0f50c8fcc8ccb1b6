// Paraxial (first-order) optics of a LensSystem by a y–nu trace — the one paraxial engine of
// polyc: focal lengths, back focus, entrance pupil, f-number at import time (the .fx `BFL`
// thickness, the lens table in docs/lenses.md), the entrance plane of the paths stage, and the
// ray transfer (ABCD) matrices with principal planes and pupils that `polyc info` prints. Tests
// check it against the degree-1 Taylor expansion of the image path (tests/optics/). Cylinders
// act only in their curved meridian.
#pragma once

#include "frontend/lens_system.h"

#include <string>

namespace polyc::frontend {

// The meridian a paraxial ray travels in: x sees CylinderY surfaces, y sees CylinderX ones.
enum class Meridian { X, Y };

struct ParaxialRay {
  double y = 0, nu = 0;
}; // height (mm) and reduced angle n·u

struct ParaxialData {
  double efl = 0;                   // effective focal length (mm); ±inf when afocal
  double bfl = 0;                   // back focal distance: last vertex → paraxial focus (mm)
  double entrance_pupil_radius = 0; // of the axial beam limited by the stop (mm)
  double f_number = 0;              // efl / (2 · entrance_pupil_radius)
  bool afocal = false;
};

// Trace a ray from the object medium in front of surface `first` through surfaces
// [first, last) at zoom position `zoom` and wavelength lambda_nm (default d line); the ray
// returned is just after surface last-1 (before its thickness).
ParaxialRay trace_paraxial(const LensSystem& lens, ParaxialRay ray, int first, int last, int zoom = 0,
                           Meridian m = Meridian::Y, double lambda_nm = kLambdaD_nm);

// Focal data for an object at infinity. The last thickness (to the sensor) is not used.
ParaxialData paraxial_data(const LensSystem& lens, int zoom = 0, Meridian m = Meridian::Y,
                           double lambda_nm = kLambdaD_nm);

// First-order data of the whole lens from its ray transfer matrices, per meridian (they differ
// for anamorphic lenses). "First/last vertex" are the first/last surface of the lens file (the
// stop included); the last thickness is the sensor distance.

// x' = a x + b dx, dx' = c x + d dx, with dx the direction component (not n·dx): det = n_in / n_out.
struct Abcd {
  double a = 1, b = 0, c = 0, d = 1;
};

struct MeridianData {
  Abcd matrix;                   // first vertex plane → last vertex plane
  bool afocal = false;           // c = 0: no focal points (the focal quantities below are ±inf)
  double efl = 0;                // effective (equivalent) focal length 1/P, P = −n_out c the power (mm)
  double rear_focal_length = 0;  // f' = n_out / P: H' → F' (equals efl in air)
  double front_focal_length = 0; // f = −n_in / P: H → F (−efl in air)
  double bfd = 0;                // back focal distance: last vertex → rear focal point (signed mm, + towards +z)
  double ffd = 0;                // front focal point relative to the first vertex (signed mm; < 0 in front)
  double front_principal = 0;    // front principal plane H, relative to the first vertex
  double rear_principal = 0;     // rear principal plane H', relative to the last vertex
  // Pupils: images of the stop (only when the lens has one).
  double entrance_pupil = 0, entrance_pupil_radius = 0; // position relative to the first vertex
  double exit_pupil = 0, exit_pupil_radius = 0;         // position relative to the last vertex
  double f_number = 0; // |efl| / (2 entrance_pupil_radius), object at infinity (= 1 / (2 n' u'))
};

struct FirstOrderData {
  MeridianData x, y;
  bool anamorphic = false; // the meridians differ
  double lambda_nm = kLambdaD_nm;
  double n_object = 1, n_image = 1;
  bool has_stop = false;      // the lens has an aperture stop
  double stop_radius = 0;     // its semi-aperture
  double sensor_distance = 0; // last vertex → sensor (the last thickness)
  double total_track = 0;     // first vertex → last vertex
};

// The transfer matrix of surfaces [first, last) in meridian m: from the plane of surface `first`
// (in the medium before it) to the plane of surface last-1 (just after it), or, with
// `to_next_vertex`, on through its thickness to the plane of surface `last` (in front of it).
Abcd transfer_matrix(const LensSystem& lens, int first, int last, int zoom, Meridian m, double lambda_nm,
                     bool to_next_vertex = false);

// The focal data, principal planes and pupils from the matrices: `lens` first → last vertex,
// `front` first vertex → stop plane and `rear` stop plane → last vertex (both null: no stop).
MeridianData meridian_data(const Abcd& lens, const Abcd* front, const Abcd* rear, double stop_radius, double n_in,
                           double n_out);

FirstOrderData first_order_data(const LensSystem& lens, int zoom = 0, double lambda_nm = kLambdaD_nm);

// A multi-line human-readable summary (what `polyc info` prints).
std::string format_first_order(const FirstOrderData& data);

// Number of two-bounce ghost paths: unordered pairs of reflecting surfaces, C(n, 2); a surface
// with the same medium on both sides (a pure aperture stop, a dummy surface) does not reflect.
int two_bounce_ghost_count(const LensSystem& lens);

} // namespace polyc::frontend
