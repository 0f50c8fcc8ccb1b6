// Geometry at the extremes: radius -> infinity, tiny radii, zero thickness, stop first or last,
// one surface, 42 surfaces, crossed cylinders, wavelengths at the edge of the catalog.
#include "compiler/optics/expansion.h"
#include "compiler/optics/trace.h"
#include "compiler/paths/expand.h"
#include "compiler/paths/light_paths.h"
#include "frontend/load.h"
#include "tests/numerics/edge_paths.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace polyc;
using namespace polyc::optics;
using polyc::numerics::one_surface;

namespace {

double max_coefficient_diff(const poly::TpsSystem& a, const poly::TpsSystem& b) {
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < a[k].size(); ++i) m = std::max(m, std::abs(a[k].coefficient(i) - b[k].coefficient(i)));
  return m;
}

LensFile lens_from(const std::string& text) { return frontend::parse_lens_string(text, "extreme.lens"); }

// Expands every path of the lens at degree 3 and checks each against the exact trace near the axis.
void check_all_paths(const LensFile& file, int expected_paths) {
  paths::ExpansionSetup setup = paths::make_setup(file.lens, file.scene, 3);
  auto light = paths::enumerate_paths(file.lens, file.scene, setup.path_options);
  CHECK(static_cast<int>(light.size()) == expected_paths);
  for (const auto& path : light) {
    poly::PolySystem system = paths::expand_path(path, setup);
    std::vector<double> physical;
    for (const auto& v : setup.inputs) physical.push_back(v.offset + 0.02 * v.scale);
    std::vector<double> out(system.outputs.size());
    poly::evaluate(system, physical.data(), out.data());
    for (double o : out) REQUIRE(std::isfinite(o));
    auto exact = paths::exact_outputs(path, setup, physical.data());
    if (!exact.status.ok()) continue;
    INFO(path.path.name);
    CHECK(out[0] == Approx(exact.values[0]).margin(1e-3));
    CHECK(out[1] == Approx(exact.values[1]).margin(1e-3));
  }
}

} // namespace

TEST_CASE("a tiny radius: finite expansion, exact rays within the sphere") {
  auto ball = one_surface(Shape::Spherical, 0.05, 1.0, 1.5, 0, 0.2);
  ExpansionSpace space;
  space.degree = 7;
  space.scale = {0.01, 0.01, 0.1, 0.1};
  PathExpansion e = expand_path(ball.path, space);
  for (std::size_t k = 0; k < 4; ++k)
    for (double c : e.ray[k].coefficients()) REQUIRE(std::isfinite(c));
  TraceResult r = trace(ball.path, Ray<double>{0.005, 0, 0.02, 0}, kLambdaD_nm);
  REQUIRE(r.status.ok());
  const double u[4] = {0.5, 0, 0.2, 0};
  CHECK(e.ray[0].evaluate(u) == Approx(r.ray.x).margin(1e-5));
  CHECK(to_string(trace(ball.path, Ray<double>{0.06, 0, 0, 0}, kLambdaD_nm).status) == "missed:1");
}

TEST_CASE("zero thickness is the identity exactly") {
  auto s = one_surface(Shape::Flat, 0.0, 1.0, 1.0, 0, 0.0);
  ExpansionSpace space;
  space.degree = 9;
  poly::TpsSystem e = expand_path(s.path, space).ray;
  CHECK(max_coefficient_diff(e, poly::TpsSystem::identity(4, 9)) == 0.0);
}

