// `polyc light-trace LENS --points IN.csv --distance D -o OUT.csv`: light tracing (paper Fig. 11,
// "connecting to the entrance pupil"): for a point of the scene plane D mm in front of the first
// vertex and a point on the aperture stop, the ray the light leaves the point along, the sensor
// point it lands on and its weight. The light polynomial (compiler/camera/light_trace.h) by
// default, `--exact` the Newton solve on the exact tracer.
#include "commands.h"
#include "lens_input.h"

#include "compiler/camera/light_trace.h"
#include "compiler/camera/sample_csv.h"
#include "compiler/optics/ray_csv.h"

#include <fstream>
#include <iostream>
#include <memory>

namespace {
using namespace polyc;

struct LightCommandOptions {
  std::string lens, format, points, output = "-", zoom;
  int degree = 7;
  double distance_mm = 0.0, field_mm = 0.0, lambda_nm = 587.56, focus_shift_mm = 0.0;
  bool exact = false;
  cli::LoadFlags load;
};

POLYC_COMMAND("light-trace",
              "Light tracing: scene point and aperture point to the sensor point, with the ray and its weight",
              [](CLI::App& sub) {
  auto o = std::make_shared<LightCommandOptions>();
  sub.add_option("lens", o->lens, "lens file: .lens, .fx, .dat, .zmx")->required();
  sub.add_option("--format", o->format, "input format when the extension does not tell")
      ->check(CLI::IsMember({"lens", "fx", "dat", "zmx"}));
  sub.add_option("--points", o->points,
                 "input CSV with a header: x_object,y_object,u,v[,lambda_nm] (mm on the scene plane; u, v "
                 "the stop point over the stop radius, u^2+v^2 <= 1; '-': standard input)")
      ->required();
  sub.add_option("--distance", o->distance_mm,
                 "the scene plane's distance in front of the first vertex, mm (polyc trace --input-plane)")
      ->required()
      ->check(CLI::PositiveNumber);
  sub.add_option("-o,--output", o->output,
                 "output CSV: x,y,dx,dy (the ray at the scene point), x_sensor,y_sensor,weight,status")
      ->capture_default_str();
  sub.add_option("--degree", o->degree, "degree of the light polynomial")
      ->capture_default_str()
      ->check(CLI::Range(1, 13));
  sub.add_option("--field", o->field_mm,
                 "half size of the scene field the polynomial is normalized to, mm (default: what the sensor's "
                 "half diagonal sees)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--lambda", o->lambda_nm, "wavelength in nm (a lambda_nm column overrides it)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cli::add_load_options(sub, o->load);
  sub.add_option("--zoom", o->zoom, "zoom position: its name or 0-based index (default: the first)");
  sub.add_option("--focus-shift", o->focus_shift_mm,
                 "move the sensor this many mm along the axis from the lens's sensor plane (> 0: away from the lens)")
      ->capture_default_str();
  sub.add_flag("--exact", o->exact,
               "solve each sample exactly (safeguarded Newton on the exact tracer, to 1e-10 mm at the stop, "
               "started from the polynomial)");
  sub.footer("Output: x,y,dx,dy is the ray leaving the scene point into the lens, so polyc trace --input-plane D "
             "of it lands on (x_sensor, y_sensor) through the stop at (u, v) x r. weight: the flux the sample "
             "carries per unit radiant intensity of the point when (u, v) is uniform on the disk (sr; its mean "
             "is the solid angle of the pupil times T); 0 unless ok. Status as polyc camera's. docs/camera.md.");
  return [o]() -> int {
    const auto file = cli::load_lens_file(o->lens, o->format, nullptr, o->load);
    if (!file) return cli::kError;
    camera::SampleTable table;
    try {
      table = camera::read_sample_csv_file(o->points, {"x_object", "y_object"});
    } catch (const camera::SampleCsvError& e) {
      std::cerr << e.what() << "\n";
      return cli::kError;
    }
    camera::LightTraceOptions lo;
    lo.degree = o->degree;
    lo.lambda_nm = o->lambda_nm;
    lo.object_distance_mm = o->distance_mm;
    lo.field_half_mm = o->field_mm;
    lo.focus_mm = o->focus_shift_mm;
    try {
      lo.zoom = o->zoom.empty() ? 0 : driver::zoom_position(file->lens, o->zoom);
    } catch (const std::invalid_argument& e) {
      std::cerr << "polyc light-trace: error: " << e.what() << "\n";
      return cli::kUsage;
    }
    if (table.has_lambda && !table.rows.empty()) {
      double lo_nm = table.rows.front().lambda_nm, hi_nm = lo_nm;
      for (const auto& r : table.rows) lo_nm = std::min(lo_nm, r.lambda_nm), hi_nm = std::max(hi_nm, r.lambda_nm);
      if (hi_nm > lo_nm) lo.lambda_min_nm = lo_nm, lo.lambda_max_nm = hi_nm;
      else lo.lambda_nm = lo_nm;
    }
    std::vector<camera::LightSample> samples;
    for (const auto& r : table.rows)
      samples.push_back({r.x_sensor, r.y_sensor, r.u, r.v, table.has_lambda ? r.lambda_nm : lo.lambda_nm});
    std::vector<camera::LightRay> rays(samples.size());
    try {
      const camera::LightTracePolynomial lt = camera::build_light_trace(file->lens, lo);
      if (o->exact) camera::evaluate_light_exact(lt, samples, rays);
      else camera::evaluate_light_polynomial(lt, samples, rays);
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
    optics::RayCsvWriter writer(out, {"x_sensor", "y_sensor", POLYC_OUTPUT_WEIGHT});
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const camera::LightRay& r = rays[i];
      const bool ok = r.status == camera::CameraStatus::Ok || r.status == camera::CameraStatus::Vignetted;
      optics::Ray<double> ray = r.incoming(samples[i]);
      if (!ok) ray.dx = ray.dy = NAN;
      writer.write(ray, camera::to_string(r), {r.x_sensor, r.y_sensor, r.weight});
    }
    return cli::kOk;
  };
});

} // namespace
