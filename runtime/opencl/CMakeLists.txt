# polyc_opencl: the OpenCL executor (through the ICD loader, OpenCL::OpenCL). Runs ProgramImages
# that compiler/codegen/opencl produces; needs neither LLVM nor the compiler.
add_library(polyc_opencl STATIC device.cpp executor.cpp)
target_include_directories(polyc_opencl PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_opencl PUBLIC polyc_runtime PRIVATE OpenCL::OpenCL Threads::Threads $<BUILD_INTERFACE:polyc_warnings>)
