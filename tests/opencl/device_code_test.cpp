// The device code itself, no OpenCL runtime needed: SPIR modules carry what a strict consumer
// requires (and the validator catches what is missing), SPIR-V passes spirv-val, OpenCL C reads.
#include "compiler/codegen/opencl/opencl.h"
#include "synthetic_systems.h"

#include <catch2/catch.hpp>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

using namespace polyc;
using namespace polyc::testing;
using codegen::opencl::CodeFormat;
using codegen::opencl::DeviceOptions;

namespace {

std::vector<poly::PolySystem> two_kernels() {
  SyntheticShape shape;
  std::vector<poly::PolySystem> systems;
  systems.push_back(optics_system(shape, 3, "image"));
  SyntheticShape small = shape;
  small.degree = 2;
  systems.push_back(optics_system(small, 4, "ghost_1_2"));
  return systems;
}

DeviceOptions options_for(CodeFormat f) {
  DeviceOptions o;
  o.format = f;
  return o;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

// Drops the first attachment `!name !N` from the module text. (No std::regex in these tests:
// GCC 12 reports false -Wmaybe-uninitialized inside <regex> under -fsanitize=address.)
std::string without(std::string text, const std::string& name) {
  const std::string key = " !" + name + " !";
  std::size_t at = text.find(key);
  if (at == std::string::npos) return text;
  std::size_t end = at + key.size();
  while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
  return text.erase(at, end - at);
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// Lines of `text`, leading spaces removed.
std::vector<std::string> trimmed_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);)
    lines.push_back(
        line.substr(line.find_first_not_of(' ') == std::string::npos ? line.size() : line.find_first_not_of(' ')));
  return lines;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

} // namespace

TEST_CASE("SPIR modules have the OpenCL kernel form and validate", "[opencl][spir]") {
  const auto systems = two_kernels();
  codegen::opencl::DeviceReport report;
  auto image = codegen::opencl::compile_device_code(systems, options_for(CodeFormat::spir), &report);
  REQUIRE(image.kernels.size() == 2);
  CHECK(image.build_options == "-x spir -spir-std=1.2");
  CHECK(image.code.compare(0, 4, "BC\xc0\xde") == 0);
  CHECK(codegen::opencl::validate_spir(image.code).empty());
  CHECK(report.kernels == 2);
  CHECK(report.code_bytes == image.code.size());

  const std::string text = codegen::opencl::spir_module_text(systems, options_for(CodeFormat::spir));
  CHECK(text.find("target triple = \"spir64-unknown-unknown\"") != std::string::npos);
  CHECK(count(text, "define spir_kernel void @polyc_k") == 2);
  CHECK(count(text, "ptr addrspace(1) noalias %in") == 2);
  for (const char* md : {"kernel_arg_addr_space", "kernel_arg_access_qual", "kernel_arg_type", "kernel_arg_base_type",
                         "kernel_arg_type_qual"})
    CHECK(count(text, std::string("!") + md + " !") == 2);
  CHECK(text.find("!{i32 1, i32 1, i32 1, i32 0, i32 0, i32 0, i32 0}") != std::string::npos);
  CHECK(text.find("!{!\"float*\", !\"float*\", !\"float*\", !\"uint\", !\"uint\", !\"uint\", !\"uint\"}") !=
        std::string::npos);
  CHECK(text.find("!opencl.ocl.version = !{") != std::string::npos);
  CHECK(text.find("!opencl.spir.version = !{") != std::string::npos);
  CHECK(text.find("call spir_func i64 @_Z13get_global_idj(i32 0)") != std::string::npos);
  CHECK(codegen::opencl::validate_spir(text).empty());

  SECTION("the validator names each missing metadata node") {
    for (const char* md : {"kernel_arg_addr_space", "kernel_arg_access_qual", "kernel_arg_type", "kernel_arg_base_type",
                           "kernel_arg_type_qual"}) {
      std::string problems = codegen::opencl::validate_spir(without(text, md));
      INFO(problems);
      CHECK(problems.find(std::string("has no !") + md) != std::string::npos);
    }
  }
  SECTION("the validator catches a wrong calling convention, address space and triple") {
    std::string cc = replace_all(text, "define spir_kernel void @polyc_k0", "define void @polyc_k0");
    CHECK(codegen::opencl::validate_spir(cc).find("neither spir_kernel nor spir_func") != std::string::npos);
    std::string space = replace_all(text, "!{i32 1, i32 1, i32 1, i32 0, i32 0, i32 0, i32 0}",
                                    "!{i32 1, i32 2, i32 1, i32 0, i32 0, i32 0, i32 0}");
    CHECK(codegen::opencl::validate_spir(space).find("kernel_arg_addr_space says 2") != std::string::npos);
    std::string triple = replace_all(text, "spir64-unknown-unknown", "x86_64-pc-linux-gnu");
    CHECK(codegen::opencl::validate_spir(triple).find("is not spir or spir64") != std::string::npos);
    CHECK(codegen::opencl::validate_spir("garbage").find("not LLVM IR") != std::string::npos);
  }
}

