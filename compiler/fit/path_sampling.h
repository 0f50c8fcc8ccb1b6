// Training and test rays for a light path: candidates drawn uniformly over the path's input domain
// (pupil or vertex positions × the field of the sensor frame, λ and zoom over their ranges), kept
// only when the exact tracer gets them through every surface and every semi-aperture — the
// physically plausible region the fitted polynomial has to be right on.
#pragma once
#include "compiler/fit/samples.h"
#include "compiler/paths/expand.h"

#include <cstdint>

namespace polyc::fit {

enum class FieldShape {
  Box,  // |dx| ≤ max_dx, |dy| ≤ max_dy: the directions that reach the sensor frame
  Disc, // dx² + dy² ≤ max_dx² + max_dy²: the disc through the frame's corners
};

struct DomainOptions {
  // Positions are drawn over ±margin × the normalized entrance radius: real rays through the rim
  // of the stop land beyond the paraxial pupil (pupil aberration); the semi-apertures decide.
  double position_margin = 1.25;
  FieldShape field = FieldShape::Box;
  double field_scale = 1.0;    // share of the field (1: the whole frame)
  double pupil_scale = 1.0;    // share of the position range (1: every ray that passes)
  bool keep_vignetted = false; // true: keep rays that are vignetted but traced (never missed/TIR)
  int threads = 1;
  std::size_t max_candidates = 50'000'000; // give up (with an error) beyond this many draws
  // Give up as soon as the domain's pass rate is clearly too low to find the rays within
  // max_candidates (3 standard deviations below the rate needed, after 8 chunks), instead of
  // drawing them all: a ghost whose domain passes almost nothing costs a few chunks.
  bool stop_early = false;
  // An outside limit (a budget shared by several paths), not a property of the domain: sampling
  // throws once this many candidates are drawn, or (stop_early) once the pass rate shows it would
  // not find the rays within it, leaving the rest of the budget to other paths.
  std::size_t budget = std::size_t(-1);
};

struct SamplingStats {
  std::size_t candidates = 0, accepted = 0, vignetted = 0, failed = 0, outside = 0;
  double seconds = 0;
  bool over_budget = false; // gave up because of DomainOptions::budget, not of the domain
};

// `count` rays of `path` that pass, deterministic for (seed, domain) whatever the thread count
// (so are the stats: candidates are counted chunk by chunk up to the one that completes the set).
// Output columns are paths::output_names(setup, path.stop_passes). Throws FitError when the
// domain yields no or too few passing rays within max_candidates (or, with stop_early, clearly
// will not); `stats` is set in either case.
SampleSet sample_path(const paths::LightPath& path, const paths::ExpansionSetup& setup, std::size_t count,
                      std::uint64_t seed, const DomainOptions& domain = {}, SamplingStats* stats = nullptr);

} // namespace polyc::fit
