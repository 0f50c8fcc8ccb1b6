// `polyc convert IN [-o OUT.lens]`: import a lens (.lens, Hanika .fx, pbrt .dat, Zemax .zmx)
// and write it as the .lens DSL. Reading the output back gives the same lens. A header comment
// names the maker and catalog name of every catalog glass (the DSL spells it bare when the bare
// name finds it).
#include "commands.h"
#include "lens_input.h"

#include "frontend/glass_catalog.h"
#include "frontend/load.h"
#include "frontend/print.h"

#include <fstream>
#include <iostream>

namespace {
using namespace polyc;

// "# glass behind surface 2: OHARA S-BAH11 (glass code 667483)", one line per catalog glass.
std::string glass_comments(const LensSystem& lens) {
  std::string out;
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const Medium& m = lens.surfaces[i].medium;
    if (!m.catalog || (lens.surfaces[i].is_stop && m == lens.medium_before(int(i)))) continue;
    out += "# glass behind surface " + std::to_string(i + 1) + ": " + (m.maker.empty() ? "" : m.maker + " ") + m.name +
           " (glass code " + std::to_string(frontend::glass_code(m.dispersion.nd, m.dispersion.vd)) + ")\n";
  }
  return out;
}

POLYC_COMMAND("convert", "Convert a lens file (.lens .fx .dat .zmx) to the .lens DSL", [](CLI::App& sub) {
  struct Options {
    std::string input, output, format;
    cli::LoadFlags load;
  };
  auto o = std::make_shared<Options>();
  sub.add_option("input", o->input, "lens file: .lens, .fx (Hanika), .dat (pbrt-v4), .zmx (Zemax)")->required();
  sub.add_option("-o,--output", o->output, "where to write the .lens text (default: standard output)");
  sub.add_option("--format", o->format, "input format when the extension does not tell: lens | fx | dat | zmx")
      ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  cli::add_load_options(sub, o->load);
  return [o]() -> int {
    LensFile file;
    try {
      file = frontend::load_lens(o->input, o->format, o->load.options());
    } catch (const DiagnosticError& e) {
      std::cerr << e.what();
      return cli::kError;
    }
    for (const auto& w : file.warnings) std::cerr << w;
    std::string name = o->input.substr(o->input.find_last_of('/') + 1);
    std::string text = "# converted from " + name + " by polyc convert\n" + glass_comments(file.lens) +
                       frontend::print_lens(file);
    if (o->output.empty()) {
      std::cout << text;
      return cli::kOk;
    }
    std::ofstream out(o->output, std::ios::binary);
    if (!(out << text)) {
      std::cerr << "polyc convert: error: cannot write " << o->output << "\n";
      return cli::kError;
    }
    return cli::kOk;
  };
});

} // namespace
