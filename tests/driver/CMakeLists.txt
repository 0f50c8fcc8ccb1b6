# driver_test: the pipeline (compiler/driver) as a whole: stage order, every stage's dump, the
# scene overrides, the degree choosers through the degree stage, the instrumentation.
polyc_add_test(driver_test SOURCES driver_test.cpp LIBS polyc_driver)
target_compile_definitions(driver_test PRIVATE POLYC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
