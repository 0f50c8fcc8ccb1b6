// Fitting real light paths: the Brendel tessar's image path sampled with the exact tracer over its
// whole plausible domain. The fitted polynomial must beat the Taylor polynomial of the same degree
// and basis, sampling and fitting must be deterministic for a seed, and degenerate domains must
// be reported.
#include "compiler/driver/driver.h"
#include "compiler/fit/cost.h"
#include "compiler/fit/path_fit.h"
#include "compiler/fit/path_lens.h"
#include "compiler/fit/rng.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>

using namespace polyc;
using namespace polyc::fit;

namespace {

struct Tessar {
  LensFile file;
  paths::ExpansionSetup setup;
  paths::LightPath path;
  poly::PolySystem taylor;
};

Tessar tessar(int degree, const std::string& parameterization = "pupil") {
  Tessar t;
  t.file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens");
  Scene scene = t.file.scene;
  scene.parameterization = parameterization;
  scene.ghosts = false;
  scene.out_stop_passes = true;
  scene.out_transmittance = false;
  t.setup = paths::make_setup(t.file.lens, scene, degree);
  t.path = paths::image_path(t.file.lens, t.setup.path_options);
  t.taylor = paths::expand_path(t.path, t.setup);
  return t;
}

} // namespace

TEST_CASE("sampled rays pass every semi-aperture and are deterministic for a seed", "[fit][path]") {
  const Tessar t = tessar(3);
  DomainOptions d;
  SamplingStats s1, s2;
  const SampleSet a = sample_path(t.path, t.setup, 3000, 5, d, &s1);
  d.threads = 2; // chunks have their own streams: the thread count changes nothing
  const SampleSet b = sample_path(t.path, t.setup, 3000, 5, d, &s2);
  REQUIRE(a.size() == 3000);
  CHECK(a.inputs == b.inputs);
  CHECK(a.values == b.values);
  CHECK(a.output_names == std::vector<std::string>{"x", "y", "stop1_x", "stop1_y"});
  CHECK(s1.vignetted > 0); // the margin beyond the pupil is cut by the stop
  CHECK(s1.accepted == 3000);
  const SampleSet c = sample_path(t.path, t.setup, 3000, 6, d);
  CHECK(a.inputs != c.inputs);
  // Every kept ray passes the stop (its recorded position inside the stop's semi-aperture).
  double stop_radius = 0;
  for (const auto& s : t.file.lens.surfaces)
    if (s.is_stop) stop_radius = s.semi_aperture;
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(std::hypot(a.value(i)[2], a.value(i)[3]) <= stop_radius);
}

TEST_CASE("on the tessar, fitted polynomials beat Taylor of the same degree over the whole domain", "[fit][path]") {
  for (int degree : {3, 5}) {
    const Tessar t = tessar(degree);
    PathFitOptions o;
    o.training = 8000;
    o.test = 8000;
    o.pool = 40000;
    o.seed = 3;
    o.fit.threads = 2;
    o.fit.norm = Norm::LeastSquares;
    const PathFit lsq = fit_path(t.path, t.setup, t.taylor, o);
    o.fit.norm = Norm::Minimax;
    const PathFit mm = fit_path(t.path, t.setup, t.taylor, o);
    INFO("degree " << degree << ": position max Taylor " << 1e3 * lsq.taylor.position_max << " um, lsq "
                   << 1e3 * lsq.fitted.position_max << " um, minimax " << 1e3 * mm.fitted.position_max << " um");
    // Measured (seed 3): degree 3: Taylor 526, lsq ~105, minimax ~60 um; degree 5: 226, ~18, ~8 um.
    CHECK(lsq.fitted.position_max < 0.3 * lsq.taylor.position_max);
    CHECK(mm.fitted.position_max < 0.2 * mm.taylor.position_max);
    CHECK(mm.fitted.position_max < lsq.fitted.position_max);
    CHECK(lsq.fitted.position_rms < lsq.taylor.position_rms);
    for (const char* out : {"x", "y", "stop1_x", "stop1_y"})
      CHECK(mm.fitted.find(out)->max_abs < mm.taylor.find(out)->max_abs);
    // The same monomials: no more FLOPs per ray than Taylor.
    CHECK(cost_of(mm.fit.system).flops <= cost_of(t.taylor).flops);
    for (std::size_t k = 0; k < t.taylor.outputs.size(); ++k)
      for (const poly::Term& term : mm.fit.system.outputs[k].terms) {
        bool in_taylor = false;
        for (const poly::Term& tt : t.taylor.outputs[k].terms) in_taylor |= tt.exponents == term.exponents;
        CHECK(in_taylor);
      }
    if (degree == 5) CHECK(mm.fitted.position_max < 15e-3); // mm
  }
}

