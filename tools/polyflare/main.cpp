// polyflare: render the lens flare of a point light — every two-bounce ghost of a lens, and
// optionally its direct image — from the lens's polynomial systems (or by exact tracing) to
// OpenEXR with a PNG preview. Argument parsing only: the pipeline (compiler/driver) builds the
// paths (flare_lens.h), the renderer (runtime/flare) draws them.
#include "runtime/flare/fake_flare.h"
#include "runtime/flare/image_io.h"
#include "runtime/flare/renderer.h"
#include "runtime/flare/spectral_weights.h"
#include "runtime/flare/starburst.h"
#include "tools/polyflare/exact_evaluator.h"
#include "tools/polyflare/flare_lens.h"
#include "tools/polyflare/ghost_check.h"

#include "compiler/driver/driver.h"
#include "frontend/coatings.h"
#include "frontend/focus.h"

#include <CLI/CLI.hpp>
#include <algorithm>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {

enum ExitStatus { kOk = 0, kError = 1, kUsage = 2 };

std::pair<double, double> parse_pair(const std::string& text, const char* what) {
  double a = 0, b = 0;
  char comma = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> a >> comma >> b) || comma != ',' || (in >> extra) || !std::isfinite(a) || !std::isfinite(b))
    throw std::invalid_argument(std::string(what) + " '" + text + "': expected two numbers A,B");
  return {a, b};
}

