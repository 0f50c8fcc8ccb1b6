// The y–nu paraxial trace against closed-form thin- and thick-lens results.
#include "frontend/load.h"
#include "frontend/paraxial.h"

#include <catch2/catch.hpp>

using namespace polyc;
using namespace polyc::frontend;

TEST_CASE("a thick biconvex lens matches the lensmaker's equation", "[paraxial]") {
  // R1 = 50, R2 = -50, t = 5, n = 1.5: 1/f = (n-1)(1/R1 - 1/R2 + (n-1) t/(n R1 R2)).
  LensFile f = parse_lens_string(R"(lens "x" {
    stop    { radius 50 thickness 5 medium index 1.5 semi_aperture 10 }
    surface { radius -50 thickness 40 medium air semi_aperture 10 }
  })");
  const double n = 1.5, R1 = 50, R2 = -50, t = 5;
  const double power = (n - 1) * (1 / R1 - 1 / R2 + (n - 1) * t / (n * R1 * R2));
  const double efl = 1 / power;
  // Back focal distance: f (1 - (n-1) t / (n R1)).
  const double bfl = efl * (1 - (n - 1) * t / (n * R1));
  ParaxialData p = paraxial_data(f.lens);
  CHECK(p.efl == Approx(efl).epsilon(1e-12));
  CHECK(p.bfl == Approx(bfl).epsilon(1e-12));
  CHECK(p.entrance_pupil_radius == Approx(10).epsilon(1e-12)); // stop on the first surface
  CHECK(p.f_number == Approx(efl / 20).epsilon(1e-12));
  CHECK_FALSE(p.afocal);
}

TEST_CASE("entrance pupil of a stop behind a lens", "[paraxial]") {
  // Thin-ish lens f≈100 then a stop 50 mm behind: the pupil is the stop's image, magnified.
  LensFile f = parse_lens_string(R"(lens "x" {
    surface { radius 100 thickness 2 medium index 1.5 semi_aperture 15 }
    surface { flat thickness 50 medium air semi_aperture 15 }
    stop    { flat thickness 60 semi_aperture 5 }
  })");
  ParaxialData p = paraxial_data(f.lens);
  CHECK(p.efl == Approx(200).epsilon(1e-12)); // plano-convex: f = R/(n-1)
  // Plano-convex, flat back: f = R/(n-1) whatever the thickness. A ray at height h has slope
  // -h/300 in the glass (2 mm) and -h/200 behind it: at the stop it is at h (1 - 2/300 - 50/200).
  CHECK(p.entrance_pupil_radius == Approx(5 / (0.75 - 2.0 / 300)).epsilon(1e-12));
  CHECK(p.bfl == Approx(200 - 2 / 1.5 - 50).epsilon(1e-12)); // from the last vertex (the stop)
}

TEST_CASE("a cylinder focuses in its curved meridian only", "[paraxial]") {
  LensFile f = parse_lens_string(R"(lens "x" {
    stop    { radius 50 cylinder x thickness 2 medium index 1.5 semi_aperture 10 }
    surface { flat thickness 90 medium air semi_aperture 10 }
  })");
  ParaxialData y = paraxial_data(f.lens, 0, Meridian::Y); // CylinderX is curved in y
  ParaxialData x = paraxial_data(f.lens, 0, Meridian::X);
  CHECK(y.efl == Approx(100).epsilon(1e-12));
  CHECK(x.afocal);
}

