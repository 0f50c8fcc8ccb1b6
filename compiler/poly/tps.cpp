// Tps arithmetic: truncated products by homogeneous blocks, order-by-order recurrences for
// reciprocal, division and sqrt, and elementary functions through series of the constant part.
#include "compiler/poly/tps.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace polyc::poly {

// Internal kernels with access to Tps storage.
class TpsOps {
public:
  // r[block da+db] += scale * (a[block da] * b[block db]), skipping zero coefficients so that
  // structurally zero terms stay exactly zero.
  static void block_mul_acc(const MonomialTable& t, const double* a, int da, const double* b, int db, double* r,
                            double scale) {
    const std::size_t na = t.block_size(da), nb = t.block_size(db);
    const double* A = a + t.block_begin(da);
    const double* B = b + t.block_begin(db);
    double* R = r + t.block_begin(da + db);
    thread_local std::vector<std::uint32_t> nz_index;
    thread_local std::vector<double> nz_value;
    nz_index.clear();
    nz_value.clear();
    for (std::size_t ib = 0; ib < nb; ++ib)
      if (B[ib] != 0.0) {
        nz_index.push_back(static_cast<std::uint32_t>(ib));
        nz_value.push_back(B[ib]);
      }
    if (nz_index.empty()) return;
    const std::size_t nnz = nz_index.size();
    const std::uint32_t* idx = nz_index.data();
    const double* val = nz_value.data();
    if (t.has_product_tables()) {
      const std::uint32_t* T = t.product(da, db).data();
      for (std::size_t ia = 0; ia < na; ++ia) {
        const double av = A[ia];
        if (av == 0.0) continue;
        const double s = av * scale;
        const std::uint32_t* row = T + ia * nb;
        for (std::size_t k = 0; k < nnz; ++k) R[row[idx[k]]] += s * val[k];
      }
    } else {
      const int d = da + db, V = t.variables();
      for (std::size_t ia = 0; ia < na; ++ia) {
        const double av = A[ia];
        if (av == 0.0) continue;
        const double s = av * scale;
        const Exponents& ea = t.exponents(t.block_begin(da) + ia);
        for (std::size_t k = 0; k < nnz; ++k) {
          Exponents e = t.exponents(t.block_begin(db) + idx[k]);
          for (int v = 0; v < V; ++v) e[v] = static_cast<std::uint8_t>(e[v] + ea[v]);
          R[t.rank_in_block(e, d)] += s * val[k];
        }
      }
    }
  }

  static bool block_is_zero(const MonomialTable& t, const double* a, int d) {
    const double* A = a + t.block_begin(d);
    return std::all_of(A, A + t.block_size(d), [](double c) { return c == 0.0; });
  }

  static Tps zero_like(const Tps& a) { return Tps(a.table_); }
  static std::vector<double>& c(Tps& a) { return a.coeffs_; }
  static const std::vector<double>& c(const Tps& a) { return a.coeffs_; }

  // Σ_k coeffs[k] h^k for a series h without constant part (Horner; h^(N+1) vanishes).
  static Tps horner(const std::vector<double>& coeffs, const Tps& h) {
    Tps r = zero_like(h);
    c(r)[0] = coeffs.back();
    for (int k = static_cast<int>(coeffs.size()) - 2; k >= 0; --k) {
      r = r * h;
      c(r)[0] += coeffs[k];
    }
    return r;
  }

  // a without its constant part.
  static Tps nonconstant(const Tps& a) {
    Tps h = a;
    c(h)[0] = 0.0;
    return h;
  }
};

namespace {
const std::shared_ptr<const MonomialTable>& require_table(const Tps& a, const char* what) {
  if (!a.has_table()) throw TpsError(std::string("Tps: ") + what + " needs a series, not a bare constant");
  return a.table();
}
} // namespace

Tps::Tps(std::shared_ptr<const MonomialTable> table) : table_(std::move(table)) {
  if (!table_) throw TpsError("Tps: null monomial table");
  coeffs_.assign(table_->size(), 0.0);
}

