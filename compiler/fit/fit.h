// Domain-fitted polynomials: the coefficients of a monomial basis (a Taylor system's sparsity
// pattern, or every mirror-symmetric monomial up to a degree) fitted to exact traces over the
// whole input domain — in the least-squares norm, or in the maximum norm by Lawson's iteratively
// reweighted least squares — optionally with the terms selected down to a budget. The result is
// an ordinary PolySystem, so the same passes and back ends compile it.
#pragma once
#include "compiler/fit/basis.h"
#include "compiler/fit/householder.h"
#include "compiler/fit/samples.h"
#include "compiler/poly/poly_system.h"

#include <functional>
#include <string>
#include <vector>

namespace polyc::fit {

enum class Norm {
  LeastSquares, // minimize the RMS error over the training rays
  Minimax,      // minimize the maximum error (iteratively reweighted least squares)
};

enum class MinimaxMethod {
  LpContinuation, // IRLS for the L_p norm, p rising to p_max, line-searched Newton steps (default)
  Lawson,         // Lawson's multiplicative weights (for comparison: stalls on lens data)
};

enum class BasisChoice {
  Pattern,   // the model's own monomials per output (no more FLOPs than the model)
  Symmetric, // every monomial to `degree` that the lens's mirror symmetry allows for the output
};

struct FitOptions {
  Norm norm = Norm::Minimax;
  BasisChoice basis = BasisChoice::Pattern;
  int degree = -1;                                     // Symmetric: total degree (default: the model's)
  BasisFunctions functions = BasisFunctions::Legendre; // solve in Legendre products when closed
  std::size_t term_budget = 0; // > 0: keep at most this many terms per output (backward elimination)
  // Fit the difference to the model (warm start from its Taylor coefficients) when the basis
  // contains the model's pattern: the unknowns are then small corrections.
  bool warm_start = true;
  MinimaxMethod minimax = MinimaxMethod::LpContinuation;
  int max_iterations = 60;           // minimax: weighted solves at most
  double p_max = 64;                 // minimax: the largest exponent of the L_p continuation
  double minimax_gap = 0.005;        // minimax: stop when (max − lower bound) / max falls below this
  double rank_tolerance = 1e-11;     // relative distance of a basis function from the span of the others
  double min_samples_per_term = 3.0; // fewer training rays per coefficient is an error
  std::vector<std::string> outputs;  // fit only these (the rest keep the model's terms); empty: all
  int threads = 1;                   // outputs fitted in parallel
  // Optional: one line per stage of a long fit (the sparse selection, each exchange round).
  std::function<void(const std::string&)> progress;
};

struct OutputFit {
  std::string name;
  bool fitted = false; // false: kept the model's terms (not in options.outputs or not sampled)
  std::size_t basis_size = 0, terms = 0;
  double train_max = 0, train_rms = 0; // output units, over the training rays
  double lower_bound = 0;              // Minimax: Lawson's lower bound on the best maximum error
  int solves = 0;                      // weighted least-squares solves
  double independence = 0;             // min |R_jj| / |A_j| of the final design: 1 is orthogonal
  std::string note;                    // e.g. why Legendre products were not used
};

struct FitResult {
  poly::PolySystem system;
  std::vector<OutputFit> outputs; // one per system output
  std::size_t training_samples = 0;
  // Per output, the coefficients in the basis functions the fit solved in (Legendre products or
  // monomials): the warm start of a refit on more rays (empty for outputs not fitted).
  std::vector<std::vector<double>> basis_coefficients;
};

// Fit every (selected) output of `model` to `training`; inputs are normalized with the model's
// Variables. Throws FitError on an ill-posed fit (too few rays, an input that does not vary,
// rank deficiency, non-finite data) and std::invalid_argument on mismatched names or options.
// `warm_start`: basis_coefficients of an earlier fit with the same options (the minimax
// iteration then starts from them at p_max).
FitResult fit_system(const poly::PolySystem& model, const SampleSet& training, const FitOptions& options,
                     const std::vector<std::vector<double>>* warm_start = nullptr);

// The maximum norm over a large pool of rays without solving on all of them (an exchange in the
// spirit of Remez): fit on `training`, find the pool rays where the fit is worse than on the
// training rays, move the worst of them into the training set, refit from the previous
// coefficients; until no pool ray exceeds the training maximum by more than `tolerance`.
// Finite training sets otherwise leave the fit free to overshoot between their rays, most at
// the rim of the domain, where the rays are sparse and the error of a minimax fit peaks.
struct ExchangeOptions {
  int rounds = 4;            // refits at most
  double tolerance = 0.02;   // relative excess over the training maximum that counts as a violation
  std::size_t max_added = 0; // per round; 0: a twentieth of the training set
  bool refit_all = false;    // false: a round refits only the outputs that the pool finds over the tolerance
};
struct ExchangeReport {
  int rounds = 0;
  std::size_t added = 0;        // pool rays moved into the training set
  std::vector<double> pool_max; // per round, the largest error over the pool relative to the training max
};
FitResult fit_exchange(const poly::PolySystem& model, SampleSet training, const SampleSet& pool,
                       const FitOptions& options, const ExchangeOptions& exchange = {},
                       ExchangeReport* report = nullptr);

// --- building blocks (exposed for tests and for the piecewise fitter) ---

// Normalized inputs u = (p − offset) / scale, row-major m × V.
std::vector<double> normalized_inputs(const poly::PolySystem& model, const SampleSet& samples);

struct BasisFit {
  std::vector<double> coefficients; // per basis function (in basis.functions)
  double train_max = 0, train_rms = 0, lower_bound = 0;
  int solves = 0;
  double independence = 0;
};

// One target over one basis. `u` is m × basis.variables, `targets` m values. `label` names the
// output in error messages; `start` (coefficients in the basis functions) warm-starts a minimax fit.
BasisFit fit_basis(const Basis& basis, const std::vector<double>& u, const std::vector<double>& targets, Norm norm,
                   const FitOptions& options, const std::string& label, const std::vector<poly::Variable>& inputs = {},
                   const std::vector<double>* start = nullptr);

// Backward elimination to `budget` terms by the least-squares criterion: repeatedly drop the
// term whose removal raises the residual sum of squares least, computed on the compressed
// problem (R, Qᵀb) of the full basis. Returns the kept indices into basis.monomials, ascending.
std::vector<std::size_t> select_terms(const Basis& basis, const std::vector<double>& u,
                                      const std::vector<double>& targets, std::size_t budget, const FitOptions& options,
                                      const std::string& label, const std::vector<poly::Variable>& inputs = {});

} // namespace polyc::fit
