# The speed/accuracy trade (docs/tradeoff.md): error vs cost per lens, path and degree.
add_executable(bench_tradeoff bench_tradeoff.cpp)
target_link_libraries(bench_tradeoff PRIVATE polyc_paths polyc_passes polyc_codegen polyc_runtime polyc_frontend polyc_warnings)
target_include_directories(bench_tradeoff PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_tradeoff PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
