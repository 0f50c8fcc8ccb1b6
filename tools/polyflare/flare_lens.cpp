// Loading, path selection, expansion and compilation for polyflare and the flare benchmark.
#include "tools/polyflare/flare_lens.h"

#include "compiler/driver/lower.h"
#include "frontend/coatings.h"
#include "frontend/text_util.h"
#include "runtime/flare/module_evaluator.h"
#include "tools/polyflare/clip_surfaces.h"
#include "tools/polyflare/exact_evaluator.h"
#include "tools/polyflare/ghost_degree.h"
#include "tools/polyflare/opencl_evaluator.h"
#include "tools/polyflare/poly_system_evaluator.h"
#include "tools/polyflare/reflectance_evaluator.h"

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
  throw std::invalid_argument("backend '" + text + "': expected jit, interpreted, reference or opencl");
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
    throw std::invalid_argument("--ghosts '" + text + "': expected all, top-K or pairs I,J (surfaces, I < J)");
  for (std::size_t k = 0; k < v.size(); k += 2) {
    if (!(v[k] >= 1 && v[k] < v[k + 1]))
      throw std::invalid_argument("--ghosts '" + text + "': ghost " + std::to_string(v[k]) + "," +
                                  std::to_string(v[k + 1]) + " needs 1 <= I < J");
    g.pairs.emplace_back(v[k], v[k + 1]);
  }
  return g;
}

void parse_clip_surfaces(const std::string& text, FlareLensOptions& o) {
  o.clip_list.clear();
  if (text.empty()) o.clip.reset();
  else if (text == "none") o.clip = FlareLensOptions::Clip::none;
  else if (text == "all") o.clip = FlareLensOptions::Clip::all;
  else if (text == "auto") o.clip = FlareLensOptions::Clip::automatic;
  else {
    o.clip = FlareLensOptions::Clip::list;
    for (std::size_t at = 0; at <= text.size();) {
      const std::size_t comma = std::min(text.find(',', at), text.size());
      const std::string item = text.substr(at, comma - at);
      const std::optional<long> k = polyc::frontend::parse_integer(item);
      if (!k || *k < 1 || *k > 1000000)
        throw std::invalid_argument("--clip-surfaces: '" + item +
                                    "' is not a surface number; expected none, all, auto or 1-based surfaces K,K,...");
      o.clip_list.push_back(int(*k));
      at = comma + 1;
    }
  }
}

namespace {
// The stop's opening as the lens file gives it.
Iris stop_iris(const LensSystem& l, const std::string& lens_path) {
  if (l.stop_index < 0) throw std::invalid_argument(lens_path + ": the lens has no aperture stop");
  const Surface& stop = l.surfaces[std::size_t(l.stop_index)];
  if (!(stop.semi_aperture > 0))
    throw std::invalid_argument(lens_path + ": the aperture stop has no semi-aperture; give --iris-radius");
  return Iris(stop.semi_aperture, stop.iris.blades, stop.iris.rotation_deg);
}
} // namespace

Iris FlareLens::iris() const { return stop_iris(lens(), lens_path); }

EntranceDisc FlareLens::front_aperture(double dx, double dy) const {
  const paths::EntrancePlane& plane = compilation.setup.plane;
  const double dz = std::sqrt(std::max(1e-12, 1.0 - dx * dx - dy * dy));
  double r = lens().surfaces.empty() ? 0.0 : lens().surfaces.front().semi_aperture;
  if (!(r > 0)) r = 1.5 * std::max(plane.radius_x, plane.radius_y);
  // A ray through (px, py) at the first vertex (z = 0) crosses the entrance plane z_e at
  // p + d / dz · z_e.
  return {dx / dz * plane.z, dy / dz * plane.z, r};
}

