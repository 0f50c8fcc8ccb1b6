// The six makers' catalogs: each dispersion formula against the catalogs' own numbers, lookup
// across makers and Zemax spellings, the glass-code rule for old names, and the Zemax importer's
// use of them (names only; the GLAS line's nd/Vd never define a catalog glass).
#include "frontend/glass_catalog.h"
#include "frontend/load.h"
#include "frontend/paraxial.h"
#include "frontend/print.h"
#include "test_util.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace polyc;
using namespace polyc::frontend;

namespace {

// A forward-mode dual number: n(λ) evaluated with a series-like scalar, as the compiler does
// with Tps, gives the derivative dn/dλ too.
struct Dual {
  double v, d;
};
Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
Dual operator+(Dual a, double c) { return {a.v + c, a.d}; }
Dual operator+(double c, Dual a) { return {a.v + c, a.d}; }
Dual operator-(Dual a, double c) { return {a.v - c, a.d}; }
Dual operator*(Dual a, double c) { return {a.v * c, a.d * c}; }
Dual operator*(double c, Dual a) { return {a.v * c, a.d * c}; }
Dual operator/(double c, Dual a) { return {c / a.v, -c * a.d / (a.v * a.v)}; }
Dual sqrt(Dual a) { return {std::sqrt(a.v), a.d / (2 * std::sqrt(a.v))}; }

const Dispersion& glass(const char* name) {
  static std::vector<Glass> kept;
  auto g = find_glass(name);
  REQUIRE(g);
  kept.push_back(*g);
  return kept.back().dispersion;
}

} // namespace

TEST_CASE("every catalog ships, in the documented order, with its glasses", "[catalog][makers]") {
  const std::vector<std::string> makers(glass_makers().begin(), glass_makers().end());
  CHECK(makers == std::vector<std::string>{"SCHOTT", "OHARA", "HOYA", "HIKARI", "SUMITA", "CDGM"});
  CHECK(glass_catalog("SCHOTT").size() == 158);
  CHECK(glass_catalog("OHARA").size() == 410);
  CHECK(glass_catalog("HOYA").size() == 190);
  CHECK(glass_catalog("HIKARI").size() == 363);
  CHECK(glass_catalog("SUMITA").size() == 176);
  CHECK(glass_catalog("CDGM").size() == 314);
  CHECK(all_glasses().size() == 1611);
  CHECK(glass_catalog("MISC").empty());
}

// Reference values: the refractiveindex.info formulas evaluated in Python from the YAML files the
// tables were converted from (lenses/glass/convert_specs.py), and the catalogs' nd.
TEST_CASE("formula 2 (Sellmeier): N-BK7 and S-BAH11 against the catalogs", "[catalog][makers][dispersion]") {
  const Dispersion& bk7 = glass("N-BK7");
  CHECK(bk7.model == Dispersion::Model::Sellmeier);
  CHECK(index_at(bk7, 435.8343) == Approx(1.526684586962).margin(1e-9));
  CHECK(index_at(bk7, 486.1327) == Approx(1.522376289731).margin(1e-9));
  CHECK(index_at(bk7, 587.5618) == Approx(1.516800034501).margin(1e-9));
  CHECK(index_at(bk7, 656.2725) == Approx(1.514322347261).margin(1e-9));
  CHECK(index_at(bk7, 1014.0) == Approx(1.507307790214).margin(1e-9));
  CHECK(index_at(bk7, 587.5618) == Approx(1.5168).margin(1e-6)); // the catalog's nd
  const Dispersion& bah11 = glass("S-BAH11");
  CHECK(bah11.model == Dispersion::Model::Sellmeier);
  CHECK(index_at(bah11, 587.5618) == Approx(1.666718).margin(1e-6)); // OHARA's nd
  CHECK(index_at(bah11, 486.1327) == Approx(1.676385231779).margin(1e-9));
  CHECK(index_at(bah11, 656.2725) == Approx(1.662588760863).margin(1e-9));
  CHECK(bah11.vd == Approx(48.325247));
  CHECK(bah11.lambda_min_nm == 340);
  CHECK(bah11.lambda_max_nm == 2400);
}

