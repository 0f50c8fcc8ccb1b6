// The starburst (starburst.h): the diffraction pattern of the iris keeps the light's energy, is
// symmetric under the iris's rotations and point reflection, and shows 2n spikes for an odd
// n-blade iris, n for an even one; a circle gives the Airy pattern.
#include "runtime/flare/starburst.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace polyc::flare;

namespace {

// The pattern's light per degree of direction, over radii 40..250 bins (outside the central
// lobe), smoothed over ±2°: spikes are ridges along the edges' normals.
std::vector<double> angular(const Starburst& b) {
  const int n = b.size();
  std::vector<double> e(360, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double du = i - n / 2, dv = j - n / 2, r = std::hypot(du, dv);
      if (r < 40 || r > 250) continue;
      const double a = std::atan2(dv, du) * 180 / std::numbers::pi + 360;
      e[static_cast<int>(a) % 360] += b.pattern()[std::size_t(j) * n + i] * r; // r: per radius, not per area
    }
  std::vector<double> s(360, 0.0);
  for (int k = 0; k < 360; ++k)
    for (int d = -2; d <= 2; ++d) s[k] += e[(k + d + 360) % 360] / 5;
  return s;
}

// Local maxima above 3 × the median.
int spikes(const std::vector<double>& e) {
  std::vector<double> sorted = e;
  std::nth_element(sorted.begin(), sorted.begin() + 180, sorted.end());
  int count = 0;
  for (int k = 0; k < 360; ++k)
    if (e[k] > e[(k + 359) % 360] && e[k] >= e[(k + 1) % 360] && e[k] > 3 * sorted[180]) ++count;
  return count;
}

} // namespace

TEST_CASE("Starburst: the pattern keeps the energy and the frame gets all of it", "[starburst]") {
  const Starburst b(Iris(5.0, 6, 0.0), 256);
  double sum = 0;
  for (double p : b.pattern()) sum += p;
  CHECK(sum == Approx(1.0).epsilon(1e-12));
  Image im(400, 400);
  b.draw(im, 200.3, 199.6, 1.2, 550.0, {1.0, 2.0, 3.0});
  const auto s = im.sum();
  CHECK(s[0] == Approx(1.0).epsilon(2e-3));
  CHECK(s[2] == Approx(3.0).epsilon(2e-3));
  // Longer wavelengths spread wider: less of the light stays in the central 3 × 3 pixels.
  Image blue(400, 400), red(400, 400);
  b.draw(blue, 200.5, 200.5, 1.0, 450.0, {1, 1, 1});
  b.draw(red, 200.5, 200.5, 1.0, 650.0, {1, 1, 1});
  double cb = 0, cr = 0;
  for (int j = 199; j <= 201; ++j)
    for (int i = 199; i <= 201; ++i) cb += blue.pixel(i, j)[0], cr += red.pixel(i, j)[0];
  CHECK(cb > 1.3 * cr);
}

TEST_CASE("Starburst: symmetric, 2n spikes for odd n blades, n for even", "[starburst]") {
  for (int n : {5, 6, 7, 8}) {
    const Starburst b(Iris(5.0, n, 10.0), 512);
    CAPTURE(n);
    const std::vector<double> e = angular(b);
    CHECK(spikes(e) == (n % 2 ? 2 * n : n));
    // Point symmetry (|F(-k)| = |F(k)| for a real aperture) exactly; the iris's n-fold rotation
    // up to the square FFT grid's sampling.
    const double u = 33.0 * std::cos(0.3), v = 33.0 * std::sin(0.3);
    CHECK(b.at(-u, -v) == Approx(b.at(u, v)).epsilon(1e-9));
    // Sectors of 360/n degrees from a vertex (at 10°) carry the same light.
    if (360 % n == 0) {
      std::vector<double> sector(std::size_t(n), 0.0);
      for (int k = 0; k < 360; ++k) sector[std::size_t(((k - 10 + 360) % 360) / (360 / n))] += e[k];
      const auto [lo, hi] = std::minmax_element(sector.begin(), sector.end());
      CHECK(*hi / *lo < 1.05);
    }
  }
  // A circle: the Airy pattern, no spikes, and 84 % of the light inside the first dark ring
  // (radius 1.22 λ / D rad = 1.22 · padding bins).
  const Starburst c(Iris(5.0), 512);
  CHECK(spikes(angular(c)) == 0);
  double inside = 0;
  const double r0 = 1.22 * 4.0;
  for (int j = 0; j < 512; ++j)
    for (int i = 0; i < 512; ++i) {
      const double du = i - 256, dv = j - 256;
      if (du * du + dv * dv <= r0 * r0) inside += c.pattern()[std::size_t(j) * 512 + i];
    }
  CHECK(inside == Approx(0.838).margin(0.02));
}
