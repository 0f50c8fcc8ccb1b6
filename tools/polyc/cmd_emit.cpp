// `polyc emit LENS --emit=STAGE`: print the result of the pipeline at a stage:
//   lens   the normalized lens (every default spelled out)
//   paths  every light path the scene needs, event by event
//   poly   every PolySystem after the passes: text, or CSV `path,output,<inputs>,coefficient`
// (--print-after=STAGE prints any stage of any command; docs/architecture.md.)
#include "commands.h"
#include "scene_options.h"

#include "compiler/driver/report.h"
#include "compiler/poly/print.h"
#include "frontend/print.h"

#include <iostream>

namespace {
using namespace polyc;

struct EmitOptions {
  cli::SceneOptions scene;
  cli::StageHookOptions hook;
  std::string emit = "lens", poly_format = "text", path;
};

int run_emit(const EmitOptions& o) {
  driver::Instrumentation hook = o.hook.instrumentation();
  const auto file = cli::load_lens_file(o.scene.lens, o.scene.format, &hook, o.scene.load);
  if (!file) return cli::kError;
  std::ostream& out = std::cout;
  if (o.emit == "lens") {
    out << frontend::print_lens_normalized(*file);
    return cli::kOk;
  }
  driver::Options options = cli::pipeline_options(o.scene);
  options.path = o.path;
  const driver::Compilation c = driver::compile(*file, options, &hook);
  if (o.hook.time_passes) std::cerr << hook.format_times();
  if (o.emit == "paths") {
    out << driver::format_paths(c);
  } else if (o.poly_format == "csv") {
    poly::write_csv(out, c.systems);
  } else if (o.poly_format == "json") {
    poly::write_json(out, c.systems);
  } else {
    out << driver::describe_report(c);
    for (const poly::PolySystem& s : c.systems) out << "\n" << poly::to_text(s);
  }
  return cli::kOk;
}

POLYC_COMMAND("emit", "Print a stage of the compilation: lens | paths | poly", [](CLI::App& sub) {
  auto o = std::make_shared<EmitOptions>();
  cli::add_scene_options(sub, o->scene);
  cli::add_stage_hook_options(sub, o->hook, false);
  sub.add_option("--emit", o->emit, "stage to print: lens | paths | poly")
      ->capture_default_str()
      ->check(CLI::IsMember({"lens", "paths", "poly"}));
  sub.add_option("--poly-format", o->poly_format, "poly stage: text | csv | json")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "csv", "json"}));
  sub.add_option("--path", o->path, "only this path: image | ghost:I,J (surfaces numbered 1..N as in the lens file)");
  sub.footer("Examples:\n  polyc emit lenses/brendel-tessar.lens --emit=paths\n"
             "  polyc emit lenses/brendel-tessar.lens --emit=poly --path ghost:2,6 --degree 5\n"
             "  polyc emit lenses/canon-anamorphic-42.lens --emit=poly --poly-format=csv --vary-wavelength");
  return [o]() -> int { return run_emit(*o); };
});

} // namespace
