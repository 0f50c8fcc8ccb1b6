# polyc: an LLVM-based compiler for polynomial optics (Hullin, Hanika, Heidrich 2012).
cmake_minimum_required(VERSION 3.25)
project(polyc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(POLYC_WERROR "Treat warnings in project code as errors" ON)
option(POLYC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(POLYC_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(POLYC_BENCH "Build the benchmarks in bench/" ON)
option(POLYC_TESTS "Build the tests in tests/ (Catch2, lit)" ON)
option(POLYC_PYTHON "Build the Python module polyc (nanobind; python/)" OFF)
# pip install . (scikit-build-core, pyproject.toml) builds the Python module and nothing else.
if(SKBUILD)
  set(POLYC_PYTHON ON)
endif()

include(GNUInstallDirs)
# Include root of the C++ libraries: the repository in the build tree; in an install prefix
# include/polyc-cxx/, which keeps the source layout (compiler/, frontend/, runtime/flare/ ...)
# because the headers include each other by those paths.
set(POLYC_INSTALL_CXX_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/polyc-cxx)
set(POLYC_SOURCE_INCLUDES $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${POLYC_INSTALL_CXX_INCLUDEDIR}>)

# Warnings for project code only; third-party headers are SYSTEM includes.
add_library(polyc_warnings INTERFACE)
target_compile_options(polyc_warnings INTERFACE -Wall -Wextra $<$<BOOL:${POLYC_WERROR}>:-Werror>
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation (GCC PR 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

if(POLYC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: Debian 12 packages (scripts/install-deps.sh), all found with find_package.
find_package(LLVM 15 REQUIRED CONFIG)            # IR builder, ORC JIT, targets (compiler/codegen)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LLVMSPIRV REQUIRED IMPORTED_TARGET LLVMSPIRVLib)  # SPIR-V writer
find_package(OpenCL REQUIRED)                    # ICD loader for the PoCL executor
find_package(OpenEXR 3 REQUIRED CONFIG)          # HDR output of the flare renderer
find_package(PNG REQUIRED)                       # tone-mapped previews
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3) # the flare's starburst (diffraction by the iris)
find_package(CLI11 REQUIRED CONFIG)              # command-line parsing in tools/
if(POLYC_TESTS)
  find_package(Catch2 2 REQUIRED CONFIG)         # unit tests
endif()
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)  # runs lit

set(POLYC_LIT "${LLVM_TOOLS_BINARY_DIR}/../build/utils/lit/lit.py")
set(POLYC_FILECHECK "${LLVM_TOOLS_BINARY_DIR}/FileCheck")

enable_testing()
include(CTest)

add_subdirectory(compiler)
add_subdirectory(frontend)
add_subdirectory(runtime)
add_subdirectory(lenses)
add_subdirectory(tools)
if(POLYC_TESTS)
  add_subdirectory(tests)
endif()
if(POLYC_BENCH AND POLYC_TESTS) # the codegen benchmarks share the tests' synthetic systems
  add_subdirectory(bench)
endif()
if(POLYC_PYTHON)
  add_subdirectory(python)
endif()
# cmake --install: tools, libraries, headers, the CMake package and pkg-config file (docs/install.md).
include(cmake/install.cmake)
