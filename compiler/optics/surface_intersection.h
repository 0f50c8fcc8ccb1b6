// Where a ray given at a surface's vertex plane meets the surface, and the surface normal there,
// templated on the scalar type. Spheres, cylinders and conics are quadrics (closed form); an even
// asphere is solved by Newton iteration from its base conic.
#pragma once
#include "compiler/optics/path.h"
#include "compiler/optics/ray.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace polyc::optics {

// The intersection in the surface's local frame: vertex at the origin, z along the axis.
template <class S> struct SurfaceHit {
  S t = 0.0;                      // signed path length from the vertex-plane point to the hit
  S x = 0.0, y = 0.0, z = 0.0;    // the hit point (z: sag at the hit, relative to the vertex)
  S nx = 0.0, ny = 0.0, nz = 1.0; // unit normal, oriented so that nz > 0 (towards +z)
};

// A surface as the optics core sees it. Every shape except the asphere's polynomial part is the
// quadric  c (mx x² + my y²) − 2 z + κ c z² = 0  (mx, my ∈ {0, 1} select the curved directions;
// κ = 1 + conic): sphere mx = my = κ = 1; CylinderX (axis along x) mx = 0; CylinderY my = 0.
struct SurfaceGeometry {
  double curvature = 0.0; // 1 / radius; 0 for flat
  bool curved_x = true, curved_y = true;
  double kappa = 1.0;        // 1 + conic constant
  std::array<double, 4> a{}; // A4..A10 of an even asphere
  bool polynomial() const { return a[0] != 0.0 || a[1] != 0.0 || a[2] != 0.0 || a[3] != 0.0; }
  bool flat() const { return curvature == 0.0 && !polynomial(); }
};

inline SurfaceGeometry geometry_of(const Event& e) {
  SurfaceGeometry g;
  if (e.shape == Shape::Flat || e.radius == 0.0) {
    g.curvature = 0.0;
  } else {
    g.curvature = 1.0 / e.radius;
  }
  switch (e.shape) {
  case Shape::Flat: g.curvature = 0.0; break;
  case Shape::Spherical: break;
  case Shape::CylinderX: g.curved_x = false; break; // axis along x: straight in x
  case Shape::CylinderY: g.curved_y = false; break; // axis along y: straight in y
  case Shape::Asphere:
    g.kappa = 1.0 + e.asphere.conic;
    g.a = e.asphere.a;
    break;
  }
  return g;
}

enum class HitStatus { Ok, Missed };

namespace detail {
// x² + y² restricted to the curved directions.
template <class S> S curved_square(const SurfaceGeometry& g, const S& x, const S& y) {
  if (g.curved_x && g.curved_y) return x * x + y * y;
  return g.curved_x ? x * x : y * y;
}
template <class S> S curved_dot(const SurfaceGeometry& g, const S& x, const S& dx, const S& y, const S& dy) {
  if (g.curved_x && g.curved_y) return x * dx + y * dy;
  return g.curved_x ? x * dx : y * dy;
}
} // namespace detail

namespace detail {
// Is t forward of where the light is (t_origin, up to rounding)? The tolerance is far below any
// optical length (1e-9 relative, 1 pm absolute) and far above the rounding of t.
inline bool forward_of(double t, double t_origin) { return !(t < t_origin - 1e-9 * (1.0 + std::abs(t_origin))); }
} // namespace detail

