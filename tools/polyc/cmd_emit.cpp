// `polyc emit LENS --emit=STAGE`: print a stage of the compilation (DESIGN.md data flow):
//   lens   the normalized lens (frontend::print_lens_normalized)
//   paths  every light path the scene needs, event by event (compiler/paths)
//   poly   every PolySystem after the passes: text, or CSV `path,output,<inputs>,coefficient`
// The codegen stages (llvm, asm) are added by compiler/codegen.
#include "commands.h"
#include "scene_options.h"

#include "compiler/paths/report.h"
#include "compiler/poly/print.h"
#include "frontend/print.h"

#include <iostream>

namespace {
using namespace polyc;

struct EmitOptions {
  cli::SceneOptions scene;
  std::string emit = "lens", poly_format = "text", path, output = "-";
};

int run_emit(const EmitOptions& o) {
  const auto file = cli::load_lens_file(o.scene.lens, o.scene.format);
  if (!file) return cli::kError;
  std::ostream& out = std::cout;
  if (o.emit == "lens") {
    out << frontend::print_lens_normalized(*file);
    return cli::kOk;
  }
  const Scene scene = cli::effective_scene(*file, o.scene);
  const paths::ModelOptions mo = cli::model_options(o.scene);
  const paths::Model model = o.path.empty()
                                 ? paths::build_model(file->lens, scene, mo)
                                 : paths::build_single(file->lens, scene, paths::parse_path_selector(o.path, file->lens), mo);
  if (o.emit == "paths") {
    out << paths::format_paths(model, file->lens);
    return cli::kOk;
  }
  // poly
  if (o.poly_format == "csv") {
    poly::write_csv(out, model.systems);
  } else if (o.poly_format == "json") {
    poly::write_json(out, model.systems);
  } else {
    out << paths::describe_report(model);
    for (const poly::PolySystem& s : model.systems) out << "\n" << poly::to_text(s);
  }
  return cli::kOk;
}

POLYC_COMMAND("emit", "Print a stage of the compilation: lens | paths | poly", [](CLI::App& sub) {
  auto o = std::make_shared<EmitOptions>();
  cli::add_scene_options(sub, o->scene);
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
