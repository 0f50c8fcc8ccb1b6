// The front-end script: each stage reads the Compilation, extends it, and hands it on.
#include "compiler/driver/driver.h"

#include "compiler/driver/report.h"
#include "compiler/fit/field_choice.h"
#include "compiler/poly/print.h"
#include "frontend/load.h"
#include "frontend/print.h"
#include "polyc/polyc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace polyc::driver {
namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }


std::string systems_text(const std::vector<poly::PolySystem>& systems) {
  std::string s;
  for (const poly::PolySystem& system : systems) s += "\n" + poly::to_text(system);
  return s;
}

// The expansion degree, decided here and nowhere else: the scene's, or the highest a degree
// chooser may pick (an error bound defaults to 9; a tool's chooser names its own).
int expansion_degree(const Scene& scene, const Options& o) {
  if (o.degree.chooser == DegreeOptions::Chooser::error_bound && !o.scene.degree) return 9;
  if (o.degree.chooser == DegreeOptions::Chooser::custom) return std::max(scene.degree, o.degree.max_degree);
  return scene.degree;
}

// Stage "setup".
void resolve_setup(Compilation& c, const Options& o) {
  Scene scene = resolve_scene(*c.file, o.scene);
  std::string choice;
  if (scene.field_map == "auto") { // measured: a small fit of the image path in each map
    const int degree = expansion_degree(scene, o);
    const fit::PathFitOptions trial = o.fit ? o.fit->path : fit::PathFitOptions{};
    const fit::FieldMapChoice chosen = fit::choose_field_map(c.lens(), scene, degree, trial);
    scene.field_map = chosen.map;
    choice = fit::describe(chosen, degree, 3000);
  }
  c.setup = paths::make_setup(c.lens(), scene, expansion_degree(scene, o));
  if (!choice.empty()) c.setup.plane.notes.push_back(choice);
  if (o.entrance_z) c.setup.plane.z = c.setup.path_options.entrance_z = *o.entrance_z;
  if (o.validity_surfaces) {
    if (o.fit) throw std::invalid_argument("validity outputs cannot be fitted: use them with Taylor systems");
    for (int k : *o.validity_surfaces)
      if (k < 0 || k >= int(c.lens().surfaces.size()))
        throw std::invalid_argument("validity surface " + std::to_string(k + 1) + " out of range 1.." +
                                    std::to_string(c.lens().surfaces.size()));
    c.setup.validity = true;
    c.setup.validity_apertures = o.validity_apertures;
    c.setup.validity_surfaces = *o.validity_surfaces;
    for (const auto& [path, kept] : o.validity_by_path)
      for (int k : kept)
        if (std::find(o.validity_surfaces->begin(), o.validity_surfaces->end(), k) == o.validity_surfaces->end() &&
            !o.validity_surfaces->empty())
          throw std::invalid_argument("validity surface " + std::to_string(k + 1) + " of " + path +
                                      " is not among the surfaces the walk records");
    c.setup.validity_by_path = o.validity_by_path;
  }
}

// Stage "paths": every path the scene needs, one named path, or a list of ghosts.
void select_paths(Compilation& c, const Options& o) {
  const LensSystem& lens = c.lens();
  const paths::PathOptions& po = c.setup.path_options;
  if (!o.path.empty()) {
    const paths::PathSelector sel = paths::parse_path_selector(o.path, lens);
    c.paths.push_back(sel.ghost ? paths::ghost_path(lens, sel.second, sel.first, po) : paths::image_path(lens, po));
    return;
  }
  if (o.ghosts.empty()) {
    c.paths = paths::enumerate_paths(lens, c.setup.scene, po);
  } else {
    if (c.setup.scene.image_path) c.paths.push_back(paths::image_path(lens, po));
    const int n = static_cast<int>(lens.surfaces.size());
    for (const auto& [i, j] : o.ghosts) {
      const std::string name = "ghost " + std::to_string(i) + "," + std::to_string(j);
      if (!(1 <= i && i < j)) throw std::invalid_argument(name + ": needs 1 <= I < J");
      if (j > n) throw std::invalid_argument(name + ": the lens has surfaces 1.." + std::to_string(n));
      if (!paths::can_reflect(lens, i - 1) || !paths::can_reflect(lens, j - 1)) {
        const int k = paths::can_reflect(lens, i - 1) ? j : i;
        throw std::invalid_argument(name + ": surface " + std::to_string(k) + " cannot reflect: it is " +
                                    paths::why_not_reflecting(lens, k - 1));
      }
      c.paths.push_back(paths::ghost_path(lens, i - 1, j - 1, po));
    }
  }
  if (c.paths.empty()) throw std::invalid_argument("no light paths selected");
}

