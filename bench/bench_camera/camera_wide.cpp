// The camera polynomial on wide-angle and fisheye lenses: one row per (lens, degree, front
// reference, image circle, fit) — the domain's exact-ok fraction, the no-ray answer against the
// exact inverse over the whole frame, the landing error over the domain, FLOPs per ray.
// Usage: bench_camera_wide LENS DEGREE vertex|surface|auto frame|circle|auto taylor|lsq|minimax
// [SAMPLES [APERTURE_DEGREE [fit-apertures|- [FLOPS [SPARSE_DEGREE [TRAINING [POSITION_WEIGHT]]]]]]]
// FLOPS > 0: the sparse fit (CameraFitOptions::flop_budget) from every symmetric monomial to
// SPARSE_DEGREE (default 11) on TRAINING exact samples (default: fit_camera's), the positions
// weighted POSITION_WEIGHT (default: CameraFitOptions::position_weight's).
// (docs/camera.md, "Wide-angle and fisheye lenses").
#include "compiler/camera/camera_fit.h"
#include "compiler/camera/exact_inverse.h"
#include "compiler/fit/cost.h"
#include "compiler/optics/trace.h"
#include "compiler/paths/light_paths.h"
#include "frontend/load.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

using namespace polyc;
using namespace polyc::camera;

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(
        stderr, "usage: bench_camera_wide LENS DEGREE vertex|surface|auto frame|circle|auto taylor|lsq|minimax "
                "[SAMPLES [APERTURE_DEGREE [fit-apertures|- [FLOPS [SPARSE_DEGREE [TRAINING [POSITION_WEIGHT]]]]]]]\n");
    return 2;
  }
  const LensSystem lens = frontend::load_lens(argv[1]).lens;
  CameraOptions o;
  o.degree = std::atoi(argv[2]);
  o.front = parse_front(argv[3]);
  o.domain = parse_domain(argv[4]);
  const std::string fit = argv[5];
  const int n = argc > 6 ? std::atoi(argv[6]) : 20000;
  o.aperture_degree = argc > 7 ? std::atoi(argv[7]) : 0;
  const auto t0 = std::chrono::steady_clock::now();
  CameraPolynomial cam = build_camera(lens, o);
  const CameraGeometry& g = cam.geometry;
  double fit_s = 0;
  if (fit != "taylor") {
    CameraFitOptions fo;
    fo.norm = fit == "lsq" ? fit::Norm::LeastSquares : fit::Norm::Minimax;
    fo.apertures = argc > 8 && std::strcmp(argv[8], "fit-apertures") == 0;
    fo.flop_budget = argc > 9 ? std::size_t(std::atol(argv[9])) : 0;
    fo.sparse_degree = argc > 10 ? std::atoi(argv[10]) : 11;
    fo.samples = argc > 11 ? std::atoi(argv[11]) : 0;
    if (argc > 12) fo.position_weight = std::atof(argv[12]);
    if (fo.flop_budget > 0) fo.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const auto t = std::chrono::steady_clock::now();
    const CameraFitReport report = fit_camera(cam, fo);
    fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    if (fo.flop_budget > 0) {
      std::printf("  sparse to degree %d under %zu FLOPs on %zu samples: terms", fo.sparse_degree, fo.flop_budget,
                  report.training);
      for (std::size_t k = 0; k < cam.system.outputs.size(); ++k)
        std::printf(" %s %zu", cam.system.outputs[k].name.c_str(), cam.system.outputs[k].terms.size());
      std::printf("\n  relative rms on the training samples (least squares):");
      for (std::size_t k = 0; k < report.sparse.relative_rms.size(); ++k)
        if (k <= kOutWeight || int(k) == g.z_output)
          std::printf(" %s %.2e", cam.system.outputs[k].name.c_str(), report.sparse.relative_rms[k]);
      std::printf("\n");
    }
  }
  const double stop = measure_accuracy(cam, lens, n, 1);
  {
    // Where the worst samples lie (the domain's samples, seed 1 as measure_accuracy).
    std::mt19937 rng(1);
    std::vector<CameraSample> s;
    while (int(s.size()) < n) s.push_back(draw_sample(g, rng));
    std::vector<CameraRay> exact(s.size()), poly(s.size());
    evaluate_exact(cam, s, exact);
    evaluate_polynomial(cam, s, poly);
    const paths::LightPath image = image_path_to_sensor(lens, g.zoom, g.focus_mm);
    int misses = 0;
    double worst = 0, sum = 0;
    std::size_t at = 0, hits = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (exact[i].status != CameraStatus::Ok) continue;
      const double e = landing_error(image, g, s[i], poly[i]).sensor_mm;
      if (e >= 1e3) {
        ++misses;
        if (misses <= 3)
          std::printf(
              "  miss (%s): r %.3f u %.3f v %.3f poly status %s x %.4f y %.4f z %.4f dx %.5f dy %.5f exact x %.4f "
              "y %.4f z %.4f dx %.5f dy %.5f\n",
              optics::to_string(optics::trace(image.path, poly[i].incoming(), g.lambda_nm).status).c_str(),
              std::hypot(s[i].x_sensor, s[i].y_sensor), s[i].u, s[i].v, to_string(poly[i]).c_str(), poly[i].ray.x,
              poly[i].ray.y, poly[i].z, poly[i].ray.dx, poly[i].ray.dy, exact[i].ray.x, exact[i].ray.y, exact[i].z,
              exact[i].ray.dx, exact[i].ray.dy);
      } else {
        sum += e * e, ++hits;
        if (e > worst) worst = e, at = i;
      }
    }
    if (!s.empty())
      std::printf("  misses %d; over the rest: landing max %.2f um at r %.3f (u %.2f v %.2f), rms %.2f um\n", misses,
                  1e3 * worst, std::hypot(s[at].x_sensor, s[at].y_sensor), s[at].u, s[at].v,
                  1e3 * std::sqrt(sum / double(std::max<std::size_t>(1, hits))));
  }
  const RayClassification c = classify_rays(cam, n, 3);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "%s degree %d (apertures %d) %s %s %s: circle R %.3f mm slope %.4f mm; domain rays %llu; landing max %.2f um "
      "rms %.2f um; stop max %.4f %%r; frame %zu samples, exact rays %zu, false rays %zu (%.3f %%), "
      "missed rays %zu (%.3f %%); %zu FLOPs/ray; fit %.0f s, total %.0f s\n",
      argv[1], o.degree, o.aperture_degree, argv[3], argv[4], fit.c_str(), g.circle_radius, g.circle_slope,
      (unsigned long long)cam.system.accuracy.rays, 1e3 * cam.system.accuracy.max_error,
      1e3 * cam.system.accuracy.rms_error, 100 * stop, c.samples, c.exact_rays, c.false_rays,
      100.0 * double(c.false_rays) / double(c.samples), c.missed_rays,
      100.0 * double(c.missed_rays) / double(c.samples), fit::cost_of(cam.system).flops, fit_s, build_s);
}
