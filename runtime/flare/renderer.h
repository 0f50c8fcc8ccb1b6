// The flare renderer: stratified entrance-pupil × wavelength samples per light path, evaluated
// in batches, iris-tested at every stop pass, weighted by transmittance and splatted with a
// density correction, on all cores, deterministically for a seed.
#pragma once
#include "runtime/flare/film.h"
#include "runtime/flare/iris.h"
#include "runtime/flare/light.h"
#include "runtime/flare/path_evaluator.h"
#include "runtime/flare/progress.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace polyc::flare {

class WorkerPool;
class PupilDensity;

struct RenderSettings {
  // Random: stratified Monte Carlo samples splatted with a filter (the paper's method).
  // Raster: a regular grid of rays per path and wavelength whose cells are drawn as polygons
  // with exact area coverage, clipped exactly by the iris (raster.h): noise-free, seed-free.
  enum class Method { Random, Raster };
  Method method = Method::Random;
  int raster_grid = 128;          // cells per side of the sampling rectangle
  int raster_wavelengths = 8;     // equal-energy wavelengths per path with a λ input
  double raster_refine_px = 1024; // cells larger than this on the film (pixels²), or folded, are subdivided
  int raster_max_refine = 8;      // ... into at most this many sub-cells a side
  // Adaptive grid: a path whose pilot image spans E pixels gets about E / raster_cell_px cells a
  // side (at least 8, at most raster_grid); 0 keeps raster_grid everywhere.
  double raster_cell_px = 0;
  // Bounded cost (raster_budget.h): when Σ wavelengths × grid² over the paths exceeds this many
  // cells, each path's grid shrinks by its share of the pilot flux, to no fewer than
  // raster_min_grid cells a side; 0: no budget.
  double raster_budget = 3e6; // just above the tessar's 21 ghosts × 8 λ × 128²
  int raster_min_grid = 8;    // 16 was 12 % less accurate on the anamorphic (docs/BENCHMARKS.md)
  // Coarse film: a path and wavelength whose cells are on average at least this many pixels a
  // side on the film, and whose brightest pixel (times the path's wavelength count) stays below
  // raster_coarse_peak × the light's illuminance, is drawn into a film of 2× coarser pixels (at
  // least twice this: 4×), added back by an energy-conserving tent; the coverage cost falls with
  // the pixel count, and such large cells are smooth (their edges blur by about the coarse
  // pixel). The default peak, 1e-5, is about one 8-bit step of the preview at the default key,
  // so the blur stays below what the preview can show. 0 px: every item at full resolution;
  // a peak of 1 or more: every item by its cell size alone.
  double raster_coarse_px = 8;
  double raster_coarse_peak = 1e-5;
  // Dim-ghost culling: a path and wavelength whose brightest pixel (times the path's wavelength
  // count) stays below this fraction of the light's illuminance is not drawn (its flux still
  // counts in PathStats). 0: every item is drawn.
  double raster_cull = 0;
  // Shared edges: the unclipped, unfolded quads of a grid are drawn as their grid's edges, each
  // once with the difference of its two cells' densities (half the edges of one polygon per
  // cell; the same image up to rounding). false: every cell is its own polygon.
  bool raster_shared_edges = true;
  FilmGeometry film;
  Filter filter;
  Iris iris{10.0};
  // Rays per path, drawn in the path's sampling rectangle (before any test); the
  // stratification rounds this up to a full nx × ny grid of pupil samples.
  std::uint64_t samples = 1u << 18;
  std::uint64_t seed = 1;
  int threads = 0; // 0: all hardware threads
  ProgressBar::Mode progress = ProgressBar::Mode::Never;
  // Pilot pass: a coarse grid over the entrance disc finds the rectangle of rays that pass the
  // iris; samples go there instead of over the whole disc (margin: 1.5 grid cells).
  bool fit_domain = true;
  int pilot_grid = 48;
  std::uint32_t tile = 1024; // rays per work item; each tile has its own random stream
  // Paths with a wavelength input trace each pupil sample at this many wavelengths, one per
  // equal-energy part of the spectrum ("hero wavelengths"): `samples` counts rays, so the cost
  // is the same, with far less colour noise than one random wavelength per pupil point.
  std::uint32_t wavelengths_per_sample = 4;
  // Adaptive reconstruction: widen each splat to the sensor area its pupil stratum maps to
  // (from the path's Jacobian on a coarse grid), between filter.radius and max_filter_radius.
  bool adaptive_filter = true;
  double max_filter_radius = 16.0; // wide splats go to coarse levels (SplatPyramid): cheap
  // Importance sampling of the pupil ∝ each cell's sensor footprint (PupilDensity), so samples
  // land evenly on the sensor; off: uniform over the sampling rectangle.
  bool importance = true;
  // When set, every path samples this disc instead of its evaluator's expansion disc (e.g. the
  // front aperture projected along the light, to catch ghosts that enter outside the pupil).
  std::optional<EntranceDisc> entrance;
};

