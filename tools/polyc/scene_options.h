// Command-line overrides of the lens file's scene (what to model) shared by the commands that
// build light paths: emit --emit=paths|poly, stats LENS, trace/eval --path. Header-only.
#pragma once
#include "commands.h"
#include "lens_input.h"

#include "compiler/paths/model.h"
#include "frontend/load.h"

#include <iostream>
#include <optional>
#include <sstream>
#include <string>

namespace polyc::cli {

struct SceneOptions {
  std::string lens, format, zoom, paths, band, parameterization;
  int degree = -1, threads = 0;
  double lambda_nm = -1, tolerance = -1, ghost_threshold = -1, auto_degree = -1;
  bool vary_wavelength = false, vary_zoom = false, sensor_direction = false, jacobian = false,
       no_stop_passes = false, no_transmittance = false;
};

// with_lens: the required LENS positional (commands that have their own leave it out);
// with_degree: --degree and --tolerance (commands that give those another meaning leave them out).
inline void add_scene_options(CLI::App& sub, SceneOptions& o, bool with_lens = true, bool with_degree = true) {
  if (with_lens) sub.add_option("lens", o.lens, "lens file: .lens, .fx, .dat, .zmx")->required();
  if (!sub.get_option_no_throw("--format"))
    sub.add_option("--format", o.format, "input format when the extension does not tell: lens | fx | dat | zmx")
        ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  auto* g = sub.add_option_group("scene", "override the lens file's scene");
  if (with_degree)
    g->add_option("--degree,-d", o.degree, "total degree of the expansion 1..15 (default: the scene's, 3)")
        ->check(CLI::Range(1, 15));
  g->add_option("--lambda", o.lambda_nm, "fixed wavelength in nm")->check(CLI::PositiveNumber);
  g->add_flag("--vary-wavelength", o.vary_wavelength, "make the wavelength an input variable over the band");
  g->add_option("--band", o.band, "wavelength band MIN,MAX in nm (implies --vary-wavelength)");
  g->add_option("--zoom", o.zoom, "fixed zoom position: its name or 0-based index");
  g->add_flag("--vary-zoom", o.vary_zoom, "make the zoom position t in [0,1] an input variable");
  g->add_option("--paths", o.paths, "which paths: all | image | ghosts")->check(CLI::IsMember({"all", "image", "ghosts"}));
  g->add_option("--parameterization", o.parameterization, "where inputs live: pupil (entrance pupil) | vertex")
      ->check(CLI::IsMember({"pupil", "vertex"}));
  g->add_flag("--sensor-direction", o.sensor_direction, "also output the direction dx, dy at the sensor");
  g->add_flag("--jacobian", o.jacobian, "also output the Jacobian of the sensor position (jac_x_<input>, jac_y_<input>)");
  g->add_flag("--no-stop-passes", o.no_stop_passes, "do not output the positions at the stop passes");
  g->add_flag("--no-transmittance", o.no_transmittance, "do not output the transmittance T");
  g->add_option(with_degree ? "--tolerance" : "--prune", o.tolerance,
                "prune terms whose summed contribution stays below this: mm for positions, relative for other outputs")
      ->check(CLI::NonNegativeNumber);
  g->add_option("--ghost-threshold", o.ghost_threshold,
                "cull ghosts whose estimated energy on the sensor (fraction of the light entering) is below this")
      ->check(CLI::NonNegativeNumber);
  g->add_option("--auto-degree", o.auto_degree,
                "per path, the lowest degree whose sensor position is within this many mm of the exact trace "
                "on sample rays (up to --degree)")
      ->check(CLI::PositiveNumber);
  g->add_option("--threads", o.threads, "threads for the expansion (default: one per core)")->check(CLI::NonNegativeNumber);
}


// The scene of the lens file with the command-line overrides; throws std::invalid_argument with a
// message for bad values.
inline Scene effective_scene(const LensFile& file, const SceneOptions& o) {
  Scene s = file.scene;
  if (o.degree > 0) s.degree = o.degree;
  if (o.lambda_nm > 0) s.lambda_nm = o.lambda_nm;
  if (!o.band.empty()) {
    double lo = 0, hi = 0;
    char comma = 0;
    std::istringstream in(o.band);
    if (!(in >> lo >> comma >> hi) || comma != ',' || !(lo > 0) || !(hi > lo))
      throw std::invalid_argument("--band '" + o.band + "': expected MIN,MAX in nm with 0 < MIN < MAX");
    s.lambda_min_nm = lo;
    s.lambda_max_nm = hi;
    s.vary_wavelength = true;
  }
  if (o.vary_wavelength) s.vary_wavelength = true;
  if (!o.zoom.empty()) {
    int z = file.lens.zoom_index(o.zoom);
    if (z < 0) {
      try {
        std::size_t used = 0;
        z = std::stoi(o.zoom, &used);
        if (used != o.zoom.size()) z = -1;
      } catch (const std::exception&) {
        z = -1;
      }
    }
    if (z < 0 || z >= file.lens.zoom_count())
      throw std::invalid_argument("no zoom position '" + o.zoom + "' (the lens has " +
                                  std::to_string(file.lens.zoom_count()) + ")");
    s.zoom = z;
    s.vary_zoom = false;
  }
  if (o.vary_zoom) s.vary_zoom = true;
  if (o.paths == "image") s.image_path = true, s.ghosts = false;
  if (o.paths == "ghosts") s.image_path = false, s.ghosts = true;
  if (o.paths == "all") s.image_path = s.ghosts = true;
  if (!o.parameterization.empty()) s.parameterization = o.parameterization;
  if (o.sensor_direction) s.out_sensor_direction = true;
  if (o.jacobian) s.out_jacobian = true;
  if (o.no_stop_passes) s.out_stop_passes = false;
  if (o.no_transmittance) s.out_transmittance = false;
  if (o.tolerance >= 0) s.tolerance = o.tolerance;
  if (o.ghost_threshold >= 0) s.ghost_threshold = o.ghost_threshold;
  return s;
}

inline paths::ModelOptions model_options(const SceneOptions& o) {
  paths::ModelOptions m;
  m.threads = o.threads;
  if (o.auto_degree > 0) {
    m.auto_degree = true;
    m.degree_tolerance = o.auto_degree;
  }
  return m;
}

} // namespace polyc::cli
