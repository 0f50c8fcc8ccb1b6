# opencl_test: the OpenCL back end and executor on whatever platform the ICD loader offers
# (PoCL's CPU device in CI). Cases skip, saying so, only when no OpenCL platform exists.
find_program(POLYC_SPIRV_VAL spirv-val)
if(NOT POLYC_SPIRV_VAL)
  set(POLYC_SPIRV_VAL "")
endif()

set(POLYC_OPENCL_TEST_SOURCES device_code_test.cpp executor_test.cpp agreement_test.cpp lens_test.cpp
    flare_field_map_test.cpp)
set(POLYC_OPENCL_TEST_LIBS polyc_codegen_opencl polyc_codegen polyc_opencl polyc_runtime
    polyc_synthetic polyc_poly polyc_driver polyflare_lens)
# One test case per bundled lens (lens_cases.inc lists them).
file(GLOB POLYC_BUNDLED_LENSES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lenses/*.lens)
set(POLYC_LENS_CASES "")
foreach(lens ${POLYC_BUNDLED_LENSES})
  get_filename_component(name ${lens} NAME_WE)
  string(APPEND POLYC_LENS_CASES "POLYC_LENS_CASE(\"${name}\")\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/lens_cases.inc CONTENT "${POLYC_LENS_CASES}")

# As polyc_add_test, but in the sanitizer build without LeakSanitizer: its stop-the-world tracer
# intermittently crashes ("Tracer caught signal 11") while PoCL's worker threads run, failing a
# test whose assertions all passed. AddressSanitizer and UBSan stay on for these tests; leaks in
# polyc's own code are checked by every other test binary.
add_executable(opencl_test ${POLYC_OPENCL_TEST_SOURCES})
target_link_libraries(opencl_test PRIVATE Catch2::Catch2 polyc_test_main polyc_warnings
                      ${POLYC_OPENCL_TEST_LIBS})
target_include_directories(opencl_test PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
if(POLYC_SANITIZE)
  catch_discover_tests(opencl_test TEST_PREFIX "opencl_test:" PROPERTIES TIMEOUT 600
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
else()
  catch_discover_tests(opencl_test TEST_PREFIX "opencl_test:" PROPERTIES TIMEOUT 600)
endif()
target_compile_definitions(opencl_test PRIVATE
  POLYC_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}"
  POLYC_TEST_POCL_CACHE="${CMAKE_CURRENT_BINARY_DIR}/pocl-cache"
  POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses"
  POLYC_SPIRV_VAL="${POLYC_SPIRV_VAL}")
