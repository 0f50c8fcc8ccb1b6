// Semantic and geometric validation of a LensFile (see validate.h).
#include "frontend/validate.h"

#include "frontend/paraxial.h"
#include "frontend/print.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace polyc::frontend {
namespace {

std::string fmt(double v) {
  // Messages show a few digits; the source has the exact text.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v == 0 ? 0.0 : v); // never "-0"
  return buf;
}

const SourceLoc& pick(const SourceLoc& preferred, const SourceLoc& fallback) {
  return preferred.line > 0 ? preferred : fallback;
}

// The height range in which a surface profile exists: beyond |R| a sphere has no points.
double max_height(const Surface& s) {
  if (s.shape == SurfaceShape::Flat || s.radius == 0) return INFINITY;
  double k = s.shape == SurfaceShape::Asphere ? s.asphere.conic : 0.0;
  if (1 + k <= 0) return INFINITY; // paraboloid / hyperboloid: defined everywhere
  return std::abs(s.radius) / std::sqrt(1 + k);
}

// Sag at height h in the x (meridian 0) or y (meridian 1) section: a cylinder is flat in
// the section along its axis.
double profile_sag(const Surface& s, double h, int meridian) {
  if ((s.shape == SurfaceShape::CylinderX && meridian == 0) || (s.shape == SurfaceShape::CylinderY && meridian == 1))
    return 0;
  return s.sag(h);
}

bool valid_index(double n) { return std::isfinite(n) && n >= 1.0 && n < 10.0; }
bool in_range(double x) { return std::isfinite(x) && std::abs(x) <= 1e12; }

// Errors and warnings at the best location known.
struct Report {
  DiagnosticEngine& diag;
  void error(const SourceLoc& l, std::string msg, int len = 1) const {
    diag.add({Diagnostic::Severity::Error, l, std::move(msg), len});
  }
  void warning(const SourceLoc& l, std::string msg, int len = 1) const {
    diag.add({Diagnostic::Severity::Warning, l, std::move(msg), len});
  }
};

// Where the fields of surface i were written; an unknown field points at the surface.
SurfaceFieldLocs field_locs(const LensSystem& lens, const SourceMap& map, size_t i) {
  SurfaceFieldLocs f = i < map.surfaces.size() ? map.surfaces[i] : SurfaceFieldLocs{};
  const SourceLoc& s = lens.surfaces[i].loc;
  if (f.radius.line == 0) f.radius = s;
  if (f.thickness.line == 0) f.thickness = s;
  if (f.medium.line == 0) f.medium = s;
  if (f.semi_aperture.line == 0) f.semi_aperture = s;
  return f;
}

// " at zoom position 'tele'" for a zoom lens, "" otherwise.
std::string at_zoom(const LensSystem& lens, int zooms, int z) {
  return zooms > 1 ? " at zoom position '" + lens.zoom_positions[size_t(z)] + "'" : std::string();
}

// The wavelengths the scene uses: its band when the wavelength varies, else the one wavelength.
struct WavelengthRange {
  double lo, hi;
};
WavelengthRange scene_wavelengths(const Scene& scene) {
  return scene.vary_wavelength ? WavelengthRange{scene.lambda_min_nm, scene.lambda_max_nm}
                               : WavelengthRange{scene.lambda_nm, scene.lambda_nm};
}

// Zoom position names are unique.
void check_zoom_names(const LensSystem& lens, const SourceLoc& lens_loc, const Report& report) {
  std::set<std::string> names;
  for (const auto& z : lens.zoom_positions)
    if (!names.insert(z).second) report.error(lens_loc, "zoom position '" + z + "' is declared twice");
}

// Exactly one aperture stop; sets lens.stop_index to it.
void find_stop(LensSystem& lens, const SourceLoc& lens_loc, const Report& report) {
  lens.stop_index = -1;
  for (size_t i = 0; i < lens.surfaces.size(); ++i) {
    if (!lens.surfaces[i].is_stop) continue;
    if (lens.stop_index < 0) {
      lens.stop_index = int(i);
    } else {
      report.error(lens.surfaces[i].loc,
                   "a second aperture stop (surface " + std::to_string(i + 1) +
                       "): a lens has exactly one; make this a `surface`",
                   4);
      report.diag.add({Diagnostic::Severity::Note, lens.surfaces[size_t(lens.stop_index)].loc,
                       "the first stop is surface " + std::to_string(lens.stop_index + 1), 4});
    }
  }
  if (lens.stop_index < 0)
    report.error(lens_loc, "the lens has no aperture stop: mark one surface as `stop { ... }` (for an iris "
                           "between elements: `stop { flat thickness T semi_aperture R }`)");
}

// Every number within the range the DSL can write (imports could hold anything finite).
bool numbers_in_range(const Surface& s) {
  bool ok = in_range(s.radius) && in_range(s.semi_aperture) && in_range(s.asphere.conic) && in_range(s.coating.index) &&
            in_range(s.coating.design_wavelength_nm) && in_range(s.iris.rotation_deg);
  for (double a : s.asphere.a) ok = ok && in_range(a);
  for (const CoatingFilm& f : s.coating.layers) ok = ok && in_range(f.index) && in_range(f.thickness_nm);
  for (double t : s.thickness) ok = ok && in_range(t);
  for (double b : s.medium.dispersion.B) ok = ok && in_range(b);
  for (double c : s.medium.dispersion.C) ok = ok && in_range(c);
  return ok && in_range(s.medium.dispersion.nd) && in_range(s.medium.dispersion.vd) &&
         in_range(s.medium.dispersion.n_const);
}

// Shape and radius: a curved shape needs a radius; a flat one keeps radius 0.
void check_shape(Surface& s, const SurfaceFieldLocs& f, const std::string& which, const Report& report) {
  if (!std::isfinite(s.radius)) report.error(f.radius, which + ": the radius is not a finite number");
  if ((s.shape == SurfaceShape::Spherical || s.shape == SurfaceShape::CylinderX ||
       s.shape == SurfaceShape::CylinderY) &&
      s.radius == 0)
    report.error(f.radius, which + ": radius 0 does not describe a curved surface; write `flat` for a plane");
  if (s.shape == SurfaceShape::Flat && s.radius != 0) s.radius = 0;
  if (s.shape == SurfaceShape::Asphere)
    for (double a : s.asphere.a)
      if (!std::isfinite(a) || !std::isfinite(s.asphere.conic))
        report.error(f.radius, which + ": aspheric coefficients must be finite");
}

// The semi-aperture is positive and within the height the profile exists.
void check_semi_aperture(const Surface& s, const SurfaceFieldLocs& f, const std::string& which, const Report& report,
                         bool hint_repair) {
  if (!(s.semi_aperture > 0)) {
    report.error(f.semi_aperture, which + ": the semi-aperture must be positive (it is the clear radius in mm), got " +
                                      fmt(s.semi_aperture));
  } else if (s.semi_aperture > max_height(s) * (1 + 1e-12)) {
    report.error(f.semi_aperture, which + ": semi-aperture " + fmt(s.semi_aperture) +
                                      " mm is larger than the surface can be (|radius| " + fmt(max_height(s)) +
                                      " mm): reduce it below the radius" +
                                      (hint_repair ? std::string(", or load with --repair to clamp it") : ""));
  }
}

// One thickness, or one per zoom position, all finite.
void check_thickness(const Surface& s, int zooms, const SurfaceFieldLocs& f, const std::string& which,
                     const Report& report) {
  if (s.thickness.empty()) {
    report.error(f.thickness, which + ": missing thickness");
  } else if (int(s.thickness.size()) != 1 && int(s.thickness.size()) != zooms) {
    report.error(f.thickness, which + ": " + std::to_string(s.thickness.size()) +
                                  " thickness values, but the lens has " + std::to_string(zooms) +
                                  " zoom positions: give one value or one per position");
  }
  for (double t : s.thickness)
    if (!std::isfinite(t)) report.error(f.thickness, which + ": the thickness is not a finite number");
}

// The medium's model parameters, its index over the scene's wavelengths, and the range where
// its dispersion model holds.
void check_medium(const Surface& s, const Scene& scene, const SurfaceFieldLocs& f, const std::string& which,
                  const Report& report) {
  const Dispersion& d = s.medium.dispersion;
  if (d.model == Dispersion::Model::Abbe) {
    if (!valid_index(d.nd))
      report.error(f.medium, which + ": nd " + fmt(d.nd) + " is not a refractive index (1 <= nd < 10)");
    if (!(d.vd > 0) || !std::isfinite(d.vd))
      report.error(f.medium, which + ": the Abbe number Vd must be positive, got " + fmt(d.vd) +
                                 " (write `medium index N` for a medium without dispersion)");
  } else if (d.model == Dispersion::Model::Constant) {
    if (!valid_index(d.n_const))
      report.error(f.medium, which + ": index " + fmt(d.n_const) + " is not a refractive index (1 <= n < 10)");
  }
  const auto [lo, hi] = scene_wavelengths(scene);
  if (d.model == Dispersion::Model::Sellmeier || d.model == Dispersion::Model::Polynomial ||
      (d.model == Dispersion::Model::Abbe && valid_index(d.nd) && d.vd > 0 && std::isfinite(d.vd))) {
    // The index must stay physical over the wavelengths the scene uses.
    bool ok = true;
    for (double l : {kLambdaD_nm, lo, hi, 0.5 * (lo + hi)})
      if (!(l > 0) || !valid_index(s.medium.index(l))) ok = false;
    if (!ok)
      report.error(f.medium, which + ": the dispersion of '" + s.medium.display_name() +
                                 "' gives no valid refractive index (1 <= n < 10) in " + fmt(lo) + "–" + fmt(hi) +
                                 " nm");
  }
  // The scene's wavelengths must lie where the dispersion model was fitted: a Sellmeier fit is
  // not a physical law, and extrapolating it silently gives plausible-looking wrong indices.
  if (d.model != Dispersion::Model::Constant && (lo < d.lambda_min_nm || hi > d.lambda_max_nm))
    report.error(f.medium, which + ": the scene's wavelengths " + fmt(lo) + "–" + fmt(hi) +
                               " nm reach beyond the range of '" + s.medium.display_name() + "' (" +
                               fmt(d.lambda_min_nm) + "–" + fmt(d.lambda_max_nm) +
                               " nm, where its dispersion model is valid); narrow the scene's band or wavelength");
}

// A coating needs physical numbers; only the stop has an iris, of 3 to 64 blades.
void check_coating_and_iris(const Surface& s, const std::string& which, const Report& report) {
  if (s.coating.present && (!valid_index(s.coating.index) || !(s.coating.design_wavelength_nm > 0)))
    report.error(s.loc, which + ": the coating needs an index >= 1 and a positive design wavelength");
  for (const CoatingFilm& f : s.coating.layers)
    if (!valid_index(f.index) || !(f.thickness_nm >= 0))
      report.error(s.loc, which + ": a coating layer needs an index in [1, 10) and a thickness >= 0 nm");
  if (s.iris.blades != 0 && (s.iris.blades < 3 || s.iris.blades > 64))
    report.error(s.loc, which + ": an iris has 3 to 64 blades (or is circular), got " + std::to_string(s.iris.blades));
  if (!s.is_stop && s.iris.blades != 0) report.error(s.loc, which + ": only the aperture stop has an iris");
  if (!std::isfinite(s.iris.rotation_deg)) report.error(s.loc, which + ": the iris rotation must be finite");
}

// Neighbouring surfaces that cross inside their common clear aperture (one error per pair, at
// the first zoom position where they do).
void check_crossings(const LensSystem& lens, const SourceMap& map, const Report& report,
                     const std::vector<bool>& geometry_ok, bool hint_repair) {
  const int zooms = lens.zoom_count();
  for (size_t i = 0; i + 1 < lens.surfaces.size(); ++i) {
    if (!geometry_ok[i] || !geometry_ok[i + 1]) continue;
    for (int z = 0; z < zooms; ++z) {
      double h = 0;
      const double gap = minimum_gap(lens, int(i), z, &h);
      if (!(gap < -1e-9)) continue;
      const std::string where = at_zoom(lens, zooms, z);
      const SourceLoc at = field_locs(lens, map, i).thickness;
      if (h == 0)
        report.error(at, "surface " + std::to_string(i + 1) + ": negative axial thickness " + fmt(gap) + " mm" + where +
                             ": the next surface would lie in front of this one");
      else
        report.error(at, "surfaces " + std::to_string(i + 1) + " and " + std::to_string(i + 2) + " overlap" + where +
                             ": the edge thickness at height " + fmt(h) + " mm is " + fmt(gap) + " mm (axial " +
                             fmt(lens.surfaces[i].thickness_at(z)) +
                             " mm); increase the thickness or reduce the semi-apertures" +
                             (hint_repair ? std::string(" (--repair reduces them to where the surfaces meet)") : ""));
      break;
    }
  }
}

// The sensor lies behind the last surface (else a warning: a virtual image) and has a size.
void check_sensor(const LensSystem& lens, const SourceMap& map, const Report& report) {
  const int zooms = lens.zoom_count();
  for (int z = 0; z < zooms; ++z) {
    const double t = lens.surfaces.back().thickness_at(z);
    if (!(t > 0)) {
      report.warning(field_locs(lens, map, lens.surfaces.size() - 1).thickness,
                     "the sensor lies " + (t == 0 ? std::string("on") : fmt(-t) + " mm in front of") +
                         " the last surface" + at_zoom(lens, zooms, z) +
                         " (a virtual image: this lens does not form a real image on the sensor)");
      break;
    }
  }
  if (!(lens.sensor.width > 0 && lens.sensor.height > 0 && in_range(lens.sensor.width) && in_range(lens.sensor.height)))
    report.error(map.lens, "the sensor needs a positive width and height");
}

// The scene: degree, wavelengths, zoom, tolerances, parameterization, paths.
void check_scene(const Scene& sc, int zooms, const SourceMap& map, const Report& report) {
  const SourceLoc& lens_loc = map.lens;
  const SourceLoc& degree_loc = pick(map.scene_degree, lens_loc);
  const SourceLoc& band_loc = pick(map.scene_band, lens_loc);
  const SourceLoc& zoom_loc = pick(map.scene_zoom, lens_loc);
  if (sc.degree < 1 || sc.degree > 15)
    report.error(degree_loc, "degree " + std::to_string(sc.degree) +
                                 " is out of range: use 1 to 15 (odd degrees 3, 5, 7 are typical)");
  if (!(sc.lambda_nm >= 200 && sc.lambda_nm <= 3000))
    report.error(band_loc, "wavelength " + fmt(sc.lambda_nm) + " nm is outside 200–3000 nm");
  if (!(sc.lambda_min_nm >= 200 && sc.lambda_max_nm <= 3000 && sc.lambda_min_nm < sc.lambda_max_nm))
    report.error(band_loc, "the wavelength band " + fmt(sc.lambda_min_nm) + "–" + fmt(sc.lambda_max_nm) +
                               " nm must be increasing and within 200–3000 nm");
  if (sc.zoom < 0 || sc.zoom >= zooms)
    report.error(zoom_loc, "zoom position " + std::to_string(sc.zoom) + " does not exist (the lens has " +
                               std::to_string(zooms) + ")");
  if (sc.vary_zoom && zooms < 2)
    report.error(zoom_loc, "`vary [zoom]` needs a zoom lens: declare `zoom [a, b, ...]` positions in the lens");
  if (!(sc.tolerance >= 0) || !(sc.ghost_threshold >= 0))
    report.error(lens_loc, "tolerance and ghost_threshold must be >= 0");
  if (sc.parameterization != "pupil" && sc.parameterization != "vertex")
    report.error(lens_loc, "inputs must be `pupil` or `vertex`, got '" + sc.parameterization + "'");
  if (!sc.image_path && !sc.ghosts) report.warning(lens_loc, "the scene models no paths (`paths []`)");
}

} // namespace

