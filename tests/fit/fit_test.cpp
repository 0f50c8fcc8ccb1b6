// Fitting on known functions: Chebyshev's minimax values, exact recovery of polynomials, a
// synthetic lens-like map where the fit must beat the Taylor expansion of the same degree over
// the whole box, determinism for a seed, term selection, and clear errors for ill-posed fits.
#include "compiler/fit/accuracy.h"
#include "compiler/fit/cost.h"
#include "compiler/fit/fit.h"
#include "compiler/fit/piecewise.h"
#include "tests/fit/synthetic.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace polyc;
using namespace polyc::fit;
using polyc::fit::testing::synthetic_samples;
using polyc::fit::testing::synthetic_taylor;

namespace {

// A one-variable model "f(u)" with the monomials u^0..u^degree (coefficients 0) and samples of
// `f` on a uniform grid of [-1, 1].
template <class F> std::pair<poly::PolySystem, SampleSet> one_variable(int degree, int points, F f) {
  poly::PolySystem model;
  model.name = "1d";
  model.inputs = {{"u", 0.0, 1.0}};
  model.degree = degree;
  poly::Output out{"f", {}};
  for (int k = 0; k <= degree; ++k) {
    poly::Term t;
    t.exponents[0] = std::uint8_t(k);
    t.coefficient = 1e-300; // a nonzero placeholder so that the pattern has the term
    out.terms.push_back(t);
  }
  model.outputs = {out};
  SampleSet s;
  s.input_names = {"u"};
  s.output_names = {"f"};
  for (int i = 0; i < points; ++i) {
    const double u = -1.0 + 2.0 * i / (points - 1);
    const double v = f(u);
    s.append(&u, &v);
  }
  return {model, s};
}

double coefficient(const poly::Output& o, int power) {
  for (const auto& t : o.terms)
    if (t.exponents[0] == power) return t.coefficient;
  return 0.0;
}

FitOptions options(Norm norm) {
  FitOptions o;
  o.norm = norm;
  return o;
}

} // namespace

TEST_CASE("u^4 by cubics: least squares and minimax reach the textbook errors", "[fit][minimax]") {
  auto [model, samples] = one_variable(3, 20001, [](double u) { return u * u * u * u; });
  // L2 on [-1, 1]: u^4 − (its Legendre projection) = (8/35) P_4, max 8/35 at u = ±1.
  const FitResult lsq = fit_system(model, samples, options(Norm::LeastSquares));
  CHECK(lsq.outputs[0].train_max == Approx(8.0 / 35.0).epsilon(2e-3));
  CHECK(coefficient(lsq.system.outputs[0], 2) == Approx(6.0 / 7.0).epsilon(1e-3));
  // Minimax: u^4 − T_4(u)/8 = u² − 1/8 equioscillates with error 1/8 (Chebyshev).
  // The L_p continuation stops at p_max = 64: within 2 % of the minimax error (at most a factor
  // m^(1/p) = 1.17 in theory); Lawson's bound certifies how close it is.
  const FitResult mm = fit_system(model, samples, options(Norm::Minimax));
  CHECK(mm.outputs[0].train_max == Approx(0.125).epsilon(0.02));
  CHECK(mm.outputs[0].train_max >= 0.125 * (1 - 1e-9));
  CHECK(mm.outputs[0].lower_bound <= mm.outputs[0].train_max);
  CHECK(mm.outputs[0].lower_bound > 0.9 * 0.125);
  FitOptions high = options(Norm::Minimax);
  high.p_max = 512;
  high.max_iterations = 200;
  CHECK(fit_system(model, samples, high).outputs[0].train_max == Approx(0.125).epsilon(0.005));
  FitOptions lawson = options(Norm::Minimax);
  lawson.minimax = MinimaxMethod::Lawson;
  lawson.max_iterations = 200;
  CHECK(fit_system(model, samples, lawson).outputs[0].train_max == Approx(0.125).epsilon(0.01));
  CHECK(coefficient(mm.system.outputs[0], 2) == Approx(1.0).epsilon(0.02));
  CHECK(coefficient(mm.system.outputs[0], 0) == Approx(-0.125).epsilon(0.03));
  CHECK(std::abs(coefficient(mm.system.outputs[0], 1)) < 1e-3);
}