Tps Tps::variable(const std::shared_ptr<const MonomialTable>& table, int v, double value_at_origin) {
  Tps t(table);
  if (v < 0 || v >= table->variables())
    throw TpsError("Tps: variable index " + std::to_string(v) + " out of range 0.." +
                   std::to_string(table->variables() - 1));
  t.coeffs_[0] = value_at_origin;
  if (table->degree() >= 1) {
    Exponents e{};
    e[v] = 1;
    t.coeffs_[table->index_of(e)] = 1.0;
  }
  return t;
}

void Tps::adopt(const Tps& other) {
  if (table_ || !other.table_) return;
  table_ = other.table_;
  coeffs_.assign(table_->size(), 0.0);
  coeffs_[0] = constant_;
}

void Tps::check_compatible(const Tps& other) const {
  if (table_ && other.table_ && table_ != other.table_)
    throw TpsError("Tps: mismatched series: (V=" + std::to_string(variables()) + ", N=" + std::to_string(degree()) +
                   ") with (V=" + std::to_string(other.variables()) + ", N=" + std::to_string(other.degree()) + ")");
}

double Tps::coefficient(std::size_t i) const {
  if (!table_) return i == 0 ? constant_ : 0.0;
  return i < coeffs_.size() ? coeffs_[i] : 0.0;
}

double Tps::coefficient(const Exponents& e) const {
  if (!table_) {
    for (auto x : e)
      if (x) return 0.0;
    return constant_;
  }
  std::ptrdiff_t i = table_->index_of(e);
  return i < 0 ? 0.0 : coeffs_[i];
}

void Tps::set_coefficient(const Exponents& e, double value) {
  std::ptrdiff_t i = require_table(*this, "set_coefficient")->index_of(e);
  if (i < 0) throw TpsError("Tps: monomial beyond the truncation degree");
  coeffs_[i] = value;
}

const std::vector<double>& Tps::coefficients() const {
  require_table(*this, "coefficients()");
  return coeffs_;
}
std::vector<double>& Tps::coefficients() {
  require_table(*this, "coefficients()");
  return coeffs_;
}

std::vector<int> Tps::nonzero_per_degree(double rel_tolerance) const {
  std::vector<int> counts(degree() + 1, 0);
  if (!table_) {
    counts[0] = constant_ != 0.0;
    return counts;
  }
  double largest = 0.0;
  for (double x : coeffs_) largest = std::max(largest, std::abs(x));
  const double threshold = rel_tolerance * largest;
  for (std::size_t i = 0; i < coeffs_.size(); ++i)
    if (coeffs_[i] != 0.0 && std::abs(coeffs_[i]) > threshold) ++counts[table_->total_degree(i)];
  return counts;
}

bool Tps::is_zero() const {
  if (!table_) return constant_ == 0.0;
  return std::all_of(coeffs_.begin(), coeffs_.end(), [](double x) { return x == 0.0; });
}

Tps& Tps::operator+=(const Tps& b) {
  check_compatible(b);
  if (!table_ && !b.table_) {
    constant_ += b.constant_;
    return *this;
  }
  adopt(b);
  if (!b.table_) {
    coeffs_[0] += b.constant_;
    return *this;
  }
  for (std::size_t i = 0; i < coeffs_.size(); ++i) coeffs_[i] += b.coeffs_[i];
  return *this;
}

Tps& Tps::operator-=(const Tps& b) {
  check_compatible(b);
  if (!table_ && !b.table_) {
    constant_ -= b.constant_;
    return *this;
  }
  adopt(b);
  if (!b.table_) {
    coeffs_[0] -= b.constant_;
    return *this;
  }
  for (std::size_t i = 0; i < coeffs_.size(); ++i) coeffs_[i] -= b.coeffs_[i];
  return *this;
}

