// Field-angle input coordinates (compiler/optics/field_map.h): the maps round trip, the Tps
// composition agrees with the double map, a fisheye's polynomial in them matches the exact tracer,
// every map samples the same rays, fits in them are deterministic, bad names are clear errors.
#include "compiler/codegen/codegen.h"
#include "compiler/driver/driver.h"
#include "compiler/fit/cost.h"
#include "compiler/fit/field_choice.h"
#include "compiler/fit/path_fit.h"
#include "compiler/fit/piecewise.h"
#include "compiler/fit/rng.h"
#include "compiler/fit/stop_plane.h"
#include "compiler/optics/field_map.h"
#include "compiler/poly/tps.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace polyc;
using optics::FieldMap;

namespace {

const FieldMap kMaps[] = {FieldMap::Cosines, FieldMap::Equidistant, FieldMap::Stereographic, FieldMap::Equisolid};

struct Fisheye {
  LensFile file;
  paths::ExpansionSetup setup;
  paths::LightPath path;
  poly::PolySystem taylor;
};

Fisheye fisheye(int degree, const std::string& map) {
  Fisheye f;
  f.file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/fisheye-ii.lens");
  Scene scene = f.file.scene;
  scene.ghosts = false;
  scene.out_stop_passes = true; // the stop plane relabels rays by their stop pass
  scene.out_transmittance = false;
  scene.field_map = map;
  f.setup = paths::make_setup(f.file.lens, scene, degree);
  f.path = paths::image_path(f.file.lens, f.setup.path_options);
  f.taylor = paths::expand_path(f.path, f.setup);
  return f;
}

fit::PathFitOptions small_fit(std::size_t rays) {
  fit::PathFitOptions o;
  o.training = rays;
  o.test = rays;
  o.pool = 5 * rays;
  o.seed = 3;
  o.exchange.rounds = 3;
  return o;
}

} // namespace

TEST_CASE("field maps round trip direction -> coordinate -> direction", "[fit][field_map]") {
  for (FieldMap m : kMaps) {
    double worst = 0;
    for (int i = 0; i <= 200; ++i)
      for (int k = 0; k < 16; ++k) {
        const double theta = 1.5706 * i / 200.0, phi = 2 * M_PI * k / 16.0 + 0.1;
        const double dx = std::sin(theta) * std::cos(phi), dy = std::sin(theta) * std::sin(phi);
        double a = 0, b = 0, rx = 0, ry = 0;
        optics::field_of_direction(m, dx, dy, a, b);
        REQUIRE(optics::direction_of_field_checked(m, a, b, rx, ry));
        worst = std::max({worst, std::abs(rx - dx), std::abs(ry - dy)});
        // The radial map itself: |(a, b)| = g(θ).
        const double g = m == FieldMap::Cosines         ? std::sin(theta)
                         : m == FieldMap::Equidistant   ? theta
                         : m == FieldMap::Stereographic ? 2 * std::tan(theta / 2)
                                                        : 2 * std::sin(theta / 2);
        CHECK(std::hypot(a, b) == Approx(g).margin(1e-13));
        // The host's conversion in polyc.h gives the same coordinates.
        double ha = 0, hb = 0;
        REQUIRE(polyc_field_coordinates(optics::field_input_name(m, 'x'), dx, dy, &ha, &hb) == 1);
        CHECK(ha == Approx(a).margin(1e-15));
        CHECK(hb == Approx(b).margin(1e-15));
      }
    INFO(optics::field_map_name(m));
    CHECK(worst < 1e-12);
  }
  double a = 7, b = 7;
  CHECK(polyc_field_coordinates("lambda", 0.1, 0.2, &a, &b) == 0);
  CHECK(a == 7);
  // Beyond 90° a field coordinate is no forward ray.
  double dx = 0, dy = 0;
  CHECK_FALSE(optics::direction_of_field_checked(FieldMap::Stereographic, 2.01, 0.0, dx, dy));
  CHECK(std::isnan(dx));
}

