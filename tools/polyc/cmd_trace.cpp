// `polyc trace LENS --rays IN.csv`: the exact sequential ray tracer along the image path (or
// --path), from the first vertex plane (or --input-plane D mm in front of it) to the sensor plane
// after the last thickness; one output row per input row with the ray's status. The path comes
// from the pipeline's paths stage; nothing is expanded.
#include "commands.h"
#include "path_rays.h"
#include "ray_command.h"
#include "scene_options.h"

#include "compiler/optics/trace.h"

#include <iostream>

namespace {
using namespace polyc;

POLYC_COMMAND("trace", "Trace rays exactly through a lens (image path) from a CSV table", [](CLI::App& sub) {
  auto o = std::make_shared<cli::RayCommandOptions>();
  auto hook = std::make_shared<cli::StageHookOptions>();
  cli::add_ray_command_options(sub, *o, true);
  cli::add_stage_hook_options(sub, *hook, false);
  auto path = std::make_shared<std::string>();
  sub.add_option("--path", *path,
                 "follow one light path: image | ghost:I,J (reflect at J, then at I < J; surfaces 1..N as in the "
                 "lens file, the stop included); adds the columns T (Fresnel transmittance) and stopK_x, stopK_y "
                 "(the ray at each pass of the stop)");
  sub.footer("Status column: ok | vignetted:K (outside the semi-aperture of surface K at the hit point, the stop "
             "included; still traced) | missed:K (no first forward intersection with surface K within its "
             "domain) | tir:K (total internal reflection) | backward:K (the direction after surface K runs "
             "against the one the path expects: a refraction turning back, a reflection not turning) | bad-input "
             "(dx^2+dy^2 >= 1); K counts surfaces 1..N as in the lens file, the stop included. Rays that cannot "
             "continue have nan components.");
  return [o, path, hook]() -> int {
    driver::Instrumentation instrumentation = hook->instrumentation();
    int status = cli::kOk;
    const auto input = cli::load_ray_input(*o, "trace", status, &instrumentation);
    if (!input) return status;
    const driver::Compilation c = driver::compile(input->file, cli::ray_pipeline(*o, *input, *path, 1, false),
                                                  &instrumentation);
    if (hook->time_passes) std::cerr << instrumentation.format_times();
    const paths::LightPath& selected = c.paths.front();
    cli::OutputStream out(o->output);
    if (!path->empty()) {
      cli::trace_path_rows(selected, input->table, o->lambda_nm, out.get());
      return cli::kOk;
    }
    optics::RayCsvWriter writer(out.get());
    for (const optics::RayRow& row : input->table.rows) {
      const double lambda = input->table.has_lambda ? row.lambda_nm : o->lambda_nm;
      const optics::TraceResult r = optics::trace(selected.path, row.ray, lambda);
      writer.write(r.ray, optics::to_string(r.status));
    }
    return cli::kOk;
  };
});

} // namespace
