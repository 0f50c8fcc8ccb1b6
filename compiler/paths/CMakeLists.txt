# polyc_paths: light-path enumeration and PolySystem construction (compiler/paths) and the passes
# over PolySystems (compiler/passes: ghost culling, term pruning, degree selection).
file(GLOB POLYC_PATHS_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${PROJECT_SOURCE_DIR}/compiler/passes/*.cpp)
add_library(polyc_paths STATIC ${POLYC_PATHS_SOURCES})
target_include_directories(polyc_paths PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(polyc_paths PUBLIC polyc_frontend polyc_poly polyc_optics polyc_abi Threads::Threads
                      PRIVATE polyc_warnings)