TEST_CASE("crossed cylinders in x and y together equal a toric-free sphere pair paraxially") {
  // A cylinder with its axis along x focuses in y only and vice versa; crossed, with equal
  // radii, their linear parts match a sphere of that radius to first order in each meridian.
  LensFile crossed = lens_from(R"(lens "crossed" {
    surface { radius 60 cylinder x thickness 4 medium N-BK7 semi_aperture 10 }
    surface { flat thickness 2 medium air semi_aperture 10 }
    stop { flat thickness 1 semi_aperture 8 }
    surface { radius 60 cylinder y thickness 4 medium N-BK7 semi_aperture 10 }
    surface { flat thickness 100 medium air semi_aperture 10 }
  })");
  paths::ExpansionSetup setup = paths::make_setup(crossed.lens, crossed.scene, 5);
  auto image = paths::image_path(crossed.lens, setup.path_options);
  poly::PolySystem system = paths::expand_path(image, setup);
  std::vector<double> physical;
  for (const auto& v : setup.inputs) physical.push_back(v.offset + 0.3 * v.scale);
  std::vector<double> out(system.outputs.size());
  poly::evaluate(system, physical.data(), out.data());
  auto exact = paths::exact_outputs(image, setup, physical.data());
  REQUIRE(exact.status.ok());
  CHECK(out[0] == Approx(exact.values[0]).margin(1e-3));
  CHECK(out[1] == Approx(exact.values[1]).margin(1e-3));
  // Both meridians converge (each cylinder bends one of them).
  CHECK(std::abs(exact.values[0]) < std::abs(physical[0]) + 100 * std::abs(physical[2]));
}

TEST_CASE("one surface, stop first, stop last: every path expands and matches the tracer") {
  // A single refracting surface (with its stop behind it): no ghosts.
  check_all_paths(lens_from(R"(lens "one" {
    surface { radius 50 thickness 5 medium N-BK7 semi_aperture 10 }
    stop { flat thickness 60 semi_aperture 8 }
  })"),
                  1);
  // Stop in front of everything: 3 reflecting surfaces -> 3 ghosts.
  check_all_paths(lens_from(R"(lens "stop-first" {
    stop { flat thickness 5 semi_aperture 6 }
    surface { radius 50 thickness 5 medium N-BK7 semi_aperture 10 }
    surface { radius -50 thickness 2 medium air semi_aperture 10 }
    surface { radius 80 thickness 60 medium N-SF5 semi_aperture 10 }
  })"),
                  1 + 3);
  check_all_paths(lens_from(R"(lens "stop-last" {
    surface { radius 50 thickness 5 medium N-BK7 semi_aperture 10 }
    surface { radius -50 thickness 2 medium air semi_aperture 10 }
    stop { flat thickness 80 semi_aperture 6 }
  })"),
                  1 + 1);
}

TEST_CASE("42 surfaces: the anamorphic's paths all expand to finite systems") {
  LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/canon-anamorphic-42.lens");
  REQUIRE(file.lens.surfaces.size() == 42);
  paths::ExpansionSetup setup = paths::make_setup(file.lens, file.scene, 3);
  auto systems = paths::expand_all(file.lens, setup);
  CHECK(systems.size() == 1 + 41 * 40 / 2);
  for (const auto& s : systems)
    for (const auto& o : s.outputs)
      for (const auto& t : o.terms) REQUIRE(std::isfinite(t.coefficient));
}

TEST_CASE("wavelength at the catalog edge works, beyond it is a clear error") {
  auto lens_at = [](const std::string& band) {
    return R"(lens "w" {
      surface { radius 50 thickness 5 medium N-BK7 semi_aperture 10 }
      stop { flat thickness 60 semi_aperture 8 }
    }
    scene { vary [wavelength] band )" +
           band + R"( })";
  };
  // N-BK7's Sellmeier fit is valid over 300..2500 nm in the catalog.
  LensFile edge = frontend::parse_lens_string(lens_at("300 nm to 2500 nm"), "edge.lens");
  paths::ExpansionSetup setup = paths::make_setup(edge.lens, edge.scene, 3);
  CHECK(setup.inputs.size() == 5);
  try {
    frontend::parse_lens_string(lens_at("250 nm to 660 nm"), "beyond.lens");
    FAIL("a band beyond the catalog range must be rejected");
  } catch (const DiagnosticError& e) {
    CHECK_THAT(e.what(), Catch::Contains("beyond.lens:") && Catch::Contains("N-BK7") && Catch::Contains("300"));
  }
}