// The first forward intersection of the ray with the quadric's own domain: the sheet / half of the
// vertex (normal nz = 1 − κ c z > 0), at t ≥ r.t_origin (where the light is). Of the two roots of
// A t² + 2 B t + C = 0, t₁ = −C / (B + sgn(B) sqrt(B² − A C)) vanishes on the axis and loses no
// digits (analytic at the axis, B → −dz, so it expands cleanly as a series); the other is
// t₂ = −(B + sgn(B) sqrt(B² − A C)) / A. With the light's position known (after an interface) the
// hit is the smaller of the two that lie forward of it in the domain; for an input ray (t_origin
// = −∞: a line given at a plane, the light anywhere before it) it is t₁, the root nearer the
// plane, if that lies in the domain. The choice is made at the expansion point (value); for an
// ordinary ray it is t₁. dz is the ray's signed z direction.
template <class S>
HitStatus intersect_quadric(const SurfaceGeometry& g, const Ray<S>& r, const S& dz, SurfaceHit<S>& hit) {
  using std::sqrt;
  const double c = g.curvature;
  if (c == 0.0) {                                                       // a plane: the vertex plane itself
    if (!detail::forward_of(0.0, r.t_origin)) return HitStatus::Missed; // the light is already past it
    hit.t = 0.0 * r.x;
    hit.x = r.x;
    hit.y = r.y;
    hit.z = 0.0 * r.x;
    hit.nx = 0.0 * r.x;
    hit.ny = 0.0 * r.x;
    hit.nz = 0.0 * r.x + 1.0;
    return HitStatus::Ok;
  }
  const S A = c * (detail::curved_square(g, r.dx, r.dy) + g.kappa * (dz * dz));
  const S B = c * detail::curved_dot(g, r.x, r.dx, r.y, r.dy) - dz;
  const S C = c * detail::curved_square(g, r.x, r.y);
  const S disc = B * B - A * C;
  if (!(value(disc) >= 0.0)) return HitStatus::Missed; // also catches NaN
  const S denom = B + sign_of(B) * sqrt(disc);
  if (value(denom) == 0.0) return HitStatus::Missed;
  // Which root: the smaller forward one in the domain, decided at the expansion point.
  const double vdz = value(dz), kc = g.kappa * c;
  auto usable = [&](double t) {
    return std::isfinite(t) && detail::forward_of(t, r.t_origin) && 1.0 - kc * t * vdz > 0.0;
  };
  const double t1 = -value(C) / value(denom);
  const double t2 = value(A) != 0.0 ? -value(denom) / value(A) : std::numeric_limits<double>::quiet_NaN();
  const bool use1 = usable(t1), use2 = std::isfinite(r.t_origin) && usable(t2);
  if (!use1 && !use2) return HitStatus::Missed;
  if (use1 && (!use2 || t1 <= t2)) {
    hit.t = -C / denom;
  } else {
    hit.t = -denom / A;
  }
  hit.x = r.x + hit.t * r.dx;
  hit.y = r.y + hit.t * r.dy;
  hit.z = hit.t * dz;
  // Normal −∇F/2 = (−c mx x, −c my y, 1 − κ c z): unit on a sphere or cylinder (κ = 1).
  hit.nz = 1.0 - (g.kappa * c) * hit.z;
  if (!(value(hit.nz) > 0.0)) return HitStatus::Missed; // the far sheet / back half of the surface
  hit.nx = g.curved_x ? -c * hit.x : 0.0 * hit.x;
  hit.ny = g.curved_y ? -c * hit.y : 0.0 * hit.y;
  if (g.kappa != 1.0) {
    const S inv = 1.0 / sqrt(hit.nx * hit.nx + hit.ny * hit.ny + hit.nz * hit.nz);
    hit.nx *= inv;
    hit.ny *= inv;
    hit.nz *= inv;
  }
  return HitStatus::Ok;
}

