# Flare benchmarks: render throughput (JIT vs exact tracing vs PoCL) and per-ghost agreement of
# the polynomial with the exact trace. Results in docs/BENCHMARKS.md (flare section).
add_executable(bench_flare_ghosts bench_flare_ghosts.cpp)
target_link_libraries(bench_flare_ghosts PRIVATE polyflare_lens CLI11::CLI11 polyc_warnings)

add_executable(bench_flare_render bench_flare_render.cpp)
target_link_libraries(bench_flare_render PRIVATE polyflare_lens CLI11::CLI11 polyc_warnings)

add_executable(bench_clip_gap bench_clip_gap.cpp)
target_link_libraries(bench_clip_gap PRIVATE polyflare_lens CLI11::CLI11 polyc_warnings)