TEST_CASE("formula 3 (polynomial): OHARA, HOYA, HIKARI, SUMITA glasses", "[catalog][makers][dispersion]") {
  const Dispersion& bac4 = glass("HOYA:BAC4");
  CHECK(bac4.model == Dispersion::Model::Polynomial);
  CHECK(index_at(bac4, 435.8343) == Approx(1.581468278357).margin(1e-9));
  CHECK(index_at(bac4, 587.5618) == Approx(1.568829101878).margin(1e-9));
  CHECK(index_at(bac4, 1014.0) == Approx(1.557549909906).margin(1e-9));
  CHECK(index_at(bac4, 587.5618) == Approx(1.56883).margin(1e-6));
  const Dispersion& bah11 = glass("OHARA:BAH11"); // the older, lead-containing BAH11
  CHECK(bah11.model == Dispersion::Model::Polynomial);
  CHECK(index_at(bah11, 486.1327) == Approx(1.676387807901).margin(1e-9));
  CHECK(index_at(bah11, 656.2725) == Approx(1.662589051154).margin(1e-9));
  const Dispersion& lasf016 = glass("J-LASF016"); // seven terms, λ⁴ included
  CHECK(index_at(lasf016, 435.8343) == Approx(1.791961260232).margin(1e-9));
  CHECK(index_at(lasf016, 1014.0) == Approx(1.755435851325).margin(1e-9));
  CHECK(index_at(glass("K-BK7"), 587.5618) == Approx(1.516329917074).margin(1e-9));
  CHECK(index_at(glass("E-FD1"), 486.1327) == Approx(1.734640413935).margin(1e-9));
  CHECK(index_at(glass("H-K9L"), 656.2725) == Approx(1.514326457751).margin(1e-9));
}

TEST_CASE("n(λ) with a series scalar: the derivative matches finite differences", "[catalog][dispersion]") {
  for (const char* name : {"N-BK7", "HOYA:BAC4", "J-LASF016", "S-BAH11"}) {
    INFO(name);
    const Dispersion& d = glass(name);
    for (double l : {450.0, 587.56, 700.0}) {
      const Dual n = refractive_index<Dual>(d, Dual{l, 1.0});
      CHECK(n.v == Approx(index_at(d, l)).epsilon(1e-15));
      const double h = 1e-3, fd = (index_at(d, l + h) - index_at(d, l - h)) / (2 * h);
      CHECK(n.d == Approx(fd).epsilon(1e-6));
      CHECK(n.d < 0); // normal dispersion
    }
  }
}

TEST_CASE("every glass of every catalog gives its own nd and Vd", "[catalog][makers][dispersion]") {
  for (const Glass& g : all_glasses()) {
    INFO(g.maker << " " << g.name);
    const Dispersion& d = g.dispersion;
    const double nd = index_at(d, 587.5618), nf = index_at(d, 486.1327), nc = index_at(d, 656.2725);
    CHECK(nd == Approx(d.nd).margin(5e-5));                   // SUMITA's rounded nd are off by up to 4e-5
    CHECK((nd - 1) / (nf - nc) == Approx(d.vd).margin(0.25)); // SUMITA rounds Vd to 0.1 .. 0.2
    CHECK(g.code >= 100000);
  }
  // The makers' codes are labels: mostly nd/Vd's digits, but a variant keeps its base glass's
  // (SUMITA's moulding glasses "(M)"), so matching by code uses nd/Vd themselves.
  CHECK(find_glass("S-BAH11")->code == 667483);
  CHECK(find_glass("N-BK7")->code == 517642);
}

