# bench_fit: Taylor vs fitted (least squares, minimax) vs piecewise over a lens path's whole
# plausible domain; run_tables.sh makes the tables of docs/tradeoff.md and docs/fitting.md.
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE polyc_fit polyc_paths polyc_frontend CLI11::CLI11 polyc_warnings)
target_compile_definitions(bench_fit PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
