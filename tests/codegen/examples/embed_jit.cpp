// Example host: embed the polyc JIT. Build a polynomial system (here a small paraxial lens map
// with a third-order aberration), compile it in memory, evaluate a batch of rays through the
// runtime interface and check against the interpreted reference. Run by ctest.
#include "compiler/codegen/codegen.h"
#include "compiler/poly/poly_system.h"
#include "polyc/module.h"

#include <cmath>
#include <cstdio>
#include <vector>

using namespace polyc;

int main() {
  // x_out = x + 40 dx - 0.002 x^3 (in normalized inputs), y_out likewise; inputs: pupil position
  // (mm, |x| <= 10) and direction (|dx| <= 0.2).
  poly::PolySystem lens;
  lens.name = "image";
  lens.degree = 3;
  lens.inputs = {{"x", 0.0, 10.0}, {"y", 0.0, 10.0}, {"dx", 0.0, 0.2}, {"dy", 0.0, 0.2}};
  auto term = [](int x, int y, int dx, int dy, double c) {
    poly::Term t;
    t.exponents = {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y), static_cast<std::uint8_t>(dx),
                   static_cast<std::uint8_t>(dy)};
    t.coefficient = c;
    return t;
  };
  lens.outputs.push_back(
      {"x", {term(1, 0, 0, 0, 10.0), term(0, 0, 1, 0, 8.0), term(3, 0, 0, 0, -2.0), term(1, 2, 0, 0, -2.0)}});
  lens.outputs.push_back(
      {"y", {term(0, 1, 0, 0, 10.0), term(0, 0, 0, 1, 8.0), term(0, 3, 0, 0, -2.0), term(2, 1, 0, 0, -2.0)}});

  codegen::Options options;
  options.precision = codegen::Precision::f64;
  options.module_name = "example";
  codegen::CompileReport report;
  runtime::Module module = codegen::compile_jit(std::vector{lens}, options, &report);
  const polyc_path& path = module.path("image");
  std::printf("compiled %zu path(s) into %zu kernel(s), %u lanes, in %.1f ms\n", report.paths, report.kernels,
              module.info().vector_width, report.times.total * 1e3);

  const std::size_t n = 1001;
  std::vector<double> x(n), y(n), dx(n), dy(n), xo(n), yo(n);
  for (std::size_t i = 0; i < n; ++i) {
    double t = static_cast<double>(i) / n;
    x[i] = 10 * std::cos(7 * t), y[i] = 10 * std::sin(3 * t);
    dx[i] = 0.2 * std::sin(5 * t), dy[i] = -0.2 * t;
  }
  const double* in[] = {x.data(), y.data(), dx.data(), dy.data()};
  double* out[] = {xo.data(), yo.data()};
  module.eval(path, in, out, n);

  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double p[] = {x[i], y[i], dx[i], dy[i]}, ref[2];
    poly::evaluate(lens, p, ref);
    worst = std::max({worst, std::fabs(ref[0] - xo[i]), std::fabs(ref[1] - yo[i])});
  }
  std::printf("ray 0: (%g, %g) -> (%.6f, %.6f); worst |jit - reference| = %.3g\n", x[0], y[0], xo[0], yo[0], worst);
  return worst < 1e-12 ? 0 : 1;
}