double minimum_gap(const LensSystem& lens, int i, int zoom, double* at_height) {
  const Surface& a = lens.surfaces[size_t(i)];
  const Surface& b = lens.surfaces[size_t(i) + 1];
  const double hmax = std::min({a.semi_aperture, b.semi_aperture, max_height(a), max_height(b)});
  const double t = a.thickness_at(zoom);
  double best = t, best_h = 0;
  // Sags are smooth; 64 samples catch an asphere's wiggle as well as a sphere's rim.
  constexpr int kSamples = 64;
  for (int k = 1; k <= kSamples; ++k) {
    const double h = hmax * k / kSamples;
    for (int m = 0; m < 2; ++m) {
      const double za = profile_sag(a, h, m), zb = profile_sag(b, h, m);
      if (!std::isfinite(za) || !std::isfinite(zb)) continue;
      const double gap = t + zb - za;
      if (gap < best) {
        best = gap;
        best_h = h;
      }
    }
  }
  if (at_height) *at_height = best_h;
  return best;
}

double overlap_free_height(const LensSystem& lens, int i) {
  const Surface& a = lens.surfaces[size_t(i)];
  const Surface& b = lens.surfaces[size_t(i) + 1];
  const double hmax = std::min({a.semi_aperture, b.semi_aperture, max_height(a), max_height(b)});
  auto clear_to = [&](double h) { // no crossing at heights up to h, at every zoom position
    constexpr int kSamples = 64;
    for (int z = 0; z < lens.zoom_count(); ++z) {
      const double t = a.thickness_at(z);
      if (t < 0) return false;
      for (int k = 1; k <= kSamples; ++k)
        for (int m = 0; m < 2; ++m) {
          const double hk = h * k / kSamples;
          const double za = profile_sag(a, hk, m), zb = profile_sag(b, hk, m);
          if (std::isfinite(za) && std::isfinite(zb) && t + zb - za < 0) return false;
        }
    }
    return true;
  };
  if (clear_to(hmax)) return hmax;
  double lo = 0, hi = hmax;
  for (int it = 0; it < 48; ++it) {
    const double mid = 0.5 * (lo + hi);
    (clear_to(mid) ? lo : hi) = mid;
  }
  // Round down to 0.01 mm; the sampled test is not strictly monotone in h, so step down a
  // bounded number of times and fall back to the verified bisection bound.
  double h = std::floor(lo * 100) / 100;
  for (int step = 0; step < 100 && h > 0; ++step, h -= 0.01)
    if (clear_to(h)) return h;
  return lo;
}

