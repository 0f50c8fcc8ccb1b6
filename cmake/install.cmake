# cmake --install: the tools, the static libraries with their public headers, the CMake package
# (find_package(polyc) → polyc::runtime, polyc::compiler, ...) and the pkg-config file of the
# runtime. Everything is relative to the prefix, so an installed tree can be moved (docs/install.md).
include(CMakePackageConfigHelpers)

set(POLYC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/polyc)

# The umbrella targets a host links; the others (polyc::driver, polyc::codegen, ...) are
# exported too, under their names without the prefix.
add_library(polyc_compiler INTERFACE)
target_link_libraries(polyc_compiler INTERFACE polyc_driver polyc_codegen polyc_camera)
add_library(polyc_opencl_all INTERFACE)
target_link_libraries(polyc_opencl_all INTERFACE polyc_codegen_opencl polyc_opencl)
set_target_properties(polyc_opencl_all PROPERTIES EXPORT_NAME opencl)
set_target_properties(polyc_opencl PROPERTIES EXPORT_NAME opencl_executor)

# One export set per component, so that a host that only loads .so modules needs no LLVM:
#   runtime   polyc.h (abi) and the module loader          Threads, libdl
#   compiler  the pipeline, the JIT and .so back end       LLVM 15
#   opencl    SPIR / SPIR-V / OpenCL C and the executor    LLVMSPIRVLib, OpenCL
#   flare     the flare renderer over modules              OpenEXR, PNG, FFTW3
set(POLYC_COMPONENT_runtime polyc_abi polyc_runtime)
set(POLYC_COMPONENT_compiler polyc_poly polyc_frontend polyc_optics polyc_paths polyc_passes polyc_fit polyc_codegen
                             polyc_camera polyc_driver polyc_compiler)
set(POLYC_COMPONENT_opencl polyc_codegen_opencl polyc_opencl polyc_opencl_all)
set(POLYC_COMPONENT_flare polyc_flare)
foreach(component runtime compiler opencl flare)
  foreach(target ${POLYC_COMPONENT_${component}})
    get_target_property(name ${target} EXPORT_NAME)
    if(NOT name)
      string(REGEX REPLACE "^polyc_" "" name ${target})
      set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
    endif()
    add_library(polyc::${name} ALIAS ${target}) # the same names in a build tree (add_subdirectory)
  endforeach()
  install(TARGETS ${POLYC_COMPONENT_${component}} EXPORT polyc-${component}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel)
  install(EXPORT polyc-${component}-targets NAMESPACE polyc:: DESTINATION ${POLYC_INSTALL_CMAKEDIR}
          COMPONENT devel)
endforeach()

# Headers. The C ABI and the runtime's C++ interface: include/polyc/. The C++ libraries'
# headers keep their source paths under include/polyc-cxx/; the code generator's internal
# headers (those that include LLVM) are not part of the interface and stay behind.
install(DIRECTORY runtime/include/polyc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
file(GLOB_RECURSE POLYC_CXX_HEADERS RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/compiler/*.h ${PROJECT_SOURCE_DIR}/frontend/*.h ${PROJECT_SOURCE_DIR}/runtime/flare/*.h
     ${PROJECT_SOURCE_DIR}/runtime/opencl/*.h)
foreach(header ${POLYC_CXX_HEADERS})
  file(STRINGS ${PROJECT_SOURCE_DIR}/${header} llvm_includes REGEX "^#include <llvm/")
  if(llvm_includes)
    continue()
  endif()
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${header} DESTINATION ${POLYC_INSTALL_CXX_INCLUDEDIR}/${dir} COMPONENT devel)
endforeach()

# The tools (the lens library is installed by lenses/CMakeLists.txt).
install(TARGETS polyc polyflare flarediff flarepng RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)

# The CMake package: polyc-config.cmake finds each component's dependencies and loads its targets.
configure_package_config_file(cmake/polyc-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/polyc-config.cmake
                              INSTALL_DESTINATION ${POLYC_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/polyc-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/polyc-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/polyc-config-version.cmake
        DESTINATION ${POLYC_INSTALL_CMAKEDIR} COMPONENT devel)

# pkg-config for hosts without CMake: polyc-runtime (polyc.h and the C++ module loader).
file(RELATIVE_PATH POLYC_PC_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
set(POLYC_PC_LIBS "-ldl -pthread")
configure_file(cmake/polyc-runtime.pc.in ${CMAKE_CURRENT_BINARY_DIR}/polyc-runtime.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/polyc-runtime.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT devel)
