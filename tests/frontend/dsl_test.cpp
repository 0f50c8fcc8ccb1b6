// The .lens DSL: what it accepts, what it means, and how it reports mistakes.
#include "frontend/coatings.h"
#include "frontend/load.h"
#include "frontend/print.h"
#include "test_util.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace polyc;
using namespace polyc::frontend;
using polyc::test::errors_of;

namespace {

const char* kDoublet = R"(# a cemented doublet with a stop in front
lens "doublet" {
  source "test"
  sensor 24 x 16
  stop    { flat thickness 5 semi_aperture 10 iris 6 blades rotation 15 deg }
  surface { radius 65.22 thickness 9.6 medium N-SSK8 semi_aperture 19.5 coating quarter_wave index 1.38 at 550 nm }
  surface { radius -62.03 thickness 4.2 medium N-SF10 semi_aperture 19.5 }
  surface { radius -1240.67 thickness 111 medium air semi_aperture 19.5 }
}
)";

} // namespace

TEST_CASE("a lens parses into surfaces with z positions and media", "[dsl]") {
  LensFile f = parse_lens_string(kDoublet, "doublet.lens");
  const LensSystem& l = f.lens;
  REQUIRE(l.surfaces.size() == 4);
  CHECK(l.name == "doublet");
  CHECK(l.source == "test");
  CHECK(l.sensor.width == 24);
  CHECK(l.sensor.height == 16);
  CHECK(l.stop_index == 0);
  CHECK(l.surfaces[0].shape == SurfaceShape::Flat);
  CHECK(l.surfaces[0].iris.blades == 6);
  CHECK(l.surfaces[0].iris.rotation_deg == 15);
  CHECK(l.surfaces[0].medium.is_air()); // a stop keeps the medium in front of it
  CHECK(l.surfaces[1].radius == 65.22);
  CHECK(l.surfaces[1].medium.name == "N-SSK8");
  CHECK(l.surfaces[1].medium.catalog);
  CHECK(l.surfaces[1].coating.present);
  CHECK(l.surfaces[1].coating.index == 1.38);
  CHECK(l.vertex_z(0) == 0);
  CHECK(l.vertex_z(2) == Approx(14.6).epsilon(1e-15));
  CHECK(l.sensor_z() == Approx(129.8).epsilon(1e-15));
  CHECK(l.surfaces[1].loc.line == 6);
  CHECK(l.surfaces[1].loc.column == 3);
  CHECK(f.scene == Scene{}); // a bare lens gets the default scene
}

