// Even asphere by Newton iteration: the exact hit satisfies the sag equation; in series
// arithmetic the iteration converges to the exact Taylor expansion (one more step changes
// nothing); and k = 0, A = 0 is the sphere exactly.
#include "compiler/optics/expansion.h"
#include "compiler/optics/surface_intersection.h"
#include "compiler/optics/trace.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace polyc;
using namespace polyc::optics;
using poly::Tps;

namespace {
Event asphere_event(double radius, double conic, std::array<double, 4> a, const Dispersion* glass) {
  Event e;
  e.kind = EventKind::Refract;
  e.shape = Shape::Asphere;
  e.radius = radius;
  e.asphere.conic = conic;
  e.asphere.a = a;
  e.after = glass;
  return e;
}
Dispersion glass_1_6() {
  Dispersion g;
  g.n_const = 1.6;
  return g;
}
double sag(double radius, double k, std::array<double, 4> a, double s) {
  const double c = 1 / radius;
  return c * s / (1 + std::sqrt(1 - (1 + k) * c * c * s)) + a[0] * s * s + a[1] * s * s * s + a[2] * s * s * s * s +
         a[3] * s * s * s * s * s;
}
const std::array<double, 4> kTerms{2e-5, -3e-8, 4e-11, -1e-14};
} // namespace

TEST_CASE("asphere: the Newton hit lies on the surface", "[asphere]") {
  const Event e = asphere_event(40.0, -0.7, kTerms, nullptr);
  const SurfaceGeometry g = geometry_of(e);
  for (double x : {-10.0, 0.0, 4.0, 12.0})
    for (double dx : {-0.2, 0.0, 0.1}) {
      const Ray<double> r{x, 0.5 * x, dx, -0.05, +1};
      SurfaceHit<double> hit;
      NewtonReport rep;
      REQUIRE(intersect_asphere(g, r, direction_z(r), hit, &rep) == HitStatus::Ok);
      CHECK(rep.converged);
      CHECK(rep.iterations <= 6);
      CHECK(hit.z == Approx(sag(40.0, -0.7, kTerms, hit.x * hit.x + hit.y * hit.y)).margin(1e-13));
      CHECK(hit.nx * hit.nx + hit.ny * hit.ny + hit.nz * hit.nz == Approx(1.0).epsilon(1e-14));
    }
}

TEST_CASE("asphere: Newton in Tps arithmetic converges to the Taylor expansion", "[asphere]") {
  const Event e = asphere_event(40.0, -0.7, kTerms, nullptr);
  const SurfaceGeometry g = geometry_of(e);
  for (int degree : {3, 7, 11}) {
    ExpansionSpace space;
    space.degree = degree;
    space.scale = {10, 10, 0.1, 0.1}; // O(1) variables over a 10 mm, 0.1 rad domain
    const Ray<Tps> r = ray_variables(space);
    const Tps dz = direction_z(r);
    SurfaceHit<Tps> quadric;
    REQUIRE(intersect_quadric(g, r, dz, quadric) == HitStatus::Ok);
    Tps t = quadric.t;
    const NewtonReport rep = newton_asphere(g, r, dz, t);
    INFO("degree " << degree << ": " << rep.iterations << " iterations");
    CHECK(rep.converged);
    // Each step doubles the number of correct orders, starting from the conic (correct to order 3).
    CHECK(rep.iterations <= 2 + int(std::ceil(std::log2(degree + 1.0))));
    // One more step changes nothing beyond rounding.
    Tps again = t;
    newton_asphere(g, r, dz, again, 1);
    double change = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      change = std::max(change, std::abs(again.coefficient(i) - t.coefficient(i)));
    CHECK(change <= 1e-15 * magnitude(t));
    // And the expansion is the true one: the sag equation holds identically in the series.
    const Tps hx = r.x + t * r.dx, hy = r.y + t * r.dy;
    Tps z = 0.0, slope = 0.0;
    REQUIRE(asphere_sag(g, hx * hx + hy * hy, z, slope));
    const Tps residual = t * dz - z;
    CHECK(magnitude(residual) <= 1e-14 * magnitude(t));
  }
}

TEST_CASE("asphere: Newton started from the vertex plane reaches the same series", "[asphere]") {
  const Event e = asphere_event(40.0, 0.0, {0, 0, 0, 0}, nullptr);
  SurfaceGeometry g = geometry_of(e);
  ExpansionSpace space;
  space.degree = 9;
  const Ray<Tps> r = ray_variables(space);
  const Tps dz = direction_z(r);
  SurfaceHit<Tps> sphere;
  REQUIRE(intersect_quadric(g, r, dz, sphere) == HitStatus::Ok);
  Tps t = 0.0 * r.x; // a start correct to order 1 only
  const NewtonReport rep = newton_asphere(g, r, dz, t);
  CHECK(rep.converged);
  CHECK(rep.iterations <= 6);
  for (std::size_t i = 0; i < t.size(); ++i) CHECK(t.coefficient(i) == Approx(sphere.t.coefficient(i)).margin(1e-15));
}

TEST_CASE("asphere with k = 0 and A = 0 equals the sphere exactly", "[asphere]") {
  const Dispersion glass = glass_1_6();
  Event sphere = asphere_event(25.0, 0.0, {0, 0, 0, 0}, &glass);
  sphere.shape = Shape::Spherical;
  const Event asphere = asphere_event(25.0, 0.0, {0, 0, 0, 0}, &glass);
  Path ps, pa;
  ps.events = {sphere};
  pa.events = {asphere};
  for (double x : {-6.0, 0.0, 3.0})
    for (double dx : {-0.3, 0.0, 0.2}) {
      const Ray<double> r{x, 1.0, dx, 0.1, +1};
      const TraceResult a = trace(pa, r, kLambdaD_nm), s = trace(ps, r, kLambdaD_nm);
      CHECK(a.ray.x == s.ray.x); // bit for bit
      CHECK(a.ray.dx == s.ray.dx);
      CHECK(a.ray.y == s.ray.y);
      CHECK(a.ray.dy == s.ray.dy);
    }
  ExpansionSpace space;
  space.degree = 7;
  const auto ea = expand_path(pa, space).ray, es = expand_path(ps, space).ray;
  for (int k = 0; k < 4; ++k) CHECK(ea[k].coefficients() == es[k].coefficients());
}

TEST_CASE("asphere expansion converges to the exact trace like s^(N+2)", "[asphere][convergence]") {
  const Dispersion glass = glass_1_6();
  Path path;
  Event p;
  p.kind = EventKind::Propagate;
  p.distance = 5.0;
  p.before = p.after = &glass;
  path.events = {asphere_event(30.0, -1.2, kTerms, &glass), p};
  for (int degree : {3, 5}) {
    ExpansionSpace space;
    space.degree = degree;
    const auto poly = expand_path(path, space).ray;
    auto err = [&](double s) {
      const Ray<double> r{6.0 * s, -4.0 * s, 0.1 * s, 0.05 * s, +1};
      const TraceResult ex = trace(path, r, kLambdaD_nm);
      REQUIRE(ex.status.ok());
      const double u[4] = {r.x, r.y, r.dx, r.dy};
      return std::hypot(poly[0].evaluate(u) - ex.ray.x, poly[1].evaluate(u) - ex.ray.y);
    };
    const double s1 = 0.2, s2 = 0.1;
    const double slope = std::log(err(s1) / err(s2)) / std::log(s1 / s2);
    INFO("degree " << degree);
    CHECK(slope == Approx(degree + 2).margin(0.15));
  }
}
