// The grid rasterizer's regions (raster_region.h): the candidate planes of a point, of a
// triangle and of a cell are supersets of the planes the points are actually outside of, on
// random points near and far from the rims of blade irises and of an off-centre 256-gon disc;
// and the allocation-free clip_half_plane against the analytic area of a clipped square.
#include "runtime/flare/coverage_film.h"
#include "runtime/flare/raster_region.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace polyc::flare;

namespace {

bool outside(const Iris::HalfPlane& h, double x, double y) { return h.nx * x + h.ny * y > h.offset; }

bool has(const PlaneSet& set, int n, int k) {
  bool found = false;
  set.for_each(n, [&](int c) { found = found || c == k; });
  return found;
}

struct Case {
  const char* name;
  Region region;
  double radius; // of the region's circumcircle, for the sampling
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"5 blades", make_region(Iris(8.0, 5, 10.0).half_planes(), 0, 0), 8.0});
  c.push_back({"6 blades", make_region(Iris(3.0, 6, 0.0).half_planes(), 0, 0), 3.0});
  c.push_back({"off-centre circle (256 planes)", make_region(Iris(12.5).half_planes(), 1.5, -2.25), 12.5});
  return c;
}

} // namespace

TEST_CASE("Raster regions: a point's, a triangle's and a cell's candidate planes hold every plane they cross",
          "[raster]") {
  std::mt19937_64 rng(7);
  for (const Case& c : cases()) {
    INFO(c.name);
    const Region& r = c.region;
    REQUIRE(r.regular);
    const int n = int(r.planes.size());
    // Radii from well inside the inner circle to 3 radii out, most of them near the rim.
    std::uniform_real_distribution<double> angle(-4.0, 4.0), u(0.0, 1.0);
    auto point = [&] {
      const double a = angle(rng), t = u(rng), rho = c.radius * (t < 0.7 ? 0.9 + 0.2 * u(rng) : 3.0 * u(rng));
      return std::array<double, 2>{r.cx + rho * std::cos(a), r.cy + rho * std::sin(a)};
    };
    std::size_t outside_points = 0, rejected_cells = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      std::vector<VertexSide> side(4);
      std::array<std::array<double, 2>, 4> p;
      // Half of the trials four points anywhere, half a small cell (a tenth of the radius).
      const std::array<double, 2> centre = point();
      for (int i = 0; i < 4; ++i) {
        p[i] = point();
        if (trial % 2)
          p[i] = {centre[0] + 0.1 * c.radius * (u(rng) - 0.5), centre[1] + 0.1 * c.radius * (u(rng) - 0.5)};
        side[i] = side_of(r, p[i][0], p[i][1]);
      }
      const int v[4] = {0, 1, 2, 3};
      const PlaneSet any = candidate_planes(r, side, v, 3), all = common_planes(r, side, v, 4);
      bool rejected = false;
      for (int k = 0; k < n; ++k) {
        const Iris::HalfPlane& h = r.planes[std::size_t(k)];
        bool o[4];
        for (int i = 0; i < 4; ++i) o[i] = outside(h, p[i][0], p[i][1]);
        for (int i = 0; i < 4; ++i) {
          if (!o[i]) continue;
          // A point outside a plane is outside the inner circle, and its range holds the plane
          // (unwrapped: some k + m n within lo..hi).
          REQUIRE_FALSE(side[i].inside);
          const bool in_range = side[i].hi - side[i].lo + 1 >= n ||
                                std::floor((side[i].hi - k) / double(n)) >= std::ceil((side[i].lo - k) / double(n));
          REQUIRE(in_range);
        }
        if (o[0] || o[1] || o[2]) REQUIRE(has(any, n, k)); // the triangle is clipped by it
        if (o[0] && o[1] && o[2] && o[3]) {                // the cell is rejected by it
          REQUIRE(has(all, n, k));
          rejected = true;
        }
      }
      rejected_cells += rejected;
      // A point inside the inner circle is inside every plane, and a cell with one has no
      // common plane.
      for (int i = 0; i < 4; ++i) {
        outside_points += !side[i].inside;
        if (side[i].inside)
          for (const Iris::HalfPlane& h : r.planes) REQUIRE_FALSE(outside(h, p[i][0], p[i][1]));
      }
      if (side[0].inside || side[1].inside || side[2].inside || side[3].inside) {
        bool empty = true;
        all.for_each(n, [&](int) { empty = false; });
        REQUIRE(empty);
      }
    }
    // The sampling reaches both cases.
    CHECK(outside_points > 4000);
    CHECK(rejected_cells > 100);
  }
}

TEST_CASE("clip_half_plane without allocation: a square cut by its diagonal, and by a line it does not cross",
          "[raster]") {
  const double square[8] = {0, 0, 2, 0, 2, 2, 0, 2};
  double out[16];
  // Keep x + y <= 3: the square less the corner triangle at (2, 2), area 4 - 1/2, five vertices.
  const std::size_t n = clip_half_plane(square, 4, out, 1.0, 1.0, -3.0);
  REQUIRE(n == 5);
  float xy[10];
  for (int k = 0; k < 10; ++k) xy[k] = float(out[k]);
  CHECK(std::abs(polygon_area(xy, 5)) == Approx(3.5));
  // Keep x <= 0.5 (values given): a 0.5 × 2 strip.
  const double f[4] = {-0.5, 1.5, 1.5, -0.5};
  const std::size_t m = clip_half_plane(square, f, 4, out);
  REQUIRE(m == 4);
  float strip[8];
  for (int k = 0; k < 8; ++k) strip[k] = float(out[k]);
  CHECK(std::abs(polygon_area(strip, 4)) == Approx(1.0));
  // x <= 3 keeps all of the square, x >= 3 nothing.
  CHECK(clip_half_plane(square, 4, out, 1.0, 0.0, -3.0) == 4);
  CHECK(clip_half_plane(square, 4, out, -1.0, 0.0, 3.0) == 0);
}