namespace {

// The flare's scene: what the renderer reads (sensor position, stop passes, T), nothing pruned or
// culled, λ over the band or one wavelength, one zoom position.
driver::SceneOverrides flare_scene(const FlareLensOptions& o) {
  driver::SceneOverrides s;
  s.degree = o.degree;
  s.vary_wavelength = o.vary_wavelength;
  if (o.vary_wavelength) s.band = std::pair{o.lambda_min_nm, o.lambda_max_nm};
  s.lambda_nm = o.lambda_nm;
  s.vary_zoom = false;
  s.zoom = std::to_string(o.zoom);
  s.image_path = o.image_path;
  s.ghosts = o.ghosts;
  s.field_map = o.field_map; // checked (naming the valid maps) by the pipeline's setup
  s.sensor_direction = false;
  s.stop_passes = s.transmittance = true;
  s.jacobian = false;
  s.tolerance = 0.0;
  s.ghost_threshold = 0.0;
  return s;
}

// The "degree" stage of a flare: each ghost's degree by the film flux of the scene's light.
driver::DegreeOptions flux_degrees(const FlareLensOptions& o, const std::string& lens_path) {
  driver::DegreeOptions d;
  d.chooser = driver::DegreeOptions::Chooser::custom;
  d.max_degree = o.max_degree;
  d.choose = [&o, lens_path](driver::Compilation& c) {
    FluxDegreeOptions dc;
    dc.min_degree = o.degree;
    dc.max_degree = o.max_degree;
    dc.flux_tolerance = o.degree_tolerance;
    dc.light = o.light;
    dc.iris_radius = o.iris_radius > 0 ? o.iris_radius : stop_iris(c.lens(), lens_path).radius();
    const double width = o.sensor_width_mm > 0 ? o.sensor_width_mm : c.lens().sensor.width;
    dc.film_half_width = 0.5 * width;
    dc.film_half_height = 0.5 * width * c.lens().sensor.height / c.lens().sensor.width;
    dc.threads = o.threads > 0 ? o.threads : 2;
    return choose_ghost_degrees(c.paths, c.setup, c.systems, dc);
  };
  d.describe = [&o](const driver::Compilation& c) { return format_degree_choices(c.degrees, o.degree); };
  return d;
}

fit::LensFitOptions flare_fit(const FlareLensOptions& o) {
  fit::LensFitOptions lfo;
  lfo.path.fit.norm = fit::parse_norm(o.fit);
  lfo.path.fit.threads = o.threads > 0 ? o.threads : 2;
  lfo.path.domain.threads = o.threads > 0 ? o.threads : 2;
  lfo.path.training = lfo.path.test = o.fit_rays;
  lfo.path.sparse.flop_budget = o.fit_flops;
  lfo.path.sparse.degree = o.fit_degree;
  return lfo;
}

// The evaluator the backend names, over the compiled paths.
std::unique_ptr<PathEvaluator> make_backend(FlareLens& f, const FlareLensOptions& o, driver::Instrumentation* hook,
                                            const std::function<void(const std::string&)>& log) {
  const driver::Compilation& c = f.compilation;
  const std::map<std::string, double> fixed; // the scene varies only the ray and λ
  switch (o.backend) {
  case Backend::reference: return std::make_unique<ExactPathEvaluator>(c.paths, c.setup);
  case Backend::interpreted: return std::make_unique<PolySystemEvaluator>(c.systems, fixed);
  case Backend::opencl: {
    const auto t1 = std::chrono::steady_clock::now();
    auto e = std::make_unique<OpenClEvaluator>(c.systems, o.opencl_device);
    f.compile_seconds = seconds_since(t1);
    log("built the OpenCL program in " + std::to_string(f.compile_seconds) + " s on " + e->describe());
    return e;
  }
  case Backend::jit: {
    codegen::Options co;
    co.precision = codegen::Precision::f32;
    co.threads = o.threads > 0 ? unsigned(o.threads) : 2u;
    if (hook) driver::print_back_end(c.systems, co, *hook);
    const auto t1 = std::chrono::steady_clock::now();
    runtime::Module m = codegen::compile_jit(c.systems, co, &f.compile_report);
    f.compile_seconds = seconds_since(t1);
    if (hook) driver::record_back_end(f.compile_report, *hook);
    log("compiled " + std::to_string(f.compile_report.kernels) + " kernels in " + std::to_string(f.compile_seconds) +
        " s");
    std::vector<std::string> names;
    for (const poly::PolySystem& s : c.systems) names.push_back(s.name);
    return std::make_unique<ModuleEvaluator>(std::move(m), names, fixed);
  }
  }
  return nullptr;
}

// The backend's evaluator, with the ghosts' reflectances from the coatings when they were split off.
std::unique_ptr<PathEvaluator> make_evaluator(FlareLens& f, const FlareLensOptions& o, driver::Instrumentation* hook,
                                              const std::function<void(const std::string&)>& log) {
  std::unique_ptr<PathEvaluator> e = make_backend(f, o, hook, log);
  if (!f.compilation.setup.reflections) return e;
  return std::make_unique<ReflectanceEvaluator>(std::move(e), f.compilation.paths, f.compilation.setup.scene.lambda_nm);
}

// A surface with a multi-layer stack: its reflectance swings in λ and angle faster than a
// low-degree polynomial T follows.
bool has_multilayer_stack(const LensSystem& lens) {
  return std::any_of(lens.surfaces.begin(), lens.surfaces.end(),
                     [](const Surface& s) { return s.coating.present && s.coating.layers.size() > 1; });
}

// --clip-surfaces auto on the compiled systems: exact traces of the rays each path's polynomial
// lands choose its surfaces (clip_surfaces.h), the clipped paths alone are walked again with
// validity outputs (at clip_degree at least), and those that cut no landing ray are pruned.
void clip_automatically(FlareLens& f, const FlareLensOptions& o, const std::string& lens_path,
                        driver::Instrumentation& in, const std::function<void(const std::string&)>& log) {
  driver::Compilation& c = f.compilation;
  const int threads = o.threads > 0 ? o.threads : 2;
  const double iris = o.iris_radius > 0 ? o.iris_radius : stop_iris(c.lens(), lens_path).radius();
  // The larger side both ways: the film's aspect is the renderer's.
  const double film = 0.5 * std::max(o.sensor_width_mm > 0 ? o.sensor_width_mm : c.lens().sensor.width,
                                     c.lens().sensor.height);
  auto t0 = std::chrono::steady_clock::now();
  ClipSurfaceOptions co;
  co.apertures = o.clip_apertures;
  co.threads = threads;
  co.min_share = o.clip_min_share, co.max_outputs = o.clip_max_outputs;
  co.iris_radius = iris, co.film_half_width = co.film_half_height = film;
  co.phantom_share = o.clip_phantom_share;
  f.clip_choice = choose_clip_surfaces(c.paths, c.setup, c.lens().stop_index, o.light, co, &c.systems);
  f.clip_report = f.clip_choice.describe();
  in.record("clip choice", seconds_since(t0));
  log("--clip-surfaces auto: " + f.clip_report + " (" + std::to_string(in.seconds("clip choice")) + " s)");
  if (f.clip_choice.surfaces.empty()) return;
  t0 = std::chrono::steady_clock::now();
  const std::size_t n = add_validity_outputs(c.systems, c.paths, c.lens(), c.setup, f.clip_choice, o.clip_apertures,
                                             o.clip_degree, threads);
  in.record("clip expand", seconds_since(t0));
  log("--clip-surfaces auto: expanded " + std::to_string(n) + " clipped paths again with validity outputs at degree " +
      std::to_string(std::max(o.clip_degree, c.setup.degree)) + " (the rest as compiled) in " +
      std::to_string(in.seconds("clip expand")) + " s");
  if (!o.clip_prune) return;
  t0 = std::chrono::steady_clock::now();
  PruneOptions po;
  po.iris_radius = iris;
  po.film_half_width = po.film_half_height = film;
  po.threads = threads;
  const PruneReport r = prune_validity_outputs(c.systems, c.setup, o.light, po);
  in.record("clip prune", seconds_since(t0));
  log("--clip-surfaces auto: " + r.describe() + " (" + std::to_string(in.seconds("clip prune")) + " s)");
}

} // namespace