struct PathStats {
  std::size_t path = 0; // index in the evaluator
  std::string name;
  std::uint64_t samples = 0;                                 // drawn in the sampling rectangle
  std::uint64_t rays = 0;                                    // inside the entrance disc: evaluated
  std::uint64_t through = 0;                                 // valid and inside the iris at every pass
  std::uint64_t passed = 0;                                  // ... and landing on the film
  double flux = 0.0;                                         // luminous flux on the film, lux·mm² (µlm)
  double pilot_flux = 0.0;                                   // the pilot grid's estimate of the same
  double rect_x0 = 0, rect_y0 = 0, rect_x1 = 0, rect_y1 = 0; // sampling rectangle, mm
  // The pilot's rays landing near the film span this box, mm (empty: x0 > x1).
  double film_x0 = INFINITY, film_y0 = INFINITY, film_x1 = -INFINITY, film_y1 = -INFINITY;
  int raster_grid = 0; // raster: cells a side of its grid (before refinement); 0: not rasterized
  // The pilot's spectral spread: the largest film distance between a ray at the band's two ends
  // (mm), and the largest relative deviation of one wavelength's flux from their mean.
  double dispersion_mm = 0, flux_spread = 0;
  int raster_wavelengths = 0; // raster: wavelengths (items) of the path
  int culled = 0;             // raster: of those, not drawn (RenderSettings::raster_cull)
};

struct RenderResult {
  Image image; // linear Rec.709 RGB; luminance = sensor illuminance in lux
  std::vector<PathStats> paths;
  std::uint64_t rays = 0; // entrance samples evaluated (inside the disc), all paths
  double seconds = 0.0;
  // Raster: process CPU seconds (all threads) of its stages: the pilot, the grids (evaluation,
  // clipping), the drawing into the coverage film, and its resolve (with the coarse films).
  struct RasterCpu {
    double pilot = 0, grids = 0, draw = 0, resolve = 0;
  } raster_cpu;
  double total_flux() const;
};

class FlareRenderer {
public:
  FlareRenderer(const PathEvaluator& lens, RenderSettings settings);
  ~FlareRenderer();

  // Pilot pass only: per path the sampling rectangle and the flux estimate (for top-K).
  std::vector<PathStats> survey(const std::vector<std::size_t>& paths, const Light& light);
  RenderResult render(const std::vector<std::size_t>& paths, const Light& light);

  const RenderSettings& settings() const { return settings_; }

private:
  struct Scratch;
  PathStats pilot(std::size_t path, const Light& light, Scratch& scratch) const;
  PupilDensity pupil_density(std::size_t path, const PathStats& st, const Light& light, Scratch& scratch) const;

  const PathEvaluator& lens_;
  RenderSettings settings_;
  std::unique_ptr<WorkerPool> pool_;
  std::vector<std::unique_ptr<Scratch>> scratch_; // one per worker
};

// Indices of the `k` paths with the largest pilot flux, in evaluator order.
std::vector<std::size_t> brightest_paths(const std::vector<PathStats>& survey, std::size_t k);

} // namespace polyc::flare