TEST_CASE("units, shapes, media and zoom positions", "[dsl]") {
  LensFile f = parse_lens_string(R"(
lens "all kinds" {
  units cm
  zoom [wide, tele]
  surface { radius 5 thickness [wide 1, tele 2] medium LAK9 1.691/54.8 semi_aperture 1 }
  surface { radius -5 cylinder x thickness 0.5 medium "my glass" index 1.5 semi_aperture 1 }
  stop    { flat thickness [3, 4] semi_aperture 0.8 }
  surface { radius 20 mm conic -1 a4 1e-3 thickness 1 medium sellmeier B 1.03961212 0.231792344 1.01046945 C 0.00600069867 0.0200179144 103.560653 semi_aperture 1 }
  surface { flat thickness 5 medium air semi_aperture 10 mm }
}
scene {
  degree 5
  band 400 nm to 0.7 um
  vary [wavelength, zoom]
  zoom tele
  paths [ghosts]
  outputs [sensor, jacobian]
  tolerance 1e-6
  inputs vertex
})",
                                 "kinds.lens");
  const LensSystem& l = f.lens;
  REQUIRE(l.surfaces.size() == 5);
  CHECK(l.zoom_positions == std::vector<std::string>{"wide", "tele"});
  CHECK(l.surfaces[0].radius == 50); // cm → mm
  CHECK(l.surfaces[0].thickness == std::vector<double>{10, 20});
  CHECK(l.surfaces[0].medium.name == "LAK9");
  CHECK(l.surfaces[0].medium.dispersion.model == Dispersion::Model::Abbe);
  CHECK(l.surfaces[1].shape == SurfaceShape::CylinderX);
  CHECK(l.surfaces[1].medium.nd() == 1.5);
  CHECK(l.surfaces[2].thickness == std::vector<double>{30, 40});
  CHECK(l.surfaces[3].shape == SurfaceShape::Asphere);
  CHECK(l.surfaces[3].radius == 20); // explicit unit wins
  CHECK(l.surfaces[3].asphere.conic == -1);
  CHECK(l.surfaces[3].asphere.a[0] == Approx(1e-6).epsilon(1e-12)); // cm^-3 → mm^-3
  CHECK(l.surfaces[3].medium.nd() == Approx(1.5168).margin(2e-5));
  CHECK(l.surfaces[4].semi_aperture == 10);
  CHECK(l.vertex_z(3, 1) == Approx(65)); // 20 + 5 + 40
  const Scene& s = f.scene;
  CHECK(s.degree == 5);
  CHECK(s.lambda_min_nm == 400);
  CHECK(s.lambda_max_nm == Approx(700));
  CHECK(s.vary_wavelength);
  CHECK(s.vary_zoom);
  CHECK(s.zoom == 1);
  CHECK_FALSE(s.image_path);
  CHECK(s.ghosts);
  CHECK(s.out_jacobian);
  CHECK_FALSE(s.out_stop_passes);
  CHECK(s.tolerance == 1e-6);
  CHECK(s.parameterization == "vertex");
}

TEST_CASE("errors carry file:line:col, the source line and a caret", "[dsl][errors]") {
  const std::string e = errors_of(R"(lens "x" {
  surface { radius 10 thickness 2 medium N-BK7 semi_aperture 5 }
  stop { flat thickness 1 semi_aperture 4 }
  surface { radius -10 thicknes 20 medium air semi_aperture 5 }
})");
  CHECK_THAT(e, Catch::Contains("t.lens:4:24: error: unknown surface property 'thicknes' (did you mean 'thickness'?)"));
  CHECK_THAT(e, Catch::Contains("\n    surface { radius -10 thicknes 20 medium air semi_aperture 5 }\n"));
  CHECK_THAT(e, Catch::Contains("\n                         ^~~~~~~~\n"));
}

TEST_CASE("several errors are reported in one run", "[dsl][errors]") {
  const std::string e = errors_of(R"(lens "x" {
  surface { radius 10 thickness 2 medium N-BK77 semi_aperture 5 }
  stop { flat thickness 1 semi_aperture 4 colour red }
  surface { radius -10 thickness abc medium air semi_aperture 5 }
  mirror { }
})");
  CHECK_THAT(e, Catch::Contains("t.lens:2:42: error: unknown glass 'N-BK77' (did you mean N-BK7"));
  CHECK_THAT(e, Catch::Contains("t.lens:3:43: error: unknown surface property 'colour'"));
  CHECK_THAT(e, Catch::Contains("t.lens:4:34: error: expected a number for the thickness, found 'abc'"));
  CHECK_THAT(e, Catch::Contains("t.lens:5:3: error: unknown lens statement 'mirror'"));
  CHECK_THAT(e, Catch::Contains("4 errors generated."));
}

TEST_CASE("unknown glass: the closest catalog names and how to give numbers", "[dsl][errors]") {
  const std::string e = errors_of(R"(lens "x" {
  stop { radius 10 thickness 2 medium LAK99 semi_aperture 5 }
  surface { radius -10 thickness 20 medium air semi_aperture 5 }
})");
  // LAK9 itself is in HIKARI's catalog now; LAK99 is in none.
  CHECK_THAT(e, Catch::Contains("unknown glass 'LAK99' (did you mean LAK09, LAK9, N-LAK9?)"));
  CHECK_THAT(e, Catch::Contains("LAK99 1.691/54.8 (nd/Vd)"));
}

