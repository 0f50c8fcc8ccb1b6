// The import corpus: every lens in lenses/ and the fixtures of tests/frontend/data/corpus (Zemax
// files with OHARA/HOYA/CDGM glasses, a dummy surface, ENPD/FNUM/OBNA apertures, crossing
// surfaces, an even asphere, UTF-16 and CRLF; pbrt tables) import, and their EFL and BFD agree
// with a reference computed here by a y–nu trace of its own (not frontend/paraxial.h): for the
// fixtures from the prescription written below (radius, thickness, nd from the maker's data
// sheet), for lenses/ from the imported surfaces.
#include "frontend/focus.h"
#include "frontend/load.h"
#include "frontend/paraxial.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

using namespace polyc;
using namespace polyc::frontend;

namespace {

// One refracting surface of a prescription: radius (0 = flat), thickness after it, index after it.
struct Row {
  double radius, thickness, n_after;
};

struct Reference {
  double efl, bfd;
  double stop_height_per_unit_ray = 0; // height at the stop plane of the parallel ray at height 1
};

// The paraxial y–nu trace of the test: refraction n'u' = nu − y (n' − n)/R, transfer y += t·u'.
// `stop` = index of the stop row (its plane's height is recorded), −1: none. Object at infinity.
Reference reference_trace(const std::vector<Row>& rows, int stop = -1) {
  double y = 1, nu = 0, n = 1;
  Reference r;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) y += rows[i - 1].thickness * nu / n;
    if (int(i) == stop) r.stop_height_per_unit_ray = y;
    const double c = rows[i].radius == 0 ? 0 : 1 / rows[i].radius;
    nu -= y * (rows[i].n_after - n) * c;
    n = rows[i].n_after;
  }
  const double u = nu / n;
  r.efl = -1 / u;
  r.bfd = -y / u;
  return r;
}

// The image distance behind the last vertex of an axial object `d` mm in front of the first.
double reference_image_distance(const std::vector<Row>& rows, double d) {
  double y = d, nu = 1, n = 1; // slope 1 from the object point: height d at the first vertex
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) y += rows[i - 1].thickness * nu / n;
    const double c = rows[i].radius == 0 ? 0 : 1 / rows[i].radius;
    nu -= y * (rows[i].n_after - n) * c;
    n = rows[i].n_after;
  }
  return -y * n / nu;
}

// The prescription of an imported lens, at the d line in its y meridian (for lenses/).
std::vector<Row> rows_of(const LensSystem& lens, int zoom) {
  std::vector<Row> rows;
  for (const Surface& s : lens.surfaces) {
    const bool curved_in_y = s.shape != SurfaceShape::Flat && s.shape != SurfaceShape::CylinderY;
    rows.push_back({curved_in_y ? s.radius : 0.0, s.thickness_at(zoom), s.medium.index(kLambdaD_nm)});
  }
  return rows;
}

std::string corpus(const std::string& name) { return std::string(POLYC_TEST_DATA) + "/corpus/" + name; }

// Data-sheet nd of the catalog glasses the fixtures use (OHARA, HOYA, CDGM; at 587.56 nm).
constexpr double kS_BAH11 = 1.666718, kS_TIH6 = 1.805181, kS_BSL7 = 1.51633, kS_LAH66 = 1.772499;
constexpr double kTAF1 = 1.7725, kH_ZF52 = 1.84666, kH_K9L = 1.5168;
// The catalogs' dispersion formulas at 587.56 nm agree with the rounded data-sheet nd to ~1e-5:
// the EFL and BFD of the fixtures to 1e-4 relative.
constexpr double kSheetTolerance = 1e-4;

const std::vector<Row> kTripletDat = {{21.48, 2.0, 1.6229}, {-124.1, 5.26, 1},     {-19.1, 1.25, 1.62}, {22.0, 2.0, 1},
                                      {0, 2.69, 1},         {328.9, 2.25, 1.6229}, {-16.7, 0, 1}};

} // namespace

