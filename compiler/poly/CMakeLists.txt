# Truncated power series algebra: std only.
add_library(polyc_poly STATIC monomials.cpp tps.cpp tps_system.cpp poly_system.cpp print.cpp expression.cpp map_inverse.cpp)
target_include_directories(polyc_poly PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_poly PRIVATE $<BUILD_INTERFACE:polyc_warnings>)
