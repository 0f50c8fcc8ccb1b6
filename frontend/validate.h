// Semantic checks shared by the DSL and every importer: geometry (semi-apertures, surfaces
// that overlap at their rim, semi-aperture beyond a sphere), exactly one stop, media, zoom
// lists and the scene. Reports into a DiagnosticEngine with the best location known.
#pragma once

#include "frontend/diagnostics.h"
#include "frontend/lens_system.h"

#include <vector>

namespace polyc::frontend {

// Where each field of a surface was written (line 0 = unknown: falls back to Surface::loc).
struct SurfaceFieldLocs {
  SourceLoc radius, thickness, medium, semi_aperture;
};
struct SourceMap {
  SourceLoc lens;                         // the `lens` keyword / first line of a table
  std::vector<SurfaceFieldLocs> surfaces; // parallel to LensSystem::surfaces (may be shorter)
  SourceLoc scene_zoom, scene_band, scene_degree;
};

// Checks `file` and sets lens.stop_index. Errors and warnings go to `diag`; every check runs,
// so one run lists every error. `hint_repair`: the messages that --repair would fix say so.
void validate(LensFile& file, const SourceMap& map, DiagnosticEngine& diag, bool hint_repair = true);

// For code that builds a LensSystem itself: validate using Surface::loc only; throws
// DiagnosticError on errors. Returns the warnings.
std::vector<std::string> validate_lens_file(LensFile& file);

// The smallest axial distance between surface i and i+1 over the height both share
// (edge thickness at the rim when the surfaces bulge apart), at a zoom position.
double minimum_gap(const LensSystem& lens, int i, int zoom, double* at_height = nullptr);

// The largest height h (≤ the smaller semi-aperture of surfaces i and i+1) up to which the two
// surfaces do not cross at any zoom position, rounded down to 0.01 mm.
double overlap_free_height(const LensSystem& lens, int i);

} // namespace polyc::frontend