TEST_CASE("the Tps composition of a field map is the Taylor series of the double map", "[fit][field_map]") {
  for (FieldMap m : {FieldMap::Equidistant, FieldMap::Stereographic, FieldMap::Equisolid}) {
    const auto table = poly::MonomialTable::get(2, 15);
    const poly::Tps a = poly::Tps::variable(table, 0), b = poly::Tps::variable(table, 1);
    poly::Tps dx, dy;
    optics::direction_of_field(m, a, b, dx, dy);
    for (double r : {0.05, 0.2}) {
      const double pa = r * 0.6, pb = r * 0.8;
      double ex = 0, ey = 0;
      optics::direction_of_field(m, pa, pb, ex, ey);
      // Degree 15 truncation of an analytic map at |(a, b)| = 0.2 (radius of convergence ≥ 2).
      INFO(optics::field_map_name(m) << " at rho " << r);
      const double point[2] = {pa, pb};
      CHECK(dx.evaluate(point) == Approx(ex).margin(1e-13));
      CHECK(dy.evaluate(point) == Approx(ey).margin(1e-13));
    }
  }
}

TEST_CASE("a fisheye's expansion in field coordinates matches the exact tracer near the axis", "[fit][field_map]") {
  // Rays within a tenth of the field and a fifth of the pupil, where Taylor converges: the
  // composed series must be as good as the cosines' expansion there.
  double cosines = 0;
  for (const char* map : {"cosines", "stereographic", "equisolid", "equidistant"}) {
    const Fisheye f = fisheye(7, map);
    REQUIRE(f.taylor.inputs[2].name == optics::field_input_name(optics::parse_field_map(map), 'x'));
    fit::DomainOptions d;
    d.field_scale = 0.1;
    d.pupil_scale = 0.2;
    const fit::SampleSet s = fit::sample_path(f.path, f.setup, 400, 11, d);
    const fit::Accuracy acc = fit::measure(f.taylor, s);
    INFO(map << ": max " << 1e3 * acc.position_max << " um");
    CHECK(acc.position_max < 1e-4); // 0.1 µm
    if (std::string(map) == "cosines") cosines = acc.position_max;
    else CHECK(acc.position_max < 3 * cosines + 1e-6);
  }
}

TEST_CASE("every field map samples the same domain of rays", "[fit][field_map]") {
  const Fisheye f = fisheye(3, "stereographic"), c = fisheye(3, "cosines");
  const fit::SampleSet s = fit::sample_path(f.path, f.setup, 4000, 5, {});
  const fit::SampleSet sc = fit::sample_path(c.path, c.setup, 4000, 5, {});
  REQUIRE(s.size() == 4000);
  double widest = 0, widest_cosines = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    double dx = 0, dy = 0;
    REQUIRE(optics::direction_of_field_checked(FieldMap::Stereographic, s.input(i)[2], s.input(i)[3], dx, dy));
    CHECK(std::abs(dx) <= f.setup.plane.max_dx);
    CHECK(std::abs(dy) <= f.setup.plane.max_dy);
    widest = std::max(widest, std::hypot(dx, dy));
    widest_cosines = std::max(widest_cosines, std::hypot(sc.input(i)[2], sc.input(i)[3]));
  }
  // The plausible field of fisheye-ii on its 36 x 24 frame reaches about 60° off axis in both.
  CHECK(widest == Approx(widest_cosines).epsilon(0.02));
  CHECK(widest > 0.85);
}

TEST_CASE("stop-plane fits in field coordinates beat the entrance pupil's on a fisheye, deterministically",
          "[fit][field_map]") {
  // Degree 5 minimax fits of fisheye-ii's image path on small sets (seconds): today's inputs
  // (entrance pupil, cosines) against the stop plane with equisolid field coordinates.
  fit::PathFitOptions o = small_fit(3000);
  const Fisheye pupil = fisheye(5, "cosines"), equisolid = fisheye(5, "equisolid");
  const fit::PathFit fp = fit::fit_path(pupil.path, pupil.setup, pupil.taylor, o);
  o.stop_plane = true;
  const fit::PathFit fs = fit::fit_path(equisolid.path, equisolid.setup, equisolid.taylor, o);
  INFO("pupil, cosines " << 1e3 * fp.fitted.position_max << " um; stop, equisolid " << 1e3 * fs.fitted.position_max
                         << " um");
  CHECK(fs.fit.system.inputs[0].name == POLYC_INPUT_STOP_X);
  CHECK(fs.fit.system.inputs[2].name == POLYC_INPUT_EQUISOLID_X);
  CHECK(fs.fitted.samples == fp.fitted.samples);
  CHECK(fs.fitted.position_max < 0.25 * fp.fitted.position_max);
  CHECK(fs.fitted.position_max < 0.010); // 10 µm at degree 5 over the whole plausible domain
  const fit::PathFit again = fit::fit_path(equisolid.path, equisolid.setup, equisolid.taylor, o);
  for (std::size_t k = 0; k < fs.fit.system.outputs.size(); ++k) {
    REQUIRE(fs.fit.system.outputs[k].terms.size() == again.fit.system.outputs[k].terms.size());
    for (std::size_t t = 0; t < fs.fit.system.outputs[k].terms.size(); ++t)
      CHECK(fs.fit.system.outputs[k].terms[t].coefficient == again.fit.system.outputs[k].terms[t].coefficient);
  }
}

