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

VertexSide side_of_rim(const Region& r, double dx, double dy, double d2) {
  VertexSide v;
  const int n = int(r.planes.size());
  const double phi = std::atan2(dy, dx), alpha = std::acos(std::min(1.0, r.inner / std::sqrt(d2)));
  const double t = (phi - r.theta0) / r.step;
  v.nearest = ((int(std::lround(t)) % n) + n) % n;
  // Half a step of margin on each side against rounding; extra planes cost only a test.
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
