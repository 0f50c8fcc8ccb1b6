// Fitting every compiled path of a lens: each PolySystem the paths stage built (image path,
// ghosts) is matched to its light path by name, sampled with the exact tracer, fitted, and its
// measured accuracy (Taylor and fitted, on the same test rays) recorded — what `polyc fit`,
// `polyc compile --fit` and `polyc stats --fit` report.
#pragma once
#include "compiler/fit/path_fit.h"
#include "frontend/lens_system.h"

#include <optional>
#include <string>
#include <vector>

namespace polyc::fit {

// The Taylor-vs-fit comparison of one compiled path: what the fit was measured against. The
// compiled system's own figures travel in its PolySystem::accuracy.
struct PathAccuracy {
  std::string path;
  std::string method = "taylor";    // what the compiled system is: taylor, lsq, minimax
  bool fitted = false;              // false: the Taylor system was kept (note says why)
  Accuracy taylor, fitted_accuracy; // on the same test rays
  std::size_t taylor_flops = 0, fitted_flops = 0;
  double seconds = 0;
  std::string note;
};

struct LensFitOptions {
  PathFitOptions path;     // rays, seed, domain, fit options (path.fit.norm: lsq | minimax)
  bool fit = true;         // false: only measure the Taylor systems
  bool keep_better = true; // keep Taylor where the fit measures worse on the test rays
  bool ghosts = true;      // false: fit the image path only, measure the ghosts' Taylor systems
  // Paths that are only measured (not fitted) sample their test rays with these options (test,
  // seed, domain); unset: `path`'s. A small test count and max_candidates keep measuring cheap.
  std::optional<PathFitOptions> measure;
  bool measure_ghosts = true; // false: ghosts that are not fitted stay "not measured"
  // ... and so do they when there are more than this many systems (a lens with hundreds of
  // ghosts would take minutes).
  std::size_t measure_ghosts_max_paths = std::size_t(-1);
};

// Fits (or measures) `systems` in place and sets each one's `accuracy` (method and its figures on
// the test rays). Paths whose domain yields too few rays keep their Taylor system, with the reason
// in the note, and are marked not measured; a system whose name matches no path of the lens or
// whose inputs differ from the scene's throws std::invalid_argument.
std::vector<PathAccuracy> fit_lens_systems(const LensSystem& lens, const Scene& scene,
                                           std::vector<poly::PolySystem>& systems, const LensFitOptions& options);

// The accuracy table, one line per system from its metadata: method, max and RMS sensor-position
// error in µm, test rays ("-" when not measured), FLOPs. With `comparison` (fit_lens_systems'
// report for the same systems) also the Taylor figures on the same rays, the time and the notes.
std::string format_accuracy(const std::vector<poly::PolySystem>& systems,
                            const std::vector<PathAccuracy>& comparison = {});

} // namespace polyc::fit
