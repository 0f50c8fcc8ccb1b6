# polyc_camera: the polynomial camera (sensor point, aperture point → scene ray and weight),
# its exact inverse and batch evaluators (interpreted, JIT) for renderers and tools.
add_library(polyc_camera STATIC camera.cpp exact_inverse.cpp jit_camera.cpp sample_csv.cpp accuracy.cpp camera_fit.cpp stop_newton.cpp light_trace.cpp caustic.cpp)
target_include_directories(polyc_camera PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_camera PUBLIC polyc_fit polyc_paths polyc_poly polyc_optics polyc_codegen PRIVATE $<BUILD_INTERFACE:polyc_warnings>)
