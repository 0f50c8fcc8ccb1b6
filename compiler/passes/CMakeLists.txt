# polyc_passes: the passes over PolySystems (ghost culling, term pruning, degree choice), each a
# pure function of its input; the driver (compiler/driver) chains them.
add_library(polyc_passes STATIC cull.cpp degree_select.cpp prune.cpp)
target_include_directories(polyc_passes PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_passes PUBLIC polyc_paths polyc_poly polyc_abi PRIVATE $<BUILD_INTERFACE:polyc_warnings>)
