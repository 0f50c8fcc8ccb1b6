# polyc_paths: light-path enumeration and PolySystem construction (expansion of every path a
# scene needs), with their text dumps.
file(GLOB POLYC_PATHS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(polyc_paths STATIC ${POLYC_PATHS_SOURCES})
target_include_directories(polyc_paths PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_paths PUBLIC polyc_frontend polyc_poly polyc_optics polyc_abi Threads::Threads
                      PRIVATE $<BUILD_INTERFACE:polyc_warnings>)