TEST_CASE("geometry errors: semi-aperture, overlap, stop missing or doubled", "[dsl][errors]") {
  auto lens = [](const std::string& body) { return "lens \"x\" {\n" + body + "}\n"; };
  SECTION("negative semi-aperture") {
    const std::string e = errors_of(lens("  stop { radius 10 thickness 2 medium N-BK7 semi_aperture -5 }\n"
                                         "  surface { radius -10 thickness 20 medium air semi_aperture 5 }\n"));
    CHECK_THAT(e, Catch::Contains("t.lens:2:59: error: surface 1: the semi-aperture must be positive"));
  }
  SECTION("semi-aperture beyond the sphere") {
    const std::string e = errors_of(lens("  stop { radius 10 thickness 12 medium N-BK7 semi_aperture 11 }\n"
                                         "  surface { radius -30 thickness 20 medium air semi_aperture 5 }\n"));
    CHECK_THAT(e, Catch::Contains("semi-aperture 11 mm is larger than the surface can be (|radius| 10 mm)"));
  }
  SECTION("surfaces that cross at the rim") {
    // A biconvex lens 2 mm thick at the centre: at height 9 the sags 4.64 + 4.64 exceed it.
    const std::string e = errors_of(lens("  stop { radius 10 thickness 2 medium N-BK7 semi_aperture 9 }\n"
                                         "  surface { radius -10 thickness 20 medium air semi_aperture 9 }\n"));
    CHECK_THAT(e, Catch::Contains("t.lens:2:30: error: surfaces 1 and 2 overlap: the edge thickness at height"));
    CHECK_THAT(e, Catch::Contains("increase the thickness or reduce the semi-apertures"));
  }
  SECTION("no stop") {
    const std::string e = errors_of(lens("  surface { radius 10 thickness 2 medium N-BK7 semi_aperture 5 }\n"
                                         "  surface { radius -10 thickness 20 medium air semi_aperture 5 }\n"));
    CHECK_THAT(e, Catch::Contains("t.lens:1:1: error: the lens has no aperture stop"));
  }
  SECTION("two stops") {
    const std::string e = errors_of(lens("  stop { radius 10 thickness 2 medium N-BK7 semi_aperture 5 }\n"
                                         "  stop { radius -10 thickness 20 medium air semi_aperture 5 }\n"));
    CHECK_THAT(e, Catch::Contains("t.lens:3:3: error: a second aperture stop (surface 2)"));
    CHECK_THAT(e, Catch::Contains("t.lens:2:3: note: the first stop is surface 1"));
  }
  SECTION("missing fields") {
    const std::string e = errors_of(lens("  stop { flat semi_aperture 5 thickness 1 }\n  surface { radius 10 }\n"));
    CHECK_THAT(e, Catch::Contains("surface 2 needs `thickness T`"));
    CHECK_THAT(e, Catch::Contains("surface 2 needs `medium M`"));
    CHECK_THAT(e, Catch::Contains("surface 2 needs `semi_aperture R`"));
  }
  SECTION("zoom mismatch") {
    const std::string e = errors_of("lens \"x\" {\n zoom [a, b]\n stop { flat thickness [1, 2, 3] semi_aperture 5 }\n"
                                    " surface { radius 10 thickness [a 1, c 2] medium air semi_aperture 5 }\n}\n");
    CHECK_THAT(e, Catch::Contains("3 thicknesses for 2 zoom positions"));
    CHECK_THAT(e, Catch::Contains("unknown zoom position 'c'; the lens declares: a b"));
  }
  SECTION("bad scene") {
    const std::string e = errors_of(lens("  stop { flat thickness 1 semi_aperture 5 }\n") +
                                    "scene { degree 40 zoom 3 band 700 nm to 400 nm vary [zoom] }\n");
    CHECK_THAT(e, Catch::Contains("degree 40 is out of range"));
    CHECK_THAT(e, Catch::Contains("the wavelength band 700–400 nm must be increasing"));
    CHECK_THAT(e, Catch::Contains("zoom position 3 does not exist"));
    CHECK_THAT(e, Catch::Contains("`vary [zoom]` needs a zoom lens"));
  }
}

