// Binned relative L1.
#include "tools/lens_image/image_bins.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace polyc::lens_image {

double binned_relative_l1(const flare::Image& a, const flare::Image& b, int bin) {
  if (a.width() != b.width() || a.height() != b.height())
    throw std::invalid_argument("images of different sizes: " + std::to_string(a.width()) + "x" +
                                std::to_string(a.height()) + " and " + std::to_string(b.width()) + "x" +
                                std::to_string(b.height()));
  if (bin < 1) throw std::invalid_argument("the bin size must be at least 1 pixel");
  const int bw = (a.width() + bin - 1) / bin, bh = (a.height() + bin - 1) / bin;
  std::vector<double> sa(3ull * bw * bh), sb(sa.size());
  for (int j = 0; j < a.height(); ++j)
    for (int i = 0; i < a.width(); ++i)
      for (int c = 0; c < 3; ++c) {
        const std::size_t k = 3ull * ((j / bin) * std::size_t(bw) + i / bin) + c;
        sa[k] += a.pixel(i, j)[c], sb[k] += b.pixel(i, j)[c];
      }
  double diff = 0, norm = 0;
  for (std::size_t k = 0; k < sa.size(); ++k) diff += std::abs(sa[k] - sb[k]), norm += std::abs(sb[k]);
  return norm > 0 ? diff / norm : (diff > 0 ? INFINITY : 0.0);
}

} // namespace polyc::lens_image
