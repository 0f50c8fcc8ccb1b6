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
  if (g.z_output >= 0) largest = std::max(largest, sys.outputs[std::size_t(g.z_output)].terms.size());
  const int wanted = options.samples > 0 ? options.samples : int(4 * largest + 200);

  std::mt19937 rng(options.seed);
  fit::SampleSet training;
  for (const auto& v : sys.inputs) training.input_names.push_back(v.name);
  for (const auto& o : sys.outputs) training.output_names.push_back(o.name);
  std::vector<double> in(sys.inputs.size()), model(sys.outputs.size());
  // Draw in batches until enough samples are solved (vignetted corners are not in the domain).
  for (int attempt = 0; attempt < 20 && int(training.size()) < wanted; ++attempt) {
    std::vector<CameraSample> s;
    while (int(s.size()) < wanted) s.push_back(draw_sample(g, rng));
    std::vector<CameraRay> exact(s.size());
    evaluate_exact(camera, s, exact);
    for (std::size_t i = 0; i < s.size() && int(training.size()) < wanted; ++i) {
      if (exact[i].status != CameraStatus::Ok) continue;
      physical_inputs(g, s[i], in.data());
      poly::evaluate(sys, in.data(), model.data()); // the aperture outputs keep the model's values
      const CameraRay& e = exact[i];
      model[kOutX] = e.ray.x, model[kOutY] = e.ray.y;
      model[kOutDx] = e.ray.dx, model[kOutDy] = e.ray.dy;
      if (g.surface_front()) {
        to_stereographic(e.ray.dx, e.ray.dy, optics::direction_z(e.ray), model[kOutDx], model[kOutDy]);
        model[std::size_t(g.z_output)] = e.z;
      }
      model[kOutT] = exact[i].transmittance, model[kOutWeight] = exact[i].weight;
      training.append(in.data(), model.data());
    }
  }
  fit::FitOptions fo;
  fo.norm = options.norm;
  fo.basis = fit::BasisChoice::Pattern;
  for (std::size_t k = 0; k <= kOutWeight; ++k) fo.outputs.push_back(sys.outputs[k].name);
  if (g.z_output >= 0) fo.outputs.push_back(sys.outputs[std::size_t(g.z_output)].name);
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
