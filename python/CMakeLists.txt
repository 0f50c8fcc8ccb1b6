# The Python module polyc: nanobind bindings (src/) over the driver, the JIT, the exact tracer and
# the flare renderer, and the Python package around them (polyc/). Built by scikit-build-core
# (pyproject.toml: `pip install .`) or with -DPOLYC_PYTHON=ON in any build tree.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  OUTPUT_VARIABLE nanobind_DIR RESULT_VARIABLE nanobind_missing)
  if(nanobind_missing)
    message(FATAL_ERROR "POLYC_PYTHON needs nanobind for ${Python_EXECUTABLE}: python3 -m pip install nanobind")
  endif()
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_polyc NB_STATIC src/module.cpp src/arrays.cpp src/lens.cpp src/trace.cpp src/jit.cpp
                    src/flare.cpp src/camera.cpp src/system.cpp)
target_include_directories(_polyc PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_polyc PRIVATE polyc_driver polyc_codegen polyc_camera polyflare_lens polyc_warnings)

# The wheel's polyc/ package: the Python sources come from python/polyc (pyproject.toml), the
# extension from here.
install(TARGETS _polyc LIBRARY DESTINATION polyc COMPONENT python)
