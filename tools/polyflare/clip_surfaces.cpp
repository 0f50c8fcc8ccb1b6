// The automatic choice of validity surfaces, per path (clip_surfaces.h).
#include "tools/polyflare/clip_surfaces.h"

#include "compiler/optics/field_map.h"
#include "compiler/passes/prune.h"
#include "polyc/polyc.h"
#include "runtime/flare/path_binding.h"
#include "runtime/flare/worker_pool.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace polyc::flare::tool {

int validity_outputs(const paths::LightPath& path, int surface, bool apertures) {
  int n = 0;
  for (const optics::Event& e : path.path.events) {
    if (e.surface != surface || (e.kind != optics::EventKind::Refract && e.kind != optics::EventKind::Reflect))
      continue;
    ++n; // order
    if (apertures && e.semi_aperture > 0.0) ++n;
    const optics::SurfaceGeometry g = optics::geometry_of(e);
    if (g.curvature != 0.0 && g.kappa == 1.0) ++n; // domain
    if (e.kind == optics::EventKind::Refract && e.before != e.after &&
        optics::index_of(e.before, 550.0) > optics::index_of(e.after, 550.0))
      ++n; // radicand
  }
  return n;
}

namespace {

// Calls visit(in) for each ray of a grid × grid raster over the entrance disc of the setup's
// normalized domain: `in` holds the path's inputs, the position, the light's direction in the
// setup's direction coordinates, every other input (λ, zoom) at its centre.
template <class Visit>
void for_each_entrance_ray(const paths::ExpansionSetup& s, const Light& light, int grid, Visit&& visit) {
  const paths::VariableLayout& L = s.layout;
  const poly::Variable &vx = s.inputs[std::size_t(L.x)], &vy = s.inputs[std::size_t(L.y)];
  std::vector<double> in(s.inputs.size());
  for (std::size_t v = 0; v < in.size(); ++v) in[v] = s.inputs[v].offset;
  const int g = std::max(2, grid);
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i) {
      const double u = 2.0 * (i + 0.5) / g - 1, w = 2.0 * (j + 0.5) / g - 1;
      if (u * u + w * w > 1) continue; // the entrance disc
      in[std::size_t(L.x)] = vx.offset + vx.scale * u, in[std::size_t(L.y)] = vy.offset + vy.scale * w;
      const Light::EntranceRay r = light.ray_at(in[std::size_t(L.x)], in[std::size_t(L.y)]);
      optics::field_of_direction(s.plane.field_map, r.dx, r.dy, in[std::size_t(L.dx)], in[std::size_t(L.dy)]);
      visit(in);
    }
}

// The outputs that say where a ray lands, as a system of their own: the stop passes' (x, y)
// pairs first (the iris rejects most of a ghost's rays), then the film's x, y.
poly::PolySystem landing_system(const poly::PolySystem& sys) {
  poly::PolySystem land = sys;
  land.outputs.clear();
  for (std::size_t k = 0; k + 1 < sys.outputs.size(); ++k) {
    const std::string& n = sys.outputs[k].name;
    if (n.rfind("stop", 0) == 0 && n.size() > 2 && n.compare(n.size() - 2, 2, "_x") == 0)
      land.outputs.push_back(sys.outputs[k]), land.outputs.push_back(sys.outputs[k + 1]);
  }
  land.outputs.push_back(sys.outputs[0]), land.outputs.push_back(sys.outputs[1]);
  return land;
}

