// Row-block Householder QR (see householder.h).
#include "compiler/fit/householder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace polyc::fit {

StreamingQR::StreamingQR(int n, int rhs)
    : n_(n), rhs_(rhs), R_(std::size_t(n) * n, 0.0), z_(std::size_t(n) * rhs, 0.0), rss_(rhs, 0.0), colnorm2_(n, 0.0) {
  if (n < 1 || rhs < 1) throw FitError("fit: a least-squares problem needs at least one unknown");
}

void StreamingQR::add_rows(double* block, double* b, int k) {
  if (k <= 0) return;
  const int n = n_;
  for (int j = 0; j < n; ++j) {
    const double* col = block + std::size_t(j) * k;
    double s = 0.0;
    for (int i = 0; i < k; ++i) s += col[i] * col[i];
    colnorm2_[j] += s;
  }
  for (int j = 0; j < n; ++j) {
    double* vj = block + std::size_t(j) * k; // the Householder vector's tail (block rows)
    double& rjj = R_[std::size_t(j) * n + j];
    double tail2 = 0.0;
    for (int i = 0; i < k; ++i) tail2 += vj[i] * vj[i];
    if (tail2 == 0.0) continue; // nothing below R_jj to annihilate
    const double norm = std::sqrt(rjj * rjj + tail2);
    const double alpha = rjj > 0 ? -norm : norm; // the sign that avoids cancellation in v0
    const double v0 = rjj - alpha;
    const double tau = -1.0 / (alpha * v0); // H = I − τ v vᵀ, v = (v0, vj)
    // Apply H to the remaining columns of [R; block] and to [z; b].
    for (int l = j + 1; l < n; ++l) {
      double* cl = block + std::size_t(l) * k;
      double& rjl = R_[std::size_t(j) * n + l];
      double s = v0 * rjl;
      for (int i = 0; i < k; ++i) s += vj[i] * cl[i];
      s *= tau;
      rjl -= s * v0;
      for (int i = 0; i < k; ++i) cl[i] -= s * vj[i];
    }
    for (int r = 0; r < rhs_; ++r) {
      double* br = b + std::size_t(r) * k;
      double& zj = z_[std::size_t(r) * n + j];
      double s = v0 * zj;
      for (int i = 0; i < k; ++i) s += vj[i] * br[i];
      s *= tau;
      zj -= s * v0;
      for (int i = 0; i < k; ++i) br[i] -= s * vj[i];
    }
    rjj = alpha;
  }
  // What is left of b is orthogonal to the column space: its norm is the residual.
  for (int r = 0; r < rhs_; ++r) {
    const double* br = b + std::size_t(r) * k;
    double s = 0.0;
    for (int i = 0; i < k; ++i) s += br[i] * br[i];
    rss_[r] += s;
  }
  rows_ += std::size_t(k);
}

double StreamingQR::column_norm(int j) const { return std::sqrt(colnorm2_[j]); }

double StreamingQR::independence() const {
  double m = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n_; ++j) {
    const double c = column_norm(j);
    m = std::min(m, c > 0 ? std::abs(R_[std::size_t(j) * n_ + j]) / c : 0.0);
  }
  return m;
}

std::vector<double> StreamingQR::solve(double rank_tolerance, const std::vector<std::string>& column_names) const {
  const int n = n_;
  if (rows_ < std::size_t(n))
    throw FitError("fit: " + std::to_string(rows_) + " rays for " + std::to_string(n) +
                   " coefficients: the problem is underdetermined (sample more rays or lower the degree)");
  for (int j = 0; j < n; ++j) {
    const double c = column_norm(j);
    const double d = std::abs(R_[std::size_t(j) * n + j]);
    if (!std::isfinite(d) || !std::isfinite(c))
      throw FitError("fit: non-finite values in the design matrix (an input sample is NaN or infinite)");
    if (c == 0.0 || d <= rank_tolerance * c) {
      const std::string name = j < int(column_names.size()) ? "'" + column_names[j] + "'" : std::to_string(j);
      throw FitError("fit: rank-deficient design: basis function " + name +
                     (c == 0.0 ? " vanishes on every sample"
                               : " is a combination of lower ones over the samples (relative independence " +
                                     std::to_string(d / c) + ")") +
                     "; the sample domain is degenerate for this basis (vary the inputs it uses, or lower the "
                     "degree)");
    }
  }
  std::vector<double> c(std::size_t(n) * rhs_, 0.0);
  for (int r = 0; r < rhs_; ++r) {
    double* cr = c.data() + std::size_t(r) * n;
    const double* zr = z_.data() + std::size_t(r) * n;
    for (int j = n - 1; j >= 0; --j) {
      double s = zr[j];
      const double* Rj = R_.data() + std::size_t(j) * n;
      for (int l = j + 1; l < n; ++l) s -= Rj[l] * cr[l];
      cr[j] = s / Rj[j];
    }
  }
  return c;
}

std::vector<double> solve_dense(const std::vector<double>& A, int m, int n, const std::vector<double>& b,
                                double rank_tolerance, double* rss) {
  StreamingQR qr(n, 1);
  std::vector<double> block(std::size_t(m) * n), rhs(b.begin(), b.begin() + m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) block[std::size_t(j) * m + i] = A[std::size_t(i) * n + j];
  qr.add_rows(block.data(), rhs.data(), m);
  std::vector<double> c = qr.solve(rank_tolerance);
  if (rss) *rss = qr.residual_sum_of_squares();
  return c;
}

} // namespace polyc::fit
