// Sparse high-degree fits under a FLOP budget: the monomials of every output of a system are
// chosen together from the mirror-symmetric monomials to a high degree (11–15) by orthogonal
// matching pursuit, greedily by the error each term removes per FLOP it adds under the code
// generators' cost model (cost.h: a term pays its FMA and the monomial-tree nodes that no kept
// term of any output has placed yet). The result is an ordinary PolySystem with least-squares
// coefficients, to be refitted in the minimax norm on its own monomials (fit_exchange).
#pragma once
#include "compiler/fit/fit.h"

#include <cstddef>
#include <string>
#include <vector>

namespace polyc::fit {

struct SparseOptions {
  std::size_t flop_budget = 0; // FLOPs per ray for the whole system (cost_of); 0: no sparse selection
  int degree = 11;             // candidates: every mirror-symmetric monomial to this total degree
  std::size_t max_terms = 0;   // per output; 0: only the budget (and 1 term per 3 training rays) limits
  // Per output (system order), the weight of its squared error in the common criterion; empty:
  // default_weight of each output's name.
  std::vector<double> weights;
};

struct SparseReport {
  std::size_t candidates = 0;       // over all outputs
  std::size_t flops = 0;            // cost_of the selected system
  std::vector<std::size_t> terms;   // kept per output
  std::vector<double> relative_rms; // per output: least-squares RMS / RMS of the target, training rays
  double seconds = 0;
};

// Selects the terms of every output of `model` that `options.outputs` names (all when empty;
// the others keep the model's terms and count towards the budget) from `training` under
// `sparse.flop_budget`, and gives them their least-squares coefficients in the monomials of the
// normalized inputs. Deterministic for the same training rays. Throws FitError when the budget
// cannot hold the normalization and the linear terms of the fitted outputs (and of the kept
// ones), or on an ill-posed problem (too few rays, non-finite data). options.progress (when set)
// gets one line per stage.
poly::PolySystem select_sparse(const poly::PolySystem& model, const SampleSet& training, const FitOptions& options,
                               const SparseOptions& sparse, SparseReport* report = nullptr);

// Positions (x, y, stop1_x, ...: mm) weigh 1, dimensionless outputs (T, dx, dy, ...) 10²: an
// error of 10⁻⁴ in the transmittance costs as much as 1 µm on the sensor.
double default_weight(const std::string& output);

// The cheapest system select_sparse can return for `model`: the normalization and the degree-1
// monomials that each fitted output's mirror symmetry admits (plus the outputs not fitted).
std::size_t minimum_flops(const poly::PolySystem& model, const FitOptions& options);

} // namespace polyc::fit
