// Map inversion by the fixed point g = L⁻¹ (id − N ∘ g): with g correct to degree k, N ∘ g (N
// starts at degree 2) is correct to degree k + 1, so the iterate gains one degree per step.
#include "compiler/poly/map_inverse.h"

#include <cmath>
#include <string>

namespace polyc::poly {

std::vector<std::vector<double>> invert_matrix(const std::vector<std::vector<double>>& m) {
  const std::size_t n = m.size();
  std::vector<std::vector<double>> a = m, inv(n, std::vector<double>(n, 0.0));
  double largest = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i].size() != n) throw TpsError("invert_matrix: the matrix is not square");
    inv[i][i] = 1.0;
    for (double v : a[i]) largest = std::max(largest, std::abs(v));
  }
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < n; ++r)
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    if (!(std::abs(a[pivot][col]) > 1e-14 * largest))
      throw TpsError("the linear part of the map is singular (column " + std::to_string(col + 1) + ")");
    std::swap(a[pivot], a[col]);
    std::swap(inv[pivot], inv[col]);
    const double p = a[col][col];
    for (std::size_t j = 0; j < n; ++j) a[col][j] /= p, inv[col][j] /= p;
    for (std::size_t r = 0; r < n; ++r) {
      if (r == col || a[r][col] == 0.0) continue;
      const double f = a[r][col];
      for (std::size_t j = 0; j < n; ++j) a[r][j] -= f * a[col][j], inv[r][j] -= f * inv[col][j];
    }
  }
  return inv;
}

TpsSystem inverse(const TpsSystem& f) {
  const int V = f.variables(), N = f.degree();
  if (V == 0 || f.size() != std::size_t(V))
    throw TpsError("inverse: the map has " + std::to_string(f.size()) + " outputs over " + std::to_string(V) +
                   " variables; it must be square");
  auto table = MonomialTable::get(V, N);
  std::vector<Tps> outputs;
  for (const Tps& o : f.outputs()) {
    Tps t = o.has_table() ? o : o + Tps(table);
    if (std::abs(t.constant_term()) > 1e-12)
      throw TpsError("inverse: the map has a constant part " + std::to_string(t.constant_term()) + "; shift it first");
    t.coefficients()[0] = 0.0;
    outputs.push_back(std::move(t));
  }
  const TpsSystem map(outputs);
  const std::vector<std::vector<double>> linv = invert_matrix(map.linear_part());

  // N = f − L: the terms of degree ≥ 2.
  std::vector<Tps> nonlinear;
  for (const Tps& o : outputs) {
    Tps t = o;
    for (std::size_t i = table->block_begin(1); i < table->block_begin(2) && i < t.size(); ++i)
      t.coefficients()[i] = 0.0;
    nonlinear.push_back(std::move(t));
  }
  const TpsSystem n_map(nonlinear);
  const TpsSystem id = TpsSystem::identity(V, N);
  auto apply_linv = [&](const std::vector<Tps>& rhs) {
    std::vector<Tps> out;
    for (int k = 0; k < V; ++k) {
      Tps s(table);
      for (int j = 0; j < V; ++j)
        if (linv[std::size_t(k)][std::size_t(j)] != 0.0)
          s += linv[std::size_t(k)][std::size_t(j)] * rhs[std::size_t(j)];
      out.push_back(std::move(s));
    }
    return TpsSystem(std::move(out));
  };
  TpsSystem g = apply_linv(id.outputs());
  for (int iteration = 2; iteration <= N; ++iteration) {
    const TpsSystem ng = n_map.compose(g);
    std::vector<Tps> rhs;
    for (int k = 0; k < V; ++k) rhs.push_back(id[std::size_t(k)] - ng[std::size_t(k)]);
    g = apply_linv(rhs);
  }
  return g;
}

} // namespace polyc::poly
