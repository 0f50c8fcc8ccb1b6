// The raster's cell budget: the split by flux (raster_budget.h) and a budgeted render's energy.
#include "runtime/flare/raster_budget.h"
#include "runtime/flare/renderer.h"
#include "synthetic_lens.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace polyc::flare;
using namespace polyc::flare::test;

TEST_CASE("Raster budget: under budget every path keeps its grid", "[raster]") {
  const std::vector<RasterDemand> paths = {{1.0, 8, 128}, {1e-6, 8, 128}, {0.0, 1, 64}};
  const std::vector<int> g = budget_grids(paths, 8 * 128 * 128 * 2 + 64 * 64, 16);
  CHECK(g == std::vector<int>{128, 128, 64});
  CHECK(budget_grids(paths, 0.0, 16) == g); // 0: no budget
}

TEST_CASE("Raster budget: over budget the cells follow the square root of the flux", "[raster]") {
  // Path 1 is 256× brighter than path 2: √256 = 16× the cells, 4× the cells a side.
  const std::vector<RasterDemand> paths = {{256.0, 8, 256}, {1.0, 8, 256}, {0.0, 8, 256}, {1e-30, 1, 256}};
  const double budget = 8.0 * (128 * 128 + 32 * 32 + 16 * 16) + 16 * 16;
  const std::vector<int> g = budget_grids(paths, budget, 16);
  CHECK(total_cells(paths, g) <= budget);
  CHECK(total_cells(paths, g) > 0.9 * budget); // the budget is used, not wasted
  CHECK(g[0] == Approx(4.0 * g[1]).margin(4));
  CHECK(g[0] >= 120);
  CHECK(g[2] == 16); // no light: the floor
  CHECK(g[3] == 16);
  // A budget below the floors: every path at the floor (the floor is never broken).
  CHECK(budget_grids(paths, 100.0, 16) == std::vector<int>{16, 16, 16, 16});
  // Fluxes hundreds of decades apart neither overflow nor starve the bright one.
  const std::vector<RasterDemand> wide = {{1e200, 8, 128}, {1e-200, 8, 128}};
  const std::vector<int> w = budget_grids(wide, 8.0 * (100 * 100 + 16 * 16), 16);
  CHECK(w[0] == 100);
  CHECK(w[1] == 16);
}

TEST_CASE("Raster budget: a budgeted render keeps each ghost's energy and reports its grid", "[raster]") {
  std::vector<LinearPath> ghosts;
  for (int k = 0; k < 6; ++k) {
    LinearPath p = simple_ghost(("ghost_" + std::to_string(k + 1) + "_" + std::to_string(k + 2)).c_str());
    p.t0 = 0.01 * std::pow(10.0, -k); // one decade apart
    p.m = -0.3 - 0.1 * k;
    p.info.uses_wavelength = k % 2 == 0;
    p.chroma = 0.01;
    ghosts.push_back(p);
  }
  SyntheticLens lens(ghosts);
  RenderSettings s;
  s.film.width = 240, s.film.height = 160, s.film.sensor_width_mm = 36.0;
  s.iris = Iris(10.0, 6, 0.0);
  s.method = RenderSettings::Method::Raster;
  s.raster_grid = 64;
  s.raster_wavelengths = 4;
  s.threads = 2;
  Light light;
  light.dx = 0.03, light.dy = -0.02;
  light.spectrum = Spectrum::blackbody(6504);
  const std::vector<std::size_t> all = {0, 1, 2, 3, 4, 5};
  s.raster_budget = 0;
  const RenderResult full = FlareRenderer(lens, s).render(all, light);
  s.raster_budget = 20000; // full grids would be (3 × 4 + 3) × 64² = 61 440 cells
  s.raster_min_grid = 8;
  const RenderResult coarse = FlareRenderer(lens, s).render(all, light);
  REQUIRE(coarse.paths.size() == 6);
  double cells = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    const PathStats& a = full.paths[k];
    const PathStats& b = coarse.paths[k];
    CHECK(a.raster_grid == 64);
    CHECK(b.raster_grid >= 8);
    CHECK(b.raster_grid < 64);
    if (k > 0) CHECK(b.raster_grid <= coarse.paths[k - 1].raster_grid + (k % 2 == 1 ? 2 : 0));
    // The raster's flux does not depend on the grid (the iris clips each cell exactly).
    CHECK(b.flux == Approx(a.flux).epsilon(1e-4));
    cells += (ghosts[k].info.uses_wavelength ? 4.0 : 1.0) * b.raster_grid * b.raster_grid;
  }
  CHECK(cells <= 20000);
  CHECK(coarse.rays < full.rays / 2);
  CHECK(coarse.total_flux() == Approx(full.total_flux()).epsilon(1e-4));
}
