// Back-end dumps and times through the code generator's public API.
#include "compiler/driver/lower.h"


namespace polyc::driver {

void print_back_end(std::span<const poly::PolySystem> systems, const codegen::Options& options, Instrumentation& in) {
  if (in.wants("plan")) {
    const std::string plan = codegen::describe_plan(systems, options);
    in.print("plan", [&] { return plan; });
  }
  if (in.wants("llvm")) {
    const std::string ir = codegen::emit(systems, options, codegen::EmitKind::llvm);
    in.print("llvm", [&] { return ir; });
  }
  if (in.wants("asm")) {
    const std::string text = codegen::emit(systems, options, codegen::EmitKind::assembly);
    in.print("asm", [&] { return text; });
  }
}

void record_back_end(const codegen::CompileReport& report, Instrumentation& in) {
  const codegen::StageTimes& t = report.times;
  in.record("plan", t.plan);
  in.record("IR build", t.ir_build);
  in.record("optimization", t.optimization);
  in.record("machine code", t.machine_code);
  if (t.link > 0) in.record("link", t.link);
}

} // namespace polyc::driver