TEST_CASE("corpus: every bundled lens imports; EFL and BFD equal an independent y-nu trace", "[import][corpus]") {
  int lenses = 0;
  for (const auto& entry : std::filesystem::directory_iterator(POLYC_LENS_DIR)) {
    if (entry.path().extension() != ".lens") continue;
    INFO(entry.path().filename().string());
    const LensFile f = load_lens(entry.path().string());
    ++lenses;
    for (int z = 0; z < f.lens.zoom_count(); ++z) {
      const Reference ref = reference_trace(rows_of(f.lens, z));
      const ParaxialData d = paraxial_data(f.lens, z);
      if (d.afocal) continue; // none of the bundled lenses is afocal; checked below
      // Both are exact to rounding: the same arithmetic in two codes.
      CHECK(d.efl == Approx(ref.efl).epsilon(1e-9));
      CHECK(d.bfl == Approx(ref.bfd).epsilon(1e-9).margin(1e-9));
      const FirstOrderData fo = first_order_data(f.lens, z);
      // −1/u' is the rear focal length n'/P; the EFL is 1/P (they differ in the eye's vitreous).
      CHECK(fo.y.rear_focal_length == Approx(ref.efl).epsilon(1e-9));
      CHECK(fo.y.efl * f.lens.surfaces.back().medium.index(kLambdaD_nm) == Approx(ref.efl).epsilon(1e-9));
      CHECK(fo.y.bfd == Approx(ref.bfd).epsilon(1e-9).margin(1e-9));
    }
    for (int z = 0; z < f.lens.zoom_count(); ++z) CHECK_FALSE(paraxial_data(f.lens, z).afocal);
  }
  CHECK(lenses >= 25);
}

TEST_CASE("corpus: Zemax OHARA doublet, a dummy surface, a stop sized by ENPD, PWAV/WAVM, CRLF", "[import][corpus]") {
  const LensFile f = load_lens(corpus("ohara-doublet-enpd.zmx"));
  // stop (flat), dummy (flat, air to air), S-BAH11, S-TIH6, air.
  const std::vector<Row> rows = {{0, 5, 1}, {0, 2, 1}, {61.0, 6, kS_BAH11}, {-45.0, 2.5, kS_TIH6}, {-190.0, 90, 1}};
  const Reference ref = reference_trace(rows, 0);
  REQUIRE(f.lens.surfaces.size() == 5);
  CHECK(f.lens.surfaces[2].medium.maker == "OHARA");
  CHECK(f.lens.surfaces[3].medium.name == "S-TIH6");
  const ParaxialData d = paraxial_data(f.lens);
  CHECK(d.efl == Approx(ref.efl).epsilon(kSheetTolerance));
  CHECK(d.bfl == Approx(ref.bfd).epsilon(kSheetTolerance));
  // ENPD 20 in front of a front stop: the stop's radius is the pupil's, 10 mm (it has no DIAM).
  CHECK(f.lens.surfaces[0].semi_aperture == Approx(10.0 * ref.stop_height_per_unit_ray).epsilon(1e-12));
  CHECK(d.entrance_pupil_radius == Approx(10.0).epsilon(1e-12));
  // PWAV 2 of F, d, C: the scene's wavelength is d, its band F to C.
  CHECK(f.scene.lambda_nm == Approx(587.5618).epsilon(1e-12));
  CHECK(f.scene.lambda_min_nm == Approx(486.1327).epsilon(1e-12));
  CHECK(f.scene.lambda_max_nm == Approx(656.2725).epsilon(1e-12));
  CHECK(f.warnings.empty());
}

