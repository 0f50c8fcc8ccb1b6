// Sparse selection under a FLOP budget (compiler/fit/select.h): orthogonal matching pursuit must
// recover a sparse polynomial exactly, never exceed the budget under cost_of, be deterministic
// for the same rays (and for a seed on a real lens), and refuse budgets that cannot hold the
// linear terms.
#include "compiler/fit/cost.h"
#include "compiler/fit/path_fit.h"
#include "compiler/fit/select.h"
#include "compiler/paths/expand.h"
#include "frontend/load.h"
#include "tests/fit/synthetic.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>

using namespace polyc;
using namespace polyc::fit;
using namespace polyc::fit::testing;

namespace {

poly::Exponents mono(int x, int y, int dx, int dy) {
  poly::Exponents e{};
  e[0] = x;
  e[1] = y;
  e[2] = dx;
  e[3] = dy;
  return e;
}

std::map<poly::Exponents, double> terms_of(const poly::Output& o) {
  std::map<poly::Exponents, double> m;
  for (const auto& t : o.terms) m[t.exponents] = t.coefficient;
  return m;
}

} // namespace

TEST_CASE("matching pursuit recovers a sparse high-degree polynomial exactly", "[fit][sparse]") {
  const poly::PolySystem model = synthetic_taylor(3);
  SampleSet s = synthetic_samples(4000, 21);
  // x_out = 2 x − 0.5 dx y² + 0.3 x⁵ dx² dy⁴ (degree 11); y_out = y + 0.2 y³ dx⁸ (degree 11).
  const std::map<poly::Exponents, double> want_x = {{mono(1, 0, 0, 0), 2.0},
                                                    {mono(0, 2, 1, 0), -0.5},
                                                    {mono(5, 0, 2, 4), 0.3}};
  const std::map<poly::Exponents, double> want_y = {{mono(0, 1, 0, 0), 1.0}, {mono(0, 3, 8, 0), 0.2}};
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double* p = s.input(i);
    s.values[2 * i] = 2 * p[0] - 0.5 * p[2] * p[1] * p[1] + 0.3 * std::pow(p[0], 5) * p[2] * p[2] * std::pow(p[3], 4);
    s.values[2 * i + 1] = p[1] + 0.2 * std::pow(p[1], 3) * std::pow(p[2], 8);
  }
  FitOptions o;
  SparseOptions sp;
  sp.degree = 11;
  sp.flop_budget = 400; // far more than the five terms need
  SparseReport rep;
  const poly::PolySystem r = select_sparse(model, s, o, sp, &rep);
  const auto got_x = terms_of(r.outputs[0]), got_y = terms_of(r.outputs[1]);
  // The pursuit stops once the residual is rounding noise: exactly the true terms.
  REQUIRE(got_x.size() == want_x.size());
  REQUIRE(got_y.size() == want_y.size());
  for (const auto& [e, c] : want_x) {
    REQUIRE(got_x.count(e));
    CHECK(got_x.at(e) == Approx(c).epsilon(1e-10));
  }
  for (const auto& [e, c] : want_y) {
    REQUIRE(got_y.count(e));
    CHECK(got_y.at(e) == Approx(c).epsilon(1e-10));
  }
  CHECK(r.degree == 11);
  CHECK(rep.relative_rms[0] < 1e-12);
  CHECK(rep.flops == cost_of(r).flops);
  CHECK(rep.flops <= sp.flop_budget);
  CHECK(rep.candidates == 2 * full_basis(4, 11, mirror_parity("x", synthetic_inputs())).size());
}

TEST_CASE("the sparse selection respects the FLOP budget and spends it", "[fit][sparse]") {
  const poly::PolySystem model = synthetic_taylor(5);
  const SampleSet training = synthetic_samples(4000, 22), test = synthetic_samples(4000, 23);
  FitOptions o;
  SparseOptions sp;
  sp.degree = 9;
  double previous = HUGE_VAL;
  for (std::size_t budget : {60, 200, 500}) {
    sp.flop_budget = budget;
    SparseReport rep;
    const poly::PolySystem r = select_sparse(model, training, o, sp, &rep);
    const std::size_t flops = cost_of(r).flops;
    CHECK(flops <= budget);
    CHECK(flops + 6 >= budget); // greedy fills the budget up to the last cheap term
    CHECK(rep.flops == flops);
    // More FLOPs, a better least-squares fit (on rays it was not chosen on, too).
    const double e = measure(r, test).find("x")->rms;
    CHECK(e < previous);
    previous = e;
  }
  // At the Taylor system's FLOPs the selection from degree 9 beats the least-squares fit of the
  // dense degree-5 basis (the same monomial budget spent on higher degrees where they pay).
  FitOptions lsq;
  lsq.norm = Norm::LeastSquares;
  const FitResult dense = fit_system(model, training, lsq);
  sp.flop_budget = cost_of(dense.system).flops;
  const poly::PolySystem r = select_sparse(model, training, o, sp);
  CHECK(cost_of(r).flops <= sp.flop_budget);
  CHECK(measure(r, test).position_rms < measure(dense.system, test).position_rms);
  // A cap on terms per output holds as well.
  sp.max_terms = 7;
  const poly::PolySystem capped = select_sparse(model, training, o, sp);
  CHECK(capped.outputs[0].terms.size() <= 7);
  CHECK(capped.outputs[1].terms.size() <= 7);
}

