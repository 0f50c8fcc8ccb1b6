# libFuzzer targets for the lens parser, each importer, the glass catalog reader and the polynomial CSV reader (POLYC_FUZZ=ON,
# clang: the `fuzz` preset). They link instrumented copies of polyc_frontend and polyc_poly, so
# the rest of the build stays uninstrumented. tests/fuzz/run.sh runs each for a bounded time.
set(POLYC_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
get_target_property(POLYC_FRONTEND_SOURCES polyc_frontend SOURCES)
get_target_property(POLYC_FRONTEND_DIR polyc_frontend SOURCE_DIR)
set(POLYC_FUZZ_SOURCES)
foreach(src ${POLYC_FRONTEND_SOURCES})
  if(IS_ABSOLUTE ${src})
    list(APPEND POLYC_FUZZ_SOURCES ${src})
  else()
    list(APPEND POLYC_FUZZ_SOURCES ${POLYC_FRONTEND_DIR}/${src})
  endif()
endforeach()
add_library(polyc_frontend_fuzz STATIC ${POLYC_FUZZ_SOURCES})
target_include_directories(polyc_frontend_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(polyc_frontend_fuzz PRIVATE ${POLYC_FUZZ_FLAGS})
target_link_libraries(polyc_frontend_fuzz PRIVATE polyc_warnings)
add_dependencies(polyc_frontend_fuzz polyc_frontend)  # generates glass_catalog_data.cpp

foreach(format dsl fx dat zmx)
  add_executable(fuzz_${format} fuzz_lens.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE POLYC_FUZZ_FORMAT="${format}")
  target_compile_options(fuzz_${format} PRIVATE ${POLYC_FUZZ_FLAGS})
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${format} PRIVATE polyc_frontend_fuzz polyc_warnings)
endforeach()

# The glass catalog tables and lookups (frontend/glass_catalog.h).
add_executable(fuzz_glass fuzz_glass.cpp)
target_compile_options(fuzz_glass PRIVATE ${POLYC_FUZZ_FLAGS})
target_link_options(fuzz_glass PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_glass PRIVATE polyc_frontend_fuzz polyc_warnings)

# The polynomial-system CSV of `polyc compile --from-poly` (compiler/poly/print.h).
get_target_property(POLYC_POLY_SOURCES polyc_poly SOURCES)
get_target_property(POLYC_POLY_DIR polyc_poly SOURCE_DIR)
list(TRANSFORM POLYC_POLY_SOURCES PREPEND ${POLYC_POLY_DIR}/)
add_executable(fuzz_poly_csv fuzz_poly_csv.cpp ${POLYC_POLY_SOURCES})
target_include_directories(fuzz_poly_csv PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(fuzz_poly_csv PRIVATE ${POLYC_FUZZ_FLAGS})
target_link_options(fuzz_poly_csv PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_poly_csv PRIVATE polyc_warnings)
