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
  // Measuring only: candidate rays traced for this path, and why it is not measured (if it is not).
  std::size_t candidates = 0;
  enum class Unmeasured { No, Skipped, TooFewRays, Budget } unmeasured = Unmeasured::No;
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
  // The cost of measuring, bounded: candidate rays traced for all paths that are only measured,
  // together, in the systems' order (image path first); 0: unlimited. A path that would need more
  // than what is left stays "not measured", and so do the paths after the budget is spent.
  std::size_t measure_budget = 0;
};


// Fits (or measures) `systems` in place and sets each one's `accuracy` (method and its figures on
// the test rays). Paths whose domain yields too few rays keep their Taylor system, with the reason
// in the note, and are marked not measured; a system whose name matches no path of the lens or
// whose inputs differ from the scene's throws std::invalid_argument.
std::vector<PathAccuracy> fit_lens_systems(const LensSystem& lens, const Scene& scene,
                                           std::vector<poly::PolySystem>& systems, const LensFitOptions& options);

// What measuring cost and left out, over one fit_lens_systems report: one line, e.g.
// "# measured 13 of 37 paths (1 fitted); not measured: 20 whose domains pass too few rays,
// 4 beyond the measuring budget (1000000 candidate rays; 998400 traced)".
struct MeasureSummary {
  std::size_t paths = 0, measured = 0, fitted = 0;
  std::size_t skipped = 0;     // not measured by choice (--measure image/none, more paths than auto takes)
  std::size_t too_few = 0;     // domains that pass too few rays (the per-path cap, or stopped early)
  std::size_t over_budget = 0; // not measured because the budget ran out
  std::size_t candidates = 0;  // traced for the measured-only paths
};
MeasureSummary summarize(const std::vector<PathAccuracy>& report);
std::string format_summary(const MeasureSummary& summary, std::size_t budget);

// The accuracy table, one line per system from its metadata: method, max and RMS sensor-position
// error in µm, test rays ("-" when not measured), FLOPs. With `comparison` (fit_lens_systems'
// report for the same systems) also the Taylor figures on the same rays, the time and the notes.
std::string format_accuracy(const std::vector<poly::PolySystem>& systems,
                            const std::vector<PathAccuracy>& comparison = {});

} // namespace polyc::fit
