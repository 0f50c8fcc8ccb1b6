// Tps: a truncated power series (multivariate Taylor polynomial) in V <= 8 variables, truncated at
// total degree N <= 15, with dense double coefficients in graded monomial order (MonomialTable).
// It is a drop-in scalar type: the optics templates run on it to produce Taylor expansions.
#pragma once
#include "compiler/poly/monomials.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace polyc::poly {

// Thrown on misuse: mismatched V or N, out-of-range V or N, non-analytic operations.
struct TpsError : std::domain_error {
  using std::domain_error::domain_error;
};

class Tps {
public:
  // A bare constant carries no table; combined with a full series it adopts that series' (V, N).
  // This lets generic optics code write `S t = 0.0;` or `S(1.0)` for any scalar type S.
  Tps(double constant = 0.0) : constant_(constant) {}
  explicit Tps(std::shared_ptr<const MonomialTable> table);
  Tps(int variables, int degree) : Tps(MonomialTable::get(variables, degree)) {}

  // The series value_at_origin + u_v (the v-th independent variable expanded around a point).
  static Tps variable(const std::shared_ptr<const MonomialTable>& table, int v, double value_at_origin = 0.0);
  static Tps variable(int variables, int degree, int v, double value_at_origin = 0.0) {
    return variable(MonomialTable::get(variables, degree), v, value_at_origin);
  }

  bool has_table() const { return table_ != nullptr; }
  const std::shared_ptr<const MonomialTable>& table() const { return table_; }
  int variables() const { return table_ ? table_->variables() : 0; }
  int degree() const { return table_ ? table_->degree() : 0; }
  std::size_t size() const { return table_ ? coeffs_.size() : 1; }

  double constant_term() const { return table_ ? coeffs_[0] : constant_; }
  double coefficient(std::size_t i) const;
  double coefficient(const Exponents& e) const;
  void set_coefficient(const Exponents& e, double value);
  const std::vector<double>& coefficients() const; // requires a table
  std::vector<double>& coefficients();

  // Number of coefficients with |c| > rel_tolerance * max|c| (0 counts only exact nonzeros),
  // per total degree 0..N.
  std::vector<int> nonzero_per_degree(double rel_tolerance = 0.0) const;
  bool is_zero() const;

  Tps& operator+=(const Tps& b);
  Tps& operator-=(const Tps& b);
  Tps& operator*=(const Tps& b);
  Tps& operator/=(const Tps& b);
  Tps& operator+=(double c);
  Tps& operator-=(double c);
  Tps& operator*=(double c);
  Tps& operator/=(double c);
  Tps operator-() const;

  friend Tps operator+(Tps a, const Tps& b) { return a += b; }
  friend Tps operator-(Tps a, const Tps& b) { return a -= b; }
  friend Tps operator*(const Tps& a, const Tps& b);
  friend Tps operator/(const Tps& a, const Tps& b);
  friend Tps operator+(Tps a, double c) { return a += c; }
  friend Tps operator+(double c, Tps a) { return a += c; }
  friend Tps operator-(Tps a, double c) { return a -= c; }
  friend Tps operator-(double c, const Tps& a) { return -a + c; }
  friend Tps operator*(Tps a, double c) { return a *= c; }
  friend Tps operator*(double c, Tps a) { return a *= c; }
  friend Tps operator/(Tps a, double c) { return a /= c; }
  friend Tps operator/(double c, const Tps& a);

  // Calculus: exact on the truncated series (the derivative loses the top degree).
  Tps derivative(int v) const;
  Tps integral(int v) const; // antiderivative with zero constant in u_v; degree-N terms are cut
  // Zero every coefficient above degree n (same table, so it composes with untruncated series).
  Tps truncated(int n) const;
  // The same series in a table of another degree (truncating or zero-extending).
  Tps with_degree(int n) const;

  double evaluate(const double* point) const; // point has variables() entries
  float evaluate(const float* point) const;   // all arithmetic in float

private:
  friend class TpsOps;
  void adopt(const Tps& other); // give a bare constant the table of `other`
  void check_compatible(const Tps& other) const;

  std::shared_ptr<const MonomialTable> table_;
  std::vector<double> coeffs_; // empty when bare constant
  double constant_ = 0.0;
};

Tps reciprocal(const Tps& a);
Tps sqrt(const Tps& a);
Tps pow(const Tps& a, double exponent);
Tps exp(const Tps& a);
Tps log(const Tps& a);
Tps sin(const Tps& a);
Tps cos(const Tps& a);
Tps atan(const Tps& a);
Tps abs(const Tps& a); // sign of the constant part; non-analytic at 0

// The constant part, for decisions (branch choice, status) in code generic over the scalar type.
inline double value(const Tps& a) { return a.constant_term(); }
inline double value(double a) { return a; }

} // namespace polyc::poly
