// Numerical behaviour of the optics core at the extremes (the optics part of issue 9): radius → ∞
// approaches the flat surface continuously, statuses at the TIR and grazing limits, no NaN without
// a failing status over random rays, thickness 0, long paths, degree 15.
#include "compiler/optics/expansion.h"
#include "compiler/optics/trace.h"
#include "tests/optics/tessar.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace polyc;
using namespace polyc::optics;

namespace {
Event refract(Shape shape, double radius, const Dispersion* before, const Dispersion* after) {
  Event e;
  e.kind = EventKind::Refract;
  e.shape = shape;
  e.radius = radius;
  e.before = before;
  e.after = after;
  return e;
}
Event gap(double d) {
  Event e;
  e.kind = EventKind::Propagate;
  e.distance = d;
  return e;
}
Dispersion constant(double n) {
  Dispersion d;
  d.n_const = n;
  return d;
}
} // namespace

TEST_CASE("radius -> infinity approaches the flat surface continuously (error ~ 1/R)", "[stability]") {
  const Dispersion glass = constant(1.5);
  const Ray<double> r{5.0, -3.0, 0.2, 0.1, +1};
  Path flat;
  flat.events = {refract(Shape::Flat, 0.0, nullptr, &glass), gap(10.0)};
  const TraceResult f = trace(flat, r, kLambdaD_nm);
  double previous = INFINITY;
  for (double radius : {1e2, 1e4, 1e6, 1e8, 1e10, 1e12}) {
    for (double sign : {1.0, -1.0}) {
      Path curved;
      curved.events = {refract(Shape::Spherical, sign * radius, nullptr, &glass), gap(10.0)};
      const TraceResult c = trace(curved, r, kLambdaD_nm);
      REQUIRE(c.status.ok());
      const double diff = std::hypot(c.ray.x - f.ray.x, c.ray.dx - f.ray.dx);
      INFO("radius " << sign * radius << ": difference " << diff);
      CHECK(diff < 100.0 / radius + 1e-14); // ∝ 1/R, down to rounding
      if (sign > 0) {
        CHECK(diff <= previous);
        previous = diff;
      }
    }
  }
  // The series too: a radius of 1e12 mm gives the flat expansion up to 1e-11 relative.
  ExpansionSpace space;
  space.degree = 7;
  Path almost;
  almost.events = {refract(Shape::Spherical, 1e12, nullptr, &glass), gap(10.0)};
  const auto a = expand_path(almost, space).ray, b = expand_path(flat, space).ray;
  for (int k = 0; k < 4; ++k)
    for (std::size_t i = 0; i < a[k].size(); ++i)
      CHECK(a[k].coefficient(i) == Approx(b[k].coefficient(i)).margin(1e-11));
}

TEST_CASE("status at the limits: critical angle, grazing incidence, rim of the sphere", "[stability][status]") {
  const Dispersion glass = constant(1.5);
  Path leave;
  leave.events = {refract(Shape::Flat, 0.0, &glass, nullptr)};
  const double critical = 1.0 / 1.5; // sin of the critical angle
  CHECK(trace(leave, {0, 0, critical * (1 - 1e-12), 0, +1}, kLambdaD_nm).status.ok());
  CHECK(trace(leave, {0, 0, critical * (1 + 1e-12), 0, +1}, kLambdaD_nm).status.status ==
        RayStatus::TotalInternalReflection);
  // Grazing: dx² + dy² → 1 is still a ray (status ok, finite) until it equals 1 (bad input).
  Path enter;
  enter.events = {refract(Shape::Flat, 0.0, nullptr, &glass), gap(1.0)};
  const TraceResult graze = trace(enter, {0, 0, 1 - 1e-12, 0, +1}, kLambdaD_nm);
  CHECK(graze.status.ok());
  CHECK(std::isfinite(graze.ray.x));
  CHECK(graze.ray.dx == Approx(1 / 1.5).epsilon(1e-6)); // refracted at the critical angle
  CHECK(trace(enter, {0, 0, 1.0, 0, +1}, kLambdaD_nm).status.status == RayStatus::BadInput);
  // A parallel ray at |x| = R touches the sphere's rim (tangent): beyond it the ray misses.
  Path sphere;
  sphere.events = {refract(Shape::Spherical, 10.0, nullptr, &glass)};
  CHECK(trace(sphere, {9.999, 0, 0, 0, +1}, kLambdaD_nm).status.ok());
  CHECK(trace(sphere, {10.001, 0, 0, 0, +1}, kLambdaD_nm).status.status == RayStatus::Missed);
}

