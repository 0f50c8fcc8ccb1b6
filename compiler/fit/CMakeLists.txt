# polyc_fit: domain-fitted polynomials (least squares, minimax, term selection, piecewise) and
# their measured accuracy. The core needs only polyc_poly; sampling light paths with the exact
# tracer needs polyc_paths (and through it optics and the frontend), added when it is built.
set(POLYC_FIT_CORE basis.cpp householder.cpp fit.cpp accuracy.cpp cost.cpp piecewise.cpp)
set(POLYC_FIT_PATHS)
if(TARGET polyc_paths)
  file(GLOB POLYC_FIT_PATHS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/path_*.cpp)
endif()
add_library(polyc_fit STATIC ${POLYC_FIT_CORE} ${POLYC_FIT_PATHS})
target_include_directories(polyc_fit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(polyc_fit PUBLIC polyc_poly polyc_abi Threads::Threads PRIVATE polyc_warnings)
if(TARGET polyc_paths)
  target_link_libraries(polyc_fit PUBLIC polyc_paths)
  target_compile_definitions(polyc_fit PUBLIC POLYC_FIT_HAS_PATHS=1)
endif()
