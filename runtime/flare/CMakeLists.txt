# polyc_flare: the lens-flare renderer over compiled modules (spectral colour, film and splatting,
# sampling, EXR/PNG output, the renderer core over the PathEvaluator interface, ModuleEvaluator
# for polyc modules). Links the runtime only: no compiler library or header.
add_library(polyc_flare STATIC
  coverage_film.cpp
  fake_flare.cpp
  film.cpp
  image_io.cpp
  iris.cpp
  light.cpp
  module_evaluator.cpp
  page_buffer.cpp
  path_binding.cpp
  progress.cpp
  pupil_density.cpp
  raster.cpp
  raster_budget.cpp
  raster_region.cpp
  renderer.cpp
  spectral_weights.cpp
  starburst.cpp
  spectrum.cpp
  worker_pool.cpp)
# The film's hot loop is compiled once per CPU level (coverage_film.cpp); without contraction into
# FMAs every level computes the same bits.
set_source_files_properties(coverage_film.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(polyc_flare PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_flare
  PUBLIC polyc_runtime Threads::Threads
  PRIVATE OpenEXR::OpenEXR PNG::PNG PkgConfig::FFTW3 $<BUILD_INTERFACE:polyc_warnings>)