TEST_CASE("lookup across makers: maker optional, Zemax spellings, preference order", "[catalog][makers]") {
  for (const char* spelling : {"S-BAH11", "OHARA:S-BAH11", "ohara:s-bah11", "SBAH11", "S-BAH 11", "s_bah11"}) {
    INFO(spelling);
    auto g = find_glass(spelling);
    REQUIRE(g);
    CHECK(g->maker == "OHARA");
    CHECK(g->name == "S-BAH11");
  }
  CHECK(find_glass("NBK7")->name == "N-BK7");
  CHECK(find_glass("n-bk7")->maker == "SCHOTT");
  CHECK_FALSE(find_glass("HOYA:S-BAH11")); // the maker restricts the search
  CHECK_FALSE(find_glass("ACME:N-BK7"));
  // F2 is in SCHOTT's, HIKARI's and CDGM's catalogs: SCHOTT comes first; the maker chooses.
  CHECK(find_glass("F2")->maker == "SCHOTT");
  CHECK(find_glass("HIKARI:F2")->maker == "HIKARI");
  CHECK(find_glass("NIKON:F2")->maker == "HIKARI"); // HIKARI is Nikon's glass works
  CHECK(find_glass("CDGM:F2")->maker == "CDGM");
  CHECK(find_glass("BAF10")->maker == "HOYA"); // HOYA before HIKARI
  CHECK(glass_reference(*find_glass("HIKARI:F2")) == "HIKARI:F2");
  CHECK(glass_reference(*find_glass("S-BAH11")) == "S-BAH11");
  CHECK(glass_reference(*find_glass("F2")) == "F2");
  auto near = suggest_glasses("S-BAH99");
  REQUIRE(near.size() == 3);
  CHECK(near[0] == "S-BAH10");
  CHECK(suggest_glasses("HIKARI:F22").front() == "HIKARI:F2");
  CHECK(unknown_glass_message("ACME:N-BK7") ==
        "unknown glass maker 'ACME' in 'ACME:N-BK7' (the catalogs are SCHOTT OHARA HOYA HIKARI SUMITA CDGM)");
}

TEST_CASE("old names: the six-digit glass code finds the nearest current glass", "[catalog][makers]") {
  CHECK(glass_code(1.5168, 64.17) == 517642);
  CHECK(glass_code(1.691, 54.8) == 691548);
  CHECK(glass_code(0.5, 40) == 0);
  auto bk7 = match_glass_code(1.5168, 64.17, "BK7"); // many glasses are 517642: the name decides
  REQUIRE(bk7);
  CHECK(bk7->maker == "SCHOTT");
  CHECK(bk7->name == "N-BK7");
  auto llf7 = match_glass_code(1.5486, 45.4, "LLF7"); // 549454: nothing closer than OHARA PBL7
  REQUIRE(llf7);
  CHECK(llf7->name == "PBL7");
  CHECK(llf7->code == 549456);
  CHECK_FALSE(match_glass_code(1.5, 40, "S-BAH99")); // Zemax's defaults are no glass
}

TEST_CASE("Zemax: OHARA, HOYA and CDGM glasses by name, not by the GLAS line's 1.5/40", "[import][zmx][makers]") {
  const std::string dir = POLYC_TEST_DATA;
  LensFile zmx = load_lens(dir + "/makers.zmx");
  CHECK(zmx.warnings.empty()); // every glass is in the file's GCAT OHARA HOYA CDGM
  REQUIRE(zmx.lens.surfaces.size() == 5);
  CHECK(zmx.lens.surfaces[0].medium.maker == "OHARA");
  CHECK(zmx.lens.surfaces[1].medium.maker == "HOYA");
  CHECK(zmx.lens.surfaces[3].medium.maker == "CDGM");
  // The same prescription written in the DSL with maker-qualified names is the same lens.
  LensFile dsl = parse_lens_string(R"lens(lens "makers" {
  source "Triplet with OHARA, HOYA and CDGM glasses (polyc test fixture; nd/Vd fields are Zemax's defaults)"
  stop    { radius 30   thickness 5  medium OHARA:S-BAH11 semi_aperture 8 }
  surface { radius -25  thickness 2  medium HOYA:E-FD1    semi_aperture 8 }
  surface { radius -100 thickness 3  medium air           semi_aperture 8 }
  surface { radius 50   thickness 4  medium "CDGM:H-K9L"  semi_aperture 8 }
  surface { flat        thickness 40 medium air           semi_aperture 8 }
})lens",
                                   "makers.lens");
  CHECK(zmx.lens.surfaces == dsl.lens.surfaces);
  // The placeholder would have been a different lens: 1.5/40 everywhere.
  LensFile placeholder = zmx;
  for (int i : {0, 1, 3}) placeholder.lens.surfaces[size_t(i)].medium.dispersion.n_const = 1.5;
  for (int i : {0, 1, 3}) placeholder.lens.surfaces[size_t(i)].medium.dispersion.model = Dispersion::Model::Constant;
  const double efl = paraxial_data(zmx.lens).efl, efl_placeholder = paraxial_data(placeholder.lens).efl;
  CHECK(efl == Approx(paraxial_data(dsl.lens).efl));
  CHECK(std::abs(efl_placeholder - efl) > 0.15 * efl); // 33.5 mm instead of 28.2 mm
  // Printed and read back: the same lens (S-BAH11 bare, it is OHARA's; H-K9L bare, CDGM's).
  const std::string text = print_lens(zmx);
  CHECK_THAT(text, Catch::Contains("medium S-BAH11"));
  LensFile again = parse_lens_string(text, "again.lens");
  CHECK(again.lens == zmx.lens);
}