TEST_CASE("corpus: Zemax HOYA/CDGM triplet at FNUM 4 with an even asphere and WAVL", "[import][corpus]") {
  const LensFile f = load_lens(corpus("triplet-fnum.zmx"));
  const std::vector<Row> rows = {{21.48, 2.0, kTAF1}, {-124.1, 5.26, 1},    {-19.1, 1.25, kH_ZF52}, {22.0, 2.0, 1},
                                 {0, 2.69, 1},        {328.9, 2.25, kTAF1}, {-16.7, 40, 1}};
  const Reference ref = reference_trace(rows, 4);
  REQUIRE(f.lens.surfaces.size() == 7);
  CHECK(f.lens.surfaces[6].shape == SurfaceShape::Asphere);
  CHECK(f.lens.surfaces[6].asphere.conic == -0.5);
  CHECK(f.lens.surfaces[6].asphere.a[0] == 1e-5);
  const ParaxialData d = paraxial_data(f.lens, 0, Meridian::Y, f.scene.lambda_nm);
  const ParaxialData dd = paraxial_data(f.lens);
  CHECK(dd.efl == Approx(ref.efl).epsilon(kSheetTolerance));
  CHECK(dd.bfl == Approx(ref.bfd).epsilon(kSheetTolerance));
  // Zemax's image-space F/# (infinite conjugates, EFL / EPD) at the primary wavelength: 4.
  CHECK(d.f_number == Approx(4.0).epsilon(1e-12));
  // The stop: EPD/2 = EFL/8 times the height the parallel ray has there (from the reference).
  CHECK(f.lens.surfaces[4].semi_aperture == Approx(ref.efl / 8 * ref.stop_height_per_unit_ray).epsilon(2e-4));
  // The stop's DIAM 3 disagrees: the system aperture wins, with a warning.
  REQUIRE(f.warnings.size() == 1);
  CHECK_THAT(f.warnings[0], Catch::Contains("triplet-fnum.zmx:55:8: warning: SURF 5: the stop's DIAM 3 mm is "
                                            "replaced by 4.3912"));
  CHECK(f.scene.lambda_nm == Approx(587.5618).epsilon(1e-12));
  CHECK(f.scene.lambda_max_nm == Approx(656.2725).epsilon(1e-12));
}

TEST_CASE("corpus: Zemax UTF-16BE with BOM and CRLF keeps its characters; CDGM singlet at ENPD 10",
          "[import][corpus]") {
  const LensFile f = load_lens(corpus("utf16be.zmx"));
  CHECK(f.lens.source == "Objektiv \u00d8 25 mm \u2013 T\u00ebst (polyc corpus fixture)");
  const std::vector<Row> rows = {{0, 3, 1}, {51.5, 4, kH_K9L}, {-51.5, 48, 1}};
  const Reference ref = reference_trace(rows, 0);
  const ParaxialData d = paraxial_data(f.lens);
  CHECK(d.efl == Approx(ref.efl).epsilon(kSheetTolerance));
  CHECK(d.bfl == Approx(ref.bfd).epsilon(kSheetTolerance));
  CHECK(f.lens.surfaces[0].semi_aperture == Approx(5.0).epsilon(1e-12));
}

TEST_CASE("corpus: Zemax OBNA with a finite object sizes the stop from the object point", "[import][corpus]") {
  const LensFile f = load_lens(corpus("obna.zmx"));
  const std::vector<Row> rows = {{60.0, 5, kS_LAH66}, {-60.0, 60, 1}};
  const Reference ref = reference_trace(rows);
  const ParaxialData d = paraxial_data(f.lens);
  CHECK(d.efl == Approx(ref.efl).epsilon(kSheetTolerance));
  // The stop is the first surface, 200 mm from the object: the marginal ray at NA 0.05 reaches
  // it at 200 tan(asin 0.05).
  CHECK(f.lens.surfaces[0].semi_aperture == Approx(200 * std::tan(std::asin(0.05))).epsilon(1e-12));
}