Tps& Tps::operator*=(const Tps& b) { return *this = *this * b; }
Tps& Tps::operator/=(const Tps& b) { return *this = *this / b; }

Tps& Tps::operator+=(double c) {
  if (table_) coeffs_[0] += c;
  else constant_ += c;
  return *this;
}
Tps& Tps::operator-=(double c) { return *this += -c; }
Tps& Tps::operator*=(double c) {
  if (!table_) {
    constant_ *= c;
    return *this;
  }
  for (double& x : coeffs_) x *= c;
  return *this;
}
Tps& Tps::operator/=(double c) {
  if (c == 0.0) throw TpsError("Tps: division by zero");
  return *this *= 1.0 / c;
}

Tps Tps::operator-() const {
  Tps r = *this;
  return r *= -1.0;
}

Tps operator*(const Tps& a, const Tps& b) {
  a.check_compatible(b);
  if (!a.table_) return b * a.constant_;
  if (!b.table_) return a * b.constant_;
  const MonomialTable& t = *a.table_;
  Tps r(a.table_);
  const int N = t.degree();
  for (int da = 0; da <= N; ++da) {
    if (TpsOps::block_is_zero(t, a.coeffs_.data(), da)) continue;
    for (int db = 0; da + db <= N; ++db)
      TpsOps::block_mul_acc(t, a.coeffs_.data(), da, b.coeffs_.data(), db, r.coeffs_.data(), 1.0);
  }
  return r;
}

Tps operator/(const Tps& a, const Tps& c) {
  a.check_compatible(c);
  if (!c.table_) {
    if (c.constant_ == 0.0) throw TpsError("Tps: division by a series with zero constant part");
    return a / c.constant_;
  }
  Tps num = a;
  num.adopt(c);
  const MonomialTable& t = *c.table_;
  const double c0 = c.coeffs_[0];
  if (c0 == 0.0) throw TpsError("Tps: division by a series with zero constant part");
  // Order by order: q^(d) = (a^(d) - Σ_{k=1..d} c^(k) q^(d-k)) / c0.
  Tps q(c.table_);
  double* Q = q.coeffs_.data();
  const double* A = num.coeffs_.data();
  const double* C = c.coeffs_.data();
  const double inv = 1.0 / c0;
  for (int d = 0; d <= t.degree(); ++d) {
    for (int k = 1; k <= d; ++k) TpsOps::block_mul_acc(t, C, k, Q, d - k, Q, -1.0);
    const std::size_t begin = t.block_begin(d), end = t.block_begin(d + 1);
    for (std::size_t i = begin; i < end; ++i)
      if (Q[i] != 0.0 || A[i] != 0.0) Q[i] = (A[i] + Q[i]) * inv;
  }
  return q;
}

Tps operator/(double c, const Tps& a) { return reciprocal(a) * c; }

Tps reciprocal(const Tps& a) {
  if (!a.has_table()) {
    if (a.constant_term() == 0.0) throw TpsError("Tps: reciprocal of a series with zero constant part");
    return Tps(1.0 / a.constant_term());
  }
  return Tps(1.0) / a;
}

Tps sqrt(const Tps& a) {
  const double a0 = a.constant_term();
  if (a0 < 0.0 || std::isnan(a0))
    throw TpsError("Tps: sqrt of a series whose constant part is negative (" + std::to_string(a0) + ")");
  if (!a.has_table()) return Tps(std::sqrt(a0));
  if (a0 == 0.0) {
    if (a.is_zero()) return a;
    throw TpsError("Tps: sqrt of a series whose constant part is 0 is not analytic");
  }
  const MonomialTable& t = *a.table();
  // Order by order: b^(d) = (a^(d) - Σ_{k=1..d-1} b^(k) b^(d-k)) / (2 b0), the sum taken once per
  // unordered pair (about half a multiplication in all).
  Tps b = TpsOps::zero_like(a);
  double* B = TpsOps::c(b).data();
  const double* A = TpsOps::c(a).data();
  const double b0 = std::sqrt(a0);
  B[0] = b0;
  const double inv = 1.0 / (2.0 * b0);
  for (int d = 1; d <= t.degree(); ++d) {
    for (int k = 1; 2 * k <= d; ++k) TpsOps::block_mul_acc(t, B, k, B, d - k, B, 2 * k == d ? -1.0 : -2.0);
    const std::size_t begin = t.block_begin(d), end = t.block_begin(d + 1);
    for (std::size_t i = begin; i < end; ++i)
      if (B[i] != 0.0 || A[i] != 0.0) B[i] = (A[i] + B[i]) * inv;
  }
  return b;
}

