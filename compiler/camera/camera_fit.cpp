// Training data from the exact inverse (ray, T, exact weight), the fit from compiler/fit.
#include "compiler/camera/camera_fit.h"

#include "compiler/camera/exact_inverse.h"
#include "compiler/camera/stop_walk.h"
#include "compiler/fit/cost.h"
#include "compiler/optics/transfer.h"

#include "polyc/polyc.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace polyc::camera {

namespace {

// Training rays from the exact inverse: samples drawn in batches of `wanted` (at most 20) until
// `wanted` are kept. add(sample, exact, inputs, model) fills `model` (preset to the polynomial's
// values) and returns false for a sample outside the fit's domain.
template <class Add> fit::SampleSet exact_samples(CameraPolynomial& camera, unsigned seed, int wanted, Add&& add) {
  const CameraGeometry& g = camera.geometry;
  const poly::PolySystem& sys = camera.system;
  std::mt19937 rng(seed);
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
      physical_inputs(g, s[i], in.data());
      poly::evaluate(sys, in.data(), model.data());
      if (add(s[i], exact[i], model)) training.append(in.data(), model.data());
    }
  }
  return training;
}

// Fits `outputs` of `sys` in place, keeping its degree and accuracy record.
fit::FitResult fit_in_place(poly::PolySystem& sys, const fit::SampleSet& training, fit::Norm norm,
                            std::vector<std::string> outputs) {
  fit::FitOptions fo;
  fo.norm = norm;
  fo.basis = fit::BasisChoice::Pattern;
  fo.outputs = std::move(outputs);
  fo.threads = 2;
  fit::FitResult r = fit::fit_system(sys, training, fo);
  const poly::Accuracy kept = sys.accuracy;
  const int degree = sys.degree;
  sys = std::move(r.system);
  sys.degree = degree;
  sys.accuracy = kept;
  return r;
}

// The aperture outputs over the samples the exact inverse solves (ok or vignetted): their exact
// values from the camera path walked in double along the solved sensor-side direction.
std::vector<fit::OutputFit> fit_apertures(CameraPolynomial& camera, const CameraFitOptions& options, int wanted) {
  const CameraGeometry& g = camera.geometry;
  const fit::SampleSet training = exact_samples(
      camera, options.seed + 1000, wanted, [&](const CameraSample& s, const CameraRay& e, std::vector<double>& model) {
        if (e.status != CameraStatus::Ok && e.status != CameraStatus::Vignetted) return false;
        const double lambda = g.lambda_input >= 0 ? s.lambda_nm : g.lambda_nm;
        StopWalk<CameraGeometry, double> walk{g, lambda, 0.0, 0.0, 1.0, {}};
        optics::Ray<double> ray{s.x_sensor, s.y_sensor, e.sensor_direction[0], e.sensor_direction[1], -1};
        if (!optics::transfer(g.path.path, ray, lambda, focus_offset(g, s), walk).ok() ||
            walk.apertures.size() != g.aperture_surfaces.size())
          return false;
        for (std::size_t k = 0; k < walk.apertures.size(); ++k) model[kOutFirstAperture + k] = walk.apertures[k];
        return true;
      });
  std::vector<std::string> outputs;
  for (std::size_t k = 0; k < g.aperture_surfaces.size(); ++k)
    outputs.push_back(camera.system.outputs[kOutFirstAperture + k].name);
  // A smooth vignetting test: minimax buys nothing here.
  return fit_in_place(camera.system, training, fit::Norm::LeastSquares, std::move(outputs)).outputs;
}

// The direction outputs' weight in the sparse pursuit: (∂x_sensor/∂direction)² on the axis, from
// the polynomial's own slope of the direction in x_sensor (a direction error δ moves the landing
// point by about δ / slope), so that the pursuit compares terms by the sensor error they remove.
double direction_weight(const poly::PolySystem& sys, const CameraGeometry& g) {
  std::vector<double> in(sys.inputs.size()), lo(sys.outputs.size()), hi(sys.outputs.size());
  const double h = 1e-3 * g.sensor_half_x;
  CameraSample s;
  s.lambda_nm = g.lambda_nm, s.focus_mm = g.focus_mm;
  s.x_sensor = -h;
  physical_inputs(g, s, in.data());
  poly::evaluate(sys, in.data(), lo.data());
  s.x_sensor = h;
  physical_inputs(g, s, in.data());
  poly::evaluate(sys, in.data(), hi.data());
  const double slope = (hi[kOutDx] - lo[kOutDx]) / (2 * h);
  return std::isfinite(slope) && slope != 0.0 ? 1.0 / (slope * slope) : 1e2;
}

