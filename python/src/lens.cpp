// Loading lenses (driver::load: .lens, .fx, .dat, .zmx; frontend::parse_lens_string for text)
// and their first-order data as a dict (frontend/paraxial.h, what `polyc info` prints).
#include "lens.h"

#include "compiler/driver/driver.h"
#include "frontend/focus.h"
#include "frontend/load.h"
#include "frontend/paraxial.h"
#include "frontend/print.h"

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

namespace polyc::python {

namespace nb = nanobind;
using namespace nb::literals;

namespace {

const char* shape_name(SurfaceShape s) {
  switch (s) {
  case SurfaceShape::Spherical: return "spherical";
  case SurfaceShape::Flat: return "flat";
  case SurfaceShape::CylinderX: return "cylinder-x";
  case SurfaceShape::CylinderY: return "cylinder-y";
  case SurfaceShape::Asphere: return "asphere";
  }
  return "?";
}

nb::dict two(const char* a, double va, const char* b, double vb) {
  nb::dict d;
  d[a] = va;
  d[b] = vb;
  return d;
}

nb::dict meridian_dict(const frontend::MeridianData& m) {
  nb::dict d;
  d["efl"] = m.efl;
  d["bfd"] = m.bfd;
  d["ffd"] = m.ffd;
  d["f_number"] = m.f_number;
  d["front_principal"] = m.front_principal;
  d["rear_principal"] = m.rear_principal;
  d["entrance_pupil"] = two("z", m.entrance_pupil, "radius", m.entrance_pupil_radius);
  d["exit_pupil"] = two("z", m.exit_pupil, "radius", m.exit_pupil_radius);
  d["afocal"] = m.afocal;
  return d;
}

// First-order data of the y meridian at the top level (x too when the lens is anamorphic),
// distances in mm, signed along +z; pupil positions from the first / last vertex.
// repair and focus as polyc's --repair and --focus ("" keeps the file's sensor; "infinity", "2 m").
frontend::LoadOptions load_options(bool repair, const std::string& focus) {
  frontend::LoadOptions options;
  options.repair = repair;
  if (!focus.empty()) options.focus_mm = frontend::parse_focus_distance(focus);
  return options;
}

nb::dict info(const Lens& l, int zoom, double lambda_nm) {
  const LensSystem& lens = l.lens();
  if (zoom < 0 || zoom >= lens.zoom_count())
    throw nb::value_error(
        ("zoom position " + std::to_string(zoom) + " out of range: the lens has " + std::to_string(lens.zoom_count()))
            .c_str());
  const frontend::FirstOrderData f = frontend::first_order_data(lens, zoom, lambda_nm);
  nb::dict d = meridian_dict(f.y);
  d["name"] = lens.name;
  d["source"] = lens.source;
  d["path"] = l.origin;
  d["lambda_nm"] = f.lambda_nm;
  d["anamorphic"] = f.anamorphic;
  if (f.anamorphic) d["x"] = meridian_dict(f.x);
  d["stop"] = lens.stop_index + 1; // 1-based, as in the lens file and the ghost names
  d["stop_radius"] = f.stop_radius;
  d["total_track"] = f.total_track;
  d["sensor_distance"] = f.sensor_distance;
  d["sensor"] = two("width", lens.sensor.width, "height", lens.sensor.height);
  d["zoom"] = zoom;
  d["zoom_positions"] = lens.zoom_positions;
  d["ghosts"] = frontend::two_bounce_ghost_count(lens);
  nb::list surfaces;
  for (const Surface& s : lens.surfaces) {
    nb::dict e;
    e["shape"] = shape_name(s.shape);
    e["radius"] = s.radius;
    e["thickness"] = s.thickness_at(zoom);
    e["semi_aperture"] = s.semi_aperture;
    e["medium"] = s.medium.name;
    e["index"] = s.medium.index(lambda_nm);
    e["stop"] = s.is_stop;
    surfaces.append(e);
  }
  d["surfaces"] = surfaces;
  return d;
}

} // namespace

void bind_lens(nb::module_& m) {
  nb::class_<Lens>(m, "Lens", "A lens prescription as polyc's frontend understood it (immutable).")
      .def_prop_ro("name", [](const Lens& l) { return l.lens().name; })
      .def_prop_ro(
          "path", [](const Lens& l) { return l.origin; }, "the file it was loaded from (or parse_lens's name)")
      .def_prop_ro(
          "warnings", [](const Lens& l) { return l.file->warnings; }, "FILE:LINE:COL warnings of the load")
      .def_prop_ro("surface_count", [](const Lens& l) { return l.lens().surfaces.size(); })
      .def("info", &info, "zoom"_a = 0, "lambda_nm"_a = polyc::kLambdaD_nm,
           "First-order data (dict): efl, bfd, f_number, entrance_pupil {z, radius}, surfaces, stop, ...")
      .def(
          "text", [](const Lens& l) { return frontend::print_lens_normalized(*l.file); },
          "The lens in the DSL with every default spelled out (the pipeline's 'lens' dump).")
      .def("__repr__", [](const Lens& l) {
        return "<polyc.Lens '" + (l.lens().name.empty() ? l.origin : l.lens().name) + "', " +
               std::to_string(l.lens().surfaces.size()) + " surfaces>";
      });

  m.def(
      "_load_lens",
      [](const std::string& path, const std::string& format, bool repair, const std::string& focus) {
    return Lens{std::make_shared<const LensFile>(driver::load(path, format, nullptr, load_options(repair, focus))),
                path};
      },
      "path"_a, "format"_a = "", "repair"_a = false, "focus"_a = "");
  m.def(
      "_parse_lens",
      [](const std::string& text, const std::string& name, const std::string& format, bool repair,
         const std::string& focus) {
    return Lens{
        std::make_shared<const LensFile>(frontend::parse_lens_string(text, name, format, load_options(repair, focus))),
        name};
      },
      "text"_a, "name"_a, "format"_a = "", "repair"_a = false, "focus"_a = "");
}

} // namespace polyc::python
