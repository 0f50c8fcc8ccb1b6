// Film flux of each ghost on a grid of entrance rays: exact tracing against the Taylor
// polynomial truncated to each candidate degree.
#include "tools/polyflare/ghost_degree.h"

#include "compiler/passes/prune.h"
#include "tools/polyflare/exact_evaluator.h"
#include "tools/polyflare/poly_system_evaluator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

namespace polyc::flare::tool {
namespace {} // namespace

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

namespace {

// Σ T · irradiance over the rays that are valid, pass every stop pass inside the iris circle and
// land on the film.
double film_flux(const PathEvaluator& e, std::size_t index, const GridRays& g, const FluxDegreeOptions& o) {
  const std::size_t n = g.x.size();
  std::vector<float> sx(n), sy(n), t(n), stops[2 * kMaxStopPasses];
  std::vector<std::uint8_t> valid(n);
  PathOutputs out{sx.data(), sy.data(), t.data(), {}, {}, valid.data()};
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
  double flux = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (!valid[r] || !(std::abs(sx[r]) <= o.film_half_width && std::abs(sy[r]) <= o.film_half_height)) continue;
    bool through = true;
    for (int s = 0; s < passes && through; ++s)
      through = double(out.stop_x[s][r]) * out.stop_x[s][r] + double(out.stop_y[s][r]) * out.stop_y[s][r] <= r2;
    for (int m = 0; m < margins && through; ++m) through = margin[m][r] >= 0;
    if (through) flux += std::max(0.0f, t[r]) * g.irradiance[r];
  }
  return flux;
}

} // namespace

std::vector<passes::DegreeChoice> choose_ghost_degrees(const std::vector<paths::LightPath>& paths,
                                                       const paths::ExpansionSetup& setup,
                                                       std::vector<poly::PolySystem>& systems,
                                                       const FluxDegreeOptions& o) {
  const ExactPathEvaluator exact(paths, setup);
  const GridRays rays = grid_rays(exact.entrance(0), setup, o);
  std::vector<passes::DegreeChoice> choices(paths.size());
  std::vector<double> exact_flux(paths.size(), 0.0); // film flux of the grid rays (ghosts only)
  // Paths in parallel; the first exception of any worker is rethrown here.
  auto parallel = [&](auto&& body) {
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    std::vector<std::thread> pool;
    for (int t = 0; t < std::max(1, o.threads); ++t)
      pool.emplace_back([&] {
        try {
          for (std::size_t k; (k = next++) < paths.size();) body(k);
        } catch (...) {
          std::lock_guard lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          next = paths.size();
        }
      });
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  };
  parallel([&](std::size_t k) {
    choices[k].path = systems[k].name;
    choices[k].degree = choices[k].first_degree = o.min_degree;
    choices[k].rays = int(rays.x.size());
    if (paths[k].ghost) exact_flux[k] = film_flux(exact, k, rays, o); // the image path keeps its degree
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
      const double f = film_flux(PolySystemEvaluator({candidate}), 0, rays, o);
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
