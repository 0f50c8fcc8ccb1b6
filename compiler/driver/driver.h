// The one compiler pipeline, from a lens file to the PolySystems the back ends lower:
//   lens → setup → paths → expand → cull → degree → prune → fit   (then plan → llvm → asm)
// a linear script of stages, each a pure function of the previous result. Every command runs it
// (polyc compile/stats/emit/eval/trace/fit, polyflare); the scene and the degree are resolved once
// here; after each stage the instrumentation prints its dump (--print-after) and its time
// (--time-passes).
#pragma once

#include "compiler/fit/path_lens.h"
#include "compiler/passes/cull.h"
#include "compiler/passes/degree_select.h"
#include "compiler/passes/prune.h"
#include "compiler/paths/expand.h"
#include "frontend/lens_system.h"
#include "frontend/load.h"

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace polyc::driver {

// The stages in the order they run; each names the dump --print-after=STAGE prints.
//   lens    the lens file as the frontend understood it (every default spelled out)
//   setup   the scene resolved against the lens: degree, inputs and their scaling, outputs
//   paths   the light paths, event by event
//   expand  each path's Taylor expansion (PolySystem text)
//   cull    the ghost energy estimates and what was dropped, then the systems kept
//   degree  the per-path degree choice, then the truncated systems
//   prune   the terms dropped, then the pruned systems
//   fit     the measured accuracy (and the fits), then the final systems
//   plan    the code generator's kernels and which path uses which (back end)
//   llvm    the LLVM IR module (back end)
//   asm     the target assembly (back end)
const std::vector<std::string>& front_end_stages();
const std::vector<std::string>& back_end_stages();
// "lens, setup, ..., asm" (or the front end's only) for --help texts.
std::string stage_list(bool with_back_end);

// Changes to the lens file's scene (what to model); unset fields keep the file's.
struct SceneOverrides {
  std::optional<int> degree;
  std::optional<double> lambda_nm;
  std::optional<std::pair<double, double>>
      band; // MIN, MAX nm; the wavelength then varies (whatever vary_wavelength says)
  std::optional<bool> vary_wavelength;
  std::optional<std::string> zoom; // a zoom position by name or 0-based index; fixes the zoom
  std::optional<bool> vary_zoom;
  std::optional<bool> image_path, ghosts;
  std::optional<std::string> parameterization; // "pupil" | "vertex"
  // Direction inputs: "cosines" | "equidistant" | "stereographic" | "equisolid" (field-angle
  // coordinates, compiler/optics/field_map.h), or "auto": the one whose small minimax fit of the
  // image path measures best (compiler/fit/field_choice.h; the setup stage's notes say why).
  std::optional<std::string> field_map;
  std::optional<bool> sensor_direction, stop_passes, transmittance, jacobian;
  std::optional<bool> reflections; // Scene::out_reflections
  std::optional<double> tolerance, ghost_threshold;
};

// A zoom position by its name or 0-based index; throws std::invalid_argument listing the positions.
int zoom_position(const LensSystem& lens, const std::string& zoom);

// The file's scene with the overrides; throws std::invalid_argument naming a bad value.
Scene resolve_scene(const LensFile& file, const SceneOverrides& overrides);

struct Compilation;

// The "degree" stage: how each path's degree is chosen (one chooser at most).
struct DegreeOptions {
  enum class Chooser {
    none,        // the scene's degree everywhere
    tolerance,   // --auto-degree: lowest degree within criterion.tolerance_mm on sample rays
    error_bound, // --max-error: the same on plausible rays, and float vs double precision
    custom,      // a tool's own measure (polyflare: film flux); `choose` below
  };
  Chooser chooser = Chooser::none;
  passes::PositionCriterion criterion;
  // custom: the paths are expanded at max_degree (at least the scene's); `choose` truncates the
  // systems it keeps lower and returns its choices and a report for the user.
  int max_degree = 0;
  std::function<std::vector<passes::DegreeChoice>(Compilation&)> choose;
  std::function<std::string(const Compilation&)> describe;
};

// What the pipeline does besides the scene (every field has the default of a plain compile).
struct Options {
  SceneOverrides scene;
  int threads = 0; // expansion threads; <= 0: one per hardware thread
  // Which paths: "" every path the scene needs; "image" or "ghost:I,J": that one path. Or, with
  // `ghosts` non-empty, the image path (when the scene asks for it) and these ghosts (1-based
  // surfaces I < J), in this order.
  std::string path;
  std::vector<std::pair<int, int>> ghosts;
  std::optional<double> entrance_z; // rays given at this plane (mm from the first vertex)
  // Validity outputs (paths::ExpansionSetup::validity) at these 0-based surfaces; an empty list:
  // every surface; unset: none. Not with `fit` (the fit does not model them).
  std::optional<std::vector<int>> validity_surfaces;
  bool validity_apertures = true; // with them: the semi-aperture ratios too
  // With validity_surfaces: per path (by name) the subset of them it keeps (the rest keep all;
  // paths::ExpansionSetup::validity_by_path).
  std::map<std::string, std::vector<int>> validity_by_path;
  bool expand = true; // false: stop after "paths" (the exact tracer needs no more)
  DegreeOptions degree;
  std::optional<fit::LensFitOptions> fit; // the "fit" stage: fit and/or measure
};

struct StageTime {
  std::string stage;
  double seconds = 0;
};

// The hook after every stage: prints the dumps asked for and keeps the times.
class Instrumentation {
public:
  Instrumentation() = default;
  // `print_after`: stage names or "all"; throws std::invalid_argument for an unknown name.
  // `tool_stages`: stages a tool adds after the pipeline's (polyflare: "binding").
  Instrumentation(std::vector<std::string> print_after, std::ostream* out, std::vector<std::string> tool_stages = {});
  bool wants(const std::string& stage) const;
  // After a stage: record its time and print its dump if wanted (`dump` is only called then).
  void after(const std::string& stage, double seconds, const std::function<std::string()>& dump);
  void record(const std::string& stage, double seconds) { times_.push_back({stage, seconds}); }
  void print(const std::string& stage, const std::function<std::string()>& dump);
  const std::vector<StageTime>& times() const { return times_; }
  double seconds(const std::string& stage) const; // 0 when the stage did not run
  double total() const;
  // "  lens           0.52 ms" per stage, in the order they ran.
  std::string format_times() const;

private:
  std::vector<std::string> print_after_;
  std::ostream* out_ = nullptr;
  std::vector<StageTime> times_;
};

// The intermediate result every stage reads and extends. The lens file lives on the heap: the
// light paths point into its media, so a Compilation may be moved and copied freely.
struct Compilation {
  std::shared_ptr<const LensFile> file; // null for systems read from a CSV without a lens
  const LensSystem& lens() const { return file->lens; }
  paths::ExpansionSetup setup;         // setup.scene: the resolved scene, setup.degree: built
  std::vector<paths::LightPath> paths; // parallel to systems once expanded
  std::vector<poly::PolySystem> systems;
  std::vector<passes::GhostEnergy> culled;    // dropped ghosts, with their estimates
  std::vector<passes::GhostEnergy> estimates; // every ghost's estimate (when T was built)
  std::vector<passes::DegreeChoice> degrees;  // per path, when a chooser ran
  std::string degree_report;                  // what it chose, for the user
  bool use_double = false;                    // error bound: float rounding would exceed it
  passes::PruneStats pruning;
  std::vector<fit::PathAccuracy> accuracy; // the "fit" stage's comparison (fitted paths)
  paths::ExpandTimings expansion;
};

// Stage "lens": load a lens file (.lens, .fx, .dat, .zmx; `format` when the extension does not
// tell). Throws DiagnosticError with file:line:col.
LensFile load(const std::string& path, const std::string& format = "", Instrumentation* instrumentation = nullptr,
              const frontend::LoadOptions& options = {});

// Every later front-end stage. Throws std::invalid_argument (a scene or option that cannot be
// modelled, naming what to change) or optics::ExpansionError.
Compilation compile(LensFile file, const Options& options, Instrumentation* instrumentation = nullptr);

// The passes after "expand", by name, in the order given (polyc opt --passes); `compile` runs
// pass_names() in order. Throws std::invalid_argument for an unknown pass, or a pass that needs
// the lens on a compilation that has none.
const std::vector<std::string>& pass_names();
void run_passes(Compilation& c, const std::vector<std::string>& passes, const Options& options,
                Instrumentation* instrumentation = nullptr);

// A compilation that starts from PolySystems (a CSV) instead of an expansion, for running passes
// on them. With the lens file, the setup is its scene resolved with `options.scene` (the
// wavelength band and zoom variable as the systems' inputs say; their scaling must match) and
// every system's path is found by its name; without it, only passes that need no lens run
// (prune; cull on the default sensor).
Compilation from_systems(std::vector<poly::PolySystem> systems, const LensFile* file, const Options& options);

// A short account of the decisions (paths, degree, inputs, entrance plane, culled, pruned,
// degrees chosen): the header of `polyc emit --emit=poly`.
std::string describe_report(const Compilation& c);

} // namespace polyc::driver
