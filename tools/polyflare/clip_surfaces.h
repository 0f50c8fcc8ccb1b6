// Which surfaces get validity outputs (polyflare --clip-surfaces auto): a Taylor series carries a
// ghost's light on past the surfaces where the exact ray is lost (it passes outside a clear
// semi-aperture, misses the surface, totally internally reflects), so the rasterizer clips at
// those surfaces (paths: ValidityValue; raster.cpp). Modelling every surface of every ghost costs
// expansion time and kernel outputs; the surfaces where an exact trace of the light's rays over
// each ghost's entrance disc loses a noticeable share are the ones that matter.
#pragma once
#include "compiler/paths/expand.h"
#include "runtime/flare/light.h"
#include "runtime/flare/path_evaluator.h"

#include <string>
#include <vector>

namespace polyc::flare::tool {

struct ClipSurfaceOptions {
  int grid = 16;           // rays a side over the entrance disc, per ghost
  double min_share = 0.01; // a surface's lost rays over all traced rays (all ghosts) to clip there
  int max_surfaces = 6;    // the lossiest ones (each ghost meets a surface up to 3 times)
  // ... and no more than keep every ghost within this many validity outputs (at most 3 per pass:
  // order, domain, radicand; 4 with apertures).
  int max_outputs = kMaxMargins;
  // Count the rays that pass outside a clear semi-aperture as lost too (off: only those exact
  // tracing drops, a surface missed or TIR: --reference does not vignette at semi-apertures).
  bool apertures = false;
};

struct ClipSurfaceChoice {
  std::vector<int> surfaces;                 // 0-based, lossiest first
  std::vector<long> lost;                    // per surface of the lens: rays lost there (first loss)
  long traced = 0;                           // rays traced over all ghosts
  std::string describe(int shown = 8) const; // one line: the surfaces chosen and their shares
};

// Over the ghost paths among `paths` (the stop excluded: the iris clips it already).
ClipSurfaceChoice choose_clip_surfaces(const std::vector<paths::LightPath>& paths, const paths::ExpansionSetup& setup,
                                       int stop_surface, const Light& light, const ClipSurfaceOptions& options = {});

} // namespace polyc::flare::tool
