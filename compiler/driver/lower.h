// The back-end stages of the pipeline: the code generator's plan, the LLVM IR and the assembly
// of the systems a command compiles, printed for --print-after, and the code generator's stage
// times recorded with the front end's for --time-passes.
#pragma once

#include "compiler/codegen/codegen.h"
#include "compiler/driver/driver.h"

#include <span>

namespace polyc::driver {

// Prints the back-end dumps the instrumentation wants (plan, llvm, asm) for `systems` compiled
// with `options`. The dumps are made by the same code generator as the module itself.
void print_back_end(std::span<const poly::PolySystem> systems, const codegen::Options& options,
                    Instrumentation& instrumentation);

// Adds the code generator's times (plan, IR build, optimization, machine code, link) as stages.
void record_back_end(const codegen::CompileReport& report, Instrumentation& instrumentation);

} // namespace polyc::driver