std::unique_ptr<FlareLens> load_flare_lens(const std::string& lens_path, const FlareLensOptions& o,
                                           driver::Instrumentation* hook) {
  return load_flare_lens(driver::load(lens_path, "", hook, o.load), lens_path, o, hook);
}

std::unique_ptr<FlareLens> load_flare_lens(LensFile file, const std::string& lens_path, const FlareLensOptions& o,
                                           driver::Instrumentation* hook) {
  auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  if (o.max_degree > 0 && o.max_degree < o.degree)
    throw std::invalid_argument("--max-degree " + std::to_string(o.max_degree) + " is below --degree " +
                                std::to_string(o.degree));
  const char* const maps[] = {"cosines", "equidistant", "stereographic", "equisolid", "auto"};
  if (std::find(std::begin(maps), std::end(maps), o.field_map) == std::end(maps))
    throw std::invalid_argument("--field-map '" + o.field_map +
                                "': expected cosines, equidistant, stereographic, equisolid or auto");
  auto f = std::make_unique<FlareLens>();
  f->lens_path = lens_path;
  if (o.coat_all) {
    const int n = coat_air_glass_surfaces(file.lens, *o.coat_all);
    log("coated " + std::to_string(n) + " air-glass surfaces (" +
        (o.coat_all->layers.empty() ? "quarter wave" : std::to_string(o.coat_all->layers.size()) + " layers") + ")");
  }

  driver::Options p;
  p.scene = flare_scene(o);
  f->render_reflectance = o.backend != Backend::reference && o.ghosts && o.fit.empty() &&
                          (o.reflectance == FlareLensOptions::Reflectance::render ||
                           (o.reflectance == FlareLensOptions::Reflectance::automatic &&
                            has_multilayer_stack(file.lens)));
  p.scene.reflections = f->render_reflectance;
  p.threads = o.threads;
  if (o.ghosts) p.ghosts = o.ghost_list;
  p.expand = o.backend != Backend::reference;
  const bool choose = o.max_degree > o.degree && p.expand;
  if (choose) p.degree = flux_degrees(o, lens_path);
  if (!o.fit.empty() && p.expand) p.fit = flare_fit(o);
  // The default is auto, but for fitted systems (the validity outputs are Taylor series: nothing
  // fits them) and exact tracing (which loses its rays itself).
  using Clip = FlareLensOptions::Clip;
  f->clip = o.clip.value_or(p.fit ? Clip::none : Clip::automatic);
  if (!p.expand) f->clip = Clip::none;
  if (!o.clip && p.fit) log("--clip-surfaces none: validity clipping needs Taylor systems, not --fit");
  if (f->clip != Clip::none) {
    if (p.fit) throw std::invalid_argument("--clip-surfaces needs Taylor systems: it does not go with --fit");
    p.validity_apertures = o.clip_apertures;
    if (f->clip == Clip::all) p.validity_surfaces = std::vector<int>{};
    if (f->clip == Clip::list) {
      std::vector<int> zero_based;
      for (int k : o.clip_list) zero_based.push_back(k - 1);
      p.validity_surfaces = zero_based;
    }
  }
  driver::Instrumentation local;
  driver::Instrumentation& in = hook ? *hook : local;
  f->compilation = driver::compile(std::move(file), p, &in);
  if (f->clip == Clip::automatic) clip_automatically(*f, o, lens_path, in, log);
  const driver::Compilation& c = f->compilation;
  f->min_degree = o.degree;
  f->max_degree = c.setup.degree;
  if (p.expand) {
    f->expand_seconds = in.seconds("expand");
    log("expanded " + std::to_string(c.systems.size()) + " paths at degree " + std::to_string(c.setup.degree) + " in " +
        std::to_string(f->expand_seconds) + " s");
  }
  if (choose) {
    f->degree_report = c.degree_report;
    int top = o.degree;
    for (const passes::DegreeChoice& d : c.degrees) top = std::max(top, d.degree);
    f->max_degree = top;
    log("chose per-ghost degrees " + std::to_string(o.degree) + ".." + std::to_string(top) + " in " +
        std::to_string(in.seconds("degree")) + " s");
  }
  if (p.fit) {
    f->fit_report = fit::format_accuracy(c.systems, c.accuracy);
    f->fit_seconds = in.seconds("fit");
    log("fitted " + std::to_string(c.accuracy.size()) + " paths (" + o.fit + ", " + std::to_string(o.fit_rays) +
        " rays each) in " + std::to_string(f->fit_seconds) + " s");
  }
  f->evaluator = make_evaluator(*f, o, hook, log);
  if (f->render_reflectance) log("ghost reflectances from the coatings at render time (multi-layer stacks)");
  if (hook)
    hook->print("binding", [&] {
      std::string s;
      for (std::size_t k = 0; k < f->evaluator->path_count(); ++k) s += f->evaluator->describe_path(k);
      return s;
    });
  return f;
}

} // namespace polyc::flare::tool
