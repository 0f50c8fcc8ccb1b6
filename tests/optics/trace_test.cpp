// The exact tracer against an independent 3-D vector-form Snell tracer written here (different
// code path: absolute coordinates, centre-of-curvature intersection, no reduced rays), and
// against analytic cases.
#include "compiler/optics/trace.h"
#include "compiler/optics/transfer.h"
#include "tests/optics/tessar.h"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>

using namespace polyc;
using namespace polyc::optics;
using polyc::optics::testing::kTessar;
using polyc::optics::testing::kTessarSurfaces;

namespace {

using Vec3 = std::array<double, 3>;
Vec3 operator+(Vec3 a, Vec3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 operator-(Vec3 a, Vec3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 operator*(double s, Vec3 a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(Vec3 a, Vec3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 normalized(Vec3 a) { return (1.0 / std::sqrt(dot(a, a))) * a; }

// Independent reference: the surface intersected through its centre C (a sphere, or a cylinder
// whose straight direction is masked out), both roots computed and the one nearer the vertex plane
// kept; Snell as t = η i + (η cosθi − cosθt) n with n facing the ray; mirrors d − 2 (d·n) n.
struct Reference {
  Vec3 p, d;
  bool ok = true;
  void interact(double z_vertex, double radius, double n1, double n2, bool mirror = false, Vec3 mask = {1, 1, 1}) {
    Vec3 hit;
    Vec3 normal;
    if (radius == 0.0) {
      const double t = (z_vertex - p[2]) / d[2];
      hit = p + t * d;
      normal = {0, 0, 1};
    } else {
      const Vec3 c{0, 0, z_vertex + radius};
      auto mdot = [&](Vec3 a, Vec3 b) { return mask[0] * a[0] * b[0] + mask[1] * a[1] * b[1] + a[2] * b[2]; };
      const Vec3 oc = p - c;
      const double a = mdot(d, d), b = mdot(oc, d), q = mdot(oc, oc) - radius * radius;
      const double disc = b * b - a * q;
      if (disc < 0) {
        ok = false;
        return;
      }
      const double t1 = (-b - std::sqrt(disc)) / a, t2 = (-b + std::sqrt(disc)) / a;
      const Vec3 h1 = p + t1 * d, h2 = p + t2 * d;
      hit = std::abs(h1[2] - z_vertex) < std::abs(h2[2] - z_vertex) ? h1 : h2;
      const Vec3 r = hit - c;
      normal = normalized({mask[0] * r[0], mask[1] * r[1], r[2]});
    }
    if (dot(normal, d) > 0) normal = -1.0 * normal; // face the incoming ray
    const double cosi = -dot(normal, d);
    p = hit;
    if (mirror) {
      d = d + (2 * cosi) * normal;
      return;
    }
    const double eta = n1 / n2;
    const double k = 1 - eta * eta * (1 - cosi * cosi);
    if (k < 0) {
      ok = false;
      return;
    }
    d = eta * d + (eta * cosi - std::sqrt(k)) * normal;
  }
  void refract_sphere(double z_vertex, double radius, double n1, double n2) { interact(z_vertex, radius, n1, n2); }
  Vec3 at_plane(double z) const { return p + ((z - p[2]) / d[2]) * d; }
};

double nd_of(const testing::TessarSurface& s) {
  return s.nd == 1.0 ? 1.0 : index_at(testing::medium(s.nd, s.vd), kLambdaD_nm);
}

} // namespace

TEST_CASE("exact tracer matches an independent vector Snell tracer on the tessar", "[trace]") {
  const auto tessar = testing::tessar_path();
  int compared = 0;
  for (double x0 : {-12.0, -5.0, 0.0, 3.0, 11.0})
    for (double y0 : {-9.0, 0.0, 7.5})
      for (double dx0 : {-0.15, 0.0, 0.08, 0.2})
        for (double dy0 : {-0.1, 0.0, 0.12}) {
          Ray<double> in{x0, y0, dx0, dy0, +1};
          const TraceResult mine = trace(tessar.path, in, kLambdaD_nm);

          Reference ref{{x0, y0, 0.0}, {dx0, dy0, std::sqrt(1 - dx0 * dx0 - dy0 * dy0)}};
          double z = 0.0, n = 1.0;
          for (int i = 0; i < kTessarSurfaces; ++i) {
            const auto& s = kTessar[i];
            const double n2 = s.stop ? n : nd_of(s);
            if (!s.stop) ref.refract_sphere(z, s.radius, n, n2);
            n = n2;
            z += s.thickness;
          }
          if (!ref.ok) {
            CHECK(!mine.status.ok());
            continue;
          }
          REQUIRE((mine.status.status == RayStatus::Ok || mine.status.status == RayStatus::Vignetted));
          const Vec3 end = ref.at_plane(z);
          CHECK(mine.ray.x == Approx(end[0]).margin(1e-10));
          CHECK(mine.ray.y == Approx(end[1]).margin(1e-10));
          CHECK(mine.ray.dx == Approx(ref.d[0]).margin(1e-13));
          CHECK(mine.ray.dy == Approx(ref.d[1]).margin(1e-13));
          ++compared;
        }
  CHECK(compared > 100);
}

TEST_CASE("a ray through the centre of curvature is undeviated", "[trace][analytic]") {
  Dispersion glass;
  glass.model = Dispersion::Model::Constant;
  glass.n_const = 1.5;
  for (double radius : {50.0, -30.0}) {
    Event e;
    e.kind = EventKind::Refract;
    e.shape = Shape::Spherical;
    e.radius = radius;
    e.after = &glass;
    Path path;
    path.events = {e};
    for (double x0 : {-8.0, 2.5, 10.0})
      for (double y0 : {-4.0, 0.0, 6.0}) {
        // Aim from (x0, y0, 0) at the centre (0, 0, R): the ray meets the surface along the normal.
        const double len = std::sqrt(x0 * x0 + y0 * y0 + radius * radius);
        const double s = radius > 0 ? 1.0 : -1.0; // travel towards +z
        Ray<double> in{x0, y0, -s * x0 / len, -s * y0 / len, +1};
        const TraceResult out = trace(path, in, kLambdaD_nm);
        REQUIRE(out.status.ok());
        CHECK(out.ray.dx == Approx(in.dx).margin(1e-15));
        CHECK(out.ray.dy == Approx(in.dy).margin(1e-15));
        // Same direction, so projecting the hit back along it lands on the start point.
        CHECK(out.ray.x == Approx(x0).margin(1e-12));
        CHECK(out.ray.y == Approx(y0).margin(1e-12));
      }
  }
}

TEST_CASE("a flat plate shifts a ray laterally by t sinθ (1 − cosθ / sqrt(n² − sin²θ))", "[trace][analytic]") {
  Dispersion glass;
  glass.n_const = 1.7;
  const double t = 12.0, n = glass.n_const;
  Path path;
  Event a;
  a.kind = EventKind::Refract;
  a.shape = Shape::Flat;
  a.after = &glass;
  Event p;
  p.kind = EventKind::Propagate;
  p.distance = t;
  Event b = a;
  b.before = &glass;
  b.after = nullptr;
  path.events = {a, p, b};
  for (double theta_deg : {0.0, 5.0, 20.0, 45.0, 70.0}) {
    const double th = theta_deg * M_PI / 180.0;
    Ray<double> in{1.0, -2.0, std::sin(th), 0.0, +1};
    const TraceResult out = trace(path, in, kLambdaD_nm);
    REQUIRE(out.status.ok());
    const double shift = t * std::sin(th) * (1.0 - std::cos(th) / std::sqrt(n * n - std::sin(th) * std::sin(th)));
    // Perpendicular distance between the undeviated line and the emerging (parallel) ray.
    const double undeviated_x = in.x + t * std::tan(th);
    CHECK((undeviated_x - out.ray.x) * std::cos(th) == Approx(shift).margin(1e-12));
    CHECK(out.ray.dx == Approx(in.dx).margin(1e-15));
    CHECK(out.ray.y == Approx(-2.0).margin(1e-15));
  }
}

TEST_CASE("propagation runs forwards and backwards by the signed distance", "[trace]") {
  Ray<double> r{1.0, 2.0, 0.3, -0.2, +1};
  const double dz = std::sqrt(1 - 0.09 - 0.04);
  Ray<double> f = r;
  propagate(f, 10.0);
  CHECK(f.x == Approx(1.0 + 10.0 * 0.3 / dz));
  CHECK(f.y == Approx(2.0 - 10.0 * 0.2 / dz));
  propagate(f, -10.0);
  CHECK(f.x == Approx(1.0).margin(1e-14));
  CHECK(f.y == Approx(2.0).margin(1e-14));
  // After a reflection (dz < 0) the path's distances are negative and x moves along dx / |dz|.
  Ray<double> back{1.0, 2.0, 0.3, -0.2, -1};
  propagate(back, -10.0);
  CHECK(back.x == Approx(1.0 + 10.0 * 0.3 / dz));
}

TEST_CASE("tracer statuses: ok, vignetted, missed, TIR, bad input; no silent NaN", "[trace][status]") {
  const auto tessar = testing::tessar_path();
  SECTION("axis ray is ok and lands on the axis") {
    const TraceResult r = trace(tessar.path, {0, 0, 0, 0, +1}, kLambdaD_nm);
    CHECK(r.status.ok());
    CHECK(r.ray.x == 0.0);
    REQUIRE(r.records.size() == 2);
    CHECK(r.records[0].label == "stop1");
    CHECK(r.records[1].label == "sensor");
  }
  SECTION("outside the stop: vignetted at the stop, still traced") {
    const TraceResult r = trace(tessar.path, {18.0, 0, 0, 0, +1}, kLambdaD_nm);
    CHECK(r.status.status == RayStatus::Vignetted);
    CHECK(r.status.surface == 3);
    CHECK(std::isfinite(r.ray.x));
    CHECK(to_string(r.status) == "vignetted:4"); // user-facing numbers are 1-based
  }
  SECTION("outside the first semi-aperture: vignetted at surface 0") {
    const TraceResult r = trace(tessar.path, {19.5, 0, 0.05, 0, +1}, kLambdaD_nm);
    CHECK(r.status.status == RayStatus::Vignetted);
    CHECK(r.status.surface == 0);
  }
  SECTION("beyond the sphere: missed") {
    const TraceResult r = trace(tessar.path, {45.0, 0, 0, 0, +1}, kLambdaD_nm);
    CHECK(r.status.status == RayStatus::Missed);
    CHECK(r.status.surface == 0);
    CHECK(std::isnan(r.ray.x)); // NaN only together with a failing status
    CHECK(to_string(r.status) == "missed:1");
  }
  SECTION("bad input") {
    CHECK(trace(tessar.path, {0, 0, 0.8, 0.6, +1}, kLambdaD_nm).status.status == RayStatus::BadInput);
    CHECK(trace(tessar.path, {0, 0, 1.2, 0, +1}, kLambdaD_nm).status.status == RayStatus::BadInput);
    CHECK(trace(tessar.path, {NAN, 0, 0, 0, +1}, kLambdaD_nm).status.status == RayStatus::BadInput);
    CHECK(to_string(trace(tessar.path, {0, 0, 1, 0, +1}, kLambdaD_nm).status) == "bad-input");
  }
  SECTION("total internal reflection leaving glass at a steep angle") {
    Dispersion glass;
    glass.n_const = 1.5;
    Event out;
    out.kind = EventKind::Refract;
    out.shape = Shape::Flat;
    out.surface = 5;
    out.before = &glass;
    Path p;
    p.events = {out};
    const double critical = std::asin(1 / 1.5);
    CHECK(trace(p, {0, 0, std::sin(critical - 0.01), 0, +1}, kLambdaD_nm).status.ok());
    const TraceResult r = trace(p, {0, 0, std::sin(critical + 0.01), 0, +1}, kLambdaD_nm);
    CHECK(r.status.status == RayStatus::TotalInternalReflection);
    CHECK(r.status.surface == 5);
    CHECK(to_string(r.status) == "tir:6");
  }
}

TEST_CASE("reflection flips dz and mirrors about the normal", "[trace]") {
  Event m;
  m.kind = EventKind::Reflect;
  m.shape = Shape::Flat;
  Path p;
  p.events = {m};
  const TraceResult r = trace(p, {1, 2, 0.3, 0.1, +1}, kLambdaD_nm);
  REQUIRE(r.status.ok());
  CHECK(r.ray.direction == -1);
  CHECK(r.ray.dx == Approx(0.3));
  // A concave mirror (R < 0, centre on the −z side... here R = −100: centre at z = −100) sends a
  // paraxial ray parallel to the axis towards the focus at R/2 in front of it.
  Event c = m;
  c.shape = Shape::Spherical;
  c.radius = -100.0;
  Event back;
  back.kind = EventKind::Propagate;
  back.distance = -50.0; // the focal plane, 50 mm in front (towards −z)
  p.events = {c, back};
  const TraceResult f = trace(p, {0.01, 0, 0, 0, +1}, kLambdaD_nm);
  REQUIRE(f.status.ok());
  CHECK(f.ray.direction == -1);
  CHECK(f.ray.x == Approx(0.0).margin(1e-8));
}

TEST_CASE("exact tracer matches the reference on cylinders and a two-mirror fold", "[trace]") {
  Dispersion glass;
  glass.n_const = 1.55;
  auto ev = [&](EventKind kind, Shape shape, double radius, const Dispersion* before, const Dispersion* after) {
    Event e;
    e.kind = kind;
    e.shape = shape;
    e.radius = radius;
    e.before = before;
    e.after = after;
    return e;
  };
  auto gap = [](double d) {
    Event e;
    e.kind = EventKind::Propagate;
    e.distance = d;
    return e;
  };
  // z: cylinder-x at 0 (axis along x: curved in y), cylinder-y at 6, concave mirror at 10 sending
  // the light back, a second mirror (cylinder-x) at 2 sending it forward again, out to z = 30.
  Path path;
  path.events = {ev(EventKind::Refract, Shape::CylinderX, 40.0, nullptr, &glass),   gap(6.0),
                 ev(EventKind::Refract, Shape::CylinderY, -30.0, &glass, nullptr),  gap(4.0),
                 ev(EventKind::Reflect, Shape::Spherical, 80.0, nullptr, nullptr),  gap(-8.0),
                 ev(EventKind::Reflect, Shape::CylinderX, -60.0, nullptr, nullptr), gap(28.0)};
  int compared = 0;
  for (double x0 : {-5.0, 0.0, 4.0})
    for (double y0 : {-3.0, 2.0})
      for (double dx0 : {-0.1, 0.05})
        for (double dy0 : {-0.08, 0.0, 0.12}) {
          const TraceResult mine = trace(path, {x0, y0, dx0, dy0, +1}, kLambdaD_nm);
          Reference ref{{x0, y0, 0.0}, {dx0, dy0, std::sqrt(1 - dx0 * dx0 - dy0 * dy0)}};
          ref.interact(0.0, 40.0, 1.0, 1.55, false, {0, 1, 1});
          ref.interact(6.0, -30.0, 1.55, 1.0, false, {1, 0, 1});
          ref.interact(10.0, 80.0, 1.0, 1.0, true);
          ref.interact(2.0, -60.0, 1.0, 1.0, true, {0, 1, 1});
          REQUIRE(ref.ok);
          REQUIRE(mine.status.ok());
          CHECK(mine.ray.direction == +1);
          const Vec3 end = ref.at_plane(30.0);
          CHECK(mine.ray.x == Approx(end[0]).margin(1e-10));
          CHECK(mine.ray.y == Approx(end[1]).margin(1e-10));
          CHECK(mine.ray.dx == Approx(ref.d[0]).margin(1e-13));
          CHECK(mine.ray.dy == Approx(ref.d[1]).margin(1e-13));
          ++compared;
        }
  CHECK(compared == 36);
}
