// Comparing two renders beyond their pixel noise: the relative L1 difference of their sums over
// square bins of pixels (what the polynomial-vs-reference check and its noise floor measure).
#pragma once
#include "runtime/flare/film.h"

namespace polyc::lens_image {

// Σ_bins,channels |ΣA − ΣB| / Σ_bins,channels |ΣB| over bins of bin × bin pixels (the last
// row and column of bins take what is left); B is the reference. Throws std::invalid_argument
// for images of different sizes or bin < 1; 0 when B is black and A equals it.
double binned_relative_l1(const flare::Image& a, const flare::Image& b, int bin);

} // namespace polyc::lens_image