TEST_CASE("lexical errors and odd input do not crash", "[dsl][errors]") {
  CHECK_THAT(errors_of(""), Catch::Contains("no lens in this file"));
  CHECK_THAT(errors_of("lens \"x\" {"),
             Catch::Contains("expected '}' to close the lens block, found the end of the file"));
  CHECK_THAT(errors_of("lens \"x"), Catch::Contains("unterminated string"));
  CHECK_THAT(errors_of("lens \"x\" { surface { radius 1e999 } }"), Catch::Contains("malformed number '1e999'"));
  CHECK_THAT(errors_of("lens \"x\" { sensor 36 x 24; }"), Catch::Contains("statements need no ';'"));
  CHECK_THAT(errors_of("lens \"x\" { } lens \"y\" { }"), Catch::Contains("a file holds one lens"));
  CHECK_THAT(errors_of("\xff\xfe garbage"), Catch::Contains("unexpected character"));
  std::string deep(100000, '{');
  CHECK_FALSE(errors_of(deep).empty());
  std::string tokens;
  for (int i = 0; i < 250000; ++i) tokens += "{ ";
  CHECK_THAT(errors_of(tokens), Catch::Contains("too many tokens (more than 200000)"));
  std::string many = "lens \"x\" {\n";
  for (int i = 0; i < 600; ++i) many += " surface { flat thickness 1 medium air semi_aperture 1 }\n";
  CHECK_THAT(errors_of(many + "}"), Catch::Contains("too many surfaces (at most 512)"));
}

TEST_CASE("warnings do not stop the load", "[dsl]") {
  LensFile f = parse_lens_string(R"(lens "virtual" {
  stop { radius 10 thickness 4 medium N-BK7 semi_aperture 5 }
  surface { radius -10 thickness -3 medium air semi_aperture 5 }
})",
                                 "v.lens");
  REQUIRE(f.warnings.size() == 1);
  CHECK_THAT(f.warnings[0], Catch::Contains("v.lens:3:34: warning: the sensor lies 3 mm in front of the last surface"));
  // A sensor on the last vertex lies on it, not "-0 mm in front" of it.
  LensFile on = parse_lens_string(R"(lens "on" {
  stop { radius 10 thickness 4 medium N-BK7 semi_aperture 5 }
  surface { radius -10 thickness 0 medium air semi_aperture 5 }
})",
                                  "on.lens");
  REQUIRE(on.warnings.size() == 1);
  CHECK_THAT(on.warnings[0], Catch::Contains("the sensor lies on the last surface") && !Catch::Contains("-0"));
}

TEST_CASE("print then parse is the identity", "[dsl][print]") {
  LensFile a = parse_lens_string(kDoublet, "doublet.lens");
  a.scene.degree = 7;
  a.scene.vary_wavelength = true;
  a.scene.ghosts = false;
  a.scene.out_sensor_direction = true;
  const std::string text = print_lens(a);
  LensFile b = parse_lens_string(text, "printed.lens");
  CHECK(a.lens == b.lens);
  CHECK(a.scene == b.scene);
  // The normalized dump parses too and means the same.
  LensFile c = parse_lens_string(print_lens_normalized(a), "normalized.lens");
  CHECK(a.lens == c.lens);
  CHECK(a.scene == c.scene);
}

TEST_CASE("format_number round-trips doubles", "[print]") {
  for (double v : {0.0, 1.0, -115.33, 0.1 + 0.2, 1e-300, 6.02214076e23, 79.831, 1.0 / 3.0, -0.0}) {
    const std::string s = format_number(v);
    CHECK(std::stod(s) == v);
  }
  CHECK(format_number(42.97) == "42.97");
  CHECK(format_number(-0.0) == "0");
}