TEST_CASE("Zemax: unknown glasses are errors at their GLAS line, old names match by code", "[import][zmx][makers]") {
  using polyc::test::errors_of;
  const std::string dir = POLYC_TEST_DATA;
  const std::string e = errors_of(polyc::test::read_file(dir + "/unknown-glass.zmx"), "unknown-glass.zmx");
  CHECK_THAT(e, Catch::Contains("unknown-glass.zmx:45:8: error: SURF 4: unknown glass 'S-BAH99' (did you mean "
                                "S-BAH10, S-BAH11, S-BAH27?)"));
  CHECK_THAT(e, Catch::Contains("GLAS line's 500400 (nd 1.5, Vd 40)"));
  // No nd/Vd at all: the nearest names only.
  CHECK_THAT(errors_of("SURF 0\nSURF 1\n STOP\n DISZ 1\n GLAS LAKN99\n DIAM 1\nSURF 2\n", "bad.zmx"),
             Catch::Contains("bad.zmx:5:7: error: SURF 1: unknown glass 'LAKN99'"));
  // An old Schott name with its own nd/Vd: the nearest current glass by code, with a warning.
  const LensFile old = parse_lens_string(
      "SURF 0\nSURF 1\n STOP\n CURV 0.02\n DISZ 3\n GLAS BK7 0 0 1.5168 64.17\n DIAM 5\nSURF 2\n DISZ 40\n DIAM "
      "5\nSURF 3\n",
      "old.zmx");
  CHECK(old.lens.surfaces[0].medium.name == "N-BK7");
  CHECK(old.lens.surfaces[0].medium.maker == "SCHOTT");
  REQUIRE(old.warnings.size() == 1);
  CHECK_THAT(old.warnings[0], Catch::Contains("old.zmx:6:7: warning: SURF 1: glass 'BK7' is in no bundled catalog; "
                                              "using SCHOTT N-BK7 517642 (nd 1.5168, Vd 64.17), the catalog glass "
                                              "nearest by glass code to the GLAS line's 517642 (nd 1.5168, Vd 64.17)"));
}

TEST_CASE("the DSL looks glasses up across makers too", "[dsl][makers]") {
  const LensFile f = parse_lens_string(R"(lens "x" {
  stop    { radius 20 thickness 3 medium s-bah11 semi_aperture 5 }
  surface { radius -20 thickness 30 medium HIKARI:F2 semi_aperture 5 }
  surface { flat thickness 10 medium air semi_aperture 5 }
})",
                                       "x.lens");
  CHECK(f.lens.surfaces[0].medium.maker == "OHARA");
  CHECK(f.lens.surfaces[1].medium.maker == "HIKARI");
  CHECK_THAT(print_lens(f), Catch::Contains("medium HIKARI:F2"));
  CHECK(parse_lens_string(print_lens(f), "y.lens").lens == f.lens);
  CHECK_THAT(polyc::test::errors_of(R"(lens "x" {
  stop { radius 20 thickness 3 medium ACME:N-BK7 semi_aperture 5 }
})"),
             Catch::Contains("t.lens:2:39: error: unknown glass maker 'ACME' in 'ACME:N-BK7'"));
}
