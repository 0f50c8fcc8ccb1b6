polyc_add_test(numerics_test
  SOURCES conditioning_test.cpp domain_edge_test.cpp geometry_extremes_test.cpp error_bound_test.cpp
  LIBS polyc_driver polyc_paths polyc_optics polyc_frontend polyc_poly)
target_compile_definitions(numerics_test PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
