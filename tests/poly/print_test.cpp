// Printed forms: text is stable, CSV round-trips exactly, malformed CSV names file:line.
#include "compiler/poly/print.h"

#include <catch2/catch.hpp>
#include <sstream>

using namespace polyc::poly;

TEST_CASE("text form of a series") {
  Tps x = Tps::variable(2, 3, 0), y = Tps::variable(2, 3, 1);
  Tps f = 1.0 + 2.0 * x - 0.5 * x * y * y;
  CHECK(to_text(f, {"x", "dx"}) ==
        "+1.000000000000000e+00\n+2.000000000000000e+00 x^1\n-5.000000000000000e-01 x^1 dx^2\n");
  CHECK(to_text(Tps(x.table())) == "0\n");
}

TEST_CASE("CSV round trip is exact") {
  const int N = 5;
  Tps x = Tps::variable(3, N, 0), y = Tps::variable(3, N, 1), z = Tps::variable(3, N, 2);
  TpsSystem s({sqrt(1.0 + x * y + z) - 1.0, atan(x + 0.1 * z)});
  PolySystem p = to_poly_system(s, "image", {{"x", 0, 2}, {"y", 0, 2}, {"lambda", 550, 110}}, {"X", "Y"});
  std::size_t nonzero = 0;
  for (int c : s[0].nonzero_per_degree()) nonzero += c;
  CHECK(p.outputs[0].terms.size() == nonzero);
  std::stringstream csv;
  write_csv(csv, {p});
  auto back = read_csv(csv, "test.csv");
  REQUIRE(back.size() == 1);
  REQUIRE(back[0].outputs.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    REQUIRE(back[0].outputs[k].terms.size() == p.outputs[k].terms.size());
    for (std::size_t i = 0; i < p.outputs[k].terms.size(); ++i) {
      CHECK(back[0].outputs[k].terms[i].coefficient == p.outputs[k].terms[i].coefficient);
      CHECK(back[0].outputs[k].terms[i].exponents == p.outputs[k].terms[i].exponents);
    }
  }
  // Interpreted evaluation of the sparse form equals the dense series (unit scaling).
  PolySystem unit = to_poly_system(s, "image", {{"x"}, {"y"}, {"z"}}, {});
  const double point[3] = {0.1, -0.2, 0.05};
  double out[2];
  evaluate(unit, point, out);
  CHECK(out[0] == Approx(s[0].evaluate(point)).epsilon(1e-14));
  CHECK(out[1] == Approx(s[1].evaluate(point)).epsilon(1e-14));
}

TEST_CASE("malformed CSV is reported with file:line") {
  std::stringstream bad("path,output,x,coefficient\nimage,X,1,abc\n");
  CHECK_THROWS_WITH(read_csv(bad, "f.csv"), Catch::Contains("f.csv:2:") && Catch::Contains("coefficient"));
  std::stringstream short_row("path,output,x,coefficient\nimage,X,1\n");
  CHECK_THROWS_WITH(read_csv(short_row, "f.csv"), Catch::Contains("expected 4 fields"));
  std::stringstream no_header("");
  CHECK_THROWS_WITH(read_csv(no_header, "f.csv"), Catch::Contains("header"));
  std::stringstream big("path,output,x,coefficient\nimage,X,99,1\n");
  CHECK_THROWS_WITH(read_csv(big, "f.csv"), Catch::Contains("exponent"));
  // A header and comments only (found by fuzz_poly_csv: it would load as nothing and not write back).
  std::stringstream empty("path,output,x,coefficient\n# a comment\n");
  CHECK_THROWS_WITH(read_csv(empty, "f.csv"), Catch::Contains("f.csv:2: error: no term rows"));
}

TEST_CASE("accuracy survives the CSV round trip, and JSON and text show it") {
  Tps x = Tps::variable(2, 3, 0), y = Tps::variable(2, 3, 1);
  PolySystem fitted = to_poly_system(TpsSystem({x + 0.25 * x * y * y, y}), "image", {{"x"}, {"y"}}, {"x", "y"});
  fitted.accuracy = {"minimax", 8.4990123456789e-04, 4.507e-04, 20000};
  PolySystem ghost = to_poly_system(TpsSystem({2.0 * x, y}), "ghost_1_2", {{"x"}, {"y"}}, {"x", "y"});
  ghost.accuracy = {"taylor", 0.3134, 0.1217, 2000};
  PolySystem unmeasured = to_poly_system(TpsSystem({x, -y}), "ghost_6_7", {{"x"}, {"y"}}, {"x", "y"});
  std::stringstream csv;
  write_csv(csv, {fitted, ghost, unmeasured});
  // Term rows first (unchanged layout), then one line per measured system.
  CHECK_THAT(csv.str(), Catch::Contains("\n# accuracy,image,minimax,+8.49901234567") && Catch::Contains(",20000\n") &&
                            !Catch::Contains("ghost_6_7,taylor"));
  auto back = read_csv(csv, "acc.csv");
  REQUIRE(back.size() == 3);
  CHECK(back[0].accuracy.method == "minimax");
  CHECK(back[0].accuracy.max_error == fitted.accuracy.max_error); // 17 digits: exact
  CHECK(back[0].accuracy.rms_error == fitted.accuracy.rms_error);
  CHECK(back[0].accuracy.rays == 20000);
  CHECK(back[1].accuracy.method == "taylor");
  CHECK(back[1].accuracy.max_error == 0.3134);
  CHECK(back[1].accuracy.measured());
  CHECK_FALSE(back[2].accuracy.measured());
  CHECK(back[2].accuracy.method == "taylor");

  std::ostringstream json;
  write_json(json, {fitted, unmeasured});
  CHECK_THAT(
      json.str(),
      Catch::Contains("\"accuracy\": {\"method\": \"minimax\", \"max_error_mm\": +8.499") &&
          Catch::Contains("\"rays\": 20000}") &&
          Catch::Contains("{\"method\": \"taylor\", \"max_error_mm\": null, \"rms_error_mm\": null, \"rays\": 0}"));
  CHECK_THAT(to_text(fitted),
             Catch::StartsWith("system image degree 3, minimax: max 0.8499 um, rms 0.4507 um over 20000 test rays\n"));
  CHECK_THAT(to_text(unmeasured), Catch::StartsWith("system ghost_6_7 degree 3\n"));
}

