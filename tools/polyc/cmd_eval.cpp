// `polyc eval LENS --degree N --rays IN.csv`: the same table as `polyc trace`, computed with the
// degree-N Taylor expansion of a light path (the image path, or --path) over x, y, dx, dy at the
// input plane, and λ when the table's rows carry different wavelengths, instead of the exact tracer.
#include "commands.h"
#include "opencl_eval.h"
#include "path_rays.h"
#include "ray_command.h"
#include "scene_options.h"

#include "compiler/optics/expansion.h"

#include <iostream>

namespace {
using namespace polyc;

POLYC_COMMAND("eval", "Evaluate the degree-N polynomial of a lens (image path) on a CSV ray table", [](CLI::App& sub) {
  auto o = std::make_shared<cli::RayCommandOptions>();
  auto degree = std::make_shared<int>(3);
  auto hook = std::make_shared<cli::StageHookOptions>();
  cli::add_ray_command_options(sub, *o, true);
  cli::add_stage_hook_options(sub, *hook, false);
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
  return [o, degree, path_name, device, hook]() -> int {
    const auto choice = cli::parse_device(*device);
    if (!choice) {
      std::cerr << "polyc eval: error: unknown device '" << *device << "' (cpu, opencl, opencl:SPEC)\n";
      return cli::kUsage;
    }
    driver::Instrumentation instrumentation = hook->instrumentation();
    int status = cli::kOk;
    const auto input = cli::load_ray_input(*o, "eval", status, &instrumentation);
    if (!input) return status;
    driver::Compilation c;
    try {
      c = driver::compile(input->file, cli::ray_pipeline(*o, *input, *path_name, *degree, true), &instrumentation);
    } catch (const optics::ExpansionError& e) {
      std::cerr << "polyc eval: error: " << e.what() << "\n";
      return cli::kError;
    }
    if (hook->time_passes) std::cerr << instrumentation.format_times();
    cli::OutputStream out(o->output);
    return cli::eval_path_rows(c, input->table, !path_name->empty(), out.get(),
                               choice->opencl ? &choice->spec : nullptr);
  };
});

} // namespace