TEST_CASE("corpus: crossing surfaces are refused with a hint, or repaired with --repair", "[import][corpus][repair]") {
  for (const char* name : {"crossing.zmx", "crossing.dat"}) {
    INFO(name);
    try {
      load_lens(corpus(name));
      FAIL("a lens whose surfaces cross loaded without --repair");
    } catch (const DiagnosticError& e) {
      CHECK_THAT(std::string(e.what()), Catch::Contains("surfaces 1 and 2 overlap"));
      CHECK_THAT(std::string(e.what()), Catch::Contains("--repair reduces them"));
    }
  }
  LoadOptions repair;
  repair.repair = true;
  const LensFile z = load_lens(corpus("crossing.zmx"), "", repair);
  // Surfaces 1, 2 (R ±20, 3 mm): they meet where the sags sum to 3, h² = 400 − 18.5² = 57.75.
  CHECK(z.lens.surfaces[0].semi_aperture == Approx(std::sqrt(57.75)).margin(0.01));
  CHECK(z.lens.surfaces[0].semi_aperture <= std::sqrt(57.75));
  // Surface 4 (R 8, DIAM 9) first to 7.99, then to where it meets the flat 2 mm behind:
  // 8 − sqrt(64 − h²) = 2, h² = 28.
  CHECK(z.lens.surfaces[3].semi_aperture == Approx(std::sqrt(28.0)).margin(0.01));
  CHECK(z.lens.surfaces[3].semi_aperture <= std::sqrt(28.0));
  REQUIRE(z.warnings.size() == 3);
  CHECK_THAT(z.warnings[0], Catch::Contains("crossing.zmx:48:8: warning: surface 4: semi-aperture 9 mm is larger than "
                                            "the surface can be (|radius| 8 mm); reduced to 7.99 mm (--repair)"));
  CHECK_THAT(z.warnings[1], Catch::Contains("crossing.zmx:23:8: warning: surfaces 1 and 2 cross at their "
                                            "semi-apertures (12 and 12 mm); semi-apertures reduced to 7.59"));
  CHECK_THAT(z.warnings[2], Catch::Contains("crossing.zmx:46:8: warning: surfaces 4 and 5 cross"));
  const std::vector<Row> rows = {{20, 3, kS_BSL7}, {-20, 1, 1}, {0, 5, 1}, {8, 2, kS_BSL7}, {0, 30, 1}};
  const Reference ref = reference_trace(rows);
  CHECK(paraxial_data(z.lens).efl == Approx(ref.efl).epsilon(kSheetTolerance));
  CHECK(paraxial_data(z.lens).bfl == Approx(ref.bfd).epsilon(kSheetTolerance));

  const LensFile d = load_lens(corpus("crossing.dat"), "", repair);
  CHECK(d.lens.surfaces[0].semi_aperture <= std::sqrt(57.75));
  const Reference dref = reference_trace({{20, 3, 1.5168}, {-20, 1, 1}, {0, 35, 1}});
  CHECK(paraxial_data(d.lens).efl == Approx(dref.efl).epsilon(1e-12));
}

TEST_CASE("corpus: pbrt table; --focus places the sensor at the paraxial image", "[import][corpus][focus]") {
  const Reference ref = reference_trace(kTripletDat);
  const LensFile as_given = load_lens(corpus("triplet.dat"));
  CHECK(paraxial_data(as_given.lens).efl == Approx(ref.efl).epsilon(1e-12));
  CHECK(paraxial_data(as_given.lens).bfl == Approx(ref.bfd).epsilon(1e-12));
  // Without --focus the file's own sensor distance (0: the table ends at the last vertex), said so.
  REQUIRE_FALSE(as_given.warnings.empty());
  CHECK_THAT(as_given.warnings[0], Catch::Contains("triplet.dat:9:7: warning: the sensor is placed 0 mm behind the "
                                                   "last surface, the file's last thickness"));
  CHECK(as_given.lens.surfaces.back().thickness_at(0) == 0);
  // In focus for a point 0 mm behind the last vertex: a virtual object behind the first vertex.
  CHECK(in_focus_distance(as_given.lens) < 0);

  LoadOptions infinity;
  infinity.focus_mm = INFINITY;
  const LensFile inf = load_lens(corpus("triplet.dat"), "", infinity);
  CHECK(inf.warnings.empty());
  CHECK(inf.lens.surfaces.back().thickness_at(0) == Approx(ref.bfd).epsilon(1e-12));
  CHECK(std::isinf(in_focus_distance(inf.lens)));

  LoadOptions metre;
  metre.focus_mm = 1000;
  const LensFile near = load_lens(corpus("triplet.dat"), "", metre);
  CHECK(near.lens.surfaces.back().thickness_at(0) ==
        Approx(reference_image_distance(kTripletDat, 1000)).epsilon(1e-12));
  CHECK(in_focus_distance(near.lens) == Approx(1000).epsilon(1e-9));

  // An object inside the front focal distance has a virtual image: no sensor focuses it.
  LoadOptions inside;
  inside.focus_mm = 10;
  CHECK_THROWS_WITH(load_lens(corpus("triplet.dat"), "", inside),
                    Catch::Contains("--focus 10 mm: the image is virtual"));
}

