// Embeds polyc's JIT from an install prefix: loads the tessar, compiles its image path (degree 5,
// double) in memory, evaluates a batch of rays and checks them against the exact tracer. Writes
// the rays, the exact results and its own for dlopen_host. Usage: jit_host LENS RAYS.csv EXACT.csv
#include "compiler/codegen/codegen.h"
#include "compiler/driver/driver.h"
#include "compiler/optics/trace.h"
#include "compiler/poly/poly_system.h"
#include "polyc/module.h"

#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s LENS RAYS.csv EXACT.csv\n", argv[0]);
    return 2;
  }
  using namespace polyc;
  driver::Options options;
  options.path = "image";
  options.scene.degree = 5;
  driver::Compilation c = driver::compile(driver::load(argv[1]), options);
  codegen::Options co;
  co.precision = codegen::Precision::f64;
  const runtime::Module module = codegen::compile_jit(c.systems, co);
  const polyc_path& image = module.path("image");

  // A grid over the inner half of the entrance pupil, at three field directions.
  const paths::ExpansionSetup& s = c.setup;
  const double r = 0.5 * s.inputs[0].scale;
  std::vector<double> in[4];
  for (double field : {0.0, 0.5, 1.0})
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j) {
        in[0].push_back(r * i / 3.0);
        in[1].push_back(r * j / 3.0);
        in[2].push_back(0.5 * field * s.inputs[2].scale);
        in[3].push_back(0.5 * field * s.inputs[3].scale);
      }
  const std::size_t n = in[0].size();
  std::vector<double> out[5];
  std::vector<const double*> inputs;
  std::vector<double*> outputs;
  for (auto& v : in) inputs.push_back(v.data());
  for (std::uint32_t o = 0; o < image.num_outputs; ++o) out[o].resize(n), outputs.push_back(out[o].data());
  module.eval(image, inputs.data(), outputs.data(), n);

  std::FILE* rays = std::fopen(argv[2], "w");
  std::FILE* exact = std::fopen(argv[3], "w");
  if (!rays || !exact) return 1;
  double worst = 0, worst_interpreted = 0;
  std::vector<double> reference(image.num_outputs);
  for (std::size_t k = 0; k < n; ++k) {
    const double physical[4] = {in[0][k], in[1][k], in[2][k], in[3][k]};
    poly::evaluate(c.systems.front(), physical, reference.data()); // the polynomial, interpreted
    for (std::uint32_t o = 0; o < image.num_outputs; ++o)
      worst_interpreted = std::max(worst_interpreted, std::fabs(out[o][k] - reference[o]));
    const optics::Ray<double> ray{in[0][k], in[1][k], in[2][k], in[3][k]};
    const optics::TraceResult t = optics::trace(c.paths.front().path, ray, s.scene.lambda_nm);
    if (t.status.status != optics::RayStatus::Ok && t.status.status != optics::RayStatus::Vignetted) {
      std::fprintf(stderr, "ray %zu: the exact tracer fails (%s)\n", k, optics::to_string(t.status).c_str());
      return 1;
    }
    worst = std::max(worst, std::hypot(out[0][k] - t.ray.x, out[1][k] - t.ray.y));
    std::fprintf(rays, "%.17g %.17g %.17g %.17g\n", in[0][k], in[1][k], in[2][k], in[3][k]);
    std::fprintf(exact, "%.17g %.17g %.17g %.17g\n", t.ray.x, t.ray.y, out[0][k], out[1][k]);
  }
  std::fclose(rays);
  std::fclose(exact);
  // The machine code computes the polynomial (double rounding: 1e-9), and the degree-5 Taylor
  // polynomial follows the exact tracer over half the pupil and half the field to 21 um (measured).
  const double tolerance = 0.05, rounding = 1e-9;
  std::printf("jit_host: %zu rays, image path degree %u, largest |JIT - interpreted| %.3g (tolerance %g), "
              "|JIT - exact| %.3g mm (tolerance %g)\n",
              n, image.degree, worst_interpreted, rounding, worst, tolerance);
  return worst <= tolerance && worst_interpreted <= rounding ? 0 : 1;
}
