// Monomial and Legendre-product bases for fitting.
#include "compiler/fit/basis.h"

#include "compiler/optics/field_map.h"
#include "polyc/polyc.h"

#include <algorithm>
#include <array>
#include <map>
#include <stdexcept>

namespace polyc::fit {
namespace {

int degree_of(const poly::Exponents& e, int variables) {
  int d = 0;
  for (int v = 0; v < variables; ++v) d += e[v];
  return d;
}


// Legendre coefficients up to kMaxDegree from (n+1) P_{n+1} = (2n+1) u P_n − n P_{n−1}.
struct LegendreTable {
  std::array<std::array<double, poly::kMaxDegree + 1>, poly::kMaxDegree + 1> c{};
  LegendreTable() {
    c[0][0] = 1.0;
    c[1][1] = 1.0;
    for (int n = 1; n < poly::kMaxDegree; ++n)
      for (int k = 0; k <= n + 1; ++k) {
        const double up = k > 0 ? (2.0 * n + 1.0) * c[n][k - 1] : 0.0;
        c[n + 1][k] = (up - n * c[n - 1][k]) / (n + 1.0);
      }
  }
};
const LegendreTable& legendre_table() {
  static const LegendreTable table;
  return table;
}

bool is_x_like(const std::string& name) {
  return name == POLYC_OUTPUT_X || name == POLYC_OUTPUT_DX || name == POLYC_OUTPUT_SX ||
         (name.size() > 2 && name.ends_with("_x"));
}
bool is_y_like(const std::string& name) {
  return name == POLYC_OUTPUT_Y || name == POLYC_OUTPUT_DY || name == POLYC_OUTPUT_SY ||
         (name.size() > 2 && name.ends_with("_y"));
}
// Outputs that a mirror leaves unchanged: T, and the camera path's weight, sag z, image-circle
// test and aperture tests ((x² + y²)/r²).
bool is_even(const std::string& name) {
  return name == POLYC_OUTPUT_T || name == POLYC_OUTPUT_WEIGHT || name == POLYC_OUTPUT_Z ||
         name == POLYC_OUTPUT_CIRCLE || (name.starts_with("aperture") && name.size() > 8);
}

} // namespace

bool graded_less(const poly::Exponents& a, const poly::Exponents& b, int variables) {
  const int da = degree_of(a, variables), db = degree_of(b, variables);
  if (da != db) return da < db;
  for (int v = 0; v < variables; ++v)
    if (a[v] != b[v]) return a[v] > b[v];
  return false;
}

bool Parity::admits(const poly::Exponents& e) const {
  int sum[2] = {0, 0};
  for (std::size_t v = 0; v < group.size(); ++v)
    if (group[v] >= 0) sum[group[v]] += e[v];
  for (int g = 0; g < 2; ++g)
    if (parity[g] >= 0 && sum[g] % 2 != parity[g]) return false;
  return true;
}

Parity mirror_parity(const std::string& output, const std::vector<poly::Variable>& inputs) {
  Parity p;
  p.group.assign(inputs.size(), -1);
  // The field coordinates of every map are odd in their direction component, like the cosines.
  for (std::size_t v = 0; v < inputs.size(); ++v) {
    for (optics::FieldMap m : {optics::FieldMap::Cosines, optics::FieldMap::Equidistant,
                               optics::FieldMap::Stereographic, optics::FieldMap::Equisolid}) {
      if (inputs[v].name == optics::field_input_name(m, 'x')) p.group[v] = 0;
      if (inputs[v].name == optics::field_input_name(m, 'y')) p.group[v] = 1;
    }
    // The camera path's sensor point and aperture point mirror with the ray.
    for (const char* x : {POLYC_INPUT_X, POLYC_INPUT_STOP_X, POLYC_INPUT_X_SENSOR, POLYC_INPUT_U})
      if (inputs[v].name == x) p.group[v] = 0;
    for (const char* y : {POLYC_INPUT_Y, POLYC_INPUT_STOP_Y, POLYC_INPUT_Y_SENSOR, POLYC_INPUT_V})
      if (inputs[v].name == y) p.group[v] = 1;
  }
  if (is_x_like(output)) {
    p.parity[0] = 1;
    p.parity[1] = 0;
  } else if (is_y_like(output)) {
    p.parity[0] = 0;
    p.parity[1] = 1;
  } else if (is_even(output)) {
    p.parity[0] = 0;
    p.parity[1] = 0;
  }
  return p;
}

int Basis::degree() const {
  int d = 0;
  for (const auto& e : monomials) d = std::max(d, degree_of(e, variables));
  return d;
}

Basis full_basis(int variables, int degree, const Parity& parity) {
  if (variables < 1 || variables > poly::kMaxVariables)
    throw std::invalid_argument("fit: " + std::to_string(variables) + " input variables (1.." +
                                std::to_string(poly::kMaxVariables) + " supported)");
  if (degree < 0 || degree > poly::kMaxDegree)
    throw std::invalid_argument("fit: degree " + std::to_string(degree) + " out of range 0.." +
                                std::to_string(poly::kMaxDegree));
  Basis b;
  b.variables = variables;
  poly::Exponents e{};
  // Odometer over all exponent vectors with total degree <= degree.
  while (true) {
    if (parity.admits(e)) b.monomials.push_back(e);
    int v = variables - 1;
    for (; v >= 0; --v) {
      ++e[v];
      if (degree_of(e, variables) <= degree) break;
      e[v] = 0;
    }
    if (v < 0) break;
  }
  std::sort(b.monomials.begin(), b.monomials.end(),
            [&](const auto& a, const auto& c) { return graded_less(a, c, variables); });
  return b;
}

Basis pattern_basis(const poly::Output& output, int variables) {
  Basis b;
  b.variables = variables;
  for (const poly::Term& t : output.terms) {
    if (t.coefficient == 0.0) continue;
    if (std::find(b.monomials.begin(), b.monomials.end(), t.exponents) == b.monomials.end())
      b.monomials.push_back(t.exponents);
  }
  return b;
}

bool legendre_closed(const Basis& basis) {
  for (const auto& e : basis.monomials)
    for (int v = 0; v < basis.variables; ++v) {
      if (e[v] < 2) continue;
      poly::Exponents lower = e;
      lower[v] -= 2;
      if (std::find(basis.monomials.begin(), basis.monomials.end(), lower) == basis.monomials.end()) return false;
    }
  return true;
}

double legendre_coefficient(int n, int k) {
  if (n < 0 || n > poly::kMaxDegree || k < 0 || k > poly::kMaxDegree) return 0.0;
  return legendre_table().c[n][k];
}

void evaluate_basis(const Basis& basis, const double* u, double* scratch, double* row) {
  const int N = poly::kMaxDegree + 1;
  int degree = 0;
  for (const auto& e : basis.monomials)
    for (int v = 0; v < basis.variables; ++v) degree = std::max<int>(degree, e[v]);
  for (int v = 0; v < basis.variables; ++v) {
    double* t = scratch + v * N;
    t[0] = 1.0;
    if (degree >= 1) t[1] = u[v];
    if (basis.functions == BasisFunctions::Monomial) {
      for (int k = 2; k <= degree; ++k) t[k] = t[k - 1] * u[v];
    } else {
      for (int k = 1; k < degree; ++k) t[k + 1] = ((2.0 * k + 1.0) * u[v] * t[k] - k * t[k - 1]) / (k + 1.0);
    }
  }
  for (std::size_t j = 0; j < basis.monomials.size(); ++j) {
    const auto& e = basis.monomials[j];
    double p = 1.0;
    for (int v = 0; v < basis.variables; ++v)
      if (e[v]) p *= scratch[v * N + e[v]];
    row[j] = p;
  }
}

std::vector<double> to_monomial_coefficients(const Basis& basis, const std::vector<double>& coefficients) {
  if (basis.functions == BasisFunctions::Monomial) return coefficients;
  if (!legendre_closed(basis))
    throw std::logic_error("fit: a Legendre basis must be closed under lowering exponents by two");
  std::map<poly::Exponents, std::size_t> index;
  for (std::size_t j = 0; j < basis.monomials.size(); ++j) index[basis.monomials[j]] = j;
  std::vector<double> out(basis.monomials.size(), 0.0);
  const int V = basis.variables;
  for (std::size_t j = 0; j < basis.monomials.size(); ++j) {
    const auto& f = basis.monomials[j];
    // Expand Π_v P_{f_v}(u_v) term by term: exponents k_v = f_v, f_v − 2, ... ≥ 0.
    poly::Exponents k = f;
    while (true) {
      double c = coefficients[j];
      for (int v = 0; v < V; ++v) c *= legendre_coefficient(f[v], k[v]);
      out[index.at(k)] += c;
      int v = V - 1;
      for (; v >= 0; --v) {
        if (k[v] >= 2) {
          k[v] -= 2;
          break;
        }
        k[v] = f[v];
      }
      if (v < 0) break;
    }
  }
  return out;
}

std::string describe(const poly::Exponents& e, const std::vector<poly::Variable>& inputs, int variables) {
  std::string s;
  for (int v = 0; v < variables; ++v) {
    if (!e[v]) continue;
    if (!s.empty()) s += ' ';
    s += v < int(inputs.size()) ? inputs[v].name : "u" + std::to_string(v);
    if (e[v] > 1) s += "^" + std::to_string(e[v]);
  }
  return s.empty() ? "1" : s;
}

} // namespace polyc::fit
