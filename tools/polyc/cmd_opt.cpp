// `polyc opt IN.csv --passes=cull,degree,prune`: run passes of the pipeline on polynomial systems
// read from a CSV (what `polyc emit --emit=poly --poly-format csv` writes), the way LLVM's `opt`
// runs IR passes: each pass's decision shows in --print-after, the result is written as CSV or
// text. Passes that trace rays exactly (degree, fit) need the lens (--lens).
#include "commands.h"
#include "ray_command.h"
#include "scene_options.h"

#include "compiler/driver/driver.h"
#include "compiler/poly/print.h"

#include <fstream>
#include <iostream>
#include <memory>

namespace {
using namespace polyc;

struct OptArgs {
  std::string input, lens, output = "-", format = "csv";
  std::vector<std::string> passes;
  cli::SceneOptions scene;
  cli::StageHookOptions hook;
  std::string max_error;
  int max_error_rays = 256;
};

int run_opt(const OptArgs& a) {
  std::ifstream in(a.input);
  if (!in) {
    std::cerr << a.input << ": error: cannot open\n";
    return cli::kError;
  }
  driver::Instrumentation hook = a.hook.instrumentation();
  std::optional<LensFile> file;
  if (!a.lens.empty() && !(file = cli::load_lens_file(a.lens, a.scene.format, &hook, a.scene.load))) return cli::kError;
  driver::Options options = cli::pipeline_options(a.scene);
  if (!a.max_error.empty()) {
    options.degree.chooser = driver::DegreeOptions::Chooser::error_bound;
    options.degree.criterion.tolerance_mm = cli::parse_length_mm(a.max_error);
    options.degree.criterion.rays = a.max_error_rays;
  }
  driver::Compilation c = driver::from_systems(poly::read_csv(in, a.input), file ? &*file : nullptr, options);
  driver::run_passes(c, a.passes, options, &hook);
  if (a.hook.time_passes) std::cerr << hook.format_times();
  cli::OutputStream out(a.output);
  if (a.format == "csv") {
    poly::write_csv(out.get(), c.systems);
  } else {
    out.get() << driver::describe_report(c);
    for (const poly::PolySystem& s : c.systems) out.get() << "\n" << poly::to_text(s);
  }
  return cli::kOk;
}

POLYC_COMMAND("opt", "Run passes of the pipeline (cull, degree, prune, fit) on polynomial systems from a CSV",
              [](CLI::App& sub) {
  auto a = std::make_shared<OptArgs>();
  sub.add_option("input", a->input, "polynomial systems CSV (polyc emit --emit=poly --poly-format csv)")
      ->required()
      ->check(CLI::ExistingFile);
  sub.add_option("--passes", a->passes, "passes to run, in order (comma-separated): cull, degree, prune, fit")
      ->required()
      ->delimiter(',')
      ->check(CLI::IsMember(driver::pass_names()));
  sub.add_option("--lens", a->lens,
                 "the lens the systems were built from (the degree and fit passes need it; "
                 "cull takes its sensor)");
  sub.add_option("-o,--output", a->output, "output file ('-': standard output)")->capture_default_str();
  sub.add_option("--output-format", a->format, "csv | text")
      ->capture_default_str()
      ->check(CLI::IsMember({"csv", "text"}));
  sub.add_option("--max-error", a->max_error,
                 "degree pass: per path the lowest degree whose sensor position is within this bound on plausible "
                 "rays, e.g. 50um (instead of --auto-degree)");
  sub.add_option("--max-error-rays", a->max_error_rays, "plausible sample rays per path for --max-error")
      ->capture_default_str();
  cli::add_scene_options(sub, a->scene, /*with_lens=*/false);
  cli::add_stage_hook_options(sub, a->hook, false);
  sub.footer("The scene options give the scene the systems were built in (the wavelength band and zoom variable are "
             "read from the systems' inputs); --tolerance is prune's budget, --ghost-threshold cull's, --auto-degree "
             "or --max-error the degree pass's criterion. Example:\n"
             "  polyc emit LENS --emit=poly --poly-format csv > sys.csv\n"
             "  polyc opt sys.csv --passes=cull,prune --ghost-threshold 1e-4 --tolerance 1e-3 --print-after=cull");
  return [a]() -> int { return run_opt(*a); };
});

} // namespace
