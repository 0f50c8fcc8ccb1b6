# bench_paths: time of building every path's PolySystem (enumeration, shared expansion, passes)
# per lens, degree and thread count. Figures go to docs/BENCHMARKS.md (paths section).
add_executable(bench_paths bench_paths.cpp)
target_link_libraries(bench_paths PRIVATE polyc_driver polyc_warnings)
target_include_directories(bench_paths PRIVATE ${PROJECT_SOURCE_DIR})
