// The automatic choice of validity surfaces (clip_surfaces.h).
#include "tools/polyflare/clip_surfaces.h"

#include "compiler/optics/field_map.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace polyc::flare::tool {

ClipSurfaceChoice choose_clip_surfaces(const std::vector<paths::LightPath>& paths, const paths::ExpansionSetup& setup,
                                       int stop_surface, const Light& light, const ClipSurfaceOptions& o) {
  ClipSurfaceChoice c;
  std::size_t n = 0;
  for (const paths::LightPath& p : paths)
    for (const optics::Event& e : p.path.events) n = std::max(n, std::size_t(e.surface + 1));
  c.lost.assign(n, 0);
  paths::ExpansionSetup s = setup;
  s.validity = false, s.jacobian = false;
  const paths::VariableLayout& L = s.layout;
  const poly::Variable &vx = s.inputs[std::size_t(L.x)], &vy = s.inputs[std::size_t(L.y)];
  std::vector<double> in(s.inputs.size());
  for (std::size_t v = 0; v < in.size(); ++v) in[v] = s.inputs[v].offset; // λ, zoom at their centres
  const int g = std::max(2, o.grid);
  for (const paths::LightPath& p : paths) {
    if (!p.ghost) continue;
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i) {
        const double u = 2.0 * (i + 0.5) / g - 1, w = 2.0 * (j + 0.5) / g - 1;
        if (u * u + w * w > 1) continue; // the entrance disc
        in[std::size_t(L.x)] = vx.offset + vx.scale * u, in[std::size_t(L.y)] = vy.offset + vy.scale * w;
        const Light::EntranceRay r = light.ray_at(in[std::size_t(L.x)], in[std::size_t(L.y)]);
        optics::field_of_direction(s.plane.field_map, r.dx, r.dy, in[std::size_t(L.dx)], in[std::size_t(L.dy)]);
        ++c.traced;
        const paths::ExactOutputs e = paths::exact_outputs(p, s, in.data());
        const optics::TraceStatus& f = e.status.fatal;
        const int at = !f.ok() ? f.surface : o.apertures && !e.status.vignetted.ok() ? e.status.vignetted.surface : -1;
        if (at >= 0 && at != stop_surface && std::size_t(at) < n) ++c.lost[std::size_t(at)];
      }
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return c.lost[std::size_t(a)] > c.lost[std::size_t(b)]; });
  // Interface passes per ghost and surface, for the bound on the outputs.
  std::vector<std::vector<int>> passes;
  for (const paths::LightPath& p : paths) {
    if (!p.ghost) continue;
    std::vector<int> count(n, 0);
    for (const optics::Event& e : p.path.events)
      if (e.surface >= 0 && (e.kind == optics::EventKind::Refract || e.kind == optics::EventKind::Reflect))
        ++count[std::size_t(e.surface)];
    passes.push_back(std::move(count));
  }
  std::vector<int> outputs(passes.size(), 0);
  const int per_pass = o.apertures ? 4 : 3;
  for (int k : order) {
    if (int(c.surfaces.size()) >= o.max_surfaces || c.traced == 0 ||
        double(c.lost[std::size_t(k)]) < o.min_share * double(c.traced))
      break;
    bool fits = true;
    for (std::size_t g = 0; g < passes.size(); ++g)
      fits = fits && outputs[g] + per_pass * passes[g][std::size_t(k)] <= o.max_outputs;
    if (!fits) continue;
    for (std::size_t g = 0; g < passes.size(); ++g) outputs[g] += per_pass * passes[g][std::size_t(k)];
    c.surfaces.push_back(k);
  }
  return c;
}

std::string ClipSurfaceChoice::describe(int shown) const {
  std::string s = surfaces.empty() ? "no surface loses a noticeable share of rays" : "clipping at surfaces";
  char buf[64];
  for (std::size_t k = 0; k < surfaces.size() && int(k) < shown; ++k) {
    std::snprintf(buf, sizeof buf, " %d (%.1f %%)", surfaces[k] + 1,
                  100.0 * double(lost[std::size_t(surfaces[k])]) / double(std::max(traced, 1L)));
    s += buf;
  }
  return s + " of " + std::to_string(traced) + " exact rays over the ghosts";
}

} // namespace polyc::flare::tool