// Whether the ray `in` passes the iris circle (squared radius r2) at every stop pass and falls
// on the film (half sides fw, fh), by landing_system's outputs: evaluated pair by pair (as
// poly::evaluate does) until one fails.
bool lands(const poly::PolySystem& land, const double* in, double r2, double fw, double fh) {
  double powers[poly::kMaxVariables][poly::kMaxDegree + 1];
  const std::size_t V = land.inputs.size();
  const int top = std::min(land.degree, poly::kMaxDegree);
  for (std::size_t v = 0; v < V; ++v) {
    const double u = (in[v] - land.inputs[v].offset) / land.inputs[v].scale;
    powers[v][0] = 1.0;
    for (int k = 1; k <= top; ++k) powers[v][k] = powers[v][k - 1] * u;
  }
  const auto value = [&](const poly::Output& o) {
    double sum = 0.0;
    for (const poly::Term& t : o.terms) {
      double m = t.coefficient;
      for (std::size_t v = 0; v < V; ++v) m *= powers[v][t.exponents[v]];
      sum += m;
    }
    return sum;
  };
  const std::size_t n = land.outputs.size();
  for (std::size_t k = 0; k + 3 < n; k += 2) {
    const double x = value(land.outputs[k]), y = value(land.outputs[k + 1]);
    if (!(x * x + y * y <= r2)) return false;
  }
  return std::abs(value(land.outputs[n - 2])) <= fw && std::abs(value(land.outputs[n - 1])) <= fh;
}

// Calls visit(in) for each of `wavelengths` over the band (in[λ] set; once, unchanged, without a λ input).
template <class Visit>
void for_each_wavelength(const paths::ExpansionSetup& s, std::vector<double>& in, int wavelengths, Visit&& visit) {
  const paths::VariableLayout& L = s.layout;
  const int nl = L.lambda >= 0 ? std::max(1, wavelengths) : 1;
  for (int l = 0; l < nl; ++l) {
    if (L.lambda >= 0) {
      const poly::Variable& vl = s.inputs[std::size_t(L.lambda)];
      in[std::size_t(L.lambda)] = vl.offset + vl.scale * (2.0 * (l + 0.5) / nl - 1);
    }
    visit(in);
  }
}

// The path's first losses per surface on a grid of the light's rays over its entrance disc (with
// `system`: only the rays it lands, all at the band's centre).
PathClip trace_losses(const paths::LightPath& p, const paths::ExpansionSetup& s, std::size_t surfaces, int stop,
                      const Light& light, const ClipSurfaceOptions& o, const poly::PolySystem* system) {
  PathClip c;
  c.name = p.path.name;
  c.lost.assign(surfaces, 0);
  const poly::PolySystem land = system ? landing_system(*system) : poly::PolySystem{};
  poly::PolySystem weight; // T (or T_refract, where the reflectances come at render time)
  if (system) {
    weight = *system, weight.outputs.clear();
    for (const poly::Output& q : system->outputs)
      if (q.name == "T" || q.name == "T_refract") weight.outputs = {q};
  }
  const double r2 = o.iris_radius * o.iris_radius, fw = 1.05 * o.film_half_width, fh = 1.05 * o.film_half_height;
  for_each_entrance_ray(s, light, system ? o.landing_grid : o.grid, [&](std::vector<double>& in) {
    ++c.rays;
    double flux = 0;
    if (system) {
      // Landing at any of the wavelengths; traced exactly at the first of them.
      bool landed = false;
      std::vector<double> at_landing;
      for_each_wavelength(s, in, o.wavelengths, [&](const std::vector<double>& at) {
        if (!lands(land, at.data(), r2, fw, fh)) return;
        if (!landed) at_landing = at;
        landed = true;
        double t = 1;
        if (!weight.outputs.empty()) poly::evaluate(weight, at.data(), &t);
        flux += std::isfinite(t) ? std::max(0.0, t) : 0.0;
      });
      if (!landed) return;
      c.flux += flux;
      in = at_landing;
    }
    ++c.traced;
    const paths::ExactOutputs e = paths::exact_outputs(p, s, in.data());
    const optics::TraceStatus& f = e.status.fatal;
    const int at = !f.ok() ? f.surface : o.apertures && !e.status.vignetted.ok() ? e.status.vignetted.surface : -1;
    if (at >= 0 && at != stop && std::size_t(at) < surfaces) ++c.lost[std::size_t(at)], c.phantom += flux;
  });
  return c;
}

