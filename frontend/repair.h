// `--repair`: semi-apertures a prescription gives larger than its geometry allows (a sphere's
// rim beyond |R|, often an asphere of the patent written as a sphere; neighbours that cross
// at their rims) are clamped to what the geometry allows, with one warning per change naming
// the surface, its old and its new value. The one repair routine of every front end (the .fx
// importer always repairs crossing housing radii; the others only when asked).
#pragma once

#include "frontend/diagnostics.h"
#include "frontend/lens_system.h"
#include "frontend/validate.h"

namespace polyc::frontend {

// The largest height at which the surface exists: |R| / sqrt(1 + k) (infinite for flats,
// paraboloids and hyperboloids).
double profile_height_limit(const Surface& s);

// Clamp every semi-aperture beyond profile_height_limit() to below it (0.01 mm steps), then
// shrink each pair of neighbours that cross inside their semi-apertures to the height where
// they meet (validate.h overlap_free_height). `what` names the semi-apertures in messages
// ("housing radii" for .fx tables).
void repair_apertures(LensSystem& lens, const SourceMap& map, DiagnosticEngine& diag,
                      const char* what = "semi-apertures");

// Only the second step (what the .fx importer always does).
void repair_crossings(LensSystem& lens, const SourceMap& map, DiagnosticEngine& diag,
                      const char* what = "semi-apertures");

} // namespace polyc::frontend
