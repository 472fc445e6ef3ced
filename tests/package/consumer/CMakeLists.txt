cmake_minimum_required(VERSION 3.16)
project(resection_consumer LANGUAGES CXX)

if(CONSUMER_MODE STREQUAL "add_subdirectory")
  add_subdirectory("${RESECTION_SOURCE_DIR}" resection)
  if(TARGET resect OR TARGET test_solve)
    message(FATAL_ERROR "add_subdirectory must not build resection's CLI or tests")
  endif()
else()
  find_package(resection 0.1 REQUIRED CONFIG)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE resection::resection)