TEST_CASE("a polynomial inside the basis is recovered to rounding, in either basis functions", "[fit]") {
  const poly::PolySystem taylor = synthetic_taylor(5);
  SampleSet samples = synthetic_samples(3000, 11);
  // Replace the exact values by the degree-5 Taylor polynomial itself.
  for (std::size_t i = 0; i < samples.size(); ++i) poly::evaluate(taylor, samples.input(i), &samples.values[2 * i]);
  for (BasisFunctions functions : {BasisFunctions::Monomial, BasisFunctions::Legendre}) {
    FitOptions o = options(Norm::LeastSquares);
    o.functions = functions;
    o.warm_start = false; // fit the values, not the (zero) correction
    const FitResult r = fit_system(taylor, samples, o);
    for (std::size_t k = 0; k < 2; ++k) {
      REQUIRE(r.system.outputs[k].terms.size() == taylor.outputs[k].terms.size());
      for (std::size_t t = 0; t < taylor.outputs[k].terms.size(); ++t) {
        CHECK(r.system.outputs[k].terms[t].exponents == taylor.outputs[k].terms[t].exponents);
        CHECK(r.system.outputs[k].terms[t].coefficient == Approx(taylor.outputs[k].terms[t].coefficient).margin(1e-10));
      }
      CHECK(r.outputs[k].train_max < 1e-12);
    }
  }
}

TEST_CASE("fitted polynomials beat the Taylor expansion of the same degree over the domain", "[fit]") {
  const SampleSet training = synthetic_samples(20000, 1);
  const SampleSet test = synthetic_samples(20000, 2);
  double previous_minimax = HUGE_VAL;
  for (int degree : {3, 5, 7}) {
    const poly::PolySystem taylor = synthetic_taylor(degree);
    const Accuracy at = measure(taylor, test);
    FitOptions o = options(Norm::LeastSquares);
    o.threads = 2;
    const FitResult lsq = fit_system(taylor, training, o);
    const Accuracy al = measure(lsq.system, test);
    o.norm = Norm::Minimax;
    const FitResult mm = fit_system(taylor, training, o);
    const Accuracy am = measure(mm.system, test);
    INFO("degree " << degree << ": max/rms Taylor " << at.position_max << "/" << at.position_rms << ", lsq "
                   << al.position_max << "/" << al.position_rms << ", minimax " << am.position_max << "/"
                   << am.position_rms);
    // Same pattern as the Taylor polynomial: no extra terms, hence no extra FLOPs.
    for (std::size_t k = 0; k < 2; ++k) CHECK(mm.system.outputs[k].terms.size() <= taylor.outputs[k].terms.size());
    // Least squares wins by far in RMS, minimax in the maximum (the Taylor error sits in the
    // corners of the box, where the map's singularity is closest).
    CHECK(al.position_rms < 0.5 * at.position_rms);
    CHECK(al.position_max < at.position_max);
    CHECK(am.position_max < 0.5 * at.position_max);
    CHECK(am.position_max < al.position_max);
    CHECK(al.find("x")->rms < am.find("x")->rms * 1.0001); // each wins in its own norm
    CHECK(am.position_max < previous_minimax);
    previous_minimax = am.position_max;
  }
}

TEST_CASE("fitting is deterministic for a seed", "[fit]") {
  const poly::PolySystem taylor = synthetic_taylor(5);
  FitOptions o = options(Norm::Minimax);
  const FitResult a = fit_system(taylor, synthetic_samples(5000, 77), o);
  o.threads = 2; // the threads split outputs, never the arithmetic of one
  const FitResult b = fit_system(taylor, synthetic_samples(5000, 77), o);
  const FitResult c = fit_system(taylor, synthetic_samples(5000, 78), o);
  bool differs = false;
  for (std::size_t k = 0; k < 2; ++k) {
    REQUIRE(a.system.outputs[k].terms.size() == b.system.outputs[k].terms.size());
    for (std::size_t t = 0; t < a.system.outputs[k].terms.size(); ++t) {
      CHECK(a.system.outputs[k].terms[t].coefficient == b.system.outputs[k].terms[t].coefficient);
      differs |= a.system.outputs[k].terms[t].coefficient != c.system.outputs[k].terms[t].coefficient;
    }
  }
  CHECK(differs);
}

