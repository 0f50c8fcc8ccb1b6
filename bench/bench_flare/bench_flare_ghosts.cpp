// Per ghost: how far the polynomial's outputs (sensor position, stop passes, T) are from the
// exact trace on a grid of entrance rays at one light direction, on the rays both let through
// the iris, and how often the two disagree on the iris test. Distances in mm. Explains differences between polynomial and --reference
// renders ghost by ghost.
#include "compiler/paths/expand.h"
#include "runtime/flare/renderer.h"
#include "tools/polyflare/exact_evaluator.h"
#include "tools/polyflare/flare_lens.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>

using namespace polyc::flare;
using namespace polyc::flare::tool;

int main(int argc, char** argv) {
  CLI::App app{"bench_flare_ghosts: polynomial vs exact outputs per ghost", "bench_flare_ghosts"};
  std::string lens_path, light_dir = "0.05,0.03";
  int degree = 3, grid = 64;
  double lambda = 0;
  app.add_option("lens", lens_path)->required();
  app.add_option("--degree,-d", degree)->capture_default_str();
  app.add_option("--grid", grid, "rays per side over the entrance disc")->capture_default_str();
  app.add_option("--light-dir", light_dir)->capture_default_str();
  app.add_option("--wavelength", lambda, "fixed wavelength (nm); default: λ varies 380..780");
  CLI11_PARSE(app, argc, argv);
  try {
    double ldx = 0, ldy = 0;
    if (std::sscanf(light_dir.c_str(), "%lf,%lf", &ldx, &ldy) != 2)
      throw std::invalid_argument("--light-dir: expected DX,DY");
    FlareLensOptions o;
    o.degree = degree;
    o.backend = Backend::interpreted;
    if (lambda > 0) o.vary_wavelength = false, o.lambda_nm = lambda;
    auto poly = load_flare_lens(lens_path, o);
    ExactPathEvaluator exact(poly->compilation.paths, poly->compilation.setup);
    const Iris iris = poly->iris();
    const PathEvaluator& p = *poly->evaluator;
    // lost_e: rays through the iris for the polynomial that exact tracing loses (a surface missed,
    // total internal reflection): the polynomial continues a path that does not exist there.
    std::printf("%-12s %7s %7s %7s %9s %7s %9s %9s %9s %9s %9s\n", "path", "rays", "iris_p", "iris_e", "both", "lost_e",
                "max|dxy|", "rms|dxy|", "maxT_rel", "maxT_exact", "sumT_p/e");
    std::size_t lost_kinds[8] = {};
    for (std::size_t k = 0; k < p.path_count(); ++k) {
      const EntranceDisc disc = p.entrance(k);
      std::vector<float> x, y, dx, dy, lam;
      for (int j = 0; j < grid; ++j)
        for (int i = 0; i < grid; ++i) {
          const double u = (i + 0.5) / grid * 2 - 1, v = (j + 0.5) / grid * 2 - 1;
          if (u * u + v * v > 1) continue;
          x.push_back(float(disc.center_x + u * disc.radius));
          y.push_back(float(disc.center_y + v * disc.radius));
          dx.push_back(float(ldx)), dy.push_back(float(ldy));
          lam.push_back(float(lambda > 0 ? lambda : 550.0));
        }
      const std::size_t n = x.size();
      RayBatch b{n, x.data(), y.data(), dx.data(), dy.data(), lam.data()};
      struct Out {
        std::vector<float> sx, sy, t, s[6];
        std::vector<std::uint8_t> valid;
        PathOutputs o;
        explicit Out(std::size_t n) : sx(n), sy(n), t(n), valid(n) {
          for (auto& v : s) v.resize(n);
          o.sensor_x = sx.data(), o.sensor_y = sy.data(), o.transmittance = t.data();
          for (int q = 0; q < 3; ++q) o.stop_x[q] = s[2 * q].data(), o.stop_y[q] = s[2 * q + 1].data();
          o.valid = valid.data();
        }
      } a(n), e(n);
      p.evaluate(k, b, a.o);
      exact.evaluate(k, b, e.o);
      const int passes = p.path(k).stop_passes;
      auto through = [&](const Out& out, std::size_t r) {
        if (!out.valid[r]) return false;
        for (int q = 0; q < passes; ++q)
          if (!iris.contains(out.o.stop_x[q][r], out.o.stop_y[q][r])) return false;
        return true;
      };
      std::size_t ip = 0, ie = 0, both = 0, lost = 0;
      // Why exact tracing loses a ray the polynomial lets through: its status, by kind.
      auto lost_status = [&](std::size_t r) {
        const polyc::paths::ExpansionSetup& setup = poly->compilation.setup;
        const polyc::paths::VariableLayout& l = setup.layout;
        std::vector<double> in(std::size_t(l.count), 0.0);
        if (l.zoom >= 0) in[std::size_t(l.zoom)] = setup.inputs[std::size_t(l.zoom)].offset;
        in[std::size_t(l.x)] = x[r], in[std::size_t(l.y)] = y[r], in[std::size_t(l.dx)] = dx[r];
        in[std::size_t(l.dy)] = dy[r];
        if (l.lambda >= 0) in[std::size_t(l.lambda)] = lam[r];
        return polyc::paths::exact_outputs(poly->compilation.paths[k], setup, in.data()).status.fatal.status;
      };
      double maxd = 0, sum2 = 0, maxt = 0, max_te = 0, sum_tp = 0, sum_te = 0;
      for (std::size_t r = 0; r < n; ++r) {
        const bool tp = through(a, r), te = through(e, r);
        ip += tp, ie += te, lost += tp && !e.valid[r];
        if (tp && !e.valid[r]) ++lost_kinds[int(lost_status(r))];
        if (!(tp && te)) continue;
        ++both;
        const double d = std::hypot(a.sx[r] - e.sx[r], a.sy[r] - e.sy[r]);
        maxd = std::max(maxd, d), sum2 += d * d;
        maxt = std::max(maxt, double(std::abs(a.t[r] - e.t[r]) / std::max(1e-12f, e.t[r])));
        max_te = std::max(max_te, double(e.t[r]));
        sum_tp += a.t[r], sum_te += e.t[r];
      }
      std::printf("%-12s %7zu %7zu %7zu %9zu %7zu %9.4f %9.4f %9.4f %9.3g %9.4f\n", p.path(k).name.c_str(), n, ip, ie,
                  both, lost, maxd, both ? std::sqrt(sum2 / both) : 0.0, maxt, max_te,
                  sum_te > 0 ? sum_tp / sum_te : 0.0);
    }
    using polyc::optics::RayStatus;
    std::printf("lost_e by exact status: missed %zu, total internal reflection %zu, backwards %zu, bad input %zu\n",
                lost_kinds[int(RayStatus::Missed)], lost_kinds[int(RayStatus::TotalInternalReflection)],
                lost_kinds[int(RayStatus::Backwards)], lost_kinds[int(RayStatus::BadInput)]);
    return 0;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_flare_ghosts: error: %s\n", ex.what());
    return 1;
  }
}
