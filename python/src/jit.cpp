// polyc.compile and polyc.Module: the pipeline (driver::compile, with the accuracy measured or
// the paths fitted as `polyc compile` does it) lowered by the JIT (codegen::compile_jit), and the
// compiled paths evaluated on NumPy arrays with the GIL released (runtime::Module).
#include "arrays.h"
#include "lens.h"
#include "paths.h"
#include "system.h"

#include "compiler/codegen/codegen.h"
#include "compiler/driver/driver.h"
#include "tools/polyc/fit_options.h" // the command line's fit and measure defaults, shared

#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/variant.h>
#include <nanobind/stl/vector.h>

#include <variant>

namespace polyc::python {

namespace nb = nanobind;
using namespace nb::literals;

namespace {

struct JitModule {
  driver::Compilation compilation; // the systems the module was compiled from (system())
  runtime::Module module;
  codegen::Precision precision = codegen::Precision::f32;

  const poly::PolySystem& system(const std::string& name) const {
    for (const poly::PolySystem& s : compilation.systems)
      if (s.name == name) return s;
    module.path(name); // throws ModuleError listing the paths
    throw nb::value_error(("no path '" + name + "'").c_str());
  }
};

using PathsArg = std::variant<std::string, std::vector<std::string>>;

// paths: "all" (what the scene needs: image and ghosts), "image", "ghosts", or a list of names.
void select_paths(driver::Options& o, const PathsArg& paths) {
  if (const auto* word = std::get_if<std::string>(&paths)) {
    if (*word == "all") {
      o.scene.image_path = o.scene.ghosts = true;
    } else if (*word == "image") {
      o.path = POLYC_PATH_IMAGE;
    } else if (*word == "ghosts") {
      o.scene.image_path = false;
      o.scene.ghosts = true;
    } else {
      o.path = driver_path(*word); // one path by name
    }
    return;
  }
  const auto& names = std::get<std::vector<std::string>>(paths);
  if (names.empty()) throw nb::value_error("paths: an empty list selects nothing");
  bool image = false;
  for (const std::string& n : names) {
    if (n == POLYC_PATH_IMAGE) image = true;
    else o.ghosts.push_back(ghost_pair(n));
  }
  if (o.ghosts.empty()) {
    o.path = POLYC_PATH_IMAGE;
    return;
  }
  o.scene.image_path = image;
  o.scene.ghosts = true;
}

JitModule* compile(const Lens& lens, int degree, const PathsArg& paths, const std::string& precision,
                   std::optional<std::string> fit, std::optional<double> lambda_nm,
                   std::optional<std::pair<double, double>> band, std::optional<std::string> parameterization,
                   std::optional<std::string> zoom, std::optional<bool> sensor_direction, const std::string& measure,
                   std::size_t measure_rays, std::size_t fit_rays, const std::string& fit_paths, std::size_t fit_flops,
                   std::optional<int> fit_degree, std::uint64_t fit_seed, unsigned threads,
                   std::optional<std::string> field_map, const std::string& fit_plane) {
  if (precision != "float" && precision != "double")
    throw nb::value_error(("precision '" + precision + "': expected 'float' or 'double'").c_str());
  if (degree < 1 || degree > 15)
    throw nb::value_error(("degree " + std::to_string(degree) + ": expected 1..15").c_str());
  driver::Options o;
  o.scene.degree = degree;
  o.scene.lambda_nm = lambda_nm;
  o.scene.band = band;
  o.scene.parameterization = parameterization;
  o.scene.field_map = field_map; // checked by the pipeline (resolve_scene)
  o.scene.zoom = zoom;
  o.scene.sensor_direction = sensor_direction;
  select_paths(o, paths);
  // As `polyc compile [--fit NORM] [--measure WHICH]`: every compiled path carries its accuracy.
  cli::FitCliOptions f;
  cli::MeasureCliOptions m;
  f.norm = fit.value_or("");
  if (!f.norm.empty() && f.norm != "taylor" && f.norm != "lsq" && f.norm != "minimax")
    throw nb::value_error(("fit '" + f.norm + "': expected None, 'taylor', 'lsq' or 'minimax'").c_str());
  if (fit_plane != "entrance" && fit_plane != "stop")
    throw nb::value_error(("fit_plane '" + fit_plane + "': expected 'entrance' or 'stop'").c_str());
  f.plane = fit_plane;
  if (fit_paths != "image" && fit_paths != "all")
    throw nb::value_error(("fit_paths '" + fit_paths + "': expected 'image' or 'all'").c_str());
  if (measure != "auto" && measure != "all" && measure != "image" && measure != "none")
    throw nb::value_error(("measure '" + measure + "': expected 'auto', 'all', 'image' or 'none'").c_str());
  if (fit_degree && (*fit_degree < 1 || *fit_degree > 15))
    throw nb::value_error(("fit_degree " + std::to_string(*fit_degree) + ": expected 1..15").c_str());
  f.rays = fit_rays;
  f.paths = fit_paths;
  f.flops = fit_flops;
  f.seed = fit_seed;
  if (fit_degree) {
    f.degree = *fit_degree;
    if (fit_flops == 0) f.basis = "symmetric"; // as --fit-basis symmetric --fit-degree N
  }
  m.paths = measure;
  m.rays = measure_rays;
  if (cli::measures(f, m)) o.fit = cli::lens_measure_options(f, m);

  auto result = std::make_unique<JitModule>();
  result->precision = precision == "double" ? codegen::Precision::f64 : codegen::Precision::f32;
  nb::gil_scoped_release release;
  result->compilation = driver::compile(*lens.file, o);
  codegen::Options co;
  co.precision = result->precision;
  co.threads = std::max(1u, threads);
  co.module_name = lens.lens().name.empty() ? "polyc" : lens.lens().name;
  result->module = codegen::compile_jit(result->compilation.systems, co);
  return result.release();
}

template <class T>
nb::dict eval_as(const JitModule& jm, const polyc_path& path, const std::vector<AnyArray>& inputs, unsigned threads) {
  const std::size_t n = inputs.empty() ? 0 : inputs.front().shape(0);
  std::vector<const T*> in;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string name = path.inputs[i].name;
    check_length(inputs[i], n, name);
    in.push_back(data_as<T>(inputs[i], name));
  }
  std::vector<std::vector<T>> columns(path.num_outputs, std::vector<T>(n));
  std::vector<T*> out;
  for (auto& c : columns) out.push_back(c.data());
  {
    nb::gil_scoped_release release;
    jm.module.eval_parallel(path, reinterpret_cast<const void* const*>(in.data()),
                            reinterpret_cast<void* const*>(out.data()), n, threads);
  }
  nb::dict d;
  for (std::size_t o = 0; o < path.num_outputs; ++o) d[path.output_names[o]] = to_numpy(std::move(columns[o]));
  return d;
}

nb::dict eval(const JitModule& jm, const std::string& name, const std::vector<AnyArray>& inputs, unsigned threads) {
  const polyc_path& path = jm.module.path(name);
  if (inputs.size() != path.num_inputs)
    throw nb::value_error(("path '" + name + "' has " + std::to_string(path.num_inputs) + " inputs, " +
                           std::to_string(inputs.size()) + " given")
                              .c_str());
  return jm.precision == codegen::Precision::f64 ? eval_as<double>(jm, path, inputs, threads)
                                                 : eval_as<float>(jm, path, inputs, threads);
}

nb::dict accuracy(const JitModule& jm, const std::string& name) {
  const runtime::PathAccuracy a = runtime::accuracy(jm.module.path(name));
  nb::dict d;
  d["method"] = std::string(a.method);
  d["max_error"] = a.measured() ? nb::cast(a.max_error) : nb::none();
  d["rms_error"] = a.measured() ? nb::cast(a.rms_error) : nb::none();
  d["rays"] = a.rays;
  d["measured"] = a.measured();
  return d;
}

nb::dict system(const JitModule& jm, const std::string& name) { return system_arrays(jm.system(name)); }

} // namespace