// Even asphere sag z(s), s = x² + y²: c s / (1 + sqrt(1 − κ c² s)) + A4 s² + A6 s³ + A8 s⁴ + A10 s⁵,
// and dz/ds. Returns false where the conic does not exist (1 − κ c² s < 0).
template <class S> bool asphere_sag(const SurfaceGeometry& g, const S& s, S& sag, S& slope) {
  using std::sqrt;
  const double c = g.curvature;
  const S root_arg = 1.0 - (g.kappa * c * c) * s;
  if (!(value(root_arg) > 0.0)) return false;
  const S root = sqrt(root_arg);
  sag = (c * s) / (1.0 + root);
  slope = c / (2.0 * root);
  if (g.polynomial()) {
    // P(s) = s² (A4 + A6 s + A8 s² + A10 s³), P'(s) = s (2 A4 + 3 A6 s + 4 A8 s² + 5 A10 s³), by Horner.
    S q = g.a[3] * s + g.a[2];
    S dq = (5.0 * g.a[3]) * s + 4.0 * g.a[2];
    q = q * s + g.a[1];
    dq = dq * s + 3.0 * g.a[1];
    q = q * s + g.a[0];
    dq = dq * s + 2.0 * g.a[0];
    sag += q * (s * s);
    slope += dq * s;
  }
  return true;
}

struct NewtonReport {
  int iterations = 0;
  bool converged = false;
};

namespace detail {
// An upper bound on |sag(s)| term by term (the size of what is summed), for the rounding level.
inline double sag_size(const SurfaceGeometry& g, double s) {
  const double c = std::abs(g.curvature);
  const double root = std::sqrt(std::max(0.0, 1.0 - g.kappa * g.curvature * g.curvature * s));
  double p = std::abs(g.a[3]);
  for (int i = 2; i >= 0; --i) p = p * s + std::abs(g.a[size_t(i)]);
  return c * s / (1.0 + root) + p * s * s;
}
} // namespace detail

// Newton iteration on f(t) = t dz − sag(s(t)) along the ray, started at `t` (the base conic's
// intersection). In series arithmetic each step doubles the number of correct orders, so the
// iteration reaches the exact truncated Taylor expansion; a series stops when a step is at
// rounding level relative to t in every coefficient (or is zero).
//
// A double stops when the residual |f| is at the rounding level of evaluating f at that height —
// 16 ε times the sizes summed in it: |t dz|, the sag's terms, and the rounding of the hit point
// (ε (|x| + |t dx|)) carried through the sag's slope — or when the steps, already at rounding
// level, stop shrinking. Both tests are in absolute terms of the height, so a well-posed hit
// cannot fail them: once Newton has converged the computed residual is within twice the rounding
// of f. Newton is safeguarded for a double: a step that leaves the conic's domain is halved, and
// once f has changed sign a step that leaves the bracket is replaced by bisection.
template <class S>
NewtonReport newton_asphere(const SurfaceGeometry& g, const Ray<S>& r, const S& dz, S& t, int max_iterations = 64) {
  constexpr bool is_double = std::is_same_v<S, double>;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  NewtonReport report;
  [[maybe_unused]] double lo = 0.0, hi = 0.0;
  [[maybe_unused]] bool bracketed_lo = false, bracketed_hi = false; // f < 0 at lo, f > 0 at hi
  [[maybe_unused]] double previous_step = std::numeric_limits<double>::infinity();
  for (int k = 0; k < max_iterations; ++k) {
    const S hx = r.x + t * r.dx, hy = r.y + t * r.dy;
    const S s = hx * hx + hy * hy;
    S sag = 0.0, slope = 0.0;
    if (!asphere_sag(g, s, sag, slope)) return report;
    const S f = t * dz - sag;
    const S df = dz - 2.0 * slope * (hx * r.dx + hy * r.dy);
    if (value(df) == 0.0) return report;
    S step = f / df;
    report.iterations = k + 1;
    if constexpr (is_double) {
      const double noise = 16.0 * eps *
                           (std::abs(t * dz) + detail::sag_size(g, s) +
                            2.0 * std::abs(slope) *
                                (std::abs(hx) * (std::abs(r.x) + std::abs(t * r.dx)) +
                                 std::abs(hy) * (std::abs(r.y) + std::abs(t * r.dy))));
      if (!std::isfinite(f) || !std::isfinite(df)) return report;
      if (std::abs(f) <= noise) { // at the rounding level: one last step, within the noise of f
        t -= step;
        report.converged = true;
        return report;
      }
      // The bracket: the latest iterates with f < 0 and with f > 0 enclose a root.
      if (f < 0.0) {
        lo = t;
        bracketed_lo = true;
      } else {
        hi = t;
        bracketed_hi = true;
      }
      double next = t - step;
      if (bracketed_lo && bracketed_hi && !(next > std::min(lo, hi) && next < std::max(lo, hi))) next = 0.5 * (lo + hi);
      // Stay inside the conic's domain: halve the step until the sag exists there.
      for (int h = 0; h < 60; ++h) {
        const double nx = r.x + next * r.dx, ny = r.y + next * r.dy;
        S unused_sag = 0.0, unused_slope = 0.0;
        if (asphere_sag(g, S(nx * nx + ny * ny), unused_sag, unused_slope)) break;
        next = 0.5 * (t + next);
      }
      step = t - next;
      const double size = std::abs(step);
      t = next;
      if (!std::isfinite(size)) return report;
      // Steps already at rounding level that no longer shrink: the iteration sits in the noise.
      const bool stalled = k >= 2 && size >= 0.5 * previous_step && size <= 64.0 * eps * (1.0 + std::abs(t));
      if (size == 0.0 || stalled) {
        report.converged = true;
        return report;
      }
      previous_step = size;
    } else {
      t -= step;
      const double size = magnitude(step);
      if (!std::isfinite(size)) return report;
      if (size <= 4e-16 * magnitude(t) || size == 0.0) {
        report.converged = true;
        return report;
      }
    }
  }
  return report;
}

