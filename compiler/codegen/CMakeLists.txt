# polyc_codegen: PolySystem → LLVM IR → machine code (ORC LLJIT, objects, shared objects).
# LLVM headers stay private: the public header codegen.h needs only polyc_runtime and poly.
add_library(polyc_codegen STATIC
  api.cpp
  c_header.cpp
  c_source.cpp
  cpu_kernel.cpp
  derivatives.cpp
  descriptor.cpp
  horner_forest.cpp
  jit.cpp
  kernel_body.cpp
  kernel_plan.cpp
  monomial_tree.cpp
  pipeline.cpp
  shared_object.cpp)
target_include_directories(polyc_codegen PUBLIC ${POLYC_SOURCE_INCLUDES})
target_include_directories(polyc_codegen SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
separate_arguments(POLYC_LLVM_DEFINITIONS NATIVE_COMMAND "${LLVM_DEFINITIONS}")
target_compile_definitions(polyc_codegen PRIVATE ${POLYC_LLVM_DEFINITIONS})
# Debian's LLVM is one shared library; linking it (rather than the static components) keeps
# a single copy of LLVM in processes that also load LLVMSPIRVLib, which links libLLVM-15.so.
if(LLVM_LINK_LLVM_DYLIB)
  set(POLYC_LLVM_LIBS LLVM)
else()
  llvm_map_components_to_libnames(POLYC_LLVM_LIBS core orcjit native passes support target
                                  analysis irreader bitwriter)
endif()
target_link_libraries(polyc_codegen PUBLIC polyc_runtime polyc_poly PRIVATE ${POLYC_LLVM_LIBS} $<BUILD_INTERFACE:polyc_warnings>)
# The OpenCL back end (SPIR, SPIR-V, OpenCL C) builds on this library's kernel-body IR builder.
add_subdirectory(opencl)
