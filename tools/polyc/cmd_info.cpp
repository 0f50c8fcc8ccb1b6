// `polyc info LENS`: first-order data of the lens from its ABCD matrices (the y–nu engine,
// frontend/paraxial.h; tests check it against the image path's degree-1 Taylor expansion): focal
// length, back focus, principal planes, pupils, f-number, per zoom position.
#include "commands.h"
#include "ray_command.h"

#include "frontend/paraxial.h"

#include <iostream>

namespace {
using namespace polyc;

POLYC_COMMAND("info", "Print the paraxial data of a lens (from its ABCD matrix)", [](CLI::App& sub) {
  auto o = std::make_shared<cli::RayCommandOptions>();
  cli::add_ray_command_options(sub, *o, false);
  sub.footer("Distances in mm, signed along +z (towards the sensor). Without --zoom every zoom position is listed.");
  return [o]() -> int {
    const auto file = cli::load_lens_file(o->lens, o->format);
    if (!file) return cli::kError;
    const LensSystem& lens = file->lens;
    std::vector<int> zooms;
    if (o->zoom.empty()) {
      for (int z = 0; z < lens.zoom_count(); ++z) zooms.push_back(z);
    } else {
      const int z = cli::zoom_index_for(lens, o->zoom, "info");
      if (z < 0) return cli::kUsage;
      zooms.push_back(z);
    }
    std::cout << "lens: " << (lens.name.empty() ? o->lens : lens.name) << "\n";
    if (!lens.source.empty()) std::cout << "source: " << lens.source << "\n";
    std::cout << "surfaces: " << lens.surfaces.size() << " (stop: surface " << lens.stop_index + 1 << ")\n";
    for (int z : zooms) {
      if (lens.zoom_count() > 1)
        std::cout << "\nzoom position " << z
                  << (lens.zoom_positions.empty() ? "" : " (" + lens.zoom_positions[std::size_t(z)] + ")") << ":\n";
      std::cout << frontend::format_first_order(frontend::first_order_data(lens, z, o->lambda_nm));
    }
    return cli::kOk;
  };
});

} // namespace
