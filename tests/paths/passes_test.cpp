// The passes over PolySystems: term pruning stays within its stated bound, ghost culling drops
// exactly the ghosts below the threshold and reports them, degree selection picks the lowest
// degree meeting the tolerance against the exact trace; the pipeline (compiler/driver) end to end.
#include "compiler/driver/driver.h"
#include "frontend/load.h"
#include "tests/paths/sample_rays.h"
#include "tests/paths/test_lenses.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace polyc;
using namespace polyc::paths;
using namespace polyc::passes;

namespace {

LensSystem tessar() { return frontend::parse_lens_string(test::kTessarFx, "brendel-tessar.fx", "fx").lens; }

int output_index(const poly::PolySystem& s, const std::string& name) {
  for (size_t k = 0; k < s.outputs.size(); ++k)
    if (s.outputs[k].name == name) return int(k);
  return -1;
}

} // namespace

TEST_CASE("pruned systems stay within their tolerance on sample rays", "[paths][passes]") {
  const LensSystem lens = tessar();
  Scene scene;
  scene.vary_wavelength = true;
  const ExpansionSetup s = make_setup(lens, scene, 5);
  const auto full = expand_all(lens, s);
  // Rays over the whole normalized domain (the bound holds on all of [-1, 1]^V).
  const auto rays = test::sample_inputs(s, 200, 1.0, 0.0);
  for (double tolerance : {1e-4, 1e-3, 1e-2}) {
    int before = 0, after = 0;
    for (const poly::PolySystem& f : full) {
      poly::PolySystem p = f;
      const PruneStats st = prune_terms(p, tolerance);
      before += st.terms_before;
      after += st.terms_after;
      CHECK(st.worst_bound_mm <= tolerance);
      std::vector<double> a(f.outputs.size()), b(f.outputs.size());
      for (const auto& r : rays) {
        poly::evaluate(f, r.data(), a.data());
        poly::evaluate(p, r.data(), b.data());
        for (size_t k = 0; k < a.size(); ++k) {
          INFO(f.name << " " << f.outputs[k].name << " tolerance " << tolerance);
          CHECK(std::abs(a[k] - b[k]) <= prune_budget(f.outputs[k], tolerance) * (1 + 1e-12) + 1e-15);
        }
      }
    }
    INFO("tolerance " << tolerance << ": " << before << " -> " << after << " terms");
    CHECK(after < before);
  }
  // Position budgets are absolute (mm); T's is relative to its largest coefficient.
  CHECK(is_position_output("x"));
  CHECK(is_position_output("stop3_y"));
  CHECK_FALSE(is_position_output("T"));
  CHECK_FALSE(is_position_output("dx"));
  CHECK_FALSE(is_position_output("jac_x_dx"));
}

TEST_CASE("truncate_degree keeps exactly the terms up to the degree", "[paths][passes]") {
  const LensSystem lens = tessar();
  const ExpansionSetup s5 = make_setup(lens, Scene{}, 5), s3 = make_setup(lens, Scene{}, 3);
  const LightPath path = ghost_path(lens, 1, 5, s5.path_options);
  const poly::PolySystem t = truncate_degree(expand_path(path, s5), 3), d3 = expand_path(path, s3);
  CHECK(t.degree == 3);
  REQUIRE(t.outputs.size() == d3.outputs.size());
  for (size_t k = 0; k < t.outputs.size(); ++k) {
    REQUIRE(t.outputs[k].terms.size() == d3.outputs[k].terms.size());
    for (size_t m = 0; m < t.outputs[k].terms.size(); ++m) {
      CHECK(t.outputs[k].terms[m].exponents == d3.outputs[k].terms[m].exponents);
      CHECK(t.outputs[k].terms[m].coefficient ==
            Approx(d3.outputs[k].terms[m].coefficient).epsilon(1e-12).margin(1e-15));
    }
  }
}

TEST_CASE("ghost culling: energy estimates, threshold, report", "[paths][passes]") {
  LensSystem lens = tessar();
  Scene scene;
  const ExpansionSetup s = make_setup(lens, scene, 3);
  const auto systems = expand_all(lens, s);
  const CullResult all = cull_ghosts(systems, lens.sensor, 0.0);
  CHECK(all.kept.size() == systems.size());
  REQUIRE(all.estimates.size() == 21);
  double lo = 1, hi = 0;
  for (const GhostEnergy& g : all.estimates) {
    INFO(g.name << " T " << g.transmittance << " footprint " << g.footprint_mm2 << " on sensor " << g.on_sensor);
    // Two uncoated reflections: T between 0.2 % and 1 % squared, times the transmissions.
    CHECK(g.transmittance > 1e-7);
    CHECK(g.transmittance < 1e-2);
    CHECK(g.on_sensor > 0);
    CHECK(g.on_sensor <= 1);
    CHECK(g.energy == Approx(g.transmittance * g.on_sensor));
    lo = std::min(lo, g.energy);
    hi = std::max(hi, g.energy);
  }
  const double threshold = std::sqrt(lo * hi);
  const CullResult some = cull_ghosts(systems, lens.sensor, threshold);
  CHECK(!some.dropped.empty());
  CHECK(some.kept.size() + some.dropped.size() == systems.size());
  CHECK(some.kept.front() == 0); // the image path is never culled
  for (const GhostEnergy& g : some.dropped) CHECK(g.energy < threshold);
  for (size_t k : some.kept)
    if (k > 0) CHECK(estimate_energy(systems[k], lens.sensor).energy >= threshold);

  // Coating the air-glass surfaces (1, 3, 5, 6, 8): a ghost reflecting at a coated surface gets
  // darker; one reflecting only at the cemented surfaces 2 and 7 gets brighter (the coated
  // surfaces transmit more).
  const std::vector<int> coated_surfaces = {0, 2, 4, 5, 7};
  for (int k : coated_surfaces) lens.surfaces[size_t(k)].coating.present = true;
  const auto coated = expand_all(lens, make_setup(lens, scene, 3));
  const CullResult c = cull_ghosts(coated, lens.sensor, 0.0);
  const auto ghosts = enumerate_paths(lens, Scene{}, {});
  for (size_t g = 0; g < c.estimates.size(); ++g) {
    const LightPath& p = ghosts[g + 1];
    REQUIRE(p.path.name == c.estimates[g].name);
    auto is_coated = [&](int k) {
      return std::find(coated_surfaces.begin(), coated_surfaces.end(), k) != coated_surfaces.end();
    };
    INFO(c.estimates[g].name << ": " << all.estimates[g].transmittance << " -> " << c.estimates[g].transmittance);
    if (is_coated(p.first) || is_coated(p.second))
      CHECK(c.estimates[g].transmittance < 0.5 * all.estimates[g].transmittance);
    else CHECK(c.estimates[g].transmittance > all.estimates[g].transmittance);
  }
}

