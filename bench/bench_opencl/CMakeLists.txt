# bench_opencl: PolySystems → built (and once run) cl_program for SPIR vs OpenCL C, and kernel
# throughput on the OpenCL device against the CPU JIT. Not run by ctest (docs/BENCHMARKS.md).
add_executable(bench_opencl bench_opencl.cpp)
target_include_directories(bench_opencl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_opencl PRIVATE polyc_codegen_opencl polyc_codegen polyc_opencl polyc_runtime polyc_driver
                      polyc_warnings)
target_compile_definitions(bench_opencl PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
