# flare_test: the renderer's layers (spectral, film/EXR/PNG, sampling/iris, core) on synthetic
# light paths, and polyflare's pipeline on a real lens.
polyc_add_test(flare_test
  SOURCES fake_flare_test.cpp spectrum_test.cpp sampling_test.cpp film_test.cpp image_io_test.cpp renderer_test.cpp raster_test.cpp raster_budget_test.cpp raster_region_test.cpp starburst_test.cpp
          poly_system_evaluator_test.cpp polyflare_test.cpp validity_clip_test.cpp field_map_flare_test.cpp
  LIBS polyc_flare polyflare_lens OpenEXR::OpenEXR)
target_compile_definitions(flare_test PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
