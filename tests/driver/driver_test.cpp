// The compiler pipeline end to end: stages run in the documented order, each prints a dump that
// shows its own decision, the scene is resolved once from the file and the overrides, the
// expansion degree is decided in one place.
#include "compiler/driver/driver.h"
#include "compiler/driver/lower.h"
#include "compiler/driver/report.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>

#include <sstream>

using namespace polyc;

namespace {
LensFile tessar() { return frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens"); }

// The text after "*** after STAGE ***" up to the next such line.
std::string dump_of(const std::string& all, const std::string& stage) {
  const std::string head = "*** after " + stage + " ***\n";
  const auto at = all.find(head);
  if (at == std::string::npos) return "";
  const auto begin = at + head.size();
  const auto end = all.find("*** after ", begin);
  return all.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}
} // namespace

TEST_CASE("every stage runs in order, is timed, and prints a dump of its own", "[driver]") {
  std::ostringstream out;
  driver::Instrumentation hook({"all"}, &out);
  LensFile file = driver::load(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens", "", &hook);
  driver::Options o;
  o.scene.ghost_threshold = 1e-4; // the cull stage drops something
  o.scene.tolerance = 1e-3;       // and the prune stage too
  const driver::Compilation c = driver::compile(file, o, &hook);
  codegen::Options co;
  driver::print_back_end(c.systems, co, hook);

  std::vector<std::string> ran;
  for (const driver::StageTime& t : hook.times()) ran.push_back(t.stage);
  CHECK(ran == driver::front_end_stages());
  const std::string text = out.str();
  CHECK_THAT(dump_of(text, "lens"), Catch::Contains("surface") && Catch::Contains("stop"));
  CHECK_THAT(dump_of(text, "setup"), Catch::Contains("degree 3") && Catch::Contains("dx"));
  CHECK_THAT(dump_of(text, "paths"), Catch::Contains("ghosts: 21") && Catch::Contains("ghost_2_6"));
  CHECK_THAT(dump_of(text, "expand"), Catch::Contains("system ghost_1_2 degree 3"));
  CHECK_THAT(dump_of(text, "cull"), Catch::Contains("culled below 0.0001: ") && Catch::Contains("energy"));
  CHECK_THAT(dump_of(text, "degree"), Catch::Contains("every path at degree 3"));
  CHECK_THAT(dump_of(text, "prune"), Catch::Contains("pruned ") && Catch::Contains("tolerance 0.001"));
  CHECK_THAT(dump_of(text, "fit"), Catch::Contains("system image"));
  CHECK_THAT(dump_of(text, "plan"), Catch::Contains("kernel"));
  CHECK_THAT(dump_of(text, "llvm"), Catch::Contains("define"));
  CHECK_THAT(dump_of(text, "asm"), Catch::Contains(".text"));
  CHECK(c.culled.size() + c.paths.size() == 22);
  CHECK(c.pruning.terms_after < c.pruning.terms_before);
}

TEST_CASE("unknown stages are refused with the list of stages", "[driver]") {
  std::ostringstream out;
  CHECK_THROWS_WITH(driver::Instrumentation({"lowering"}, &out),
                    Catch::Contains("unknown stage 'lowering'") && Catch::Contains("setup") && Catch::Contains("asm"));
  CHECK_NOTHROW(driver::Instrumentation({"binding"}, &out, {"binding"}));
}

TEST_CASE("the scene: the file's, with the overrides, and bad values named", "[driver]") {
  const LensFile file = tessar();
  driver::SceneOverrides o;
  CHECK(driver::resolve_scene(file, o) == file.scene);
  o.band = std::pair{450.0, 650.0};
  o.degree = 5;
  o.transmittance = false;
  const Scene s = driver::resolve_scene(file, o);
  CHECK(s.vary_wavelength);
  CHECK(s.lambda_min_nm == 450);
  CHECK(s.degree == 5);
  CHECK_FALSE(s.out_transmittance);
  o.zoom = "3";
  CHECK_THROWS_WITH(driver::resolve_scene(file, o), Catch::Contains("no zoom position '3'"));
  o.zoom.reset();
  o.band = std::pair{650.0, 450.0};
  CHECK_THROWS_WITH(driver::resolve_scene(file, o), Catch::Contains("empty"));
}

TEST_CASE("the expansion degree is decided once: the scene's, or the chooser's ceiling", "[driver]") {
  const LensFile file = tessar();
  driver::Options o;
  o.path = "image";
  CHECK(driver::compile(file, o).setup.degree == 3);
  o.degree.chooser = driver::DegreeOptions::Chooser::error_bound;
  o.degree.criterion.tolerance_mm = 1.0;
  const driver::Compilation bound = driver::compile(file, o);
  CHECK(bound.setup.degree == 9); // an error bound chooses up to 9 unless a degree is given
  CHECK(bound.systems[0].degree < 9);
  o.scene.degree = 4;
  CHECK(driver::compile(file, o).setup.degree == 4);
  // A tool's own chooser names its ceiling and sees the expansion at it.
  driver::Options custom;
  custom.path = "image";
  custom.degree.chooser = driver::DegreeOptions::Chooser::custom;
  custom.degree.max_degree = 6;
  int seen = 0;
  custom.degree.choose = [&](driver::Compilation& c) {
    seen = c.systems[0].degree;
    c.systems[0] = passes::truncate_degree(c.systems[0], 2);
    return std::vector<passes::DegreeChoice>(1);
  };
  const driver::Compilation chosen = driver::compile(file, custom);
  CHECK(seen == 6);
  CHECK(chosen.systems[0].degree == 2);
}

TEST_CASE("named paths: one path or a ghost list, never culled, bad ones named", "[driver]") {
  const LensFile file = tessar();
  driver::Options o;
  o.scene.ghost_threshold = 1.0; // would cull every ghost of the scene
  o.path = "ghost:2,6";
  const driver::Compilation one = driver::compile(file, o);
  REQUIRE(one.systems.size() == 1);
  CHECK(one.systems[0].name == "ghost_2_6");
  o.path.clear();
  o.scene.image_path = false;
  o.ghosts = {{1, 8}, {2, 5}};
  const driver::Compilation two = driver::compile(file, o);
  REQUIRE(two.systems.size() == 2);
  CHECK(two.systems[1].name == "ghost_2_5");
  o.ghosts = {{4, 6}};
  CHECK_THROWS_WITH(driver::compile(file, o), Catch::Contains("cannot reflect"));
  o.ghosts = {{2, 40}};
  CHECK_THROWS_WITH(driver::compile(file, o), Catch::Contains("surfaces 1..8"));
}