TEST_CASE("a sparse fit on the stop plane keeps the stop inputs and its FLOP budget", "[fit][field_map][sparse]") {
  // fit_path selects terms, then refits them, on either plane: fisheye-ii, equisolid, 600 FLOPs
  // per ray chosen from degree 9, against the dense degree-5 stop-plane fit on the same rays.
  fit::PathFitOptions o = small_fit(3000);
  o.stop_plane = true;
  const Fisheye f = fisheye(5, "equisolid");
  const fit::PathFit dense = fit::fit_path(f.path, f.setup, f.taylor, o);
  o.sparse.flop_budget = 600;
  o.sparse.degree = 9;
  const fit::PathFit sparse = fit::fit_path(f.path, f.setup, f.taylor, o);
  INFO("dense degree 5 " << 1e3 * dense.fitted.position_max << " um at " << fit::cost_of(dense.fit.system).flops
                         << " FLOPs; sparse " << 1e3 * sparse.fitted.position_max << " um at "
                         << fit::cost_of(sparse.fit.system).flops << " FLOPs");
  CHECK(sparse.fit.system.inputs[0].name == POLYC_INPUT_STOP_X);
  CHECK(fit::cost_of(sparse.fit.system).flops <= 600);
  for (const poly::Output& out : sparse.fit.system.outputs)
    if (out.name == names::stop_output(1, 'x') || out.name == names::stop_output(1, 'y'))
      CHECK(out.terms.size() == 1); // the first stop pass is the input itself
  CHECK(sparse.fitted.samples == dense.fitted.samples);
  CHECK(sparse.fitted.position_max < 0.25 * dense.fitted.position_max); // measured 0.46 vs 4.1 µm
  CHECK(sparse.fitted.position_max < 0.002);
}

TEST_CASE("bad field maps are clear errors", "[fit][field_map]") {
  CHECK_THROWS_WITH(optics::parse_field_map("fishy"),
                    Catch::Contains("unknown field map 'fishy'") && Catch::Contains("stereographic"));
  LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/fisheye-ii.lens");
  driver::SceneOverrides o;
  o.field_map = "polar";
  CHECK_THROWS_WITH(driver::resolve_scene(file, o), Catch::Contains("unknown field map 'polar'"));
  optics::ExpansionSpace space;
  space.field_map = FieldMap::Stereographic;
  space.centre.dx = 0.1;
  CHECK_THROWS_WITH(optics::ray_variables(space), Catch::Contains("on the axis"));
}

TEST_CASE("field rings on a fisheye: the pieces agree at their boundaries", "[fit][field_map][piecewise]") {
  // fisheye-ii, stop plane and equisolid coordinates, degree 3, three rings of the field radius.
  const Fisheye f = fisheye(3, "equisolid");
  const fit::SampleSet training = fit::at_stop_plane(fit::sample_path(f.path, f.setup, 4000, 21, {}));
  const fit::SampleSet test = fit::at_stop_plane(fit::sample_path(f.path, f.setup, 8000, 22, {}));
  const poly::PolySystem model = fit::stop_plane_model(f.taylor, 9.0);
  fit::FitOptions o;
  o.basis = fit::BasisChoice::Symmetric;
  o.degree = 3;
  o.warm_start = false;
  o.outputs = {POLYC_OUTPUT_X, POLYC_OUTPUT_Y};
  fit::PiecewiseOptions po;
  po.pieces = 3;
  po.split = fit::SplitBy::Field;
  const fit::PiecewiseFit pw = fit::fit_piecewise(model, training, {}, o, po);
  REQUIRE(pw.system.u_input == 2);
  const fit::Accuracy acc = fit::measure(pw.system, test);
  const std::vector<fit::BoundaryJump> jumps = fit::boundary_jumps(pw.system, test);
  REQUIRE(jumps.size() == 2);
  for (const fit::BoundaryJump& j : jumps) {
    INFO("boundary " << j.rho << ": jump " << 1e3 * j.max_jump << " um on " << j.samples << " rays, max error "
                     << 1e3 * acc.position_max << " um");
    CHECK(j.samples > 50);
    // Both pieces are within the fit's error of the exact map there, so they differ by at most
    // twice it; the overlap keeps them closer.
    CHECK(j.max_jump < 2 * acc.position_max);
    CHECK(j.max_jump > 0);
  }
}

