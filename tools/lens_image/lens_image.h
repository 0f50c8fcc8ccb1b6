// What the sensor records of a planar scene through a lens (paper sec. 5, figs. 11 and 13):
// stratified sensor × aperture × wavelength samples, each traced to the scene by the camera
// polynomial (JIT) or its exact inverse, weighted by the camera's weight, so that every pixel
// estimates the sensor irradiance.
#pragma once
#include "tools/lens_image/scene_plane.h"

#include "compiler/camera/camera.h"
#include "compiler/camera/jit_camera.h"
#include "runtime/flare/film.h"
#include "runtime/flare/iris.h"
#include "runtime/flare/spectral_weights.h"

#include <array>
#include <cstdint>

namespace polyc::lens_image {

struct Scene {
  PlaneGeometry plane;
  SceneContent content;
};

struct RenderOptions {
  flare::FilmGeometry film;                // pixels and the film width in mm
  double centre_x_mm = 0, centre_y_mm = 0; // where the film centre lies on the sensor (0, 0 unless a crop)
  int samples_per_pixel = 16;              // rounded up to a square n²
  std::uint64_t seed = 1;
  int threads = 0; // 0: one per hardware thread
  // The opening in units of the stop radius (u, v): radius 1 is the stop the camera was built
  // for, < 1 stopped down (as the iris closes); blades cut it to a polygon (iris-blade bokeh).
  flare::Iris aperture{1.0};
};

struct RenderStats {
  std::size_t samples = 0;  // drawn
  std::size_t traced = 0;   // inside the aperture shape: given to the camera
  std::size_t passed = 0;   // the camera's status ok
  std::size_t on_scene = 0; // ... and met the picture
  double seconds = 0;       // the tracing and shading
};

// Normalization shared by the polynomial and the reference renders: the white-balance of the
// light and the sensor irradiance per unit radiance at the centre of the frame at full aperture,
// so that a white scene reads 1 on the axis of a lens at its full stop.
struct Exposure {
  std::array<double, 3> white{1, 1, 1}; // the light's RGB per unit of its spectral weights
  double axial_irradiance = 1.0;        // E/L at the sensor centre (sr)
};

// By the exact inverse over 32 × 32 stratified points of the stop at the sensor centre, at
// `lambda_nm`. Throws std::runtime_error when no ray passes there.
Exposure exposure_for(const camera::CameraPolynomial& camera, const flare::SpectralWeights& light, double lambda_nm);

// Renders with the JIT polynomial (`jit` given) or, with jit == nullptr, the exact inverse
// started from the polynomial (camera::evaluate_exact). Deterministic for a seed, whatever the
// thread count. The image is linear Rec.709, row 0 at the top (flare::FilmGeometry's rows).
flare::Image render(const camera::CameraPolynomial& camera, const camera::JitCamera* jit, const Scene& scene,
                    const flare::SpectralWeights& light, const Exposure& exposure, const RenderOptions& options,
                    RenderStats* stats = nullptr);

// The square side n of the n² samples a pixel gets for a request of `samples` (n = ⌈√samples⌉).
int strata_side(int samples);

} // namespace polyc::lens_image
