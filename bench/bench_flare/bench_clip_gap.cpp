// Where a clipped render's energy still differs from exact tracing's (polyflare --clip-surfaces
// auto). On a grid of the light's rays over each ghost's entrance disc, the film flux Σ T ·
// irradiance of the rays that pass the iris circle (and every validity margin) and land on the
// film, polynomial against exact, split by ray into what causes the difference:
//  outputs     both let the ray through: the polynomial's position / T differ (degree), or one
//              of them lands it off the film / outside the iris where the other does not;
//  false cut   exact lands it, a polynomial margin cuts it (a margin's truncation error);
//  missed      exact loses it at a surface where the ghost has margins, the polynomial's margins
//              pass it (truncation of the margin series);
//  unmodelled  exact loses it at a surface without margins for this ghost.
// Exact losses are split by kind (missed surface, total internal reflection, backwards). Point
// samples, so the rasterizer's linear cut at the margins' zero crossings is not in these figures:
// the render's own flux against this point flux is (docs/flare.md, "Validity clipping").
#include "compiler/optics/status.h"
#include "compiler/paths/expand.h"
#include "tools/polyflare/exact_evaluator.h"
#include "tools/polyflare/flare_lens.h"
#include "tools/polyflare/ghost_degree.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

using namespace polyc;
using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {

struct Gap {
  std::string name;
  double exact = 0, plain = 0, clipped = 0;
  double outputs = 0, false_cut = 0, missed = 0, unmodelled = 0;
  double kind[3] = {}; // phantom flux by exact loss: missed surface, TIR, other
  int margins = 0;
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_clip_gap: what remains of a clipped render's error against exact tracing", "bench_clip_gap"};
  std::string lens_path, light_dir = "0.05,0.03", clip = "auto";
  int degree = 3, max_degree = 0, grid = 48, wavelengths = 3, shown = 15;
  double aspect = 1.0, min_share = 0;
  int clip_degree = 5, max_outputs = 0;
  bool no_prune = false;
  app.add_option("lens", lens_path)->required();
  app.add_option("--degree,-d", degree)->capture_default_str();
  app.add_option("--max-degree", max_degree, "per-ghost degrees up to this (polyflare --max-degree)");
  app.add_option("--grid", grid, "rays per side over each ghost's entrance disc")->capture_default_str();
  app.add_option("--wavelengths", wavelengths)->capture_default_str();
  app.add_option("--light-dir", light_dir)->capture_default_str();
  app.add_option("--aspect", aspect, "film height / width")->capture_default_str();
  app.add_option("--clip-surfaces", clip, "auto | all | none (as polyflare)")->capture_default_str();
  app.add_option("--shown", shown, "ghosts listed (largest |clipped - exact| first)")->capture_default_str();
  app.add_option("--clip-degree", clip_degree, "the margins' degree")->capture_default_str();
  app.add_option("--min-share", min_share, "a ghost's rays lost at a surface to clip there")->capture_default_str();
  app.add_option("--max-outputs", max_outputs, "validity outputs per ghost before pruning (0: the binding's cap)");
  app.add_flag("--no-prune", no_prune, "keep every chosen surface's validity outputs");
  CLI11_PARSE(app, argc, argv);
  try {
    Light light;
    if (std::sscanf(light_dir.c_str(), "%lf,%lf", &light.dx, &light.dy) != 2)
      throw std::invalid_argument("--light-dir: expected DX,DY");
    FlareLensOptions o;
    o.degree = degree, o.max_degree = max_degree, o.light = light;
    o.clip = FlareLensOptions::Clip::none;
    auto plain = load_flare_lens(lens_path, o);
    o.clip = clip == "all"    ? FlareLensOptions::Clip::all
             : clip == "none" ? FlareLensOptions::Clip::none
                              : FlareLensOptions::Clip::automatic;
    o.clip_degree = clip_degree, o.clip_prune = !no_prune, o.clip_min_share = min_share;
    if (max_outputs > 0) o.clip_max_outputs = max_outputs;
    auto clipped = load_flare_lens(lens_path, o);
    paths::ExpansionSetup setup = clipped->compilation.setup;
    setup.validity = false, setup.validity_by_path.clear();
    const std::vector<paths::LightPath>& lp = clipped->compilation.paths;
    const ExactPathEvaluator exact(lp, setup);
    FluxDegreeOptions fo;
    fo.grid = grid, fo.wavelengths = wavelengths, fo.light = light;
    fo.iris_radius = clipped->iris().radius();
    fo.film_half_width = clipped->lens().sensor.width / 2, fo.film_half_height = fo.film_half_width * aspect;
    const std::map<std::string, std::vector<int>> own = clipped->clip_choice.by_path();
    std::vector<Gap> gaps;
    std::map<int, double> missed_at, unmodelled_at; // phantom flux by the surface exact tracing loses it at
    Gap all;
    all.name = "all";
    for (std::size_t k = 0; k < lp.size(); ++k) {
      if (!lp[k].ghost) continue;
      const GridRays rays = grid_rays(clipped->evaluator->entrance(k), setup, fo);
      const GridLanding e = land_grid(exact, k, rays, fo), p0 = land_grid(*plain->evaluator, k, rays, fo),
                        p1 = land_grid(*clipped->evaluator, k, rays, fo);
      Gap g;
      g.name = lp[k].path.name;
      g.margins = clipped->evaluator->path(k).margins;
      g.exact = e.flux, g.plain = p0.flux, g.clipped = p1.flux;
      const auto it = own.find(g.name);
      std::vector<double> in(setup.inputs.size());
      for (std::size_t r = 0; r < rays.x.size(); ++r) {
        const double we = e.weight[r], wp = p1.weight[r];
        if (we == 0 && wp == 0) continue;
        if (we > 0 && wp > 0) g.outputs += wp - we;
        else if (we > 0) (p1.cut[r] ? g.false_cut : g.outputs) -= we;
        else if (e.valid[r]) g.outputs += wp; // exact off the film or outside the iris
        else {
          const paths::VariableLayout& L = setup.layout;
          in[std::size_t(L.x)] = rays.x[r], in[std::size_t(L.y)] = rays.y[r];
          in[std::size_t(L.dx)] = rays.dx[r], in[std::size_t(L.dy)] = rays.dy[r];
          if (L.lambda >= 0) in[std::size_t(L.lambda)] = rays.lambda[r];
          const optics::TraceStatus f = paths::exact_outputs(lp[k], setup, in.data()).status.fatal;
          const bool listed = it != own.end() &&
                              std::find(it->second.begin(), it->second.end(), f.surface) != it->second.end();
          (listed ? g.missed : g.unmodelled) += wp;
          (listed ? missed_at : unmodelled_at)[f.surface] += wp;
          g.kind[f.status == optics::RayStatus::Missed                    ? 0
                 : f.status == optics::RayStatus::TotalInternalReflection ? 1
                                                                          : 2] += wp;
        }
      }
      all.exact += g.exact, all.plain += g.plain, all.clipped += g.clipped, all.outputs += g.outputs;
      all.false_cut += g.false_cut, all.missed += g.missed, all.unmodelled += g.unmodelled;
      for (int q = 0; q < 3; ++q) all.kind[q] += g.kind[q];
      all.margins += g.margins;
      gaps.push_back(g);
    }
    std::printf("%s, degree %d%s, --clip-surfaces %s: %s\n", lens_path.c_str(), degree,
                max_degree > degree ? (".." + std::to_string(max_degree)).c_str() : "", clip.c_str(),
                clipped->clip_report.c_str());
    std::printf("film flux (point samples, %d^2 rays x %d wavelengths per ghost), in units of exact's total:\n", grid,
                wavelengths);
    std::stable_sort(gaps.begin(), gaps.end(), [](const Gap& a, const Gap& b) {
      return std::abs(a.clipped - a.exact) > std::abs(b.clipped - b.exact);
    });
    gaps.insert(gaps.begin(), all);
    const double u = all.exact > 0 ? 1 / all.exact : 1;
    std::printf("%-12s %8s %8s %8s %8s | %8s %9s %8s %10s | %8s %8s %8s %7s\n", "ghost", "exact", "plain", "clipped",
                "clip/ex", "outputs", "false_cut", "missed", "unmodelled", "miss", "TIR", "other", "margins");
    for (std::size_t k = 0; k < gaps.size() && int(k) <= shown; ++k) {
      const Gap& g = gaps[k];
      std::printf("%-12s %8.4f %8.4f %8.4f %8.3f | %+8.4f %+9.4f %+8.4f %+10.4f | %8.4f %8.4f %8.4f %7d\n",
                  g.name.c_str(), u * g.exact, u * g.plain, u * g.clipped, g.exact > 0 ? g.clipped / g.exact : 0.0,
                  u * g.outputs, u * g.false_cut, u * g.missed, u * g.unmodelled, u * g.kind[0], u * g.kind[1],
                  u * g.kind[2], g.margins);
    }
    for (const auto* m : {&missed_at, &unmodelled_at}) {
      std::vector<std::pair<double, int>> by(m->size());
      std::transform(m->begin(), m->end(), by.begin(), [](const auto& q) { return std::pair{q.second, q.first}; });
      std::sort(by.rbegin(), by.rend());
      std::printf("%s by the surface exact tracing loses the ray at:", m == &missed_at ? "missed" : "unmodelled");
      for (std::size_t k = 0; k < by.size() && k < 10; ++k) std::printf(" %d: %.4f", by[k].second + 1, u * by[k].first);
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_clip_gap: %s\n", e.what());
    return 1;
  }
  return 0;
}
