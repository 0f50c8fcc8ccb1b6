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
    cli::FitCliOptions fit;
    std::string output;
    bool measure_only = false;
  };
  auto a = std::make_shared<Args>();
  a->fit.norm = "minimax";
  cli::add_scene_options(sub, a->scene);
  cli::add_fit_options(sub, a->fit, "--norm");
  sub.add_flag("--measure-only", a->measure_only, "only measure the Taylor polynomials over the domain");
  sub.add_option("-o,--output", a->output, "write the fitted systems as CSV (path,output,exponents...,coefficient)");
  sub.footer("Example: polyc fit lenses/brendel-tessar.lens --degree 7 --paths image --norm minimax\n"
             "Errors are the sensor position |(dx, dy)| in um over test rays that pass every semi-aperture.");
  return [a]() -> int {
    const auto file = cli::load_lens_file(a->scene.lens, a->scene.format);
    if (!file) return cli::kError;
    try {
      const Scene scene = cli::effective_scene(*file, a->scene);
      paths::Model model = paths::build_model(file->lens, scene, cli::model_options(a->scene));
      fit::LensFitOptions options = cli::lens_fit_options(a->fit);
      options.fit = !a->measure_only;
      const std::vector<fit::PathAccuracy> report =
          fit::fit_lens_systems(file->lens, model.setup.scene, model.systems, options);
      std::cout << fit::format_accuracy(model.systems, report);
      if (!a->output.empty()) {
        std::ofstream out(a->output);
        if (!out) {
          std::cerr << a->output << ": error: cannot write\n";
          return cli::kError;
        }
        poly::write_csv(out, model.systems);
      }
    } catch (const std::exception& e) {
      std::cerr << "polyc fit: error: " << e.what() << "\n";
      return cli::kError;
    }
    return cli::kOk;
  };
});

} // namespace
