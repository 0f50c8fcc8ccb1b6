// Ghosts ranked by the rendering evaluator's own flux on the check grid (cheap), then the
// brightest traced exactly on the same rays (the costly part: tens of ghosts, a few hundred rays).
#include "tools/polyflare/ghost_check.h"

#include "runtime/flare/worker_pool.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace polyc::flare::tool {
int GhostCheckReport::poor(double tolerance) const {
  return int(std::count_if(checked.begin(), checked.end(),
                           [&](const GhostCheck& c) { return c.judged && std::abs(c.error()) > tolerance; }));
}

GhostCheckReport check_ghosts(const PathEvaluator& rendered, const PathEvaluator& exact,
                              const std::vector<std::size_t>& ghosts, const paths::ExpansionSetup& setup,
                              const GhostCheckOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  GhostCheckReport report;
  if (ghosts.empty()) return report;
  const GridRays rays = grid_rays(rendered.entrance(ghosts.front()), setup, o.flux);
  report.rays = rays.x.size();
  // Items in parallel (o.flux.threads); each writes its own slot, so the result does not depend
  // on the thread count. The first exception of any item is rethrown here.
  WorkerPool pool(std::max(1, o.flux.threads));
  const auto parallel = [&](std::size_t count, auto&& body) { pool.run(count, [&](std::size_t k, int) { body(k); }); };
  std::vector<std::pair<double, std::size_t>> ranked(ghosts.size()); // polynomial flux, ghost
  parallel(ghosts.size(), [&](std::size_t k) {
    ranked[k] = {land_grid(rendered, ghosts[k], rays, o.flux, o.transmittance).flux, ghosts[k]};
  });
  double total = 0;
  for (const auto& r : ranked) total += r.first;
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double covered = 0;
  for (const auto& [f, g] : ranked) {
    if (report.checked.size() >= o.max_ghosts || !(f > 0) || (total > 0 && covered >= o.coverage * total)) break;
    covered += f;
    GhostCheck c;
    c.path = g;
    c.name = rendered.path(g).name;
    report.checked.push_back(c);
  }
  parallel(report.checked.size(), [&](std::size_t k) {
    GhostCheck& c = report.checked[k];
    const GridLanding p = land_grid(rendered, c.path, rays, o.flux, o.transmittance),
                      e = land_grid(exact, c.path, rays, o.flux, o.transmittance);
    c.poly_flux = p.flux, c.exact_flux = e.flux, c.poly_rays = p.landed, c.exact_rays = e.landed;
    for (std::size_t r = 0; r < rays.x.size(); ++r) c.through += p.through[r], c.lost += p.through[r] && !e.valid[r];
    c.judged = std::max(c.poly_rays, c.exact_rays) >= o.min_rays;
  });
  for (const GhostCheck& c : report.checked) report.poly_flux += c.poly_flux, report.exact_flux += c.exact_flux;
  report.checked_share = total > 0 ? covered / total : 0;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string format_ghost_check(const GhostCheckReport& r, const GhostCheckOptions& o, int lines) {
  const int poor = r.poor(o.tolerance);
  if (poor == 0) return {};
  char buf[512];
  std::string s;
  std::snprintf(buf, sizeof buf,
                "polyflare: warning: %d of the %zu brightest ghosts (%.0f %% of the light) put more than %.0f %% more "
                "or less light on the film than exact tracing (a check on %zu rays each; all checked together: "
                "%.3g x exact; %.2f s)\n",
                poor, r.checked.size(), 100 * r.checked_share, 100 * o.tolerance, r.rays,
                r.exact_flux > 0 ? r.poly_flux / r.exact_flux : 0.0, r.seconds);
  s += buf;
  int shown = 0, lost_dominated = 0;
  for (const GhostCheck& c : r.checked) {
    if (!c.judged || !(std::abs(c.error()) > o.tolerance)) continue;
    const double lost = c.through > 0 ? double(c.lost) / c.through : 0;
    lost_dominated += lost > 0.5;
    if (shown++ >= lines) continue;
    std::snprintf(buf, sizeof buf, "  %-12s film flux %+.0f %% vs exact (%d / %d rays land)%s\n", c.name.c_str(),
                  100 * std::min(c.error(), 99.99), c.poly_rays, c.exact_rays,
                  lost > 0.05 ? (", " + std::to_string(int(std::lround(100 * lost))) +
                                 " % of its rays through the iris are lost by exact tracing (a surface missed or total "
                                 "internal reflection)")
                                    .c_str()
                              : "");
    s += buf;
  }
  if (shown > lines) s += "  ... and " + std::to_string(shown - lines) + " more\n";
  s += "polyflare: raise the degree (--max-degree 7 chooses per ghost), fit (--fit), or trace exactly "
       "(--reference)";
  if (lost_dominated > 0)
    s += std::string("; where exact tracing loses most of the rays, the polynomial continues paths that do not exist "
                     "there, and a higher degree helps only as far as it sends them off the film: ") +
         (o.clipped ? "validity clipping (--clip-surfaces) cuts them only as far as its margins' series follow "
                      "the real losses"
                    : "clip them with --clip-surfaces auto (the default but with --fit)") +
         " (docs/flare.md, \"Where the polynomial is poor\")";
  return s + "\n";
}

} // namespace polyc::flare::tool
