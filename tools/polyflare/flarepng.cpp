// flarepng: the tone-mapped sRGB PNG preview of a flare render (OpenEXR), as polyflare writes
// it, with another exposure or key: re-grade without re-rendering.
#include "runtime/flare/image_io.h"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>
#include <map>

using namespace polyc::flare;

int main(int argc, char** argv) {
  CLI::App app{"flarepng: tone-map a flare render (OpenEXR) to an sRGB PNG", "flarepng"};
  std::string in, out;
  ToneMap tone;
  app.add_option("in", in, "OpenEXR render")->required();
  app.add_option("out", out, "PNG to write")->required();
  app.add_option("--exposure", tone.exposure_ev, "stops over the automatic exposure")->capture_default_str();
  app.add_option("--percentile", tone.percentile, "luminance percentile the automatic exposure maps to 1")
      ->capture_default_str();
  app.add_option("--key", tone.key, "fraction of the light's illuminance that maps to mid-grey")->capture_default_str();
  bool automatic = false;
  app.add_flag("--auto-exposure", automatic,
               "expose for the percentile instead of relative to the light (the EXR's illuminance attribute)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    std::map<std::string, std::string> meta;
    const Image image = read_exr(in, &meta);
    // Renders record the light's illuminance: expose relative to it, as polyflare does.
    const auto lux = meta.find("illuminance");
    if (!automatic && lux != meta.end()) tone.light_lux = std::atof(lux->second.c_str());
    write_png_preview(out, image, tone);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "flarepng: error: " << e.what() << "\n";
    return 1;
  }
}
