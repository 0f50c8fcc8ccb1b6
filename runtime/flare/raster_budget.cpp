// The budget split (raster_budget.h): bisection on the Lagrange multiplier μ of the budget.
#include "runtime/flare/raster_budget.h"

#include <algorithm>
#include <cmath>

namespace polyc::flare {

double total_cells(const std::vector<RasterDemand>& paths, const std::vector<int>& grids) {
  double total = 0;
  for (std::size_t k = 0; k < paths.size(); ++k) total += double(paths[k].wavelengths) * grids[k] * grids[k];
  return total;
}

std::vector<int> budget_grids(const std::vector<RasterDemand>& paths, double budget, int min_grid) {
  std::vector<int> full(paths.size()), floor(paths.size());
  for (std::size_t k = 0; k < paths.size(); ++k) {
    full[k] = std::max(1, paths[k].max_grid);
    floor[k] = std::min(full[k], std::max(1, min_grid));
  }
  if (!(budget > 0) || total_cells(paths, full) <= budget) return full;
  if (total_cells(paths, floor) >= budget) return floor;
  // Cells a side of path k for a multiplier μ: √n with n = √(flux / (μ λ)), clamped.
  auto grids_for = [&](double mu) {
    std::vector<int> g(paths.size());
    for (std::size_t k = 0; k < paths.size(); ++k) {
      const double f = std::max(paths[k].flux, 0.0);
      const double n = f > 0 ? std::sqrt(f / (mu * paths[k].wavelengths)) : 0.0;
      g[k] = std::clamp(static_cast<int>(std::min(std::floor(std::sqrt(n)), 1e9)), floor[k], full[k]);
    }
    return g;
  };
  // Larger μ, fewer cells; bisect in log μ (the fluxes may span hundreds of decades).
  double lo = -700, hi = 700;
  for (int it = 0; it < 100 && hi - lo > 1e-9; ++it) {
    const double mid = 0.5 * (lo + hi);
    (total_cells(paths, grids_for(std::exp(mid))) > budget ? lo : hi) = mid;
  }
  return grids_for(std::exp(hi));
}

} // namespace polyc::flare
