# Paths tests: ghost enumeration and counts, shared vs direct expansion, polynomial vs exact trace
# of image and ghost paths (convergence with degree), transmittance vs an independent Fresnel
# product, the passes (pruning, culling, degree selection).
polyc_add_test(paths_test SOURCES light_paths_test.cpp entrance_test.cpp expand_test.cpp transmittance_test.cpp
               passes_test.cpp curved_stop_test.cpp validity_test.cpp LIBS polyc_paths polyc_passes polyc_driver)
target_compile_definitions(paths_test PRIVATE POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses")