// Lossiest first, as many as fit the path's output bound.
void choose(PathClip& c, const paths::LightPath& p, const ClipSurfaceOptions& o) {
  std::vector<int> order(c.lost.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return c.lost[std::size_t(a)] > c.lost[std::size_t(b)]; });
  for (int k : order) {
    const long lost = c.lost[std::size_t(k)];
    if (lost == 0 || double(lost) < o.min_share * double(c.traced)) break;
    const int n = validity_outputs(p, k, o.apertures);
    if (n == 0 || c.outputs + n > o.max_outputs) continue;
    c.outputs += n;
    c.surfaces.push_back(k);
  }
}

// The ghosts whose phantom light (what their polynomials land where exact tracing loses the ray)
// is faintest keep no surfaces while it sums to at most `share` of all ghosts' light on the film;
// the image path likewise against its own light. Their margins could change the image by no more.
void leave_faint_phantoms(std::vector<PathClip>& clips, const std::vector<paths::LightPath>& paths, double share) {
  double ghosts = 0;
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < clips.size(); ++k) {
    if (paths[k].ghost) ghosts += clips[k].flux, order.push_back(k);
    else if (clips[k].phantom <= share * clips[k].flux) clips[k].surfaces.clear(), clips[k].outputs = 0;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return clips[a].phantom < clips[b].phantom; });
  double left = 0;
  for (std::size_t k : order) {
    if (left + clips[k].phantom > share * ghosts) break;
    left += clips[k].phantom;
    clips[k].surfaces.clear(), clips[k].outputs = 0;
  }
}

} // namespace

ClipSurfaceChoice choose_clip_surfaces(const std::vector<paths::LightPath>& paths, const paths::ExpansionSetup& setup,
                                       int stop_surface, const Light& light, const ClipSurfaceOptions& o,
                                       const std::vector<poly::PolySystem>* systems) {
  if (systems && systems->size() != paths.size())
    throw std::logic_error("choose_clip_surfaces: " + std::to_string(systems->size()) + " systems for " +
                           std::to_string(paths.size()) + " paths");
  ClipSurfaceChoice c;
  std::size_t n = 0;
  for (const paths::LightPath& p : paths)
    for (const optics::Event& e : p.path.events) n = std::max(n, std::size_t(e.surface + 1));
  c.lost.assign(n, 0);
  paths::ExpansionSetup s = setup;
  // Where the ray is lost is geometry: no T (Fresnel per surface), no stop records.
  s.validity = false, s.jacobian = false, s.transmittance = false, s.stop_passes = false, s.reflections = false;
  c.paths.resize(paths.size());
  WorkerPool pool(std::max(1, o.threads)); // each path writes its own slot: no dependence on threads
  pool.run(paths.size(), [&](std::size_t k, int) {
    c.paths[k] = trace_losses(paths[k], s, n, stop_surface, light, o, systems ? &(*systems)[k] : nullptr);
    choose(c.paths[k], paths[k], o);
  });
  if (systems) leave_faint_phantoms(c.paths, paths, o.phantom_share);
  for (const PathClip& pc : c.paths) {
    for (std::size_t k = 0; k < n; ++k) c.lost[k] += pc.lost[k];
    c.traced += pc.traced, c.rays += pc.rays;
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return c.lost[std::size_t(a)] > c.lost[std::size_t(b)]; });
  for (int k : order)
    if (std::any_of(c.paths.begin(), c.paths.end(), [&](const PathClip& p) {
          return std::find(p.surfaces.begin(), p.surfaces.end(), k) != p.surfaces.end();
        }))
      c.surfaces.push_back(k);
  return c;
}

std::map<std::string, std::vector<int>> ClipSurfaceChoice::by_path() const {
  std::map<std::string, std::vector<int>> m;
  for (const PathClip& p : paths) m[p.name] = p.surfaces;
  return m;
}

