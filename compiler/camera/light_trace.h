// Light tracing through the lens (paper sec. 5, Fig. 11 "connecting to the entrance pupil"): for a
// point of a scene plane and a point on the aperture stop, the sensor point the light lands on and
// the weight that turns the point's radiant intensity into the flux the sample carries — the
// camera's series inversion done on the object side. The map (scene point, direction at the
// scene point) → (scene point, stop point) of the image path is inverted as a truncated power
// series and composed, so the light polynomial needs no iteration; `exact_light_trace` solves the
// same sample by safeguarded Newton on the exact tracer.
#pragma once
#include "compiler/camera/camera.h"
#include "compiler/camera/stop_newton.h"

namespace polyc::camera {

// Names of the light-trace system (not an ABI path yet: the camera module's own evaluators).
inline constexpr const char* kLightTracePath = "light_trace";
inline constexpr const char* kInputXObject = "x_object";
inline constexpr const char* kInputYObject = "y_object";
inline constexpr const char* kOutputDxObject = "dx_object";
inline constexpr const char* kOutputDyObject = "dy_object";

struct LightTraceOptions {
  int degree = 7;                   // 1..13 (the weight is exact to it: the inverse is built one higher)
  double object_distance_mm = 1000; // the scene plane lies at z = −D from the first vertex
  double field_half_mm = 0.0;       // half size of the scene field (0: what the sensor's half diagonal sees)
  double lambda_nm = 587.56;
  double lambda_min_nm = 0.0, lambda_max_nm = 0.0; // max > min: lambda an input over the band
  int zoom = 0;
  double focus_mm = 0.0; // sensor shift from the lens's sensor plane (> 0: away from the lens)
  bool apertures = true; // aperture outputs: vignetting by every clear semi-aperture
  bool vary_lambda() const { return lambda_max_nm > lambda_min_nm; }
};

struct LightTraceGeometry {
  std::shared_ptr<const LensSystem> lens; // own copy: the path points into its dispersions
  paths::LightPath path;                  // image path from the scene plane to the (shifted) sensor
  int stop_surface = -1;
  double stop_radius = 0.0;
  std::size_t stop_event = 0;
  double object_distance_mm = 0.0, field_half_mm = 0.0, direction_scale = 0.1;
  double lambda_nm = 587.56, lambda_half_band = 0.0;
  int lambda_input = -1;
  double focus_mm = 0.0;
  std::vector<int> aperture_surfaces; // 0-based, path order
};

// Throws std::invalid_argument for what the light polynomial cannot model (no stop or stop
// radius, a distance that is not positive, the degree out of range, no ray to the stop).
LightTraceGeometry light_trace_geometry(const LensSystem& lens, const LightTraceOptions& options);

// Outputs of LightTracePolynomial::system.
enum LightOutput : std::size_t {
  kLightX = 0,  // sensor position, mm
  kLightY,      //
  kLightDx,     // direction of the light leaving the scene point (into the lens, dz > 0)
  kLightDy,     //
  kLightT,      // Fresnel transmittance
  kLightWeight, // π T |∂ω/∂(u, v)|: solid angle per unit of the (u, v) disk, steradians (see below)
  kLightFirstAperture
};

struct LightTracePolynomial {
  LightTraceGeometry geometry;
  // Inputs x_object, y_object (mm on the scene plane), u, v [, lambda]; outputs as LightOutput,
  // then apertureK = (x² + y²)/r² at surface K's hit.
  poly::PolySystem system;
  // (x̃_o, ỹ_o, d̃x, d̃y[, λ̃]) → (x̃_o, ỹ_o, u, v[, λ̃]) and its inverse, degree + 1 (tests).
  poly::TpsSystem forward, inverse;
};

LightTracePolynomial build_light_trace(const LensSystem& lens, const LightTraceOptions& options);

struct LightSample {
  double x_object = 0, y_object = 0, u = 0, v = 0, lambda_nm = 587.56;
};

// The weight: with (u, v) uniform on the unit disk, a point of radiant intensity I (W/sr, the
// same towards the whole pupil) sends I · mean(weight) watts onto the sensor, each sample
// I · weight to its sensor point. mean(weight) = ∫ T dω over the directions through the stop.
struct LightRay {
  double x_sensor = NAN, y_sensor = NAN;
  double dx = NAN, dy = NAN; // direction at the scene point, into the lens
  double transmittance = 0.0, weight = 0.0;
  CameraStatus status = CameraStatus::Ok;
  optics::TraceStatus blocked;
  int iterations = 0;
  double residual_mm = 0.0;
  // The ray at the scene point as polyc trace takes it with --entrance-z −D.
  optics::Ray<double> incoming(const LightSample& s) const { return {s.x_object, s.y_object, dx, dy, +1}; }
};
std::string to_string(const LightRay& r);

void physical_inputs(const LightTraceGeometry& g, const LightSample& s, double* inputs);
LightRay light_ray_from_outputs(const LightTracePolynomial& light, const LightSample& sample, const double* outputs);

// The polynomial, interpreted in double.
void evaluate_light_polynomial(const LightTracePolynomial& light, std::span<const LightSample> samples,
                               std::span<LightRay> rays);

// Newton on the exact tracer from `start` (a direction at the scene point, e.g. the polynomial's),
// then the whole image path traced exactly: sensor point, T, vignetting, the exact weight
// π T r² / (|det ∂stop/∂direction| dz).
LightRay exact_light_trace(const LightTraceGeometry& g, const LightSample& sample, const double start[2],
                           const ExactInverseOptions& options = {});
// Every sample, each started from the polynomial's direction.
void evaluate_light_exact(const LightTracePolynomial& light, std::span<const LightSample> samples,
                          std::span<LightRay> rays, const ExactInverseOptions& options = {});

} // namespace polyc::camera