// Stage "expand": the shared prefix/suffix scheme when the scene's paths are all there, else
// each path by itself.
void expand(Compilation& c, const Options& o) {
  const double t0 = now_s();
  if (o.path.empty() && o.ghosts.empty()) {
    c.systems = paths::expand_all(c.lens(), c.setup, &c.expansion, o.threads);
    if (c.systems.size() != c.paths.size())
      throw std::logic_error("expand_all returned " + std::to_string(c.systems.size()) + " systems for " +
                             std::to_string(c.paths.size()) + " paths");
  } else {
    for (const paths::LightPath& p : c.paths) c.systems.push_back(paths::expand_path(p, c.setup));
  }
  c.expansion.total_s = now_s() - t0;
}

// Stage "cull": with T built, estimate every ghost's energy and drop those below the threshold.
// Paths the user named (one path, a ghost list) are kept.
void cull(Compilation& c, const Options& o) {
  if (!c.setup.transmittance || !o.path.empty() || !o.ghosts.empty()) return;
  const Sensor sensor = c.file ? c.lens().sensor : Sensor{}; // systems without a lens: full frame
  const passes::CullResult r = passes::cull_ghosts(c.systems, sensor, c.setup.scene.ghost_threshold);
  c.culled = r.dropped;
  c.estimates = r.estimates;
  if (r.dropped.empty()) return;
  std::vector<paths::LightPath> kept_paths;
  std::vector<poly::PolySystem> kept_systems;
  for (std::size_t k : r.kept) {
    if (!c.paths.empty()) kept_paths.push_back(std::move(c.paths[k]));
    kept_systems.push_back(std::move(c.systems[k]));
  }
  c.paths = std::move(kept_paths);
  c.systems = std::move(kept_systems);
}

// The passes that trace rays exactly need the lens (a compilation from a CSV may have none).
void require_lens(const Compilation& c, const char* pass) {
  if (!c.file) throw std::invalid_argument(std::string("the ") + pass + " pass needs the lens (the exact tracer)");
}

// Stage "degree": one chooser, then every system truncated to its choice.
void choose_degrees(Compilation& c, const Options& options) {
  using Chooser = DegreeOptions::Chooser;
  const DegreeOptions& o = options.degree;
  if (o.chooser != Chooser::none) require_lens(c, "degree");
  switch (o.chooser) {
  case Chooser::none: return;
  case Chooser::custom:
    c.degrees = o.choose(c);
    if (o.describe) c.degree_report = o.describe(c);
    return; // the tool's chooser truncates what it keeps
  case Chooser::tolerance:
  case Chooser::error_bound: {
    passes::PositionCriterion criterion = o.criterion;
    criterion.plausible_only = criterion.float_rounding = o.chooser == Chooser::error_bound;
    c.degrees = passes::choose_degrees(c.paths, c.systems, c.setup, criterion);
    for (std::size_t k = 0; k < c.systems.size(); ++k)
      c.systems[k] = passes::truncate_degree(c.systems[k], c.degrees[k].degree);
    if (o.chooser == Chooser::error_bound) {
      c.use_double = passes::needs_double(c.degrees, criterion.tolerance_mm);
      c.degree_report = passes::describe_error_bound(c.degrees, criterion.tolerance_mm, c.use_double);
    } else {
      c.degree_report = passes::describe_degrees(c.degrees, c.setup.degree);
    }
    return;
  }
  }
}

// Stage "prune": terms below the scene's tolerance go; so does T where only culling needed it.
void prune(Compilation& c, const Options&) {
  for (poly::PolySystem& s : c.systems) {
    const passes::PruneStats p = passes::prune_terms(s, c.setup.scene.tolerance);
    c.pruning.terms_before += p.terms_before;
    c.pruning.terms_after += p.terms_after;
    c.pruning.worst_bound_mm = std::max(c.pruning.worst_bound_mm, p.worst_bound_mm);
  }
  if (!c.setup.scene.out_transmittance)
    for (poly::PolySystem& s : c.systems)
      std::erase_if(s.outputs, [](const poly::Output& out) { return out.name == POLYC_OUTPUT_T; });
}