std::string ClipSurfaceChoice::describe(int shown) const {
  if (surfaces.empty()) return "no path loses a noticeable share of its rays at a surface";
  std::size_t clipped = 0;
  long outputs = 0;
  int most = 0;
  for (const PathClip& p : paths) {
    clipped += !p.surfaces.empty();
    outputs += p.outputs;
    most = std::max(most, p.outputs);
  }
  std::string s = std::to_string(clipped) + " of " + std::to_string(paths.size()) + " paths clipped, at surfaces";
  char buf[256];
  for (std::size_t k = 0; k < surfaces.size() && int(k) < shown; ++k) {
    std::snprintf(buf, sizeof buf, " %d (%.1f %%)", surfaces[k] + 1,
                  100.0 * double(lost[std::size_t(surfaces[k])]) / double(std::max(traced, 1L)));
    s += buf;
  }
  if (surfaces.size() > std::size_t(shown))
    s += " and " + std::to_string(surfaces.size() - std::size_t(shown)) + " more";
  std::snprintf(
      buf, sizeof buf,
      " of %ld exact rays (those the polynomials land, of %ld grid rays); %.1f validity outputs per clipped path "
      "(at most %d)",
      traced, rays, double(outputs) / double(std::max<std::size_t>(clipped, 1)), most);
  return s + buf;
}

namespace {

// The margin of a validity value, as the renderer takes it (path_binding.h): >= 0 where the ray survives.
double margin_of(const std::string& n, double v) { return is_ratio_validity(n) ? 1.0 - v : v; }

// Which validity outputs of `sys` to keep (indices into its outputs).
std::vector<std::size_t> needed_margins(const poly::PolySystem& sys, const paths::ExpansionSetup& s, const Light& light,
                                        const PruneOptions& o) {
  std::vector<std::size_t> margins;
  for (std::size_t k = 0; k < sys.outputs.size(); ++k)
    if (is_validity_output(sys.outputs[k].name)) margins.push_back(k);
  if (margins.empty()) return {};
  // The landing outputs (x, y, stop passes) apart from the margins: a ray that does not land
  // needs no margin evaluated.
  const poly::PolySystem land = landing_system(sys);
  poly::PolySystem marg = sys;
  marg.outputs.clear();
  for (std::size_t k : margins) marg.outputs.push_back(sys.outputs[k]);
  std::vector<double> m(margins.size());
  std::vector<std::vector<double>> value(margins.size()); // per margin: per landing ray
  const double r2 = o.iris_radius * o.iris_radius, fw = 1.05 * o.film_half_width, fh = 1.05 * o.film_half_height;
  for_each_entrance_ray(s, light, o.grid, [&](std::vector<double>& in) {
    for_each_wavelength(s, in, o.wavelengths, [&](const std::vector<double>& at) {
      if (!lands(land, at.data(), r2, fw, fh)) return;
      poly::evaluate(marg, at.data(), m.data());
      for (std::size_t q = 0; q < margins.size(); ++q)
        value[q].push_back(margin_of(sys.outputs[margins[q]].name, m[q]));
    });
  });
  if (value[0].empty()) return {};
  // A ray counts as cut where the margin is below a twentieth of its range over the landing rays:
  // a margin that cuts a sliver between grid rays comes close to zero on them.
  std::vector<std::vector<std::uint8_t>> cuts(margins.size());
  for (std::size_t q = 0; q < margins.size(); ++q) {
    const auto [lo, hi] = std::minmax_element(value[q].begin(), value[q].end());
    const double near = o.near_zero * (*hi - *lo);
    for (double v : value[q]) cuts[q].push_back(!(v >= near));
  }
  // Greedy cover of the cut rays: each round keeps the margin that cuts most rays still uncut.
  const std::size_t rays = cuts[0].size();
  std::vector<std::uint8_t> covered(rays, 0);
  std::vector<std::size_t> keep;
  for (;;) {
    std::size_t best = margins.size(), best_count = 0;
    for (std::size_t m = 0; m < margins.size(); ++m) {
      std::size_t c = 0;
      for (std::size_t r = 0; r < rays; ++r) c += cuts[m][r] && !covered[r];
      if (c > best_count) best = m, best_count = c;
    }
    if (best == margins.size() || keep.size() >= std::size_t(o.max_kept)) break;
    for (std::size_t r = 0; r < rays; ++r) covered[r] = covered[r] || cuts[best][r];
    keep.push_back(margins[best]);
  }
  std::sort(keep.begin(), keep.end());
  return keep;
}

} // namespace

