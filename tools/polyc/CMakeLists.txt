# The polyc command: one file per subcommand (cmd_*.cpp), registered in main.cpp; every command
# that compiles runs the pipeline of compiler/driver.
file(GLOB POLYC_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(polyc main.cpp ${POLYC_COMMANDS})
target_link_libraries(polyc PRIVATE polyc_driver polyc_camera polyc_flare polyc_codegen_opencl polyc_opencl CLI11::CLI11 polyc_warnings)
target_include_directories(polyc PRIVATE ${PROJECT_SOURCE_DIR})
