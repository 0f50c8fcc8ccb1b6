// Map inversion as truncated power series: f ∘ g = g ∘ f = id to the truncation degree, the known
// series inverse of x + x² (Catalan numbers), and the errors for maps that have no inverse.
#include "compiler/poly/map_inverse.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace polyc::poly;

namespace {

double max_deviation_from_identity(const TpsSystem& m) {
  const TpsSystem id = TpsSystem::identity(m.variables(), m.degree());
  double worst = 0.0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto& a = m[k].coefficients();
    const auto& b = id[k].coefficients();
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  }
  return worst;
}

// A random map with zero constant part, a well-conditioned linear part (identity plus a
// perturbation) and O(1) nonlinear coefficients up to degree N.
TpsSystem random_map(int V, int N, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coeff(-0.5, 0.5);
  auto table = MonomialTable::get(V, N);
  std::vector<Tps> out;
  for (int k = 0; k < V; ++k) {
    Tps t(table);
    for (std::size_t i = 1; i < table->size(); ++i) t.coefficients()[i] = coeff(rng) / double(table->total_degree(i));
    Exponents e{};
    e[std::size_t(k)] = 1;
    t.set_coefficient(e, t.coefficient(e) + 2.0);
    out.push_back(std::move(t));
  }
  return TpsSystem(std::move(out));
}

} // namespace

TEST_CASE("the inverse of x + x^2 is the alternating Catalan series", "[poly][inverse]") {
  const int N = 8;
  const Tps x = Tps::variable(1, N, 0);
  const TpsSystem g = inverse(TpsSystem({x + x * x}));
  const double catalan[] = {1, 1, 2, 5, 14, 42, 132, 429};
  for (int d = 1; d <= N; ++d) {
    Exponents e{};
    e[0] = std::uint8_t(d);
    const double expected = (d % 2 ? 1.0 : -1.0) * catalan[d - 1];
    CHECK(g[0].coefficient(e) == Approx(expected).margin(1e-12));
  }
}

TEST_CASE("map and inverse compose to the identity to the truncation degree", "[poly][inverse]") {
  for (int V : {2, 4, 5}) {
    for (int N : {1, 3, 5, 7}) {
      const TpsSystem f = random_map(V, N, unsigned(10 * V + N));
      const TpsSystem g = inverse(f);
      INFO("V = " << V << ", N = " << N);
      CHECK(max_deviation_from_identity(f.compose(g)) < 1e-11);
      CHECK(max_deviation_from_identity(g.compose(f)) < 1e-11);
    }
  }
}

TEST_CASE("a map whose first variables pass through keeps them in its inverse", "[poly][inverse]") {
  // The camera's map (x, y, d_x, d_y) -> (x, y, s_x, s_y): the inverse passes x, y through too.
  const int N = 6;
  TpsSystem f = random_map(4, N, 7);
  f[0] = Tps::variable(4, N, 0);
  f[1] = Tps::variable(4, N, 1);
  const TpsSystem g = inverse(f);
  const TpsSystem id = TpsSystem::identity(4, N);
  for (std::size_t i = 0; i < id[0].size(); ++i) {
    CHECK(g[0].coefficients()[i] == Approx(id[0].coefficients()[i]).margin(1e-15));
    CHECK(g[1].coefficients()[i] == Approx(id[1].coefficients()[i]).margin(1e-15));
  }
  CHECK(max_deviation_from_identity(f.compose(g)) < 1e-11);
}

TEST_CASE("maps without an inverse are refused with a reason", "[poly][inverse]") {
  const Tps x = Tps::variable(2, 3, 0), y = Tps::variable(2, 3, 1);
  CHECK_THROWS_WITH(inverse(TpsSystem({x + y, 2.0 * x + 2.0 * y + x * y})), Catch::Contains("singular"));
  CHECK_THROWS_WITH(inverse(TpsSystem({x + 1.0, y})), Catch::Contains("constant part"));
  CHECK_THROWS_WITH(inverse(TpsSystem({x})), Catch::Contains("square"));
}
