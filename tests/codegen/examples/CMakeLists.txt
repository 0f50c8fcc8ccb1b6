# Example hosts, built and run by ctest: one embeds the JIT (C++), one dlopens a .so built by
# `polyc compile` knowing only polyc/polyc.h (plain C, no polyc library linked).
add_executable(example_embed_jit embed_jit.cpp)
target_link_libraries(example_embed_jit PRIVATE polyc_codegen polyc_runtime polyc_poly polyc_warnings)
add_test(NAME example_embed_jit COMMAND example_embed_jit)

add_executable(example_dlopen_host dlopen_host.c)
target_include_directories(example_dlopen_host PRIVATE ${PROJECT_SOURCE_DIR}/runtime/include)
target_link_libraries(example_dlopen_host PRIVATE ${CMAKE_DL_LIBS} m polyc_warnings)

foreach(precision float double)
  add_test(NAME example_polyc_compile_${precision}
           COMMAND polyc compile --from-poly ${CMAKE_CURRENT_SOURCE_DIR}/sample_systems.csv
                   --precision ${precision} --emit-header
                   -o ${CMAKE_CURRENT_BINARY_DIR}/sample_${precision}.so)
  set_tests_properties(example_polyc_compile_${precision} PROPERTIES
                       FIXTURES_SETUP sample_so_${precision})
  add_test(NAME example_dlopen_host_${precision}
           COMMAND example_dlopen_host ${CMAKE_CURRENT_BINARY_DIR}/sample_${precision}.so
                   image minimax 8.499e-04 4.507e-04 20000) # the accuracy line of sample_systems.csv
  set_tests_properties(example_dlopen_host_${precision} PROPERTIES
                       FIXTURES_REQUIRED sample_so_${precision})
endforeach()
