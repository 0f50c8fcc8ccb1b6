// The polynomial camera (paper sec. 5): for a point on the sensor and a point on the aperture
// stop, the ray that leaves the front element towards the scene and its weight, as one
// polynomial in (x_sensor, y_sensor, u, v[, lambda]) built without iteration — the sensor-side
// expansion of the camera path, its map to the stop inverted as a truncated power series and
// composed — and the exact inverse (Newton on the exact tracer) for the same samples.
#pragma once
#include "compiler/optics/ray.h"
#include "compiler/optics/status.h"
#include "compiler/paths/light_paths.h"
#include "compiler/poly/poly_system.h"
#include "compiler/poly/tps_system.h"
#include "frontend/lens_system.h"

#include <cmath>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace polyc::camera {

// Where the camera ray's origin is given. Vertex: at the first vertex plane (x, y; z = 0), the
// direction as unit-vector components (dx, dy). Surface: at its hit on the first surface (x, y
// and the output z, the hit's sag), the direction as stereographic coordinates
// (sx, sy) = (dx, dy) / (1 − dz): finite for every front ray of a fisheye, where the vertex-plane
// height diverges as the ray nears 90° and unit components can overshoot |d| = 1.
// Auto (build_camera): Surface with the image circle when the lens's image circle is smaller than
// the frame (a fisheye), else Vertex over the whole frame.
enum class FrontReference { Vertex, Surface, Auto };
// The domain: the whole sensor rectangle, or the sensor points inside the lens's image circle
// (image_circle()) with an output `circle` > 1 where the camera has no ray; Auto as above.
enum class CameraDomain { Frame, ImageCircle, Auto };

struct CameraOptions {
  int degree = 7;                                // 1..14 (the weight is one degree lower)
  double lambda_nm = 587.56;                     // fixed wavelength (band: its centre is used)
  double lambda_min_nm = 0.0, lambda_max_nm = 0; // max > min: lambda is an input over the band
  int zoom = 0;                                  // zoom position (index)
  bool apertures = true;                         // aperture outputs: vignetting by every clear semi-aperture
  int aperture_degree = 0; // their degree (0: the camera's): a vignetting test needs fewer terms than the ray
  // Focus: the sensor moved by focus_mm along the axis from the lens's sensor plane (> 0: away
  // from the lens); focus_range_mm > 0 makes it an input over focus_mm ± focus_range_mm.
  double focus_mm = 0.0, focus_range_mm = 0.0;
  FrontReference front = FrontReference::Vertex;
  CameraDomain domain = CameraDomain::Frame;
  bool vary_lambda() const { return lambda_max_nm > lambda_min_nm; }
  bool vary_focus() const { return focus_range_mm > 0.0; }
};

// The camera path and how its inputs are normalized: x_sensor = sensor_half_x · x̃ (half the
// sensor width), the aperture point u = stop_x / stop_radius, the sensor-side direction
// dx = direction_scale · d̃ in the expansion (the image-side cone of the axial point).
struct CameraGeometry {
  // The camera's own copy of the lens: `path`'s events point into its surfaces' dispersions, so
  // a geometry (and every copy of it) stays valid when the caller's lens is gone.
  std::shared_ptr<const LensSystem> lens;
  paths::LightPath path; // sensor → first vertex (paths::camera_path), over *lens
  int stop_surface = -1; // 0-based
  double stop_radius = 0.0;
  std::size_t stop_event = 0; // index of the stop's Record event in path.path.events
  double sensor_half_x = 18.0, sensor_half_y = 12.0;
  double direction_scale = 0.1;
  double lambda_nm = 587.56, lambda_half_band = 0.0;
  double focus_mm = 0.0, focus_half_range = 0.0; // the sensor shift, and its range when an input
  int lambda_input = -1, focus_input = -1;       // their positions among the inputs (-1: fixed)
  int zoom = 0;
  std::vector<int> aperture_surfaces; // 0-based surfaces with an aperture output, in path order
  FrontReference front = FrontReference::Vertex;
  // The image circle (CameraDomain::ImageCircle): the `circle` output is
  // (x_s² + y_s²) / R² − circle_slope (x_s u + y_s v) / R², > 1 outside the rays' domain; 0: none.
  double circle_radius = 0.0, circle_slope = 0.0;
  // Output positions beyond the apertures: z (FrontReference::Surface), circle (-1: absent).
  int z_output = -1, circle_output = -1;
  bool surface_front() const { return front == FrontReference::Surface; }
  double half_diagonal() const { return std::hypot(sensor_half_x, sensor_half_y); }
};

