// The OpenCL part of `polyc eval --device opencl[:SPEC]`: one polynomial system evaluated on an
// OpenCL device (SPEC as runtime/opencl/device.h: an index "0:1" or a name fragment "pocl"),
// in double precision where the device has it. Header-only: cmd_eval.cpp is the only user.
#pragma once
#include "compiler/codegen/opencl/opencl.h"
#include "compiler/optics/ray_csv.h"
#include "compiler/poly/print.h"
#include "runtime/opencl/executor.h"

#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace polyc::cli {

// "cpu" → nullopt-free {false}; "opencl" / "opencl:SPEC" → {true, SPEC}; nullopt otherwise.
struct DeviceChoice {
  bool opencl = false;
  std::string spec;
};
inline std::optional<DeviceChoice> parse_device(const std::string& text) {
  if (text == "cpu") return DeviceChoice{};
  if (text == "opencl") return DeviceChoice{true, ""};
  if (text.rfind("opencl:", 0) == 0) return DeviceChoice{true, text.substr(7)};
  return std::nullopt;
}

// values[o][r] of every output of `system` at the physical inputs inputs[v][r]. Throws
// (runtime::opencl::OpenCLError, codegen::CodegenError) with a message for the user.
inline std::vector<std::vector<double>> eval_on_opencl(const poly::PolySystem& system,
                                                       const std::vector<std::vector<double>>& inputs,
                                                       const std::string& spec, bool verbose) {
  runtime::opencl::ExecutorOptions eo;
  eo.device = spec;
  eo.warm_up = false;
  runtime::opencl::Executor executor(eo);
  const auto& device = executor.device();
  codegen::opencl::DeviceOptions options;
  options.format = runtime::opencl::preferred_format(device);
  options.precision = device.fp64 ? codegen::Precision::f64 : codegen::Precision::f32;
  options.module_name = "eval";
  const std::vector<poly::PolySystem> systems{system};
  auto program = executor.build(codegen::opencl::compile_device_code(systems, options));
  if (verbose)
    std::cerr << "polyc eval: " << runtime::opencl::format_name(options.format) << " on " << device.label()
              << (device.fp64 ? ", double" : ", float") << "\n";
  const std::size_t n = inputs.empty() ? 0 : inputs[0].size();
  std::vector<std::vector<double>> out(system.outputs.size(), std::vector<double>(n));
  if (device.fp64) {
    std::vector<const void*> in;
    for (const auto& v : inputs) in.push_back(v.data());
    std::vector<void*> o;
    for (auto& v : out) o.push_back(v.data());
    program->eval(0, in.data(), o.data(), n);
    return out;
  }
  std::vector<std::vector<float>> in_f, out_f(out.size(), std::vector<float>(n));
  for (const auto& v : inputs) in_f.emplace_back(v.begin(), v.end());
  std::vector<const void*> in;
  for (const auto& v : in_f) in.push_back(v.data());
  std::vector<void*> o;
  for (auto& v : out_f) o.push_back(v.data());
  program->eval(0, in.data(), o.data(), n);
  for (std::size_t k = 0; k < out.size(); ++k) out[k].assign(out_f[k].begin(), out_f[k].end());
  return out;
}

// The table's rays as structure-of-arrays physical inputs: x, y, dx, dy, and the wavelength at
// `lambda_input` (< 0: none); `inputs` in all.
inline std::vector<std::vector<double>> table_inputs(const optics::RayTable& table, std::size_t inputs,
                                                     int lambda_input) {
  std::vector<std::vector<double>> soa(inputs, std::vector<double>(table.rows.size(), 0.0));
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const optics::RayRow& row = table.rows[r];
    const double ray[] = {row.ray.x, row.ray.y, row.ray.dx, row.ray.dy};
    for (std::size_t v = 0; v < std::min<std::size_t>(4, inputs); ++v) soa[v][r] = ray[v];
    if (lambda_input >= 0 && static_cast<std::size_t>(lambda_input) < inputs) soa[lambda_input][r] = row.lambda_nm;
  }
  return soa;
}

} // namespace polyc::cli
