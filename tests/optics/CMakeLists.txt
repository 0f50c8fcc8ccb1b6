# Optics core tests: tracer vs independent reference and analytic cases, Table 1, tessar paraxial
# data, polynomial vs exact accuracy and convergence slope, Newton asphere, construction kit; and
# the bundled lenses against the frontend's paraxial trace (needs the frontend and paths stage).
polyc_add_test(optics_test
  SOURCES trace_test.cpp table1_test.cpp paraxial_test.cpp accuracy_test.cpp asphere_test.cpp
          construction_kit_test.cpp bundled_lenses_test.cpp
          stability_test.cpp intersection_test.cpp
  LIBS polyc_optics polyc_paths polyc_frontend)
target_compile_definitions(optics_test PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The generator of docs/accuracy.md's tables (not a test: prints markdown).
add_executable(optics_accuracy_report accuracy_report.cpp)
target_link_libraries(optics_accuracy_report PRIVATE polyc_optics polyc_frontend polyc_warnings)
target_include_directories(optics_accuracy_report PRIVATE ${PROJECT_SOURCE_DIR})
