// `polyc eval LENS --degree N --rays IN.csv`: the same table as `polyc trace`, computed with the
// degree-N Taylor expansion of the image path (over x, y, dx, dy at the input plane, and λ when
// the table has a lambda_nm column) instead of the exact tracer.
#include "commands.h"
#include "opencl_eval.h"
#include "path_rays.h"
#include "ray_command.h"

#include "compiler/optics/expansion.h"
#include "compiler/optics/trace.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace {
using namespace polyc;

// The expansion space: centred on the axis; inputs normalized by the first surface's
// semi-aperture and a 0.25 direction range so that coefficients stay O(1). The wavelength is the
// --lambda constant, or, when the table has a lambda_nm column, a variable over the table's range
// (a constant when every row has the same one).
optics::ExpansionSpace space_for(const LensSystem& lens, const cli::RayCommandOptions& o, int degree,
                                 const optics::RayTable& table) {
  optics::ExpansionSpace space;
  space.degree = degree;
  double r = lens.surfaces.empty() ? 0.0 : lens.surfaces.front().semi_aperture;
  if (!(r > 0)) r = 10.0;
  space.scale = {r, r, 0.25, 0.25};
  space.lambda_nm = o.lambda_nm;
  if (table.has_lambda && !table.rows.empty()) {
    double lo = table.rows.front().lambda_nm, hi = lo;
    for (const auto& row : table.rows) {
      lo = std::min(lo, row.lambda_nm);
      hi = std::max(hi, row.lambda_nm);
    }
    space.lambda_nm = 0.5 * (lo + hi);
    if (hi > lo) space.lambda_scale = 0.5 * (hi - lo);
  }
  return space;
}

POLYC_COMMAND("eval", "Evaluate the degree-N polynomial of a lens (image path) on a CSV ray table", [](CLI::App& sub) {
  auto o = std::make_shared<cli::RayCommandOptions>();
  auto degree = std::make_shared<int>(3);
  cli::add_ray_command_options(sub, *o, true);
  sub.add_option("--degree,-d", *degree, "truncation degree 0..15")->capture_default_str()->check(CLI::Range(0, 15));
  auto path_name = std::make_shared<std::string>();
  sub.add_option("--path", *path_name,
                 "follow one light path: image | ghost:I,J (surfaces 1..N as in the lens file, the stop included); "
                 "adds the columns T (transmittance polynomial) and stopK_x, stopK_y (each stop pass)");
  auto device = std::make_shared<std::string>("cpu");
  sub.add_option("--device", *device,
                 "where the polynomial runs: cpu | opencl | opencl:SPEC (an OpenCL device by index P:D or a "
                 "name fragment, e.g. opencl:pocl; double precision where the device has it)")
      ->capture_default_str();
  sub.footer("Columns as for `polyc trace`. The polynomial knows no surface apertures: status is ok, bad-input "
             "(dx^2+dy^2 >= 1, nan components), or vignetted:K when the ray's expansion at the stop (surface K) "
             "lies outside the stop radius.");
  return [o, degree, path_name, device]() -> int {
    const auto choice = cli::parse_device(*device);
    if (!choice) {
      std::cerr << "polyc eval: error: unknown device '" << *device << "' (cpu, opencl, opencl:SPEC)\n";
      return cli::kUsage;
    }
    int status = cli::kOk;
    const auto input = cli::load_ray_input(*o, "eval", status);
    if (!input) return status;
    const LensSystem& lens = input->file.lens;
    const int zoom = input->zoom;
    const optics::RayTable& table = input->table;
    if (!path_name->empty()) { // the paths stage: any path, with T and the stop passes
      const paths::LightPath selected =
          cli::selected_path(lens, *o, zoom, paths::parse_path_selector(*path_name, lens));
      cli::OutputStream out(o->output);
      return cli::eval_path_rows(lens, selected, *o, zoom, *degree, table, out.get(),
                                 choice->opencl ? &choice->spec : nullptr);
    }
    const paths::LightPath path = cli::image_path_for(lens, *o, zoom);
    const optics::ExpansionSpace space = space_for(lens, *o, *degree, table);
    optics::PathExpansion expansion;
    try {
      expansion = optics::expand_path(path.path, space);
    } catch (const std::exception& e) {
      std::cerr << "polyc eval: error: " << e.what() << "\n";
      return cli::kError;
    }
    const auto inputs = space.inputs();
    std::vector<std::vector<double>> device_values; // --device opencl: every row on the device first
    if (choice->opencl) {
      try {
        device_values = cli::eval_expansion_on_opencl(expansion, inputs, table, choice->spec);
      } catch (const std::exception& e) {
        std::cerr << "polyc eval: error: " << e.what() << "\n";
        return cli::kError;
      }
    }
    cli::OutputStream out(o->output);
    optics::RayCsvWriter writer(out.get());
    std::vector<double> u(inputs.size());
    std::size_t row_index = 0;
    for (const optics::RayRow& row : table.rows) {
      const std::size_t r = row_index++;
      auto value = [&](std::size_t k, const poly::Tps& series) {
        return device_values.empty() ? series.evaluate(u.data()) : device_values[k][r];
      };
      if (!optics::valid_direction(row.ray)) {
        const double nan = std::nan("");
        writer.write({nan, nan, nan, nan, +1}, "bad-input");
        continue;
      }
      const double physical[] = {row.ray.x, row.ray.y, row.ray.dx, row.ray.dy, row.lambda_nm}; // inputs() order
      for (std::size_t v = 0; v < inputs.size(); ++v) u[v] = (physical[v] - inputs[v].offset) / inputs[v].scale;
      optics::Ray<double> ray{value(0, expansion.ray[0]), value(1, expansion.ray[1]),
                              value(2, expansion.ray[2]), value(3, expansion.ray[3]), expansion.direction};
      optics::TraceStatus status;
      for (std::size_t i = 0; i < expansion.records.size(); ++i) {
        const optics::RecordedSeries& rec = expansion.records[i];
        const optics::Event* e = nullptr;
        for (const optics::Event& ev : path.path.events)
          if (ev.kind == optics::EventKind::Record && ev.label == rec.label) e = &ev;
        if (!e || !(e->semi_aperture > 0)) continue;
        const double sx = value(4 + 2 * i, rec.ray[0]), sy = value(5 + 2 * i, rec.ray[1]);
        if (sx * sx + sy * sy > e->semi_aperture * e->semi_aperture) {
          status = {optics::RayStatus::Vignetted, rec.surface, -1};
          break;
        }
      }
      writer.write(ray, optics::to_string(status));
    }
    return cli::kOk;
  };
});

} // namespace
