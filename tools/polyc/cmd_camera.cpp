// `polyc camera LENS --rays IN.csv -o OUT.csv`: for each (sensor point, aperture point) the ray
// that leaves the lens towards the scene, written as the light travels into the lens (so that
// `polyc trace` of it lands on the sensor point through the stop point), with its weight. The
// camera polynomial (compiler/camera) by default, `--exact` the Newton solve on the exact tracer.
#include "commands.h"
#include "lens_input.h"

#include "compiler/camera/camera.h"
#include "compiler/camera/camera_fit.h"
#include "compiler/camera/exact_inverse.h"
#include "compiler/camera/sample_csv.h"
#include "compiler/optics/ray_csv.h"

#include <fstream>
#include <iostream>
#include <memory>

namespace {
using namespace polyc;

struct CameraCommandOptions {
  std::string lens, format, rays, output = "-", zoom, fit, front = "auto", domain = "auto";
  int degree = 7, aperture_degree = 0, fit_degree = 11, fit_samples = 0;
  std::size_t fit_flops = 0;
  double lambda_nm = 587.56, focus_shift_mm = 0.0;
  bool exact = false, fit_apertures = false;
  cli::LoadFlags load; // --repair, --focus (the object distance: the sensor placed for it)
};

POLYC_COMMAND("camera", "Camera rays: sensor point and aperture point to the ray into the lens, with its weight",
              [](CLI::App& sub) {
  auto o = std::make_shared<CameraCommandOptions>();
  sub.add_option("lens", o->lens, "lens file: .lens, .fx, .dat, .zmx")->required();
  sub.add_option("--format", o->format, "input format when the extension does not tell")
      ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  sub.add_option("--rays", o->rays,
                 "input CSV with a header: x_sensor,y_sensor,u,v[,lambda_nm] (mm on the sensor; u, v "
                 "the stop point over the stop radius, u^2+v^2 <= 1; '-': standard input)")
      ->required();
  sub.add_option("-o,--output", o->output, "output CSV: x,y,dx,dy,weight,status ('-': standard output)")
      ->capture_default_str();
  sub.add_option("--degree", o->degree, "degree of the camera polynomial")
      ->capture_default_str()
      ->check(CLI::Range(1, 13));
  sub.add_option("--lambda", o->lambda_nm, "wavelength in nm (a lambda_nm column overrides it)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cli::add_load_options(sub, o->load);
  sub.add_option("--zoom", o->zoom, "zoom position: its name or 0-based index (default: the first)");
  sub.add_option("--focus-shift", o->focus_shift_mm,
                 "move the sensor this many mm along the axis from the lens's sensor plane (> 0: away from the "
                 "lens), i.e. refocus nearer")
      ->capture_default_str();
  sub.add_option("--fit", o->fit,
                 "refit the polynomial over the whole sensor x aperture to the exact inverse: minimax (the "
                 "maximum error) | lsq (least squares); docs/camera.md")
      ->check(CLI::IsMember({"minimax", "lsq"}));
  sub.add_option("--front", o->front,
                 "where the polynomial gives the ray: vertex (the first vertex plane, unit direction) | surface "
                 "(its hit on the first surface, stereographic direction: finite for a fisheye) | auto (surface "
                 "when the image circle is smaller than the frame); the CSV is the vertex-plane ray either way")
      ->capture_default_str()
      ->check(CLI::IsMember({"vertex", "surface", "auto"}));
  sub.add_option("--domain", o->domain,
                 "the polynomial's domain: frame (the whole sensor) | circle (inside the lens's image circle; "
                 "outside, status outside-image-circle) | auto (circle when it is smaller than the frame)")
      ->capture_default_str()
      ->check(CLI::IsMember({"frame", "circle", "auto"}));
  sub.add_option("--aperture-degree", o->aperture_degree,
                 "degree of the aperture outputs (the vignetting test; 0: the camera's degree)")
      ->capture_default_str()
      ->check(CLI::Range(0, 13));
  sub.add_flag("--fit-apertures", o->fit_apertures,
               "with --fit: refit the aperture outputs too, over the solved samples that are ok or vignetted "
               "(a lower --aperture-degree needs it)");
  sub.add_option("--fit-flops", o->fit_flops,
                 "with --fit: a sparse fit, the terms of the ray, T and weight chosen from every mirror-symmetric "
                 "monomial to --fit-degree by orthogonal matching pursuit per FLOP, so that the whole camera "
                 "system costs at most this many FLOPs per ray (docs/camera.md)")
      ->check(CLI::Range(std::size_t(1), std::size_t(1000000)));
  sub.add_option("--fit-degree", o->fit_degree, "with --fit-flops: the candidates' total degree")
      ->capture_default_str()
      ->check(CLI::Range(1, 15));
  sub.add_option("--fit-samples", o->fit_samples,
                 "with --fit: exact training samples (0: 4 per coefficient + 200; with --fit-flops 8 per candidate "
                 "of the largest output + 200)")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000000));
  sub.add_flag("--exact", o->exact,
               "solve each sample exactly (safeguarded Newton on the exact tracer, to 1e-10 mm at the "
               "stop, started from the polynomial)");
  sub.footer(
      "Output: the ray at the first vertex plane travelling into the lens; weight: sensor "
      "irradiance per scene radiance contributed by the sample when sensor and aperture points "
      "are sampled uniformly (its mean over the aperture disk is E/L, sr; 0 unless ok). Status: "
      "ok | vignetted:K (a clear semi-aperture of surface K blocks it) | outside-aperture "
      "(u^2+v^2 > 1) | outside-image-circle (the polynomial's domain ends there) | no-solution[:REASON] (--exact: no ray from that sensor point reaches that "
      "stop point; REASON as polyc trace's status) | bad-input. docs/camera.md.");
  return [o]() -> int {
    const auto file = cli::load_lens_file(o->lens, o->format, nullptr, o->load);
    if (!file) return cli::kError;
    if (o->fit.empty() && (o->fit_flops > 0 || o->fit_apertures || o->fit_samples > 0)) {
      std::cerr << "polyc camera: error: "
                << (o->fit_flops > 0   ? "--fit-flops"
                    : o->fit_apertures ? "--fit-apertures"
                                       : "--fit-samples")
                << " refits the polynomial: give --fit minimax or --fit lsq too\n";
      return cli::kUsage;
    }
    camera::SampleTable table;
    try {
      table = camera::read_sample_csv_file(o->rays);
    } catch (const camera::SampleCsvError& e) {
      std::cerr << e.what() << "\n";
      return cli::kError;
    }
    camera::CameraOptions co;
    co.degree = o->degree;
    co.lambda_nm = o->lambda_nm;
    co.focus_mm = o->focus_shift_mm;
    co.front = camera::parse_front(o->front);
    co.aperture_degree = o->aperture_degree;
    co.domain = camera::parse_domain(o->domain);
    try {
      co.zoom = o->zoom.empty() ? 0 : driver::zoom_position(file->lens, o->zoom);
    } catch (const std::invalid_argument& e) {
      std::cerr << "polyc camera: error: " << e.what() << "\n";
      return cli::kUsage;
    }
    if (table.has_lambda && !table.rows.empty()) {
      double lo = table.rows.front().lambda_nm, hi = lo;
      for (const auto& r : table.rows) lo = std::min(lo, r.lambda_nm), hi = std::max(hi, r.lambda_nm);
      if (hi > lo) co.lambda_min_nm = lo, co.lambda_max_nm = hi;
      else co.lambda_nm = lo;
    }
    for (auto& r : table.rows)
      if (!table.has_lambda) r.lambda_nm = co.lambda_nm;
    for (auto& r : table.rows) r.focus_mm = co.focus_mm;
    std::vector<camera::CameraRay> rays(table.rows.size());
    try {
      camera::CameraPolynomial cam = camera::build_camera(file->lens, co);
      if (!o->fit.empty() && !o->exact) {
        camera::CameraFitOptions fo;
        fo.norm = o->fit == "lsq" ? fit::Norm::LeastSquares : fit::Norm::Minimax;
        fo.apertures = o->fit_apertures;
        fo.flop_budget = o->fit_flops;
        fo.sparse_degree = o->fit_degree;
        fo.samples = o->fit_samples;
        if (fo.flop_budget > 0) fo.progress = [](const std::string& line) { std::cerr << "polyc: " << line << "\n"; };
        const camera::CameraFitReport report = camera::fit_camera(cam, fo);
        if (fo.flop_budget > 0)
          std::cerr << "camera: sparse " << o->fit << " fit to degree " << fo.sparse_degree << ", "
                    << report.sparse.flops << " of " << fo.flop_budget << " FLOPs per ray, on " << report.training
                    << " exact samples\n";
        else
          std::cerr << "camera: " << o->fit << " fit of degree " << co.degree << " on " << report.training
                    << " exact samples\n";
      }
      if (o->exact) camera::evaluate_exact(cam, table.rows, rays);
      else camera::evaluate_polynomial(cam, table.rows, rays);
    } catch (const std::exception& e) {
      std::cerr << o->lens << ": error: " << e.what() << "\n";
      return cli::kError;
    }
    std::ofstream file_out;
    if (o->output != "-") {
      file_out.open(o->output);
      if (!file_out) {
        std::cerr << o->output << ": error: cannot write the output\n";
        return cli::kError;
      }
    }
    std::ostream& out = o->output == "-" ? std::cout : file_out;
    optics::RayCsvWriter writer(out, {POLYC_OUTPUT_WEIGHT});
    for (const camera::CameraRay& r : rays) writer.write(r.incoming(), camera::to_string(r), {r.weight});
    return cli::kOk;
  };
});

} // namespace
