# polyflare: the lens-flare renderer's command line. polyflare_lens is the tool's own library: the
# pipeline run for a flare (flare_lens), its film-flux degree choice, and the evaluators that need
# the compiler (interpreted polynomials, exact tracing, OpenCL); bench/bench_flare measures it.
add_library(polyflare_lens STATIC flare_lens.cpp clip_surfaces.cpp exact_evaluator.cpp ghost_check.cpp ghost_degree.cpp
                                  poly_system_evaluator.cpp
                                  opencl_evaluator.cpp reflectance_evaluator.cpp)
target_include_directories(polyflare_lens PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(polyflare_lens PUBLIC polyc_flare polyc_driver polyc_codegen_opencl polyc_opencl
                      PRIVATE polyc_warnings)

add_executable(polyflare main.cpp)
target_link_libraries(polyflare PRIVATE polyflare_lens CLI11::CLI11 polyc_warnings)

add_executable(flarediff flarediff.cpp)
target_link_libraries(flarediff PRIVATE polyc_flare CLI11::CLI11 polyc_warnings)

add_executable(flarepng flarepng.cpp)
target_link_libraries(flarepng PRIVATE polyc_flare CLI11::CLI11 polyc_warnings)
