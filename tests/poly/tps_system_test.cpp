// Composition of polynomial systems (paper eqs. 9-10) and the linear part.
#include "compiler/poly/tps_system.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace polyc::poly;

namespace {
// A nonlinear map R^V -> R^V with zero constant part, like an optical element.
TpsSystem element(int V, int N, double k) {
  TpsSystem id = TpsSystem::identity(V, N);
  std::vector<Tps> out;
  for (int v = 0; v < V; ++v) {
    const Tps& u = id[v];
    const Tps& w = id[(v + 1) % V];
    out.push_back(u + k * w - 0.3 * k * u * w * w + 0.1 * sin(k * u) * u);
  }
  return TpsSystem(out);
}
double max_diff(const TpsSystem& a, const TpsSystem& b) {
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < a[k].size(); ++i) m = std::max(m, std::abs(a[k].coefficient(i) - b[k].coefficient(i)));
  return m;
}
} // namespace

TEST_CASE("composition is associative") {
  const int V = 4, N = 7;
  TpsSystem f = element(V, N, 0.7), g = element(V, N, -0.4), h = element(V, N, 1.1);
  TpsSystem left = h.compose(g).compose(f);
  TpsSystem right = h.compose(g.compose(f));
  CHECK(max_diff(left, right) < 1e-13);
}

TEST_CASE("trunc(g o f, n) = trunc(g o trunc(f, n), n)") {
  const int V = 3, N = 9;
  TpsSystem f = element(V, N, 0.6), g = element(V, N, 0.9);
  for (int n : {1, 3, 5}) {
    TpsSystem a = g.compose(f).truncated(n);
    TpsSystem b = g.compose(f.truncated(n)).truncated(n);
    CHECK(max_diff(a, b) < 1e-14);
  }
}

TEST_CASE("composition equals substituting into the closed form") {
  const int N = 8;
  Tps x = Tps::variable(2, N, 0), y = Tps::variable(2, N, 1);
  // g(a, b) = a^2 b + 3 b, inner = (sin x, x + y): compose vs direct.
  Tps g = Tps::variable(2, N, 0) * Tps::variable(2, N, 0) * Tps::variable(2, N, 1) + 3.0 * Tps::variable(2, N, 1);
  Tps direct = sin(x) * sin(x) * (x + y) + 3.0 * (x + y);
  Tps composed = compose(g, {sin(x), x + y});
  for (std::size_t i = 0; i < direct.size(); ++i)
    CHECK(composed.coefficient(i) == Approx(direct.coefficient(i)).margin(1e-15));
  // Inner maps with constant parts substitute exactly as polynomials.
  Tps shifted = compose(g, {1.0 + x, y});
  CHECK(shifted.coefficient(Exponents{0, 1}) == Approx(4.0)); // (1)^2 * 1 + 3
  CHECK(shifted.coefficient(Exponents{1, 1}) == Approx(2.0));
}

TEST_CASE("identity and linear part (the ray transfer matrix)") {
  const int V = 4, N = 3;
  TpsSystem f = element(V, N, 0.5);
  CHECK(max_diff(f.compose(TpsSystem::identity(V, N)), f) == 0.0);
  CHECK(max_diff(TpsSystem::identity(V, N).compose(f), f) == 0.0);
  TpsSystem g = element(V, N, -0.8);
  auto A = f.linear_part(), B = g.linear_part(), C = g.compose(f).linear_part();
  for (int i = 0; i < V; ++i)
    for (int j = 0; j < V; ++j) {
      double s = 0;
      for (int k = 0; k < V; ++k) s += B[i][k] * A[k][j];
      CHECK(C[i][j] == Approx(s).margin(1e-15));
    }
  for (double c : f.constant_part()) CHECK(c == 0.0);
}

TEST_CASE("composition checks its arguments") {
  TpsSystem f = TpsSystem::identity(3, 3), g = TpsSystem::identity(2, 3);
  CHECK_THROWS_WITH(g.compose(f), Catch::Contains("variables"));
  TpsSystem h(std::vector<Tps>{Tps::variable(2, 3, 0), Tps::variable(2, 4, 1)});
  CHECK_THROWS_AS(g.compose(h), TpsError);
}
