// The render loop: one worker item per film row; per pixel n² samples, the sensor position on a
// jittered n × n grid of the pixel, the aperture point on a jittered n × n grid of the square
// mapped to the disk (Shirley–Chiu concentric map, which keeps the strata compact) and the
// wavelength in n² strata of the light's CDF, the strata of the three shuffled against each
// other; then the row's rays in one batch through the camera.
#include "tools/lens_image/lens_image.h"

#include "compiler/camera/exact_inverse.h"
#include "runtime/flare/rng.h"
#include "runtime/flare/worker_pool.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace polyc::lens_image {
namespace {

// Shirley & Chiu's concentric map of the square [0, 1)² onto the unit disk.
void concentric_disk(double a, double b, double& u, double& v) {
  const double x = 2 * a - 1, y = 2 * b - 1;
  if (x == 0 && y == 0) {
    u = v = 0;
    return;
  }
  double r, phi;
  if (std::abs(x) > std::abs(y)) r = x, phi = std::numbers::pi / 4 * (y / x);
  else r = y, phi = std::numbers::pi / 2 - std::numbers::pi / 4 * (x / y);
  u = r * std::cos(phi), v = r * std::sin(phi);
}

void shuffle(std::vector<int>& p, flare::Pcg32& rng) {
  for (std::size_t i = p.size(); i > 1; --i) std::swap(p[i - 1], p[rng.below(static_cast<std::uint32_t>(i))]);
}

struct SampleShade {
  int column;
  double nm;
  std::array<double, 3> rgb; // the light's spectral weight, white-balanced
};

} // namespace

int strata_side(int samples) {
  int n = 1;
  while (n * n < samples) ++n;
  return n;
}

Exposure exposure_for(const camera::CameraPolynomial& cam, const flare::SpectralWeights& light, double lambda_nm) {
  Exposure e;
  for (int c = 0; c < 3; ++c) {
    const double w = light.fixed_rgb()[c];
    e.white[c] = w > 0 ? w : 1.0;
  }
  const int n = 32;
  std::vector<camera::CameraSample> samples;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      camera::CameraSample s;
      concentric_disk((i + 0.5) / n, (j + 0.5) / n, s.u, s.v);
      s.lambda_nm = lambda_nm;
      s.focus_mm = cam.geometry.focus_mm;
      samples.push_back(s);
    }
  std::vector<camera::CameraRay> rays(samples.size());
  camera::evaluate_exact(cam, samples, rays);
  double sum = 0;
  for (const auto& r : rays)
    if (r.status == camera::CameraStatus::Ok) sum += r.weight;
  e.axial_irradiance = sum / rays.size();
  if (!(e.axial_irradiance > 0))
    throw std::runtime_error("no ray from the centre of the sensor passes the lens: nothing to normalize the image by");
  return e;
}

flare::Image render(const camera::CameraPolynomial& cam, const camera::JitCamera* jit, const Scene& scene,
                    const flare::SpectralWeights& light, const Exposure& exposure, const RenderOptions& o,
                    RenderStats* stats) {
  const flare::FilmGeometry& film = o.film;
  if (film.width <= 0 || film.height <= 0 || !(film.sensor_width_mm > 0))
    throw std::invalid_argument("the film needs a positive size in pixels and mm");
  const int n = strata_side(o.samples_per_pixel), spp = n * n;
  const double aspect = scene.plane.height_mm / scene.plane.width_mm;
  const double pitch = film.pitch_mm();
  const bool vary_lambda = cam.geometry.lambda_input >= 0;
  const bool unbounded = scene.content.unbounded();
  // Each sample estimates ∫ weight L over the stop disk with pdf 1/π: sampling a disk scaled by
  // the aperture's radius multiplies it by that disk's area fraction.
  const double scale = o.aperture.radius() * o.aperture.radius() / (spp * exposure.axial_irradiance);
  flare::Image image(film.width, film.height);
  std::vector<RenderStats> row_stats(film.height);
  flare::WorkerPool pool(o.threads);
  const auto start = std::chrono::steady_clock::now();
  pool.run(static_cast<std::size_t>(film.height), [&](std::size_t row_index, int) {
    const int row = static_cast<int>(row_index);
    flare::Pcg32 rng = flare::Pcg32::for_tile(o.seed, 0x1e45u, row_index);
    std::vector<camera::CameraSample> samples;
    std::vector<SampleShade> shades;
    samples.reserve(std::size_t(film.width) * spp);
    std::vector<int> aperture_strata(spp), lambda_strata(spp);
    RenderStats& st = row_stats[row];
    for (int col = 0; col < film.width; ++col) {
      std::iota(aperture_strata.begin(), aperture_strata.end(), 0);
      std::iota(lambda_strata.begin(), lambda_strata.end(), 0);
      shuffle(aperture_strata, rng);
      shuffle(lambda_strata, rng);
      for (int k = 0; k < spp; ++k) {
        camera::CameraSample s;
        s.x_sensor = o.centre_x_mm + (col + (k % n + rng.uniform()) / n - 0.5 * film.width) * pitch;
        s.y_sensor = o.centre_y_mm + (row + (k / n + rng.uniform()) / n - 0.5 * film.height) * pitch;
        const int a = aperture_strata[k];
        double u, v;
        concentric_disk((a % n + rng.uniform()) / n, (a / n + rng.uniform()) / n, u, v);
        s.u = u * o.aperture.radius(), s.v = v * o.aperture.radius();
        const flare::SpectralWeights::Entry e = light.sample((lambda_strata[k] + rng.uniform()) / spp);
        ++st.samples;
        if (!o.aperture.contains(s.u, s.v)) continue;
        s.lambda_nm = vary_lambda ? e.nm : cam.geometry.lambda_nm;
        s.focus_mm = cam.geometry.focus_mm;
        samples.push_back(s);
        shades.push_back(
            {col, e.nm, {e.rgb[0] / exposure.white[0], e.rgb[1] / exposure.white[1], e.rgb[2] / exposure.white[2]}});
      }
    }
    std::vector<camera::CameraRay> rays(samples.size());
    if (jit) jit->evaluate(samples, rays);
    else camera::evaluate_exact(cam, samples, rays);
    st.traced += samples.size();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const camera::CameraRay& r = rays[i];
      if (r.status != camera::CameraStatus::Ok || !(r.weight > 0) || !std::isfinite(r.weight)) continue;
      ++st.passed;
      const optics::Ray<double> front = r.at_vertex_plane(); // the same line from the first vertex plane
      const auto hit = intersect(scene.plane, front.x, front.y, front.dx, front.dy);
      if (!hit || (!hit->on_picture() && !unbounded)) continue;
      ++st.on_scene;
      const double radiance = scene.content.radiance(*hit, shades[i].nm, aspect);
      if (radiance == 0) continue;
      double* px = image.pixel(shades[i].column, row);
      for (int c = 0; c < 3; ++c) px[c] += r.weight * radiance * shades[i].rgb[c] * scale;
    }
  });
  if (stats) {
    *stats = {};
    for (const RenderStats& s : row_stats) {
      stats->samples += s.samples, stats->traced += s.traced, stats->passed += s.passed;
      stats->on_scene += s.on_scene;
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return image;
}

} // namespace polyc::lens_image
