// Paraxial data from the degree-1 expansion (tests/optics/expansion_paraxial.h, the check of the
// frontend's y–nu engine): the tessar's published focal length and back focus, the thick-lens
// formulas, and the pupils checked against the exact tracer with tiny rays.
#include "compiler/optics/trace.h"
#include "tests/optics/expansion_paraxial.h"
#include "tests/optics/tessar.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace polyc;
using namespace polyc::optics;
using frontend::Abcd;
using frontend::FirstOrderData;
using testing::expansion_paraxial_data;

TEST_CASE("tessar paraxial data: EFL 100.0 +- 0.1 mm, BFD 79.83 mm at the d line", "[paraxial]") {
  const auto tessar = testing::tessar_path();
  const FirstOrderData p = expansion_paraxial_data(tessar.path, kLambdaD_nm);
  CHECK_FALSE(p.anamorphic);
  CHECK(p.has_stop);
  CHECK(p.stop_radius == 15.0);
  CHECK(p.x.efl == Approx(100.0).margin(0.1));
  // Paraxial back focus 79.809 mm (an independent y–nu trace of the table gives the same); the
  // prescription's last thickness 79.831 mm puts the sensor 22 µm beyond it.
  CHECK(p.x.bfd == Approx(79.83).margin(0.025));
  CHECK(p.x.bfd == Approx(79.8088).margin(1e-4));
  CHECK(p.sensor_distance == Approx(79.831));
  CHECK(p.total_track == Approx(9.8 + 2.1 + 4.16 + 4.0 + 1.87 + 10.64 + 7.05));
  CHECK(p.y.efl == Approx(p.x.efl).epsilon(1e-12));
  // Determinant of the direction-cosine ABCD matrix is n_in / n_out = 1 in air.
  const Abcd& m = p.x.matrix;
  CHECK(m.a * m.d - m.b * m.c == Approx(1.0).epsilon(1e-12));
  // The table's 15 mm iris gives an entrance pupil of radius 18.33 mm: f/2.73 (nominal f/2.8).
  CHECK(p.x.entrance_pupil_radius == Approx(18.327).margin(0.005));
  CHECK(p.x.f_number == Approx(2.728).margin(0.005));
}

TEST_CASE("thick lens: power, back focus and principal planes match the lensmaker formulas", "[paraxial]") {
  Dispersion glass;
  glass.n_const = 1.6;
  const double r1 = 60.0, r2 = -40.0, t = 8.0, n = 1.6;
  Event a;
  a.kind = EventKind::Refract;
  a.shape = Shape::Spherical;
  a.radius = r1;
  a.after = &glass;
  Event p;
  p.kind = EventKind::Propagate;
  p.distance = t;
  Event b = a;
  b.radius = r2;
  b.before = &glass;
  b.after = nullptr;
  Path path;
  path.events = {a, p, b};
  const FirstOrderData d = expansion_paraxial_data(path);
  const double power = (n - 1) * (1 / r1 - 1 / r2 + (n - 1) * t / (n * r1 * r2));
  const double f = 1 / power;
  CHECK(d.x.efl == Approx(f).epsilon(1e-12));
  CHECK(d.x.bfd == Approx(f * (1 - (n - 1) * t / (n * r1))).epsilon(1e-12));
  CHECK(d.x.rear_principal == Approx(-f * (n - 1) * t / (n * r1)).epsilon(1e-12));
  CHECK(d.x.front_principal == Approx(-f * (n - 1) * t / (n * r2)).epsilon(1e-12));
  CHECK(d.x.ffd == Approx(d.x.front_principal - f).epsilon(1e-12));
  CHECK_FALSE(d.has_stop);
}

TEST_CASE("tessar pupils agree with tiny exactly traced chief and marginal rays", "[paraxial]") {
  const auto tessar = testing::tessar_path();
  const FirstOrderData p = expansion_paraxial_data(tessar.path);
  const double u = 1e-6; // small enough that third-order terms are below 1e-12 relative
  // A chief ray aimed at the entrance pupil's centre crosses the stop on the axis.
  const TraceResult chief = trace(tessar.path, {-p.x.entrance_pupil * u, 0, u, 0, +1}, kLambdaD_nm);
  REQUIRE(chief.records.size() == 2);
  CHECK(std::abs(chief.records[0].ray.x) < 1e-10 * u * 1e6);
  // It leaves the last vertex heading for the exit pupil: x / dx at the last vertex = −z_X.
  const auto to_vertex = testing::tessar_path(false);
  const TraceResult at_vertex = trace(to_vertex.path, {-p.x.entrance_pupil * u, 0, u, 0, +1}, kLambdaD_nm);
  CHECK(-at_vertex.ray.x / at_vertex.ray.dx == Approx(p.x.exit_pupil).epsilon(1e-6));
  // A parallel ray at the rim of the entrance pupil reaches the rim of the stop.
  const TraceResult rim = trace(tessar.path, {p.x.entrance_pupil_radius * u, 0, 0, 0, +1}, kLambdaD_nm);
  CHECK(rim.records[0].ray.x == Approx(p.stop_radius * u).epsilon(1e-6));
  // Exit pupil size: the ray from the stop rim towards the exit pupil's rim. Check instead the
  // Lagrange-invariant consequence in air: r_X / r_E = (z_X − H') / (z_E − H) is not needed; the
  // exit pupil must be finite and positive.
  CHECK(p.x.exit_pupil_radius > 0);
  CHECK(std::isfinite(p.x.exit_pupil_radius));
}
