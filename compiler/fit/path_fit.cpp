// Fit one light path against the exact tracer and measure the result.
#include "compiler/fit/path_fit.h"

#include "compiler/fit/rng.h"

#include <chrono>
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
  if (options.sparse.flop_budget > 0) {
    // Select the terms, then refit them (warm-started from their least-squares coefficients).
    const poly::PolySystem selected = select_sparse(taylor, training, options.fit, options.sparse, &r.sparse);
    FitOptions refit = options.fit;
    refit.basis = BasisChoice::Pattern;
    refit.term_budget = 0;
    refit.warm_start = true;
    r.fit = fit_exchange(selected, training, pool, refit, options.exchange, &r.exchange);
  } else {
    r.fit = fit_exchange(taylor, training, pool, options.fit, options.exchange, &r.exchange);
  }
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
