// Optics-like synthetic systems: parity patterns of a rotationally symmetric lens.
#include "synthetic_systems.h"

#include <cmath>
#include <random>

namespace polyc::testing {

namespace {

const char* const kInputNames[] = {"x", "y", "dx", "dy", "lambda", "zoom", "v6", "v7"};
const char* const kOutputNames[] = {"x", "y", "dx", "dy", "stop1_x", "stop1_y", "stop2_x", "stop2_y", "T"};

poly::Variable input(int v) {
  switch (v) {
  case 0:
  case 1: return {kInputNames[v], 0.0, 12.5}; // mm on the entrance pupil
  case 2:
  case 3: return {kInputNames[v], 0.0, 0.35};    // direction components
  case 4: return {kInputNames[v], 550.0, 170.0}; // nm
  default: return {kInputNames[v], 0.5, 0.5};
  }
}

std::string output_name(int o) { return o < 9 ? kOutputNames[o] : "o" + std::to_string(o); }

// 0: x-like (odd x, even y), 1: y-like, 2: even/even (transmittance).
int output_kind(int o) {
  if (o == 8) return 2;
  return o % 2;
}

void enumerate(int inputs, int degree, std::vector<poly::Exponents>& out) {
  poly::Exponents e{};
  auto rec = [&](auto&& self, int v, int left) -> void {
    if (v == inputs) {
      out.push_back(e);
      return;
    }
    for (int k = 0; k <= left; ++k) {
      e[v] = static_cast<std::uint8_t>(k);
      self(self, v + 1, left - k);
    }
    e[v] = 0;
  };
  rec(rec, 0, degree);
}

int degree_of(const poly::Exponents& e, int n) {
  int d = 0;
  for (int v = 0; v < n; ++v) d += e[v];
  return d;
}

} // namespace

std::vector<std::vector<poly::Exponents>> optics_pattern(const SyntheticShape& shape) {
  std::vector<poly::Exponents> all;
  enumerate(shape.inputs, shape.degree, all);
  std::vector<std::vector<poly::Exponents>> pattern(shape.outputs);
  for (int o = 0; o < shape.outputs; ++o)
    for (const poly::Exponents& e : all) {
      if (shape.inputs >= 4) {
        int px = (e[0] + e[2]) % 2, py = (e[1] + e[3]) % 2;
        int kind = output_kind(o);
        bool ok = kind == 0 ? (px == 1 && py == 0) : kind == 1 ? (px == 0 && py == 1) : (px == 0 && py == 0);
        if (!ok) continue;
      }
      pattern[o].push_back(e);
    }
  return pattern;
}

poly::PolySystem optics_system(const SyntheticShape& shape, std::uint64_t seed, const std::string& name, double keep) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  poly::PolySystem s;
  s.name = name;
  s.degree = shape.degree;
  for (int v = 0; v < shape.inputs; ++v) s.inputs.push_back(input(v));
  auto pattern = optics_pattern(shape);
  for (int o = 0; o < shape.outputs; ++o) {
    poly::Output out;
    out.name = output_name(o);
    for (const poly::Exponents& e : pattern[o]) {
      int d = degree_of(e, shape.inputs);
      if (d > 1 && uniform(rng) > keep) continue;
      // Coefficients of normalized series decay with degree; physical outputs are O(10).
      double c = normal(rng) * 8.0 * std::pow(0.45, d);
      out.terms.push_back({e, c});
    }
    s.outputs.push_back(std::move(out));
  }
  return s;
}

std::vector<poly::PolySystem> ghost_family(int count, const SyntheticShape& shape, std::uint64_t seed, double pruned) {
  std::vector<poly::PolySystem> family;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform;
  // Name ghosts like the paths stage: reflections at surfaces j > i.
  int i = 1, j = 2;
  for (int g = 0; g < count; ++g) {
    double keep = uniform(rng) < pruned ? 0.93 : 1.0;
    family.push_back(
        optics_system(shape, seed * 7919 + g, "ghost_" + std::to_string(i) + "_" + std::to_string(j), keep));
    if (++i == j) i = 1, ++j;
  }
  return family;
}

std::vector<std::vector<double>> random_rays(const poly::PolySystem& s, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<double>> rays(s.inputs.size(), std::vector<double>(n));
  for (std::size_t v = 0; v < s.inputs.size(); ++v)
    for (std::size_t r = 0; r < n; ++r) rays[v][r] = s.inputs[v].offset + s.inputs[v].scale * u(rng);
  return rays;
}

Reference reference(const poly::PolySystem& s, const double* physical) {
  Reference ref;
  std::vector<long double> u(s.inputs.size());
  for (std::size_t v = 0; v < s.inputs.size(); ++v)
    u[v] = (static_cast<long double>(physical[v]) - s.inputs[v].offset) / s.inputs[v].scale;
  for (const poly::Output& o : s.outputs) {
    long double sum = 0, mag = 0;
    for (const poly::Term& t : o.terms) {
      long double m = t.coefficient;
      for (std::size_t v = 0; v < s.inputs.size(); ++v)
        for (int k = 0; k < t.exponents[v]; ++k) m *= u[v];
      sum += m;
      mag += std::fabs(m);
    }
    ref.value.push_back(static_cast<double>(sum));
    ref.magnitude.push_back(static_cast<double>(mag));
  }
  return ref;
}

} // namespace polyc::testing
