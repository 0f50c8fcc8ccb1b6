# A host project outside polyc's tree, built against an installed polyc (tests/install): the CMake
# package (find_package(polyc) → polyc::compiler for the JIT, polyc::abi for a dlopen host) and a
# .so made by the installed `polyc compile`.
cmake_minimum_required(VERSION 3.25)
project(polyc_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(polyc 0.1 REQUIRED COMPONENTS runtime compiler)

# JIT host: the tessar's image path compiled in memory, checked against the exact tracer.
add_executable(jit_host jit_host.cpp)
target_link_libraries(jit_host PRIVATE polyc::compiler)

# dlopen host: knows polyc.h only (no polyc library linked).
add_executable(dlopen_host dlopen_host.c)
target_link_libraries(dlopen_host PRIVATE polyc::abi ${CMAKE_DL_LIBS} m)

# The tessar compiled by the installed tool, from the installed lens library.
add_custom_command(OUTPUT tessar.so
                   COMMAND ${polyc_POLYC_EXECUTABLE} compile ${polyc_LENS_DIR}/brendel-tessar.lens --degree 5
                           --measure image -q -o ${CMAKE_CURRENT_BINARY_DIR}/tessar.so
                   VERBATIM)
add_custom_target(tessar_module ALL DEPENDS tessar.so)