TEST_CASE("SPIR with large kernels split into chunk functions validates", "[opencl][spir]") {
  SyntheticShape shape;
  shape.degree = 5;
  auto systems = std::vector<poly::PolySystem>{optics_system(shape, 9, "image")};
  DeviceOptions o = options_for(CodeFormat::spir);
  o.max_function_ops = 300;
  const std::string text = codegen::opencl::spir_module_text(systems, o);
  CHECK(count(text, "define internal spir_func void @polyc_k0.c") >= 2);
  CHECK(count(text, "call spir_func void @polyc_k0.c") >= 2);
  CHECK(codegen::opencl::validate_spir(text).empty());
  auto image = codegen::opencl::compile_device_code(systems, o);
  CHECK(codegen::opencl::validate_spir(image.code).empty());
}

TEST_CASE("SPIR-V from LLVMSPIRVLib passes spirv-val", "[opencl][spirv]") {
  const std::string spirv_val = POLYC_SPIRV_VAL;
  if (spirv_val.empty()) {
    WARN("SKIPPED: spirv-val (Debian package spirv-tools) was not found at configure time");
    return;
  }
  const auto systems = two_kernels();
  for (unsigned width : {1u, 4u})
    for (codegen::Precision p : {codegen::Precision::f32, codegen::Precision::f64})
      for (unsigned chunk_ops : {0u, 200u}) {
        DeviceOptions o = options_for(CodeFormat::spirv);
        o.vector_width = width;
        o.precision = p;
        o.max_function_ops = chunk_ops;
        auto image = codegen::opencl::compile_device_code(systems, o);
        REQUIRE(image.code.size() > 20);
        // The SPIR-V magic number, little-endian.
        CHECK(static_cast<unsigned char>(image.code[0]) == 0x03);
        CHECK(static_cast<unsigned char>(image.code[3]) == 0x07);
        const std::string file = std::string(POLYC_TEST_TMPDIR) + "/kernels_w" + std::to_string(width) +
                                 (p == codegen::Precision::f64 ? "_f64" : "_f32") + "_c" + std::to_string(chunk_ops) +
                                 ".spv";
        std::ofstream(file, std::ios::binary) << image.code;
        const std::string command = spirv_val + " " + file + " > " + file + ".log 2>&1";
        INFO(command);
        CHECK(std::system(command.c_str()) == 0);
      }
}

TEST_CASE("OpenCL C source follows the same plan", "[opencl][opencl-c]") {
  const auto systems = two_kernels();
  auto image = codegen::opencl::compile_device_code(systems, options_for(CodeFormat::opencl_c));
  const std::string& c = image.code;
  CHECK(image.build_options == "-cl-std=CL1.2");
  CHECK(count(c, "kernel void polyc_k") == 2);
  CHECK(c.find("#pragma OPENCL FP_CONTRACT ON") != std::string::npos);
  CHECK(c.find("global const float* restrict in, global float* restrict out, global const float* "
               "restrict tables, uint stride, uint count, uint table_stride, uint out_row") != std::string::npos);
  CHECK(c.find("paths image") != std::string::npos);
  // Every pattern term is one multiply-add line or (the constant term) an accumulator's start.
  std::size_t terms = 0;
  for (const auto& k : image.kernels) terms += k.num_terms;
  std::size_t fmas = 0, constants = 0;
  for (const std::string& line : trimmed_lines(c)) {
    // "a3 = c[41] * m7 + a3;" and "float a0 = c[12];"
    if (starts_with(line, "a") && line.find(" = c[") != std::string::npos && line.find("] * ") != std::string::npos &&
        line.find(" + a") != std::string::npos)
      ++fmas;
    if (starts_with(line, "float a") && line.find(" = c[") != std::string::npos && line.back() == ';' &&
        line.find(" * ") == std::string::npos)
      ++constants;
  }
  CHECK(fmas + constants == terms);
  CHECK(constants >= 1);

  SECTION("folded constants are exact hexadecimal literals") {
    DeviceOptions o = options_for(CodeFormat::opencl_c);
    o.shape = codegen::CodeShape::folded_constants;
    auto folded = codegen::opencl::compile_device_code(systems, o);
    CHECK(folded.code.find("c[") == std::string::npos);
    const std::size_t hex = std::min(folded.code.find("(0x1."), folded.code.find("(-0x1."));
    REQUIRE(hex != std::string::npos);
    const std::size_t close = folded.code.find(')', hex);
    CHECK(folded.code.compare(close - 1, 1, "f") == 0);
    CHECK(folded.code.substr(hex, close - hex).find('p') != std::string::npos);
    for (const auto& k : folded.kernels) CHECK(k.table_length == 0);
  }
  SECTION("double precision enables cl_khr_fp64") {
    DeviceOptions o = options_for(CodeFormat::opencl_c);
    o.precision = codegen::Precision::f64;
    auto d = codegen::opencl::compile_device_code(systems, o);
    CHECK(d.code.find("#pragma OPENCL EXTENSION cl_khr_fp64 : enable") != std::string::npos);
    CHECK(d.code.find("global const double* restrict in") != std::string::npos);
  }
}

TEST_CASE("Device code options are checked", "[opencl]") {
  const auto systems = two_kernels();
  DeviceOptions o = options_for(CodeFormat::spir);
  o.vector_width = 3;
  CHECK_THROWS_WITH(codegen::opencl::compile_device_code(systems, o), Catch::Contains("vector width 3"));
  CHECK_THROWS_AS(codegen::opencl::compile_device_code({}, options_for(CodeFormat::spir)), codegen::CodegenError);
}
