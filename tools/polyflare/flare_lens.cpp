// Loading, path selection, expansion and compilation for polyflare and the flare benchmark.
#include "tools/polyflare/flare_lens.h"

#include "compiler/fit/path_lens.h"
#include "frontend/load.h"
#include "runtime/flare/module_evaluator.h"
#include "runtime/flare/poly_system_evaluator.h"
#include "tools/polyflare/exact_evaluator.h"
#include "tools/polyflare/ghost_degree.h"
#ifdef POLYFLARE_HAVE_OPENCL
#include "tools/polyflare/opencl_evaluator.h"
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace polyc::flare::tool {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
int parse_int(const std::string& s, const std::string& whole) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size())
    throw std::invalid_argument("--ghosts '" + whole + "': '" + s + "' is not an integer");
  return v;
}
} // namespace

Backend parse_backend(const std::string& text) {
  if (text == "jit") return Backend::jit;
  if (text == "interpreted") return Backend::interpreted;
  if (text == "reference" || text == "exact") return Backend::reference;
  if (text == "opencl") return Backend::opencl;
  throw std::invalid_argument("backend '" + text +
                              "': expected jit, interpreted, reference or opencl");
}

bool opencl_available() {
#ifdef POLYFLARE_HAVE_OPENCL
  return true;
#else
  return false;
#endif
}

const char* backend_name(Backend b) {
  switch (b) {
  case Backend::jit: return "jit";
  case Backend::interpreted: return "interpreted";
  case Backend::reference: return "reference";
  case Backend::opencl: return "opencl";
  }
  return "?";
}

GhostSelection parse_ghost_selection(const std::string& text) {
  GhostSelection g;
  if (text == "all" || text.empty()) return g;
  g.all = false;
  if (text.rfind("top-", 0) == 0) {
    const int k = parse_int(text.substr(4), text);
    if (k <= 0) throw std::invalid_argument("--ghosts '" + text + "': K must be positive");
    g.top = std::size_t(k);
    return g;
  }
  std::vector<int> v;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    v.push_back(parse_int(text.substr(start, end - start), text));
    start = end + 1;
  }
  if (v.size() % 2)
    throw std::invalid_argument("--ghosts '" + text +
                                "': expected all, top-K or pairs I,J (surfaces, I < J)");
  for (std::size_t k = 0; k < v.size(); k += 2) {
    if (!(v[k] >= 1 && v[k] < v[k + 1]))
      throw std::invalid_argument("--ghosts '" + text + "': ghost " + std::to_string(v[k]) + "," +
                                  std::to_string(v[k + 1]) + " needs 1 <= I < J");
    g.pairs.emplace_back(v[k], v[k + 1]);
  }
  return g;
}

Iris FlareLens::iris() const {
  const LensSystem& lens = file.lens;
  if (lens.stop_index < 0) throw std::invalid_argument(lens_path + ": the lens has no aperture stop");
  const Surface& stop = lens.surfaces[std::size_t(lens.stop_index)];
  if (!(stop.semi_aperture > 0))
    throw std::invalid_argument(lens_path + ": the aperture stop has no semi-aperture; give --iris-radius");
  return Iris(stop.semi_aperture, stop.iris.blades, stop.iris.rotation_deg);
}

EntranceDisc FlareLens::front_aperture(double dx, double dy) const {
  const double dz = std::sqrt(std::max(1e-12, 1.0 - dx * dx - dy * dy));
  double r = file.lens.surfaces.empty() ? 0.0 : file.lens.surfaces.front().semi_aperture;
  if (!(r > 0)) r = 1.5 * std::max(setup.plane.radius_x, setup.plane.radius_y);
  // A ray through (px, py) at the first vertex (z = 0) crosses the entrance plane z_e at
  // p + d / dz · z_e.
  return {dx / dz * setup.plane.z, dy / dz * setup.plane.z, r};
}

