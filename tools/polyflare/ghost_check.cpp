// Ghosts ranked by the rendering evaluator's own flux on the check grid (cheap), then the
// brightest traced exactly on the same rays (the costly part: tens of ghosts, a few hundred rays).
#include "tools/polyflare/ghost_check.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

namespace polyc::flare::tool {
namespace {

struct Landing {
  double flux = 0;
  int landed = 0;
  std::vector<std::uint8_t> through, valid; // per ray: through the iris at every pass; valid
};

Landing land(const PathEvaluator& e, std::size_t index, const GridRays& g, const GhostCheckOptions& c) {
  const FluxDegreeOptions& o = c.flux;
  const std::size_t n = g.x.size();
  std::vector<float> sx(n), sy(n), t(n), stops[2 * kMaxStopPasses];
  Landing l;
  l.valid.resize(n), l.through.resize(n);
  PathOutputs out{sx.data(), sy.data(), t.data(), {}, {}, l.valid.data()};
  const int passes = e.path(index).stop_passes;
  for (int s = 0; s < passes; ++s) {
    stops[2 * s].resize(n), stops[2 * s + 1].resize(n);
    out.stop_x[s] = stops[2 * s].data(), out.stop_y[s] = stops[2 * s + 1].data();
  }
  const int margins = e.path(index).margins; // validity clipping (--clip-surfaces), as the raster does
  std::vector<float> margin[kMaxMargins];
  for (int m = 0; m < margins; ++m) margin[m].resize(n), out.margin[m] = margin[m].data();
  e.evaluate(index, g.batch(), out);
  const double r2 = o.iris_radius * o.iris_radius;
  for (std::size_t r = 0; r < n; ++r) {
    if (!l.valid[r]) continue;
    bool through = true;
    for (int s = 0; s < passes && through; ++s)
      through = double(out.stop_x[s][r]) * out.stop_x[s][r] + double(out.stop_y[s][r]) * out.stop_y[s][r] <= r2;
    for (int m = 0; m < margins && through; ++m) through = margin[m][r] >= 0;
    l.through[r] = through;
    if (!through || !(std::abs(sx[r]) <= o.film_half_width && std::abs(sy[r]) <= o.film_half_height)) continue;
    l.flux += (c.transmittance ? std::max(0.0f, t[r]) : 1.0f) * g.irradiance[r];
    ++l.landed;
  }
  return l;
}

} // namespace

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
  // on the thread count. The first exception of any worker is rethrown here.
  auto parallel = [&](std::size_t count, auto&& body) {
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    std::vector<std::thread> pool;
    for (int t = 0; t < std::max(1, o.flux.threads); ++t)
      pool.emplace_back([&] {
        try {
          for (std::size_t k; (k = next++) < count;) body(k);
        } catch (...) {
          std::lock_guard lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          next = count;
        }
      });
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  };
  std::vector<std::pair<double, std::size_t>> ranked(ghosts.size()); // polynomial flux, ghost
  parallel(ghosts.size(), [&](std::size_t k) { ranked[k] = {land(rendered, ghosts[k], rays, o).flux, ghosts[k]}; });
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
    const Landing p = land(rendered, c.path, rays, o), e = land(exact, c.path, rays, o);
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
    s += "; where exact tracing loses most of the rays, the polynomial continues paths that do not exist there, "
         "and a higher degree helps only as far as it sends them off the film (docs/flare.md, \"Where the "
         "polynomial is poor\")";
  return s + "\n";
}

} // namespace polyc::flare::tool
