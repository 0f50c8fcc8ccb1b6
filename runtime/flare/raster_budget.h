// A bounded cost for the rasterized ghosts: when every path at its full grid would exceed a
// total cell budget (cells = Σ wavelengths × grid² over the paths), each path gets a grid by its
// share of the light. The error of a path's piecewise-affine image scales with its flux × the
// area of one cell (the iris clipping is exact at any grid), so minimizing Σ flux_p / n_p
// subject to Σ wavelengths_p · n_p = budget gives n_p ∝ √(flux_p / wavelengths_p) cells:
// bright ghosts keep fine grids, faint ones get coarse grids, never below a floor.
#pragma once
#include <cstdint>
#include <vector>

namespace polyc::flare {

struct RasterDemand {
  double flux = 0;     // the pilot's flux estimate (any unit; only ratios matter)
  int wavelengths = 1; // items of this path
  int max_grid = 1;    // cells a side it would get without a budget
};

// Cells a side per path: max_grid everywhere when that fits `budget` (or budget <= 0);
// otherwise n_p = clamp(√(flux_p / (μ wavelengths_p)), min_grid², max_grid²) with μ chosen so the
// total is the budget (or min_grid everywhere when even that exceeds it).
std::vector<int> budget_grids(const std::vector<RasterDemand>& paths, double budget, int min_grid);

// Σ wavelengths × grid² of a choice.
double total_cells(const std::vector<RasterDemand>& paths, const std::vector<int>& grids);

} // namespace polyc::flare
