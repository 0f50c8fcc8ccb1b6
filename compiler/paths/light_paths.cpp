// Path enumeration: the event list of the image path and of each two-bounce ghost.
#include "compiler/paths/light_paths.h"

#include "frontend/print.h"

#include "polyc/polyc.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace polyc::paths {
namespace {

using optics::Event;
using optics::EventKind;

optics::Shape to_optics_shape(SurfaceShape s) {
  switch (s) {
  case SurfaceShape::Spherical: return optics::Shape::Spherical;
  case SurfaceShape::Flat: return optics::Shape::Flat;
  case SurfaceShape::CylinderX: return optics::Shape::CylinderX;
  case SurfaceShape::CylinderY: return optics::Shape::CylinderY;
  case SurfaceShape::Asphere: return optics::Shape::Asphere;
  }
  return optics::Shape::Flat;
}

bool is_pure_aperture(const LensSystem& lens, int i) {
  const Surface& s = lens.surfaces[size_t(i)];
  return s.is_stop && s.shape == SurfaceShape::Flat && s.medium == lens.medium_before(i);
}

// Builds one path event by event, keeping the `beyond` table parallel to the events.
class PathBuilder {
public:
  PathBuilder(const LensSystem& lens, const PathOptions& options, LightPath& out)
      : lens_(lens), options_(options), out_(out) {}

  // Two events (interaction, flight) per surface passed, plus the records.
  void reserve(size_t surface_passes) {
    out_.path.events.reserve(2 * surface_passes + 8);
    out_.beyond.reserve(2 * surface_passes + 8);
  }

  // Free flight in `medium` from vertex `from` to vertex `to` (the sensor is vertex N).
  // Backwards (to < from) the distance is negative.
  void propagate_between(int from, int to) {
    const int lo = std::min(from, to), hi = std::max(from, to);
    const double sign = to > from ? 1.0 : -1.0;
    Event e;
    e.kind = EventKind::Propagate;
    e.surface = lo; // the thickness that belongs to surface `lo`
    for (int k = lo; k < hi; ++k) {
      const Surface& s = lens_.surfaces[size_t(k)];
      if (options_.vary_zoom && s.thickness.size() > 1) {
        const ZoomQuadratic q = zoom_quadratic(s, lens_.zoom_count());
        e.distance += sign * q.c0;
        e.distance_t1 += sign * q.c1;
        e.distance_t2 += sign * q.c2;
      } else {
        e.distance += sign * s.thickness_at(options_.zoom);
      }
    }
    e.before = e.after = &lens_.surfaces[size_t(lo)].medium.dispersion;
    push(e, nullptr);
  }

  void propagate_raw(double distance, const Dispersion* medium) {
    Event e;
    e.kind = EventKind::Propagate;
    e.distance = distance;
    e.before = e.after = medium;
    push(e, nullptr);
  }

  // The interaction at surface i travelling forwards (+z) or backwards; the stop records.
  // A stop that is a surface is recorded after its interface event, at the hit point on it.
  void pass(int i, bool forwards) {
    const Surface& s = lens_.surfaces[size_t(i)];
    if (is_pure_aperture(lens_, i)) {
      record_stop(i, false);
      return;
    }
    Event e = interface_event(i);
    e.kind = EventKind::Refract;
    const Dispersion* front = &lens_.medium_before(i).dispersion;
    const Dispersion* back = &s.medium.dispersion;
    e.before = forwards ? front : back;
    e.after = forwards ? back : front;
    push(e, nullptr);
    if (s.is_stop) record_stop(i, true);
  }

  void reflect(int i, bool forwards) {
    const Surface& s = lens_.surfaces[size_t(i)];
    Event e = interface_event(i);
    e.kind = EventKind::Reflect;
    const Dispersion* front = &lens_.medium_before(i).dispersion;
    const Dispersion* back = &s.medium.dispersion;
    e.before = e.after = forwards ? front : back;
    push(e, forwards ? back : front);
    if (s.is_stop) record_stop(i, true);
  }

  void record(const std::string& label, int surface, double semi_aperture, bool at_hit = false) {
    Event e;
    e.kind = EventKind::Record;
    e.surface = surface;
    e.label = label;
    e.semi_aperture = semi_aperture;
    e.at_hit = at_hit;
    push(e, nullptr);
  }

private:
  Event interface_event(int i) const {
    const Surface& s = lens_.surfaces[size_t(i)];
    Event e;
    e.surface = i;
    e.shape = to_optics_shape(s.shape);
    e.radius = s.shape == SurfaceShape::Flat ? 0.0 : s.radius;
    e.asphere.conic = s.asphere.conic;
    e.asphere.a = s.asphere.a;
    e.semi_aperture = s.semi_aperture;
    e.coated = s.coating.present;
    e.coating_index = s.coating.index;
    e.coating_design_nm = s.coating.design_wavelength_nm;
    for (const CoatingFilm& f : s.coating.layers) e.coating_layers.push_back({f.index, f.thickness_nm});
    return e;
  }
  void record_stop(int i, bool at_hit) {
    ++out_.stop_passes;
    record(optics::stop_label(out_.stop_passes), i, lens_.surfaces[size_t(i)].semi_aperture, at_hit);
  }
  void push(const Event& e, const Dispersion* beyond) {
    out_.path.events.push_back(e);
    out_.beyond.push_back(beyond);
  }

