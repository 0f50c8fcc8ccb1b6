# polyc_codegen_opencl: the OpenCL back end (SPIR bitcode, SPIR-V, OpenCL C) on codegen's kernel
# body IR builder. Its public header opencl.h needs no LLVM; the image type lives in runtime/opencl.
add_library(polyc_codegen_opencl STATIC
  device_code.cpp
  host_header.cpp
  opencl_c.cpp
  spir_module.cpp
  validate.cpp
  work_item_kernel.cpp)
target_include_directories(polyc_codegen_opencl PUBLIC ${POLYC_SOURCE_INCLUDES})
target_include_directories(polyc_codegen_opencl SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
separate_arguments(POLYC_OPENCL_LLVM_DEFINITIONS NATIVE_COMMAND "${LLVM_DEFINITIONS}")
target_compile_definitions(polyc_codegen_opencl PRIVATE ${POLYC_OPENCL_LLVM_DEFINITIONS})
# One copy of LLVM per process: LLVMSPIRVLib links libLLVM-15.so, so use the dylib too.
if(LLVM_LINK_LLVM_DYLIB)
  set(POLYC_OPENCL_LLVM_LIBS LLVM)
else()
  llvm_map_components_to_libnames(POLYC_OPENCL_LLVM_LIBS core passes support bitreader bitwriter)
endif()
target_link_libraries(polyc_codegen_opencl
  PUBLIC polyc_codegen
  PRIVATE PkgConfig::LLVMSPIRV ${POLYC_OPENCL_LLVM_LIBS} $<BUILD_INTERFACE:polyc_warnings>)