Tps pow(const Tps& a, double p) {
  const double a0 = a.constant_term();
  const bool natural = p >= 0 && p == std::floor(p) && p <= 64;
  if (!a.has_table()) return Tps(std::pow(a0, p));
  if (natural) {
    // Exact for any constant part: binary powering.
    Tps result(1.0), base = a;
    for (unsigned n = static_cast<unsigned>(p); n; n >>= 1) {
      if (n & 1) result = result * base;
      if (n > 1) base = base * base;
    }
    result += 0.0 * a; // adopt the table when p == 0
    return result;
  }
  if (a0 <= 0.0)
    throw TpsError("Tps: pow with a non-integer exponent needs a positive constant part (got " + std::to_string(a0) +
                   ")");
  // a^p = a0^p (1 + h/a0)^p: binomial series.
  const int N = a.degree();
  std::vector<double> c(N + 1);
  double binom = 1.0, scale = std::pow(a0, p);
  for (int k = 0; k <= N; ++k) {
    c[k] = scale * binom;
    binom *= (p - k) / (k + 1);
    scale /= a0;
  }
  return TpsOps::horner(c, TpsOps::nonconstant(a));
}

Tps exp(const Tps& a) {
  const double a0 = a.constant_term();
  if (!a.has_table()) return Tps(std::exp(a0));
  std::vector<double> c(a.degree() + 1);
  double term = std::exp(a0);
  for (int k = 0; k <= a.degree(); ++k) {
    c[k] = term;
    term /= (k + 1);
  }
  return TpsOps::horner(c, TpsOps::nonconstant(a));
}

Tps log(const Tps& a) {
  const double a0 = a.constant_term();
  if (a0 <= 0.0)
    throw TpsError("Tps: log of a series whose constant part is not positive (" + std::to_string(a0) + ")");
  if (!a.has_table()) return Tps(std::log(a0));
  std::vector<double> c(a.degree() + 1);
  c[0] = std::log(a0);
  double inv_pow = 1.0;
  for (int k = 1; k <= a.degree(); ++k) {
    inv_pow /= a0;
    c[k] = (k % 2 ? 1.0 : -1.0) * inv_pow / k;
  }
  return TpsOps::horner(c, TpsOps::nonconstant(a));
}

namespace {
// Taylor coefficients of sin (phase 0) or cos (phase 1) at a0: derivatives cycle with period 4.
std::vector<double> trig_coefficients(double a0, int N, int phase) {
  const double s = std::sin(a0), c = std::cos(a0);
  const double cycle[4] = {s, c, -s, -c};
  std::vector<double> out(N + 1);
  double factorial = 1.0;
  for (int k = 0; k <= N; ++k) {
    if (k > 0) factorial *= k;
    out[k] = cycle[(k + phase) % 4] / factorial;
  }
  return out;
}
} // namespace

Tps sin(const Tps& a) {
  if (!a.has_table()) return Tps(std::sin(a.constant_term()));
  return TpsOps::horner(trig_coefficients(a.constant_term(), a.degree(), 0), TpsOps::nonconstant(a));
}

Tps cos(const Tps& a) {
  if (!a.has_table()) return Tps(std::cos(a.constant_term()));
  return TpsOps::horner(trig_coefficients(a.constant_term(), a.degree(), 1), TpsOps::nonconstant(a));
}

