// Blocked Householder least squares: exact recovery, independence of the blocking, orthogonal
// residuals, and clear errors for underdetermined and rank-deficient designs.
#include "compiler/fit/householder.h"
#include "compiler/fit/rng.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace polyc::fit;

namespace {
// Random m × n design, column-major copy made per block by the caller.
std::vector<double> random_matrix(int m, int n, std::uint64_t seed) {
  Xoshiro256 rng(seed);
  std::vector<double> a(std::size_t(m) * n);
  for (double& v : a) v = rng.uniform(-1, 1);
  return a; // row-major
}

std::vector<double> solve_in_blocks(const std::vector<double>& A, int m, int n, const std::vector<double>& b, int block,
                                    double* rss = nullptr) {
  StreamingQR qr(n);
  for (int start = 0; start < m; start += block) {
    const int k = std::min(block, m - start);
    std::vector<double> blk(std::size_t(k) * n), rhs(k);
    for (int i = 0; i < k; ++i) {
      for (int j = 0; j < n; ++j) blk[std::size_t(j) * k + i] = A[std::size_t(start + i) * n + j];
      rhs[i] = b[start + i];
    }
    qr.add_rows(blk.data(), rhs.data(), k);
  }
  CHECK(qr.rows() == std::size_t(m));
  if (rss) *rss = qr.residual_sum_of_squares();
  return qr.solve(1e-12);
}
} // namespace

TEST_CASE("consistent systems are solved exactly, whatever the blocking", "[fit][qr]") {
  const int m = 500, n = 12;
  const auto A = random_matrix(m, n, 1);
  std::vector<double> c(n), b(m, 0.0);
  for (int j = 0; j < n; ++j) c[j] = j - 5.5;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) b[i] += A[std::size_t(i) * n + j] * c[j];
  for (int block : {1, 7, 64, 500}) {
    double rss = -1;
    const auto x = solve_in_blocks(A, m, n, b, block, &rss);
    for (int j = 0; j < n; ++j) CHECK(x[j] == Approx(c[j]).margin(1e-11));
    CHECK(rss < 1e-20);
  }
}

TEST_CASE("the least-squares residual is orthogonal to the columns", "[fit][qr]") {
  const int m = 300, n = 9;
  const auto A = random_matrix(m, n, 2);
  Xoshiro256 rng(9);
  std::vector<double> b(m);
  for (double& v : b) v = rng.uniform(-3, 3);
  double rss = 0;
  const auto x = solve_in_blocks(A, m, n, b, 50, &rss);
  std::vector<double> r(m);
  double r2 = 0;
  for (int i = 0; i < m; ++i) {
    double s = -b[i];
    for (int j = 0; j < n; ++j) s += A[std::size_t(i) * n + j] * x[j];
    r[i] = s;
    r2 += s * s;
  }
  CHECK(rss == Approx(r2).epsilon(1e-10)); // the accumulated RSS is the true one
  for (int j = 0; j < n; ++j) {
    double dot = 0;
    for (int i = 0; i < m; ++i) dot += A[std::size_t(i) * n + j] * r[i];
    CHECK(std::abs(dot) < 1e-11);
  }
}

TEST_CASE("a Vandermonde design at degree 12 is solved to near rounding", "[fit][qr]") {
  // Monomials u^0..u^12 on [0, 1]: cond ≈ 1e8 for the design, 1e16 for the normal equations,
  // which would lose every digit. Householder keeps the fitted values at rounding level.
  const int m = 2000, n = 13;
  std::vector<double> A(std::size_t(m) * n), b(m);
  for (int i = 0; i < m; ++i) {
    const double u = (i + 0.5) / m;
    double p = 1;
    for (int j = 0; j < n; ++j, p *= u) A[std::size_t(i) * n + j] = p;
    b[i] = std::exp(u);
  }
  double rss = 0;
  const auto x = solve_in_blocks(A, m, n, b, 256, &rss);
  double worst = 0;
  for (int i = 0; i < m; ++i) {
    double s = 0;
    for (int j = n - 1; j >= 0; --j) s = s * ((i + 0.5) / m) + x[j];
    worst = std::max(worst, std::abs(s - b[i]));
  }
  CHECK(worst < 1e-12); // the degree-12 truncation error of exp on [0, 1] is ~1e-11 / 13! ≈ 1e-16
}

TEST_CASE("underdetermined and rank-deficient designs are reported, not solved", "[fit][qr]") {
  {
    StreamingQR qr(5);
    std::vector<double> blk(3 * 5, 1.0), rhs(3, 1.0);
    qr.add_rows(blk.data(), rhs.data(), 3);
    CHECK_THROWS_WITH(qr.solve(1e-12), Catch::Contains("underdetermined"));
  }
  {
    const int m = 100, n = 3;
    auto A = random_matrix(m, n, 4);
    for (int i = 0; i < m; ++i) A[std::size_t(i) * n + 2] = 2 * A[std::size_t(i) * n + 0] - A[std::size_t(i) * n + 1];
    std::vector<double> b(m, 1.0);
    StreamingQR qr(n);
    std::vector<double> blk(std::size_t(m) * n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) blk[std::size_t(j) * m + i] = A[std::size_t(i) * n + j];
    qr.add_rows(blk.data(), b.data(), m);
    CHECK(qr.independence() < 1e-14);
    CHECK_THROWS_WITH(qr.solve(1e-11, {"a", "b", "c"}), Catch::Contains("rank-deficient") && Catch::Contains("'c'"));
  }
}
