// The grid rasterizer's regions (raster.cpp): the entrance disc and the iris at a stop pass as
// half-planes, and for each grid vertex the few planes it may lie outside of, so that a cell
// near a rim tests and clips by those instead of all 256 planes of a circle. Every set here is a
// superset of the planes the points are actually outside of: the tests made with them stay exact.
#pragma once
#include "runtime/flare/iris.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

namespace polyc::flare {

// One constraint region (entrance disc, or the iris at one stop pass) as half-planes in the
// plane of its positions, with the radius of a circle inside all of them for the quick test.
// The planes of an Iris are regular (normals at theta0 + k step, one offset): a point at
// distance d > r from the centre, at angle φ, is outside exactly the planes whose normal lies
// within acos(r / d) of φ, so a cell tests those few instead of all 256 of a circle.
struct Region {
  std::vector<Iris::HalfPlane> planes;
  double cx = 0, cy = 0, inner2 = 0;
  bool regular = false;
  double inner = 0, theta0 = 0, step = 0;
};

Region make_region(std::vector<Iris::HalfPlane> planes, double cx, double cy);

// A vertex against one Region, found once per vertex (a vertex serves up to six triangles): inside
// the inner circle (nothing to test), or the planes it may be outside of, lo..hi (unwrapped
// indices), and the plane nearest its angle.
struct VertexSide {
  bool inside = false;
  int lo = 0, hi = 0, nearest = 0;
};

// The planes that some of the points may lie outside, as a bit set (ascending order, so clipping
// applies them in the same order as a full pass); a superset: the tests themselves stay exact.
// `nearest` is, per point outside the inner circle, the plane it is furthest outside of.
struct PlaneSet {
  static constexpr int kMax = 256;
  std::uint64_t bits[kMax / 64] = {};
  int nearest[4] = {};
  int outside = 0;                 // points outside the inner circle
  bool all = false;                // every plane (not regular, or more than kMax)
  void set_range(int lo, int hi) { // lo..hi inclusive, 0 <= lo <= hi < kMax
    for (int w = lo / 64; w <= hi / 64; ++w) {
      const int a = std::max(lo - 64 * w, 0), b = std::min(hi - 64 * w, 63);
      const std::uint64_t hi_mask = b == 63 ? ~0ull : (1ull << (b + 1)) - 1;
      bits[w] |= hi_mask & ~((1ull << a) - 1);
    }
  }
  // The (wrapped) range lo..hi of a vertex's candidate planes, n planes.
  void add(const VertexSide& s, int n) {
    if (s.hi - s.lo + 1 >= n) {
      set_range(0, n - 1);
      return;
    }
    const int l = ((s.lo % n) + n) % n, h = l + (s.hi - s.lo);
    if (h < n) set_range(l, h);
    else set_range(l, n - 1), set_range(0, h - n);
  }
  template <class F> void for_each(int n, F&& f) const {
    if (all) {
      for (int k = 0; k < n; ++k) f(k);
      return;
    }
    for (int w = 0; w * 64 < n; ++w)
      for (std::uint64_t m = bits[w]; m; m &= m - 1) f(64 * w + std::countr_zero(m));
  }
};

// The planes a vertex outside the inner circle may be outside of (side_of).
VertexSide side_of_rim(const Region& r, double dx, double dy, double d2);

// A point against a region: inside the inner circle, or its candidate planes.
inline VertexSide side_of(const Region& r, double x, double y) {
  const double dx = x - r.cx, dy = y - r.cy, d2 = dx * dx + dy * dy;
  if (d2 <= r.inner2) return {true, 0, 0, 0};
  if (!r.regular || r.planes.size() > std::size_t(PlaneSet::kMax)) return {};
  return side_of_rim(r, dx, dy, d2);
}

// The planes that any of the points v[0..nv) (indices into `side`) may lie outside of: those
// their triangle is clipped by.
PlaneSet candidate_planes(const Region& r, const std::vector<VertexSide>& side, const int* v, int nv);

// The planes that all of the points may lie outside of (the intersection of their ranges; a
// superset of the planes every point is outside of): the only ones that can reject a cell whole.
// Empty when a point is inside the inner circle.
PlaneSet common_planes(const Region& r, const std::vector<VertexSide>& side, const int* v, int nv);

} // namespace polyc::flare
