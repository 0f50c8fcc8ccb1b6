// Synthetic PolySystems shaped like the optics the paths stage produces (until it lands, and for
// controlled experiments): rotational parity sparsity, decaying coefficients, ghost families that
// share one pattern. Used by tests/codegen and bench/bench_codegen.
#pragma once
#include "compiler/poly/poly_system.h"

#include <cstdint>
#include <string>
#include <vector>

namespace polyc::testing {

struct SyntheticShape {
  int inputs = 5; // x, y, dx, dy, lambda, zoom (the first `inputs` of these)
  int degree = 3;
  int outputs = 9; // x, y, dx, dy, stop1_x, stop1_y, stop2_x, stop2_y, T, then o9, o10, ...
};

// Every monomial an optics output of this kind can have: outputs named like *x are odd in the
// (x, dx) pair and even in (y, dy); *y the other way round; T even in both; lambda and zoom free.
std::vector<std::vector<poly::Exponents>> optics_pattern(const SyntheticShape& shape);

// One system on that pattern with random coefficients (seeded), keeping each non-linear term
// with probability `keep` (1: the full pattern).
poly::PolySystem optics_system(const SyntheticShape& shape, std::uint64_t seed, const std::string& name,
                               double keep = 1.0);

// `count` ghosts "ghost_i_j" with the same pattern and different coefficients; a fraction
// `pruned` of them lose a few terms (as term pruning does), so their patterns differ slightly.
std::vector<poly::PolySystem> ghost_family(int count, const SyntheticShape& shape, std::uint64_t seed,
                                           double pruned = 0.0);

// Random physical inputs inside each variable's normalized domain |u| <= 1 (SoA, n rays).
std::vector<std::vector<double>> random_rays(const poly::PolySystem& s, std::size_t n, std::uint64_t seed);

// Reference value and the sum of the absolute values of the terms (the scale rounding errors
// are relative to) of every output at one ray, in long double.
struct Reference {
  std::vector<double> value, magnitude;
};
Reference reference(const poly::PolySystem& s, const double* physical);

} // namespace polyc::testing
