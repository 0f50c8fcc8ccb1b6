# polyc_runtime: what a host application links — the C ABI headers (include/polyc/) and the
# module loader. No LLVM here: JIT modules arrive as descriptors from compiler/codegen.
# polyc_abi: the header-only C ABI (polyc.h: module layout and the names of paths, inputs and
# outputs), which the compiler that writes modules includes too.
add_library(polyc_abi INTERFACE)
target_include_directories(polyc_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(polyc_runtime STATIC module.cpp)
target_link_libraries(polyc_runtime PUBLIC polyc_abi ${CMAKE_DL_LIBS} Threads::Threads PRIVATE $<BUILD_INTERFACE:polyc_warnings>)

# Other runtime areas (flare renderer, OpenCL executor) own their own CMakeLists.
add_subdirectory(flare)
add_subdirectory(opencl)