// Throws std::invalid_argument for a lens the camera cannot model (no stop, no stop radius, a
// degree out of range, a sensor-side cone that does not reach the stop).
// (Auto is resolved by build_camera; here it counts as Vertex.)
CameraGeometry camera_geometry(const LensSystem& lens, const CameraOptions& options);

// "vertex", "surface", "auto" / "frame", "circle", "auto"; std::invalid_argument otherwise.
FrontReference parse_front(const std::string& text);
CameraDomain parse_domain(const std::string& text);
const char* to_string(FrontReference front);

// Output indices of CameraPolynomial::system (the ABI's camera path; docs/abi.md); z and circle
// follow the aperture outputs (CameraGeometry::z_output, circle_output).
enum CameraOutput : std::size_t { kOutX = 0, kOutY, kOutDx, kOutDy, kOutT, kOutWeight, kOutFirstAperture };

struct CameraPolynomial {
  CameraGeometry geometry;
  // "camera": inputs x_sensor, y_sensor (mm), u, v [, lambda (nm)][, focus (mm)]; outputs x, y, dx, dy (the
  // ray at the first vertex plane travelling towards the scene, dz < 0; with FrontReference::Surface
  // x, y, sx, sy: at its hit on the first surface, stereographic direction), T, weight, then
  // apertureK = (x² + y²)/r² at the hit of surface K (1-based) for each aperture surface, then z
  // (Surface: the hit's sag) and circle (image_circle: > 1, no ray).
  poly::PolySystem system;
  // The inverse map alone, outputs dx_sensor, dy_sensor: the sensor-side direction of the
  // camera ray (the exact inverse's start).
  poly::PolySystem sensor_direction;
  // In the normalized variables (x̃, ỹ, d̃x, d̃y[, λ̃]) → (x̃, ỹ, u, v[, λ̃]) and its inverse, at
  // degree + 1 (the weight needs one more): for tests of the inversion.
  poly::TpsSystem forward, inverse;
};

CameraPolynomial build_camera(const LensSystem& lens, const CameraOptions& options);

// One camera sample: a point on the sensor (mm), a point on the stop as a fraction of its
// radius, the wavelength (nm; used when the camera varies it or for the exact inverse).
struct CameraSample {
  double x_sensor = 0, y_sensor = 0, u = 0, v = 0, lambda_nm = 587.56;
  double focus_mm = 0; // sensor shift (used when the camera varies it)
};

// The image path (front to sensor, polyc trace's) to the sensor shifted by focus_mm: what the
// camera's rays are checked against.
paths::LightPath image_path_to_sensor(const LensSystem& lens, int zoom, double focus_mm);

// The `circle` output's value for a sample (CameraGeometry::circle_radius; 0 without a circle):
// > 1 outside the domain of sensor points with rays.
inline double circle_value(const CameraGeometry& g, double x, double y, double u, double v) {
  if (!(g.circle_radius > 0.0)) return 0.0;
  return (x * x + y * y - g.circle_slope * (x * u + y * v)) / (g.circle_radius * g.circle_radius);
}
// A sample uniform over the camera's domain: the sensor rectangle (inside the image circle when
// the camera has one) × the aperture disk, λ and focus uniform over their ranges.
template <class Rng> CameraSample draw_sample(const CameraGeometry& g, Rng& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (;;) {
    const double u = unit(rng), v = unit(rng);
    if (u * u + v * v > 1.0) continue;
    const double l = g.lambda_input >= 0 ? g.lambda_nm + g.lambda_half_band * unit(rng) : g.lambda_nm;
    const double f = g.focus_input >= 0 ? g.focus_mm + g.focus_half_range * unit(rng) : g.focus_mm;
    const double x = g.sensor_half_x * unit(rng), y = g.sensor_half_y * unit(rng);
    if (circle_value(g, x, y, u, v) > 1.0) continue;
    return {x, y, u, v, l, f};
  }
}

// The sample as the system's physical inputs (x_sensor, y_sensor, u, v[, lambda][, focus]).
void physical_inputs(const CameraGeometry& g, const CameraSample& s, double* inputs);
// What the exact optics take for the focus: the shift beyond the geometry's fixed one (the camera
// path's first flight carries it as its "zoom" coefficient, distance_t1 = −1).
inline double focus_offset(const CameraGeometry& g, const CameraSample& s) {
  return g.focus_input >= 0 ? s.focus_mm - g.focus_mm : 0.0;
}

enum class CameraStatus {
  Ok,
  Vignetted,       // a solution exists but a clear semi-aperture blocks it (surface)
  OutsideAperture, // u² + v² > 1
  NoSolution,      // (exact) no ray from this sensor point reaches that stop point (reason in `blocked`)
  BadInput,        // non-finite sample
  OutsideCircle,   // (polynomial with an image circle) the `circle` output > 1: no ray here
};

