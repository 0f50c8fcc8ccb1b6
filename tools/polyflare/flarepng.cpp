// flarepng: the tone-mapped sRGB PNG preview of a flare render (OpenEXR), as polyflare writes
// it, with another exposure or key: re-grade without re-rendering.
#include "runtime/flare/image_io.h"

#include <CLI/CLI.hpp>

#include <iostream>

using namespace polyc::flare;

int main(int argc, char** argv) {
  CLI::App app{"flarepng: tone-map a flare render (OpenEXR) to an sRGB PNG", "flarepng"};
  std::string in, out;
  ToneMap tone;
  app.add_option("in", in, "OpenEXR render")->required();
  app.add_option("out", out, "PNG to write")->required();
  app.add_option("--exposure", tone.exposure_ev, "stops over the automatic exposure")->capture_default_str();
  app.add_option("--percentile", tone.percentile, "luminance percentile the automatic exposure maps to 0.5")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    write_png_preview(out, read_exr(in), tone);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "flarepng: error: " << e.what() << "\n";
    return 1;
  }
}
