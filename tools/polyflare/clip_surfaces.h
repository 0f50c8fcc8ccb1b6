// Which surfaces get validity outputs (polyflare --clip-surfaces auto): a Taylor series carries a
// ghost's light on past the surfaces where the exact ray is lost (it passes outside a clear
// semi-aperture, misses the surface, totally internally reflects), so the rasterizer clips at
// those surfaces (paths: ValidityValue; raster.cpp). Modelling every surface of every ghost costs
// expansion time and kernel outputs; the surfaces where an exact trace of the light's rays over
// each ghost's entrance disc loses a noticeable share *of that ghost's rays* are the ones that
// matter, and they differ from ghost to ghost: each path gets its own list. Only the rays the
// path's own polynomial lands on the film through the iris are traced: a margin can change the
// image only there (the pruning below keeps no other), and a path none of whose landing rays exact
// tracing loses is neither expanded again nor pruned.
#pragma once
#include "compiler/paths/expand.h"
#include "runtime/flare/light.h"
#include "runtime/flare/path_evaluator.h"

#include <map>
#include <string>
#include <vector>

namespace polyc::flare::tool {

struct ClipSurfaceOptions {
  int grid = 16;           // rays a side over the entrance disc, per path
  double min_share = 0.01; // a surface's first losses over the path's traced rays, to clip there
  // Per path, the lossiest surfaces while its validity outputs stay within this many (order,
  // domain, radicand per pass, and aperture with `apertures`; validity_outputs below).
  int max_outputs = kMaxMargins;
  // Count the rays that pass outside a clear semi-aperture as lost too (off: only those exact
  // tracing drops, a surface missed or TIR: --reference does not vignette at semi-apertures).
  bool apertures = false;
  int threads = 2; // paths traced in parallel
  // The landing test of the paths' polynomials (choose_clip_surfaces' `systems`): the circle
  // through the iris's corners at every stop pass, the film within 5 % of its size (mm).
  double iris_radius = 0, film_half_width = 18, film_half_height = 12;
  // With `systems`: the ghosts whose phantom light (Σ T of the rays their polynomials land and
  // exact tracing loses) is faintest get no surfaces while it sums to at most this share of all
  // ghosts' light on the film (the image path: of its own); their margins could change no more.
  double phantom_share = 0.005;
  // With `systems`: the landing test's grid (rays a side) and wavelengths over the band, as the
  // pruning's (the ghosts' images are small: a coarser grid misses the rays a margin cuts).
  int landing_grid = 24, wavelengths = 3;
};

struct PathClip {
  std::string name;
  std::vector<int> surfaces;    // 0-based, lossiest first
  std::vector<long> lost;       // per surface of the lens: this path's rays lost there (first loss)
  long rays = 0;                // grid rays over the path's entrance disc
  long traced = 0;              // rays traced exactly through this path (those its polynomial lands)
  double flux = 0, phantom = 0; // with systems: Σ T of its landing rays, and of those exact tracing loses
  int outputs = 0;              // validity outputs at the chosen surfaces (an upper bound)
};

struct ClipSurfaceChoice {
  std::vector<PathClip> paths;               // as the paths given
  std::vector<int> surfaces;                 // the union, most lost rays over all paths first
  std::vector<long> lost;                    // per surface: rays lost there over all paths
  long rays = 0, traced = 0;                 // grid rays, and those traced exactly, over all paths
  std::string describe(int shown = 8) const; // one line: the union, its shares, outputs per path
  // For driver::Options::validity_by_path: each path's own surfaces.
  std::map<std::string, std::vector<int>> by_path() const;
};

// Validity outputs the walk records for `path` at `surface` (walk.h WalkObserver::add_validity
// and its order values; an upper bound: an order value is left out where the light's position is
// unknown).
int validity_outputs(const paths::LightPath& path, int surface, bool apertures);

// For every path among `paths` (the stop excluded: the iris clips it already). With `systems`
// (the paths' polynomials, in the same order, without validity outputs) only the grid rays they
// land on the film through the iris are traced exactly; without, every ray of the grid.
ClipSurfaceChoice choose_clip_surfaces(const std::vector<paths::LightPath>& paths, const paths::ExpansionSetup& setup,
                                       int stop_surface, const Light& light, const ClipSurfaceOptions& options = {},
                                       const std::vector<poly::PolySystem>* systems = nullptr);

// The validity outputs of each path the choice clips, appended to its system (after T, where the
// walk puts them): the clipped paths alone expanded again with them (one shared expansion,
// paths::expand_all), the margins kept at max(`degree`, the path's own degree) (their series
// converge more slowly than the ray's, docs/flare.md), the other paths untouched. `setup` is the
// systems' (no validity outputs). Returns the clipped paths' count.
std::size_t add_validity_outputs(std::vector<poly::PolySystem>& systems, const std::vector<paths::LightPath>& paths,
                                 const LensSystem& lens, const paths::ExpansionSetup& setup,
                                 const ClipSurfaceChoice& choice, bool apertures, int degree, int threads);

// Pruning (after the expansion, before code generation): a validity output that cuts none of the
// rays the rest of its path lets through is compiled for nothing. On a grid of the light's rays
// over each path's entrance disc (the light's direction, `wavelengths` over the band), the rays
// that pass the iris circle at every stop pass and land on the film (within 5 % of its size) are
// covered greedily by the margins that cut most of the still uncut ones (or come near cutting
// them: `near_zero`); the others are dropped.
struct PruneOptions {
  int grid = 24, wavelengths = 3;
  double iris_radius = 0;                             // mm: the circle through the iris's corners
  double film_half_width = 18, film_half_height = 12; // mm
  int threads = 2;
  int max_kept = kMaxMargins; // per path, those that cut most first (what the binding takes)
  double near_zero = 0.05;    // a margin below this share of its range on the landing rays "cuts"
};
struct PruneReport {
  long kept = 0, dropped = 0; // validity outputs over all paths
  std::string describe() const;
};
PruneReport prune_validity_outputs(std::vector<poly::PolySystem>& systems, const paths::ExpansionSetup& setup,
                                   const Light& light, const PruneOptions& options);

} // namespace polyc::flare::tool
