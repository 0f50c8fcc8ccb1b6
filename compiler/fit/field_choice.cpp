// The field map of a lens by a small fit in each.
#include "compiler/fit/field_choice.h"

#include "compiler/optics/field_map.h"
#include "compiler/paths/expand.h"
#include "polyc/polyc.h"

#include <cstdio>

namespace polyc::fit {

FieldMapChoice choose_field_map(const LensSystem& lens, const Scene& scene, int degree, PathFitOptions options,
                                std::size_t rays) {
  options.training = options.test = rays;
  options.pool = options.fit.norm == Norm::Minimax ? 5 * rays : 0;
  options.exchange.rounds = 3;
  options.measure_taylor = false;
  options.fit.outputs = {POLYC_OUTPUT_X, POLYC_OUTPUT_Y};
  FieldMapChoice choice;
  double best = HUGE_VAL;
  for (optics::FieldMap m : {optics::FieldMap::Cosines, optics::FieldMap::Equidistant, optics::FieldMap::Stereographic,
                             optics::FieldMap::Equisolid}) {
    FieldMapTrial t;
    t.map = optics::field_map_name(m);
    Scene s = scene;
    s.field_map = t.map;
    s.ghosts = false;
    s.image_path = true;
    s.out_transmittance = s.out_sensor_direction = s.out_jacobian = false;
    s.out_stop_passes = options.stop_plane; // the stop plane relabels rays by their stop pass
    try {
      const paths::ExpansionSetup setup = paths::make_setup(lens, s, degree);
      const paths::LightPath path = paths::image_path(lens, setup.path_options);
      const PathFit f = fit_path(path, setup, paths::expand_path(path, setup), options);
      t.ok = f.fitted.has_position;
      t.max_error = f.fitted.position_max;
      t.rms_error = f.fitted.position_rms;
    } catch (const std::exception& e) {
      t.note = e.what();
    }
    if (t.ok && t.max_error < best) { // strictly better: ties keep the earlier (simpler) map
      best = t.max_error;
      choice.map = t.map;
    }
    choice.trials.push_back(std::move(t));
  }
  return choice;
}

std::string describe(const FieldMapChoice& choice, int degree, std::size_t rays) {
  std::string s = "field map auto (image path, degree " + std::to_string(degree) + ", " + std::to_string(rays) +
                  " rays): " + choice.map + " (";
  for (std::size_t k = 0; k < choice.trials.size(); ++k) {
    const FieldMapTrial& t = choice.trials[k];
    char b[96];
    if (t.ok) std::snprintf(b, sizeof b, "%s %.4g um", t.map.c_str(), 1e3 * t.max_error);
    else std::snprintf(b, sizeof b, "%s failed", t.map.c_str());
    s += (k ? ", " : "") + std::string(b);
  }
  return s + " max)";
}

} // namespace polyc::fit