// Stage "fit": domain fits and/or the measured accuracy of every path (docs/fitting.md).
void fit_systems(Compilation& c, const Options& o) {
  if (!o.fit) return;
  require_lens(c, "fit");
  c.accuracy = fit::fit_lens_systems(c.lens(), c.setup.scene, c.systems, *o.fit);
}

std::string expand_dump(const Compilation& c) { return systems_text(c.systems); }

std::string fit_dump(const Compilation& c) {
  return fit::format_accuracy(c.systems, c.accuracy) + systems_text(c.systems);
}

std::string cull_dump(const Compilation& c) {
  std::ostringstream o;
  o << "ghost energy estimates: " << c.estimates.size() << ", culled below " << c.setup.scene.ghost_threshold << ": "
    << c.culled.size() << "\n";
  for (const passes::GhostEnergy& g : c.estimates) {
    const bool dropped = std::any_of(c.culled.begin(), c.culled.end(),
                                     [&](const passes::GhostEnergy& d) { return d.name == g.name; });
    o << "  " << g.name << " T " << g.transmittance << " footprint " << g.footprint_mm2 << " mm2 energy " << g.energy
      << (dropped ? " culled" : " kept") << "\n";
  }
  return o.str() + systems_text(c.systems);
}

std::string degree_dump(const Compilation& c) {
  const std::string head = !c.degree_report.empty()
                               ? c.degree_report
                               : "every path at degree " + std::to_string(c.setup.degree) + " (no per-path choice)\n";
  return head + systems_text(c.systems);
}

std::string prune_dump(const Compilation& c) {
  std::ostringstream o;
  o << "pruned " << (c.pruning.terms_before - c.pruning.terms_after) << " of " << c.pruning.terms_before
    << " terms (tolerance " << c.setup.scene.tolerance << ", position error bound " << c.pruning.worst_bound_mm
    << " mm)\n";
  return o.str() + systems_text(c.systems);
}

// The script: every stage after "lens", in order, with the dump that shows what it did. The
// stages from "cull" on are the passes (polyc opt runs them alone).
struct Stage {
  const char* name;
  void (*run)(Compilation&, const Options&);
  std::string (*dump)(const Compilation&);
};
constexpr Stage kStages[] = {
    {"setup", resolve_setup, format_setup},  // the scene resolved against the lens, the degree decided
    {"paths", select_paths, format_paths},   // the light paths, event by event
    {"expand", expand, expand_dump},         // one PolySystem per path
    {"cull", cull, cull_dump},               // the passes: ghosts below the energy threshold go,
    {"degree", choose_degrees, degree_dump}, //   each path's degree is chosen,
    {"prune", prune, prune_dump},            //   small terms go,
    {"fit", fit_systems, fit_dump},          //   paths are fitted and measured
};
constexpr std::size_t kFirstPass = 3;

// Runs one stage and reports it: the hook is the only place a stage is timed or printed.
void run_stage(const Stage& stage, Compilation& c, const Options& o, Instrumentation* in) {
  const double t0 = now_s();
  stage.run(c, o);
  if (in) in->after(stage.name, now_s() - t0, [&] { return stage.dump(c); });
}

} // namespace

const std::vector<std::string>& front_end_stages() {
  static const std::vector<std::string> s = [] {
    std::vector<std::string> names = {"lens"};
    for (const Stage& stage : kStages) names.push_back(stage.name);
    return names;
  }();
  return s;
}

const std::vector<std::string>& back_end_stages() {
  static const std::vector<std::string> s = {"plan", "llvm", "asm"};
  return s;
}

std::string stage_list(bool with_back_end) {
  std::string s;
  for (const std::string& n : front_end_stages()) s += (s.empty() ? "" : ", ") + n;
  if (with_back_end)
    for (const std::string& n : back_end_stages()) s += ", " + n;
  return s;
}

int zoom_position(const LensSystem& lens, const std::string& zoom) {
  int z = lens.zoom_index(zoom);
  if (z < 0) {
    try {
      std::size_t used = 0;
      z = std::stoi(zoom, &used);
      if (used != zoom.size()) z = -1;
    } catch (const std::exception&) {
      z = -1;
    }
  }
  const int n = lens.zoom_count();
  if (z < 0 || z >= n)
    throw std::invalid_argument("no zoom position '" + zoom + "' (the lens has " + std::to_string(n) +
                                (n == 1 ? " position: 0" : " positions: 0.." + std::to_string(n - 1)) + ")");
  return z;
}