// The hit on an even asphere: Newton from the base conic's first forward intersection (for a
// double whose base conic is missed: from the vertex plane, or from where the light is if that
// lies beyond it), then the normal (−2 z' x, −2 z' y, 1) normalized, where z' = dz/ds. The hit
// must lie forward of where the light is (t ≥ r.t_origin).
template <class S>
HitStatus intersect_asphere(const SurfaceGeometry& g, const Ray<S>& r, const S& dz, SurfaceHit<S>& hit,
                            NewtonReport* report = nullptr) {
  using std::sqrt;
  S t = 0.0 * r.x;
  if (intersect_quadric(g, r, dz, hit) == HitStatus::Ok) {
    t = hit.t;
  } else if constexpr (std::is_same_v<S, double>) {
    t = std::max(0.0, r.t_origin);
  } else {
    return HitStatus::Missed;
  }
  const NewtonReport rep = newton_asphere(g, r, dz, t);
  if (report) *report = rep;
  if (!rep.converged) return HitStatus::Missed;
  if (!detail::forward_of(value(t), r.t_origin)) return HitStatus::Missed;
  hit.t = t;
  hit.x = r.x + t * r.dx;
  hit.y = r.y + t * r.dy;
  hit.z = t * dz;
  S sag = 0.0, slope = 0.0;
  if (!asphere_sag(g, hit.x * hit.x + hit.y * hit.y, sag, slope)) return HitStatus::Missed;
  const S nx = -2.0 * slope * hit.x, ny = -2.0 * slope * hit.y;
  const S inv = 1.0 / sqrt(nx * nx + ny * ny + 1.0);
  hit.nx = nx * inv;
  hit.ny = ny * inv;
  hit.nz = inv;
  return HitStatus::Ok;
}

// Any supported surface. An asphere without polynomial terms is a conic (a quadric, closed form),
// and with conic 0 a sphere: the same code path, so those cases agree bit for bit.
template <class S>
HitStatus intersect_surface(const SurfaceGeometry& g, const Ray<S>& r, const S& dz, SurfaceHit<S>& hit) {
  if (g.polynomial()) return intersect_asphere(g, r, dz, hit);
  return intersect_quadric(g, r, dz, hit);
}

} // namespace polyc::optics
