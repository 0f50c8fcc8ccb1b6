// Clamping semi-apertures to the geometry (see repair.h).
#include "frontend/repair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace polyc::frontend {
namespace {

// Where a warning about surface i goes: its semi-aperture field, else the surface.
SourceLoc aperture_loc(const LensSystem& lens, const SourceMap& map, size_t i) {
  if (i < map.surfaces.size() && map.surfaces[i].semi_aperture.line > 0) return map.surfaces[i].semi_aperture;
  return lens.surfaces[i].loc;
}

SourceLoc thickness_loc(const LensSystem& lens, const SourceMap& map, size_t i) {
  if (i < map.surfaces.size() && map.surfaces[i].thickness.line > 0) return map.surfaces[i].thickness;
  return lens.surfaces[i].loc;
}

} // namespace

double profile_height_limit(const Surface& s) {
  if (s.shape == SurfaceShape::Flat || s.radius == 0) return INFINITY;
  const double k = s.shape == SurfaceShape::Asphere ? s.asphere.conic : 0.0;
  if (1 + k <= 0) return INFINITY;
  return std::abs(s.radius) / std::sqrt(1 + k);
}

void repair_crossings(LensSystem& lens, const SourceMap& map, DiagnosticEngine& diag, const char* what) {
  for (size_t i = 0; i + 1 < lens.surfaces.size(); ++i) {
    Surface& a = lens.surfaces[i];
    Surface& b = lens.surfaces[i + 1];
    if (!(a.semi_aperture > 0 && b.semi_aperture > 0)) continue;
    bool crosses = false;
    for (int z = 0; z < lens.zoom_count(); ++z)
      if (a.thickness_at(z) >= 0 && minimum_gap(lens, int(i), z) < 0) crosses = true;
    if (!crosses) continue;
    const double h = overlap_free_height(lens, int(i));
    if (!(h > 0)) continue; // validate() reports it
    const double old_a = a.semi_aperture, old_b = b.semi_aperture;
    a.semi_aperture = std::min(a.semi_aperture, h);
    b.semi_aperture = std::min(b.semi_aperture, h);
    const SourceLoc l = thickness_loc(lens, map, i);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "surfaces %zu and %zu cross at their %s (%g and %g mm); %s reduced to %g mm, where they meet", i + 1,
                  i + 2, what, old_a, old_b, what, h);
    diag.warning(l.line, l.column, buf);
  }
}

void repair_apertures(LensSystem& lens, const SourceMap& map, DiagnosticEngine& diag, const char* what) {
  for (size_t i = 0; i < lens.surfaces.size(); ++i) {
    Surface& s = lens.surfaces[i];
    const double limit = profile_height_limit(s);
    if (!std::isfinite(limit) || !(s.semi_aperture > limit * (1 + 1e-12))) continue;
    // The largest 0.01 mm step strictly inside the profile: the rim stays a real surface point.
    double h = std::floor(limit * 100) / 100;
    if (h >= limit) h -= 0.01;
    if (!(h > 0)) h = 0.5 * limit;
    const SourceLoc l = aperture_loc(lens, map, i);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "surface %zu: semi-aperture %g mm is larger than the surface can be (|radius| %g mm); "
                  "reduced to %g mm (--repair)",
                  i + 1, s.semi_aperture, limit, h);
    s.semi_aperture = h;
    diag.warning(l.line, l.column, buf);
  }
  repair_crossings(lens, map, diag, what);
}

} // namespace polyc::frontend
