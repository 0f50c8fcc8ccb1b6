// `polyc image LENS --scene PICTURE|TARGET -o OUT.exr`: what the sensor records of a planar
// scene at a distance through the lens (paper sec. 5, figs. 11 and 13), by the camera
// polynomial (JIT, float) or, with --reference, its exact inverse; OpenEXR and a PNG preview.
// Argument parsing and reporting only: the work is in tools/lens_image.
#include "commands.h"
#include "lens_input.h"

#include "compiler/camera/camera.h"
#include "compiler/camera/camera_fit.h"
#include "compiler/camera/exact_inverse.h"
#include "compiler/camera/jit_camera.h"
#include "frontend/paraxial.h"
#include "runtime/flare/image_io.h"
#include "runtime/flare/spectral_weights.h"
#include "tools/lens_image/image_bins.h"
#include "tools/lens_image/lens_image.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace {
using namespace polyc;

struct ImageCommandOptions {
  std::string lens, format, scene = "checkerboard", output, png, zoom, fit, light = "table:400=1,700=1";
  std::string distance = "2m", scene_width, sensor, compare, crop, front = "auto", domain = "auto";
  int degree = 7, width = 480, height = 0, samples = 16, threads = 0, blades = -1, bin = 8;
  double tilt_deg = 0, focus_shift_mm = 0, stop_scale = 0, f_number = 0, blade_rotation_deg = 0, exposure_ev = 0;
  std::uint64_t seed = 1;
  bool reference = false, auto_exposure = false, no_png = false;
  cli::LoadFlags load;
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string png_path_for(const std::string& exr) {
  const std::size_t dot = exr.rfind('.'), slash = exr.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return exr + ".png";
  return exr.substr(0, dot) + ".png";
}

// "36x24" in mm.
std::pair<double, double> parse_sensor(const std::string& text) {
  double w = 0, h = 0;
  char x = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || (in >> extra) || !(w > 0) || !(h > 0) || !std::isfinite(w) ||
      !std::isfinite(h))
    throw std::invalid_argument("--sensor '" + text + "': expected WIDTHxHEIGHT in mm, e.g. 36x24");
  return {w, h};
}

// The scene's width when not given: what the frame sees at the scene distance through the stop
// centre at the sensor's edge (x = half width), exactly; the paraxial estimate when that ray
// does not pass (a fisheye's image circle inside the frame). Also what shows focus breathing.
double frame_width_at(const camera::CameraPolynomial& cam, const LensSystem& lens, int zoom, double distance,
                      bool* exact) {
  camera::CameraSample s;
  s.x_sensor = cam.geometry.sensor_half_x;
  s.lambda_nm = cam.geometry.lambda_nm;
  s.focus_mm = cam.geometry.focus_mm;
  camera::CameraRay r;
  camera::evaluate_exact(cam, std::span(&s, 1), std::span(&r, 1));
  if (r.status == camera::CameraStatus::Ok) {
    lens_image::PlaneGeometry plane;
    plane.distance_mm = distance;
    plane.width_mm = plane.height_mm = 1.0;
    const optics::Ray<double> front = r.at_vertex_plane();
    if (const auto hit = lens_image::intersect(plane, front.x, front.y, front.dx, front.dy)) {
      *exact = true;
      return 2 * std::abs(0.5 - hit->s);
    }
  }
  *exact = false;
  const double efl = std::abs(frontend::paraxial_data(lens, zoom).efl);
  return 2 * cam.geometry.sensor_half_x * distance / efl;
}

