// Both routes of the construction kit over the one templated transfer code.
#include "compiler/optics/expansion.h"

#include "compiler/optics/trace.h"
#include "compiler/optics/transfer.h"
#include "polyc/polyc.h"

namespace polyc::optics {

using poly::Tps;
using poly::TpsSystem;

// The one definition of the input variables (names from polyc.h), for the construction kit and
// every PolySystem the paths stage builds (paths::input_variables).
std::vector<poly::Variable> ExpansionSpace::inputs() const {
  std::vector<poly::Variable> v{{POLYC_INPUT_X, centre.x, scale[0]},
                                {POLYC_INPUT_Y, centre.y, scale[1]},
                                {field_input_name(field_map, 'x'), centre.dx, scale[2]},
                                {field_input_name(field_map, 'y'), centre.dy, scale[3]}};
  if (lambda_scale > 0) v.push_back({POLYC_INPUT_LAMBDA, lambda_nm, lambda_scale});
  if (zoom_scale > 0) v.push_back({POLYC_INPUT_ZOOM, zoom, zoom_scale});
  return v;
}

namespace {

void check_space(const ExpansionSpace& space) {
  if (space.degree < 0 || space.degree > poly::kMaxDegree)
    throw ExpansionError("expansion degree " + std::to_string(space.degree) + " is outside 0.." +
                         std::to_string(poly::kMaxDegree));
  if (!valid_direction(space.centre))
    throw ExpansionError("the expansion point is not a valid ray (needs dx² + dy² < 1)");
  if (space.field_map != FieldMap::Cosines && (space.centre.dx != 0 || space.centre.dy != 0))
    throw ExpansionError(std::string("the ") + field_map_name(space.field_map) +
                         " field map needs the expansion point on the axis (dx = dy = 0)");
}

std::shared_ptr<const poly::MonomialTable> table_of(const ExpansionSpace& space) {
  return poly::MonomialTable::get(space.variables(), space.degree);
}

// The ray as a system; a component that stayed a bare constant gets the table.
TpsSystem to_system(const Ray<Tps>& r, const std::shared_ptr<const poly::MonomialTable>& table) {
  std::vector<Tps> out{r.x, r.y, r.dx, r.dy};
  for (Tps& t : out)
    if (!t.has_table()) t = Tps(table) + t;
  return TpsSystem(std::move(out));
}

std::string failure_message(const Path& path, const TraceStatus& status) {
  return "cannot expand path '" + (path.name.empty() ? std::string("(unnamed)") : path.name) +
         "': its expansion point " + describe(status) +
         (status.event >= 0 ? " (event " + std::to_string(status.event) + ")" : std::string());
}

} // namespace

Ray<Tps> ray_variables(const ExpansionSpace& space) {
  check_space(space);
  const auto table = table_of(space);
  auto var = [&](int v, double centre) { return Tps::variable(table, v, 0.0) * space.scale[v] + centre; };
  Ray<Tps> r;
  r.x = var(0, space.centre.x);
  r.y = var(1, space.centre.y);
  r.dx = var(2, space.centre.dx);
  r.dy = var(3, space.centre.dy);
  if (space.field_map != FieldMap::Cosines) {
    const Tps a = r.dx, b = r.dy; // field coordinates: the direction is a series in them
    direction_of_field(space.field_map, a, b, r.dx, r.dy);
  }
  r.direction = space.centre.direction;
  r.t_origin = space.centre.t_origin;
  return r;
}

Tps lambda_variable(const ExpansionSpace& space) {
  if (space.lambda_scale <= 0) return Tps(space.lambda_nm);
  return Tps::variable(table_of(space), space.lambda_variable(), 0.0) * space.lambda_scale + space.lambda_nm;
}

Tps zoom_variable(const ExpansionSpace& space) {
  if (space.zoom_scale <= 0) return Tps(space.zoom);
  return Tps::variable(table_of(space), space.zoom_variable(), 0.0) * space.zoom_scale + space.zoom;
}

PathExpansion expand_path(const Path& path, const ExpansionSpace& space) {
  Ray<Tps> ray = ray_variables(space);
  const Tps lambda = lambda_variable(space), zoom = zoom_variable(space);
  PathExpansion out;
  auto observer = [&](const Event& e, std::size_t, const Ray<Tps>& r, const InterfaceHit<Tps>*) {
    if (e.kind == EventKind::Record)
      out.records.push_back({e.label, e.surface, to_system(r, table_of(space)), r.direction});
  };
  const TraceStatus status = transfer(path, ray, lambda, zoom, observer);
  if (!status.ok()) throw ExpansionError(failure_message(path, status));
  out.ray = to_system(ray, table_of(space));
  out.direction = ray.direction;
  return out;
}

TpsSystem element_system(const Event& event, const ExpansionSpace& space, const Ray<double>& at, int* direction_out) {
  ExpansionSpace local = space;
  local.centre = at;
  local.scale = {1, 1, 1, 1};
  local.field_map = FieldMap::Cosines; // an element's deviation is in the ray's own components
  Ray<Tps> ray = ray_variables(local);
  const Tps lambda = lambda_variable(space), zoom = zoom_variable(space);
  const RayStatus status = apply_event(event, ray, lambda, zoom);
  if (status != RayStatus::Ok)
    throw ExpansionError("cannot expand event at surface " + std::to_string(event.surface + 1) + ": " +
                         describe({status, event.surface, -1}));
  const auto table = table_of(space);
  TpsSystem sys = to_system(ray, table);
  for (int v = 4; v < space.variables(); ++v) sys.outputs().push_back(Tps::variable(table, v));
  if (direction_out) *direction_out = ray.direction;
  return sys;
}

TpsSystem compose_path(const Path& path, const ExpansionSpace& space) {
  const Ray<Tps> start = ray_variables(space);
  const auto table = table_of(space);
  TpsSystem sys = to_system(start, table);
  for (int v = 4; v < space.variables(); ++v) sys.outputs().push_back(Tps::variable(table, v));
  int direction = space.centre.direction;
  for (const Event& e : path.events) {
    if (e.kind == EventKind::Record) continue; // the identity map
    // Expand the element around where the expansion point arrives, and feed it the deviation.
    const std::vector<double> c = sys.constant_part();
    const Ray<double> at{c[0], c[1], c[2], c[3], direction};
    if (!valid_direction(at))
      throw ExpansionError("cannot compose path '" + path.name + "': invalid ray before surface " +
                           std::to_string(e.surface + 1));
    TpsSystem inner = sys;
    for (int k = 0; k < 4; ++k) inner[k] -= c[k];
    const TpsSystem g = element_system(e, space, at, &direction);
    sys = g.compose(inner);
  }
  sys.outputs().resize(4);
  return sys;
}

} // namespace polyc::optics
