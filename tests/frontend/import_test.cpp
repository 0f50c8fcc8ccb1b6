// Importers (.fx, pbrt .dat, Zemax .zmx) and the bundled lens library round trips.
#include "frontend/load.h"
#include "frontend/paraxial.h"
#include "frontend/print.h"
#include "test_util.h"

#include <catch2/catch.hpp>
#include <filesystem>

using namespace polyc;
using namespace polyc::frontend;
using polyc::test::read_file;

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> files_in(const std::string& dir, const std::string& ext) {
  std::vector<fs::path> out;
  for (auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string fx(const std::string& stem) { return std::string(POLYC_TEST_DATA) + "/fx/" + stem + ".fx"; }

} // namespace

TEST_CASE(".fx: the Brendel tessar", "[import][fx]") {
  LensFile f = load_lens(fx("brendel-tessar"));
  const LensSystem& l = f.lens;
  REQUIRE(l.surfaces.size() == 8);
  CHECK(f.warnings.empty());
  CHECK(l.name == "brendel-tessar");
  CHECK(l.source == "Brendel Tessar; USP 2854889; F/2.8; EFL=100mm");
  CHECK(l.stop_index == 3);                 // the 4th line is the iris ...
  CHECK(l.surfaces[3].semi_aperture == 15); // ... with semi-aperture 15
  CHECK(l.surfaces[3].shape == SurfaceShape::Flat);
  CHECK(l.surfaces[3].medium.is_air());
  CHECK(l.surfaces[0].medium.name == "LAK9");
  CHECK(l.surfaces[0].medium.nd() == Approx(1.691).epsilon(1e-14));
  CHECK(l.surfaces[0].medium.dispersion.vd == 54.8);
  CHECK(l.surfaces[7].thickness == std::vector<double>{79.831});
  // Paraxial: EFL 100 mm (as published), f/2.8 nominal.
  ParaxialData p = paraxial_data(l);
  CHECK(p.efl == Approx(100).margin(0.01));
  CHECK(p.bfl == Approx(79.81).margin(0.01));
  CHECK(p.f_number == Approx(2.73).margin(0.01));
  CHECK(two_bounce_ghost_count(l) == 21); // 7 reflecting surfaces, the iris does not reflect
}

TEST_CASE(".fx: zoom, cylinders, aspheres, scale and BFL", "[import][fx]") {
  SECTION("canon zoom: three positions") {
    LensFile f = load_lens(fx("canon-zoom"));
    CHECK(f.lens.zoom_positions == std::vector<std::string>{"short", "mid", "long"});
    CHECK(f.lens.surfaces.size() == 34);
    CHECK(f.lens.surfaces[5].thickness == std::vector<double>{8.78, 26.15, 32.85});
    CHECK(paraxial_data(f.lens, 0).efl == Approx(72.1).margin(0.5));
    CHECK(paraxial_data(f.lens, 2).efl == Approx(194.0).margin(1.5));
  }
  SECTION("two-valued thicknesses: long = short") {
    LensFile f = load_lens(fx("canon-anamorphic"));
    CHECK(f.lens.surfaces[8].thickness == std::vector<double>{0.86, 59.0, 0.86});
  }
  SECTION("cx_ is curved in x: CylinderY") {
    LensFile f = load_lens(fx("tessar-anamorphic"));
    CHECK(f.lens.surfaces[0].shape == SurfaceShape::CylinderY);
    CHECK(f.lens.surfaces[0].radius == 128.3);
    CHECK(f.lens.surfaces[4].shape == SurfaceShape::Spherical);
    // Cylinders curved in x change only the x focus.
    ParaxialData x = paraxial_data(f.lens, 0, Meridian::X), y = paraxial_data(f.lens, 0, Meridian::Y);
    CHECK(x.efl != Approx(y.efl).margin(1));
  }
  SECTION("aspheres") {
    LensFile f = load_lens(fx("fisheye-aspherical"));
    const Surface& s = f.lens.surfaces[6];
    CHECK(s.shape == SurfaceShape::Asphere);
    CHECK(s.asphere.conic == 0);
    CHECK(s.asphere.a[0] == -1.5313e-5);
    CHECK(s.asphere.a[3] == 8.7528e-12);
    CHECK(f.lens.surfaces[5].shape == SurfaceShape::Spherical);
  }
  SECTION("#!scale") {
    LensFile f = load_lens(fx("double-gauss-angenieux"));
    CHECK(f.lens.surfaces[0].radius == Approx(164.12 * 0.5));
    CHECK(f.lens.surfaces[0].semi_aperture == Approx(27));
    CHECK(paraxial_data(f.lens).efl == Approx(50).margin(0.5));
  }
  SECTION("BFL of the 42-surface anamorphic: it does not focus (a documented quirk)") {
    LensFile f = load_lens(fx("canon-anamorphic-42"));
    REQUIRE(f.lens.surfaces.size() == 42);
    CHECK(f.lens.surfaces[41].thickness.size() == 3);
    CHECK(f.lens.surfaces[41].thickness[0] == Approx(-196.41).margin(0.01)); // y focus
    CHECK(paraxial_data(f.lens, 0, Meridian::X).bfl == Approx(-92.26).margin(0.01));
    CHECK(two_bounce_ghost_count(f.lens) == 820); // 41 reflecting surfaces (the paper counts 42: 861)
  }
}

TEST_CASE(".fx: malformed tables give file:line:col errors", "[import][fx][errors]") {
  auto err = [](const std::string& text) { return polyc::test::errors_of(text, "bad.fx"); };
  CHECK_THAT(err("42.97 9.8 LAK9 1.691 54.8 r19\n100000 4 iris 15\n"),
             Catch::Contains("bad.fx:1:27: error: expected the housing radius (clear semi-aperture, mm), found 'r19'"));
  CHECK_THAT(err("42.97 abc air 19.2\n"), Catch::Contains("bad.fx:1:7: error: expected the thickness (mm)"));
  CHECK_THAT(err("x 1 air 19.2\n"), Catch::Contains("bad.fx:1:1: error: expected the radius of curvature"));
  CHECK_THAT(err("42.97 9.8 LAK9\n"), Catch::Contains("must be followed by its nd and Vd"));
  CHECK_THAT(err("# only comments\n"), Catch::Contains("no surface lines"));
  CHECK_THAT(err("10 2 abbe 1.5 50 5\n-10 20 air 5\n"), Catch::Contains("the lens has no aperture stop"));
  CHECK_THAT(err("10 1/2/3/4 air 5\n"), Catch::Contains("short/mid[/long]"));
  CHECK_THAT(err("10 2 abbe 1.5 50 5 #!aspheric=1,2\n"),
             Catch::Contains("bad.fx:1:31: error: `#!aspheric=` needs five"));
}

TEST_CASE("pbrt .dat and Zemax .zmx: the tessar three ways", "[import][dat][zmx]") {
  const std::string dir = POLYC_TEST_DATA;
  LensFile ref = load_lens(fx("brendel-tessar"));
  LensFile dat = load_lens(dir + "/tessar.dat");
  LensFile zmx = load_lens(dir + "/tessar.zmx");
  LensFile z16 = load_lens(dir + "/tessar-utf16.zmx");
  for (const LensFile* f : {&dat, &zmx, &z16}) {
    REQUIRE(f->lens.surfaces.size() == 8);
    CHECK(f->lens.stop_index == 3);
    for (size_t i = 0; i < 8; ++i) {
      INFO("surface " << i + 1);
      const Surface& a = ref.lens.surfaces[i];
      const Surface& b = f->lens.surfaces[i];
      CHECK(b.shape == a.shape);
      CHECK(b.radius == Approx(a.radius).epsilon(1e-12));
      CHECK(b.thickness == a.thickness);
      CHECK(b.semi_aperture == a.semi_aperture);
      // The .zmx names its glasses: catalog glasses close to the patent's nd (below).
      CHECK(b.medium.nd() == Approx(a.medium.nd()).margin(f == &dat ? 1e-12 : 2e-4));
    }
  }
  CHECK(paraxial_data(dat.lens).efl == Approx(paraxial_data(ref.lens).efl).epsilon(1e-9));
  CHECK(paraxial_data(zmx.lens).efl == Approx(paraxial_data(ref.lens).efl).epsilon(2e-3));
  CHECK(dat.lens.surfaces[0].medium.dispersion.model == Dispersion::Model::Constant);
  // LAK9 is not in the file's GCAT SCHOTT but in HIKARI's catalog: used, with a warning.
  CHECK(zmx.lens.surfaces[0].medium.name == "LAK9");
  CHECK(zmx.lens.surfaces[0].medium.maker == "HIKARI");
  // LLF7 is in no catalog: matched by its glass code 549454 to OHARA PBL7 (549456).
  CHECK(zmx.lens.surfaces[1].medium.name == "PBL7");
  CHECK(zmx.lens.surfaces[1].medium.maker == "OHARA");
  CHECK(zmx.lens.surfaces[4].medium.name == ""); // ___BLANK: a model glass, its nd/Vd
  CHECK(zmx.lens.surfaces[4].medium.dispersion.model == Dispersion::Model::Abbe);
  REQUIRE(zmx.warnings.size() == 3);
  CHECK_THAT(zmx.warnings[0], Catch::Contains("tessar.zmx:24:8: warning: SURF 1: glass 'LAK9' is in none of the "
                                              "file's catalogs (GCAT SCHOTT); using HIKARI LAK9 691548"));
  CHECK_THAT(zmx.warnings[1], Catch::Contains("tessar.zmx:34:8: warning: SURF 2: glass 'LLF7' is in no bundled "
                                              "catalog; using OHARA PBL7 549456 (nd 1.54869, Vd 45.56), the catalog "
                                              "glass nearest by glass code to the GLAS line's 549454 (nd 1.5486, "
                                              "Vd 45.4)"));
  CHECK(zmx.lens.source == "Brendel tessar (polyc test fixture)");
  CHECK(z16.lens.surfaces == zmx.lens.surfaces);
  // UTF-16 with CRLF: the name keeps its non-ASCII character, decoded to UTF-8.
  CHECK(z16.lens.source == "Brendel tessar \u00d8 36 mm (polyc test fixture)");
}

TEST_CASE("Zemax: even asphere in centimetres, catalog glass", "[import][zmx]") {
  LensFile f = load_lens(std::string(POLYC_TEST_DATA) + "/asphere-cm.zmx");
  REQUIRE(f.lens.surfaces.size() == 3);
  const Surface& s = f.lens.surfaces[1];
  CHECK(s.shape == SurfaceShape::Asphere);
  CHECK(s.radius == Approx(50));
  CHECK(s.asphere.conic == -1);
  CHECK(s.asphere.a[0] == Approx(1e-6).epsilon(1e-12));   // 1e-3 cm^-3
  CHECK(s.asphere.a[1] == Approx(-2e-10).epsilon(1e-12)); // -2e-5 cm^-5
  CHECK(s.thickness == std::vector<double>{8});
  CHECK(s.semi_aperture == 10);
  CHECK(s.medium.name == "N-BK7");
  CHECK(s.medium.catalog);
  CHECK(f.lens.stop_index == 0);
}

TEST_CASE("Zemax and pbrt: malformed files give file:line:col errors", "[import][zmx][dat][errors]") {
  using polyc::test::errors_of;
  CHECK_THAT(errors_of("SURF 0\n DISZ INFINITY\nSURF 1\n CURV abc\n DISZ 1\n DIAM 1\nSURF 2\n", "bad.zmx"),
             Catch::Contains("bad.zmx:4:7: error: expected the curvature (1/length), found 'abc'"));
  CHECK_THAT(errors_of("SURF 0\nSURF 1\n TYPE TOROIDAL\n DISZ 1\n DIAM 1\n STOP\nSURF 2\n", "bad.zmx"),
             Catch::Contains("bad.zmx:3:7: error: SURF 1: surface type 'TOROIDAL' is not supported"));
  CHECK_THAT(errors_of("SURF 0\nSURF 1\n STOP\n DISZ 1\n GLAS NOSUCHGLASS 0 0\n DIAM 1\nSURF 2\n", "bad.zmx"),
             Catch::Contains("unknown glass 'NOSUCHGLASS'"));
  CHECK_THAT(errors_of("SURF 0\nSURF 2\n", "bad.zmx"), Catch::Contains("expected SURF 1, found SURF 2"));
  CHECK_THAT(errors_of("10 2 1.5\n", "bad.dat"), Catch::Contains("bad.dat:1:9: error: missing column 4"));
  CHECK_THAT(errors_of("10 2 1.5 x\n", "bad.dat"),
             Catch::Contains("bad.dat:1:10: error: expected the aperture diameter"));
  CHECK_THAT(errors_of("10 2 1.5 4\n-10 20 1 -4\n0 1 0 2\n", "bad.dat"),
             Catch::Contains("bad.dat:2:10: error: surface 2: the semi-aperture must be positive"));
}

TEST_CASE("every .fx prescription: import → print → parse is the identity", "[import][roundtrip]") {
  const auto files = files_in(std::string(POLYC_TEST_DATA) + "/fx", ".fx");
  REQUIRE(files.size() == 25);
  for (const auto& path : files) {
    INFO(path.filename().string());
    LensFile a = load_lens(path.string());
    const std::string text = print_lens(a);
    LensFile b = parse_lens_string(text, path.stem().string() + ".lens");
    CHECK(a.lens == b.lens);
    CHECK(a.scene == b.scene);
    CHECK(print_lens(b) == text); // printing is stable
  }
}

TEST_CASE("every bundled lens parses, round-trips, and matches its .fx source", "[library][roundtrip]") {
  const auto files = files_in(POLYC_LENS_DIR, ".lens");
  REQUIRE(files.size() == 28);
  for (const auto& path : files) {
    INFO(path.filename().string());
    LensFile a = load_lens(path.string());
    LensFile b = parse_lens_string(print_lens(a), "printed.lens");
    CHECK(a.lens == b.lens);
    CHECK(a.scene == b.scene);
    CHECK(a.lens.stop_index >= 0);
    const std::string source = fx(path.stem().string());
    if (fs::exists(source)) {
      // The library is the importer's output; only the curated name and source differ.
      LensFile imported = load_lens(source);
      imported.lens.name = a.lens.name;
      imported.lens.source = a.lens.source;
      CHECK(imported.lens == a.lens);
    }
  }
}

TEST_CASE("the default lens and the Edmund achromats", "[library]") {
  LensFile tessar = load_lens(std::string(POLYC_LENS_DIR) + "/brendel-tessar.lens");
  CHECK(tessar.lens.name == "Brendel Tessar 100 mm f/2.8");
  CHECK(paraxial_data(tessar.lens).efl == Approx(100).margin(0.01));
  LensFile nt32 = load_lens(std::string(POLYC_LENS_DIR) + "/edmund-nt32-921.lens");
  ParaxialData p = paraxial_data(nt32.lens);
  CHECK(p.efl == Approx(120).margin(0.05)); // catalogue EFL 120 mm, from the Schott Sellmeier data
  CHECK(p.bfl == Approx(nt32.lens.surfaces.back().thickness[0]).margin(1e-3)); // sensor at the focus
  CHECK(nt32.lens.surfaces[0].semi_aperture * 2 == 39);
  LensFile nt49 = load_lens(std::string(POLYC_LENS_DIR) + "/edmund-nt49-291.lens");
  ParaxialData q = paraxial_data(nt49.lens);
  CHECK(q.bfl == Approx(nt49.lens.surfaces.back().thickness[0]).margin(1e-3));
}

TEST_CASE("every format refuses a file larger than a lens can be", "[import][errors]") {
  const std::string big(polyc::frontend::kMaxFileBytes + 1, '#');
  for (const char* format : {"lens", "fx", "dat"})
    CHECK_THROWS_WITH(polyc::frontend::parse_lens_string(big, "big", format),
                      Catch::Contains("big: error: file too large for a lens (more than 4194304 bytes)"));
  const std::string utf16_big(2 * polyc::frontend::kMaxFileBytes + 2, ' ');
  CHECK_THROWS_WITH(polyc::frontend::parse_lens_string(utf16_big, "big.zmx", "zmx"),
                    Catch::Contains("more than 8388608 bytes"));
}