Tps atan(const Tps& a) {
  const double a0 = a.constant_term();
  if (!a.has_table()) return Tps(std::atan(a0));
  // atan'(a0 + h) = 1 / ((1 + a0²) + 2 a0 h + h²): univariate series division, then integrate.
  const int N = a.degree();
  std::vector<double> q(N + 1, 0.0), c(N + 1, 0.0);
  const double p0 = 1.0 + a0 * a0, p1 = 2.0 * a0;
  for (int k = 0; k <= N; ++k) {
    double s = k == 0 ? 1.0 : 0.0;
    if (k >= 1) s -= p1 * q[k - 1];
    if (k >= 2) s -= q[k - 2];
    q[k] = s / p0;
  }
  c[0] = std::atan(a0);
  for (int k = 1; k <= N; ++k) c[k] = q[k - 1] / k;
  return TpsOps::horner(c, TpsOps::nonconstant(a));
}

Tps abs(const Tps& a) {
  const double a0 = a.constant_term();
  if (a0 == 0.0 && !a.is_zero()) throw TpsError("Tps: abs of a series with zero constant part is not analytic");
  return a0 < 0.0 ? -a : a;
}

Tps Tps::derivative(int v) const {
  const auto& table = require_table(*this, "derivative");
  if (v < 0 || v >= table->variables()) throw TpsError("Tps: derivative variable out of range");
  Tps r(table);
  for (std::size_t i = 1; i < coeffs_.size(); ++i) {
    const int e = table->exponents(i)[v];
    if (e == 0 || coeffs_[i] == 0.0) continue;
    r.coeffs_[table->lower(i, v)] += e * coeffs_[i];
  }
  return r;
}

Tps Tps::integral(int v) const {
  const auto& table = require_table(*this, "integral");
  if (v < 0 || v >= table->variables()) throw TpsError("Tps: integral variable out of range");
  Tps r(table);
  for (std::size_t i = 0; i < coeffs_.size(); ++i) {
    if (coeffs_[i] == 0.0) continue;
    const std::ptrdiff_t j = table->raise(i, v);
    if (j >= 0) r.coeffs_[j] = coeffs_[i] / (table->exponents(i)[v] + 1);
  }
  return r;
}

Tps Tps::truncated(int n) const {
  if (!table_ || n >= degree()) return *this;
  if (n < 0) throw TpsError("Tps: negative truncation degree");
  Tps r = *this;
  std::fill(r.coeffs_.begin() + table_->block_begin(n + 1), r.coeffs_.end(), 0.0);
  return r;
}

Tps Tps::with_degree(int n) const {
  if (!table_) return *this;
  Tps r(MonomialTable::get(variables(), n));
  const std::size_t count = std::min(r.coeffs_.size(), coeffs_.size());
  // Graded order with the same V is a common prefix for both degrees.
  std::copy(coeffs_.begin(), coeffs_.begin() + count, r.coeffs_.begin());
  return r;
}

namespace {
template <class T> T evaluate_series(const MonomialTable& t, const std::vector<double>& c, const T* point) {
  thread_local std::vector<T> monomial;
  monomial.resize(t.size());
  monomial[0] = T(1);
  T sum = T(c[0]);
  for (std::size_t i = 1; i < t.size(); ++i) {
    int v = 0;
    while (t.exponents(i)[v] == 0) ++v;
    monomial[i] = monomial[t.lower(i, v)] * point[v];
    if (c[i] != 0.0) sum += T(c[i]) * monomial[i];
  }
  return sum;
}
} // namespace

double Tps::evaluate(const double* point) const {
  if (!table_) return constant_;
  return evaluate_series<double>(*table_, coeffs_, point);
}

float Tps::evaluate(const float* point) const {
  if (!table_) return static_cast<float>(constant_);
  return evaluate_series<float>(*table_, coeffs_, point);
}

} // namespace polyc::poly
