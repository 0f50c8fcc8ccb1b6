// Random streams and the iris: determinism, uniformity, and the point-in-polygon test.
#include "runtime/flare/iris.h"
#include "runtime/flare/rng.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace polyc::flare;

TEST_CASE("PCG32 streams are deterministic and independent", "[rng]") {
  Pcg32 a = Pcg32::for_tile(42, 3, 17), b = Pcg32::for_tile(42, 3, 17);
  for (int i = 0; i < 100; ++i) REQUIRE(a.next() == b.next());
  // The published first output of PCG32 seeded (42, 54) — pins the algorithm itself.
  Pcg32 ref(42, 54);
  CHECK(ref.next() == 0xa15c02b7u);
  CHECK(ref.next() == 0x7b47f409u);
  // Neighbouring tiles and paths give different sequences.
  Pcg32 c = Pcg32::for_tile(42, 3, 18), d = Pcg32::for_tile(42, 4, 17);
  Pcg32 e = Pcg32::for_tile(42, 3, 17);
  int same_c = 0, same_d = 0;
  for (int i = 0; i < 64; ++i) {
    const auto v = e.next();
    same_c += c.next() == v, same_d += d.next() == v;
  }
  CHECK(same_c == 0);
  CHECK(same_d == 0);
}

TEST_CASE("PCG32 uniform and below() have the right moments", "[rng]") {
  Pcg32 r(1, 2);
  const int n = 200000;
  double mean = 0, var = 0;
  int bins[7] = {};
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    mean += u / n, var += (u - 0.5) * (u - 0.5) / n;
    ++bins[r.below(7)];
  }
  CHECK(mean == Approx(0.5).margin(0.005));
  CHECK(var == Approx(1.0 / 12.0).margin(0.002));
  for (int b : bins) CHECK(b == Approx(n / 7.0).epsilon(0.03));
}

TEST_CASE("Circular iris", "[iris]") {
  const Iris iris(5.0);
  CHECK(iris.contains(0, 0));
  CHECK(iris.contains(4.99, 0));
  CHECK(iris.contains(3, 3.99));
  CHECK_FALSE(iris.contains(3, 4.01));
  CHECK(iris.area() == Approx(std::numbers::pi * 25));
  CHECK_THROWS(Iris(0.0));
  CHECK_THROWS(Iris(1.0, 2));
}

TEST_CASE("Polygonal iris: vertices on the circle, edges at the apothem, rotation", "[iris]") {
  const Iris hex(10.0, 6, 0.0); // a vertex on +x
  CHECK(hex.contains(9.99, 0.0));
  // The edge midpoint sits at the apothem r cos(π/6) = 8.660 along 30°.
  const double a = 10.0 * std::cos(std::numbers::pi / 6);
  const double c30 = std::cos(std::numbers::pi / 6), s30 = std::sin(std::numbers::pi / 6);
  CHECK(hex.contains((a - 0.01) * c30, (a - 0.01) * s30));
  CHECK_FALSE(hex.contains((a + 0.01) * c30, (a + 0.01) * s30));
  // Rotated by 30°, the roles swap: +x now faces an edge.
  const Iris turned(10.0, 6, 30.0);
  CHECK_FALSE(turned.contains(a + 0.01, 0.0));
  CHECK(turned.contains((10.0 - 0.01) * c30, (10.0 - 0.01) * s30));
  // Area by counting grid points against the formula 3√3/2 r².
  for (int blades : {3, 5, 6, 8}) {
    const Iris p(10.0, blades, 17.0);
    int inside = 0;
    const int n = 800;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) inside += p.contains(-10 + 20.0 * (i + 0.5) / n, -10 + 20.0 * (j + 0.5) / n);
    CHECK(inside * 400.0 / (double(n) * n) == Approx(p.area()).epsilon(0.005));
  }
  CHECK(Iris(10.0, 6).area() == Approx(1.5 * std::sqrt(3.0) * 100.0));
}