PruneReport prune_validity_outputs(std::vector<poly::PolySystem>& systems, const paths::ExpansionSetup& setup,
                                   const Light& light, const PruneOptions& o) {
  std::vector<std::vector<std::size_t>> keep(systems.size());
  WorkerPool pool(std::max(1, o.threads));
  pool.run(systems.size(), [&](std::size_t k, int) { keep[k] = needed_margins(systems[k], setup, light, o); });
  PruneReport report;
  for (std::size_t k = 0; k < systems.size(); ++k) {
    std::vector<poly::Output> outs;
    for (std::size_t q = 0; q < systems[k].outputs.size(); ++q) {
      const bool validity = is_validity_output(systems[k].outputs[q].name);
      const bool kept = !validity || std::binary_search(keep[k].begin(), keep[k].end(), q);
      if (kept) outs.push_back(std::move(systems[k].outputs[q]));
      if (validity) ++(kept ? report.kept : report.dropped);
    }
    systems[k].outputs = std::move(outs);
  }
  return report;
}

std::size_t add_validity_outputs(std::vector<poly::PolySystem>& systems, const std::vector<paths::LightPath>& paths,
                                 const LensSystem& lens, const paths::ExpansionSetup& setup,
                                 const ClipSurfaceChoice& choice, bool apertures, int degree, int threads) {
  if (systems.size() != paths.size() || choice.paths.size() != paths.size())
    throw std::logic_error("add_validity_outputs: paths, systems and the choice differ in count");
  paths::ExpansionSetup s = setup;
  s.validity = true, s.validity_apertures = apertures;
  s.validity_surfaces = choice.surfaces, s.validity_by_path = choice.by_path();
  s.scene.image_path = s.scene.ghosts = false;
  std::vector<std::pair<int, int>> ghosts;
  std::map<std::string, std::size_t> clipped; // by name: the path's index
  for (std::size_t k = 0; k < paths.size(); ++k) {
    if (choice.paths[k].surfaces.empty()) continue;
    clipped[systems[k].name] = k;
    s.degree = std::max(s.degree, std::max(degree, systems[k].degree));
    if (paths[k].ghost) ghosts.emplace_back(paths[k].second, paths[k].first), s.scene.ghosts = true;
    else s.scene.image_path = true;
  }
  if (clipped.empty()) return 0;
  // One shared expansion of the clipped paths alone (paths::expand_all's prefix and suffix maps).
  std::vector<poly::PolySystem> walked = paths::expand_all(lens, s, nullptr, threads, &ghosts);
  for (poly::PolySystem& w : walked) {
    const auto it = clipped.find(w.name);
    if (it == clipped.end()) throw std::logic_error("add_validity_outputs: " + w.name + " was not asked for");
    poly::PolySystem& sys = systems[it->second];
    // The walk's other outputs are the system's own at a higher degree (truncation is exact,
    // docs/architecture.md): the system keeps its own, the margins join them at their degree.
    const std::size_t own = sys.outputs.size();
    if (w.outputs.size() < own)
      throw std::logic_error(sys.name + ": the walk with validity outputs has fewer outputs than the system");
    for (std::size_t o = 0; o < own; ++o)
      if (w.outputs[o].name != sys.outputs[o].name || is_validity_output(w.outputs[o].name))
        throw std::logic_error(sys.name + ": output " + std::to_string(o) + " is " + w.outputs[o].name +
                               " in the walk with validity outputs, " + sys.outputs[o].name + " in the system");
    const int at = std::max(degree, sys.degree);
    poly::PolySystem margins = w;
    margins.outputs.assign(w.outputs.begin() + std::ptrdiff_t(own), w.outputs.end());
    if (at < w.degree) margins = passes::truncate_degree(margins, at);
    for (poly::Output& q : margins.outputs) sys.outputs.push_back(std::move(q));
    sys.degree = std::max(sys.degree, at);
  }
  return clipped.size();
}

std::string PruneReport::describe() const {
  return "kept " + std::to_string(kept) + " of " + std::to_string(kept + dropped) +
         " validity outputs (the others cut no grid ray the rest of their path lets through)";
}

} // namespace polyc::flare::tool
