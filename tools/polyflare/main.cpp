// polyflare: render the lens flare of a point light — every two-bounce ghost of a lens, and
// optionally its direct image — from the lens's polynomial systems (or by exact tracing) to
// OpenEXR with a PNG preview. Argument parsing only; the work is in runtime/flare.
#include "runtime/flare/image_io.h"
#include "runtime/flare/renderer.h"
#include "tools/polyflare/flare_lens.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

using namespace polyc::flare;
using namespace polyc::flare::tool;

namespace {

enum ExitStatus { kOk = 0, kError = 1, kUsage = 2 };

std::pair<double, double> parse_pair(const std::string& text, const char* what) {
  double a = 0, b = 0;
  char comma = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> a >> comma >> b) || comma != ',' || (in >> extra) || !std::isfinite(a) ||
      !std::isfinite(b))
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

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"polyflare: lens flare of a point light from polynomial optics "
               "(all two-bounce ghosts, optionally the direct image) to OpenEXR",
               "polyflare"};
  std::string lens_path, out = "flare.exr", png, light_dir = "0.05,0.03", spectrum = "blackbody:6500";
  std::string ghosts = "all", filter = "tent:1", device = "cpu", backend = "jit", stats_csv;
  std::string band = "380,780";
  double light_distance = 0, illuminance = 1.0, exposure = 0, iris_radius = 0, iris_rotation = NAN;
  double sensor_width = 0, lambda_fixed = 0;
  int max_degree = 0;
  double degree_tolerance = 0.02;
  int degree = 3, width = 1024, height = 0, threads = 0, blades = -1, zoom = 0, pilot = 48;
  std::uint64_t samples = 1u << 18, seed = 1;
  bool reference = false, direct = false, no_ghosts = false, no_png = false, half = false;
  bool quiet = false, progress = false, no_fit = false, front = false;

  app.add_option("lens", lens_path, "lens file (.lens, .fx, .dat, .zmx)")->required();
  app.add_option("--out,-o", out, "output OpenEXR file")->capture_default_str();
  app.add_option("--light-dir", light_dir,
                 "direction of the light's rays DX,DY (unit-vector components; a light up and "
                 "left in the view sends rays with dy, dx < 0)")
      ->capture_default_str();
  app.add_option("--light-distance", light_distance,
                 "distance of the point light from the entrance plane, mm (0 = infinity)")
      ->capture_default_str();
  app.add_option("--spectrum", spectrum,
                 "light spectrum: blackbody:K, KELVINK, mono:NM, table:NM=W,..., lines:NM=W,...")
      ->capture_default_str();
  app.add_option("--illuminance", illuminance,
                 "illuminance of the light at the lens, lux (the image's luminance is then "
                 "sensor illuminance in lux)")
      ->capture_default_str();
  app.add_option("--samples,-n", samples,
                 "rays per light path (pupil samples × wavelengths per sample)")
      ->capture_default_str();
  app.add_option("--degree,-d", degree, "polynomial degree")->capture_default_str();
  app.add_option("--max-degree", max_degree,
                 "per ghost the lowest degree from --degree up to this one whose film flux from the "
                 "light matches exact tracing (0: --degree everywhere)");
  app.add_option("--degree-tolerance", degree_tolerance,
                 "relative film-flux tolerance of --max-degree's choice")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 10.0));
  app.add_option("--width", width, "image width, pixels")->capture_default_str();
  app.add_option("--height", height, "image height, pixels (default: the sensor's aspect)");
  app.add_option("--sensor-width", sensor_width, "sensor width, mm (default: the lens file's)");
  app.add_option("--seed", seed, "random seed (same seed, same image)")->capture_default_str();
  app.add_option("--ghosts", ghosts, "all | top-K (brightest K) | I,J[,I,J...] (surface pairs)")
      ->capture_default_str();
  app.add_flag("--direct", direct, "also render the direct image of the light (bokeh)");
  app.add_flag("--no-ghosts", no_ghosts, "render no ghosts (with --direct: the bokeh alone)");
  app.add_flag("--reference", reference, "exact ray tracing of every sample (slow, for checking)");
  std::string fit;
  std::size_t fit_rays = 20000;
  bool fit_report = false;
  app.add_option("--fit", fit,
                 "fit each path's polynomial to exact traces over its domain: lsq | minimax "
                 "(default: the Taylor expansion)");
  app.add_option("--fit-rays", fit_rays, "training (and test) rays per path for --fit")
      ->capture_default_str();
  app.add_flag("--fit-report", fit_report, "print the per-path accuracy of Taylor and the fit");
  app.add_option("--backend", backend, "jit | interpreted | reference | opencl")
      ->capture_default_str();
  app.add_option("--device", device, "cpu | opencl[:SPEC] (SPEC: device index or name)")
      ->capture_default_str();
  app.add_option("--zoom", zoom, "zoom position (index)")->capture_default_str();
  app.add_option("--band", band, "wavelength band MIN,MAX nm of the λ variable")->capture_default_str();
  app.add_option("--wavelength", lambda_fixed,
                 "build the paths at this one wavelength (nm) instead of varying λ");
  app.add_option("--iris-radius", iris_radius, "iris radius, mm (default: the stop's semi-aperture)");
  app.add_option("--blades", blades, "iris blades (0 = circle; default: the lens file's)");
  app.add_option("--iris-rotation", iris_rotation, "iris rotation, degrees");
  app.add_option("--filter", filter, "reconstruction filter box|tent|gaussian[:RADIUS px]")
      ->capture_default_str();
  app.add_flag("--front-aperture", front,
               "sample the front element's whole aperture instead of the entrance pupil");
  app.add_flag("--no-pilot", no_fit,
               "sample the whole entrance disc (no pilot pass fitting the sampling rectangle)");
  double max_radius = 16.0;
  bool no_importance = false;
  int lambdas = 4;
  app.add_option("--max-filter-radius", max_radius,
                 "largest adaptive splat radius, pixels (0: no adaptive reconstruction)")
      ->capture_default_str();
  app.add_flag("--no-importance", no_importance,
               "uniform pupil sampling (no footprint importance sampling)");
  app.add_option("--wavelengths-per-sample", lambdas,
                 "wavelengths traced per pupil sample (paths with a λ input)")
      ->capture_default_str();
  app.add_option("--pilot", pilot, "pilot grid size per path")->capture_default_str();
  app.add_option("--png", png, "PNG preview file (default: OUT with .png)");
  app.add_flag("--no-png", no_png, "write no PNG preview");
  app.add_option("--exposure", exposure, "preview exposure in stops over the automatic one")
      ->capture_default_str();
  app.add_flag("--half", half, "write half floats (default: 32-bit float)");
  app.add_option("--stats", stats_csv, "write per-path statistics as CSV");
  app.add_option("--threads,-j", threads, "threads (0: all cores)")->capture_default_str();
  app.add_flag("--progress", progress, "show the progress bar even when stderr is no terminal");
  app.add_flag("--quiet,-q", quiet, "no progress bar and no summary");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }

  try {
    std::string opencl_device;
    if (device.rfind("opencl", 0) == 0) {
      // "opencl" or "opencl:SPEC" (an executor device spec: index or name fragment)
      if (device.size() > 6 && device[6] != ':')
        throw std::invalid_argument("--device '" + device + "': expected cpu or opencl[:SPEC]");
      opencl_device = device.size() > 7 ? device.substr(7) : "";
      if (backend == "jit") backend = "opencl";
    } else if (device != "cpu") {
      throw std::invalid_argument("--device '" + device + "': expected cpu or opencl[:SPEC]");
    }
    if (reference) backend = "reference";
    // Fail before a long render, not after it.
    for (const std::string& file : {out, png, stats_csv}) {
      if (file.empty()) continue;
      const std::filesystem::path dir = std::filesystem::path(file).parent_path();
      if (!dir.empty() && !std::filesystem::is_directory(dir))
        throw std::invalid_argument(file + ": directory '" + dir.string() + "' does not exist");
    }
    FlareLensOptions lo;
    lo.degree = degree;
    lo.backend = parse_backend(backend);
    lo.image_path = direct;
    lo.ghosts = !no_ghosts;
    if (!lo.ghosts && !lo.image_path)
      throw std::invalid_argument("--no-ghosts without --direct leaves nothing to render");
    const GhostSelection selection = parse_ghost_selection(ghosts);
    lo.ghost_list = selection.pairs;
    Light light;
    std::tie(light.dx, light.dy) = parse_pair(light_dir, "--light-dir");
    light.distance_mm = light_distance;
    light.spectrum = Spectrum::parse(spectrum);
    light.illuminance_lux = illuminance;
    light.validate();
    if (lambda_fixed > 0) {
      lo.vary_wavelength = false;
      lo.lambda_nm = lambda_fixed;
    } else if (light.spectrum.is_lines() && light.spectrum.points().size() == 1) {
      lo.vary_wavelength = false; // monochromatic: nothing to vary
      lo.lambda_nm = light.spectrum.points().front().first;
    } else {
      std::tie(lo.lambda_min_nm, lo.lambda_max_nm) = parse_pair(band, "--band");
    }
    lo.zoom = zoom;
    lo.threads = threads;
    lo.fit = fit;
    lo.opencl_device = opencl_device;
    lo.fit_rays = fit_rays;
    lo.light = light;
    lo.iris_radius = iris_radius;
    lo.sensor_width_mm = sensor_width;
    lo.max_degree = max_degree;
    lo.degree_tolerance = degree_tolerance;
    if (!quiet) lo.log = [](const std::string& s) { std::cerr << "polyflare: " << s << "\n"; };

    std::unique_ptr<FlareLens> lens = load_flare_lens(lens_path, lo);
    for (const std::string& w : lens->file.warnings) std::cerr << w << "\n";
    if (fit_report) std::cerr << lens->fit_report;
    if (!quiet && !lens->degree_report.empty()) std::cerr << "polyflare: " << lens->degree_report;

    RenderSettings rs;
    rs.film.sensor_width_mm = sensor_width > 0 ? sensor_width : lens->file.lens.sensor.width;
    rs.film.width = width;
    rs.film.height = height > 0 ? height
                                : std::max(1, int(std::lround(width * lens->file.lens.sensor.height /
                                                              lens->file.lens.sensor.width)));
    if (width <= 0 || width > 16384 || rs.film.height > 16384)
      throw std::invalid_argument("image size must be 1..16384 pixels a side");
    rs.filter = Filter::parse(filter);
    Iris iris = iris_radius > 0 ? Iris(iris_radius) : lens->iris();
    iris = Iris(iris.radius(), blades >= 0 ? blades : iris.blades(),
                std::isfinite(iris_rotation) ? iris_rotation : iris.rotation_deg());
    rs.iris = iris;
    rs.samples = samples;
    rs.seed = seed;
    rs.threads = threads;
    rs.fit_domain = !no_fit;
    rs.pilot_grid = pilot;
    rs.adaptive_filter = max_radius > 0;
    rs.max_filter_radius = std::min(max_radius, 16.0);
    rs.importance = !no_importance;
    if (lambdas < 1 || lambdas > 64)
      throw std::invalid_argument("--wavelengths-per-sample must be 1..64");
    rs.wavelengths_per_sample = static_cast<std::uint32_t>(lambdas);
    // An OpenCL launch costs tens of microseconds: give each one a large batch.
    if (lo.backend == Backend::opencl) rs.tile = 1u << 16;
    rs.progress = quiet ? ProgressBar::Mode::Never
                        : progress ? ProgressBar::Mode::Always : ProgressBar::Mode::Auto;
    if (front) rs.entrance = lens->front_aperture(light.dx, light.dy);

    FlareRenderer renderer(*lens->evaluator, rs);
    std::vector<std::size_t> chosen(lens->evaluator->path_count());
    for (std::size_t i = 0; i < chosen.size(); ++i) chosen[i] = i;
    if (selection.top > 0) {
      std::vector<std::size_t> ghosts_only, keep;
      for (std::size_t i : chosen)
        (lens->evaluator->path(i).ghost_i > 0 ? ghosts_only : keep).push_back(i);
      const auto survey = renderer.survey(ghosts_only, light);
      for (std::size_t i : brightest_paths(survey, selection.top)) keep.push_back(i);
      std::sort(keep.begin(), keep.end());
      chosen = keep;
    }
    const RenderResult result = renderer.render(chosen, light);

    std::map<std::string, std::string> meta;
    meta["lens"] = lens_path + (lens->file.lens.name.empty() ? "" : " (" + lens->file.lens.name + ")");
    meta["light"] = light.describe();
    meta["samples"] = std::to_string(samples) + " per path";
    meta["paths"] = std::to_string(chosen.size()) + (direct ? " (with the image path)" : " ghosts");
    meta["evaluator"] = lens->evaluator->describe();
    meta["degree"] = (lens->max_degree > lens->min_degree
                          ? std::to_string(lens->min_degree) + ".." + std::to_string(lens->max_degree) + " per ghost"
                          : std::to_string(degree)) + (fit.empty() ? " (Taylor)" : " (fitted, " + fit + ")");
    meta["seed"] = std::to_string(seed);
    meta["iris"] = iris.describe();
    meta["filter"] = rs.filter.describe() +
                     (rs.adaptive_filter ? ", widened to each sample's footprint up to " +
                                               fmt("%g", rs.max_filter_radius) + " px"
                                         : std::string());
    meta["sensor"] = fmt("%g", rs.film.sensor_width_mm) + " x " +
                     fmt("%g", rs.film.sensor_height_mm()) + " mm";
    meta["units"] = "linear Rec.709; luminance = sensor illuminance in lux";
    meta["flux"] = fmt("%.6g", result.total_flux()) + " lux mm2 on the sensor";
    meta["software"] = "polyflare (polyc 0.1.0)";
    write_exr(out, result.image, meta, half ? ExrPixelType::Half : ExrPixelType::Float);
    std::string png_file;
    if (!no_png) {
      png_file = png.empty() ? png_path_for(out) : png;
      ToneMap tone;
      tone.exposure_ev = exposure;
      write_png_preview(png_file, result.image, tone);
    }
    if (!stats_csv.empty()) {
      std::ofstream csv(stats_csv);
      if (!csv) throw std::runtime_error(stats_csv + ": cannot open for writing");
      csv << "path,samples,rays,through_iris,on_sensor,flux_lux_mm2,pilot_flux_lux_mm2,"
             "rect_x0,rect_y0,rect_x1,rect_y1\n";
      for (const PathStats& p : result.paths)
        csv << p.name << ',' << p.samples << ',' << p.rays << ',' << p.through << ',' << p.passed
            << ',' << fmt("%.9g", p.flux) << ',' << fmt("%.9g", p.pilot_flux) << ','
            << fmt("%.4g", p.rect_x0) << ',' << fmt("%.4g", p.rect_y0) << ','
            << fmt("%.4g", p.rect_x1) << ',' << fmt("%.4g", p.rect_y1) << '\n';
    }
    if (!quiet) {
      std::cerr << "polyflare: " << chosen.size() << " paths, " << result.rays << " rays in "
                << fmt("%.2f", result.seconds) << " s ("
                << fmt("%.3g", result.rays / std::max(result.seconds, 1e-9)) << " rays/s), "
                << lens->evaluator->describe() << "\n"
                << "polyflare: flux on the sensor " << fmt("%.4g", result.total_flux())
                << " lux mm2; wrote " << out << (png_file.empty() ? "" : " and " + png_file) << "\n";
    }
    return kOk;
  } catch (const std::exception& e) {
    std::cerr << "polyflare: error: " << e.what() << "\n";
    return kError;
  }
}
