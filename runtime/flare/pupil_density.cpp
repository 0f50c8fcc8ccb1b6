// Footprint ratios from mapped grid cells, the weights built from them, and the two-level
// inverse-CDF warp (row by its marginal, then the cell within the row), which keeps the
// stratification of the unit-square samples.
#include "runtime/flare/pupil_density.h"

#include <algorithm>
#include <cmath>

namespace polyc::flare {
namespace {
constexpr int n = PupilDensity::kCells;
std::size_t cell(int i, int j) { return std::size_t(j) * n + std::size_t(i); }
std::size_t node(int i, int j) { return std::size_t(j) * (n + 1) + std::size_t(i); }
} // namespace

PupilDensity::PupilDensity(double x0, double y0, double x1, double y1)
    : x0_(x0), y0_(y0), x1_(x1), y1_(y1), ratio_(std::size_t(n) * n, -1.0f) {
  build_cdfs(std::vector<double>(std::size_t(n) * n, 1.0));
}

PupilDensity::PupilDensity(double x0, double y0, double x1, double y1, const std::vector<double>& sx,
                           const std::vector<double>& sy, const std::vector<std::uint8_t>& live, bool importance)
    : x0_(x0), y0_(y0), x1_(x1), y1_(y1), ratio_(std::size_t(n) * n, -1.0f) {
  const double cell_area = area() / (double(n) * n);
  std::vector<std::uint8_t> live_cell(std::size_t(n) * n, 0);
  std::vector<double> known;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::size_t a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1), d = node(i, j + 1);
      live_cell[cell(i, j)] = live[a] | live[b] | live[c] | live[d];
      // Mapped quadrilateral's area: half the cross product of its diagonals.
      const double area = 0.5 * std::abs((sx[c] - sx[a]) * (sy[d] - sy[b]) - (sy[c] - sy[a]) * (sx[d] - sx[b]));
      if (std::isfinite(area)) {
        ratio_[cell(i, j)] = static_cast<float>(area / cell_area);
        if (live_cell[cell(i, j)]) known.push_back(area / cell_area);
      }
    }
  // Dilate the live mask by one cell: the nodes sample one wavelength, the rays of others
  // shift a little.
  std::vector<std::uint8_t> grown = live_cell;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (live_cell[cell(i, j)])
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di)
            if (i + di >= 0 && i + di < n && j + dj >= 0 && j + dj < n) grown[cell(i + di, j + dj)] = 1;
  live_cells_ = static_cast<int>(std::count(grown.begin(), grown.end(), 1));
  if (live_cells_ == 0) { // nothing seen: uniform, the samples will find what there is
    build_cdfs(std::vector<double>(std::size_t(n) * n, 1.0));
    return;
  }
  double median = 1.0;
  if (!known.empty()) {
    std::nth_element(known.begin(), known.begin() + known.size() / 2, known.end());
    median = std::max(known[known.size() / 2], 1e-12);
  }
  std::vector<double> weight(std::size_t(n) * n);
  double live_sum = 0;
  for (std::size_t c = 0; c < weight.size(); ++c) {
    if (!grown[c]) continue;
    // √ratio: halfway between uniform pupil sampling (dense where the ghost is bright) and
    // uniform sensor density (∝ ratio, even relative noise): bright cores stay clean and the
    // faint spread-out parts still get samples. Bounded to 1/100..100 of the median ratio so
    // caustics (ratio -> 0) keep samples and one extreme cell cannot starve the rest.
    const double r = ratio_[c] > 0 ? double(ratio_[c]) : median;
    weight[c] = importance ? std::sqrt(std::clamp(r, 0.01 * median, 100.0 * median)) : 1.0;
    live_sum += weight[c];
  }
  const double floor = 0.01 * live_sum / live_cells_;
  for (std::size_t c = 0; c < weight.size(); ++c)
    if (!grown[c]) weight[c] = floor;
  build_cdfs(weight);
}

void PupilDensity::build_cdfs(const std::vector<double>& weight) {
  row_cdf_.assign(n + 1, 0.0);
  cell_cdf_.assign(std::size_t(n) * (n + 1), 0.0);
  pdf_.assign(std::size_t(n) * n, 0.0);
  double total = 0;
  for (int j = 0; j < n; ++j) {
    double row = 0;
    for (int i = 0; i < n; ++i) {
      row += weight[cell(i, j)];
      cell_cdf_[std::size_t(j) * (n + 1) + std::size_t(i) + 1] = row;
    }
    for (int i = 1; i <= n; ++i) cell_cdf_[std::size_t(j) * (n + 1) + std::size_t(i)] /= row;
    total += row;
    row_cdf_[std::size_t(j) + 1] = total;
  }
  for (double& v : row_cdf_) v /= total;
  const double cell_area = area() / (double(n) * n);
  for (std::size_t c = 0; c < pdf_.size(); ++c) pdf_[c] = weight[c] / total / cell_area;
}

PupilDensity::Point PupilDensity::warp(double u, double v) const {
  // Row j with row_cdf[j] <= v < row_cdf[j+1], then the cell within it the same way.
  auto find = [](const double* cdf, double t) {
    int k = static_cast<int>(std::upper_bound(cdf + 1, cdf + n, t) - (cdf + 1));
    return std::clamp(k, 0, n - 1);
  };
  const int j = find(row_cdf_.data(), v);
  const double fv = std::clamp((v - row_cdf_[j]) / (row_cdf_[j + 1] - row_cdf_[j]), 0.0, 1.0);
  const double* row = &cell_cdf_[std::size_t(j) * (n + 1)];
  const int i = find(row, u);
  const double fu = std::clamp((u - row[i]) / (row[i + 1] - row[i]), 0.0, 1.0);
  const double cw = (x1_ - x0_) / n, ch = (y1_ - y0_) / n;
  return {x0_ + (i + fu) * cw, y0_ + (j + fv) * ch, pdf_[cell(i, j)], ratio_[cell(i, j)]};
}

} // namespace polyc::flare