TEST_CASE("corpus: the DSL focus item, every zoom position on its own", "[dsl][corpus][focus]") {
  const LensFile f = parse_lens_string(R"(lens "zoomed" {
  zoom [near, far]
  focus 2 m
  surface { radius 50 thickness 5 medium N-BK7 semi_aperture 10 }
  surface { radius -50 thickness [near 10, far 20] medium air semi_aperture 10 }
  stop { flat thickness 1 semi_aperture 5 }
  surface { radius -80 thickness 3 medium N-BK7 semi_aperture 8 }
  surface { radius -40 thickness 50 medium air semi_aperture 8 }
})",
                                       "zoomed.lens");
  for (int z = 0; z < 2; ++z) {
    INFO("zoom " << z);
    const std::vector<Row> rows = [&] {
      std::vector<Row> r;
      for (const Surface& s : f.lens.surfaces) r.push_back({s.radius, s.thickness_at(z), s.medium.index(kLambdaD_nm)});
      return r;
    }();
    CHECK(f.lens.surfaces.back().thickness_at(z) == Approx(reference_image_distance(rows, 2000)).epsilon(1e-12));
    CHECK(in_focus_distance(f.lens, z) == Approx(2000).epsilon(1e-9));
  }
  // --focus overrides the item.
  LoadOptions infinity;
  infinity.focus_mm = INFINITY;
  const LensFile g = parse_lens_string(R"(lens "x" {
  focus 2 m
  stop { flat thickness 2 semi_aperture 5 }
  surface { radius 50 thickness 5 medium N-BK7 semi_aperture 10 }
  surface { radius -50 thickness 10 medium air semi_aperture 10 }
})",
                                       "x.lens", "", infinity);
  CHECK(g.lens.surfaces.back().thickness_at(0) == Approx(paraxial_data(g.lens).bfl).epsilon(1e-12));
  CHECK_THROWS_WITH(parse_lens_string(R"(lens "x" {
  focus -3
  stop { flat thickness 2 semi_aperture 5 }
  surface { radius 50 thickness 5 medium N-BK7 semi_aperture 10 }
  surface { radius -50 thickness 10 medium air semi_aperture 10 }
})",
                                      "x.lens"),
                    Catch::Contains("x.lens:2:9: error: the focus distance must be positive"));
}

TEST_CASE("validation lists every error: a semi-aperture beyond |R| does not hide an overlap elsewhere",
          "[validate][corpus]") {
  try {
    parse_lens_string(R"(lens "two faults" {
  surface { radius 5 thickness 3 medium N-BK7 semi_aperture 6 }
  surface { radius -40 thickness 5 medium air semi_aperture 4 }
  stop { flat thickness 2 semi_aperture 4 }
  surface { radius 10 thickness 1 medium N-BK7 semi_aperture 9 }
  surface { radius -10 thickness 30 medium air semi_aperture 9 }
})",
                      "faults.lens");
    FAIL("loaded");
  } catch (const DiagnosticError& e) {
    const std::string text = e.what();
    CHECK_THAT(text, Catch::Contains("faults.lens:2:61: error: surface 1: semi-aperture 6 mm is larger"));
    CHECK_THAT(text, Catch::Contains("error: surfaces 4 and 5 overlap"));
    CHECK_THAT(text, Catch::Contains("2 errors generated"));
  }
}
