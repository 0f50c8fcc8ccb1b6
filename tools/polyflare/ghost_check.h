// A cheap check of each bright ghost's polynomial against exact tracing before a render, so that
// a wrong image does not come without a word. On a small grid of entrance rays the film flux
// (as the per-ghost degree measures it, ghost_degree.h) of the evaluator that renders is compared
// with exact tracing's, for the ghosts that carry most of the polynomial's light. It also counts
// the rays the polynomial lets through the iris that exact tracing loses (a surface missed, total
// internal reflection): a Taylor series continues a path where it no longer exists, and no
// degree fixes that.
#pragma once
#include "compiler/paths/expand.h"
#include "tools/polyflare/ghost_degree.h"

#include <string>
#include <vector>

namespace polyc::flare::tool {

struct GhostCheckOptions {
  FluxDegreeOptions flux; // light, iris, film, threads; grid and wavelengths of the check
  double coverage = 0.9;  // check the brightest ghosts until they carry this share of the light
  std::size_t max_ghosts = 64;
  double tolerance = 0.1; // relative film-flux difference above which a ghost is reported
  int min_rays = 8;       // fewer rays on the film (either side): too few to judge
  // Weigh each ray by T (off: by irradiance alone, where exact tracing's T is not the rendered
  // one's, e.g. reflectances evaluated at render time).
  bool transmittance = true;
  bool clipped = false; // the rendered paths are validity-clipped (--clip-surfaces): the advice says so
};

struct GhostCheck {
  std::size_t path = 0;
  std::string name;
  double poly_flux = 0, exact_flux = 0; // Σ T · irradiance of the grid rays landing on the film
  int poly_rays = 0, exact_rays = 0;    // of them, rays that land
  int through = 0, lost = 0;            // through the iris for the polynomial; of those, lost exactly
  bool judged = false;                  // enough rays
  double error() const { return exact_flux > 0 ? poly_flux / exact_flux - 1 : (poly_flux > 0 ? 1e9 : 0); }
};

struct GhostCheckReport {
  std::vector<GhostCheck> checked; // brightest first
  double checked_share = 0;        // their share of the polynomial's film flux over all ghosts
  double poly_flux = 0, exact_flux = 0;
  double seconds = 0;
  std::size_t rays = 0; // per ghost
  int poor(double tolerance) const;
};

// `rendered` and `exact` index the same paths; `ghosts` are the indices to consider.
GhostCheckReport check_ghosts(const PathEvaluator& rendered, const PathEvaluator& exact,
                              const std::vector<std::size_t>& ghosts, const paths::ExpansionSetup& setup,
                              const GhostCheckOptions& options);

// Warning lines for the ghosts off by more than the tolerance (at most `lines`, then a count),
// with what to do; empty when every judged ghost is within it.
std::string format_ghost_check(const GhostCheckReport& report, const GhostCheckOptions& options, int lines = 8);

} // namespace polyc::flare::tool
