# Tests: Catch2 unit tests per area (tests/<area>/), golden text tests (lit + FileCheck, tests/golden/),
# fuzz targets (tests/fuzz/, POLYC_FUZZ=ON only).
include(Catch)

# polyc_add_test(NAME SOURCES... LIBS ...): one Catch2 executable, its cases registered with ctest.
function(polyc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE Catch2::Catch2 polyc_test_main polyc_warnings ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600)
endfunction()

add_library(polyc_test_main STATIC test_main.cpp)
target_link_libraries(polyc_test_main PUBLIC Catch2::Catch2)

foreach(area poly frontend optics paths codegen flare opencl numerics fit driver camera)
  add_subdirectory(${area})
endforeach()

add_subdirectory(install)

if(POLYC_FUZZ)
  add_subdirectory(fuzz)
endif()

# Golden dumps: lit runs tests/golden/**/*.test with %polyc and FileCheck.
configure_file(golden/lit.site.cfg.py.in ${CMAKE_CURRENT_BINARY_DIR}/golden/lit.site.cfg.py @ONLY)
add_test(NAME golden
         COMMAND ${Python3_EXECUTABLE} ${POLYC_LIT} -sv ${CMAKE_CURRENT_BINARY_DIR}/golden)
