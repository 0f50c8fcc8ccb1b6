// Lowest degree meeting a sensor-position tolerance against the exact trace.
#include "compiler/passes/degree_select.h"

#include "compiler/passes/prune.h"
#include "polyc/polyc.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

namespace polyc::passes {
namespace {

// The interpreted evaluation of the sensor position in float arithmetic throughout (what a
// float kernel rounds like).
void evaluate_float(const poly::PolySystem& s, const double* physical, float* out) {
  float powers[poly::kMaxVariables][poly::kMaxDegree + 1];
  for (std::size_t v = 0; v < s.inputs.size(); ++v) {
    const float u = float((physical[v] - s.inputs[v].offset) / s.inputs[v].scale);
    powers[v][0] = 1.0f;
    for (int k = 1; k <= s.degree; ++k) powers[v][k] = powers[v][k - 1] * u;
  }
  for (std::size_t k = 0; k < 2; ++k) {
    float sum = 0;
    for (const poly::Term& t : s.outputs[k].terms) {
      float m = float(t.coefficient);
      for (std::size_t v = 0; v < s.inputs.size(); ++v) m *= powers[v][t.exponents[v]];
      sum += m;
    }
    out[k] = sum;
  }
}

DegreeChoice choose_degree(const paths::LightPath& path, const poly::PolySystem& system,
                           const paths::ExpansionSetup& setup, const std::vector<std::vector<double>>& rays,
                           const PositionCriterion& criterion) {
  DegreeChoice c;
  c.path = system.name;
  c.degree = system.degree;
  c.error.assign(std::size_t(system.degree) + 1, 0.0);
  std::vector<std::array<double, 2>> exact;
  std::vector<const std::vector<double>*> used;
  for (const auto& p : rays) {
    const paths::ExactOutputs e = paths::exact_outputs(path, setup, p.data());
    if (!e.status.ok()) continue; // missed a surface or TIR: outside the path's domain
    if (criterion.plausible_only && !e.status.vignetted.ok()) continue;
    exact.push_back({e.values[0], e.values[1]});
    used.push_back(&p);
  }
  c.rays = int(used.size());
  if (used.empty()) {
    c.degree = std::min(1, system.degree);
    c.met = true;
    return c;
  }
  std::vector<double> out(system.outputs.size());
  for (int d = 0; d <= system.degree; ++d) {
    const poly::PolySystem t = truncate_degree(system, d);
    double worst = 0;
    for (std::size_t r = 0; r < used.size(); ++r) {
      poly::evaluate(t, used[r]->data(), out.data());
      worst = std::max({worst, std::abs(out[0] - exact[r][0]), std::abs(out[1] - exact[r][1])});
    }
    c.error[std::size_t(d)] = worst;
  }
  for (int d = 1; d <= system.degree; ++d)
    if (c.error[std::size_t(d)] <= criterion.tolerance_mm) {
      c.degree = d;
      c.met = true;
      break;
    }
  if (criterion.float_rounding) {
    const poly::PolySystem t = truncate_degree(system, c.degree);
    for (std::size_t r = 0; r < used.size(); ++r) {
      poly::evaluate(t, used[r]->data(), out.data());
      float f[2];
      evaluate_float(t, used[r]->data(), f);
      c.rounding_mm = std::max({c.rounding_mm, std::abs(f[0] - out[0]), std::abs(f[1] - out[1])});
    }
  }
  return c;
}

} // namespace

std::vector<std::vector<double>> sample_rays(const paths::ExpansionSetup& setup, int count, double scale) {
  // Radical-inverse (Halton) points in bases 2, 3, 5, 7, 11, 13: even cover, no randomness.
  auto radical = [](int i, int base) {
    double f = 1, r = 0;
    for (; i > 0; i /= base) {
      f /= base;
      r += f * (i % base);
    }
    return r;
  };
  std::vector<std::vector<double>> rays;
  const auto& L = setup.layout;
  for (int k = 1; k <= count; ++k) {
    std::vector<double> u(std::size_t(L.count), 0.0);
    const double r1 = scale * std::sqrt(radical(k, 2)), a1 = 2 * std::numbers::pi * radical(k, 3);
    const double r2 = scale * std::sqrt(radical(k, 5)), a2 = 2 * std::numbers::pi * radical(k, 7);
    u[std::size_t(L.x)] = r1 * std::cos(a1);
    u[std::size_t(L.y)] = r1 * std::sin(a1);
    u[std::size_t(L.dx)] = r2 * std::cos(a2);
    u[std::size_t(L.dy)] = r2 * std::sin(a2);
    if (L.lambda >= 0) u[std::size_t(L.lambda)] = 2 * radical(k, 11) - 1;
    if (L.zoom >= 0) u[std::size_t(L.zoom)] = 2 * radical(k, 13) - 1;
    std::vector<double> p(u.size());
    for (std::size_t v = 0; v < u.size(); ++v) p[v] = setup.inputs[v].offset + setup.inputs[v].scale * u[v];
    rays.push_back(std::move(p));
  }
  return rays;
}

std::vector<DegreeChoice> choose_degrees(const std::vector<paths::LightPath>& paths,
                                         const std::vector<poly::PolySystem>& systems,
                                         const paths::ExpansionSetup& setup, const PositionCriterion& criterion) {
  const auto rays = sample_rays(setup, criterion.rays, criterion.domain);
  std::vector<DegreeChoice> choices;
  for (std::size_t k = 0; k < systems.size(); ++k)
    choices.push_back(choose_degree(paths[k], systems[k], setup, rays, criterion));
  return choices;
}

bool needs_double(const std::vector<DegreeChoice>& choices, double tolerance_mm) {
  for (const DegreeChoice& c : choices) {
    const double error = c.rays > 0 ? c.error_at(c.degree) : 0.0;
    if (c.met && error + c.rounding_mm > tolerance_mm && c.rounding_mm > 0.1 * tolerance_mm) return true;
  }
  return false;
}

std::string describe_degrees(const std::vector<DegreeChoice>& choices, int built_degree) {
  int unmet = 0;
  std::vector<int> histogram(std::size_t(built_degree) + 1, 0);
  for (const DegreeChoice& d : choices) {
    histogram[std::size_t(d.degree)]++;
    unmet += !d.met;
  }
  std::string s = "degrees chosen:";
  for (std::size_t d = 0; d < histogram.size(); ++d)
    if (histogram[d]) s += " " + std::to_string(d) + ":" + std::to_string(histogram[d]);
  if (unmet)
    s += " (" + std::to_string(unmet) + " paths miss the tolerance even at degree " + std::to_string(built_degree) +
         ")";
  return s + "\n";
}

std::string describe_error_bound(const std::vector<DegreeChoice>& choices, double tolerance_mm, bool use_double) {
  std::map<int, int> by_degree;
  int measured = 0;
  double worst = 0, worst_rounding = 0;
  std::string worst_name;
  for (const DegreeChoice& c : choices) {
    ++by_degree[c.degree];
    measured += c.rays > 0;
    worst_rounding = std::max(worst_rounding, c.rounding_mm);
    const double e = c.rays > 0 ? c.error_at(c.degree) : 0.0;
    if (e >= worst) {
      worst = e;
      worst_name = c.path;
    }
  }
  char line[256];
  std::string s;
  std::snprintf(line, sizeof line, "max-error %.4g um: ", tolerance_mm * 1e3);
  s += line;
  std::string degrees;
  for (auto [d, n] : by_degree)
    degrees += (degrees.empty() ? "" : ", ") + std::to_string(n) + " path(s) at degree " + std::to_string(d);
  s += degrees + "; " + (use_double ? "double" : "float") + " precision";
  std::snprintf(line, sizeof line, " (float rounding up to %.3g um)\n", worst_rounding * 1e3);
  s += line;
  std::snprintf(line, sizeof line, "  measured on plausible rays of %d path(s): worst %s with %.4g um\n", measured,
                worst_name.c_str(), worst * 1e3);
  s += line;
  for (const DegreeChoice& c : choices)
    if (c.path == POLYC_PATH_IMAGE || !c.met) {
      std::snprintf(line, sizeof line, "  %-14s degree %d: %.4g um on %d rays%s\n", c.path.c_str(), c.degree,
                    c.rays > 0 ? c.error_at(c.degree) * 1e3 : 0.0, c.rays,
                    c.met ? "" : "  (bound NOT met at the highest degree built)");
      s += line;
    }
  return s;
}

} // namespace polyc::passes