  const LensSystem& lens_;
  const PathOptions& options_;
  LightPath& out_;
};

void check_lens(const LensSystem& lens) {
  if (lens.surfaces.empty()) throw std::invalid_argument("the lens has no surfaces");
}

void start(PathBuilder& b, const LensSystem& lens, const PathOptions& options) {
  // From the entrance plane to the first vertex (negative when the plane lies behind it).
  if (options.entrance_z != 0.0) b.propagate_raw(-options.entrance_z, &lens.object_medium.dispersion);
}

void finish(PathBuilder& b, const LensSystem& lens) {
  const int n = int(lens.surfaces.size());
  b.record(optics::kSensorLabel, n, 0.0);
}

} // namespace

bool can_reflect(const LensSystem& lens, int surface) {
  return surface >= 0 && surface < int(lens.surfaces.size()) && !lens.same_medium_across(surface);
}

std::string why_not_reflecting(const LensSystem& lens, int surface) {
  if (can_reflect(lens, surface) || surface < 0 || surface >= int(lens.surfaces.size())) return "";
  const Surface& s = lens.surfaces[size_t(surface)];
  const std::string medium = s.medium.display_name();
  if (s.is_stop) return "the aperture stop, with " + medium + " on both sides";
  return "a dummy surface, with " + medium + " on both sides";
}

int reflecting_surface_count(const LensSystem& lens) {
  int m = 0;
  for (int i = 0; i < int(lens.surfaces.size()); ++i) m += can_reflect(lens, i) ? 1 : 0;
  return m;
}

int ghost_count(const LensSystem& lens) {
  const int m = reflecting_surface_count(lens);
  return m * (m - 1) / 2;
}

