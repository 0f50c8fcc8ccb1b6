// Film flux of each ghost on a grid of entrance rays: exact tracing against the Taylor
// polynomial truncated to each candidate degree.
#include "tools/polyflare/ghost_degree.h"

#include "compiler/passes/prune.h"
#include "runtime/flare/worker_pool.h"
#include "tools/polyflare/exact_evaluator.h"
#include "tools/polyflare/poly_system_evaluator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace polyc::flare::tool {
GridRays grid_rays(const EntranceDisc& disc, const paths::ExpansionSetup& setup, const FluxDegreeOptions& o) {
  GridRays g;
  std::vector<double> nm;
  if (setup.layout.lambda >= 0)
    for (int l = 0; l < o.wavelengths; ++l)
      nm.push_back(setup.scene.lambda_min_nm +
                   (l + 0.5) / o.wavelengths * (setup.scene.lambda_max_nm - setup.scene.lambda_min_nm));
  else nm.push_back(setup.scene.lambda_nm);
  for (int j = 0; j < o.grid; ++j)
    for (int i = 0; i < o.grid; ++i) {
      const double u = (i + 0.5) / o.grid * 2 - 1, v = (j + 0.5) / o.grid * 2 - 1;
      if (u * u + v * v > 1) continue;
      const double x = disc.center_x + u * disc.radius, y = disc.center_y + v * disc.radius;
      const Light::EntranceRay r = o.light.ray_at(x, y);
      for (double l : nm) {
        g.x.push_back(float(x)), g.y.push_back(float(y));
        g.dx.push_back(float(r.dx)), g.dy.push_back(float(r.dy));
        g.lambda.push_back(float(l));
        g.irradiance.push_back(r.irradiance_factor);
      }
    }
  return g;
}

GridLanding land_grid(const PathEvaluator& e, std::size_t index, const GridRays& g, const FluxDegreeOptions& o,
                      bool transmittance) {
  const std::size_t n = g.x.size();
  std::vector<float> sx(n), sy(n), t(n), stops[2 * kMaxStopPasses];
  GridLanding l;
  l.valid.resize(n), l.through.resize(n), l.weight.assign(n, 0.0), l.cut.assign(n, 0);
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
    const bool iris = through;
    for (int m = 0; m < margins && through; ++m) through = margin[m][r] >= 0;
    l.through[r] = through, l.cut[r] = iris && !through;
    if (!through || !(std::abs(sx[r]) <= o.film_half_width && std::abs(sy[r]) <= o.film_half_height)) continue;
    l.weight[r] = (transmittance ? std::max(0.0f, t[r]) : 1.0f) * g.irradiance[r];
    l.flux += l.weight[r];
    ++l.landed;
  }
  return l;
}

std::vector<passes::DegreeChoice> choose_ghost_degrees(const std::vector<paths::LightPath>& paths,
                                                       const paths::ExpansionSetup& setup,
                                                       std::vector<poly::PolySystem>& systems,
                                                       const FluxDegreeOptions& o) {
  const ExactPathEvaluator exact(paths, setup);
  const GridRays rays = grid_rays(exact.entrance(0), setup, o);
  std::vector<passes::DegreeChoice> choices(paths.size());
  std::vector<double> exact_flux(paths.size(), 0.0); // film flux of the grid rays (ghosts only)
  // Paths in parallel; each writes its own slot. The first exception of any item is rethrown here.
  WorkerPool pool(std::max(1, o.threads));
  const auto parallel = [&](auto&& body) { pool.run(paths.size(), [&](std::size_t k, int) { body(k); }); };
  parallel([&](std::size_t k) {
    choices[k].path = systems[k].name;
    choices[k].degree = choices[k].first_degree = o.min_degree;
    choices[k].rays = int(rays.x.size());
    if (paths[k].ghost) exact_flux[k] = land_grid(exact, k, rays, o).flux; // the image path keeps its degree
  });
  double brightest = 0;
  for (double f : exact_flux) brightest = std::max(brightest, f);
  // Ghosts fainter than this, exactly and at the lowest degree, are invisible next to the
  // brightest one; it is also the floor of the flux a relative error is taken against.
  const double faint = 1e-3 * brightest;
  parallel([&](std::size_t k) {
    passes::DegreeChoice& c = choices[k];
    if (!paths[k].ghost) {
      c.met = true;
      systems[k] = passes::truncate_degree(systems[k], o.min_degree);
      return;
    }
    poly::PolySystem best;
    double best_error = 0;
    for (int d = o.min_degree; d <= o.max_degree && !c.met; ++d) {
      poly::PolySystem candidate = passes::truncate_degree(systems[k], d);
      const double f = land_grid(PolySystemEvaluator({candidate}), 0, rays, o).flux;
      if (d == o.min_degree && std::max(f, exact_flux[k]) <= faint) {
        c.met = true;
        best = std::move(candidate);
        break;
      }
      // Relative to the exact flux (at least `faint`); with no light at all exactly, any is 100 % off.
      const double reference = std::max(exact_flux[k], faint);
      const double e = reference > 0 ? (f - exact_flux[k]) / reference : 1.0;
      c.error.push_back(e);
      c.met = std::abs(e) <= o.flux_tolerance;
      // A higher degree costs FLOPs on every ray: take it only for a clear gain.
      if (c.met || d == o.min_degree || std::abs(e) < 0.8 * best_error) {
        best = std::move(candidate), best_error = std::abs(e), c.degree = d;
      }
    }
    systems[k] = std::move(best);
  });
  return choices;
}

std::string format_degree_choices(const std::vector<passes::DegreeChoice>& choices, int min_degree) {
  std::string s;
  char line[256];
  int raised = 0, unmet = 0;
  for (const passes::DegreeChoice& c : choices) {
    if (c.error.empty() || (c.degree == min_degree && c.met)) continue;
    raised += c.degree > min_degree;
    unmet += !c.met;
    std::string errors;
    for (std::size_t i = 0; i < c.error.size(); ++i) {
      std::snprintf(line, sizeof line, "%s d%d %+.1f%%", i ? "," : "", min_degree + int(i), 100 * c.error[i]);
      errors += line;
    }
    std::snprintf(line, sizeof line, "  %-12s degree %d%s (film flux vs exact:%s)\n", c.path.c_str(), c.degree,
                  c.met ? "" : ", tolerance not met", errors.c_str());
    s += line;
  }
  std::snprintf(line, sizeof line, "%d of %zu paths above degree %d; %d not within the tolerance at any degree\n",
                raised, choices.size(), min_degree, unmet);
  return line + s;
}

} // namespace polyc::flare::tool