Scene resolve_scene(const LensFile& file, const SceneOverrides& o) {
  Scene s = file.scene;
  if (o.degree) s.degree = *o.degree;
  if (o.lambda_nm) s.lambda_nm = *o.lambda_nm;
  if (o.vary_wavelength) s.vary_wavelength = *o.vary_wavelength;
  if (o.band) { // a band makes the wavelength vary over it
    const auto [lo, hi] = *o.band;
    if (!(lo > 0) || !(hi > lo))
      throw std::invalid_argument("the wavelength band " + std::to_string(lo) + ".." + std::to_string(hi) +
                                  " nm is empty: expected 0 < MIN < MAX");
    s.lambda_min_nm = lo;
    s.lambda_max_nm = hi;
    s.vary_wavelength = true;
  }
  if (o.zoom) {
    s.zoom = zoom_position(file.lens, *o.zoom);
    s.vary_zoom = false;
  }
  if (o.vary_zoom) s.vary_zoom = *o.vary_zoom;
  if (o.image_path) s.image_path = *o.image_path;
  if (o.ghosts) s.ghosts = *o.ghosts;
  if (o.parameterization) s.parameterization = *o.parameterization;
  if (o.field_map) {
    if (*o.field_map != "auto") optics::parse_field_map(*o.field_map); // throws naming the valid maps
    s.field_map = *o.field_map;
  }
  if (o.sensor_direction) s.out_sensor_direction = *o.sensor_direction;
  if (o.stop_passes) s.out_stop_passes = *o.stop_passes;
  if (o.transmittance) s.out_transmittance = *o.transmittance;
  if (o.jacobian) s.out_jacobian = *o.jacobian;
  if (o.reflections) s.out_reflections = *o.reflections;
  if (o.tolerance) s.tolerance = *o.tolerance;
  if (o.ghost_threshold) s.ghost_threshold = *o.ghost_threshold;
  return s;
}

Instrumentation::Instrumentation(std::vector<std::string> print_after, std::ostream* out,
                                 std::vector<std::string> tool_stages)
    : print_after_(std::move(print_after)), out_(out) {
  std::vector<std::string> known = front_end_stages();
  known.insert(known.end(), back_end_stages().begin(), back_end_stages().end());
  known.insert(known.end(), tool_stages.begin(), tool_stages.end());
  for (const std::string& n : print_after_)
    if (n != "all" && std::find(known.begin(), known.end(), n) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += k + ", ";
      throw std::invalid_argument("--print-after: unknown stage '" + n + "' (stages: " + list + "all)");
    }
}

bool Instrumentation::wants(const std::string& stage) const {
  return out_ && std::any_of(print_after_.begin(), print_after_.end(),
                             [&](const std::string& n) { return n == stage || n == "all"; });
}

void Instrumentation::after(const std::string& stage, double seconds, const std::function<std::string()>& dump) {
  record(stage, seconds);
  print(stage, dump);
}

void Instrumentation::print(const std::string& stage, const std::function<std::string()>& dump) {
  if (wants(stage)) *out_ << "*** after " << stage << " ***\n" << dump() << "\n";
}

double Instrumentation::seconds(const std::string& stage) const {
  double s = 0;
  for (const StageTime& t : times_)
    if (t.stage == stage) s += t.seconds;
  return s;
}

double Instrumentation::total() const {
  double s = 0;
  for (const StageTime& t : times_) s += t.seconds;
  return s;
}

std::string Instrumentation::format_times() const {
  std::string s;
  char line[128];
  for (const StageTime& t : times_) {
    std::snprintf(line, sizeof line, "  %-14s %9.2f ms\n", t.stage.c_str(), t.seconds * 1e3);
    s += line;
  }
  return s;
}

LensFile load(const std::string& path, const std::string& format, Instrumentation* in,
              const frontend::LoadOptions& options) {
  const double t0 = now_s();
  LensFile file = frontend::load_lens(path, format, options);
  if (in) in->after("lens", now_s() - t0, [&] { return frontend::print_lens_normalized(file); });
  return file;
}

Compilation compile(LensFile file, const Options& o, Instrumentation* in) {
  Compilation c;
  c.file = std::make_shared<const LensFile>(std::move(file));
  for (const Stage& stage : kStages) {
    if (!o.expand && std::string_view(stage.name) == "expand") break; // the exact tracer needs the paths only
    run_stage(stage, c, o, in);
  }
  return c;
}

const std::vector<std::string>& pass_names() {
  static const std::vector<std::string> p(front_end_stages().begin() + 1 + kFirstPass, front_end_stages().end());
  return p;
}

