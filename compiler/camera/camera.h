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

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace polyc::camera {

struct CameraOptions {
  int degree = 7;                                // 1..14 (the weight is one degree lower)
  double lambda_nm = 587.56;                     // fixed wavelength (band: its centre is used)
  double lambda_min_nm = 0.0, lambda_max_nm = 0; // max > min: lambda is an input over the band
  int zoom = 0;                                  // zoom position (index)
  bool apertures = true;                         // aperture outputs: vignetting by every clear semi-aperture
  // Focus: the sensor moved by focus_mm along the axis from the lens's sensor plane (> 0: away
  // from the lens); focus_range_mm > 0 makes it an input over focus_mm ± focus_range_mm.
  double focus_mm = 0.0, focus_range_mm = 0.0;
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
};

// Throws std::invalid_argument for a lens the camera cannot model (no stop, no stop radius, a
// degree out of range, a sensor-side cone that does not reach the stop).
CameraGeometry camera_geometry(const LensSystem& lens, const CameraOptions& options);

// Output indices of CameraPolynomial::system (the ABI's camera path; docs/abi.md).
enum CameraOutput : std::size_t { kOutX = 0, kOutY, kOutDx, kOutDy, kOutT, kOutWeight, kOutFirstAperture };

struct CameraPolynomial {
  CameraGeometry geometry;
  // "camera": inputs x_sensor, y_sensor (mm), u, v [, lambda (nm)][, focus (mm)]; outputs x, y, dx, dy (the
  // ray at the first vertex plane travelling towards the scene, dz < 0), T, weight, then
  // apertureK = (x² + y²)/r² at the hit of surface K (1-based) for each aperture surface.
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
};

struct CameraRay {
  // The camera ray at the first vertex plane, travelling towards the scene (direction −1).
  optics::Ray<double> ray;
  double transmittance = 0.0;
  // Sensor irradiance per scene radiance when (sensor point, aperture point) are sampled
  // uniformly: the mean of `weight` over the unit aperture disk is E/L (docs/camera.md).
  double weight = 0.0;
  CameraStatus status = CameraStatus::Ok;
  optics::TraceStatus blocked; // the surface that vignettes, or what stops the exact ray
  int iterations = 0;          // Newton iterations (exact inverse)
  double residual_mm = 0.0;    // |stop position − target| at the end (exact inverse)
  // The ray written as the light travels into the lens (what `polyc trace` takes).
  optics::Ray<double> incoming() const { return {ray.x, ray.y, -ray.dx, -ray.dy, +1}; }
};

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

} // namespace polyc::camera
