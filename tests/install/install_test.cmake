# ctest's install_package test (cmake -P): install the build tree into a fresh prefix, check that
# no installed file names the source or build tree, move the prefix (relocatable), then configure,
# build and run the consumer project against it and compile a host with pkg-config alone.
# -D: BUILD_DIR, SOURCE_DIR, WORK_DIR, GENERATOR, LAUNCHER (a compiler launcher or "").
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  string(STRIP "${out}" out)
  if(out MATCHES "_host:")
    message(STATUS "${out}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(staged ${WORK_DIR}/staged)
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${staged} ${prefix})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${staged})

# Relocatable: no installed file (text or binary) mentions where it was built.
file(GLOB_RECURSE installed ${staged}/*)
set(leaks)
foreach(f ${installed})
  foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
    file(STRINGS ${f} hits LIMIT_COUNT 1 REGEX "${tree}")
    if(hits)
      list(APPEND leaks "${f}: ${hits}")
    endif()
  endforeach()
endforeach()
if(leaks)
  list(JOIN leaks "\n  " leaks)
  message(FATAL_ERROR "installed files name the build tree:\n  ${leaks}")
endif()
list(LENGTH installed count)
message(STATUS "installed ${count} files, none names ${SOURCE_DIR}")
file(RENAME ${staged} ${prefix}) # the prefix moves: everything must follow it

set(build ${WORK_DIR}/consumer)
set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run(${CMAKE_COMMAND} --fresh -S ${SOURCE_DIR}/tests/install/consumer -B ${build} -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} ${launcher})
run(${CMAKE_COMMAND} --build ${build})
run(${build}/jit_host ${prefix}/share/polyc/lenses/brendel-tessar.lens ${build}/rays.txt ${build}/exact.txt)
run(${build}/dlopen_host ${build}/tessar.so ${build}/rays.txt ${build}/exact.txt)

# pkg-config alone (no CMake): the runtime's flags build a C++ host of polyc/module.h.
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
run(pkg-config --cflags --libs polyc-runtime)
separate_arguments(flags UNIX_COMMAND "${run_output}")
if(NOT "${run_output}" MATCHES "-I${prefix}/")
  message(FATAL_ERROR "pkg-config polyc-runtime: '${run_output}' does not point into ${prefix}")
endif()
run(c++ -std=c++20 ${SOURCE_DIR}/tests/install/pkgconfig_host.cpp ${flags} -o ${build}/pkgconfig_host)
run(${build}/pkgconfig_host ${build}/tessar.so)
