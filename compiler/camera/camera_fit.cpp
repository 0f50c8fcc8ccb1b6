// Training data from the exact inverse (ray, T, exact weight), the fit from compiler/fit.
#include "compiler/camera/camera_fit.h"

#include "compiler/camera/exact_inverse.h"
#include "compiler/camera/stop_walk.h"
#include "compiler/optics/transfer.h"

#include <random>

namespace polyc::camera {

namespace {

// The aperture outputs over the samples the exact inverse solves (ok or vignetted): their exact
// values from the camera path walked in double along the solved sensor-side direction.
std::vector<fit::OutputFit> fit_apertures(CameraPolynomial& camera, const CameraFitOptions& options, int wanted) {
  const CameraGeometry& g = camera.geometry;
  poly::PolySystem& sys = camera.system;
  std::mt19937 rng(options.seed + 1000);
  fit::SampleSet training;
  for (const auto& v : sys.inputs) training.input_names.push_back(v.name);
  for (const auto& o : sys.outputs) training.output_names.push_back(o.name);
  std::vector<double> in(sys.inputs.size()), model(sys.outputs.size());
  for (int attempt = 0; attempt < 20 && int(training.size()) < wanted; ++attempt) {
    std::vector<CameraSample> s;
    while (int(s.size()) < wanted) s.push_back(draw_sample(g, rng));
    std::vector<CameraRay> exact(s.size());
    evaluate_exact(camera, s, exact);
    for (std::size_t i = 0; i < s.size() && int(training.size()) < wanted; ++i) {
      const CameraRay& e = exact[i];
      if (e.status != CameraStatus::Ok && e.status != CameraStatus::Vignetted) continue;
      const double lambda = g.lambda_input >= 0 ? s[i].lambda_nm : g.lambda_nm;
      StopWalk<CameraGeometry, double> walk{g, lambda, 0.0, 0.0, 1.0, {}};
      optics::Ray<double> ray{s[i].x_sensor, s[i].y_sensor, e.sensor_direction[0], e.sensor_direction[1], -1};
      if (!optics::transfer(g.path.path, ray, lambda, focus_offset(g, s[i]), walk).ok() ||
          walk.apertures.size() != g.aperture_surfaces.size())
        continue;
      physical_inputs(g, s[i], in.data());
      poly::evaluate(sys, in.data(), model.data());
      for (std::size_t k = 0; k < walk.apertures.size(); ++k) model[kOutFirstAperture + k] = walk.apertures[k];
      training.append(in.data(), model.data());
    }
  }
  fit::FitOptions fo;
  fo.norm = fit::Norm::LeastSquares; // a smooth vignetting test; minimax buys nothing here
  fo.basis = fit::BasisChoice::Pattern;
  for (std::size_t k = 0; k < g.aperture_surfaces.size(); ++k)
    fo.outputs.push_back(sys.outputs[kOutFirstAperture + k].name);
  fo.threads = 2;
  fit::FitResult r = fit::fit_system(sys, training, fo);
  const poly::Accuracy kept = sys.accuracy;
  const int degree = sys.degree;
  sys = std::move(r.system);
  sys.degree = degree;
  sys.accuracy = kept;
  return std::move(r.outputs);
}

} // namespace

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
  std::vector<fit::OutputFit> aperture_fits;
  if (options.apertures && !g.aperture_surfaces.empty()) aperture_fits = fit_apertures(camera, options, wanted);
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
  for (std::size_t k = 0; k < aperture_fits.size() && k < report.outputs.size(); ++k)
    if (aperture_fits[k].fitted) report.outputs[k] = aperture_fits[k];
  return report;
}

} // namespace polyc::camera
