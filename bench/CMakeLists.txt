add_executable(resection-bench bench_solve.cpp)
target_link_libraries(resection-bench PRIVATE resection::resection)
target_include_directories(resection-bench PRIVATE "${PROJECT_SOURCE_DIR}/tests")
resection_warnings(resection-bench)