TEST_CASE("the symmetric basis may go beyond the model's degree", "[fit]") {
  const poly::PolySystem taylor = synthetic_taylor(5);
  FitOptions o = options(Norm::LeastSquares);
  o.basis = BasisChoice::Symmetric;
  o.degree = 7;
  const FitResult r = fit_system(taylor, synthetic_samples(20000, 5), o);
  CHECK(r.system.degree == 7);
  CHECK(r.outputs[0].basis_size == 100);
  const FitResult r5 = fit_system(taylor, synthetic_samples(20000, 5), options(Norm::LeastSquares));
  const SampleSet test = synthetic_samples(10000, 6);
  CHECK(measure(r.system, test).position_max < measure(r5.system, test).position_max);
}

TEST_CASE("term selection finds a sparse polynomial and respects the budget", "[fit][select]") {
  const poly::PolySystem taylor = synthetic_taylor(5);
  SampleSet samples = synthetic_samples(4000, 13);
  // x_out = 2 x − 0.5 dx y² + 0.25 x³ dy² (three terms of the 40-term x basis); y_out = y.
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double* p = samples.input(i);
    samples.values[2 * i] = 2 * p[0] - 0.5 * p[2] * p[1] * p[1] + 0.25 * p[0] * p[0] * p[0] * p[3] * p[3];
    samples.values[2 * i + 1] = p[1];
  }
  FitOptions o = options(Norm::LeastSquares);
  o.term_budget = 3;
  o.outputs = {"x"};
  const FitResult r = fit_system(taylor, samples, o);
  const poly::Output& x = r.system.outputs[0];
  REQUIRE(x.terms.size() == 3);
  CHECK(x.terms[0].coefficient == Approx(2.0));
  CHECK(x.terms[1].coefficient == Approx(-0.5));
  CHECK(x.terms[2].coefficient == Approx(0.25));
  CHECK(r.outputs[0].train_max < 1e-12);
  CHECK_FALSE(r.outputs[1].fitted); // y kept the model's terms
  CHECK(r.system.outputs[1].terms.size() == taylor.outputs[1].terms.size());

  // On the real map the error grows as the budget shrinks, and never beats the full basis.
  const SampleSet training = synthetic_samples(10000, 14), test = synthetic_samples(10000, 15);
  o.outputs = {};
  double previous = 0;
  for (std::size_t budget : {40, 20, 10}) {
    o.term_budget = budget;
    const FitResult f = fit_system(taylor, training, o);
    CHECK(f.system.outputs[0].terms.size() <= budget);
    const double e = measure(f.system, test).find("x")->rms;
    CHECK(e >= previous * 0.999);
    previous = e;
  }
}

TEST_CASE("ill-posed fits give a clear error instead of coefficients", "[fit][errors]") {
  const poly::PolySystem taylor = synthetic_taylor(5);
  const FitOptions o = options(Norm::Minimax);
  SECTION("too few rays") {
    CHECK_THROWS_WITH(fit_system(taylor, synthetic_samples(60, 1), o),
                      Catch::Contains("too few rays") && Catch::Contains("40 coefficients"));
  }
  SECTION("an input that does not vary") {
    SampleSet s = synthetic_samples(2000, 1);
    for (std::size_t i = 0; i < s.size(); ++i) s.inputs[4 * i + 2] = 0.0;
    CHECK_THROWS_WITH(fit_system(taylor, s, o), Catch::Contains("degenerate domain") && Catch::Contains("'dx'"));
  }
  SECTION("a rank-deficient domain: dx = x on every ray") {
    SampleSet s = synthetic_samples(2000, 1);
    for (std::size_t i = 0; i < s.size(); ++i) s.inputs[4 * i + 2] = s.inputs[4 * i + 0];
    CHECK_THROWS_WITH(fit_system(taylor, s, o), Catch::Contains("rank-deficient"));
  }
  SECTION("non-finite exact values") {
    SampleSet s = synthetic_samples(2000, 1);
    s.values[10] = std::nan("");
    CHECK_THROWS_WITH(fit_system(taylor, s, o), Catch::Contains("not finite"));
  }
  SECTION("mismatched inputs") {
    SampleSet s = synthetic_samples(2000, 1);
    s.input_names[3] = "lambda";
    CHECK_THROWS_AS(fit_system(taylor, s, o), std::invalid_argument);
  }
  SECTION("an unknown output") {
    FitOptions bad = o;
    bad.outputs = {"T"};
    CHECK_THROWS_AS(fit_system(taylor, synthetic_samples(2000, 1), bad), std::invalid_argument);
  }
}

