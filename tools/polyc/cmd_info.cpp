// `polyc info LENS`: first-order data of the lens from its ABCD matrices (the y–nu engine,
// frontend/paraxial.h; tests check it against the image path's degree-1 Taylor expansion): focal
// length, back focus, principal planes, pupils, f-number, per zoom position; and the glass
// behind each surface (maker and name for a catalog glass), the reference wavelength and band,
// and the object distance the lens as given is focused at.
#include "commands.h"
#include "ray_command.h"

#include "frontend/focus.h"
#include "frontend/glass_catalog.h"
#include "frontend/paraxial.h"
#include "frontend/print.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace {
using namespace polyc;

// "OHARA S-BAH11 (catalog, code 667483)", "LAK9 1.691/54.8 (Abbe model)", "index 1.5".
std::string describe_medium(const Medium& m) {
  const Dispersion& d = m.dispersion;
  std::string label = m.name.empty() ? "" : m.name + " ";
  if (m.catalog)
    return (m.maker.empty() ? "" : m.maker + " ") + m.name + " (catalog, code " +
           std::to_string(frontend::glass_code(d.nd, d.vd)) + ")";
  switch (d.model) {
  case Dispersion::Model::Abbe:
    return label + frontend::format_number(d.nd) + "/" + frontend::format_number(d.vd) + " (Abbe model from nd/Vd)";
  case Dispersion::Model::Sellmeier: return label + "(Sellmeier coefficients)";
  case Dispersion::Model::Polynomial: return label + "(polynomial dispersion)";
  case Dispersion::Model::Constant: break;
  }
  return label + "index " + frontend::format_number(d.n_const) + " (no dispersion)";
}

void print_media(const LensSystem& lens, double lambda_nm) {
  std::cout << "media (behind each surface, index at " << frontend::format_number(lambda_nm) << " nm):\n";
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const Medium& m = lens.surfaces[i].medium;
    if (m.is_air() && m.name == "air") continue;
    char n[32];
    std::snprintf(n, sizeof n, "%.6f", m.index(lambda_nm));
    std::cout << "  surface " << i + 1 << ": " << describe_medium(m) << ", n " << n << "\n";
  }
}

// Where the lens as given is focused: the axial object distance whose paraxial image lies on
// its sensor.
std::string focus_text(const LensSystem& lens, int zoom) {
  const double d = frontend::in_focus_distance(lens, zoom);
  if (std::isinf(d)) return "infinity";
  if (std::isnan(d)) return "none";
  char buf[160];
  if (d > 0) std::snprintf(buf, sizeof buf, "an object %.4f mm in front of the first vertex", d);
  else
    std::snprintf(buf, sizeof buf,
                  "no real object: the sensor images a point %.4f mm behind the first vertex (a virtual object; "
                  "the sensor is nearer than the focus for infinity)",
                  d == 0 ? 0.0 : -d);
  return buf;
}

POLYC_COMMAND("info", "Print the paraxial data of a lens (from its ABCD matrix)", [](CLI::App& sub) {
  auto o = std::make_shared<cli::RayCommandOptions>();
  cli::add_ray_command_options(sub, *o, false);
  const CLI::Option* lambda_flag = sub.get_option("--lambda");
  sub.footer("Distances in mm, signed along +z (towards the sensor). Without --zoom every zoom position is listed.");
  return [o, lambda_flag]() -> int {
    const auto file = cli::load_lens_file(o->lens, o->format, nullptr, o->load);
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
    // The lens file's wavelength (a Zemax PWAV, a DSL scene) unless --lambda names one.
    const Scene& scene = file->scene;
    const double lambda = lambda_flag->count() > 0 ? o->lambda_nm : scene.lambda_nm;
    std::cout << "reference wavelength: " << frontend::format_number(scene.lambda_nm) << " nm, band "
              << frontend::format_number(scene.lambda_min_nm) << "-" << frontend::format_number(scene.lambda_max_nm)
              << " nm (the lens file's scene)\n";
    print_media(lens, lambda);
    for (int z : zooms) {
      if (lens.zoom_count() > 1)
        std::cout << "\nzoom position " << z
                  << (lens.zoom_positions.empty() ? "" : " (" + lens.zoom_positions[std::size_t(z)] + ")") << ":\n";
      std::cout << frontend::format_first_order(frontend::first_order_data(lens, z, lambda));
      std::cout << "in focus (paraxial, d line): " << focus_text(lens, z) << "\n";
    }
    return cli::kOk;
  };
});

} // namespace