POLYC_COMMAND("image", "Render what the sensor records of a planar scene (a picture or a test target) through the lens",
              [](CLI::App& sub) {
  auto o = std::make_shared<ImageCommandOptions>();
  sub.add_option("lens", o->lens, "lens file: .lens, .fx, .dat, .zmx")->required();
  sub.add_option("--format", o->format, "input format when the extension does not tell")
      ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  cli::add_load_options(sub, o->load);
  sub.add_option("--scene", o->scene,
                 "what is on the plane: a picture (.png sRGB, .exr linear RGB) or a target: white | "
                 "checkerboard[:N] (N squares across) | siemens[:N] (N dark spokes) | points[:CxR[:RADIUS]] "
                 "(a grid of bright dots, RADIUS a fraction of the width)")
      ->capture_default_str();
  sub.add_option("--distance", o->distance,
                 "scene plane's distance in front of the first vertex (2m, 1500mm; a bare number is mm)")
      ->capture_default_str();
  sub.add_option("--scene-width", o->scene_width,
                 "the picture's width on the plane (a length; default: what the frame sees at that distance "
                 "through the stop centre at the sensor's edge)");
  sub.add_option("--tilt", o->tilt_deg, "tilt the plane about the x axis, degrees (> 0: its top farther away)")
      ->capture_default_str();
  sub.add_option("-o,--output", o->output, "output OpenEXR (linear Rec.709; 1 = a white scene at the frame centre)")
      ->required();
  sub.add_option("--png", o->png, "PNG preview (default: the output with .png)");
  sub.add_flag("--no-png", o->no_png, "do not write the PNG preview");
  sub.add_option("--exposure", o->exposure_ev, "preview exposure in stops")->capture_default_str();
  sub.add_flag("--auto-exposure", o->auto_exposure, "preview: the 99.9th percentile of the luminance maps to 1");
  sub.add_option("--width", o->width, "image width in pixels")->capture_default_str()->check(CLI::Range(1, 16384));
  sub.add_option("--height", o->height, "image height in pixels (default: the sensor's aspect)")
      ->check(CLI::Range(1, 16384));
  sub.add_option("--sensor", o->sensor, "sensor size WIDTHxHEIGHT in mm (default: the lens file's)");
  sub.add_option("--crop", o->crop,
                 "render only a window of the sensor: X,Y,WIDTH in mm (its centre and width; the height follows "
                 "from --width/--height), e.g. 15,9,3 for a corner at 12x magnification");
  sub.add_option("--spp", o->samples,
                 "samples per pixel, rounded up to a square n^2: stratified n x n on the pixel, on the aperture "
                 "and in n^2 wavelength strata")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 16));
  sub.add_option("--seed", o->seed, "random seed")->capture_default_str();
  sub.add_option("--threads", o->threads, "threads (0: one per core)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  sub.add_option("--degree", o->degree, "degree of the camera polynomial")
      ->capture_default_str()
      ->check(CLI::Range(1, 13));
  sub.add_option("--fit", o->fit,
                 "refit the camera over the whole sensor x aperture (x wavelength) to the exact inverse: minimax | lsq")
      ->check(CLI::IsMember({"minimax", "lsq"}));
  sub.add_option("--front", o->front,
                 "the camera polynomial's ray: vertex | surface (at the first surface, for a fisheye) | auto "
                 "(polyc camera --front)")
      ->capture_default_str()
      ->check(CLI::IsMember({"vertex", "surface", "auto"}));
  sub.add_option("--domain", o->domain, "the camera polynomial's domain: frame | circle | auto (polyc camera --domain)")
      ->capture_default_str()
      ->check(CLI::IsMember({"frame", "circle", "auto"}));
  sub.add_flag("--reference", o->reference,
               "trace every sample with the exact inverse (Newton on the exact tracer) instead of the polynomial");
  sub.add_option("--light", o->light,
                 "the light's spectrum, white-balanced (blackbody:K, table:NM=W,..., lines:NM=W,..., mono:NM); the "
                 "camera takes the wavelength as an input over its band")
      ->capture_default_str();
  sub.add_option("--zoom", o->zoom, "zoom position: its name or 0-based index (default: the first)");
  sub.add_option(
         "--focus-shift", o->focus_shift_mm,
         "move the sensor this many mm along the axis (> 0: away from the lens, i.e. focus nearer); after --focus")
      ->capture_default_str();
  sub.add_option(
      "--stop-scale", o->stop_scale,
      "close the aperture to this fraction of the stop radius, in (0, 1] (the camera is built for the open stop)");
  sub.add_option("--f-number", o->f_number,
                 "stop down to this f-number (>= the lens's own; paraxial, object at infinity)");
  sub.add_option("--blades", o->blades, "iris blades: 0 round, >= 3 a regular polygon (default: the lens file's)")
      ->check(CLI::Range(0, 64));
  sub.add_option("--blade-rotation", o->blade_rotation_deg,
                 "rotation of the iris polygon's first vertex from +x, degrees")
      ->capture_default_str();
  sub.add_option("--compare", o->compare,
                 "print the relative L1 difference of this render to a reference EXR, summed over --bin pixel bins");
  sub.add_option("--bin", o->bin, "bin size in pixels for --compare")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  sub.footer("The scene plane is perpendicular to the axis (unless --tilt) at --distance in front of the first vertex; "
             "a picture keeps its aspect, targets take the frame's. Every pixel estimates the sensor irradiance "
             "(camera weight x scene radiance) over the stop, normalized so that a white scene reads 1 at the frame "
             "centre at full aperture: vignetting, distortion, lateral colour and defocus are the lens's. "
             "docs/camera.md, 'Images through a lens'.");
  return [o]() -> int {
    auto file = cli::load_lens_file(o->lens, o->format, nullptr, o->load);
    if (!file) return cli::kError;
    LensSystem& lens = file->lens;
    const auto usage = [](const std::string& what) {
      std::cerr << "polyc image: error: " << what << "\n";
      return cli::kUsage;
    };
    // Options that need the lens or each other.
    camera::CameraOptions co;
    co.degree = o->degree;
    co.focus_mm = o->focus_shift_mm;
    co.front = camera::parse_front(o->front);
    co.domain = camera::parse_domain(o->domain);
    double distance = 0, scene_width = 0;
    flare::Spectrum light;
    try {
      co.zoom = o->zoom.empty() ? 0 : driver::zoom_position(lens, o->zoom);
      distance = cli::parse_length_mm(o->distance, "--distance");
      if (!o->scene_width.empty()) scene_width = cli::parse_length_mm(o->scene_width, "--scene-width");
      if (!o->sensor.empty()) std::tie(lens.sensor.width, lens.sensor.height) = parse_sensor(o->sensor);
    } catch (const std::invalid_argument& e) {
      return usage(e.what());
    }
    try {
      light = flare::Spectrum::parse(o->light);
    } catch (const std::invalid_argument& e) {
      return usage("--light: " + std::string(e.what()));
    }
    if (!std::isfinite(o->focus_shift_mm) || !std::isfinite(o->exposure_ev) || !std::isfinite(o->blade_rotation_deg))
      return usage("--focus-shift, --exposure and --blade-rotation take finite numbers");
    if (o->stop_scale != 0 && o->f_number != 0) return usage("give --stop-scale or --f-number, not both");
    double stop_scale = 1.0;
    if (o->stop_scale != 0) {
      if (!(o->stop_scale > 0 && o->stop_scale <= 1))
        return usage("--stop-scale " + fmt("%g", o->stop_scale) +
                     ": the aperture points u, v must stay on the stop disk u^2 + v^2 <= 1 the camera is built "
                     "for; give a value in (0, 1]");
      stop_scale = o->stop_scale;
    }
    const frontend::ParaxialData paraxial = frontend::paraxial_data(lens, co.zoom);
    if (o->f_number != 0) {
      if (!(paraxial.f_number > 0) || !std::isfinite(paraxial.f_number))
        return usage("--f-number: the lens has no paraxial f-number (afocal, or no stop); use --stop-scale");
      if (!(o->f_number >= paraxial.f_number * (1 - 1e-9)))
        return usage("--f-number " + fmt("%g", o->f_number) + ": the lens opens only to f/" +
                     fmt("%.3g", paraxial.f_number) + "; give a larger f-number (or --stop-scale <= 1)");
      stop_scale = std::min(1.0, paraxial.f_number / o->f_number);
    }
    // The light: its band is the camera's wavelength input.
    if (light.is_lines()) {
      double lo = light.points().front().first, hi = lo;
      for (const auto& [nm, w] : light.points()) lo = std::min(lo, nm), hi = std::max(hi, nm);
      if (hi > lo) co.lambda_min_nm = lo, co.lambda_max_nm = hi;
      co.lambda_nm = 0.5 * (lo + hi);
    } else {
      co.lambda_min_nm = std::max(light.min_nm(), flare::kVisibleMinNm);
      co.lambda_max_nm = std::min(light.max_nm(), flare::kVisibleMaxNm);
      co.lambda_nm = 0.5 * (co.lambda_min_nm + co.lambda_max_nm);
    }
    std::optional<flare::SpectralWeights> weights;
    try {
      weights.emplace(light, 1.0);
    } catch (const std::invalid_argument& e) {
      return usage("--light: " + std::string(e.what()));
    }
    // The film: square pixels over the sensor's width; the camera is built for that sensor.
    lens_image::RenderOptions ro;
    ro.film.width = o->width;
    ro.film.sensor_width_mm = lens.sensor.width;
    ro.film.height = o->height > 0
                         ? o->height
                         : std::max(1,
                                    static_cast<int>(std::lround(o->width * lens.sensor.height / lens.sensor.width)));
    if (o->crop.empty()) {
      lens.sensor.height = ro.film.sensor_height_mm();
    } else {
      double cx = 0, cy = 0, cw = 0;
      char c1 = 0, c2 = 0, extra = 0;
      std::istringstream in(o->crop);
      if (!(in >> cx >> c1 >> cy >> c2 >> cw) || c1 != ',' || c2 != ',' || (in >> extra) || !(cw > 0) ||
          !std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(cw))
        return usage("--crop '" + o->crop + "': expected X,Y,WIDTH in mm with WIDTH > 0, e.g. 15,9,3");
      ro.film.sensor_width_mm = cw;
      const double ch = ro.film.sensor_height_mm();
      if (std::abs(cx) + cw / 2 > lens.sensor.width / 2 + 1e-9 || std::abs(cy) + ch / 2 > lens.sensor.height / 2 + 1e-9)
        return usage("--crop '" + o->crop + "': the window " + fmt("%g", cw) + " x " + fmt("%g", ch) +
                     " mm leaves the sensor " + fmt("%g", lens.sensor.width) + " x " + fmt("%g", lens.sensor.height) +
                     " mm the camera is built for");
      ro.centre_x_mm = cx, ro.centre_y_mm = cy;
    }
    ro.samples_per_pixel = o->samples;
    ro.seed = o->seed;
    ro.threads = o->threads;
    const Surface* stop = lens.stop_index >= 0 ? &lens.surfaces[lens.stop_index] : nullptr;
    const int blades = o->blades >= 0 ? o->blades : (stop ? stop->iris.blades : 0);
    if (blades == 1 || blades == 2) return usage("--blades: 0 (round) or at least 3");
    const double rotation = o->blades >= 0 || !stop ? o->blade_rotation_deg : stop->iris.rotation_deg;
    ro.aperture = flare::Iris(stop_scale, blades, rotation);

    // The scene.
    std::optional<lens_image::SceneContent> content;
    try {
      if (lens_image::Target::is_target(o->scene)) content.emplace(lens_image::Target::parse(o->scene));
      else content.emplace(lens_image::Picture::read(o->scene), lens_image::RgbUpsampling(light));
    } catch (const lens_image::PictureError& e) {
      std::cerr << e.what() << "\n";
      return cli::kError;
    } catch (const std::invalid_argument& e) {
      return usage("--scene: " + std::string(e.what()));
    }

    try {
      const auto t0 = std::chrono::steady_clock::now();
      camera::CameraPolynomial cam = camera::build_camera(lens, co);
      if (!o->fit.empty()) {
        camera::CameraFitOptions fo;
        fo.norm = o->fit == "lsq" ? fit::Norm::LeastSquares : fit::Norm::Minimax;
        const camera::CameraFitReport report = camera::fit_camera(cam, fo);
        std::cerr << "camera: " << o->fit << " fit of degree " << co.degree << " on " << report.training
                  << " exact samples\n";
      }
      std::optional<camera::JitCamera> jit;
      if (!o->reference) jit.emplace(cam, codegen::Precision::f32);
      const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

      lens_image::PlaneGeometry plane;
      plane.distance_mm = distance;
      plane.tilt_deg = o->tilt_deg;
      bool exact_field = false;
      const double frame_width = frame_width_at(cam, lens, co.zoom, distance, &exact_field);
      plane.width_mm = scene_width > 0 ? scene_width : frame_width;
      const double aspect = content->aspect().value_or(double(ro.film.height) / ro.film.width);
      plane.height_mm = plane.width_mm * aspect;
      try {
        lens_image::check_plane(plane, lens, co.zoom);
      } catch (const std::invalid_argument& e) {
        return usage(e.what());
      }
      const lens_image::Scene scene{plane, *content};

      const lens_image::Exposure exposure = lens_image::exposure_for(cam, *weights, co.lambda_nm);
      lens_image::RenderStats stats;
      const flare::Image image = lens_image::render(cam, jit ? &*jit : nullptr, scene, *weights, exposure, ro, &stats);

      const int n = lens_image::strata_side(o->samples);
      std::cerr << "image: " << lens.name << (lens.zoom_count() > 1 ? " at zoom " + std::to_string(co.zoom) : "")
                << ", f/" << fmt("%.3g", paraxial.f_number / stop_scale)
                << (blades >= 3 ? ", " + std::to_string(blades) + " blades" : std::string()) << "; scene "
                << content->describe() << " " << fmt("%.5g", plane.width_mm) << " x " << fmt("%.5g", plane.height_mm)
                << " mm at " << frontend::format_distance(distance)
                << (o->tilt_deg != 0 ? ", tilted " + fmt("%g", o->tilt_deg) + " deg" : std::string()) << "\n";
      std::cerr << "image: the frame sees " << fmt("%.5g", frame_width) << " mm across at that distance ("
                << (exact_field ? "exact chief ray at the sensor's edge"
                                : "paraxial: the edge's chief ray does not pass")
                << ")\n";
      std::cerr << "image: "
                << (o->reference ? "exact inverse"
                                 : "camera polynomial of degree " + std::to_string(co.degree) +
                                       (o->fit.empty() ? " (Taylor)" : " (" + o->fit + ")"))
                << ", " << ro.film.width << "x" << ro.film.height << " px, " << n * n << " samples/px; " << stats.traced
                << " rays, " << fmt("%.1f", 100.0 * stats.passed / std::max<std::size_t>(1, stats.traced))
                << " % pass, " << fmt("%.1f", 100.0 * stats.on_scene / std::max<std::size_t>(1, stats.traced))
                << " % reach the scene; build " << fmt("%.2f", build_s) << " s, render " << fmt("%.2f", stats.seconds)
                << " s (" << fmt("%.3g", stats.traced / std::max(stats.seconds, 1e-9)) << " rays/s)\n";

      std::map<std::string, std::string> meta = {{"lens", lens.name},
                                                 {"scene", content->describe()},
                                                 {"distance_mm", fmt("%.9g", distance)},
                                                 {"scene_width_mm", fmt("%.9g", plane.width_mm)},
                                                 {"tilt_deg", fmt("%.9g", o->tilt_deg)},
                                                 {"camera", o->reference
                                                                ? "exact inverse"
                                                                : "polynomial degree " + std::to_string(co.degree) +
                                                                      " " + (o->fit.empty() ? "taylor" : o->fit)},
                                                 {"samples_per_pixel", std::to_string(n * n)},
                                                 {"seed", std::to_string(o->seed)},
                                                 {"light", light.describe()},
                                                 {"f_number", fmt("%.6g", paraxial.f_number / stop_scale)},
                                                 {"axial_irradiance_sr", fmt("%.9g", exposure.axial_irradiance)}};
      flare::write_exr(o->output, image, meta);
      if (!o->no_png) {
        flare::ToneMap tone;
        tone.automatic = o->auto_exposure;
        tone.exposure_ev = o->exposure_ev;
        flare::write_png_preview(o->png.empty() ? png_path_for(o->output) : o->png, image, tone);
      }
      if (!o->compare.empty()) {
        const flare::Image reference = flare::read_exr(o->compare);
        std::cout << "relative L1 in " << o->bin << "x" << o->bin << " bins against " << o->compare << ": "
                  << fmt("%.5f", lens_image::binned_relative_l1(image, reference, o->bin)) << "\n";
      }
    } catch (const std::invalid_argument& e) {
      std::cerr << o->lens << ": error: " << e.what() << "\n";
      return cli::kError;
    } catch (const std::exception& e) {
      std::cerr << "polyc image: error: " << e.what() << "\n";
      return cli::kError;
    }
    return cli::kOk;
  };
});

} // namespace
