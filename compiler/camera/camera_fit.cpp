// Training data from the exact inverse (ray, T, exact weight), the fit from compiler/fit.
#include "compiler/camera/camera_fit.h"

#include "compiler/camera/exact_inverse.h"

#include <random>

namespace polyc::camera {

CameraFitReport fit_camera(CameraPolynomial& camera, const CameraFitOptions& options) {
  const CameraGeometry& g = camera.geometry;
  poly::PolySystem& sys = camera.system;
  std::size_t largest = 0;
  for (std::size_t k = 0; k <= kOutWeight; ++k) largest = std::max(largest, sys.outputs[k].terms.size());
  const int wanted = options.samples > 0 ? options.samples : int(4 * largest + 200);

  const bool lambda = g.lambda_input >= 0, focus = g.focus_input >= 0;
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  fit::SampleSet training;
  for (const auto& v : sys.inputs) training.input_names.push_back(v.name);
  for (const auto& o : sys.outputs) training.output_names.push_back(o.name);
  std::vector<double> in(sys.inputs.size()), model(sys.outputs.size());
  // Draw in batches until enough samples are solved (vignetted corners are not in the domain).
  for (int attempt = 0; attempt < 20 && int(training.size()) < wanted; ++attempt) {
    std::vector<CameraSample> s;
    while (int(s.size()) < wanted) {
      const double u = unit(rng), v = unit(rng);
      if (u * u + v * v > 1.0) continue;
      const double l = lambda ? g.lambda_nm + g.lambda_half_band * unit(rng) : g.lambda_nm;
      const double f = focus ? g.focus_mm + g.focus_half_range * unit(rng) : g.focus_mm;
      s.push_back({g.sensor_half_x * unit(rng), g.sensor_half_y * unit(rng), u, v, l, f});
    }
    std::vector<CameraRay> exact(s.size());
    evaluate_exact(camera, s, exact);
    for (std::size_t i = 0; i < s.size() && int(training.size()) < wanted; ++i) {
      if (exact[i].status != CameraStatus::Ok) continue;
      physical_inputs(g, s[i], in.data());
      poly::evaluate(sys, in.data(), model.data()); // the aperture outputs keep the model's values
      model[kOutX] = exact[i].ray.x, model[kOutY] = exact[i].ray.y;
      model[kOutDx] = exact[i].ray.dx, model[kOutDy] = exact[i].ray.dy;
      model[kOutT] = exact[i].transmittance, model[kOutWeight] = exact[i].weight;
      training.append(in.data(), model.data());
    }
  }
  fit::FitOptions fo;
  fo.norm = options.norm;
  fo.basis = fit::BasisChoice::Pattern;
  for (std::size_t k = 0; k <= kOutWeight; ++k) fo.outputs.push_back(sys.outputs[k].name);
  fo.threads = 2;
  fit::FitResult r = fit::fit_system(sys, training, fo);
  const poly::Accuracy kept = sys.accuracy;
  const int degree = sys.degree;
  sys = std::move(r.system);
  sys.degree = degree;
  sys.accuracy = kept;
  sys.accuracy.method = options.norm == fit::Norm::Minimax ? "minimax" : "lsq";
  sys.accuracy.rays = 0; // not measured any more: measure_accuracy again
  CameraFitReport report;
  report.training = training.size();
  report.outputs = std::move(r.outputs);
  return report;
}

} // namespace polyc::camera
