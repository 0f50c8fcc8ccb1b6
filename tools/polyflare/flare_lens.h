// From a lens file to something the flare renderer can evaluate: the compiler pipeline
// (compiler/driver) with the flare's scene — the ghosts (and the image path), λ over the band,
// stop passes and T, per-ghost degrees chosen by film flux as its "degree" stage — then an
// evaluator: the JIT, interpreted polynomials, OpenCL, or exact tracing for --reference.
#pragma once
#include "compiler/codegen/codegen.h"
#include "compiler/driver/driver.h"
#include "frontend/lens_system.h"
#include "runtime/flare/iris.h"
#include "runtime/flare/light.h"
#include "runtime/flare/path_evaluator.h"
#include "runtime/flare/renderer.h"
#include "tools/polyflare/clip_surfaces.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace polyc::flare::tool {

enum class Backend { jit, interpreted, reference, opencl };
// "jit" | "interpreted" | "reference" | "opencl"
Backend parse_backend(const std::string& text);
const char* backend_name(Backend b);

struct FlareLensOptions {
  frontend::LoadOptions load; // --repair, --focus
  int degree = 3;
  Backend backend = Backend::jit;
  bool ghosts = true;                          // every two-bounce ghost (or `ghost_list`)
  bool image_path = false;                     // the direct image of the light (its bokeh)
  std::vector<std::pair<int, int>> ghost_list; // (I, J), 1-based, I < J; empty: all ghosts
  bool vary_wavelength = true;                 // λ an input variable over [lambda_min_nm, lambda_max_nm] ...
  double lambda_min_nm = 380, lambda_max_nm = 780;
  double lambda_nm = 587.56; // ... or the one wavelength
  int zoom = 0;
  int threads = 0;
  // The paths' direction inputs (polyc --field-map): "cosines", a field map ("equidistant",
  // "stereographic", "equisolid"; compiler/optics/field_map.h) or "auto" (the driver's measured
  // choice). The renderer still hands every evaluator direction cosines: the path binding converts
  // them (runtime/flare/path_binding.h), exact tracing converts them back.
  std::string field_map = "cosines";
  // Replace each Taylor system by a polynomial fitted to exact traces over the path's plausible
  // domain (compiler/fit: "lsq" or "minimax"; empty: keep Taylor), with this many rays.
  std::string fit;
  std::size_t fit_rays = 20000;
  std::size_t fit_flops = 0; // > 0: sparse fits to this many FLOPs per ray per path (fit/select.h) ...
  int fit_degree = 11;       // ... from the mirror-symmetric monomials to this degree
  // The scene, for what is modelled from it (the per-ghost degree choice): the light,
  // the iris radius (0: the stop's semi-aperture) and the sensor width (0: the lens file's).
  Light light;
  double iris_radius = 0, sensor_width_mm = 0;
  // > degree: each ghost gets the lowest degree from `degree` to max_degree whose film flux from
  // the light agrees with exact tracing within degree_tolerance (ghost_degree.h).
  int max_degree = 0;
  double degree_tolerance = 0.02;
  // --coating: this coating on every air–glass surface that has none of its own (the scene's
  // lens as if coated by its maker; frontend/coatings.h).
  std::optional<Coating> coat_all;
  // Where a ghost's two reflectances come from: its T polynomial, or the coatings evaluated at
  // render time at the cosines of incidence the polynomial gives (ReflectanceEvaluator; exact
  // for multi-layer stacks, which a polynomial T does not follow); automatic: at render time
  // when some surface has a multi-layer stack. Exact tracing always evaluates them exactly.
  enum class Reflectance { automatic, polynomial, render };
  Reflectance reflectance = Reflectance::automatic;
  // Validity outputs (--clip-surfaces): none; every surface; the surfaces where exact traces of
  // the ghosts lose rays (clip_surfaces.h); or the 1-based surfaces in clip_list. Taylor only.
  // Unset (the default): automatic, or none for fitted systems (with a note; an explicit choice
  // with --fit is an error).
  enum class Clip { none, all, automatic, list };
  std::optional<Clip> clip;
  std::vector<int> clip_list;
  bool clip_apertures = false; // the semi-aperture ratios too (vignetting --reference does not model)
  bool clip_prune = true;      // auto: drop validity outputs that cut no grid ray (clip_surfaces.h PruneOptions)
  // auto: the validity outputs at this degree at least (each clipped path walked again with them;
  // the rest of every path at its own degree: the margins' truncation is most of what clipping
  // leaves, docs/flare.md).
  int clip_degree = 5;
  // auto: a ghost's share of rays lost at a surface to clip there (0: one ray), and its validity
  // outputs at most before pruning (after it: the binding's kMaxMargins, those that cut most first).
  double clip_min_share = 0;
  int clip_max_outputs = 2 * kMaxMargins;
  // auto: the faintest phantom light left unclipped, as a share of all ghosts' (ClipSurfaceOptions).
  double clip_phantom_share = ClipSurfaceOptions{}.phantom_share;
  std::string opencl_device;                   // executor device spec for Backend::opencl ("" the first device)
  std::function<void(const std::string&)> log; // progress notes (may be empty)
};

