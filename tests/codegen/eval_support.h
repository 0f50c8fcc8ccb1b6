// Helpers for codegen tests: run a compiled path on SoA rays and compare with the reference.
#pragma once
#include "polyc/module.h"
#include "synthetic_systems.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace polyc::testing {

// Outputs[o][r] of `path` on rays[v][r] (converted to T first).
template <class T>
std::vector<std::vector<T>> run_path(const runtime::Module& m, const polyc_path& path,
                                     const std::vector<std::vector<double>>& rays) {
  const std::size_t n = rays.empty() ? 0 : rays[0].size();
  std::vector<std::vector<T>> in(rays.size(), std::vector<T>(n));
  for (std::size_t v = 0; v < rays.size(); ++v)
    for (std::size_t r = 0; r < n; ++r) in[v][r] = static_cast<T>(rays[v][r]);
  // One guard element past the end catches writes beyond `count`.
  std::vector<std::vector<T>> out(path.num_outputs, std::vector<T>(n + 1, T(-12345)));
  std::vector<const T*> ip;
  std::vector<T*> op;
  for (auto& v : in) ip.push_back(v.data());
  for (auto& v : out) op.push_back(v.data());
  m.eval(path, ip.data(), op.data(), n);
  for (auto& v : out) {
    if (v.back() != T(-12345)) throw std::runtime_error("kernel wrote past count");
    v.pop_back();
  }
  return out;
}

struct Agreement {
  double worst = 0;      // max |got - ref| / magnitude over outputs and rays
  double worst_ulps = 0; // the same in float ulps of the magnitude (float runs)
  double rms_ulps = 0;   // root mean square of the errors in those ulps
};

// Compare with the long-double reference at the (T-rounded) rays.
template <class T>
Agreement compare(const poly::PolySystem& s, const std::vector<std::vector<double>>& rays,
                  const std::vector<std::vector<T>>& got) {
  Agreement a;
  double sum_sq = 0;
  std::size_t samples = 0;
  const std::size_t n = rays.empty() ? 0 : rays[0].size();
  std::vector<double> p(rays.size());
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t v = 0; v < rays.size(); ++v) p[v] = static_cast<double>(static_cast<T>(rays[v][r]));
    Reference ref = reference(s, p.data());
    for (std::size_t o = 0; o < got.size(); ++o) {
      double mag = std::max(ref.magnitude[o], std::numeric_limits<double>::min());
      double err = std::fabs(static_cast<double>(got[o][r]) - ref.value[o]);
      a.worst = std::max(a.worst, err / mag);
      int e;
      std::frexp(mag, &e);
      double ulp = std::ldexp(1.0, e - 24); // float ulp at the magnitude
      a.worst_ulps = std::max(a.worst_ulps, err / ulp);
      sum_sq += (err / ulp) * (err / ulp);
      ++samples;
    }
  }
  a.rms_ulps = samples ? std::sqrt(sum_sq / static_cast<double>(samples)) : 0.0;
  return a;
}

// The float tolerance in ulps of the term magnitude Σ|c·m|: the classical bound for a sum of
// products, one rounding per operation along each term's chain (input normalization, degree
// multiplies, the coefficient narrowed to float) plus one per multiply-add into its output.
// Typical errors are far below it (the tests also check that the RMS error is below 2 ulps).
inline double float_ulp_tolerance(const poly::PolySystem& s) {
  std::size_t terms = 0;
  for (const auto& o : s.outputs) terms = std::max(terms, o.terms.size());
  return s.degree + 2.0 + static_cast<double>(terms);
}

} // namespace polyc::testing