struct CameraRay {
  // The camera ray travelling towards the scene (direction −1, unit dx, dy), from the point
  // (ray.x, ray.y, z) relative to the first vertex: z = 0 at the vertex plane (FrontReference::
  // Vertex), the hit on the first surface with FrontReference::Surface.
  optics::Ray<double> ray;
  double z = 0.0;
  double transmittance = 0.0;
  // Sensor irradiance per scene radiance when (sensor point, aperture point) are sampled
  // uniformly: the mean of `weight` over the unit aperture disk is E/L (docs/camera.md).
  double weight = 0.0;
  CameraStatus status = CameraStatus::Ok;
  optics::TraceStatus blocked;             // the surface that vignettes, or what stops the exact ray
  double sensor_direction[2] = {NAN, NAN}; // (exact inverse) the solved sensor-side direction
  int iterations = 0;                      // Newton iterations (exact inverse)
  double residual_mm = 0.0;                // |stop position − target| at the end (exact inverse)
  // The ray at the first vertex plane, towards the scene (z = 0; moved along its line from z).
  optics::Ray<double> at_vertex_plane() const;
  // The ray at the first vertex plane written as the light travels into the lens (what `polyc
  // trace` takes).
  optics::Ray<double> incoming() const {
    const optics::Ray<double> r = at_vertex_plane();
    return {r.x, r.y, -r.dx, -r.dy, +1};
  }
};

// Stereographic direction coordinates of a direction towards the scene (dz < 0) and back.
inline void to_stereographic(double dx, double dy, double dz, double& sx, double& sy) {
  sx = dx / (1.0 - dz), sy = dy / (1.0 - dz);
}
inline void from_stereographic(double sx, double sy, double& dx, double& dy, double& dz) {
  const double s2 = sx * sx + sy * sy;
  dx = 2.0 * sx / (1.0 + s2), dy = 2.0 * sy / (1.0 + s2), dz = (s2 - 1.0) / (1.0 + s2);
}

// The image circle: the largest sensor radius (mm, along the frame's diagonal) at which the chief
// ray (u = v = 0) has an exact solution (ok or vignetted: a ray that reaches the front), found by
// continuation of the exact inverse and bisection; the half diagonal when the chief ray reaches the
// sensor's corner. `slope`: how the edge of the unvignetted rays moves with the radial aperture
// coordinate (its radius at u = ±0.8 on the ray's side, over R).
struct ImageCircle {
  double radius_mm = 0.0, slope = 0.0;
  bool inside_frame = false; // smaller than the half diagonal: the frame's corners have no ray
};
ImageCircle image_circle(const CameraGeometry& g);

// "ok", "vignetted:K", "outside-aperture", "no-solution" or "no-solution:tir:K" …, "bad-input".
std::string to_string(const CameraRay& r);

// The polynomial, interpreted in double (poly::evaluate), with the statuses from u, v and the
// aperture outputs.
void evaluate_polynomial(const CameraPolynomial& camera, std::span<const CameraSample> samples,
                         std::span<CameraRay> rays);
// Turn one row of the system's outputs into a CameraRay (shared by every evaluator).
CameraRay ray_from_outputs(const CameraPolynomial& camera, const CameraSample& sample, const double* outputs);

// One polynomial camera ray against its sample: the ray traced forward exactly through `image`
// (image_path_to_sensor), the distance from the sample's sensor point where it lands (mm; 1e3 when
// it misses a surface) and from its stop point (a fraction of the stop radius; 1 when it misses).
struct LandingError {
  double sensor_mm, stop_fraction;
};
LandingError landing_error(const paths::LightPath& image, const CameraGeometry& geometry, const CameraSample& sample,
                           const CameraRay& ray);

// Fill camera.system.accuracy: over `samples` uniform (sensor × aperture disk) samples whose exact
// inverse is ok, the distance from the sensor point at which the polynomial's ray, traced
// forward exactly through the image path, lands (mm); max and rms. Returns the worst stop error
// as a fraction of the stop radius.
double measure_accuracy(CameraPolynomial& camera, const LensSystem& lens, int samples, unsigned seed = 1);

// The polynomial's "ray here / no ray here" answer (status ok, or vignetted / outside the image
// circle) against the exact inverse's, over `count` samples uniform over the whole sensor
// rectangle × aperture disk (seed as measure_accuracy's).
struct RayClassification {
  std::size_t samples = 0, exact_rays = 0;
  std::size_t false_rays = 0;  // the polynomial gives a ray where the exact inverse has none
  std::size_t missed_rays = 0; // the polynomial says no ray where the exact inverse has one
};
RayClassification classify_rays(const CameraPolynomial& camera, int count, unsigned seed = 1);

} // namespace polyc::camera
