// Glass lookup: case and punctuation do not matter; unknown names get suggestions.
#include "frontend/glass_catalog.h"

#include <catch2/catch.hpp>

using namespace polyc::frontend;

TEST_CASE("glass lookup ignores case and punctuation", "[catalog]") {
  for (const char* spelling : {"N-SF57", "NSF57", "n-sf57", "n sf 57", "N_SF57"}) {
    INFO(spelling);
    auto g = find_glass(spelling);
    REQUIRE(g);
    CHECK(g->name == "N-SF57");
    CHECK(g->dispersion.nd == 1.84666);
  }
  CHECK(find_glass("SF57")->name == "SF57"); // lead-containing SF57 is a different glass
  CHECK(find_glass("lithosil-q")->name == "LITHOSIL-Q");
  CHECK_FALSE(find_glass("SCHOTT:LAK9"));       // a legacy glass, not in the 2017 catalog ...
  CHECK(find_glass("LAK9")->maker == "HIKARI"); // ... but in HIKARI's
  CHECK_FALSE(find_glass(""));
  CHECK_FALSE(find_glass("--"));
}

TEST_CASE("unknown glasses get the nearest catalog names", "[catalog]") {
  auto s = suggest_glasses("LAK9");
  REQUIRE_FALSE(s.empty());
  CHECK(s.front() == "N-LAK9");
  auto t = suggest_glasses("NBK8");
  REQUIRE_FALSE(t.empty());
  CHECK(std::find(t.begin(), t.end(), "N-BK7") != t.end());
  CHECK(suggest_glasses("QQQQQQQQQQQQQQQQQQQQQQ").empty());
  CHECK(normalize_glass_name("n-Sf57 ht") == "NSF57HT");
}
