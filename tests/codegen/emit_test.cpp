// Inspection output: LLVM IR uses explicit vectors and multiply-adds (never nsz), assembly has
// FMAs, objects are ELF, and the C header indexes paths and outputs.
#include "compiler/codegen/codegen.h"
#include "synthetic_systems.h"

#include <catch2/catch.hpp>

using namespace polyc;
using namespace polyc::codegen;

TEST_CASE("emit llvm shows explicit <W x T> vectors and fmuladd", "[codegen][emit]") {
  auto ghosts = testing::ghost_family(3, {5, 3, 9}, 1);
  Options o;
  o.vector_width = 8;
  o.opt_level = 0;
  std::string ir = emit(ghosts, o, EmitKind::llvm);
  CHECK_THAT(ir, Catch::Contains("<8 x float>"));
  CHECK_THAT(ir, Catch::Contains("@llvm.fmuladd.v8f32"));
  CHECK_THAT(ir, Catch::Contains("define ptr @polyc_module_v2()"));
  CHECK_THAT(ir, Catch::Contains("define hidden void @polyc_k0(ptr %inputs, ptr %outputs, i64 %count, ptr %table)"));
  CHECK_THAT(ir, !Catch::Contains("nsz"));
  o.precision = Precision::f64;
  o.vector_width = 4;
  CHECK_THAT(emit(ghosts, o, EmitKind::llvm), Catch::Contains("<4 x double>"));
}

TEST_CASE("emit asm has vector FMAs, emit obj is an ELF object", "[codegen][emit]") {
  auto ghosts = testing::ghost_family(1, {5, 3, 9}, 1);
  Options o;
  o.cpu = "haswell";
  o.features = "+avx2,+fma";
  o.vector_width = 8;
  std::string s = emit(ghosts, o, EmitKind::assembly);
  CHECK_THAT(s, Catch::Contains("vfmadd"));
  CHECK_THAT(s, Catch::Contains("ymm"));
  std::string obj = emit(ghosts, o, EmitKind::object);
  REQUIRE(obj.size() > 64);
  CHECK(obj.substr(0, 4) == "\x7f"
                            "ELF");
}

TEST_CASE("the C header names paths, inputs and outputs", "[codegen][emit]") {
  auto ghosts = testing::ghost_family(3, {5, 3, 9}, 1);
  Options o;
  o.module_name = "tessar";
  std::string h = c_header(ghosts, o);
  CHECK_THAT(h, Catch::Contains("#define TESSAR_PATH_GHOST_1_2 0"));
  CHECK_THAT(h, Catch::Contains("#define TESSAR_PATH_GHOST_2_3 2"));
  CHECK_THAT(h, Catch::Contains("#define TESSAR_IN_LAMBDA 4"));
  CHECK_THAT(h, Catch::Contains("#define TESSAR_OUT_T 8"));
  CHECK_THAT(h, Catch::Contains("typedef float tessar_scalar;") || Catch::Contains("typedef float TESSAR_scalar;"));
  CHECK_THAT(h, Catch::Contains("const polyc_module* polyc_module_v2(void);"));
}

TEST_CASE("the target follows the host or the options", "[codegen][emit]") {
  Options o;
  o.cpu = "x86-64";
  o.features = "+sse2";
  CHECK(resolve_vector_width(o) == 4);
  o.precision = Precision::f64;
  CHECK(resolve_vector_width(o) == 2);
  o.features = "+avx2,+fma";
  CHECK(resolve_vector_width(o) == 4);
  o.features = "+avx512f";
  CHECK(resolve_vector_width(o) == 8);
  o.vector_width = 3;
  CHECK_THROWS_AS(resolve_vector_width(o), CodegenError);
}

TEST_CASE("an unknown cpu is refused with what would be right", "[codegen][emit]") {
  Options o;
  o.cpu = "znver9"; // LLVM 15 knows no such CPU (nor znver4): it would abort in code generation
  try {
    resolve_vector_width(o);
    FAIL("no error for an unknown cpu");
  } catch (const CodegenError& e) {
    const std::string what = e.what();
    CHECK(what.find("unknown cpu 'znver9'") != std::string::npos);
    CHECK(what.find("-mcpu=help") != std::string::npos);
  }
}
