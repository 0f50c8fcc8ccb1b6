# The polyc command: one file per subcommand (cmd_*.cpp), registered in main.cpp; every command
# that compiles runs the pipeline of compiler/driver.
file(GLOB POLYC_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(polyc main.cpp ${POLYC_COMMANDS})
target_link_libraries(polyc PRIVATE polyc_driver polyc_camera polyc_lens_image polyc_flare polyc_codegen_opencl polyc_opencl CLI11::CLI11 polyc_warnings)
target_include_directories(polyc PRIVATE ${PROJECT_SOURCE_DIR})
# Unity batches: every command includes CLI11 and the driver, whose inline code gcc compiles once
# per translation unit; two batches (one per core) instead of 13 files cut its compile CPU 3.7-fold
# (gcc 12 -O3: 170 s -> 46 s). Names in a command's anonymous namespace must be unique.
set_target_properties(polyc PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)
