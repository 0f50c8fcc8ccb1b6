// compile_device_code: plan → SPIR module (validated) → bitcode or SPIR-V, or plan → OpenCL C;
// plus the host-side description of kernels and paths that goes with the code.
#include "compiler/codegen/cpu_kernel.h"
#include "compiler/codegen/opencl/opencl.h"
#include "compiler/codegen/opencl/opencl_c.h"
#include "compiler/codegen/opencl/spir_module.h"
#include "compiler/codegen/opencl/validate.h"
#include "compiler/codegen/pipeline.h"

#include <LLVMSPIRVLib/LLVMSPIRVLib.h>
#include <llvm/Bitcode/BitcodeWriter.h>
#include <llvm/Support/raw_ostream.h>

#include <sstream>

namespace polyc::codegen::opencl {

DeviceOptions DeviceOptions::from(const Options& cpu, CodeFormat format) {
  DeviceOptions d;
  d.format = format;
  d.precision = cpu.precision;
  d.shape = cpu.shape;
  d.accumulators = cpu.accumulators;
  d.union_slack = cpu.union_slack;
  d.module_name = cpu.module_name;
  return d;
}

namespace {

void describe(ProgramImage& image, std::span<const poly::PolySystem> systems, const ModulePlan& plan) {
  for (const KernelSpec& k : plan.kernels) {
    runtime::opencl::KernelImage ki;
    ki.name = kernel_symbol(k);
    ki.num_inputs = static_cast<std::uint32_t>(k.pattern.num_inputs);
    ki.num_outputs = static_cast<std::uint32_t>(k.pattern.outputs.size());
    ki.num_terms = static_cast<std::uint32_t>(k.pattern.num_terms());
    ki.table_length = k.folded ? 0 : 2 * ki.num_inputs + ki.num_terms;
    ki.flops_per_ray = flops_per_ray(k);
    image.kernels.push_back(std::move(ki));
  }
  image.paths.resize(systems.size());
  for (std::size_t ki = 0; ki < plan.kernels.size(); ++ki) {
    const KernelSpec& k = plan.kernels[ki];
    for (std::size_t slot = 0; slot < k.paths.size(); ++slot) {
      const int p = k.paths[slot];
      const poly::PolySystem& s = systems[p];
      runtime::opencl::PathImage& pi = image.paths[p];
      pi.name = s.name.empty() ? "path" + std::to_string(p) : s.name;
      pi.kernel = static_cast<std::uint32_t>(ki);
      pi.slot = static_cast<std::uint32_t>(slot);
      pi.degree = static_cast<std::uint32_t>(s.degree);
      pi.nonzero_terms = static_cast<std::uint32_t>(plan.paths[p].nonzero_terms);
      for (const poly::Variable& v : s.inputs) {
        pi.input_names.push_back(v.name);
        pi.input_offsets.push_back(v.offset);
        pi.input_scales.push_back(v.scale);
      }
      for (const poly::Output& o : s.outputs) pi.output_names.push_back(o.name);
      if (!k.folded) pi.table = plan.paths[p].table;
      pi.method = s.accuracy.method;
      if (s.accuracy.measured()) {
        pi.max_error = s.accuracy.max_error;
        pi.rms_error = s.accuracy.rms_error;
        pi.error_rays = s.accuracy.rays;
      }
    }
  }
}

std::size_t instruction_count(const llvm::Module& m) {
  std::size_t n = 0;
  for (const llvm::Function& f : m) n += f.getInstructionCount();
  return n;
}

void check(const llvm::Module& m, const char* stage) {
  std::string problems = validate_spir_module(m);
  if (!problems.empty())
    throw CodegenError(std::string("internal error: the SPIR module ") + stage +
                       " is not valid; it was not handed to any OpenCL runtime:\n" + problems.substr(0, 4000));
}

} // namespace

ProgramImage compile_device_code(std::span<const poly::PolySystem> systems, const DeviceOptions& options,
                                 DeviceReport* report) {
  DeviceReport local;
  DeviceReport& r = report ? *report : local;
  r = DeviceReport{};
  const std::uint64_t start = now_ns();
  if (options.vector_width == 0 || options.vector_width > 16 || (options.vector_width & (options.vector_width - 1)))
    throw CodegenError("OpenCL vector width " + std::to_string(options.vector_width) + " is not one of 1, 2, 4, 8, 16");
  ModulePlan plan = plan_device_code(systems, options);
  ProgramImage image;
  image.name = options.module_name;
  image.format = options.format;
  image.scalar = options.precision == Precision::f64 ? POLYC_FLOAT64 : POLYC_FLOAT32;
  image.vector_width = options.vector_width;
  describe(image, systems, plan);
  r.plan = seconds_since(start);
  r.kernels = plan.kernels.size();
  r.paths = systems.size();

  std::uint64_t t0 = now_ns();
  if (options.format == CodeFormat::opencl_c) {
    image.code = write_opencl_c(systems, plan, options);
    image.build_options = "-cl-std=CL1.2";
    r.ir_build = seconds_since(t0);
  } else {
    llvm::LLVMContext ctx;
    std::unique_ptr<llvm::Module> m = build_spir_module(ctx, plan, options);
    r.ir_build = seconds_since(t0);
    t0 = now_ns();
    check(*m, "as built");
    r.validation = seconds_since(t0);
    if (options.ir_opt_level > 0) {
      t0 = now_ns();
      optimize_spir_module(*m, options.ir_opt_level);
      r.optimization = seconds_since(t0);
      t0 = now_ns();
      check(*m, "after optimization");
      r.validation += seconds_since(t0);
    }
    r.ir_instructions = instruction_count(*m);
    t0 = now_ns();
    if (options.format == CodeFormat::spir) {
      llvm::raw_string_ostream os(image.code);
      llvm::WriteBitcodeToFile(*m, os);
      os.flush();
      image.build_options = "-x spir -spir-std=1.2";
    } else {
      std::ostringstream os;
      std::string error;
      SPIRV::TranslatorOpts opts(SPIRV::VersionNumber::SPIRV_1_0);
      if (!llvm::writeSpirv(m.get(), opts, os, error))
        throw CodegenError("internal error: LLVMSPIRVLib cannot translate the module: " + error);
      image.code = os.str();
    }
    r.serialization = seconds_since(t0);
  }
  r.code_bytes = image.code.size();
  r.total = seconds_since(start);
  return image;
}

std::string spir_module_text(std::span<const poly::PolySystem> systems, const DeviceOptions& options) {
  ModulePlan plan = plan_device_code(systems, options);
  llvm::LLVMContext ctx;
  std::unique_ptr<llvm::Module> m = build_spir_module(ctx, plan, options);
  check(*m, "as built");
  optimize_spir_module(*m, options.ir_opt_level);
  std::string text;
  llvm::raw_string_ostream os(text);
  m->print(os, nullptr);
  os.flush();
  return text;
}

} // namespace polyc::codegen::opencl