TEST_CASE("the exchange with a pool brings the maximum over unseen rays down to the training maximum",
          "[fit][exchange]") {
  const poly::PolySystem taylor = synthetic_taylor(5);
  const SampleSet training = synthetic_samples(2000, 21), pool = synthetic_samples(60000, 22),
                  test = synthetic_samples(60000, 23);
  const FitOptions o = options(Norm::Minimax);
  const FitResult plain = fit_system(taylor, training, o);
  ExchangeOptions xo;
  xo.rounds = 8;
  ExchangeReport report;
  const FitResult exchanged = fit_exchange(taylor, training, pool, o, xo, &report);
  const double plain_test = measure(plain.system, test).position_max;
  const double exchanged_test = measure(exchanged.system, test).position_max;
  INFO("test max: plain " << plain_test << ", exchange " << exchanged_test << " after " << report.rounds << " rounds, "
                          << report.added << " rays added");
  CHECK(report.rounds >= 1);
  CHECK(report.added > 0);
  REQUIRE(report.pool_max.size() >= 2);
  CHECK(report.pool_max.front() > 1.02); // a small training set leaves the pool worse off
  CHECK(report.pool_max.back() < report.pool_max.front());
  CHECK(exchanged_test < plain_test);
  // Least squares does not exchange (adding the worst rays would bias it).
  ExchangeReport none;
  fit_exchange(taylor, training, pool, options(Norm::LeastSquares), xo, &none);
  CHECK(none.rounds == 0);
}

TEST_CASE("piecewise rings beat one polynomial of the same degree and keep its monomials", "[fit][piecewise]") {
  const poly::PolySystem taylor = synthetic_taylor(3);
  const SampleSet training = synthetic_samples(20000, 31), test = synthetic_samples(20000, 32);
  FitOptions o = options(Norm::Minimax);
  const double single = measure(fit_system(taylor, training, o).system, test).position_max;
  PiecewiseOptions po;
  po.pieces = 3;
  SampleSet empty_pool;
  empty_pool.input_names = training.input_names;
  empty_pool.output_names = training.output_names;
  const PiecewiseFit pw = fit_piecewise(taylor, training, empty_pool, o, po);
  REQUIRE(pw.system.pieces.size() == 3);
  REQUIRE(pw.system.breaks.size() == 2);
  CHECK(pw.system.breaks[0] < pw.system.breaks[1]);
  const double piecewise = measure(pw.system, test).position_max;
  INFO("single " << single << ", 3 rings " << piecewise);
  CHECK(piecewise <
        0.95 * single); // measured: 0.166 vs 0.188 (the corners of the box, where the error peaks, span all rings)
  for (const auto& piece : pw.system.pieces)
    for (std::size_t k = 0; k < 2; ++k) CHECK(piece.outputs[k].terms.size() <= taylor.outputs[k].terms.size());
  CHECK(piecewise_flops(pw.system) <= cost_of(taylor).flops + 5);
  // The piece of a ray follows its normalized pupil radius.
  const double inner[4] = {0.01, 0.0, 0.3, 0.3}, outer[4] = {1.0, 1.0, 0.0, 0.0};
  CHECK(pw.system.piece_of(inner) == 0);
  CHECK(pw.system.piece_of(outer) == 2);
  po.pieces = 0;
  CHECK_THROWS_AS(fit_piecewise(taylor, training, empty_pool, o, po), std::invalid_argument);
}