TEST_CASE("multi-layer coatings: `coating layers` and `coating multi` parse, print and round-trip", "[dsl][coating]") {
  const std::string text = R"(lens "coated" {
  sensor 24 x 16
  stop    { flat thickness 5 semi_aperture 10 }
  surface { radius 65.22 thickness 9.6 medium N-SSK8 semi_aperture 19.5 coating layers 1.38 99.6 nm, 2.05 0.1341 um, 1.63 84.4nm }
  surface { radius -62.03 thickness 4.2 medium N-SF10 semi_aperture 19.5 }
  surface { radius -1240.67 thickness 111 medium air semi_aperture 19.5 coating multi at 600 nm }
}
)";
  LensFile a = parse_lens_string(text, "coated.lens");
  const Coating& c = a.lens.surfaces[1].coating;
  CHECK(c.present);
  REQUIRE(c.layers.size() == 3);
  CHECK(c.layers[0] == CoatingFilm{1.38, 99.6});
  CHECK(c.layers[1].thickness_nm == Approx(134.1));
  CHECK(c.layers[2] == CoatingFilm{1.63, 84.4});
  // `multi` at 600 nm, fitted to N-SF10 (the glass before the air): n3 = 1.38 √nd.
  const Coating& m = a.lens.surfaces[3].coating;
  REQUIRE(m.layers.size() == 3);
  const double nd = a.lens.surfaces[2].medium.nd();
  CHECK(m.layers[2].index == Approx(std::min(2.05, 1.38 * std::sqrt(nd))));
  CHECK(m.layers[0].thickness_nm == Approx(600 / (4 * 1.38)));
  CHECK(m.layers[1].thickness_nm == Approx(600 / (2 * 2.05)));
  CHECK(m == multi_layer_coating(600, nd));
  const LensFile b = parse_lens_string(print_lens(a), "printed.lens");
  CHECK(a.lens == b.lens);
  // The scene option coats the uncoated air-glass surface (surface 1 is glass-glass: cemented).
  LensSystem lens = a.lens;
  CHECK(coat_air_glass_surfaces(lens, quarter_wave_coating(550)) == 0);
  lens.surfaces[3].coating = Coating{};
  CHECK(coat_air_glass_surfaces(lens, quarter_wave_coating(550)) == 1);
  CHECK(lens.surfaces[3].coating == quarter_wave_coating(550));
  CHECK(lens.surfaces[1].coating == a.lens.surfaces[1].coating); // its own coating stays
}

TEST_CASE("coating errors and coating specs", "[dsl][coating]") {
  auto surface = [](const std::string& coating) {
    return errors_of("lens \"x\" {\n  stop { flat thickness 5 semi_aperture 10 }\n  surface { radius 50 thickness 5 "
                     "medium N-BK7 semi_aperture 10 coating " +
                     coating + " }\n  surface { flat thickness 40 medium air semi_aperture 10 }\n}\n");
  };
  CHECK_THAT(surface("layers 0.5 100 nm"), Catch::Contains("t.lens:3:") && Catch::Contains("index must be in [1, 10)"));
  CHECK_THAT(surface("layers 1.38 -5 nm"), Catch::Contains("thickness must be 0 to 100000 nm"));
  CHECK_THAT(surface("layers 1.38 99 nm,"), Catch::Contains("refractive index"));
  CHECK_THAT(surface("triple"), Catch::Contains("coating layers 1.38 99.6 nm"));
  std::string error;
  CHECK(parse_coating_spec("quarter_wave@0.6um", &error) == quarter_wave_coating(600));
  CHECK(parse_coating_spec("multi", &error) == multi_layer_coating(550));
  CHECK_FALSE(parse_coating_spec("none", &error)->present);
  CHECK_FALSE(parse_coating_spec("quarter_wave@fast", &error));
  CHECK_THAT(error, Catch::Contains("100 to 20000 nm"));
  CHECK_FALSE(parse_coating_spec("vaseline", &error));
  CHECK_THAT(error, Catch::Contains("expected none, quarter_wave or multi"));
}
