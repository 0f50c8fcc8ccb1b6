// The inverse of a polynomial map as a truncated power series (differential-algebra map
// inversion): for f with f(0) = 0 and an invertible linear part L, the g with f ∘ g = id to the
// truncation degree, by fixed-point iteration g ← L⁻¹ (id − N ∘ g) on the nonlinear part N = f − L.
#pragma once
#include "compiler/poly/tps_system.h"

#include <vector>

namespace polyc::poly {

// Inverse of the square matrix m (Gauss–Jordan with partial pivoting); throws TpsError when
// m is singular (a pivot below 1e-14 of the largest entry).
std::vector<std::vector<double>> invert_matrix(const std::vector<std::vector<double>>& m);

// f: V outputs over V variables, constant part 0 (|c| <= 1e-12 is taken as 0). Returns g over the
// same (V, N) with f ∘ g = id and g ∘ f = id up to degree N. Each iteration makes one more degree
// exact, so N iterations suffice. Throws TpsError when f is not square, has a constant part or
// its linear part is singular.
TpsSystem inverse(const TpsSystem& f);

} // namespace polyc::poly