void run_passes(Compilation& c, const std::vector<std::string>& names, const Options& o, Instrumentation* in) {
  for (const std::string& name : names) {
    const auto* stage = std::find_if(std::begin(kStages) + kFirstPass, std::end(kStages),
                                     [&](const Stage& s) { return name == s.name; });
    if (stage == std::end(kStages)) {
      std::string list;
      for (const std::string& p : pass_names()) list += (list.empty() ? "" : ", ") + p;
      throw std::invalid_argument("unknown pass '" + name + "' (passes: " + list + ")");
    }
    run_stage(*stage, c, o, in);
  }
}

Compilation from_systems(std::vector<poly::PolySystem> systems, const LensFile* file, const Options& o) {
  Compilation c;
  if (systems.empty()) throw std::invalid_argument("no polynomial systems");
  c.systems = std::move(systems);
  Scene scene = resolve_scene(file ? *file : LensFile{}, o.scene);
  // The variables the systems have say what the scene varied.
  scene.vary_wavelength = scene.vary_zoom = false;
  for (const poly::Variable& v : c.systems.front().inputs) {
    if (v.name == POLYC_INPUT_LAMBDA) {
      scene.vary_wavelength = true;
      scene.lambda_min_nm = v.offset - v.scale;
      scene.lambda_max_nm = v.offset + v.scale;
    }
    if (v.name == POLYC_INPUT_ZOOM) scene.vary_zoom = true;
  }
  scene.out_transmittance = std::any_of(c.systems.front().outputs.begin(), c.systems.front().outputs.end(),
                                        [](const poly::Output& out) { return out.name == POLYC_OUTPUT_T; });
  int degree = 0;
  for (const poly::PolySystem& s : c.systems) degree = std::max(degree, s.degree);
  if (!file) {
    c.setup.scene = scene;
    c.setup.degree = degree;
    c.setup.inputs = c.systems.front().inputs;
    c.setup.transmittance = scene.out_transmittance;
    return c;
  }
  c.file = std::make_shared<const LensFile>(*file);
  c.setup = paths::make_setup(c.lens(), scene, degree);
  for (const poly::PolySystem& s : c.systems) {
    const auto& a = s.inputs;
    const auto& b = c.setup.inputs;
    bool same = a.size() == b.size();
    for (std::size_t v = 0; same && v < a.size(); ++v)
      same = a[v].name == b[v].name && std::abs(a[v].offset - b[v].offset) <= 1e-12 * (1 + std::abs(b[v].offset)) &&
             std::abs(a[v].scale - b[v].scale) <= 1e-12 * std::abs(b[v].scale);
    if (!same)
      throw std::invalid_argument("the inputs of '" + s.name +
                                  "' are not those of the lens's scene: give the scene options it was built with");
    c.paths.push_back(paths::path_named(c.lens(), s.name, c.setup.path_options));
  }
  return c;
}

std::string describe_report(const Compilation& c) {
  std::ostringstream o;
  int ghosts = 0;
  for (const paths::LightPath& p : c.paths) ghosts += p.ghost;
  o << "paths: " << c.paths.size() << " (" << (c.paths.size() - std::size_t(ghosts)) << " image, " << ghosts
    << " ghosts), degree " << c.setup.degree << ", inputs";
  for (const auto& v : c.setup.inputs) o << " " << v.name;
  o << "\n";
  const paths::EntrancePlane& plane = c.setup.plane;
  o << "entrance plane: " << plane.parameterization << " at z = " << plane.z << " mm, radius " << plane.radius_x
    << " x " << plane.radius_y << " mm, field |dx| <= " << plane.max_dx << ", |dy| <= " << plane.max_dy << "\n";
  for (const std::string& n : plane.notes) o << "note: " << n << "\n";
  if (!c.culled.empty()) {
    o << "culled " << c.culled.size() << " ghosts below energy " << c.setup.scene.ghost_threshold << ":";
    for (const passes::GhostEnergy& g : c.culled) o << " " << g.name << "(" << g.energy << ")";
    o << "\n";
  }
  if (c.pruning.terms_before != c.pruning.terms_after)
    o << "pruned " << (c.pruning.terms_before - c.pruning.terms_after) << " of " << c.pruning.terms_before
      << " terms (position error bound " << c.pruning.worst_bound_mm << " mm)\n";
  if (!c.degrees.empty() && !c.degree_report.empty()) o << c.degree_report;
  return o.str();
}

} // namespace polyc::driver