// The sparse fit of `outputs`: the selection under the whole system's budget, then the refit in
// `norm` on the chosen terms (least squares: the selection's own coefficients).
fit::FitResult fit_sparse(CameraPolynomial& camera, const fit::SampleSet& training, const CameraFitOptions& options,
                          std::vector<std::string> outputs, fit::SparseReport& report) {
  poly::PolySystem& sys = camera.system;
  fit::FitOptions fo;
  fo.norm = options.norm;
  fo.outputs = outputs;
  fo.threads = 2;
  fo.progress = options.progress;
  fit::SparseOptions so;
  so.flop_budget = options.flop_budget;
  so.degree = options.sparse_degree;
  const double wd = options.direction_weight > 0 ? options.direction_weight : direction_weight(sys, camera.geometry);
  // Positions and z: options.position_weight per mm²; T and weight: an error of 10⁻³ (0.1 % of a
  // sample's radiance) weighs as 1 µm on the sensor. (The outputs not fitted are not weighed.)
  for (std::size_t k = 0; k < sys.outputs.size(); ++k)
    so.weights.push_back(k == kOutDx || k == kOutDy      ? wd
                         : k == kOutT || k == kOutWeight ? 1.0
                                                         : options.position_weight);
  const poly::Accuracy kept = sys.accuracy;
  poly::PolySystem selected = fit::select_sparse(sys, training, fo, so, &report);
  fit::FitResult r;
  if (options.norm == fit::Norm::Minimax) {
    fo.basis = fit::BasisChoice::Pattern;
    fo.warm_start = true;
    r = fit::fit_system(selected, training, fo);
  } else {
    r.system = std::move(selected);
    r.training_samples = training.size();
    for (const auto& o : r.system.outputs) {
      fit::OutputFit f;
      f.name = o.name;
      f.fitted = std::find(outputs.begin(), outputs.end(), o.name) != outputs.end();
      f.terms = o.terms.size();
      r.outputs.push_back(f);
    }
  }
  sys = r.system;
  sys.accuracy = kept;
  return r;
}

} // namespace

CameraFitReport fit_camera(CameraPolynomial& camera, const CameraFitOptions& options) {
  const CameraGeometry& g = camera.geometry;
  poly::PolySystem& sys = camera.system;
  std::size_t largest = 0;
  for (std::size_t k = 0; k <= kOutWeight; ++k) largest = std::max(largest, sys.outputs[k].terms.size());
  if (g.z_output >= 0) largest = std::max(largest, sys.outputs[std::size_t(g.z_output)].terms.size());
  if (options.flop_budget > 0 && (options.sparse_degree < 1 || options.sparse_degree > poly::kMaxDegree))
    throw std::invalid_argument("camera fit: sparse degree " + std::to_string(options.sparse_degree) +
                                " is outside 1.." + std::to_string(poly::kMaxDegree));
  // Sparse: 8 rays per candidate of the largest fitted output's basis (the pursuit keeps at most
  // one term per 3 rays).
  if (options.flop_budget > 0)
    for (std::size_t k = 0; k < sys.outputs.size(); ++k)
      if (k <= kOutWeight || int(k) == g.z_output)
        largest = std::max(largest, 2 * fit::full_basis(int(sys.inputs.size()), options.sparse_degree,
                                                        fit::mirror_parity(sys.outputs[k].name, sys.inputs))
                                            .size());
  const int wanted = options.samples > 0 ? options.samples : int(4 * largest + 200);
  std::vector<std::string> outputs;
  for (std::size_t k = 0; k <= kOutWeight; ++k) outputs.push_back(sys.outputs[k].name);
  if (g.z_output >= 0) outputs.push_back(sys.outputs[std::size_t(g.z_output)].name);
  if (options.flop_budget > 0) { // before the exact samples: a budget too small fails at once
    fit::FitOptions fo;
    fo.outputs = outputs;
    const std::size_t least = fit::minimum_flops(sys, fo);
    if (options.flop_budget < least)
      throw fit::FitError("camera fit: a budget of " + std::to_string(options.flop_budget) +
                          " FLOPs per ray cannot hold this camera: its normalization, linear ray terms and " +
                          std::to_string(sys.outputs.size() - outputs.size()) + " aperture/circle outputs alone cost " +
                          std::to_string(least) + " (give at least " + std::to_string(least) +
                          "; the camera as built costs " + std::to_string(fit::cost_of(sys).flops) + ")");
  }

  // Vignetted corners are not in the domain; the aperture outputs keep the model's values.
  const fit::SampleSet training = exact_samples(
      camera, options.seed, wanted, [&](const CameraSample&, const CameraRay& e, std::vector<double>& model) {
        if (e.status != CameraStatus::Ok) return false;
        model[kOutX] = e.ray.x, model[kOutY] = e.ray.y;
        model[kOutDx] = e.ray.dx, model[kOutDy] = e.ray.dy;
        if (g.surface_front()) {
          to_stereographic(e.ray.dx, e.ray.dy, optics::direction_z(e.ray), model[kOutDx], model[kOutDy]);
          model[std::size_t(g.z_output)] = e.z;
        }
        model[kOutT] = e.transmittance, model[kOutWeight] = e.weight;
        return true;
      });
  std::vector<fit::OutputFit> aperture_fits;
  if (options.apertures && !g.aperture_surfaces.empty()) aperture_fits = fit_apertures(camera, options, wanted);
  if (options.progress)
    options.progress("camera fit: " + std::to_string(training.size()) + " exact samples (seed " +
                     std::to_string(options.seed) + ")");
  CameraFitReport report;
  fit::FitResult r = options.flop_budget > 0 ? fit_sparse(camera, training, options, std::move(outputs), report.sparse)
                                             : fit_in_place(sys, training, options.norm, std::move(outputs));
  sys.accuracy.method = options.norm == fit::Norm::Minimax ? "minimax" : "lsq";
  sys.accuracy.rays = 0; // not measured any more: measure_accuracy again
  report.training = training.size();
  report.outputs = std::move(r.outputs);
  for (std::size_t k = 0; k < aperture_fits.size() && k < report.outputs.size(); ++k)
    if (aperture_fits[k].fitted) report.outputs[k] = aperture_fits[k];
  return report;
}

} // namespace polyc::camera
