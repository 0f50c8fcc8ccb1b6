// Expansion of light paths: direct walks, and the shared scheme for all ghosts.
//
// Ghost (I, J) = prefix to vertex J · reflection at J · back to vertex I · reflection at I ·
// suffix from vertex I. The prefix states are snapshots of the one image-path walk; the walk back
// from J is shared by every I < J; the suffix from vertex I is expanded once as a map of the ray
// at vertex I (a TpsSystem in the ray's own variables) and composed with each ghost's ray there
// (truncated composition, paper eq. 10: exact because every ray at vertex I vanishes on the axis).
#include "compiler/paths/expand.h"

#include "compiler/poly/print.h"
#include "compiler/poly/tps_system.h"
#include "frontend/print.h"
#include "polyc/polyc.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace polyc::paths {

using poly::Tps;
using poly::TpsSystem;

namespace {

double now_s() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

void parallel_for(int count, int threads, const std::function<void(int)>& body) {
  if (count <= 0) return;
  threads = std::max(1, std::min(threads, count));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    for (;;) {
      const int k = next.fetch_add(1);
      if (k >= count || failed.load()) return;
      try {
        body(k);
      } catch (...) {
        if (!failed.exchange(true)) error = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

int default_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : int(hw);
}

// The series for wavelength and zoom (normalized variables when they vary, bare constants else).
struct Parameters {
  Tps lambda, zoom;
  IndexTable<Tps> indices; // every medium of the lens at lambda
};

// Every medium the paths meet gets its index once.
void add_media(IndexTable<Tps>& t, const LightPath& path, const Tps& lambda) {
  for (size_t k = 0; k < path.path.events.size(); ++k) {
    const optics::Event& e = path.path.events[k];
    if (e.kind != optics::EventKind::Refract && e.kind != optics::EventKind::Reflect) continue;
    t.add(e.before, lambda);
    t.add(e.after, lambda);
    if (path.beyond[k]) t.add(path.beyond[k], lambda);
  }
}

// λ and zoom as the construction kit makes them from the space (optics::lambda_variable, ...).
Parameters parameters(const optics::ExpansionSpace& space, const std::vector<const LightPath*>& paths) {
  Parameters p;
  p.lambda = optics::lambda_variable(space);
  p.zoom = optics::zoom_variable(space);
  for (const LightPath* path : paths) add_media(p.indices, *path, p.lambda);
  return p;
}

// The state at the entrance plane: the construction kit's ray variables, T = 1, no stop passes.
PathState<Tps> start_state(const optics::ExpansionSpace& space) {
  PathState<Tps> st;
  st.ray = optics::ray_variables(space);
  st.transmittance = Tps(1.0);
  return st;
}

// The ray at a vertex as the bare series variables (the suffix maps' inputs): the same space
// about the axis with unit scales.
optics::ExpansionSpace unit_space(optics::ExpansionSpace space) {
  space.centre = {};
  space.scale = {1, 1, 1, 1};
  space.field_map = optics::FieldMap::Cosines; // the ray at a vertex, in its own components
  return space;
}

WalkOptions walk_options(const ExpansionSetup& s) {
  WalkOptions w{s.transmittance, s.stop_passes, s.reflections};
  w.validity = s.validity, w.validity_apertures = s.validity_apertures;
  w.validity_surfaces = s.validity_surfaces.empty() ? nullptr : &s.validity_surfaces;
  return w;
}

void require(const WalkStatus& w, const std::string& path) {
  if (!w.ok())
    throw std::runtime_error("cannot expand " + path + ": the axial ray " + optics::describe(w.fatal) + " (event " +
                             std::to_string(w.fatal.event) + ")");
}

// The final quantities of a path, before naming and derivatives.
struct Outcome {
  Tps x, y, dx, dy;
  std::vector<StopPass<Tps>> stops;
  Tps transmittance;
  std::vector<Tps> reflections; // cos of incidence at each reflection (ExpansionSetup::reflections)
  std::vector<ValidityValue<Tps>> validity;
};

TpsSystem assemble(const Outcome& o, const ExpansionSetup& s) {
  std::vector<Tps> out = {o.x, o.y};
  if (s.sensor_direction) {
    out.push_back(o.dx);
    out.push_back(o.dy);
  }
  if (s.stop_passes)
    for (const StopPass<Tps>& p : o.stops) {
      out.push_back(p.x);
      out.push_back(p.y);
    }
  if (s.transmittance) out.push_back(o.transmittance);
  if (s.transmittance && s.reflections)
    for (const Tps& c : o.reflections) out.push_back(c);
  for (const ValidityValue<Tps>& v : o.validity) out.push_back(v.value);
  if (s.jacobian)
    for (const Tps* f : {&o.x, &o.y})
      for (int v = 0; v < s.layout.count; ++v) out.push_back(f->derivative(v) * (1.0 / s.inputs[size_t(v)].scale));
  // Bare constants (an output that does not depend on the inputs) get the system's table.
  for (Tps& t : out)
    if (!t.has_table()) t = t + Tps(poly::MonomialTable::get(s.layout.count, s.degree));
  return TpsSystem(std::move(out));
}

Outcome outcome_of(const PathState<Tps>& st) {
  return {st.ray.x, st.ray.y, st.ray.dx, st.ray.dy, st.stops, st.transmittance, st.reflections, st.validity};
}

poly::PolySystem to_system(Outcome o, const ExpansionSetup& s, const std::string& name) {
  o.validity = s.kept_validity(name, o.validity);
  return poly::to_poly_system(
      assemble(o, s), name, s.inputs,
      output_names(s, int(o.stops.size()), int(o.reflections.size()), validity_names(o.validity)));
}

// The suffix from vertex I as a map of the ray there: outputs [x, y, (dx, dy), stop x/y..., (T),
// validity...].
struct SuffixMap {
  TpsSystem map;
  int stops = 0;
  std::vector<ValidityValue<Tps>> validity; // kinds and surfaces; the values are in the map
};

SuffixMap to_suffix(const Outcome& o, const ExpansionSetup& s,
                    const std::shared_ptr<const poly::MonomialTable>& table) {
  SuffixMap m;
  std::vector<Tps> out = {o.x, o.y};
  if (s.sensor_direction) {
    out.push_back(o.dx);
    out.push_back(o.dy);
  }
  for (const StopPass<Tps>& sp : o.stops) {
    out.push_back(sp.x);
    out.push_back(sp.y);
  }
  m.stops = int(o.stops.size());
  if (s.transmittance) out.push_back(o.transmittance);
  for (const ValidityValue<Tps>& v : o.validity) {
    out.push_back(v.value);
    m.validity.push_back({v.kind, v.surface, Tps()});
  }
  for (Tps& t : out)
    if (!t.has_table()) t = t + Tps(table);
  m.map = TpsSystem(std::move(out));
  return m;
}

// The suffix with only the validity values `name` keeps (ExpansionSetup::validity_by_path), so
// that a ghost composes no outputs it drops.
SuffixMap kept_suffix(const SuffixMap& suffix, const ExpansionSetup& s, const std::string& name) {
  const auto it = s.validity_by_path.find(name);
  if (it == s.validity_by_path.end()) return suffix;
  SuffixMap m;
  m.stops = suffix.stops;
  const std::size_t first = suffix.map.size() - suffix.validity.size();
  std::vector<Tps> out(suffix.map.outputs().begin(), suffix.map.outputs().begin() + std::ptrdiff_t(first));
  for (std::size_t k = 0; k < suffix.validity.size(); ++k)
    if (std::find(it->second.begin(), it->second.end(), suffix.validity[k].surface) != it->second.end()) {
      out.push_back(suffix.map[first + k]);
      m.validity.push_back(suffix.validity[k]);
    }
  m.map = TpsSystem(std::move(out));
  return m;
}

// Ghost outcome: the state at vertex I after the second reflection, composed with the suffix.
Outcome compose_suffix(const PathState<Tps>& st, const SuffixMap& suffix, const ExpansionSetup& s,
                       const std::shared_ptr<const poly::MonomialTable>& table) {
  std::vector<Tps> inner(size_t(s.layout.count));
  inner[size_t(s.layout.x)] = st.ray.x;
  inner[size_t(s.layout.y)] = st.ray.y;
  inner[size_t(s.layout.dx)] = st.ray.dx;
  inner[size_t(s.layout.dy)] = st.ray.dy;
  if (s.layout.lambda >= 0) inner[size_t(s.layout.lambda)] = Tps::variable(table, s.layout.lambda);
  if (s.layout.zoom >= 0) inner[size_t(s.layout.zoom)] = Tps::variable(table, s.layout.zoom);
  const TpsSystem r = suffix.map.compose(TpsSystem(std::move(inner)));
  Outcome o;
  size_t k = 0;
  o.x = r[k++];
  o.y = r[k++];
  if (s.sensor_direction) {
    o.dx = r[k++];
    o.dy = r[k++];
  }
  o.stops = st.stops;
  for (int q = 0; q < suffix.stops; ++q) {
    StopPass<Tps> sp{r[k], r[k + 1]};
    k += 2;
    o.stops.push_back(sp);
  }
  o.transmittance = s.transmittance ? st.transmittance * r[k++] : Tps(1.0);
  o.reflections = st.reflections; // the suffix has none
  o.validity = st.validity;
  for (const ValidityValue<Tps>& v : suffix.validity) o.validity.push_back({v.kind, v.surface, r[k++]});
  return o;
}

// Where the light is for a suffix's input ray (at vertex plane i, having left surface i): at its
// hit on surface i, found again from the ray's line (walk.h PathState::light_t), so that the
// suffix's first order value is the direct walk's.
void light_at_vertex(const SharedSegments& seg, int i, PathState<Tps>& st) {
  const std::vector<optics::Event>& ev = seg.image.path.events;
  double back = 0; // mm from the plane of the last interface to vertex plane i (a stop between)
  for (size_t k = seg.leave[size_t(i)]; k-- > 0;) {
    const optics::Event& e = ev[k];
    if (e.kind == optics::EventKind::Propagate) {
      if (e.distance_t1 != 0.0 || e.distance_t2 != 0.0) return; // a zoom series: not followed
      back += e.distance;
      continue;
    }
    if (e.kind != optics::EventKind::Refract && e.kind != optics::EventKind::Reflect) continue;
    const optics::SurfaceGeometry g = optics::geometry_of(e);
    const Tps dz = optics::direction_z(st.ray), step = back / dz;
    optics::Ray<Tps> at = st.ray; // the line at that interface's plane
    at.x = at.x - at.dx * step, at.y = at.y - at.dy * step;
    optics::SurfaceHit<Tps> h;
    if (g.flat()) st.light_t = Tps(0.0) - step, st.light_known = true;
    else if (optics::intersect_surface(g, at, dz, h) == optics::HitStatus::Ok)
      st.light_t = h.z / dz - step, st.light_known = true;
    return;
  }
}

// The suffix from vertex I, built from the one from vertex I+1 (`next`; nullptr for the last
// surface): walk the ray at vertex I, as series variables, to vertex I+1 and through surface
// I+1, then compose with `next` — one step and one composition per surface instead of a walk
// over the whole rest of the lens.
SuffixMap suffix_map(const SharedSegments& seg, int i, const SuffixMap* next, const ExpansionSetup& s,
                     const optics::ExpansionSpace& at_vertex, const std::shared_ptr<const poly::MonomialTable>& table,
                     const Parameters& p) {
  PathState<Tps> st = start_state(at_vertex);
  if (s.validity) light_at_vertex(seg, i, st);
  const size_t end = next ? seg.leave[size_t(i) + 1] : seg.image.path.events.size();
  const WalkStatus w = walk(seg.image, seg.leave[size_t(i)], end, st, p.lambda, p.zoom, walk_options(s), &p.indices);
  require(w, "the path suffix after surface " + std::to_string(i + 1));
  return to_suffix(next ? compose_suffix(st, *next, s, table) : outcome_of(st), s, table);
}

} // namespace

ExpansionSetup make_setup(const LensSystem& lens, const Scene& scene, int degree) {
  ExpansionSetup s;
  s.scene = scene;
  s.degree = degree >= 0 ? degree : scene.degree;
  if (s.degree < 0 || s.degree > poly::kMaxDegree)
    throw std::invalid_argument("degree " + std::to_string(s.degree) + " out of range 0.." +
                                std::to_string(poly::kMaxDegree));
  if (scene.vary_wavelength && !(scene.lambda_max_nm > scene.lambda_min_nm))
    throw std::invalid_argument("the wavelength band is empty (" + std::to_string(scene.lambda_min_nm) + " to " +
                                std::to_string(scene.lambda_max_nm) + " nm)");
  if (scene.vary_zoom && lens.zoom_count() < 2)
    throw std::invalid_argument("the scene varies the zoom but the lens has a single zoom position");
  if (!scene.vary_zoom && (scene.zoom < 0 || scene.zoom >= lens.zoom_count()))
    throw std::invalid_argument("zoom position " + std::to_string(scene.zoom) + " out of range 0.." +
                                std::to_string(lens.zoom_count() - 1));
  s.plane = entrance_plane(lens, scene);
  s.layout = variable_layout(scene);
  s.inputs = input_variables(s.plane, scene);
  s.path_options.entrance_z = s.plane.z;
  s.path_options.vary_zoom = scene.vary_zoom;
  s.path_options.zoom = scene.vary_zoom ? 0 : scene.zoom;
  s.sensor_direction = scene.out_sensor_direction;
  s.stop_passes = scene.out_stop_passes;
  s.transmittance = scene.out_transmittance || scene.ghost_threshold > 0; // culling needs T
  s.jacobian = scene.out_jacobian;
  s.reflections = scene.out_reflections && s.transmittance;
  return s;
}

std::string to_text(const ExpansionSetup& s) {
  using frontend::format_number;
  std::ostringstream o;
  o << "setup: degree " << s.degree << ", " << s.inputs.size() << " inputs\n";
  for (const poly::Variable& v : s.inputs)
    o << "  input " << v.name << ": offset " << format_number(v.offset) << ", scale " << format_number(v.scale) << "\n";
  if (s.layout.lambda < 0) o << "  fixed lambda " << format_number(s.scene.lambda_nm) << " nm\n";
  if (s.layout.zoom < 0) o << "  fixed zoom position " << s.path_options.zoom << "\n";
  const EntrancePlane& e = s.plane;
  o << "entrance plane: " << e.parameterization << " at z " << format_number(e.z) << " mm, radius "
    << format_number(e.radius_x) << " x " << format_number(e.radius_y)
    << " mm, field |dx| <= " << format_number(e.max_dx) << ", |dy| <= " << format_number(e.max_dy) << "\n";
  if (e.field_map != optics::FieldMap::Cosines)
    o << "  field map: " << optics::field_map_name(e.field_map) << " (inputs "
      << optics::field_input_name(e.field_map, 'x') << ", " << optics::field_input_name(e.field_map, 'y') << ")\n";
  o << "  paraxial pupil z: x " << format_number(e.pupil_z_x) << " mm, y " << format_number(e.pupil_z_y) << " mm\n";
  for (const std::string& n : e.notes) o << "  note: " << n << "\n";
  o << "outputs: " << POLYC_OUTPUT_X << ", " << POLYC_OUTPUT_Y;
  if (s.sensor_direction) o << ", " << POLYC_OUTPUT_DX << ", " << POLYC_OUTPUT_DY;
  if (s.stop_passes)
    o << ", " << names::stop_output(1, 'x') << ", " << names::stop_output(1, 'y') << " ... per stop pass";
  if (s.transmittance && s.reflections)
    o << ", " << POLYC_OUTPUT_T << " (ghosts: " << POLYC_OUTPUT_T_REFRACT << ", " << POLYC_OUTPUT_COS_REFLECT1 << ", "
      << POLYC_OUTPUT_COS_REFLECT2 << ")";
  else if (s.transmittance) o << ", " << POLYC_OUTPUT_T;
  if (s.validity) {
    o << ", validity (" << (s.validity_apertures ? "aperture, " : "") << "domain, order, radicand<K>_<n>) at ";
    if (s.validity_surfaces.empty()) o << "every surface";
    for (std::size_t k = 0; k < s.validity_surfaces.size(); ++k)
      o << (k ? "," : "surfaces ") << s.validity_surfaces[k] + 1;
    if (!s.validity_by_path.empty()) o << " (" << s.validity_by_path.size() << " paths keep their own subsets)";
  }
  if (s.jacobian)
    o << ", " << names::jacobian_output(POLYC_OUTPUT_X, "<input>") << ", "
      << names::jacobian_output(POLYC_OUTPUT_Y, "<input>");
  o << "\n";
  const PathOptions& p = s.path_options;
  o << "path options: entrance z " << format_number(p.entrance_z) << " mm, "
    << (p.vary_zoom ? "zoom quadratic in t" : "zoom position " + std::to_string(p.zoom)) << "\n";
  return o.str();
}

std::vector<std::string> output_names(const ExpansionSetup& s, int stop_passes, int reflections,
                                      const std::vector<std::string>& validity) {
  std::vector<std::string> n = {POLYC_OUTPUT_X, POLYC_OUTPUT_Y};
  if (s.sensor_direction) {
    n.push_back(POLYC_OUTPUT_DX);
    n.push_back(POLYC_OUTPUT_DY);
  }
  if (s.stop_passes)
    for (int k = 1; k <= stop_passes; ++k) {
      n.push_back(names::stop_output(k, 'x'));
      n.push_back(names::stop_output(k, 'y'));
    }
  if (s.transmittance && s.reflections && reflections > 0) {
    if (reflections != 2)
      throw std::logic_error("reflection outputs: a path with " + std::to_string(reflections) +
                             " reflections (ghosts have two)");
    n.push_back(POLYC_OUTPUT_T_REFRACT);
    n.push_back(POLYC_OUTPUT_COS_REFLECT1);
    n.push_back(POLYC_OUTPUT_COS_REFLECT2);
  } else if (s.transmittance) {
    n.push_back(POLYC_OUTPUT_T);
  }
  n.insert(n.end(), validity.begin(), validity.end());
  if (s.jacobian)
    for (const char* o : {POLYC_OUTPUT_X, POLYC_OUTPUT_Y})
      for (const poly::Variable& v : s.inputs) n.push_back(names::jacobian_output(o, v.name));
  return n;
}

optics::ExpansionSpace expansion_space(const ExpansionSetup& s) {
  const VariableLayout& L = s.layout;
  optics::ExpansionSpace space;
  space.degree = s.degree;
  if (L.lambda >= 0) space.lambda_scale = 1; // the layout as a space, to check that they agree
  if (L.zoom >= 0) space.zoom_scale = 1;
  if (L.x != 0 || L.y != 1 || L.dx != 2 || L.dy != 3 || L.lambda != space.lambda_variable() ||
      L.zoom != space.zoom_variable() || L.count != space.variables() || int(s.inputs.size()) != L.count)
    throw std::logic_error("expansion setup: the variable layout is not the construction kit's");
  const auto in = [&](int v) -> const poly::Variable& { return s.inputs[size_t(v)]; };
  space.centre = {in(L.x).offset, in(L.y).offset, in(L.dx).offset, in(L.dy).offset, +1};
  space.scale = {in(L.x).scale, in(L.y).scale, in(L.dx).scale, in(L.dy).scale};
  space.lambda_nm = L.lambda >= 0 ? in(L.lambda).offset : s.scene.lambda_nm;
  space.lambda_scale = L.lambda >= 0 ? in(L.lambda).scale : 0.0;
  space.zoom = L.zoom >= 0 ? in(L.zoom).offset : 0.0;
  space.zoom_scale = L.zoom >= 0 ? in(L.zoom).scale : 0.0;
  space.field_map = s.plane.field_map;
  return space;
}

poly::PolySystem expand_path(const LightPath& path, const ExpansionSetup& s) {
  const optics::ExpansionSpace space = expansion_space(s);
  const Parameters p = parameters(space, {&path});
  PathState<Tps> st = start_state(space);
  require(walk(path, st, p.lambda, p.zoom, walk_options(s), &p.indices), path.path.name);
  return to_system(outcome_of(st), s, path.path.name);
}

std::vector<poly::PolySystem> expand_all(const LensSystem& lens, const ExpansionSetup& s, ExpandTimings* timings,
                                         int threads, const std::vector<std::pair<int, int>>* only_ghosts) {
  const double t0 = now_s();
  threads = default_threads(threads);
  const int n = int(lens.surfaces.size());
  const auto table = poly::MonomialTable::get(s.layout.count, s.degree);
  const SharedSegments seg = shared_segments(lens, s.path_options);
  std::vector<const LightPath*> pieces = {&seg.image};
  for (const LightPath& c : seg.chain) pieces.push_back(&c);
  for (const LightPath& t : seg.turn) pieces.push_back(&t);
  const optics::ExpansionSpace space = expansion_space(s), vertex_space = unit_space(space);
  const Parameters p = parameters(space, pieces);
  const bool ghosts = s.scene.ghosts;

  // Ghost ordinals in enumerate_paths order (J ascending, then I ascending).
  std::vector<std::vector<int>> ordinal(size_t(n), std::vector<int>(size_t(n), -1));
  int count = s.scene.image_path ? 1 : 0;
  std::vector<int> second_used(size_t(n), 0), last_second(size_t(n), n); // per J: the smallest I wanted
  std::vector<std::vector<char>> wanted(size_t(n), std::vector<char>(size_t(n), only_ghosts ? 0 : 1));
  if (only_ghosts)
    for (const auto& [i, j] : *only_ghosts)
      if (0 <= i && i < j && j < n) wanted[size_t(i)][size_t(j)] = 1;
  if (ghosts)
    for (int j = 0; j < n; ++j) {
      if (!can_reflect(lens, j)) continue;
      for (int i = 0; i < j; ++i)
        if (can_reflect(lens, i) && wanted[size_t(i)][size_t(j)]) {
          last_second[size_t(j)] = std::min(last_second[size_t(j)], i);
          ordinal[size_t(i)][size_t(j)] = count++;
          second_used[size_t(i)] = 1;
        }
    }
  std::vector<poly::PolySystem> systems(static_cast<size_t>(count));

  // Stage 1: the image-path walk with snapshots at every vertex (task 0), beside the chain of
  // suffix maps from the sensor backwards (task 1).
  std::vector<PathState<Tps>> at_vertex(static_cast<size_t>(n));
  std::vector<SuffixMap> suffix(static_cast<size_t>(n));
  int first_used = n;
  for (int i = 0; i < n; ++i)
    if (ghosts && second_used[size_t(i)]) first_used = std::min(first_used, i);
  double prefix_end = 0, suffix_end = 0;
  parallel_for(first_used < n ? 2 : 1, threads, [&](int task) {
    if (task == 0) {
      PathState<Tps> st = start_state(space);
      require(walk(seg.image, 0, seg.vertex[0], st, p.lambda, p.zoom, walk_options(s), &p.indices), POLYC_PATH_IMAGE);
      for (int k = 0; k < n; ++k) {
        if (ghosts && can_reflect(lens, k)) at_vertex[size_t(k)] = st;
        require(walk(seg.image, seg.vertex[size_t(k)], seg.vertex[size_t(k) + 1], st, p.lambda, p.zoom, walk_options(s),
                     &p.indices),
                POLYC_PATH_IMAGE);
      }
      require(walk(seg.image, seg.vertex[size_t(n)], seg.image.path.events.size(), st, p.lambda, p.zoom,
                   walk_options(s), &p.indices),
              POLYC_PATH_IMAGE);
      if (s.scene.image_path) systems[0] = to_system(outcome_of(st), s, POLYC_PATH_IMAGE);
      prefix_end = now_s();
      return;
    }
    for (int i = n - 1; i >= first_used; --i)
      suffix[size_t(i)] = suffix_map(seg, i, i + 1 < n ? &suffix[size_t(i) + 1] : nullptr, s, vertex_space, table, p);
    suffix_end = now_s();
  });
  const double t1 = now_s();

  // Stage 2: per first reflection J (largest first: the longest walks back), the shared walk
  // back towards the object, branching into the second reflection at each I < J.
  std::vector<int> firsts;
  if (ghosts)
    for (int j = n - 1; j >= 0; --j)
      if (can_reflect(lens, j) && j > 0 && last_second[size_t(j)] < j) firsts.push_back(j);
  std::atomic<int> compositions{0};
  parallel_for(int(firsts.size()), threads, [&](int task) {
    const int j = firsts[size_t(task)];
    const LightPath& chain = seg.chain[size_t(j)];
    PathState<Tps> st = at_vertex[size_t(j)];
    std::size_t done = 0;
    for (int i = j - 1; i >= last_second[size_t(j)]; --i) {
      const std::size_t upto = seg.arrive[size_t(j)][size_t(i)];
      require(walk(chain, done, upto, st, p.lambda, p.zoom, walk_options(s), &p.indices), ghost_name(i, j));
      done = upto;
      const int ord = ordinal[size_t(i)][size_t(j)];
      if (ord < 0) continue;
      PathState<Tps> turned = st;
      require(walk(seg.turn[size_t(i)], turned, p.lambda, p.zoom, walk_options(s), &p.indices), ghost_name(i, j));
      if (turned.ray.direction != +1)
        throw std::logic_error("ghost ray does not travel forwards after two reflections");
      const std::string name = ghost_name(i, j);
      systems[size_t(ord)] = to_system(compose_suffix(turned, kept_suffix(suffix[size_t(i)], s, name), s, table), s,
                                       name);
      compositions.fetch_add(1);
    }
  });
  const double t2 = now_s();
  if (timings) {
    timings->threads = threads;
    timings->prefix_s = prefix_end > 0 ? prefix_end - t0 : 0;
    timings->suffix_s = first_used < n ? std::max(0.0, suffix_end - t0) : 0.0;
    timings->ghosts_s = t2 - t1;
    timings->total_s = t2 - t0;
    timings->suffix_maps = first_used < n ? n - first_used : 0;
    timings->compositions = compositions.load();
  }
  return systems;
}

ExactOutputs exact_outputs(const LightPath& path, const ExpansionSetup& s, const double* physical) {
  const double lambda = s.layout.lambda >= 0 ? physical[s.layout.lambda] : s.scene.lambda_nm;
  const double zoom = s.layout.zoom >= 0 ? physical[s.layout.zoom] : 0.0;
  auto run = [&](const double* in, PathState<double>& st) {
    st.ray.x = in[s.layout.x];
    st.ray.y = in[s.layout.y];
    // Field coordinates beyond 90° are no forward ray: NaN directions, which the walk rejects.
    optics::direction_of_field_checked(s.plane.field_map, in[s.layout.dx], in[s.layout.dy], st.ray.dx, st.ray.dy);
    st.ray.direction = +1;
    st.transmittance = 1.0;
    st.reflections.clear();
    st.validity.clear();
    const double l = s.layout.lambda >= 0 ? in[s.layout.lambda] : lambda;
    const double z = s.layout.zoom >= 0 ? in[s.layout.zoom] : zoom;
    return walk(path, st, l, z, walk_options(s));
  };
  ExactOutputs r;
  PathState<double> st;
  r.status = run(physical, st);
  if (!r.status.ok()) return r;
  r.values = {st.ray.x, st.ray.y};
  if (s.sensor_direction) {
    r.values.push_back(st.ray.dx);
    r.values.push_back(st.ray.dy);
  }
  if (s.stop_passes)
    for (const StopPass<double>& sp : st.stops) {
      r.values.push_back(sp.x);
      r.values.push_back(sp.y);
    }
  if (s.transmittance) r.values.push_back(st.transmittance);
  if (s.transmittance && s.reflections)
    for (double c : st.reflections) r.values.push_back(c);
  for (const ValidityValue<double>& v : s.kept_validity(path.path.name, st.validity)) r.values.push_back(v.value);
  if (s.jacobian) {
    std::vector<double> jx, jy;
    for (int v = 0; v < s.layout.count; ++v) {
      const double h = 1e-6 * s.inputs[size_t(v)].scale;
      std::vector<double> a(physical, physical + s.layout.count), b = a;
      a[size_t(v)] += h;
      b[size_t(v)] -= h;
      PathState<double> sa, sb;
      const bool ok = run(a.data(), sa).ok() && run(b.data(), sb).ok();
      const double nan = std::numeric_limits<double>::quiet_NaN();
      jx.push_back(ok ? (sa.ray.x - sb.ray.x) / (2 * h) : nan);
      jy.push_back(ok ? (sa.ray.y - sb.ray.y) / (2 * h) : nan);
    }
    r.values.insert(r.values.end(), jx.begin(), jx.end());
    r.values.insert(r.values.end(), jy.begin(), jy.end());
  }
  return r;
}

} // namespace polyc::paths
