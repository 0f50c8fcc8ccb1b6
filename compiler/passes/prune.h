// Term pruning: drop the coefficients whose contribution over the normalized input domain is
// below a tolerance, with a guaranteed bound on the error that the dropped terms can cause.
#pragma once

#include "compiler/poly/poly_system.h"

#include <string>
#include <vector>

namespace polyc::passes {

// Over the normalized domain u ∈ [-1, 1]^V (which contains the pupil disk × field) a term c·u^e
// contributes at most |c|. Per output the smallest terms are dropped while the sum of their |c|
// stays within the output's budget, so the pruned output differs from the full one by at most
// the budget everywhere on the domain (not only on sample rays).
// Budgets: positions (x, y, stopK_x, stopK_y) get `tolerance` in mm; every other output (T,
// dx, dy, Jacobian entries) gets `tolerance` read as a relative number times its largest |c|.
struct PruneStats {
  int terms_before = 0, terms_after = 0;
  double worst_bound_mm = 0; // largest dropped-sum among position outputs
};

bool is_position_output(const std::string& name);
double prune_budget(const poly::Output& output, double tolerance);

// Prunes in place; tolerance <= 0 drops only exact zeros (there are none after construction).
PruneStats prune_terms(poly::PolySystem& system, double tolerance);

// Keep only terms of total degree <= degree (the Taylor polynomial of that degree).
poly::PolySystem truncate_degree(const poly::PolySystem& system, int degree);

} // namespace polyc::passes
