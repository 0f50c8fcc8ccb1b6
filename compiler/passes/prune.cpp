// Term pruning and degree truncation of PolySystems.
#include "compiler/passes/prune.h"

#include "polyc/polyc.h"

#include <algorithm>
#include <cmath>

namespace polyc::passes {

bool is_position_output(const std::string& name) {
  return name == POLYC_OUTPUT_X || name == POLYC_OUTPUT_Y || names::is_stop_output(name);
}

double prune_budget(const poly::Output& output, double tolerance) {
  if (!(tolerance > 0)) return 0.0;
  if (is_position_output(output.name)) return tolerance;
  double largest = 0;
  for (const poly::Term& t : output.terms) largest = std::max(largest, std::abs(t.coefficient));
  return tolerance * largest;
}

PruneStats prune_terms(poly::PolySystem& system, double tolerance) {
  PruneStats stats;
  for (poly::Output& o : system.outputs) {
    stats.terms_before += int(o.terms.size());
    const double budget = prune_budget(o, tolerance);
    std::vector<size_t> order(o.terms.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return std::abs(o.terms[a].coefficient) < std::abs(o.terms[b].coefficient);
    });
    std::vector<char> drop(o.terms.size(), 0);
    double dropped = 0;
    for (size_t k : order) {
      const double c = std::abs(o.terms[k].coefficient);
      if (c != 0.0 && dropped + c > budget) break;
      dropped += c;
      drop[k] = 1;
    }
    std::vector<poly::Term> kept;
    for (size_t k = 0; k < o.terms.size(); ++k)
      if (!drop[k]) kept.push_back(o.terms[k]); // graded order preserved
    o.terms = std::move(kept);
    stats.terms_after += int(o.terms.size());
    if (is_position_output(o.name)) stats.worst_bound_mm = std::max(stats.worst_bound_mm, dropped);
  }
  return stats;
}

poly::PolySystem truncate_degree(const poly::PolySystem& system, int degree) {
  poly::PolySystem out = system;
  out.degree = std::min(system.degree, degree);
  for (poly::Output& o : out.outputs) {
    std::vector<poly::Term> kept;
    for (const poly::Term& t : o.terms) {
      int d = 0;
      for (auto e : t.exponents) d += e;
      if (d <= degree) kept.push_back(t);
    }
    o.terms = std::move(kept);
  }
  return out;
}

} // namespace polyc::passes