void bind_jit(nb::module_& m) {
  nb::class_<JitModule>(m, "Module", "Light paths of a lens compiled to machine code in memory (polyc.compile).")
      .def_prop_ro(
          "paths",
          [](const JitModule& jm) {
    std::vector<std::string> names;
    for (const polyc_path& p : jm.module.paths()) names.push_back(p.name);
    return names;
          })
      .def_prop_ro("precision",
                   [](const JitModule& jm) { return jm.precision == codegen::Precision::f64 ? "double" : "float"; })
      .def_prop_ro("dtype",
                   [](const JitModule& jm) { return jm.precision == codegen::Precision::f64 ? "float64" : "float32"; })
      .def(
          "inputs",
          [](const JitModule& jm, const std::string& name) {
    std::vector<std::string> names;
    const polyc_path& p = jm.module.path(name);
    for (std::uint32_t i = 0; i < p.num_inputs; ++i) names.push_back(p.inputs[i].name);
    return names;
          },
          "path"_a, "The input names of a path, in order (x, y, dx, dy[, lambda, zoom]).")
      .def(
          "outputs",
          [](const JitModule& jm, const std::string& name) {
    std::vector<std::string> names;
    const polyc_path& p = jm.module.path(name);
    for (std::uint32_t o = 0; o < p.num_outputs; ++o) names.push_back(p.output_names[o]);
    return names;
          },
          "path"_a, "The output names of a path, in order.")
      .def(
          "degree", [](const JitModule& jm, const std::string& name) { return jm.module.path(name).degree; }, "path"_a)
      .def("_eval", &eval, "path"_a, "inputs"_a, "threads"_a)
      .def("accuracy", &accuracy, "path"_a,
           "The error measured against the exact tracer when compiled: method, max_error, rms_error (mm), rays.")
      .def("system", &system, "path"_a,
           "The path's polynomial: inputs with offset/scale, outputs, exponents, coefficients (arrays).")
      .def("__repr__", [](const JitModule& jm) {
        return "<polyc.Module " + std::to_string(jm.module.paths().size()) + " paths, " +
               (jm.precision == codegen::Precision::f64 ? "double" : "float") + ">";
      });

  m.def("_compile", &compile, "lens"_a, "degree"_a, "paths"_a, "precision"_a, "fit"_a.none(), "lambda_nm"_a.none(),
        "band"_a.none(), "parameterization"_a.none(), "zoom"_a.none(), "sensor_direction"_a.none(), "measure"_a,
        "measure_rays"_a, "fit_rays"_a, "fit_paths"_a, "fit_flops"_a, "fit_degree"_a.none(), "fit_seed"_a, "threads"_a,
        "field_map"_a.none(), "fit_plane"_a, nb::rv_policy::take_ownership);
}

} // namespace polyc::python