std::unique_ptr<FlareLens> load_flare_lens(const std::string& lens_path,
                                           const FlareLensOptions& o) {
  auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  auto f = std::make_unique<FlareLens>();
  f->lens_path = lens_path;
  f->file = frontend::load_lens(lens_path);
  const LensSystem& lens = f->file.lens;

  Scene scene = f->file.scene;
  scene.degree = o.degree;
  scene.vary_wavelength = o.vary_wavelength;
  scene.lambda_min_nm = o.lambda_min_nm;
  scene.lambda_max_nm = o.lambda_max_nm;
  scene.lambda_nm = o.lambda_nm;
  scene.vary_zoom = false;
  scene.zoom = o.zoom;
  scene.image_path = o.image_path;
  scene.ghosts = o.ghosts;
  scene.out_sensor_direction = false;
  scene.out_stop_passes = true;
  scene.out_transmittance = true;
  scene.out_jacobian = false;
  scene.tolerance = 0;
  scene.ghost_threshold = 0;
  if (o.max_degree > 0 && o.max_degree < o.degree)
    throw std::invalid_argument("--max-degree " + std::to_string(o.max_degree) + " is below --degree " +
                                std::to_string(o.degree));
  const bool choose = o.max_degree > o.degree && o.backend != Backend::reference;
  f->min_degree = o.degree;
  f->max_degree = choose ? o.max_degree : o.degree;
  // Chosen degrees are truncations of the expansion at the highest one.
  f->setup = paths::make_setup(lens, scene, f->max_degree);

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<paths::LightPath> all = paths::enumerate_paths(lens, scene, f->setup.path_options);
  bool subset = false;
  if (o.ghosts && !o.ghost_list.empty()) {
    subset = true;
    std::vector<paths::LightPath> chosen;
    for (paths::LightPath& p : all)
      if (!p.ghost) chosen.push_back(std::move(p));
    for (const auto& [i, j] : o.ghost_list) {
      const int n = static_cast<int>(lens.surfaces.size());
      if (j > n)
        throw std::invalid_argument("ghost " + std::to_string(i) + "," + std::to_string(j) +
                                    ": the lens has surfaces 1.." + std::to_string(n));
      if (!paths::can_reflect(lens, i - 1) || !paths::can_reflect(lens, j - 1))
        throw std::invalid_argument("ghost " + std::to_string(i) + "," + std::to_string(j) +
                                    ": surface " +
                                    std::to_string(paths::can_reflect(lens, i - 1) ? j : i) +
                                    " cannot reflect (the aperture stop)");
      chosen.push_back(paths::ghost_path(lens, i - 1, j - 1, f->setup.path_options));
    }
    all = std::move(chosen);
  }
  if (all.empty()) throw std::invalid_argument("no light paths selected");
  f->paths = std::move(all);

  if (o.backend != Backend::reference) {
    if (subset) {
      for (const paths::LightPath& p : f->paths) f->systems.push_back(paths::expand_path(p, f->setup));
    } else {
      f->systems = paths::expand_all(lens, f->setup, nullptr, o.threads);
      if (f->systems.size() != f->paths.size())
        throw std::logic_error("expand_all returned " + std::to_string(f->systems.size()) +
                               " systems for " + std::to_string(f->paths.size()) + " paths");
    }
    f->expand_seconds = seconds_since(t0);
    log("expanded " + std::to_string(f->systems.size()) + " paths at degree " +
        std::to_string(f->setup.degree) + " in " + std::to_string(f->expand_seconds) + " s");
  }

  if (choose) {
    const auto t3 = std::chrono::steady_clock::now();
    DegreeChoiceOptions dc;
    dc.min_degree = o.degree;
    dc.max_degree = o.max_degree;
    dc.flux_tolerance = o.degree_tolerance;
    dc.light = o.light;
    dc.iris_radius = o.iris_radius > 0 ? o.iris_radius : f->iris().radius();
    const double width = o.sensor_width_mm > 0 ? o.sensor_width_mm : lens.sensor.width;
    dc.film_half_width = 0.5 * width;
    dc.film_half_height = 0.5 * width * lens.sensor.height / lens.sensor.width;
    dc.threads = o.threads > 0 ? o.threads : 2;
    const std::vector<DegreeChoice> choices = choose_ghost_degrees(f->paths, f->setup, f->systems, dc);
    f->degree_report = format_degree_choices(choices, o.degree);
    int top = o.degree;
    for (const DegreeChoice& c : choices) top = std::max(top, c.degree);
    f->max_degree = top;
    log("chose per-ghost degrees " + std::to_string(o.degree) + ".." + std::to_string(top) + " in " +
        std::to_string(seconds_since(t3)) + " s");
  }

  if (!o.fit.empty() && o.backend != Backend::reference) {
    const auto t2 = std::chrono::steady_clock::now();
    fit::LensFitOptions lfo;
    lfo.path.fit.norm = fit::parse_norm(o.fit);
    lfo.path.fit.threads = o.threads > 0 ? o.threads : 2;
    lfo.path.domain.threads = o.threads > 0 ? o.threads : 2;
    lfo.path.training = lfo.path.test = o.fit_rays;
    const auto report = fit::fit_lens_systems(lens, f->setup.scene, f->systems, lfo);
    f->fit_report = fit::format_accuracy(f->systems, report);
    f->fit_seconds = seconds_since(t2);
    log("fitted " + std::to_string(report.size()) + " paths (" + o.fit + ", " +
        std::to_string(o.fit_rays) + " rays each) in " + std::to_string(f->fit_seconds) + " s");
  }

  std::map<std::string, double> fixed; // the scene varies only the ray and λ
  switch (o.backend) {
  case Backend::reference:
    f->evaluator = std::make_unique<ExactPathEvaluator>(f->paths, f->setup);
    break;
  case Backend::interpreted:
    f->evaluator = std::make_unique<PolySystemEvaluator>(f->systems, fixed);
    break;
  case Backend::opencl: {
#ifdef POLYFLARE_HAVE_OPENCL
    const auto t1 = std::chrono::steady_clock::now();
    auto e = std::make_unique<OpenClEvaluator>(f->systems, o.opencl_device);
    f->compile_seconds = seconds_since(t1);
    log("built the OpenCL program in " + std::to_string(f->compile_seconds) + " s on " +
        e->describe());
    f->evaluator = std::move(e);
    break;
#else
    throw std::invalid_argument("--device opencl: this polyflare was built without the OpenCL "
                                "back end; use --device cpu");
#endif
  }
  case Backend::jit: {
    const auto t1 = std::chrono::steady_clock::now();
    codegen::Options co;
    co.precision = codegen::Precision::f32;
    co.threads = o.threads > 0 ? unsigned(o.threads) : 2u;
    runtime::Module m = codegen::compile_jit(f->systems, co, &f->compile_report);
    f->compile_seconds = seconds_since(t1);
    log("compiled " + std::to_string(f->compile_report.kernels) + " kernels in " +
        std::to_string(f->compile_seconds) + " s");
    std::vector<std::string> names;
    for (const poly::PolySystem& s : f->systems) names.push_back(s.name);
    f->evaluator = std::make_unique<ModuleEvaluator>(std::move(m), names, fixed);
    break;
  }
  }
  return f;
}

} // namespace polyc::flare::tool
