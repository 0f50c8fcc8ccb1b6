// `polyc fit LENS`: the paths stage's polynomials fitted to exact traces over each path's whole
// plausible domain (least squares or minimax), with the measured error of Taylor and of the fit
// per path; -o writes the fitted systems (CSV, like emit --emit=poly).
#include "commands.h"
#include "fit_options.h"
#include "scene_options.h"

#include "compiler/poly/print.h"

#include <fstream>
#include <iostream>
#include <memory>

namespace {
using namespace polyc;

POLYC_COMMAND("fit", "Fit each path's polynomial to exact traces over its whole domain; report the error",
              [](CLI::App& sub) {
  struct Args {
    cli::SceneOptions scene;
    cli::StageHookOptions hook;
    cli::FitCliOptions fit;
    std::string output;
    bool measure_only = false;
  };
  auto a = std::make_shared<Args>();
  a->fit.norm = "minimax";
  cli::add_scene_options(sub, a->scene);
  cli::add_stage_hook_options(sub, a->hook, false);
  cli::add_fit_options(sub, a->fit, "--norm");
  sub.add_flag("--measure-only", a->measure_only, "only measure the Taylor polynomials over the domain");
  sub.add_option("-o,--output", a->output, "write the fitted systems as CSV (path,output,exponents...,coefficient)");
  sub.footer("Example: polyc fit lenses/brendel-tessar.lens --degree 7 --paths image --norm minimax\n"
             "Errors are the sensor position |(dx, dy)| in um over test rays that pass every semi-aperture.");
  return [a]() -> int {
    driver::Instrumentation hook = a->hook.instrumentation();
    const auto file = cli::load_lens_file(a->scene.lens, a->scene.format, &hook, a->scene.load);
    if (!file) return cli::kError;
    try {
      driver::Options options = cli::pipeline_options(a->scene);
      options.fit = cli::lens_fit_options(a->fit);
      options.fit->fit = !a->measure_only;
      const driver::Compilation c = driver::compile(*file, options, &hook);
      std::cout << fit::format_accuracy(c.systems, c.accuracy);
      if (a->hook.time_passes) std::cerr << hook.format_times();
      if (!a->output.empty()) {
        std::ofstream out(a->output);
        if (!out) {
          std::cerr << a->output << ": error: cannot write\n";
          return cli::kError;
        }
        poly::write_csv(out, c.systems);
      }
    } catch (const std::exception& e) {
      std::cerr << "polyc fit: error: " << e.what() << "\n";
      return cli::kError;
    }
    return cli::kOk;
  };
});

} // namespace