TEST_CASE("a path fit is deterministic for a seed", "[fit][path]") {
  const Tessar t = tessar(3);
  PathFitOptions o;
  o.training = 3000;
  o.test = 1000;
  o.pool = 10000;
  o.seed = 9;
  const PathFit a = fit_path(t.path, t.setup, t.taylor, o);
  o.fit.threads = 2;
  o.domain.threads = 2;
  const PathFit b = fit_path(t.path, t.setup, t.taylor, o);
  for (std::size_t k = 0; k < a.fit.system.outputs.size(); ++k) {
    REQUIRE(a.fit.system.outputs[k].terms.size() == b.fit.system.outputs[k].terms.size());
    for (std::size_t j = 0; j < a.fit.system.outputs[k].terms.size(); ++j)
      CHECK(a.fit.system.outputs[k].terms[j].coefficient == b.fit.system.outputs[k].terms[j].coefficient);
  }
  CHECK(a.fitted.position_max == b.fitted.position_max);
}

TEST_CASE("ill-posed path fits are reported", "[fit][path][errors]") {
  const Tessar t = tessar(5);
  PathFitOptions o;
  o.test = 100;
  SECTION("too few rays") {
    o.training = 50;
    CHECK_THROWS_WITH(fit_path(t.path, t.setup, t.taylor, o), Catch::Contains("too few rays"));
  }
  SECTION("a field of zero size: the directions do not vary") {
    o.training = 2000;
    o.domain.field_scale = 0.0;
    CHECK_THROWS_WITH(fit_path(t.path, t.setup, t.taylor, o),
                      Catch::Contains("degenerate domain") && Catch::Contains("'dx'"));
  }
  SECTION("a domain that no ray passes") {
    o.training = 100;
    o.domain.position_margin = 0.0;
    o.domain.field_scale = 50.0; // directions far beyond grazing: every candidate fails
    o.domain.max_candidates = 20000;
    CHECK_THROWS_WITH(fit_path(t.path, t.setup, t.taylor, o), Catch::Contains("candidate rays pass"));
  }
}