TEST_CASE("first-order data: thick lens power, back focus and principal planes", "[paraxial]") {
  LensFile f = parse_lens_string(R"(lens "x" {
    stop    { radius 60 thickness 8 medium index 1.6 semi_aperture 10 }
    surface { radius -40 thickness 50 medium air semi_aperture 10 }
  })");
  const double r1 = 60.0, r2 = -40.0, t = 8.0, n = 1.6;
  const double power = (n - 1) * (1 / r1 - 1 / r2 + (n - 1) * t / (n * r1 * r2));
  const double efl = 1 / power;
  const FirstOrderData d = first_order_data(f.lens);
  CHECK_FALSE(d.anamorphic);
  REQUIRE(d.has_stop); // on the first surface: it is its own entrance pupil
  CHECK(d.x.entrance_pupil == 0.0);
  CHECK(d.x.entrance_pupil_radius == 10.0);
  CHECK(d.x.f_number == Approx(efl / 20).epsilon(1e-12));
  CHECK(d.x.efl == Approx(efl).epsilon(1e-12));
  CHECK(d.x.rear_focal_length == Approx(efl).epsilon(1e-12));
  CHECK(d.x.front_focal_length == Approx(-efl).epsilon(1e-12));
  CHECK(d.x.bfd == Approx(efl * (1 - (n - 1) * t / (n * r1))).epsilon(1e-12));
  CHECK(d.x.rear_principal == Approx(-efl * (n - 1) * t / (n * r1)).epsilon(1e-12));
  CHECK(d.x.front_principal == Approx(-efl * (n - 1) * t / (n * r2)).epsilon(1e-12));
  CHECK(d.x.ffd == Approx(d.x.front_principal - efl).epsilon(1e-12));
  CHECK(d.total_track == 8.0);
  CHECK(d.sensor_distance == 50.0);
  // Direction-cosine matrix in air: determinant n_in / n_out = 1; the old summary agrees.
  const Abcd& m = d.x.matrix;
  CHECK(m.a * m.d - m.b * m.c == Approx(1.0).epsilon(1e-12));
  CHECK(paraxial_data(f.lens).efl == Approx(d.x.rear_focal_length).epsilon(1e-12));
  CHECK(paraxial_data(f.lens).bfl == Approx(d.x.bfd).epsilon(1e-12));
}

TEST_CASE("first-order data of the tessar: EFL, back focus, pupils, f-number", "[paraxial]") {
  const LensFile f = load_lens(std::string(POLYC_LENS_DIR) + "/brendel-tessar.lens");
  const FirstOrderData p = first_order_data(f.lens, 0, kLambdaD_nm);
  CHECK_FALSE(p.anamorphic);
  REQUIRE(p.has_stop);
  CHECK(p.stop_radius == 15.0);
  CHECK(p.x.efl == Approx(100.0).margin(0.1));
  // Paraxial back focus 79.809 mm; the prescription's last thickness 79.831 mm puts the sensor
  // 22 µm beyond it (docs/optics.md).
  CHECK(p.x.bfd == Approx(79.8088).margin(1e-4));
  CHECK(p.sensor_distance == Approx(79.831));
  CHECK(p.y.efl == Approx(p.x.efl).epsilon(1e-12));
  // The 15 mm iris gives an entrance pupil of radius 18.33 mm, 13.84 mm behind the first vertex:
  // f/2.73 (nominal f/2.8).
  CHECK(p.x.entrance_pupil == Approx(13.836).margin(0.001));
  CHECK(p.x.entrance_pupil_radius == Approx(18.327).margin(0.005));
  CHECK(p.x.f_number == Approx(2.728).margin(0.005));
  CHECK(p.x.exit_pupil_radius > 0);
  const std::string text = format_first_order(p);
  CHECK_THAT(text, Catch::Contains("effective focal length: 99.996"));
  CHECK_THAT(text, Catch::Contains("f-number:               f/2.728"));
}

TEST_CASE("first-order data of an anamorphic lens differs per meridian", "[paraxial]") {
  LensFile f = parse_lens_string(R"(lens "x" {
    stop    { radius 50 cylinder x thickness 2 medium index 1.5 semi_aperture 10 }
    surface { flat thickness 90 medium air semi_aperture 10 }
  })");
  const FirstOrderData d = first_order_data(f.lens);
  CHECK(d.anamorphic);
  CHECK(d.y.efl == Approx(100).epsilon(1e-12));
  CHECK(d.x.afocal);
  CHECK_THAT(format_first_order(d), Catch::Contains("meridian y:"));
}