void validate(LensFile& file, const SourceMap& map, DiagnosticEngine& diag, bool hint_repair) {
  LensSystem& lens = file.lens;
  const Report report{diag};
  const SourceLoc& lens_loc = map.lens;

  // A lens at all, and not too large to check.
  if (lens.surfaces.empty()) {
    report.error(lens_loc, "the lens has no surfaces: add at least one `surface { ... }` and a `stop { ... }`");
    return;
  }
  if (int(lens.surfaces.size()) > 512) {
    report.error(lens_loc, "too many surfaces (" + std::to_string(lens.surfaces.size()) + "; at most 512)");
    return;
  }

  // Lens-wide declarations.
  check_zoom_names(lens, lens_loc, report);
  const int zooms = lens.zoom_count();
  find_stop(lens, lens_loc, report);

  // Each surface on its own. Every check runs; the geometry of the whole lens below skips only
  // the surfaces whose own shape or thickness is broken (the rest are still checked).
  std::vector<bool> geometry_ok(lens.surfaces.size(), true);
  for (size_t i = 0; i < lens.surfaces.size(); ++i) {
    Surface& s = lens.surfaces[i];
    const SurfaceFieldLocs f = field_locs(lens, map, i);
    const std::string which = "surface " + std::to_string(i + 1);
    if (!numbers_in_range(s)) {
      report.error(s.loc, which + ": a number is out of range (|x| <= 1e12 in mm)");
      geometry_ok[i] = false;
      continue;
    }
    const int before = diag.error_count();
    check_shape(s, f, which, report);
    check_thickness(s, zooms, f, which, report);
    if (diag.error_count() > before) geometry_ok[i] = false;
    check_semi_aperture(s, f, which, report, hint_repair);
    if (!(s.semi_aperture > 0)) geometry_ok[i] = false;
    check_medium(s, file.scene, f, which, report);
    check_coating_and_iris(s, which, report);
  }

  // Geometry of the whole lens, then the scene.
  check_crossings(lens, map, report, geometry_ok, hint_repair);
  if (geometry_ok.back()) check_sensor(lens, map, report);
  check_scene(file.scene, zooms, map, report);
}

std::vector<std::string> validate_lens_file(LensFile& file) {
  std::string file_name = file.lens.surfaces.empty() ? std::string("<lens>") : file.lens.surfaces[0].loc.file;
  if (file_name.empty()) file_name = "<lens>";
  DiagnosticEngine diag(file_name, "");
  SourceMap map;
  validate(file, map, diag);
  diag.throw_if_errors();
  return diag.rendered_warnings();
}

} // namespace polyc::frontend