TEST_CASE("degree selection picks the lowest degree meeting the tolerance", "[paths][passes]") {
  const LensSystem lens = tessar();
  const ExpansionSetup s = make_setup(lens, Scene{}, 7);
  CHECK(sample_rays(s, 64, 0.3).size() == 64);
  PositionCriterion criterion;
  criterion.rays = 64;
  criterion.domain = 0.3;
  for (auto [i, j] : {std::pair{-1, -1}, std::pair{0, 7}, std::pair{1, 5}}) {
    const LightPath path = i < 0 ? image_path(lens, s.path_options) : ghost_path(lens, i, j, s.path_options);
    const poly::PolySystem sys = expand_path(path, s);
    for (double tolerance : {1e-2, 1e-3, 1e-4}) {
      criterion.tolerance_mm = tolerance;
      const DegreeChoice c = choose_degrees({path}, {sys}, s, criterion).front();
      INFO(path.path.name << " tolerance " << tolerance << ": degree " << c.degree << " over " << c.rays << " rays");
      CHECK(c.rays > 30); // steep ghosts lose some rays to total internal reflection
      REQUIRE(c.error.size() == 8);
      if (!c.met) {
        CHECK(c.degree == 7);
        for (int d = 1; d <= 7; ++d) CHECK(c.error[size_t(d)] > tolerance);
        continue;
      }
      CHECK(c.error[size_t(c.degree)] <= tolerance);
      for (int d = 1; d < c.degree; ++d) CHECK(c.error[size_t(d)] > tolerance);
    }
  }
}

TEST_CASE("the pipeline: culling, pruning, degree choice and unrequested outputs", "[paths][passes]") {
  LensFile file{tessar(), Scene{}, {}};
  file.scene.out_transmittance = false;
  file.scene.ghost_threshold = 2e-5;
  driver::Options o;
  o.scene.degree = 5;
  o.scene.tolerance = 1e-3;
  o.degree.chooser = driver::DegreeOptions::Chooser::tolerance;
  o.degree.criterion.tolerance_mm = 1e-2;
  o.degree.criterion.domain = 0.3;
  const driver::Compilation m = driver::compile(file, o);
  CHECK(!m.culled.empty());
  CHECK(m.paths.size() + m.culled.size() == 22);
  CHECK(m.paths.size() == m.systems.size());
  for (size_t k = 0; k < m.systems.size(); ++k) {
    CHECK(m.systems[k].name == m.paths[k].path.name);
    CHECK(output_index(m.systems[k], "T") < 0); // built for culling, not output
    CHECK(m.systems[k].degree == m.degrees[k].degree);
  }
  CHECK(m.pruning.terms_after < m.pruning.terms_before);
  const std::string report = driver::describe_report(m);
  CHECK_THAT(report, Catch::Contains("culled"));
  CHECK_THAT(report, Catch::Contains("degrees chosen:"));
  // One named path gives the same system as the shared expansion for that path.
  o.path = "ghost:2,6";
  const driver::Compilation one = driver::compile(file, o);
  REQUIRE(one.systems.size() == 1);
  for (size_t k = 0; k < m.systems.size(); ++k)
    if (m.systems[k].name == "ghost_2_6") CHECK(m.systems[k].total_terms() == one.systems[0].total_terms());
}

TEST_CASE("Jacobian outputs match central differences of the exact trace", "[paths][expand]") {
  const LensSystem lens = tessar();
  Scene scene;
  scene.out_jacobian = true;
  scene.out_sensor_direction = true;
  const ExpansionSetup s = make_setup(lens, scene, 7);
  const LightPath path = image_path(lens, s.path_options);
  const poly::PolySystem sys = expand_path(path, s);
  const int j0 = output_index(sys, "jac_x_x");
  REQUIRE(j0 >= 0);
  CHECK(sys.outputs[size_t(j0) + 7].name == "jac_y_dy");
  std::vector<double> out(sys.outputs.size());
  for (const auto& p : test::sample_inputs(s, 20, 0.1)) {
    const ExactOutputs e = exact_outputs(path, s, p.data());
    REQUIRE(e.status.ok());
    poly::evaluate(sys, p.data(), out.data());
    for (size_t k = size_t(j0); k < out.size(); ++k) {
      INFO(sys.outputs[k].name);
      CHECK(out[k] == Approx(e.values[k]).margin(1e-5 * (1 + std::abs(e.values[k]))));
    }
  }
}
