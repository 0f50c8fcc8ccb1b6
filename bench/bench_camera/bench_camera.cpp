// The camera polynomial against the exact inverse over the whole sensor × aperture, per lens and
// degree: sensor landing error (the polynomial's ray traced forward exactly) and stop-position
// error; the exact inverse's convergence on valid samples; rays/s of JIT float vs exact, one
// core, in one run. Usage: bench_camera [SAMPLES] [VALID_SAMPLES] (docs/BENCHMARKS.md).
#include "compiler/camera/camera_fit.h"
#include "compiler/camera/exact_inverse.h"
#include "compiler/camera/jit_camera.h"
#include "compiler/paths/walk.h"
#include "frontend/load.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

using namespace polyc;
using namespace polyc::camera;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::vector<CameraSample> samples_over(const CameraGeometry& g, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<CameraSample> s;
  while (int(s.size()) < n) {
    const double u = unit(rng), v = unit(rng);
    if (u * u + v * v <= 1.0)
      s.push_back({g.sensor_half_x * unit(rng), g.sensor_half_y * unit(rng), u, v, g.lambda_nm});
  }
  return s;
}

} // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int valid_n = argc > 2 ? std::atoi(argv[2]) : 20000;
  const char* lenses[] = {"brendel-tessar.lens", "double-gauss.lens", "double-gauss-angenieux.lens", "fisheye.lens"};
  std::printf("samples %d over the full sensor x aperture disk (uniform), valid samples %d\n\n", n, valid_n);
  std::printf("%-28s %4s %10s %12s %12s %12s %12s\n", "lens", "deg", "exact ok", "land max um", "land rms um",
              "stop max %r", "stop rms %r");
  for (const char* file : lenses) {
    const LensSystem lens = frontend::load_lens(std::string(POLYC_LENS_DIR) + "/" + file).lens;
    const paths::LightPath image = paths::image_path(lens, {});
    CameraOptions base;
    base.degree = 7;
    const CameraPolynomial reference = build_camera(lens, base);
    const CameraGeometry& g = reference.geometry;
    const std::vector<CameraSample> s = samples_over(g, n, 1);
    std::vector<CameraRay> exact(s.size());
    const auto t_exact = std::chrono::steady_clock::now();
    evaluate_exact(reference, s, exact);
    const double exact_s = seconds_since(t_exact);
    int ok = 0;
    for (const CameraRay& r : exact) ok += r.status == CameraStatus::Ok;
    struct Variant {
      int degree;
      bool fitted;
    };
    for (const Variant variant : {Variant{3, false}, Variant{5, false}, Variant{7, false}, Variant{9, false},
                                  Variant{5, true}, Variant{7, true}}) {
      const int degree = variant.degree;
      CameraOptions o;
      o.degree = degree;
      CameraPolynomial cam = build_camera(lens, o);
      if (variant.fitted) fit_camera(cam, {});
      std::vector<CameraRay> poly(s.size());
      evaluate_polynomial(cam, s, poly);
      double land_max = 0, land_sum = 0, stop_max = 0, stop_sum = 0;
      int counted = 0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        if (exact[i].status != CameraStatus::Ok) continue;
        const LandingError e = landing_error(image, g, s[i], poly[i]);
        const double land = e.sensor_mm, stop = e.stop_fraction;
        land_max = std::max(land_max, land), land_sum += land * land;
        stop_max = std::max(stop_max, stop), stop_sum += stop * stop;
        ++counted;
      }
      std::printf("%-28s %3d%s %9.1f%% %12.2f %12.2f %12.4f %12.4f\n", file, degree, variant.fitted ? "m" : " ",
                  100.0 * ok / double(s.size()), 1e3 * land_max, 1e3 * std::sqrt(land_sum / std::max(1, counted)),
                  100 * stop_max, 100 * std::sqrt(stop_sum / std::max(1, counted)));
    }
    // Convergence on valid samples: sensor-side rays that reach the front through the stop disk.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<CameraSample> valid;
    while (int(valid.size()) < valid_n) {
      paths::PathState<double> st;
      st.ray = {g.sensor_half_x * unit(rng), g.sensor_half_y * unit(rng), 1.6 * g.direction_scale * unit(rng),
                1.6 * g.direction_scale * unit(rng), -1};
      const double xs = st.ray.x, ys = st.ray.y;
      if (st.ray.dx * st.ray.dx + st.ray.dy * st.ray.dy >= 0.98) continue;
      if (!paths::walk(g.path, st, g.lambda_nm, 0.0).ok()) continue;
      const double u = st.stops[0].x / g.stop_radius, v = st.stops[0].y / g.stop_radius;
      if (u * u + v * v < 1.0) valid.push_back({xs, ys, u, v, g.lambda_nm});
    }
    std::vector<CameraRay> solved(valid.size());
    evaluate_exact(reference, valid, solved);
    int failed = 0;
    long iterations = 0;
    for (const CameraRay& r : solved) failed += r.status == CameraStatus::NoSolution, iterations += r.iterations;
    // Speed: JIT float on the same samples as the exact inverse, one thread.
    JitCamera jit(reference, codegen::Precision::f32);
    std::vector<std::vector<float>> in(4, std::vector<float>(s.size())),
        out(reference.system.outputs.size(), std::vector<float>(s.size()));
    for (std::size_t i = 0; i < s.size(); ++i)
      in[0][i] = float(s[i].x_sensor), in[1][i] = float(s[i].y_sensor), in[2][i] = float(s[i].u),
      in[3][i] = float(s[i].v);
    std::vector<const float*> ip;
    std::vector<float*> op;
    for (auto& v : in) ip.push_back(v.data());
    for (auto& v : out) op.push_back(v.data());
    int reps = 0;
    const auto t_jit = std::chrono::steady_clock::now();
    do {
      jit.eval(ip.data(), op.data(), s.size());
      ++reps;
    } while (seconds_since(t_jit) < 0.5);
    const double jit_rate = double(reps) * double(s.size()) / seconds_since(t_jit);
    const double exact_rate = double(s.size()) / exact_s;
    std::printf("%-28s valid %d: converged %.4f%% (%d without solution), %.2f iterations/sample; "
                "rays/s JIT float %.3g, exact inverse %.3g (x%.0f), %zu outputs\n\n",
                file, valid_n, 100.0 * (valid_n - failed) / valid_n, failed, double(iterations) / valid_n, jit_rate,
                exact_rate, jit_rate / exact_rate, reference.system.outputs.size());
  }
}
