# Codegen benchmarks (not run by ctest): compile time per stage and code shape against the C
# source path (bench_codegen), evaluation throughput against the FMA peak (bench_eval), walks and
# code-generator settings A/B in one process (bench_walk).
add_library(polyc_bench_codegen_support STATIC bench_codegen_peak.cpp)
target_link_libraries(polyc_bench_codegen_support PUBLIC polyc_warnings)

foreach(bench bench_eval bench_codegen bench_walk)
  add_executable(${bench} ${bench}.cpp)
  target_include_directories(${bench} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/codegen)
  target_link_libraries(${bench} PRIVATE polyc_bench_codegen_support polyc_driver polyc_codegen polyc_runtime
                        polyc_synthetic polyc_poly ${CMAKE_DL_LIBS} polyc_warnings)
  target_compile_definitions(${bench} PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(bench_walk PRIVATE polyc_camera polyc_frontend)
