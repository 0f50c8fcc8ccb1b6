// Command-line options of the compiler pipeline (compiler/driver), shared by every command that
// runs it: the scene overrides (what to model), the per-path degree choice, and the stage hook
// (--print-after, --time-passes). Header-only; the commands are the only users.
#pragma once
#include "commands.h"
#include "lens_input.h"

#include "compiler/driver/driver.h"

#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace polyc::cli {

struct SceneOptions {
  LoadFlags load; // --repair, --focus
  std::string lens, format, zoom, paths, band, parameterization, field_map;
  int degree = -1, threads = 0;
  double lambda_nm = -1, tolerance = -1, ghost_threshold = -1, auto_degree = -1;
  bool vary_wavelength = false, vary_zoom = false, sensor_direction = false, jacobian = false, no_stop_passes = false,
       no_transmittance = false;
};

// with_lens: the required LENS positional (commands that have their own leave it out);
// with_degree: --degree and --tolerance (commands that give those another meaning leave them out).
inline void add_scene_options(CLI::App& sub, SceneOptions& o, bool with_lens = true, bool with_degree = true) {
  if (with_lens) sub.add_option("lens", o.lens, "lens file: .lens, .fx, .dat, .zmx")->required();
  if (!sub.get_option_no_throw("--format"))
    sub.add_option("--format", o.format, "input format when the extension does not tell: lens | fx | dat | zmx")
        ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  if (!sub.get_option_no_throw("--repair")) add_load_options(sub, o.load);
  auto* g = sub.add_option_group("scene", "override the lens file's scene");
  if (with_degree)
    g->add_option("--degree,-d", o.degree, "total degree of the expansion 1..15 (default: the scene's, 3)")
        ->check(CLI::Range(1, 15));
  g->add_option("--lambda", o.lambda_nm, "fixed wavelength in nm")->check(CLI::PositiveNumber);
  g->add_flag("--vary-wavelength", o.vary_wavelength, "make the wavelength an input variable over the band");
  g->add_option("--band", o.band, "wavelength band MIN,MAX in nm (implies --vary-wavelength)");
  g->add_option("--zoom", o.zoom, "fixed zoom position: its name or 0-based index");
  g->add_flag("--vary-zoom", o.vary_zoom, "make the zoom position t in [0,1] an input variable");
  g->add_option("--paths", o.paths, "which paths: all | image | ghosts")
      ->check(CLI::IsMember({"all", "image", "ghosts"}));
  g->add_option("--parameterization", o.parameterization, "where inputs live: pupil (entrance pupil) | vertex")
      ->check(CLI::IsMember({"pupil", "vertex"}));
  g->add_option("--field-map", o.field_map,
                "direction inputs: cosines (dx, dy) | equidistant (theta_x, theta_y) | stereographic (stereo_x, "
                "stereo_y) | equisolid (equisolid_x, equisolid_y): field-angle coordinates for wide-angle and "
                "fisheye lenses | auto (the best of a small image-path fit of each)")
      ->check(CLI::IsMember({"cosines", "equidistant", "stereographic", "equisolid", "auto"}));
  g->add_flag("--sensor-direction", o.sensor_direction, "also output the direction dx, dy at the sensor");
  g->add_flag("--jacobian", o.jacobian,
              "also output the Jacobian of the sensor position (jac_x_<input>, jac_y_<input>)");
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
  g->add_option("--threads", o.threads, "threads for the expansion (default: one per core)")
      ->check(CLI::NonNegativeNumber);
}

// "MIN,MAX" in nm; throws std::invalid_argument with the option's name.
inline std::pair<double, double> parse_band(const std::string& text) {
  double lo = 0, hi = 0;
  char comma = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> lo >> comma >> hi) || comma != ',' || (in >> extra) || !(lo > 0) || !(hi > lo))
    throw std::invalid_argument("--band '" + text + "': expected MIN,MAX in nm with 0 < MIN < MAX");
  return {lo, hi};
}

// The pipeline options the scene flags ask for; throws std::invalid_argument for bad values.
inline driver::Options pipeline_options(const SceneOptions& o) {
  driver::Options p;
  driver::SceneOverrides& s = p.scene;
  if (o.degree > 0) s.degree = o.degree;
  if (o.lambda_nm > 0) s.lambda_nm = o.lambda_nm;
  if (!o.band.empty()) s.band = parse_band(o.band);
  if (o.vary_wavelength) s.vary_wavelength = true;
  if (!o.zoom.empty()) s.zoom = o.zoom;
  if (o.vary_zoom) s.vary_zoom = true;
  if (o.paths == "image") s.image_path = true, s.ghosts = false;
  if (o.paths == "ghosts") s.image_path = false, s.ghosts = true;
  if (o.paths == "all") s.image_path = s.ghosts = true;
  if (!o.parameterization.empty()) s.parameterization = o.parameterization;
  if (!o.field_map.empty()) s.field_map = o.field_map;
  if (o.sensor_direction) s.sensor_direction = true;
  if (o.jacobian) s.jacobian = true;
  if (o.no_stop_passes) s.stop_passes = false;
  if (o.no_transmittance) s.transmittance = false;
  if (o.tolerance >= 0) s.tolerance = o.tolerance;
  if (o.ghost_threshold >= 0) s.ghost_threshold = o.ghost_threshold;
  p.threads = o.threads;
  if (o.auto_degree > 0) {
    p.degree.chooser = driver::DegreeOptions::Chooser::tolerance;
    p.degree.criterion.tolerance_mm = o.auto_degree;
  }
  return p;
}

// --print-after=STAGE (repeatable, or a comma list; "all") and --time-passes.
struct StageHookOptions {
  std::vector<std::string> print_after;
  bool time_passes = false;

  // The instrumentation the options ask for (dumps on stderr); throws std::invalid_argument for
  // an unknown stage.
  driver::Instrumentation instrumentation() const {
    return driver::Instrumentation(print_after, print_after.empty() ? nullptr : &std::cerr);
  }
};

// with_back_end: the command compiles (its stages run on to plan, llvm, asm).
inline void add_stage_hook_options(CLI::App& sub, StageHookOptions& o, bool with_back_end) {
  std::vector<std::string> stages = driver::front_end_stages();
  if (with_back_end) stages.insert(stages.end(), driver::back_end_stages().begin(), driver::back_end_stages().end());
  stages.push_back("all");
  sub.add_option("--print-after", o.print_after,
                 "print the dump after a stage on stderr (repeatable, comma-separated, or all): " +
                     driver::stage_list(with_back_end))
      ->delimiter(',')
      ->check(CLI::IsMember(stages));
  if (!sub.get_option_no_throw("--time-passes"))
    sub.add_flag("--time-passes", o.time_passes, "print the time of every stage");
}

} // namespace polyc::cli
