// Least squares by Householder QR, one block of rows at a time: the design matrix of 10^5 rays ×
// a few hundred terms is never stored. Each block is annihilated below the running triangular
// factor R, so only R (n × n), Qᵀb and the residual sum of squares persist. Backward stable; no
// normal equations (whose condition number is the square of the design matrix's).
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace polyc::fit {

// A fit that cannot be trusted: too few rays, a degenerate domain, a rank-deficient design,
// non-finite data. The message says which and what to change.
struct FitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StreamingQR {
public:
  // n unknowns, `rhs` right-hand sides sharing the design (outputs with the same basis).
  explicit StreamingQR(int n, int rhs = 1);

  int columns() const { return n_; }
  std::size_t rows() const { return rows_; }

  // Append k rows. `block` is column-major (k × n: column j at block[j * k]), `b` is column-major
  // k × rhs; both are overwritten (scratch). Rows should already carry their weights √w.
  void add_rows(double* block, double* b, int k);

  // The least-squares solution (column-major n × rhs). Throws FitError naming the first column
  // whose distance from the span of the previous ones is below rank_tolerance × its norm
  // (`column_names` makes the message readable).
  std::vector<double> solve(double rank_tolerance, const std::vector<std::string>& column_names = {}) const;

  // min_j |R_jj| / ||A_j||: how far the design is from rank deficiency (1 for orthogonal columns).
  double independence() const;
  // Residual sum of squares of the least-squares solution, per right-hand side.
  double residual_sum_of_squares(int r = 0) const { return rss_[r]; }
  // The compressed problem: min ||A c − b||² = ||R c − z||² + rss, for subset selection.
  const std::vector<double>& r_factor() const { return R_; } // row-major n × n, upper triangular
  const std::vector<double>& qtb() const { return z_; }      // column-major n × rhs
  double column_norm(int j) const;

private:
  int n_, rhs_;
  std::size_t rows_ = 0;
  std::vector<double> R_, z_, rss_, colnorm2_;
};

// A small dense least-squares problem (m × n row-major, m ≥ n) solved by the same QR: returns the
// coefficients, and the residual sum of squares in *rss when given.
std::vector<double> solve_dense(const std::vector<double>& A, int m, int n, const std::vector<double>& b,
                                double rank_tolerance, double* rss = nullptr);

} // namespace polyc::fit
