# polyc_fit: domain-fitted polynomials (least squares, minimax, term selection, piecewise) and
# their measured accuracy; sampling light paths with the exact tracer (path_*.cpp) needs polyc_paths.
add_library(polyc_fit STATIC basis.cpp householder.cpp fit.cpp accuracy.cpp cost.cpp piecewise.cpp
                             path_fit.cpp path_lens.cpp path_sampling.cpp select.cpp field_choice.cpp stop_plane.cpp)
target_include_directories(polyc_fit PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_fit PUBLIC polyc_poly polyc_paths polyc_abi Threads::Threads PRIVATE $<BUILD_INTERFACE:polyc_warnings>)
