# polyflare: the lens-flare renderer's command line. polyflare_lens is the glue from a lens file
# to a PathEvaluator (frontend → paths → codegen, or exact tracing), shared with bench/.
add_library(polyflare_lens STATIC flare_lens.cpp exact_evaluator.cpp ghost_degree.cpp)
target_include_directories(polyflare_lens PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(polyflare_lens PUBLIC polyc_flare polyc_paths polyc_codegen polyc_fit polyc_frontend
                      PRIVATE polyc_warnings)

# The OpenCL device path (--device opencl) when the OpenCL back end and executor are built.
if(TARGET polyc_codegen_opencl AND TARGET polyc_opencl)
  target_sources(polyflare_lens PRIVATE opencl_evaluator.cpp)
  target_link_libraries(polyflare_lens PUBLIC polyc_codegen_opencl polyc_opencl)
  target_compile_definitions(polyflare_lens PUBLIC POLYFLARE_HAVE_OPENCL=1)
endif()

add_executable(polyflare main.cpp)
target_link_libraries(polyflare PRIVATE polyflare_lens CLI11::CLI11 polyc_warnings)

add_executable(flarediff flarediff.cpp)
target_link_libraries(flarediff PRIVATE polyc_flare CLI11::CLI11 polyc_warnings)

add_executable(flarepng flarepng.cpp)
target_link_libraries(flarepng PRIVATE polyc_flare CLI11::CLI11 polyc_warnings)
