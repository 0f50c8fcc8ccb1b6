// Construction kit (paper eqs. 9–10): per-element systems composed with truncation equal one
// Tps ray pushed through the whole path, to rounding, at every degree — with λ as a variable,
// normalized inputs, cylinders, an asphere and a two-bounce (ghost-like) path too. Degree 1 is
// the product of the elements' ABCD matrices.
#include "compiler/optics/expansion.h"
#include "compiler/optics/trace.h"
#include "tests/optics/expansion_paraxial.h"
#include "tests/optics/tessar.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace polyc;
using namespace polyc::optics;

namespace {
// Largest coefficient difference relative to the largest coefficient, over all outputs.
double relative_difference(const poly::TpsSystem& a, const poly::TpsSystem& b) {
  double diff = 0, size = 0;
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < a[k].size(); ++i) {
      diff = std::max(diff, std::abs(a[k].coefficient(i) - b[k].coefficient(i)));
      size = std::max(size, std::abs(a[k].coefficient(i)));
    }
  return diff / size;
}
} // namespace

TEST_CASE("tessar: composing element systems equals tracing one Tps ray", "[kit]") {
  const auto tessar = testing::tessar_path();
  for (int degree = 1; degree <= 9; ++degree) {
    ExpansionSpace space;
    space.degree = degree;
    const double d = relative_difference(compose_path(tessar.path, space), expand_path(tessar.path, space).ray);
    INFO("degree " << degree);
    CHECK(d < 1e-13);
  }
}

TEST_CASE("tessar with wavelength as a variable and normalized inputs: both routes agree", "[kit]") {
  const auto tessar = testing::tessar_path();
  ExpansionSpace space;
  space.degree = 5;
  space.scale = {15, 15, 0.2, 0.2};
  space.lambda_nm = 550;
  space.lambda_scale = 110; // 440..660 nm
  const auto traced = expand_path(tessar.path, space).ray;
  CHECK(traced.variables() == 5);
  CHECK(relative_difference(compose_path(tessar.path, space), traced) < 1e-13);
  // The λ dependence is real: at u_λ = ±1 the axial colour moves the focus.
  const double blue[5] = {0.5, 0, 0, 0, -1}, red[5] = {0.5, 0, 0, 0, 1};
  CHECK(std::abs(traced[2].evaluate(blue) - traced[2].evaluate(red)) > 1e-6);
  // And it matches the exact tracer at that wavelength (an on-axis-ish ray, degree 5 error tiny).
  const double u[5] = {0.1, -0.05, 0.02, 0.01, 0.3};
  const Ray<double> r{1.5, -0.75, 0.004, 0.002, +1};
  const TraceResult ex = trace(tessar.path, r, 550 + 110 * 0.3);
  CHECK(traced[0].evaluate(u) == Approx(ex.ray.x).margin(1e-9));
  CHECK(traced[3].evaluate(u) == Approx(ex.ray.dy).margin(1e-12));
}

