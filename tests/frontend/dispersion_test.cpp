// Dispersion models: the Abbe fit reproduces nd and Vd exactly; Sellmeier matches the catalog.
#include "frontend/dispersion.h"
#include "frontend/glass_catalog.h"
#include "frontend/media.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using namespace polyc;
using namespace polyc::frontend;

TEST_CASE("Abbe model reproduces nd at the d line and Vd from F and C exactly", "[dispersion]") {
  for (auto [nd, vd] : {std::pair{1.691, 54.8}, {1.5168, 64.17}, {1.847, 23.8}, {2.003, 19.32}, {1.3374, 70.0}}) {
    const Medium m = make_abbe(nd, vd);
    const double n_d = m.index(kLambdaD_nm), n_F = m.index(kLambdaF_nm), n_C = m.index(kLambdaC_nm);
    CHECK(n_d == Approx(nd).epsilon(1e-14));
    CHECK((n_d - 1) / (n_F - n_C) == Approx(vd).epsilon(1e-12));
    CHECK(n_F > n_d); // normal dispersion: blue is refracted more
    CHECK(n_d > n_C);
  }
}

TEST_CASE("Sellmeier N-BK7 gives the catalog's nd and Vd", "[dispersion]") {
  auto g = find_glass("N-BK7");
  REQUIRE(g);
  const double nd = index_at(g->dispersion, kLambdaD_nm);
  const double vd = (nd - 1) / (index_at(g->dispersion, kLambdaF_nm) - index_at(g->dispersion, kLambdaC_nm));
  CHECK(nd == Approx(1.5168).margin(2e-5));
  CHECK(vd == Approx(64.17).margin(0.02));
  // A published value away from d: n(1014 nm) of N-BK7 is 1.50731.
  CHECK(index_at(g->dispersion, 1013.98) == Approx(1.50731).margin(2e-5));
}

TEST_CASE("every catalog glass reproduces its own nd and Vd", "[dispersion][catalog]") {
  REQUIRE(glass_catalog().size() == 158);
  for (const Glass& g : glass_catalog()) {
    INFO(g.name);
    const double nd = index_at(g.dispersion, kLambdaD_nm);
    const double vd = (nd - 1) / (index_at(g.dispersion, kLambdaF_nm) - index_at(g.dispersion, kLambdaC_nm));
    CHECK(nd == Approx(g.dispersion.nd).margin(1.5e-4));
    CHECK(vd == Approx(g.dispersion.vd).epsilon(5e-3));
  }
}

TEST_CASE("the Abbe model follows real glasses in the visible band", "[dispersion][catalog]") {
  // Fit the Abbe model to each catalog glass's nd/Vd and compare with its Sellmeier index.
  std::vector<double> worst_visible, worst_wide;
  for (const Glass& g : glass_catalog()) {
    const Medium m = make_abbe(g.dispersion.nd, g.dispersion.vd);
    double e1 = 0, e2 = 0;
    for (double l = 400; l <= 700; l += 5) {
      const double e = std::abs(m.index(l) - index_at(g.dispersion, l));
      e2 = std::max(e2, e);
      if (l >= 440 && l <= 660) e1 = std::max(e1, e);
    }
    worst_visible.push_back(e1);
    worst_wide.push_back(e2);
  }
  std::sort(worst_visible.begin(), worst_visible.end());
  std::sort(worst_wide.begin(), worst_wide.end());
  CHECK(worst_visible[worst_visible.size() / 2] < 3.5e-4); // median glass, 440–660 nm
  CHECK(worst_visible.back() < 5.5e-3);                    // worst glass (P-SF68)
  CHECK(worst_wide[worst_wide.size() / 2] < 1.1e-3);       // median glass, 400–700 nm
}

TEST_CASE("constant media do not disperse", "[dispersion]") {
  const Medium air = make_air();
  CHECK(air.index(400) == 1.0);
  CHECK(air.index(700) == 1.0);
  CHECK(air.is_air());
  const Medium m = make_constant(1.67);
  CHECK(m.index(450) == 1.67);
  CHECK(m.nd() == 1.67);
}

// A minimal stand-in for a series type: refractive_index must only need + - * / with double
// and an ADL sqrt, so the compiler's Tps can use it with wavelength as a variable.
namespace dual_test {
struct Dual {
  double v, d;
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.v * b.d + a.d * b.v}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual operator+(double a, Dual b) { return {a + b.v, b.d}; }
inline Dual operator+(Dual a, double b) { return {a.v + b, a.d}; }
inline Dual operator-(Dual a, double b) { return {a.v - b, a.d}; }
inline Dual operator*(double a, Dual b) { return {a * b.v, a * b.d}; }
inline Dual operator*(Dual a, double b) { return {a.v * b, a.d * b}; }
inline Dual operator/(double a, Dual b) { return {a / b.v, -a * b.d / (b.v * b.v)}; }
inline Dual sqrt(Dual a) {
  double s = std::sqrt(a.v);
  return {s, a.d / (2 * s)};
}
} // namespace dual_test

TEST_CASE("refractive_index works on a differentiable scalar type", "[dispersion]") {
  using dual_test::Dual;
  const Dispersion bk7 = find_glass("N-BK7")->dispersion;
  const Dispersion abbe = make_abbe(1.691, 54.8).dispersion;
  for (const Dispersion* d : {&bk7, &abbe}) {
    const double h = 1e-3, l = 550;
    Dual n = refractive_index<Dual>(*d, Dual{l, 1.0});
    const double fd = (index_at(*d, l + h) - index_at(*d, l - h)) / (2 * h);
    CHECK(n.v == Approx(index_at(*d, l)).epsilon(1e-15));
    CHECK(n.d == Approx(fd).epsilon(1e-6));
    CHECK(n.d < 0); // dn/dλ < 0 in the visible
  }
  Dual c = refractive_index<Dual>(make_constant(1.5).dispersion, Dual{500, 1.0});
  CHECK(c.v == 1.5);
  CHECK(c.d == 0);
}
