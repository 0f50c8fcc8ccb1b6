// Fit one light path against the exact tracer and measure the result.
#include "compiler/fit/path_fit.h"

#include "compiler/fit/rng.h"
#include "compiler/fit/stop_plane.h"
#include "polyc/polyc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace polyc::fit {
namespace {
constexpr std::uint64_t kTrainingStream = 0, kTestStream = 1, kPoolStream = 2;
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
} // namespace

SampleSet test_rays(const paths::LightPath& path, const paths::ExpansionSetup& setup, const PathFitOptions& options,
                    SamplingStats* stats) {
  return sample_path(path, setup, options.test, stream_seed(options.seed, kTestStream), options.domain, stats);
}

PathFit fit_path(const paths::LightPath& path, const paths::ExpansionSetup& setup, const poly::PolySystem& taylor,
                 const PathFitOptions& options) {
  PathFit r;
  auto t0 = std::chrono::steady_clock::now();
  const SampleSet training = sample_path(path, setup, options.training, stream_seed(options.seed, kTrainingStream),
                                         options.domain, &r.training_stats);
  const SampleSet test = test_rays(path, setup, options, &r.test_stats);
  SampleSet pool;
  if (options.pool > 0 && options.fit.norm == Norm::Minimax)
    pool = sample_path(path, setup, options.pool, stream_seed(options.seed, kPoolStream), options.domain,
                       &r.pool_stats);
  r.sample_seconds = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  // The fit of `model` on `tr` (pool `pl`): sparse when budgeted (select the terms, then refit
  // them, warm-started from their least-squares coefficients), else on the model's own terms.
  const auto fit_model = [&](const poly::PolySystem& model, const SampleSet& tr, const SampleSet& pl, FitOptions fo) {
    if (options.sparse.flop_budget == 0) return fit_exchange(model, tr, pl, fo, options.exchange, &r.exchange);
    const poly::PolySystem selected = select_sparse(model, tr, fo, options.sparse, &r.sparse);
    fo.basis = BasisChoice::Pattern;
    fo.term_budget = 0;
    fo.warm_start = true;
    return fit_exchange(selected, tr, pl, fo, options.exchange, &r.exchange);
  };
  if (options.stop_plane) {
    const SampleSet stop_training = at_stop_plane(training), stop_test = at_stop_plane(test);
    const SampleSet stop_pool = pool.size() ? at_stop_plane(pool) : pool;
    double radius = 0; // the stop's reach over the training rays: the inputs' scale
    for (std::size_t i = 0; i < stop_training.size(); ++i)
      radius = std::max(radius, std::hypot(stop_training.input(i)[0], stop_training.input(i)[1]));
    poly::PolySystem model = stop_plane_model(taylor, radius > 0 ? radius : 1.0);
    FitOptions fo = options.fit;
    fo.basis = BasisChoice::Symmetric;
    if (fo.degree < 0) fo.degree = taylor.degree;
    fo.warm_start = false;
    const std::string sx = names::stop_output(1, 'x'), sy = names::stop_output(1, 'y');
    std::vector<std::string> fitted;
    for (auto& o : model.outputs) {
      poly::Exponents e{};
      if (o.name == sx || o.name == sy) { // the first stop pass is the input itself
        e[o.name == sx ? 0 : 1] = 1;
        o.terms = {{e, model.inputs[o.name == sx ? 0 : 1].scale}};
      } else if (fo.outputs.empty() || std::find(fo.outputs.begin(), fo.outputs.end(), o.name) != fo.outputs.end()) {
        fitted.push_back(o.name);
      }
    }
    fo.outputs = fitted;
    r.fit = fit_model(model, stop_training, stop_pool, fo);
    r.fit_seconds = seconds_since(t0);
    r.fitted = measure(r.fit.system, stop_test);
    if (options.measure_taylor) r.taylor = measure(taylor, test);
    return r;
  }
  r.fit = fit_model(taylor, training, pool, options.fit);
  r.fit_seconds = seconds_since(t0);
  r.fitted = measure(r.fit.system, test);
  if (options.measure_taylor) r.taylor = measure(taylor, test);
  return r;
}

Norm parse_norm(const std::string& name) {
  if (name == "lsq" || name == "least-squares") return Norm::LeastSquares;
  if (name == "minimax") return Norm::Minimax;
  throw std::invalid_argument("unknown fit norm '" + name + "' (expected lsq or minimax)");
}

const char* norm_name(Norm norm) { return norm == Norm::LeastSquares ? "lsq" : "minimax"; }

} // namespace polyc::fit