TEST_CASE("the sparse selection is deterministic and refuses impossible budgets", "[fit][sparse][errors]") {
  const poly::PolySystem model = synthetic_taylor(5);
  const SampleSet training = synthetic_samples(5000, 24);
  FitOptions o;
  SparseOptions sp;
  sp.degree = 9;
  sp.flop_budget = 250;
  const poly::PolySystem a = select_sparse(model, training, o, sp);
  o.threads = 2; // outputs compressed in parallel: the same result
  const poly::PolySystem b = select_sparse(model, training, o, sp);
  REQUIRE(a.outputs.size() == b.outputs.size());
  for (std::size_t k = 0; k < a.outputs.size(); ++k) {
    REQUIRE(a.outputs[k].terms.size() == b.outputs[k].terms.size());
    for (std::size_t t = 0; t < a.outputs[k].terms.size(); ++t) {
      CHECK(a.outputs[k].terms[t].exponents == b.outputs[k].terms[t].exponents);
      CHECK(a.outputs[k].terms[t].coefficient == b.outputs[k].terms[t].coefficient);
    }
  }
  // Normalization (2 per input) and x, dx for x_out, y, dy for y_out (2 FLOPs each): 16.
  CHECK(minimum_flops(model, o) == 16);
  sp.flop_budget = 15;
  CHECK_THROWS_WITH(select_sparse(model, training, o, sp),
                    Catch::Contains("budget of 15 FLOPs") && Catch::Contains("at least 16"));
  sp.flop_budget = 16;
  const poly::PolySystem least = select_sparse(model, training, o, sp);
  CHECK(cost_of(least).flops <= 16);
  sp.degree = 16;
  CHECK_THROWS_AS(select_sparse(model, training, o, sp), std::invalid_argument);
}

TEST_CASE("a sparse minimax fit of the tessar is deterministic for a seed and keeps its budget",
          "[fit][sparse][path]") {
  LensFile file = frontend::load_lens(std::string(POLYC_SOURCE_DIR) + "/lenses/brendel-tessar.lens");
  Scene scene = file.scene;
  scene.ghosts = false;
  const paths::ExpansionSetup setup = paths::make_setup(file.lens, scene, 3);
  const paths::LightPath path = paths::image_path(file.lens, setup.path_options);
  const poly::PolySystem taylor = paths::expand_path(path, setup);
  PathFitOptions po;
  po.training = po.test = 2500;
  po.pool = 10000;
  po.exchange.rounds = 3;
  po.sparse.degree = 7;
  po.sparse.flop_budget = cost_of(taylor).flops + 60;
  po.fit.threads = 2;
  const PathFit a = fit_path(path, setup, taylor, po);
  const PathFit b = fit_path(path, setup, taylor, po);
  CHECK(cost_of(a.fit.system).flops <= po.sparse.flop_budget);
  CHECK(a.fit.system.degree > 3);
  CHECK(a.fitted.position_max < a.taylor.position_max);
  REQUIRE(a.fit.system.outputs.size() == b.fit.system.outputs.size());
  for (std::size_t k = 0; k < a.fit.system.outputs.size(); ++k) {
    REQUIRE(a.fit.system.outputs[k].terms.size() == b.fit.system.outputs[k].terms.size());
    for (std::size_t t = 0; t < a.fit.system.outputs[k].terms.size(); ++t)
      CHECK(a.fit.system.outputs[k].terms[t].coefficient == b.fit.system.outputs[k].terms[t].coefficient);
  }
  CHECK(a.fitted.position_max == b.fitted.position_max);
  po.seed = 2; // another seed, other rays, another fit
  const PathFit c = fit_path(path, setup, taylor, po);
  CHECK(c.fitted.position_max != a.fitted.position_max);
}