TEST_CASE("a JIT-compiled stop-plane, equisolid fit takes the host's coordinates", "[fit][field_map][jit]") {
  // The fitted system through the code generator (double): a host converts each ray's direction
  // cosines with polyc_field_coordinates (the descriptor's input name says which map) and feeds
  // its stop position; the module lands within the fit's measured error of the exact tracer.
  fit::PathFitOptions o = small_fit(3000);
  o.stop_plane = true;
  const Fisheye f = fisheye(5, "equisolid");
  const fit::PathFit fs = fit::fit_path(f.path, f.setup, f.taylor, o);
  codegen::Options co;
  co.precision = codegen::Precision::f64;
  const std::vector<poly::PolySystem> systems{fs.fit.system};
  const runtime::Module m = codegen::compile_jit(systems, co);
  const polyc_path& p = m.paths()[0];
  REQUIRE(std::string(p.inputs[0].name) == POLYC_INPUT_STOP_X);
  REQUIRE(std::string(p.inputs[2].name) == POLYC_INPUT_EQUISOLID_X);
  // Rays at the entrance pupil, as a renderer has them: direction cosines and the stop position.
  fit::DomainOptions d;
  const fit::SampleSet s = fit::sample_path(f.path, f.setup, 500, 77, d);
  const int sx = s.output_index("stop1_x"), sy = s.output_index("stop1_y");
  const std::size_t n = s.size();
  std::vector<double> in0(n), in1(n), in2(n), in3(n), ex(n), ey(n);
  for (std::size_t i = 0; i < n; ++i) {
    double dx = 0, dy = 0;
    optics::direction_of_field(FieldMap::Equisolid, s.input(i)[2], s.input(i)[3], dx, dy); // sampled as equisolid
    in0[i] = s.value(i)[sx];
    in1[i] = s.value(i)[sy];
    REQUIRE(polyc_field_coordinates(p.inputs[2].name, dx, dy, &in2[i], &in3[i]) == 1);
    CHECK(in2[i] == Approx(s.input(i)[2]).margin(1e-12));
  }
  std::vector<std::vector<double>> out(p.num_outputs, std::vector<double>(n));
  std::vector<const void*> inputs{in0.data(), in1.data(), in2.data(), in3.data()};
  std::vector<void*> outputs;
  for (auto& v : out) outputs.push_back(v.data());
  polyc_eval(&p, inputs.data(), outputs.data(), n);
  const int ox = polyc_find_output(&p, POLYC_OUTPUT_X), oy = polyc_find_output(&p, POLYC_OUTPUT_Y);
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, std::hypot(out[ox][i] - s.value(i)[0], out[oy][i] - s.value(i)[1]));
  INFO("JIT worst " << 1e3 * worst << " um, fit's measured max " << 1e3 * fs.fitted.position_max << " um");
  CHECK(worst < 1.5 * fs.fitted.position_max);
  CHECK(worst < 0.010);
}

TEST_CASE("field map auto keeps the map whose small fit measures best, deterministically", "[fit][field_map]") {
  LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/fisheye-ii.lens");
  Scene scene = file.scene;
  fit::PathFitOptions o;
  o.seed = 4;
  o.stop_plane = true;
  const fit::FieldMapChoice a = fit::choose_field_map(file.lens, scene, 5, o, 1500);
  const fit::FieldMapChoice b = fit::choose_field_map(file.lens, scene, 5, o, 1500);
  REQUIRE(a.trials.size() == 4);
  double best = HUGE_VAL;
  for (std::size_t k = 0; k < 4; ++k) {
    REQUIRE(a.trials[k].ok);
    CHECK(a.trials[k].max_error == b.trials[k].max_error);
    best = std::min(best, a.trials[k].max_error);
  }
  CHECK(a.map == b.map);
  // On the stop plane every field map beats the cosines on this fisheye (docs/fitting.md).
  CHECK(a.map != "cosines");
  for (const fit::FieldMapTrial& t : a.trials)
    if (t.map == a.map) CHECK(t.max_error == best);
  CHECK_THAT(fit::describe(a, 5, 1500), Catch::Contains("field map auto") && Catch::Contains("equisolid"));
}