TEST_CASE("every compiled path of a lens is fitted or measured, and reported", "[fit][path][lens]") {
  const LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens");
  driver::Options po;
  po.scene.degree = 3;
  const driver::Compilation model = driver::compile(file, po);
  REQUIRE(model.systems.size() > 3);
  std::vector<poly::PolySystem> systems(model.systems.begin(), model.systems.begin() + 3); // image + 2 ghosts
  LensFitOptions o;
  o.path.training = 2000;
  o.path.test = 2000;
  o.path.pool = 10000;
  o.ghosts = false;
  const std::vector<PathAccuracy> report = fit_lens_systems(file.lens, model.setup.scene, systems, o);
  REQUIRE(report.size() == 3);
  CHECK(report[0].path == "image");
  CHECK(report[0].fitted);
  CHECK(report[0].method == "minimax");
  CHECK(report[0].fitted_accuracy.position_max < 0.2 * report[0].taylor.position_max);
  CHECK(report[0].fitted_flops == report[0].taylor_flops);
  // The fitted system carries the fit's figures on the test rays.
  CHECK(systems[0].accuracy.method == "minimax");
  CHECK(systems[0].accuracy.max_error == report[0].fitted_accuracy.position_max);
  CHECK(systems[0].accuracy.rms_error == report[0].fitted_accuracy.position_rms);
  CHECK(systems[0].accuracy.rays == 2000);
  for (std::size_t k = 1; k < 3; ++k) { // ghosts measured, not fitted
    CHECK_FALSE(report[k].fitted);
    CHECK(report[k].taylor.samples == 2000);
    CHECK(report[k].taylor.position_max > 0);
    CHECK(systems[k].outputs[0].terms[0].coefficient == model.systems[k].outputs[0].terms[0].coefficient);
    CHECK(systems[k].accuracy.method == "taylor");
    CHECK(systems[k].accuracy.max_error == report[k].taylor.position_max);
    CHECK(systems[k].accuracy.rays == 2000);
  }
  const std::string text = format_accuracy(systems, report);
  CHECK_THAT(text, Catch::Contains("image") && Catch::Contains("minimax") && Catch::Contains("ghost_1_2") &&
                       Catch::Contains("tay_max"));
  CHECK_THAT(format_accuracy(systems), Catch::Contains("rays") && !Catch::Contains("tay_max"));

  std::vector<poly::PolySystem> bad = {model.systems[0]};
  bad[0].name = "ghost_1_99";
  CHECK_THROWS_AS(fit_lens_systems(file.lens, model.setup.scene, bad, o), std::invalid_argument);
  bad[0].name = "image";
  bad[0].inputs[0].scale *= 2;
  CHECK_THROWS_WITH(fit_lens_systems(file.lens, model.setup.scene, bad, o), Catch::Contains("inputs"));
}

TEST_CASE("measuring only: the Taylor systems carry their measured error", "[fit][path][lens]") {
  const LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens");
  driver::Options po;
  po.scene.degree = 3;
  const driver::Compilation model = driver::compile(file, po);
  std::vector<poly::PolySystem> systems(model.systems.begin(), model.systems.begin() + 2); // image, ghost_1_2
  REQUIRE(systems[0].name == "image");
  LensFitOptions o;
  o.fit = false;
  o.path.test = 3000;
  o.path.domain.threads = 1;
  SECTION("every path") {
    fit_lens_systems(file.lens, model.setup.scene, systems, o);
    const poly::Accuracy& a = systems[0].accuracy;
    CHECK(a.method == "taylor");
    CHECK(a.measured());
    CHECK(a.rays == 3000);
    // docs/fitting.md: degree-3 Taylor of the tessar's image path, 526 um at the rim of its
    // domain (100 000 rays); fewer rays see a little less of the rim.
    CHECK(a.max_error == Approx(0.526).margin(0.06));
    CHECK(a.rms_error == Approx(0.158).margin(0.02));
    CHECK(a.rms_error < a.max_error);
    CHECK(systems[1].accuracy.measured());
    // The coefficients are untouched.
    CHECK(systems[0].outputs[0].terms[0].coefficient == model.systems[0].outputs[0].terms[0].coefficient);
  }
  SECTION("ghosts left out, and a separate, smaller measurement") {
    PathFitOptions m = o.path;
    m.test = 500;
    o.measure = m;
    o.measure_ghosts = false;
    systems[1].accuracy = {"taylor", 1.0, 1.0, 5}; // stale figures are cleared
    const auto report = fit_lens_systems(file.lens, model.setup.scene, systems, o);
    CHECK(systems[0].accuracy.rays == 500);
    CHECK_FALSE(systems[1].accuracy.measured());
    CHECK(systems[1].accuracy.max_error < 0);
    CHECK(report[1].taylor.samples == 0);
    CHECK_THAT(format_accuracy(systems), Catch::Contains("ghost_1_2    taylor           -         -       -"));
  }
}