TEST_CASE("a CSV without accuracy lines (older polyc) loads as Taylor, not measured") {
  std::stringstream old("path,output,x,coefficient\nimage,X,1,+2.0e+00\n# a comment\nghost_1_2,X,0,1\n");
  auto systems = read_csv(old, "old.csv");
  REQUIRE(systems.size() == 2);
  for (const PolySystem& s : systems) {
    CHECK(s.accuracy.method == "taylor");
    CHECK_FALSE(s.accuracy.measured());
    CHECK(s.accuracy.max_error < 0);
    CHECK(s.accuracy.rays == 0);
  }
  std::stringstream unknown("path,output,x,coefficient\nimage,X,1,1\n# accuracy,ghost_9_9,taylor,1e-3,1e-4,10\n");
  CHECK_THROWS_WITH(read_csv(unknown, "u.csv"), Catch::Contains("u.csv:3:") && Catch::Contains("ghost_9_9"));
  std::stringstream bad("path,output,x,coefficient\nimage,X,1,1\n# accuracy,image,taylor,1e-3,oops,10\n");
  CHECK_THROWS_WITH(read_csv(bad, "b.csv"), Catch::Contains("b.csv:3:") && Catch::Contains("rms_error_mm"));
}

TEST_CASE("input scaling survives the CSV round trip, so a --from-poly module takes physical inputs") {
  Tps u = Tps::variable(2, 3, 0), v = Tps::variable(2, 3, 1);
  PolySystem p = to_poly_system(TpsSystem({u + 0.5 * u * v * v, v}), "image", {{"x", 0.25, 18.0}, {"lambda", 580, 200}},
                                {"x", "y"});
  std::stringstream csv;
  write_csv(csv, {p});
  CHECK_THAT(csv.str(), Catch::Contains("\n# input,image,x,+2.5000000000000000e-01,+1.8") &&
                            Catch::Contains("# input,image,lambda,+5.8000000000000000e+02,"));
  const auto back = read_csv(csv, "scaled.csv");
  REQUIRE(back.size() == 1);
  CHECK(back[0].inputs[0].offset == 0.25);
  CHECK(back[0].inputs[0].scale == 18.0);
  CHECK(back[0].inputs[1].offset == 580.0);
  CHECK(back[0].inputs[1].scale == 200.0);
  const double physical[2] = {9.25, 680.0}; // u = 0.5, v = 0.5
  double a[2], b[2];
  evaluate(p, physical, a);
  evaluate(back[0], physical, b);
  CHECK(b[0] == a[0]);
  CHECK(b[0] == Approx(0.5 + 0.5 * 0.5 * 0.25).epsilon(1e-15));

  std::stringstream identity;
  write_csv(identity, {to_poly_system(TpsSystem({u, v}), "image", {{"x"}, {"y"}}, {"x", "y"})});
  CHECK_THAT(identity.str(), !Catch::Contains("# input"));

  auto bad = [](const std::string& text) {
    std::stringstream s(text);
    return read_csv(s, "bad.csv");
  };
  const std::string rows = "path,output,x,coefficient\nimage,x,1,1\n";
  CHECK_THROWS_WITH(bad(rows + "# input,image,x,0,0\n"),
                    Catch::Contains("bad.csv:3: error: input `x` of `image` needs"));
  CHECK_THROWS_WITH(bad(rows + "# input,image,q,0,1\n"), Catch::Contains("has no input `q`"));
  CHECK_THROWS_WITH(bad(rows + "# input,ghost_1_2,x,0,1\n"), Catch::Contains("which has no terms"));
  CHECK_THROWS_WITH(bad(rows + "# input,image,x,zero,1\n"), Catch::Contains("offset `zero` is not a number"));
  CHECK_THROWS_WITH(bad(rows + "# input,image,x\n"), Catch::Contains("expected `# input,path,name,offset,scale`"));
}
