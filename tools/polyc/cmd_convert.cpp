// `polyc convert IN [-o OUT.lens]`: import a lens (.lens, Hanika .fx, pbrt .dat, Zemax .zmx)
// and write it as the .lens DSL. Reading the output back gives the same lens.
#include "commands.h"

#include "frontend/load.h"
#include "frontend/print.h"

#include <fstream>
#include <iostream>

namespace {
using namespace polyc;

POLYC_COMMAND("convert", "Convert a lens file (.lens .fx .dat .zmx) to the .lens DSL", [](CLI::App& sub) {
  struct Options {
    std::string input, output, format;
  };
  auto o = std::make_shared<Options>();
  sub.add_option("input", o->input, "lens file: .lens, .fx (Hanika), .dat (pbrt-v4), .zmx (Zemax)")->required();
  sub.add_option("-o,--output", o->output, "where to write the .lens text (default: standard output)");
  sub.add_option("--format", o->format, "input format when the extension does not tell: lens | fx | dat | zmx")
      ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  return [o]() -> int {
    LensFile file;
    try {
      file = frontend::load_lens(o->input, o->format);
    } catch (const DiagnosticError& e) {
      std::cerr << e.what();
      return cli::kError;
    }
    for (const auto& w : file.warnings) std::cerr << w;
    std::string name = o->input.substr(o->input.find_last_of('/') + 1);
    std::string text = "# converted from " + name + " by polyc convert\n" + frontend::print_lens(file);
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