ZoomQuadratic zoom_quadratic(const Surface& surface, int zoom_count) {
  ZoomQuadratic q;
  const int p = std::max<int>(zoom_count, int(surface.thickness.size()));
  std::vector<double> t, d;
  for (int k = 0; k < p; ++k) {
    t.push_back(p == 1 ? 0.0 : double(k) / double(p - 1));
    d.push_back(surface.thickness_at(k));
  }
  if (p == 1) {
    q.c0 = d[0];
    return q;
  }
  if (p == 2) {
    q.c0 = d[0];
    q.c1 = d[1] - d[0];
    return q;
  }
  if (p == 3) { // interpolation through t = 0, 1/2, 1 in closed form (no rounding noise)
    q.c0 = d[0];
    q.c1 = -3 * d[0] + 4 * d[1] - d[2];
    q.c2 = 2 * d[0] - 4 * d[1] + 2 * d[2];
    return q;
  }
  // Least squares on 1, t, t² (normal equations, 3x3, solved by Cramer's rule: well
  // conditioned on [0, 1] for the few positions a zoom has).
  double s[5] = {0, 0, 0, 0, 0}, r[3] = {0, 0, 0};
  for (int k = 0; k < p; ++k) {
    double tp = 1;
    for (int e = 0; e < 5; ++e) {
      s[e] += tp;
      if (e < 3) r[e] += tp * d[size_t(k)];
      tp *= t[size_t(k)];
    }
  }
  const double m[3][3] = {{s[0], s[1], s[2]}, {s[1], s[2], s[3]}, {s[2], s[3], s[4]}};
  auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double det = det3(m);
  double c[3];
  for (int col = 0; col < 3; ++col) {
    double a[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a[i][j] = j == col ? r[i] : m[i][j];
    c[col] = det3(a) / det;
  }
  q.c0 = c[0];
  q.c1 = c[1];
  q.c2 = c[2];
  for (int k = 0; k < p; ++k) {
    const double tk = t[size_t(k)];
    q.max_residual = std::max(q.max_residual, std::abs(q.c0 + q.c1 * tk + q.c2 * tk * tk - d[size_t(k)]));
  }
  return q;
}

LightPath image_path(const LensSystem& lens, const PathOptions& options) {
  check_lens(lens);
  LightPath out;
  out.path.name = POLYC_PATH_IMAGE;
  PathBuilder b(lens, options, out);
  const int n = int(lens.surfaces.size());
  b.reserve(size_t(n));
  start(b, lens, options);
  for (int k = 0; k < n; ++k) {
    b.pass(k, true);
    b.propagate_between(k, k + 1);
  }
  finish(b, lens);
  return out;
}

LightPath ghost_path(const LensSystem& lens, int i, int j, const PathOptions& options) {
  check_lens(lens);
  const int n = int(lens.surfaces.size());
  if (!(0 <= i && i < j && j < n))
    throw std::invalid_argument("ghost reflections must satisfy 1 <= I < J <= " + std::to_string(n));
  if (!can_reflect(lens, i) || !can_reflect(lens, j)) {
    const int k = can_reflect(lens, i) ? j : i;
    throw std::invalid_argument("surface " + std::to_string(k + 1) + " cannot reflect: it is " +
                                why_not_reflecting(lens, k));
  }
  LightPath out;
  out.ghost = true;
  out.first = j;
  out.second = i;
  out.path.name = ghost_name(i, j);
  out.path.first_reflection = j;
  out.path.second_reflection = i;
  PathBuilder b(lens, options, out);
  b.reserve(size_t(j + (j - i) + (n - i)));
  start(b, lens, options);
  for (int k = 0; k < j; ++k) { // the shared prefix: as the image path up to vertex J
    b.pass(k, true);
    b.propagate_between(k, k + 1);
  }
  b.reflect(j, true);
  for (int k = j - 1; k > i; --k) { // back towards the object
    b.propagate_between(k + 1, k);
    b.pass(k, false);
  }
  b.propagate_between(i + 1, i);
  b.reflect(i, false);
  b.propagate_between(i, i + 1);
  for (int k = i + 1; k < n; ++k) { // the suffix: as the image path from vertex I+1
    b.pass(k, true);
    b.propagate_between(k, k + 1);
  }
  finish(b, lens);
  return out;
}

LightPath camera_path(const LensSystem& lens, const PathOptions& options) {
  check_lens(lens);
  LightPath out;
  out.path.name = POLYC_PATH_CAMERA;
  PathBuilder b(lens, options, out);
  const int n = int(lens.surfaces.size());
  b.reserve(size_t(n));
  // From the sensor plane (vertex N) back to the first vertex: the image path in reverse, so
  // the stop is passed (and recorded) once and the Fresnel factors are the image path's.
  for (int k = n - 1; k >= 0; --k) {
    b.propagate_between(k + 1, k);
    b.pass(k, false);
  }
  b.record(kFrontLabel, 0, 0.0);
  return out;
}

SharedSegments shared_segments(const LensSystem& lens, const PathOptions& options) {
  check_lens(lens);
  const int n = int(lens.surfaces.size());
  SharedSegments seg;
  seg.image.path.name = POLYC_PATH_IMAGE;
  {
    PathBuilder b(lens, options, seg.image);
    start(b, lens, options);
    for (int k = 0; k < n; ++k) {
      seg.vertex.push_back(seg.image.path.events.size());
      b.pass(k, true);
      seg.leave.push_back(seg.image.path.events.size());
      b.propagate_between(k, k + 1);
    }
    seg.vertex.push_back(seg.image.path.events.size());
    finish(b, lens);
  }
  seg.chain.resize(size_t(n));
  seg.arrive.resize(size_t(n));
  seg.turn.resize(size_t(n));
  for (int j = 0; j < n; ++j) {
    if (!can_reflect(lens, j)) continue;
    LightPath& c = seg.chain[size_t(j)];
    c.path.name = "chain_" + std::to_string(j + 1);
    PathBuilder b(lens, options, c);
    b.reflect(j, true);
    seg.arrive[size_t(j)].assign(size_t(j), 0);
    for (int k = j - 1; k >= 0; --k) {
      b.propagate_between(k + 1, k);
      seg.arrive[size_t(j)][size_t(k)] = c.path.events.size();
      if (k > 0) b.pass(k, false);
    }
    LightPath& t = seg.turn[size_t(j)];
    t.path.name = "turn_" + std::to_string(j + 1);
    PathBuilder tb(lens, options, t);
    tb.reflect(j, false);
  }
  return seg;
}

std::vector<LightPath> enumerate_paths(const LensSystem& lens, const Scene& scene, const PathOptions& options) {
  std::vector<LightPath> paths;
  if (scene.image_path) paths.push_back(image_path(lens, options));
  if (scene.ghosts) {
    const int n = int(lens.surfaces.size());
    for (int j = 0; j < n; ++j) {
      if (!can_reflect(lens, j)) continue;
      for (int i = 0; i < j; ++i)
        if (can_reflect(lens, i)) paths.push_back(ghost_path(lens, i, j, options));
    }
  }
  return paths;
}

std::string ghost_name(int i, int j) { return names::ghost_path(i + 1, j + 1); }

LightPath path_named(const LensSystem& lens, const std::string& name, const PathOptions& options) {
  const PathSelector sel = parse_path_selector(name, lens); // throws on a bad name
  return sel.ghost ? ghost_path(lens, sel.second, sel.first, options) : image_path(lens, options);
}

PathSelector parse_path_selector(const std::string& text, const LensSystem& lens) {
  PathSelector sel;
  if (text == POLYC_PATH_IMAGE) return sel;
  const int n = int(lens.surfaces.size());
  std::string rest;
  if (text.rfind("ghost:", 0) == 0) rest = text.substr(6);
  else if (text.rfind("ghost_", 0) == 0) rest = text.substr(6);
  else
    throw std::invalid_argument("unknown path '" + text +
                                "' (expected image or ghost:I,J with 1 <= I < J <= " + std::to_string(n) + ")");
  for (char& c : rest)
    if (c == '_') c = ',';
  int a = 0, b = 0;
  char comma = 0, extra = 0;
  std::istringstream in(rest);
  if (!(in >> a >> comma >> b) || comma != ',' || (in >> extra))
    throw std::invalid_argument("bad path '" + text + "' (expected ghost:I,J, e.g. ghost:2,5)");
  if (!(1 <= a && a < b && b <= n))
    throw std::invalid_argument("path '" + text + "': need 1 <= I < J <= " + std::to_string(n) +
                                " (surfaces numbered as in the lens file, the stop included)");
  for (int s : {a, b})
    if (!can_reflect(lens, s - 1))
      throw std::invalid_argument("path '" + text + "': surface " + std::to_string(s) + " cannot reflect: it is " +
                                  why_not_reflecting(lens, s - 1));
  sel.ghost = true;
  sel.second = a - 1;
  sel.first = b - 1;
  return sel;
}

namespace {

std::string medium_name(const LensSystem& lens, const Dispersion* d) {
  if (d == &lens.object_medium.dispersion) return lens.object_medium.display_name();
  for (const Surface& s : lens.surfaces)
    if (d == &s.medium.dispersion) return s.medium.display_name();
  return "?";
}

const char* shape_name(optics::Shape s) {
  switch (s) {
  case optics::Shape::Spherical: return "spherical";
  case optics::Shape::Flat: return "flat";
  case optics::Shape::CylinderX: return "cylinder-x";
  case optics::Shape::CylinderY: return "cylinder-y";
  case optics::Shape::Asphere: return "asphere";
  }
  return "?";
}

} // namespace

std::string describe(const LightPath& lp, const LensSystem& lens) {
  using frontend::format_number;
  std::ostringstream o;
  o << "path " << lp.path.name;
  if (lp.ghost) o << ": reflects at " << lp.first + 1 << ", then at " << lp.second + 1;
  o << "; " << lp.stop_passes << " stop pass" << (lp.stop_passes == 1 ? "" : "es") << ", " << lp.path.events.size()
    << " events\n";
  for (size_t k = 0; k < lp.path.events.size(); ++k) {
    const Event& e = lp.path.events[k];
    switch (e.kind) {
    case EventKind::Propagate:
      o << "  propagate " << format_number(e.distance);
      if (e.distance_t1 != 0 || e.distance_t2 != 0) {
        auto term = [&](double c, const char* power) {
          o << (c < 0 ? " - " : " + ") << format_number(std::abs(c)) << " " << power;
        };
        term(e.distance_t1, "t");
        term(e.distance_t2, "t^2");
      }
      o << " mm in " << medium_name(lens, e.before) << "\n";
      break;
    case EventKind::Refract:
    case EventKind::Reflect:
      o << "  " << (e.kind == EventKind::Refract ? "refract" : "reflect") << " surface " << e.surface + 1 << " "
        << shape_name(e.shape);
      if (e.shape != optics::Shape::Flat) o << " R=" << format_number(e.radius);
      if (e.kind == EventKind::Refract) o << " " << medium_name(lens, e.before) << " -> " << medium_name(lens, e.after);
      else o << " in " << medium_name(lens, e.before) << " off " << medium_name(lens, lp.beyond[k]);
      if (e.coated && !e.coating_layers.empty()) {
        o << " coated";
        for (const optics::ThinFilm& f : e.coating_layers)
          o << (&f == &e.coating_layers.front() ? " " : ",") << format_number(f.index) << ":"
            << format_number(f.thickness_nm) << "nm";
      } else if (e.coated)
        o << " coated n=" << format_number(e.coating_index) << "@" << format_number(e.coating_design_nm) << "nm";
      o << "\n";
      break;
    case EventKind::Record:
      o << "  record " << e.label;
      if (e.surface < int(lens.surfaces.size()))
        o << (e.at_hit ? " at the hit on surface " : " at surface ") << e.surface + 1;
      o << "\n";
      break;
    }
  }
  return o.str();
}

} // namespace polyc::paths
