add_executable(bench_camera bench_camera.cpp)
target_link_libraries(bench_camera PRIVATE polyc_camera polyc_frontend polyc_warnings)
target_include_directories(bench_camera PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_camera PRIVATE POLYC_LENS_DIR="${PROJECT_SOURCE_DIR}/lenses")

add_executable(bench_camera_wide camera_wide.cpp)
target_link_libraries(bench_camera_wide PRIVATE polyc_camera polyc_frontend polyc_fit polyc_warnings)
target_include_directories(bench_camera_wide PRIVATE ${PROJECT_SOURCE_DIR})