struct FlareLens {
  std::string lens_path;
  // The pipeline's result: the lens file, setup, the selected paths (evaluator order) and their
  // systems (none for the reference).
  driver::Compilation compilation;
  std::unique_ptr<PathEvaluator> evaluator;
  double expand_seconds = 0, fit_seconds = 0, compile_seconds = 0;
  std::string fit_report;             // per path accuracy, Taylor vs fitted (when fitted)
  std::string degree_report;          // the ghosts that needed more than `degree` (with max_degree)
  int min_degree = 0, max_degree = 0; // of the compiled paths
  bool render_reflectance = false;    // the ghosts' reflectances come from the coatings at render time
  std::string clip_report;            // --clip-surfaces auto: the surfaces chosen and why
  FlareLensOptions::Clip clip = FlareLensOptions::Clip::none; // what the options resolved to
  ClipSurfaceChoice clip_choice;                              // --clip-surfaces auto: each path's surfaces and losses
  codegen::CompileReport compile_report;

  const LensFile& file() const { return *compilation.file; }
  const LensSystem& lens() const { return compilation.lens(); }
  const std::vector<poly::PolySystem>& systems() const { return compilation.systems; }

  // The stop's opening as the lens file gives it (semi-aperture, blades, rotation).
  Iris iris() const;
  // The front element's clear aperture projected along a light direction onto the entrance
  // plane: every ray that can enter the lens crosses the entrance plane inside it.
  EntranceDisc front_aperture(double dx, double dy) const;
};

// Throws polyc::DiagnosticError (lens file problems, with file:line:col) or
// std::invalid_argument / codegen::CodegenError with a message naming what to change.
// Heap-allocated: the evaluator refers into the object. `hook` sees every stage (the pipeline's,
// the JIT's plan/llvm/asm, and "binding": how each path's inputs and outputs meet the renderer).
std::unique_ptr<FlareLens> load_flare_lens(const std::string& lens_path, const FlareLensOptions& options,
                                           driver::Instrumentation* hook = nullptr);
// The same for a lens already loaded (the Python module's parsed text); `lens_path` names it in
// messages.
std::unique_ptr<FlareLens> load_flare_lens(LensFile file, const std::string& lens_path, const FlareLensOptions& options,
                                           driver::Instrumentation* hook = nullptr);

// "all", "top-K", or "I,J[,I,J...]"; top-K returns K in `top` and no pairs.
struct GhostSelection {
  bool all = true;
  std::size_t top = 0;
  std::vector<std::pair<int, int>> pairs;
};
GhostSelection parse_ghost_selection(const std::string& text);

// --clip-surfaces: "none", "all", "auto" or 1-based surfaces "K,K,..." into o.clip and
// o.clip_list; "" leaves the default (auto, or none for fitted systems).
void parse_clip_surfaces(const std::string& text, FlareLensOptions& o);

} // namespace polyc::flare::tool
