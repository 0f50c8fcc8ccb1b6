// --max-error: the pipeline's degree stage with the error-bound chooser picks the cheapest degree
// meeting a bound, measured against the exact tracer on plausible rays, and says so.
#include "compiler/driver/driver.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>

using namespace polyc;

namespace {
driver::Compilation with_bound(const LensFile& file, double max_error_mm, double domain = 1.0) {
  driver::Options o;
  o.scene.ghosts = false;
  o.degree.chooser = driver::DegreeOptions::Chooser::error_bound;
  o.degree.criterion.tolerance_mm = max_error_mm;
  o.degree.criterion.rays = 256;
  o.degree.criterion.domain = domain;
  return driver::compile(file, o);
}
} // namespace

TEST_CASE("the lowest degree meeting the bound is chosen, and said") {
  const LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens");

  // Over the whole plausible domain the tessar's image path needs degree 7 for 0.1 mm
  // (docs/tradeoff.md: 224 / 81 / 28 um at degrees 5 / 7 / 9); the expansion is built at 9.
  const driver::Compilation loose = with_bound(file, 0.1);
  CHECK(loose.setup.degree == 9);
  REQUIRE(loose.degrees.size() == 1);
  CHECK(loose.degrees[0].met);
  CHECK(loose.degrees[0].degree == 7);
  CHECK(loose.degrees[0].error_at(7) <= 0.1);
  CHECK(loose.degrees[0].error_at(5) > 0.1);
  CHECK(loose.degrees[0].rays > 100);
  CHECK_FALSE(loose.use_double); // float rounding (~nm) is nothing against 0.1 mm
  CHECK_THAT(loose.degree_report, Catch::Contains("degree 7") && Catch::Contains("float"));
  REQUIRE(loose.systems.size() == 1);
  CHECK(loose.systems[0].degree == 7);

  // 1 um is out of reach of Taylor over the whole domain: the highest degree is kept and the
  // report says the bound is not met.
  const driver::Compilation tight = with_bound(file, 1e-3);
  CHECK_FALSE(tight.degrees[0].met);
  CHECK(tight.degrees[0].degree == 9);
  CHECK_THAT(tight.degree_report, Catch::Contains("NOT met"));

  // Near the axis (a quarter of the domain) the same bound is met at a low degree.
  const driver::Compilation central = with_bound(file, 1e-3, 0.25);
  CHECK(central.degrees[0].met);
  CHECK(central.degrees[0].degree <= 7);
}
