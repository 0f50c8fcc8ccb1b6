// The sparse camera fit (CameraFitOptions::flop_budget): terms chosen from the mirror-symmetric
// monomials to a higher degree under a FLOP budget for the whole camera system. On the tessar
// (small and quick to solve exactly): deterministic for a seed, within the budget, within a stated
// landing error of the exact inverse, and a budget too small is refused before any tracing.
#include "compiler/camera/camera.h"
#include "compiler/camera/camera_fit.h"
#include "compiler/fit/cost.h"
#include "frontend/load.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace polyc;
using namespace polyc::camera;

namespace {

LensSystem tessar() { return frontend::load_lens(std::string(POLYC_LENS_DIR) + "/brendel-tessar.lens").lens; }

CameraOptions small_camera() {
  CameraOptions o;
  o.degree = 5;
  o.aperture_degree = 3;
  return o;
}

CameraFitOptions sparse_fit(std::size_t budget, unsigned seed) {
  CameraFitOptions fo;
  fo.norm = fit::Norm::LeastSquares;
  fo.flop_budget = budget;
  fo.sparse_degree = 7;
  fo.samples = 1500;
  fo.seed = seed;
  return fo;
}

std::vector<double> coefficients(const poly::PolySystem& s) {
  std::vector<double> c;
  for (const auto& out : s.outputs)
    for (const auto& t : out.terms) c.push_back(t.coefficient);
  return c;
}

} // namespace

TEST_CASE("camera: a sparse fit is deterministic, within its budget and its error bound", "[camera][sparse]") {
  const LensSystem lens = tessar();
  const std::size_t dense5 = fit::cost_of(build_camera(lens, small_camera()).system).flops;
  const std::size_t budget = dense5; // the dense degree-5 camera's cost, candidates to degree 7
  auto fitted = [&](unsigned seed) {
    CameraPolynomial cam = build_camera(lens, small_camera());
    const CameraFitReport report = fit_camera(cam, sparse_fit(budget, seed));
    CHECK(report.sparse.flops == fit::cost_of(cam.system).flops);
    CHECK(report.sparse.flops <= budget);
    CHECK(cam.system.accuracy.method == "lsq");
    return cam;
  };
  CameraPolynomial a = fitted(2);
  const CameraPolynomial b = fitted(2), other = fitted(3);
  CHECK(coefficients(a.system) == coefficients(b.system));
  CHECK(coefficients(a.system) != coefficients(other.system));
  int above5 = 0; // the budget buys terms beyond the Taylor camera's degree
  for (const auto& t : a.system.outputs[kOutX].terms)
    above5 += t.exponents[0] + t.exponents[1] + t.exponents[2] + t.exponents[3] > 5;
  CHECK(above5 > 0);
  measure_accuracy(a, lens, 400);
  INFO("dense degree 5: " << dense5 << " FLOPs; sparse landing max " << 1e3 * a.system.accuracy.max_error << " um, rms "
                          << 1e3 * a.system.accuracy.rms_error << " um");
  CHECK(a.system.accuracy.rays > 300);
  CHECK(a.system.accuracy.max_error <
        0.004); // measured 0.96 um at 612 FLOPs (dense degree-5 fit: 8.6 um, docs/camera.md)
}

TEST_CASE("camera: a sparse fit's budget too small or its degree out of range is refused", "[camera][sparse]") {
  const LensSystem lens = tessar();
  CameraPolynomial cam = build_camera(lens, small_camera());
  try {
    fit_camera(cam, sparse_fit(10, 2));
    FAIL("a budget of 10 FLOPs was accepted");
  } catch (const fit::FitError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("budget of 10 FLOPs") != std::string::npos);
    CHECK(what.find("give at least") != std::string::npos);
  }
  CameraFitOptions bad = sparse_fit(5000, 2);
  bad.sparse_degree = 0;
  CHECK_THROWS_AS(fit_camera(cam, bad), std::invalid_argument);
}
