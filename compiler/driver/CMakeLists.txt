# polyc_driver: the one compiler pipeline (driver.h), its text dumps (report.h) and the back-end
# stages (lower.h). Every command-line tool, benchmark and embedding host starts here.
add_library(polyc_driver STATIC driver.cpp report.cpp lower.cpp)
target_include_directories(polyc_driver PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_driver PUBLIC polyc_frontend polyc_paths polyc_passes polyc_fit polyc_codegen
                      PRIVATE $<BUILD_INTERFACE:polyc_warnings>)
