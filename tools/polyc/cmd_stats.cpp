// `polyc stats`: nonzero Taylor term counts per output and degree (paper Table 1), and in lens mode
// the measured accuracy of each path (what `polyc compile` records in the module).
//   element mode: polyc stats --element KIND --degree N [--radius --n1 --n2 --distance]
//   lens mode:    polyc stats LENS ...  (paths stage: lens_stats() below)
#include "commands.h"
#include "fit_options.h" // --measure, --fit: measured accuracy over the domain (compiler/fit)
#include "scene_options.h"

#include "compiler/driver/report.h"
#include "compiler/optics/elements.h"

#include <iostream>
#include <memory>

namespace {
using namespace polyc;

struct StatsOptions {
  std::string lens;    // lens mode
  std::string element; // element mode
  int degree = 9;
  optics::ElementParameters parameters;
  double tolerance = optics::kTermCountTolerance;
  cli::SceneOptions scene; // lens mode: what to model (the pipeline)
  cli::StageHookOptions hook;
  bool summary = false; // lens mode: totals only
  bool degree_given = false;
  cli::FitCliOptions fit;         // lens mode: --fit taylor|lsq|minimax compares Taylor and the fit per path
  cli::MeasureCliOptions measure; // lens mode: the measured error per path (as compile records it)
};

// Element mode: one element expanded at the axis over (x, y, dx, dy).
int element_stats(const StatsOptions& o) {
  const auto kind = optics::parse_element_kind(o.element);
  if (!kind) {
    std::cerr << "polyc stats: error: unknown element '" << o.element << "' (expected one of:";
    for (auto k : optics::all_element_kinds()) std::cerr << " " << optics::element_name(k);
    std::cerr << ")\n";
    return cli::kUsage;
  }
  const poly::TpsSystem system = optics::expand_element(*kind, o.parameters, o.degree);
  std::cout << optics::format_term_counts({"x", "y", "dx", "dy"}, optics::term_counts(system, o.tolerance), o.degree);
  return cli::kOk;
}

// Lens mode (paths stage): the number of paths of each kind, then per path and output the
// number of terms per total degree 0..N and their total, then the totals over all paths.
int lens_stats(const StatsOptions& o) {
  cli::SceneOptions scene = o.scene;
  scene.lens = o.lens;
  if (o.degree_given) scene.degree = o.degree;
  driver::Instrumentation hook = o.hook.instrumentation();
  const auto file = cli::load_lens_file(scene.lens, scene.format, &hook, scene.load);
  if (!file) return cli::kError;
  driver::Options options = cli::pipeline_options(scene);
  // The accuracy each compiled path would carry (the "fit" stage measures, or fits, every path).
  if (cli::measures(o.fit, o.measure)) options.fit = cli::lens_measure_options(o.fit, o.measure);
  const driver::Compilation c = driver::compile(*file, options, &hook);
  std::cout << driver::format_stats(c, !o.summary, o.tolerance);
  if (options.fit) {
    const bool fitted = !o.fit.norm.empty() && o.fit.norm != "taylor";
    std::cout << fit::format_accuracy(c.systems, fitted ? c.accuracy : std::vector<fit::PathAccuracy>{});
    if (!fitted) std::cout << fit::format_summary(fit::summarize(c.accuracy), options.fit->measure_budget);
  }
  if (o.hook.time_passes) std::cerr << hook.format_times();
  return cli::kOk;
}

POLYC_COMMAND("stats", "Nonzero Taylor term counts per output and degree (paper Table 1)", [](CLI::App& sub) {
  auto o = std::make_shared<StatsOptions>();
  sub.add_option("lens", o->lens, "lens file (lens mode)");
  sub.add_option("--element", o->element,
                 "expand one element at the axis instead of a lens: refract-sphere, reflect-sphere, "
                 "refract-cylinder-x, reflect-cylinder-x, refract-cylinder-y, reflect-cylinder-y, propagate. "
                 "In the cylinder kinds '-x' means the cylinder AXIS lies along x (straight in x, curved in y: "
                 "the paper's 'oriented in x'); '-y': axis along y, curved in x");
  sub.add_option("--degree,-d", o->degree, "truncation degree 1..15 (lens mode: default the scene's)")
      ->capture_default_str()
      ->check(CLI::Range(1, 15))
      ->each([o](const std::string&) { o->degree_given = true; });
  sub.add_option("--radius", o->parameters.radius, "element: signed radius of curvature, mm (> 0: centre on +z)")
      ->capture_default_str();
  sub.add_option("--n1", o->parameters.n1, "element: refractive index before the surface")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub.add_option("--n2", o->parameters.n2, "element: refractive index after the surface (refraction)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub.add_option("--distance", o->parameters.distance, "element: propagation distance, mm (signed)")
      ->capture_default_str();
  sub.add_option("--tolerance", o->tolerance,
                 "a coefficient counts when |c| > tolerance * max|c| of its output (0: exact zeros only)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cli::add_scene_options(sub, o->scene, /*with_lens=*/false, /*with_degree=*/false);
  cli::add_stage_hook_options(sub, o->hook, false);
  cli::add_fit_options(sub, o->fit);
  cli::add_measure_options(sub, o->measure);
  sub.add_flag("--summary", o->summary, "lens mode: only the path counts and the totals");
  sub.footer(
      "Lens mode: `paths:`, `image:`, `ghosts:` counts, then per path and output the terms per total "
      "degree 0..N and in all (--summary: totals only), then the accuracy table: per path the method, "
      "max and RMS sensor-position error in um over test rays, the rays ('-': not measured; --measure) "
      "and FLOPs.\n"
      "Element mode output: one line per output, 'NAME c1 c2 ... cN' with the number of nonzero terms of total degree "
      "1..N. Example (paper Table 1 (a)): polyc stats --element refract-sphere --degree 9");
  return [o]() -> int {
    if (!o->element.empty() && !o->lens.empty()) {
      std::cerr << "polyc stats: error: give either a lens file or --element, not both\n";
      return cli::kUsage;
    }
    if (!o->element.empty()) return element_stats(*o);
    if (!o->lens.empty()) return lens_stats(*o);
    std::cerr << "polyc stats: error: give a lens file or --element KIND (see --help)\n";
    return cli::kUsage;
  };
});

} // namespace