TEST_CASE("random rays through the tessar: NaN only with a failing status", "[stability]") {
  const auto tessar = testing::tessar_path();
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> pos(-60.0, 60.0), dir(-1.1, 1.1);
  int counts[int(RayStatus::Backwards) + 1] = {};
  for (int i = 0; i < 20000; ++i) {
    const Ray<double> r{pos(rng), pos(rng), dir(rng), dir(rng), +1};
    const TraceResult t = trace(tessar.path, r, kLambdaD_nm);
    ++counts[int(t.status.status)];
    const bool finite = std::isfinite(t.ray.x) && std::isfinite(t.ray.y) && std::isfinite(t.ray.dx) &&
                        std::isfinite(t.ray.dy);
    const bool traced = t.status.status == RayStatus::Ok || t.status.status == RayStatus::Vignetted;
    CHECK(finite == traced);
  }
  // Every kind of failure occurs in this sample (so the check above saw each).
  CHECK(counts[int(RayStatus::Vignetted)] > 0);
  CHECK(counts[int(RayStatus::Missed)] > 0);
  CHECK(counts[int(RayStatus::BadInput)] > 0);
}

TEST_CASE("thickness 0 is the identity; a 48-surface path expands the same both ways", "[stability]") {
  const Dispersion glass = constant(1.7);
  Path zero;
  zero.events = {gap(0.0)};
  const TraceResult z = trace(zero, {1, 2, 0.3, 0.4, +1}, kLambdaD_nm);
  CHECK(z.ray.x == 1.0);
  CHECK(z.ray.y == 2.0);
  Path many;
  for (int i = 0; i < 24; ++i) {
    many.events.push_back(refract(Shape::Spherical, 200.0 + 7 * i, nullptr, &glass));
    many.events.push_back(gap(2.0));
    many.events.push_back(refract(Shape::Spherical, -(220.0 + 5 * i), &glass, nullptr));
    many.events.push_back(gap(i % 3 == 0 ? 0.0 : 1.0));
  }
  ExpansionSpace space;
  space.degree = 5;
  const auto a = expand_path(many, space).ray, b = compose_path(many, space);
  double diff = 0, size = 0;
  for (int k = 0; k < 4; ++k)
    for (std::size_t i = 0; i < a[k].size(); ++i) {
      diff = std::max(diff, std::abs(a[k].coefficient(i) - b[k].coefficient(i)));
      size = std::max(size, std::abs(a[k].coefficient(i)));
    }
  CHECK(diff <= 1e-12 * size);
}

TEST_CASE("degree 15 with wavelength: finite coefficients, finite over the normalized domain", "[stability]") {
  const auto tessar = testing::tessar_path();
  ExpansionSpace space;
  space.degree = 15;
  space.scale = {10, 10, 0.1, 0.1};
  space.lambda_nm = 550;
  space.lambda_scale = 110;
  const auto p = expand_path(tessar.path, space).ray;
  for (int k = 0; k < 4; ++k)
    for (double c : p[k].coefficients()) REQUIRE(std::isfinite(c));
  // At the corners of the normalized domain the value stays finite and near the exact trace.
  for (double sx : {-1.0, 1.0})
    for (double sd : {-1.0, 1.0})
      for (double sl : {-1.0, 1.0}) {
        const double u[5] = {sx, 0.5 * sx, sd, -sd, sl};
        const Ray<double> r{10 * u[0], 10 * u[1], 0.1 * u[2], 0.1 * u[3], +1};
        const TraceResult ex = trace(tessar.path, r, 550 + 110 * sl);
        REQUIRE(ex.status.ok());
        CHECK(p[0].evaluate(u) == Approx(ex.ray.x).margin(1e-6));
      }
}
