// raster_region.h: regions as half-planes and the planes a point may lie outside of.
#include "runtime/flare/raster_region.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace polyc::flare {

Region make_region(std::vector<Iris::HalfPlane> planes, double cx, double cy) {
  Region r;
  r.cx = cx, r.cy = cy;
  double inner = INFINITY;
  for (Iris::HalfPlane& h : planes) {
    h.offset += h.nx * cx + h.ny * cy; // planes about (cx, cy)
    inner = std::min(inner, h.offset - h.nx * cx - h.ny * cy);
  }
  r.inner2 = inner * inner * (1 - 1e-9);
  const std::size_t n = planes.size();
  if (n >= 3) {
    r.regular = true, r.inner = inner;
    r.theta0 = std::atan2(planes[0].ny, planes[0].nx), r.step = 2 * std::numbers::pi / double(n);
    for (std::size_t k = 0; k < n && r.regular; ++k) {
      const double a = r.theta0 + double(k) * r.step;
      const Iris::HalfPlane& h = planes[k];
      r.regular = std::abs(h.nx - std::cos(a)) < 1e-9 && std::abs(h.ny - std::sin(a)) < 1e-9 &&
                  std::abs(h.offset - h.nx * cx - h.ny * cy - inner) < 1e-9 * std::max(1.0, inner);
    }
  }
  r.planes = std::move(planes);
  return r;
}

namespace {

// atan2 and acos to within 1e-7 rad (Abramowitz & Stegun 4.4.49 and 4.4.46, |error| <= 2e-8 for
// the polynomials): the ranges below have half a plane step (>= 0.012 rad) of margin, so the
// planes they give are the same superset, at a fraction of libm's cost (the rim vertices of a
// ghost's grid take a pair each).
double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double big = std::max(ax, ay), small = std::min(ax, ay);
  if (!(big > 0)) return 0.0;
  const double z = small / big, z2 = z * z;
  double a = 0.0028662257;
  for (double c :
       {-0.0161657367, 0.0429096138, -0.0752896400, 0.1065626393, -0.1420889944, 0.1999355085, -0.3333314528, 1.0})
    a = a * z2 + c;
  a *= z; // atan(small / big) in [0, pi/4]
  if (ay > ax) a = 0.5 * std::numbers::pi - a;
  if (x < 0) a = std::numbers::pi - a;
  return y < 0 ? -a : a;
}

double fast_acos(double x) { // 0 <= x <= 1
  double a = -0.0012624911;
  for (double c : {0.0066700901, -0.0170881256, 0.0308918810, -0.0501743046, 0.0889789874, -0.2145988016, 1.5707963050})
    a = a * x + c;
  return std::sqrt(1.0 - x) * a;
}

} // namespace

VertexSide side_of_rim(const Region& r, double dx, double dy, double d2) {
  VertexSide v;
  const int n = int(r.planes.size());
  const double phi = fast_atan2(dy, dx), alpha = fast_acos(std::clamp(r.inner / std::sqrt(d2), 0.0, 1.0));
  const double t = (phi - r.theta0) / r.step;
  v.nearest = ((int(std::lround(t)) % n) + n) % n;
  // Half a step of margin on each side against rounding and the approximations; extra planes
  // cost only a test.
  v.lo = int(std::ceil(t - alpha / r.step - 0.5)), v.hi = int(std::floor(t + alpha / r.step + 0.5));
  return v;
}

PlaneSet candidate_planes(const Region& r, const std::vector<VertexSide>& side, const int* v, int nv) {
  PlaneSet set;
  const int n = int(r.planes.size());
  if (!r.regular || n > PlaneSet::kMax) {
    set.all = true; // and no nearest planes (outside stays 0)
    return set;
  }
  for (int i = 0; i < nv; ++i) {
    const VertexSide& s = side[std::size_t(v[i])];
    if (s.inside) continue;
    set.nearest[set.outside++] = s.nearest;
    set.add(s, n);
  }
  return set;
}

PlaneSet common_planes(const Region& r, const std::vector<VertexSide>& side, const int* v, int nv) {
  PlaneSet set;
  const int n = int(r.planes.size());
  if (!r.regular || n > PlaneSet::kMax) {
    set.all = true;
    return set;
  }
  for (int i = 0; i < nv; ++i) {
    const VertexSide& s = side[std::size_t(v[i])];
    if (s.inside) return PlaneSet{};
    PlaneSet one;
    one.add(s, n);
    if (i == 0) set = one;
    else
      for (int w = 0; w < PlaneSet::kMax / 64; ++w) set.bits[w] &= one.bits[w];
  }
  return set;
}

} // namespace polyc::flare
