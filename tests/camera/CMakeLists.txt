# Camera tests: the series inversion on real lenses, the exact inverse's round trip through the
# image path and its convergence on the Angenieux, polynomial vs exact, the weight against the
# exact relative illumination.
polyc_add_test(camera_test SOURCES camera_test.cpp LIBS polyc_camera polyc_frontend)
target_compile_definitions(camera_test PRIVATE POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses")
polyc_add_test(light_trace_test SOURCES light_trace_test.cpp LIBS polyc_camera polyc_frontend)
target_compile_definitions(light_trace_test PRIVATE POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses")
polyc_add_test(caustic_test SOURCES caustic_test.cpp LIBS polyc_camera polyc_frontend)
target_compile_definitions(caustic_test PRIVATE POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses")

# Images through a lens (tools/lens_image): polynomial render vs exact-inverse render within the
# noise floor of two seeds, the scene plane, targets, RGB spectra, pictures.
polyc_add_test(lens_image_test SOURCES lens_image_test.cpp LIBS polyc_lens_image polyc_frontend)
target_compile_definitions(lens_image_test PRIVATE POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses")

# The fisheye camera: the ray at the first surface, the image circle, the fit against the exact inverse.
polyc_add_test(camera_wide_test SOURCES camera_wide_test.cpp LIBS polyc_camera polyc_frontend)
target_compile_definitions(camera_wide_test PRIVATE POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses")

# The sparse camera fit under a FLOP budget (tessar: deterministic, within budget and error bound).
polyc_add_test(camera_sparse_test SOURCES camera_sparse_test.cpp LIBS polyc_camera polyc_frontend)
target_compile_definitions(camera_sparse_test PRIVATE POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses")
