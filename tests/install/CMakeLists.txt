# install_package: the installed package as a host meets it — cmake --install into a fresh
# prefix, no build-tree paths in it, the prefix moved, then the consumer project (find_package,
# the JIT, a .so made by the installed polyc) and a pkg-config build against it. Not in the
# sanitizer build: its static libraries need the sanitizer runtime the consumer does not link.
if(NOT POLYC_SANITIZE)
  add_test(NAME install_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -DGENERATOR=${CMAKE_GENERATOR}
                   -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install_package PROPERTIES TIMEOUT 300)
endif()