TEST_CASE("measuring has a bounded cost: a budget for all paths, an early stop per path", "[fit][path][budget]") {
  const LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens");
  driver::Options po;
  po.scene.degree = 3;
  const driver::Compilation model = driver::compile(file, po);
  LensFitOptions o;
  o.fit = false;
  o.path.test = 500;
  o.path.domain.max_candidates = 100000;
  o.path.domain.stop_early = true;
  auto run = [&](std::size_t budget, int threads) {
    std::vector<poly::PolySystem> systems = model.systems;
    LensFitOptions b = o;
    b.measure_budget = budget;
    b.path.domain.threads = threads;
    const auto report = fit_lens_systems(file.lens, model.setup.scene, systems, b);
    return std::make_pair(systems, report);
  };
  const auto [all, all_report] = run(0, 1);
  const MeasureSummary unlimited = summarize(all_report);
  REQUIRE(unlimited.paths == 22);
  CHECK(unlimited.over_budget == 0);
  CHECK(unlimited.measured + unlimited.too_few == 22);
  // A budget of a third of what the whole lens takes: the paths in front are measured as
  // without a budget until one would not fit in what is left; a later path is measured only if it
  // fits (with the same figures), else not; the same on 1 and 2 threads (candidates are counted
  // chunk by chunk, in order).
  const std::size_t budget = unlimited.candidates / 3;
  const auto [cut, cut_report] = run(budget, 1);
  const auto [cut2, cut2_report] = run(budget, 2);
  const MeasureSummary s = summarize(cut_report);
  CHECK(s.over_budget > 0);
  CHECK(s.measured < unlimited.measured);
  CHECK(s.candidates <= budget + 2048);
  std::size_t p = 0;
  for (; p < cut.size() && cut_report[p].unmeasured != PathAccuracy::Unmeasured::Budget; ++p) {
    INFO(cut[p].name);
    CHECK(cut[p].accuracy.measured() == all[p].accuracy.measured());
    if (cut[p].accuracy.measured()) CHECK(cut[p].accuracy.max_error == all[p].accuracy.max_error);
  }
  REQUIRE(p < cut.size());
  CHECK_FALSE(cut[p].accuracy.measured());
  for (; p < cut.size(); ++p) {
    INFO(cut[p].name);
    if (cut[p].accuracy.measured()) CHECK(cut[p].accuracy.max_error == all[p].accuracy.max_error);
    else CHECK(cut_report[p].unmeasured != PathAccuracy::Unmeasured::No);
  }
  for (std::size_t q = 0; q < cut.size(); ++q) {
    CHECK(cut[q].accuracy.measured() == cut2[q].accuracy.measured());
    CHECK(cut_report[q].candidates == cut2_report[q].candidates);
  }
  CHECK_THAT(format_summary(s, budget), Catch::Contains("beyond the measuring budget") &&
                                            Catch::Contains("of a budget of " + std::to_string(budget)));
}

TEST_CASE("sampling gives up early on a domain that passes no rays", "[fit][path][budget]") {
  Tessar t = tessar(3);
  // A stop of 1 um: practically nothing passes.
  for (Surface& s : t.file.lens.surfaces)
    if (s.is_stop) s.semi_aperture = 0.001;
  t.path = paths::image_path(t.file.lens, t.setup.path_options);
  DomainOptions d;
  d.max_candidates = 400000;
  SamplingStats stats;
  CHECK_THROWS_WITH(sample_path(t.path, t.setup, 2000, 1, d, &stats), Catch::Contains("candidate rays pass"));
  CHECK(stats.candidates >= 400000); // without the early stop: the whole cap
  d.stop_early = true;
  CHECK_THROWS_WITH(sample_path(t.path, t.setup, 2000, 1, d, &stats), Catch::Contains("stopped early"));
  CHECK(stats.candidates == 8 * 2048); // after 8 chunks
  CHECK(stats.accepted < 10);
}