TEST_CASE("cylinders, an asphere and a two-bounce path: both routes agree", "[kit]") {
  Dispersion glass;
  glass.model = Dispersion::Model::Abbe;
  glass.nd = 1.62;
  glass.vd = 36;
  auto surface = [&](EventKind kind, Shape shape, double radius, const Dispersion* before, const Dispersion* after) {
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
  Event asph = surface(EventKind::Refract, Shape::Asphere, -35.0, nullptr, &glass);
  asph.asphere.conic = -0.5;
  asph.asphere.a = {1e-5, -2e-8, 0, 0};
  Path path;
  path.name = "ghost-like";
  path.events = {surface(EventKind::Refract, Shape::CylinderX, 50.0, nullptr, &glass), gap(6.0),
                 surface(EventKind::Refract, Shape::CylinderY, -80.0, &glass, nullptr), gap(3.0), asph, gap(5.0),
                 // reflect back at the asphere's rear, travel backwards, reflect forwards at the first cylinder
                 surface(EventKind::Reflect, Shape::Spherical, -60.0, &glass, &glass), gap(-5.0),
                 surface(EventKind::Refract, Shape::Asphere, -35.0, &glass, nullptr), gap(-3.0),
                 surface(EventKind::Refract, Shape::CylinderY, -80.0, nullptr, &glass), gap(-6.0),
                 surface(EventKind::Reflect, Shape::CylinderX, 50.0, &glass, &glass), gap(6.0),
                 surface(EventKind::Refract, Shape::CylinderY, -80.0, &glass, nullptr), gap(40.0)};
  path.events[8].asphere = asph.asphere;
  for (int degree : {1, 3, 5, 7}) {
    ExpansionSpace space;
    space.degree = degree;
    space.lambda_scale = 100;
    const auto traced = expand_path(path, space);
    CHECK(traced.direction == +1);
    INFO("degree " << degree);
    CHECK(relative_difference(compose_path(path, space), traced.ray) < 1e-12);
  }
}

TEST_CASE("degree 1 is the product of the element ABCD matrices", "[kit][paraxial]") {
  const auto tessar = testing::tessar_path(false);
  frontend::Abcd product; // identity
  for (const Event& e : tessar.path.events) {
    Path one;
    one.events = {e};
    const frontend::Abcd m = testing::expansion_abcd_x(one);
    product = {m.a * product.a + m.b * product.c, m.a * product.b + m.b * product.d, m.c * product.a + m.d * product.c,
               m.c * product.b + m.d * product.d};
  }
  const frontend::Abcd whole = testing::expansion_abcd_x(tessar.path);
  CHECK(product.a == Approx(whole.a).epsilon(1e-13));
  CHECK(product.b == Approx(whole.b).epsilon(1e-13));
  CHECK(product.c == Approx(whole.c).epsilon(1e-13));
  CHECK(product.d == Approx(whole.d).epsilon(1e-13));
  // The linear part of a degree-9 expansion is the degree-1 expansion (truncation is exact).
  ExpansionSpace s9;
  s9.degree = 9;
  const auto lin = expand_path(tessar.path, s9).ray.linear_part();
  CHECK(lin[0][0] == Approx(whole.a).epsilon(1e-13));
  CHECK(lin[2][0] == Approx(whole.c).epsilon(1e-13));
}

TEST_CASE("expansion errors name the failing surface", "[kit]") {
  Event e;
  e.kind = EventKind::Refract;
  e.shape = Shape::Spherical;
  e.radius = 5.0;
  e.surface = 2;
  Path p;
  p.name = "image";
  p.events = {e};
  ExpansionSpace space;
  space.centre = {7.0, 0, 0, 0, +1}; // outside the 5 mm sphere
  CHECK_THROWS_WITH(expand_path(p, space), Catch::Contains("misses surface 3"));
  space.centre = {0, 0, 0.9, 0.5, +1};
  CHECK_THROWS_AS(expand_path(p, space), ExpansionError);
  space.centre = {};
  space.degree = 99;
  CHECK_THROWS_AS(expand_path(p, space), ExpansionError);
}

TEST_CASE("zoom: a thickness quadratic in t expands in t and matches the exact trace", "[kit][zoom]") {
  auto tessar = testing::tessar_path();
  // Let the stop gap vary with the zoom parameter: 4 + 3 t − 1.5 t² mm.
  for (Event& e : tessar.path.events)
    if (e.kind == EventKind::Propagate && e.surface == 3) {
      e.distance_t1 = 3.0;
      e.distance_t2 = -1.5;
    }
  ExpansionSpace space;
  space.degree = 5;
  space.zoom = 0.5;
  space.zoom_scale = 0.5; // t ∈ [0, 1]
  const auto traced = expand_path(tessar.path, space).ray;
  CHECK(traced.variables() == 5);
  CHECK(relative_difference(compose_path(tessar.path, space), traced) < 1e-13);
  for (double t : {0.0, 0.3, 1.0}) {
    const Ray<double> r{2.0, -1.0, 0.01, 0.02, +1};
    const TraceResult ex = trace(tessar.path, r, kLambdaD_nm, t);
    REQUIRE(ex.status.ok());
    const double u[5] = {2.0, -1.0, 0.01, 0.02, (t - 0.5) / 0.5};
    INFO("t = " << t);
    CHECK(traced[0].evaluate(u) == Approx(ex.ray.x).margin(1e-7));
    CHECK(traced[2].evaluate(u) == Approx(ex.ray.dx).margin(1e-9));
  }
  // The zoom moves the image: t = 0 and t = 1 differ.
  const Ray<double> r{2.0, -1.0, 0.01, 0.02, +1};
  CHECK(std::abs(trace(tessar.path, r, kLambdaD_nm, 0.0).ray.x - trace(tessar.path, r, kLambdaD_nm, 1.0).ray.x) > 1e-4);
}
