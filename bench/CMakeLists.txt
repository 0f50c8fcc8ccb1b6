# Benchmarks: not run by ctest; each prints figures recorded in docs/BENCHMARKS.md.
add_executable(bench_tps bench_tps.cpp)
target_link_libraries(bench_tps PRIVATE polyc_poly polyc_warnings)

foreach(dir bench_camera bench_codegen bench_fit bench_flare bench_opencl bench_paths tradeoff)
  add_subdirectory(${dir})
endforeach()
