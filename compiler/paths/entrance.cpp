// The entrance plane and the input normalization of every path.
#include "compiler/paths/entrance.h"

#include "frontend/paraxial.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace polyc::paths {
namespace {

using frontend::Meridian;

struct PupilMeridian {
  bool ok = false;
  double z = 0, radius = 0;
};

// y_stop = A y0 + B u0 for a ray (y0, u0) at the first vertex: a ray aimed at the pupil centre,
// x0 = -z u0, reaches the stop centre when z = B / A; the pupil radius is r_stop / |A|.
PupilMeridian pupil_in(const LensSystem& lens, int zoom, Meridian m, double lambda) {
  PupilMeridian p;
  const int s = lens.stop_index;
  if (s < 0 || s >= int(lens.surfaces.size())) return p;
  const double n0 = lens.object_medium.index(lambda);
  auto height_at_stop = [&](frontend::ParaxialRay r) {
    frontend::ParaxialRay at = frontend::trace_paraxial(lens, r, 0, s, zoom, m, lambda);
    if (s == 0) return r.y;
    const double n = lens.medium_before(s).index(lambda);
    return at.y + lens.surfaces[size_t(s) - 1].thickness_at(zoom) * at.nu / n;
  };
  const double a = height_at_stop({1.0, 0.0});
  const double b = height_at_stop({0.0, n0}); // u0 = 1
  if (!(std::abs(a) > 1e-9) || !std::isfinite(a) || !std::isfinite(b)) return p;
  p.z = b / a;
  p.radius = lens.surfaces[size_t(s)].semi_aperture / std::abs(a);
  p.ok = std::isfinite(p.z) && p.radius > 0;
  return p;
}

// Largest direction component of the light that reaches the sensor edge in this meridian.
double field_direction(const LensSystem& lens, int zoom, Meridian m, double lambda, double half_size,
                       std::vector<std::string>& notes) {
  const frontend::ParaxialData d = frontend::paraxial_data(lens, zoom, m, lambda);
  double f = std::abs(d.efl);
  if (d.afocal || !std::isfinite(f) || f < 1e-6) {
    notes.push_back("afocal in one meridian: field direction range set to 0.1");
    return 0.1;
  }
  return std::sin(std::atan(half_size / f));
}

} // namespace

double centre_wavelength(const Scene& scene) {
  return scene.vary_wavelength ? 0.5 * (scene.lambda_min_nm + scene.lambda_max_nm) : scene.lambda_nm;
}

EntrancePlane entrance_plane(const LensSystem& lens, const Scene& scene) {
  EntrancePlane e;
  e.parameterization = scene.parameterization;
  e.field_map = optics::parse_field_map(scene.field_map);
  const double lambda = centre_wavelength(scene);
  // The mid zoom position stands for the range when the zoom varies (t = 0.5).
  const int zoom = scene.vary_zoom ? lens.zoom_count() / 2 : scene.zoom;
  e.max_dx = field_direction(lens, zoom, Meridian::X, lambda, 0.5 * lens.sensor.width, e.notes);
  e.max_dy = field_direction(lens, zoom, Meridian::Y, lambda, 0.5 * lens.sensor.height, e.notes);
  const PupilMeridian px = pupil_in(lens, zoom, Meridian::X, lambda);
  const PupilMeridian py = pupil_in(lens, zoom, Meridian::Y, lambda);
  e.pupil_z_x = px.z;
  e.pupil_z_y = py.z;
  if (e.parameterization == "pupil" && px.ok && py.ok) {
    e.z = 0.5 * (px.z + py.z);
    e.radius_x = px.radius;
    e.radius_y = py.radius;
    return e;
  }
  if (e.parameterization == "pupil")
    e.notes.push_back("no paraxial entrance pupil (no stop, or the stop is imaged to infinity): "
                      "inputs at the first vertex instead");
  else if (e.parameterization != "vertex")
    e.notes.push_back("unknown parameterization '" + e.parameterization + "': using vertex");
  e.parameterization = "vertex";
  e.z = 0;
  double r = lens.surfaces.empty() ? 0.0 : lens.surfaces.front().semi_aperture;
  if (!(r > 0)) r = 1.0;
  e.radius_x = e.radius_y = r;
  return e;
}

double field_coordinate_scale(const EntrancePlane& plane, double max_d) {
  const double s = std::min(1.0, std::hypot(plane.max_dx, plane.max_dy));
  return max_d * optics::field_factor(plane.field_map, s, std::sqrt(1.0 - s * s));
}

optics::ExpansionSpace expansion_space(const EntrancePlane& plane, const Scene& scene, int degree) {
  optics::ExpansionSpace space;
  space.degree = degree;
  space.field_map = plane.field_map;
  space.scale = {plane.radius_x, plane.radius_y, field_coordinate_scale(plane, plane.max_dx),
                 field_coordinate_scale(plane, plane.max_dy)}; // about the axis
  space.lambda_nm = centre_wavelength(scene);
  if (scene.vary_wavelength) space.lambda_scale = 0.5 * (scene.lambda_max_nm - scene.lambda_min_nm);
  // A fixed zoom is in the path's distances already (PathOptions::zoom); a varying one is t ∈ [0, 1].
  if (scene.vary_zoom) {
    space.zoom = 0.5;
    space.zoom_scale = 0.5;
  }
  return space;
}

VariableLayout variable_layout(const Scene& scene) {
  optics::ExpansionSpace space;
  if (scene.vary_wavelength) space.lambda_scale = 1;
  if (scene.vary_zoom) space.zoom_scale = 1;
  VariableLayout l;
  l.lambda = space.lambda_variable();
  l.zoom = space.zoom_variable();
  l.count = space.variables();
  return l;
}

std::vector<poly::Variable> input_variables(const EntrancePlane& plane, const Scene& scene) {
  return expansion_space(plane, scene).inputs();
}

} // namespace polyc::paths
