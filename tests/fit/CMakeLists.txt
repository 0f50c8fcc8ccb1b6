polyc_add_test(fit_test SOURCES basis_test.cpp householder_test.cpp fit_test.cpp path_fit_test.cpp select_test.cpp field_map_test.cpp
               LIBS polyc_fit polyc_driver)
target_compile_definitions(fit_test PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
