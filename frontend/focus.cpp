// Sensor focus by the transfer matrix of the lens (see focus.h). An axial ray leaving the object
// at distance d with slope u reaches the first vertex at height d·u; after the lens it is
// (A d + B, C d + D)·u, and crosses the axis t = −(A d + B)/(C d + D) behind the last vertex.
#include "frontend/focus.h"

#include "frontend/paraxial.h"
#include "frontend/print.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace polyc::frontend {

std::string format_distance(double mm) {
  if (std::isinf(mm)) return mm > 0 ? "infinity" : "-infinity";
  return format_number(mm == 0 ? 0.0 : mm) + " mm";
}

double parse_focus_distance(const std::string& text) {
  if (text == "infinity" || text == "inf") return INFINITY;
  const std::string usage = "write infinity or a distance such as 2m, 150cm, 1500mm (a bare number is mm)";
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("'" + text + "' is not a focus distance: " + usage);
  }
  std::string unit = text.substr(used);
  while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
  double scale = 0;
  if (unit == "mm" || unit.empty()) scale = 1;
  else if (unit == "cm") scale = 10;
  else if (unit == "m") scale = 1000;
  else if (unit == "in") scale = 25.4;
  else throw std::invalid_argument("unknown length unit '" + unit + "' in '" + text + "': use mm, cm, m or in");
  if (!(value > 0) || !std::isfinite(value))
    throw std::invalid_argument("the focus distance must be positive (in front of the first vertex), got '" + text +
                                "'");
  return value * scale;
}

FocusResult sensor_for_object(const LensSystem& lens, double d) {
  FocusResult r;
  if (lens.surfaces.empty()) {
    r.problem = "the lens has no surfaces";
    return r;
  }
  if (std::isnan(d) || d == -INFINITY) {
    r.problem = "the object distance must be a number or infinity";
    return r;
  }
  const int n = int(lens.surfaces.size());
  for (int z = 0; z < lens.zoom_count(); ++z) {
    const Abcd m = transfer_matrix(lens, 0, n, z, Meridian::Y, kLambdaD_nm);
    double y, u; // the ray after the lens, per unit object slope (per unit height at infinity)
    if (std::isinf(d)) {
      y = m.a;
      u = m.c;
    } else {
      y = m.a * d + m.b;
      u = m.c * d + m.d;
    }
    const std::string where = lens.zoom_count() > 1 ? " at zoom position '" + lens.zoom_positions[size_t(z)] + "'"
                                                    : std::string();
    if (!std::isfinite(y) || !std::isfinite(u) || std::abs(u) < 1e-12 * std::max(1.0, std::abs(y))) {
      r.problem = "the image lies at infinity" + where +
                  (std::isinf(d) ? " (the lens is afocal)" : " (the object is in the front focal plane)") +
                  ": no sensor distance focuses it";
      return r;
    }
    const double t = -y / u;
    if (!(t > 0)) {
      char mm[32];
      std::snprintf(mm, sizeof mm, "%.6g", t == 0 ? 0.0 : -t);
      r.problem = "the image is virtual" + where + ", " + mm +
                  " mm in front of the last surface: no sensor behind the lens focuses it";
      return r;
    }
    r.sensor_distance.push_back(t);
  }
  r.ok = true;
  return r;
}

FocusResult focus_sensor(LensSystem& lens, double object_distance_mm) {
  FocusResult r = sensor_for_object(lens, object_distance_mm);
  if (!r.ok) return r;
  bool same = true;
  for (double t : r.sensor_distance) same = same && t == r.sensor_distance.front();
  lens.surfaces.back().thickness = same ? std::vector<double>{r.sensor_distance.front()} : r.sensor_distance;
  return r;
}

double in_focus_distance(const LensSystem& lens, int zoom) {
  if (lens.surfaces.empty()) return std::numeric_limits<double>::quiet_NaN();
  const int n = int(lens.surfaces.size());
  // First vertex → sensor: the sensor sees the axial object point d in front where A d + B = 0.
  const Abcd m = transfer_matrix(lens, 0, n, zoom, Meridian::Y, kLambdaD_nm, /*to_next_vertex=*/true);
  if (std::abs(m.a) < 1e-12 * std::max(1.0, std::abs(m.b))) return INFINITY;
  return -m.b / m.a;
}

} // namespace polyc::frontend