std::string png_path_for(const std::string& exr) {
  const std::size_t dot = exr.rfind('.');
  const std::size_t slash = exr.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return exr + ".png";
  return exr.substr(0, dot) + ".png";
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
// Every option, as the user gave it.
struct Args {
  std::string lens_path, out = "flare.exr", png, light_dir = "0.05,0.03", spectrum = "blackbody:6500";
  std::string method = "raster";
  double refine_px = 1024;
  int grid = 128, raster_lambdas = 8, max_refine = 8;
  double cell_px = 0, raster_budget = 3e6;
  int raster_min_grid = 8;
  double coarse_film = RenderSettings{}.raster_coarse_px, coarse_peak = RenderSettings{}.raster_coarse_peak, cull = 0;
  std::string ghosts = "all", filter = "tent:1", device = "cpu", backend = "jit", stats_csv, band = "380,780", fit;
  double light_distance = 0, illuminance = 1.0, exposure = 0, iris_radius = 0, iris_rotation = NAN;
  double sensor_width = 0, lambda_fixed = 0, degree_tolerance = 0.02, max_radius = 16.0;
  int max_degree = 0, degree = 3, width = 1024, height = 0, threads = 0, blades = -1, zoom = 0, pilot = 48;
  int lambdas = 4;
  std::uint64_t samples = 1u << 18, seed = 1;
  std::size_t fit_rays = 20000, fit_flops = 0;
  int fit_degree = 11;
  std::string field_map = "cosines", fit_plane = "entrance";
  std::string clip_surfaces; // empty: the default (auto; none with --fit)
  bool clip_apertures = false;
  bool reference = false, direct = false, no_ghosts = false, no_png = false, half = false, quiet = false;
  bool progress = false, no_fit = false, front = false, fit_report = false, no_importance = false;
  bool no_check = false;
  bool time_passes = false, repair = false, auto_exposure = false, no_direct = false, no_starburst = false;
  std::string focus, coating, reflectance = "auto";
  double starburst_px = 1.0;
  int starburst_fft = 512;
  double key = 5e-3;
  std::int64_t fake_seed = -1;
  int fake_ghosts = 32;
  double fake_field = 0.15;
  std::vector<std::string> print_after;
};

void add_options(CLI::App& app, Args& a) {
  app.add_option("lens", a.lens_path, "lens file (.lens, .fx, .dat, .zmx)")->required();
  app.add_option("--out,-o", a.out, "output OpenEXR file")->capture_default_str();
  app.add_option("--light-dir", a.light_dir,
                 "direction of the light's rays DX,DY (unit-vector components; a light up and "
                 "left in the view sends rays with dy, dx < 0)")
      ->capture_default_str();
  app.add_option("--light-distance", a.light_distance,
                 "distance of the point light from the entrance plane, mm (0 = infinity)")
      ->capture_default_str();
  app.add_option("--spectrum", a.spectrum,
                 "light spectrum: blackbody:K, KELVINK, mono:NM, table:NM=W,..., lines:NM=W,...")
      ->capture_default_str();
  app.add_option("--illuminance", a.illuminance,
                 "illuminance of the light at the lens, lux (the image's luminance is then "
                 "sensor illuminance in lux)")
      ->capture_default_str();
  app.add_option("--method", a.method,
                 "raster: a grid of rays per path drawn as exactly clipped polygons (noise-free); "
                 "random: stratified samples splatted with a filter")
      ->capture_default_str()
      ->check(CLI::IsMember({"raster", "random"}));
  app.add_option("--grid", a.grid, "raster: grid cells per side of each path's sampling rectangle")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  app.add_option("--raster-wavelengths", a.raster_lambdas, "raster: wavelengths per path with a λ input")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--refine", a.refine_px,
                 "raster: subdivide cells larger than this on the film, pixels² (or folded cells)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1e9));
  app.add_option("--cell-px", a.cell_px,
                 "raster: adaptive grid, about this many pixels per cell on each ghost's image (0: --grid everywhere)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e4));
  app.add_option("--coating", a.coating,
                 "coat every air-glass surface that has no coating of its own: quarter_wave[@550nm] (MgF2) or "
                 "multi[@550nm] (three layers), none: the lens file's coatings only");
  app.add_option("--reflectance", a.reflectance,
                 "a ghost's two reflectances: from its T polynomial, or render: from the coatings at the cosines "
                 "of incidence its polynomial gives (exact for multi-layer stacks); auto: render where a surface "
                 "has a multi-layer stack")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "polynomial", "render"}));
  app.add_option("--raster-budget", a.raster_budget,
                 "raster: at most this many cells in all (paths x wavelengths x grid^2); above it each ghost's "
                 "grid shrinks by its share of the light (0: no budget)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e12));
  app.add_option("--cull", a.cull,
                 "raster: do not draw a ghost's wavelength whose brightest pixel (times its wavelength count) is "
                 "below this fraction of the light's illuminance (0: draw all)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--coarse-film", a.coarse_film,
                 "raster: dim ghosts (see --coarse-peak) whose cells are at least PX pixels a side on the film are "
                 "drawn into a 2x coarser film (2 PX: 4x), added back smoothly; cheaper, their edges blur by the "
                 "coarse pixel (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e4));
  app.add_option("--coarse-peak", a.coarse_peak,
                 "raster: a ghost's wavelength may go to the coarse film only if its brightest pixel (times its "
                 "wavelength count) is below this fraction of the light's illuminance (1e-5: about one 8-bit step of "
                 "the preview; 1: any ghost)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e300));
  app.add_option("--raster-min-grid", a.raster_min_grid, "raster: the budget never gives a ghost fewer cells a side")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  app.add_option("--max-refine", a.max_refine, "raster: at most this many sub-cells a side (1: no refinement)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--samples,-n", a.samples, "rays per light path (pupil samples × wavelengths per sample)")
      ->capture_default_str();
  app.add_option("--degree,-d", a.degree, "polynomial degree")->capture_default_str();
  app.add_option("--max-degree", a.max_degree,
                 "per ghost the lowest degree from --degree up to this one whose film flux from the "
                 "light matches exact tracing (0: --degree everywhere)");
  app.add_option("--degree-tolerance", a.degree_tolerance, "relative film-flux tolerance of --max-degree's choice")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 10.0));
  app.add_option("--width", a.width, "image width, pixels")->capture_default_str();
  app.add_option("--height", a.height, "image height, pixels (default: the sensor's aspect)");
  app.add_option("--sensor-width", a.sensor_width, "sensor width, mm (default: the lens file's)");
  app.add_option("--seed", a.seed, "random seed (same seed, same image)")->capture_default_str();
  app.add_option("--ghosts", a.ghosts, "all | top-K (brightest K) | I,J[,I,J...] (surface pairs)")
      ->capture_default_str();
  app.add_flag("--direct", a.direct, "render the direct image of the light (the default)");
  app.add_flag("--no-direct", a.no_direct, "no direct image of the light: ghosts only");
  app.add_flag("--no-check", a.no_check,
               "skip the check of the brightest ghosts' polynomials against exact tracing (a warning where one is "
               "more than 10 % off)");
  app.add_flag("--no-starburst", a.no_starburst,
               "draw the direct image geometrically (its bokeh) instead of the iris's diffraction pattern");
  app.add_option("--starburst-scale", a.starburst_px,
                 "pixels per FFT bin of the starburst at 550 nm (its size; 1 bin = λ / (4 D) rad physically)")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1e3));
  app.add_option("--starburst-fft", a.starburst_fft, "FFT size of the starburst (the pattern spans this many bins)")
      ->capture_default_str()
      ->check(CLI::Range(16, 8192));
  app.add_option("--fake", a.fake_seed,
                 "fake flare (the paper's Fig. 10): instead of the lens's ghosts, random ones built from the "
                 "Fig. 7 term groups with spectral variation, the same for the same SEED")
      ->check(CLI::Range(std::int64_t(0), std::int64_t(1) << 62));
  app.add_option("--fake-ghosts", a.fake_ghosts, "with --fake: how many ghosts")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--fake-field", a.fake_field, "with --fake: the light direction |dx|, |dy| the ghosts are built for")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1.0));
  app.add_flag("--no-ghosts", a.no_ghosts, "render no ghosts (with --direct: the bokeh alone)");
  app.add_flag("--reference", a.reference, "exact ray tracing of every sample (slow, for checking)");
  app.add_option("--fit", a.fit,
                 "fit each path's polynomial to exact traces over its domain: lsq | minimax "
                 "(default: the Taylor expansion)");
  app.add_option("--clip-surfaces", a.clip_surfaces,
                 "validity clipping of the ghosts beyond the iris: none | all | auto (per ghost, the surfaces where "
                 "exact tracing loses the rays its polynomial lands, margins at degree 5) | K,K,... (1-based "
                 "surfaces); default: auto, none with --fit");
  app.add_flag("--clip-apertures", a.clip_apertures,
               "with --clip-surfaces: clip at the clear semi-apertures too (vignetting, which --reference does not "
               "model); otherwise only where the ray misses a surface or is totally reflected");
  app.add_option("--fit-rays", a.fit_rays, "training (and test) rays per path for --fit")->capture_default_str();
  app.add_option("--fit-flops", a.fit_flops,
                 "with --fit: sparse fits, each path's terms chosen to at most this many FLOPs per ray from the "
                 "mirror-symmetric monomials to --fit-degree (docs/fitting.md)");
  app.add_option("--fit-degree", a.fit_degree, "with --fit-flops: the candidates' degree")
      ->capture_default_str()
      ->check(CLI::Range(1, 15));
  app.add_option("--field-map", a.field_map,
                 "the paths' direction inputs: cosines (dx, dy), or field-angle coordinates g(theta) (cos phi, sin "
                 "phi) for wide fields: equidistant | stereographic | equisolid | auto (measured per lens; "
                 "docs/fitting.md); the renderer converts the light's direction")
      ->capture_default_str();
  app.add_option("--fit-plane", a.fit_plane,
                 "entrance (the only plane the flare renderer samples; polyc fit --fit-plane stop is not for "
                 "flare: docs/flare.md)")
      ->capture_default_str();
  app.add_flag("--fit-report", a.fit_report, "print the per-path accuracy of Taylor and the fit");
  app.add_option("--backend", a.backend, "jit | interpreted | reference | opencl")->capture_default_str();
  app.add_option("--device", a.device, "cpu | opencl[:SPEC] (SPEC: device index or name)")->capture_default_str();
  app.add_option("--zoom", a.zoom, "zoom position (index)")->capture_default_str();
  app.add_flag("--repair", a.repair,
               "clamp semi-apertures the geometry cannot have (beyond |R|, surfaces crossing at their rims), with a "
               "warning per surface, instead of refusing the lens");
  app.add_option("--focus", a.focus,
                 "place the sensor at the paraxial image of an object this far in front of the first vertex: "
                 "infinity or a length (2m, 1500mm)")
      ->check([](const std::string& s) {
        try {
          polyc::frontend::parse_focus_distance(s);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
  app.add_option("--band", a.band, "wavelength band MIN,MAX nm of the λ variable")->capture_default_str();
  app.add_option("--wavelength", a.lambda_fixed, "build the paths at this one wavelength (nm) instead of varying λ");
  app.add_option("--iris-radius", a.iris_radius, "iris radius, mm (default: the stop's semi-aperture)");
  app.add_option("--blades", a.blades, "iris blades (0 = circle; default: the lens file's)");
  app.add_option("--iris-rotation", a.iris_rotation, "iris rotation, degrees");
  app.add_option("--filter", a.filter, "reconstruction filter box|tent|gaussian[:RADIUS px]")->capture_default_str();
  app.add_flag("--front-aperture", a.front, "sample the front element's whole aperture instead of the entrance pupil");
  app.add_flag("--no-pilot", a.no_fit, "sample the whole entrance disc (no pilot pass fitting the sampling rectangle)");
  app.add_option("--max-filter-radius", a.max_radius,
                 "largest adaptive splat radius, pixels (0: no adaptive reconstruction)")
      ->capture_default_str();
  app.add_flag("--no-importance", a.no_importance, "uniform pupil sampling (no footprint importance sampling)");
  app.add_option("--wavelengths-per-sample", a.lambdas, "wavelengths traced per pupil sample (paths with a λ input)")
      ->capture_default_str();
  app.add_option("--pilot", a.pilot, "pilot grid size per path")->capture_default_str();
  app.add_option("--png", a.png, "PNG preview file (default: OUT with .png)");
  app.add_flag("--no-png", a.no_png, "write no PNG preview");
  app.add_option("--exposure", a.exposure, "preview exposure in stops over the automatic one")->capture_default_str();
  app.add_option("--key", a.key,
                 "preview: this fraction of the light's illuminance maps to mid-grey (exposure relative to the light)")
      ->capture_default_str()
      ->check(CLI::Range(1e-12, 1e6));
  app.add_flag("--auto-exposure", a.auto_exposure,
               "preview: expose for the 99.9th percentile of the image instead of relative to the light");
  app.add_flag("--half", a.half, "write half floats (default: 32-bit float)");
  app.add_option("--stats", a.stats_csv, "write per-path statistics as CSV");
  app.add_option("--threads,-j", a.threads, "threads (0: all cores)")->capture_default_str();
  app.add_flag("--progress", a.progress, "show the progress bar even when stderr is no terminal");
  app.add_flag("--quiet,-q", a.quiet, "no progress bar and no summary");
  std::vector<std::string> stages = polyc::driver::front_end_stages();
  for (const std::string& s : polyc::driver::back_end_stages()) stages.push_back(s);
  stages.push_back("binding");
  stages.push_back("all");
  app.add_option("--print-after", a.print_after,
                 "print the dump after a stage on stderr (repeatable, comma-separated, or all): " +
                     polyc::driver::stage_list(true) + ", binding (how each path meets the renderer)")
      ->delimiter(',')
      ->check(CLI::IsMember(stages));
  app.add_flag("--time-passes", a.time_passes, "print the time of every stage of the compilation");
}

// The light the options describe.
Light parse_light(const Args& a) {
  Light light;
  std::tie(light.dx, light.dy) = parse_pair(a.light_dir, "--light-dir");
  light.distance_mm = a.light_distance;
  light.spectrum = Spectrum::parse(a.spectrum);
  light.illuminance_lux = a.illuminance;
  light.validate();
  return light;
}

// What to compile and how: backend, paths, wavelengths, degrees, fit. Checks the output
// directories first, so that a long render does not fail at its end.
FlareLensOptions lens_options(Args& a, const Light& light, const GhostSelection& selection) {
  std::string opencl_device;
  if (a.device.rfind("opencl", 0) == 0) {
    // "opencl" or "opencl:SPEC" (an executor device spec: index or name fragment)
    if (a.device.size() > 6 && a.device[6] != ':')
      throw std::invalid_argument("--device '" + a.device + "': expected cpu or opencl[:SPEC]");
    opencl_device = a.device.size() > 7 ? a.device.substr(7) : "";
    if (a.backend == "jit") a.backend = "opencl";
  } else if (a.device != "cpu") {
    throw std::invalid_argument("--device '" + a.device + "': expected cpu or opencl[:SPEC]");
  }
  if (a.reference) a.backend = "reference";
  std::optional<polyc::Coating> coat_all;
  if (!a.coating.empty()) {
    std::string error;
    coat_all = polyc::parse_coating_spec(a.coating, &error);
    if (!coat_all) throw std::invalid_argument("--coating: " + error);
    if (!coat_all->present) coat_all.reset(); // none
  }
  for (const std::string& file : {a.out, a.png, a.stats_csv}) {
    if (file.empty()) continue;
    const std::filesystem::path dir = std::filesystem::path(file).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
      throw std::invalid_argument(file + ": directory '" + dir.string() + "' does not exist");
  }
  FlareLensOptions lo;
  lo.degree = a.degree;
  lo.backend = parse_backend(a.backend);
  if (a.direct && a.no_direct) throw std::invalid_argument("--direct and --no-direct contradict each other");
  if (a.fit_flops > 0 && a.fit.empty())
    throw std::invalid_argument("--fit-flops " + std::to_string(a.fit_flops) +
                                " chooses the terms of a fit: give --fit lsq or --fit minimax as well");
  if (a.fit_plane == "stop")
    throw std::invalid_argument(
        "--fit-plane stop cannot be rendered: its paths take the ray's position on the aperture stop, but the flare "
        "renderer lays its grid and samples on the entrance pupil (each carrying the light's irradiance times its "
        "entrance-plane area), and where a ghost first crosses the stop (after both reflections when they lie in "
        "front of it) is known only by tracing each ray. Fit on the entrance plane instead: --fit minimax "
        "[--fit-flops B] [--field-map MAP] (docs/flare.md, \"Fits and field coordinates\")");
  if (a.fit_plane != "entrance")
    throw std::invalid_argument("--fit-plane '" + a.fit_plane + "': expected entrance (stop is not for flare)");
  lo.field_map = a.field_map;
  lo.image_path = !a.no_direct;
  lo.ghosts = !a.no_ghosts;
  if (a.fake_seed >= 0) {
    if (a.no_ghosts) throw std::invalid_argument("--fake with --no-ghosts leaves no ghosts to fake");
    if (a.reference || a.max_degree > 0 || !a.fit.empty())
      throw std::invalid_argument("--fake ghosts have no lens to trace, fit or raise in degree: drop --reference, "
                                  "--max-degree and --fit");
    // The lens gives the film, the iris and the light's image; its ghosts are not built.
    lo.ghosts = false;
    lo.image_path = true;
  }
  if (!lo.ghosts && !lo.image_path)
    throw std::invalid_argument("--no-ghosts with --no-direct leaves nothing to render");
  lo.ghost_list = selection.pairs;
  if (a.lambda_fixed > 0) {
    lo.vary_wavelength = false;
    lo.lambda_nm = a.lambda_fixed;
  } else if (light.spectrum.is_lines() && light.spectrum.points().size() == 1) {
    lo.vary_wavelength = false; // monochromatic: nothing to vary
    lo.lambda_nm = light.spectrum.points().front().first;
  } else {
    std::tie(lo.lambda_min_nm, lo.lambda_max_nm) = parse_pair(a.band, "--band");
  }
  lo.zoom = a.zoom;
  lo.load.repair = a.repair;
  if (!a.focus.empty()) lo.load.focus_mm = polyc::frontend::parse_focus_distance(a.focus);
  lo.threads = a.threads;
  lo.fit = a.fit;
  lo.opencl_device = opencl_device;
  lo.fit_rays = a.fit_rays;
  lo.fit_flops = a.fit_flops;
  lo.fit_degree = a.fit_degree;
  lo.light = light;
  lo.iris_radius = a.iris_radius;
  lo.sensor_width_mm = a.sensor_width;
  lo.max_degree = a.max_degree;
  lo.degree_tolerance = a.degree_tolerance;
  if (!a.quiet) lo.log = [](const std::string& s) { std::cerr << "polyflare: " << s << "\n"; };
  lo.coat_all = coat_all;
  lo.clip_apertures = a.clip_apertures;
  parse_clip_surfaces(a.clip_surfaces, lo);
  lo.reflectance = a.reflectance == "render"       ? FlareLensOptions::Reflectance::render
                   : a.reflectance == "polynomial" ? FlareLensOptions::Reflectance::polynomial
                                                   : FlareLensOptions::Reflectance::automatic;
  return lo;
}

// Film, filter, iris, sampling and threads of the render.
RenderSettings render_settings(const Args& a, const FlareLens& lens, Backend backend, const Light& light) {
  const polyc::Sensor& sensor = lens.lens().sensor;
  RenderSettings rs;
  rs.film.sensor_width_mm = a.sensor_width > 0 ? a.sensor_width : sensor.width;
  rs.film.width = a.width;
  rs.film.height = a.height > 0 ? a.height : std::max(1, int(std::lround(a.width * sensor.height / sensor.width)));
  if (a.width <= 0 || a.width > 16384 || rs.film.height > 16384)
    throw std::invalid_argument("image size must be 1..16384 pixels a side");
  rs.filter = Filter::parse(a.filter);
  Iris iris = a.iris_radius > 0 ? Iris(a.iris_radius) : lens.iris();
  rs.iris = Iris(iris.radius(), a.blades >= 0 ? a.blades : iris.blades(),
                 std::isfinite(a.iris_rotation) ? a.iris_rotation : iris.rotation_deg());
  rs.method = a.method == "raster" ? RenderSettings::Method::Raster : RenderSettings::Method::Random;
  rs.raster_grid = a.grid;
  rs.raster_wavelengths = a.raster_lambdas;
  rs.raster_refine_px = a.refine_px;
  rs.raster_max_refine = a.max_refine;
  rs.raster_cell_px = a.cell_px;
  rs.raster_budget = a.raster_budget;
  rs.raster_min_grid = a.raster_min_grid;
  rs.raster_coarse_px = a.coarse_film;
  rs.raster_coarse_peak = a.coarse_peak;
  rs.raster_cull = a.cull;
  rs.samples = a.samples;
  rs.seed = a.seed;
  rs.threads = a.threads;
  rs.fit_domain = !a.no_fit;
  rs.pilot_grid = a.pilot;
  rs.adaptive_filter = a.max_radius > 0;
  rs.max_filter_radius = std::min(a.max_radius, 16.0);
  rs.importance = !a.no_importance;
  if (a.lambdas < 1 || a.lambdas > 64) throw std::invalid_argument("--wavelengths-per-sample must be 1..64");
  rs.wavelengths_per_sample = static_cast<std::uint32_t>(a.lambdas);
  // An OpenCL launch costs tens of microseconds: give each one a large batch.
  if (backend == Backend::opencl) rs.tile = 1u << 16;
  rs.progress = a.quiet ? ProgressBar::Mode::Never : a.progress ? ProgressBar::Mode::Always : ProgressBar::Mode::Auto;
  if (a.front) rs.entrance = lens.front_aperture(light.dx, light.dy);
  return rs;
}

// Every path, or (--ghosts top-K) the image path and the K ghosts that a survey finds brightest.
std::vector<std::size_t> chosen_paths(const PathEvaluator& evaluator, FlareRenderer& renderer,
                                      const GhostSelection& selection, const Light& light) {
  std::vector<std::size_t> chosen(evaluator.path_count());
  for (std::size_t i = 0; i < chosen.size(); ++i) chosen[i] = i;
  if (selection.top == 0) return chosen;
  std::vector<std::size_t> ghosts_only, keep;
  for (std::size_t i : chosen) (evaluator.path(i).ghost_i > 0 ? ghosts_only : keep).push_back(i);
  const auto survey = renderer.survey(ghosts_only, light);
  for (std::size_t i : brightest_paths(survey, selection.top)) keep.push_back(i);
  std::sort(keep.begin(), keep.end());
  return keep;
}

// The EXR's attributes: what was rendered, how, from what.
std::map<std::string, std::string> exr_metadata(const Args& a, const FlareLens& lens, const RenderSettings& rs,
                                                const Light& light, std::size_t paths, const RenderResult& result) {
  std::map<std::string, std::string> meta;
  const std::string& name = lens.lens().name;
  meta["lens"] = a.lens_path + (name.empty() ? "" : " (" + name + ")");
  meta["light"] = light.describe();
  meta["samples"] = rs.method == RenderSettings::Method::Raster
                        ? "raster grid " + std::to_string(a.grid) + "^2, " + std::to_string(a.raster_lambdas) +
                              " wavelengths, refine > " + fmt("%g", a.refine_px) + " px2"
                        : std::to_string(a.samples) + " per path";
  meta["paths"] = std::to_string(paths) + (a.no_direct ? " ghosts" : " (with the image path)");
  meta["evaluator"] = a.fake_seed >= 0 ? "fake flare, seed " + std::to_string(a.fake_seed) + ", " +
                                             std::to_string(a.fake_ghosts) + " ghosts"
                                       : lens.evaluator->describe();
  meta["degree"] = (lens.max_degree > lens.min_degree
                        ? std::to_string(lens.min_degree) + ".." + std::to_string(lens.max_degree) + " per ghost"
                        : std::to_string(a.degree)) +
                   (a.fit.empty() ? " (Taylor)" : " (fitted, " + a.fit + ")");
  meta["seed"] = std::to_string(a.seed);
  meta["iris"] = rs.iris.describe();
  meta["filter"] = rs.filter.describe() + (rs.adaptive_filter ? ", widened to each sample's footprint up to " +
                                                                    fmt("%g", rs.max_filter_radius) + " px"
                                                              : std::string());
  meta["sensor"] = fmt("%g", rs.film.sensor_width_mm) + " x " + fmt("%g", rs.film.sensor_height_mm()) + " mm";
  meta["units"] = "linear Rec.709; luminance = sensor illuminance in lux";
  meta["flux"] = fmt("%.6g", result.total_flux()) + " lux mm2 on the sensor";
  meta["illuminance"] = fmt("%.9g", light.illuminance_lux); // the preview's exposure is relative to it
  meta["software"] = "polyflare (polyc 0.1.0)";
  return meta;
}

void write_stats_csv(const std::string& path, const RenderResult& result) {
  std::ofstream csv(path);
  if (!csv) throw std::runtime_error(path + ": cannot open for writing");
  csv << "path,samples,rays,through_iris,on_sensor,flux_lux_mm2,pilot_flux_lux_mm2,"
         "rect_x0,rect_y0,rect_x1,rect_y1,raster_grid,raster_wavelengths,dispersion_mm,flux_spread\n";
  for (const PathStats& p : result.paths)
    csv << p.name << ',' << p.samples << ',' << p.rays << ',' << p.through << ',' << p.passed << ','
        << fmt("%.9g", p.flux) << ',' << fmt("%.9g", p.pilot_flux) << ',' << fmt("%.4g", p.rect_x0) << ','
        << fmt("%.4g", p.rect_y0) << ',' << fmt("%.4g", p.rect_x1) << ',' << fmt("%.4g", p.rect_y1) << ','
        << p.raster_grid << ',' << p.raster_wavelengths << ',' << fmt("%.4g", p.dispersion_mm) << ','
        << fmt("%.4g", p.flux_spread) << '\n';
}

// What --cull left out: items, and their share of the flux.
std::string culled_summary(const RenderSettings& rs, const RenderResult& result) {
  if (!(rs.raster_cull > 0)) return {};
  long items = 0, culled = 0;
  double flux = 0, culled_flux = 0;
  for (const PathStats& p : result.paths) {
    items += p.raster_wavelengths, culled += p.culled, flux += p.flux;
    if (p.raster_wavelengths > 0) culled_flux += p.flux * p.culled / p.raster_wavelengths;
  }
  return "; --cull " + fmt("%.3g", rs.raster_cull) + ": " + std::to_string(culled) + " of " + std::to_string(items) +
         " ghost wavelengths not drawn (about " + fmt("%.2g", flux > 0 ? 100 * culled_flux / flux : 0.0) +
         " % of the flux)";
}

// What the raster budget chose: the grids' range and how many paths it made coarser.
std::string raster_summary(const RenderSettings& rs, const RenderResult& result) {
  std::vector<int> grids;
  for (const PathStats& p : result.paths)
    if (p.raster_grid > 0) grids.push_back(p.raster_grid);
  if (grids.empty()) return "raster: no paths";
  std::sort(grids.begin(), grids.end());
  const auto coarser = std::count_if(grids.begin(), grids.end(), [&](int g) { return g < rs.raster_grid; });
  return "raster grids " + std::to_string(grids.front()) + ".." + std::to_string(grids.back()) +
         " cells a side (median " + std::to_string(grids[grids.size() / 2]) + "), " + std::to_string(coarser) + " of " +
         std::to_string(grids.size()) + " paths below --grid " + std::to_string(rs.raster_grid) +
         (rs.raster_budget > 0 ? " (--raster-budget " + fmt("%.4g", rs.raster_budget) + " cells)" : std::string()) +
         culled_summary(rs, result) + "\npolyflare: raster CPU s: pilot " + fmt("%.2f", result.raster_cpu.pilot) +
         ", grids " + fmt("%.2f", result.raster_cpu.grids) + ", drawing " + fmt("%.2f", result.raster_cpu.draw) +
         ", resolve " + fmt("%.2f", result.raster_cpu.resolve);
}

// The ghosts and the light's direct image. With the starburst, the direct image (a point at
// focus) is drawn as the iris's diffraction pattern carrying the image path's light, centred
// on its luminance centroid; each of 32 equal-energy parts of the spectrum at its own scale ∝ λ.
RenderResult render_scene(const PathEvaluator& evaluator, FlareRenderer& renderer,
                          const std::vector<std::size_t>& chosen, const Light& light, const Args& a) {
  std::vector<std::size_t> ghosts, direct;
  for (std::size_t p : chosen) (evaluator.path(p).ghost_i > 0 ? ghosts : direct).push_back(p);
  if (direct.empty() || a.no_starburst) return renderer.render(chosen, light);
  RenderResult result = ghosts.empty() ? RenderResult{} : renderer.render(ghosts, light);
  const RenderResult image = renderer.render(direct, light);
  const FilmGeometry& film = renderer.settings().film;
  if (result.image.width() == 0) result.image = Image(film.width, film.height);
  double cx = 0, cy = 0, w = 0, r2 = 0;
  for (int j = 0; j < film.height; ++j)
    for (int i = 0; i < film.width; ++i) {
      const double* p = image.image.pixel(i, j);
      const double y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      cx += y * (i + 0.5), cy += y * (j + 0.5), w += y, r2 += y * ((i + 0.5) * (i + 0.5) + (j + 0.5) * (j + 0.5));
    }
  // A defocused light (a near one) keeps its geometric image, the bokeh: the pattern belongs
  // to a point image (rms radius below 3 px).
  const bool point = w > 0 && r2 / w - (cx / w) * (cx / w) - (cy / w) * (cy / w) < 9.0;
  if (!point) result.image.add(image.image);
  if (point) {
    const Starburst burst(renderer.settings().iris, a.starburst_fft);
    const SpectralWeights spectral(light.spectrum, light.illuminance_lux);
    constexpr int kParts = 32, kSub = 8; // enough parts that the rings blur into colour fringes
    std::array<std::array<double, 3>, kParts> rgb{};
    std::array<double, 3> sum{0, 0, 0};
    for (int l = 0; l < kParts; ++l)
      for (int q = 0; q < kSub; ++q) {
        const SpectralWeights::Entry e = spectral.sample((l + (q + 0.5) / kSub) / kParts);
        for (int c = 0; c < 3; ++c) rgb[l][c] += e.rgb[c], sum[c] += e.rgb[c];
      }
    const std::array<double, 3> total = image.image.sum();
    for (int l = 0; l < kParts; ++l) {
      std::array<double, 3> part{};
      for (int c = 0; c < 3; ++c) part[c] = sum[c] > 0 ? total[c] * rgb[l][c] / sum[c] : 0.0;
      burst.draw(result.image, cx / w, cy / w, a.starburst_px, spectral.sample((l + 0.5) / kParts).nm, part);
    }
  }
  for (const PathStats& st : image.paths) result.paths.push_back(st);
  result.rays += image.rays;
  result.seconds += image.seconds;
  return result;
}

// The T of a ghost that reflects at a multi-layer stack swings over the band faster than a
// low-degree polynomial follows (docs/flare.md, "Coatings"): with --reflectance polynomial say
// so rather than render it quietly wrong. The default evaluates the reflectances at render time.
void warn_multilayer_polynomials(const FlareLens& lens, Backend backend) {
  if (backend == Backend::reference || lens.render_reflectance || !lens.degree_report.empty()) return;
  for (const auto& s : lens.lens().surfaces) {
    if (s.coating.present && s.coating.layers.size() > 1) {
      std::cerr << "polyflare: warning: multi-layer coatings with --reflectance polynomial: a ghost's polynomial T "
                   "can be off by 10 % or more over a wide band (docs/flare.md); --reflectance render (the default) "
                   "evaluates the coatings at render time, --reference traces exactly\n";
      return;
    }
  }
}

// The brightest ghosts' polynomials against exact tracing on a few hundred rays each
// (ghost_check.h): a warning where one puts clearly more or less light on the film.
void check_polynomials(const FlareLens& lens, const std::vector<std::size_t>& chosen, const RenderSettings& rs,
                       const Light& light, const Args& a) {
  std::vector<std::size_t> ghosts;
  for (std::size_t p : chosen)
    if (lens.evaluator->path(p).ghost_i > 0) ghosts.push_back(p);
  if (ghosts.empty()) return;
  GhostCheckOptions o;
  o.flux.grid = 16;
  o.flux.wavelengths = 3;
  o.flux.light = light;
  o.flux.iris_radius = rs.iris.radius();
  o.flux.film_half_width = 0.5 * rs.film.sensor_width_mm;
  o.flux.film_half_height = 0.5 * rs.film.sensor_height_mm();
  o.flux.threads = a.threads > 0 ? a.threads : 2;
  o.transmittance = !lens.render_reflectance; // exact tracing has no render-time reflectances
  o.clipped = lens.clip != FlareLensOptions::Clip::none;
  const ExactPathEvaluator exact(lens.compilation.paths, lens.compilation.setup);
  const GhostCheckReport report = check_ghosts(*lens.evaluator, exact, ghosts, lens.compilation.setup, o);
  const std::string warning = format_ghost_check(report, o);
  std::cerr << warning;
  if (!a.quiet && warning.empty() && !report.checked.empty())
    std::cerr << "polyflare: checked the brightest " << report.checked.size()
              << (report.checked.size() == 1 ? " ghost (" : " ghosts (") << fmt("%.0f", 100 * report.checked_share)
              << " % of the light) against exact tracing: within " << fmt("%.0f", 100 * o.tolerance) << " % ("
              << fmt("%.2f", report.seconds) << " s)\n";
}

int run(Args& a) {
  // The paths: the pipeline builds and compiles them (or sets up exact tracing).
  const GhostSelection selection = parse_ghost_selection(a.ghosts);
  const Light light = parse_light(a);
  FlareLensOptions lo = lens_options(a, light, selection);
  polyc::driver::Instrumentation hook(a.print_after, a.print_after.empty() ? nullptr : &std::cerr, {"binding"});
  std::unique_ptr<FlareLens> lens = load_flare_lens(a.lens_path, lo, &hook);
  for (const std::string& w : lens->file().warnings) std::cerr << w << "\n";
  warn_multilayer_polynomials(*lens, lo.backend);
  if (a.fit_report) std::cerr << lens->fit_report;
  if (!a.quiet && !lens->degree_report.empty()) std::cerr << "polyflare: " << lens->degree_report;
  if (a.time_passes) std::cerr << "polyflare: compilation stages\n" << hook.format_times();

  // The render.
  const RenderSettings rs = render_settings(a, *lens, lo.backend, light);
  std::unique_ptr<FakeFlareEvaluator> fake;
  const PathEvaluator* evaluator = lens->evaluator.get();
  if (a.fake_seed >= 0) {
    FakeFlareSettings fs;
    fs.seed = std::uint64_t(a.fake_seed);
    fs.ghosts = a.fake_ghosts;
    fs.entrance = evaluator->entrance(0); // the image path's disc: the lens's entrance pupil
    fs.field = a.fake_field;
    fs.iris_radius_mm = rs.iris.radius();
    fs.sensor_half_width_mm = 0.5 * rs.film.sensor_width_mm;
    fake = std::make_unique<FakeFlareEvaluator>(evaluator, fs);
    evaluator = fake.get();
    hook.print("binding", [&] {
      std::string s;
      for (std::size_t k = 0; k < fake->path_count(); ++k)
        if (fake->path(k).ghost_i > 0) s += fake->describe_path(k);
      return s;
    });
    if (!a.quiet) std::cerr << "polyflare: " << fake->describe() << "\n";
  }
  FlareRenderer renderer(*evaluator, rs);
  std::vector<std::size_t> chosen = chosen_paths(*evaluator, renderer, selection, light);
  if (a.no_direct) // --fake builds the image path for the entrance pupil only
    chosen.erase(
        std::remove_if(chosen.begin(), chosen.end(), [&](std::size_t p) { return evaluator->path(p).ghost_i <= 0; }),
        chosen.end());
  if (!a.no_check && a.fake_seed < 0 && lo.backend != Backend::reference)
    check_polynomials(*lens, chosen, rs, light, a);
  RenderResult result = render_scene(*evaluator, renderer, chosen, light, a);

  // The files: linear EXR, the PNG preview, per-path statistics.
  write_exr(a.out, result.image, exr_metadata(a, *lens, rs, light, chosen.size(), result),
            a.half ? ExrPixelType::Half : ExrPixelType::Float);
  std::string png_file;
  if (!a.no_png) {
    png_file = a.png.empty() ? png_path_for(a.out) : a.png;
    ToneMap tone;
    tone.exposure_ev = a.exposure;
    tone.light_lux = a.auto_exposure ? 0.0 : light.illuminance_lux;
    tone.key = a.key;
    write_png_preview(png_file, result.image, tone);
  }
  if (!a.stats_csv.empty()) write_stats_csv(a.stats_csv, result);
  if (!a.quiet) {
    std::cerr << "polyflare: " << chosen.size() << " paths, " << result.rays << " rays in "
              << fmt("%.2f", result.seconds) << " s (" << fmt("%.3g", result.rays / std::max(result.seconds, 1e-9))
              << " rays/s), " << evaluator->describe() << "\n"
              << "polyflare: flux on the sensor " << fmt("%.4g", result.total_flux()) << " lux mm2; wrote " << a.out
              << (png_file.empty() ? "" : " and " + png_file) << "\n";
    if (rs.method == RenderSettings::Method::Raster) std::cerr << "polyflare: " << raster_summary(rs, result) << "\n";
  }
  return kOk;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"polyflare: lens flare of a point light from polynomial optics "
               "(all two-bounce ghosts, optionally the direct image) to OpenEXR",
               "polyflare"};
  Args a;
  add_options(app, a);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  try {
    return run(a);
  } catch (const std::exception& e) {
    std::cerr << "polyflare: error: " << e.what() << "\n";
    return kError;
  }
}
