cmake_minimum_required(VERSION 3.16...3.28)

# Top level when no project() ran before this one (add_subdirectory leaves tests, CLI and install off).
if(NOT DEFINED PROJECT_NAME)
  set(RESECTION_TOP_LEVEL ON)
else()
  set(RESECTION_TOP_LEVEL OFF)
endif()

# The version has one source: include/resection/version.hpp.
file(READ "${CMAKE_CURRENT_LIST_DIR}/include/resection/version.hpp" _resection_version_hpp)
foreach(_part MAJOR MINOR PATCH)
  string(REGEX MATCH "#define RESECTION_VERSION_${_part} ([0-9]+)" _m "${_resection_version_hpp}")
  set(_resection_version_${_part} "${CMAKE_MATCH_1}")
endforeach()

project(resection
  VERSION ${_resection_version_MAJOR}.${_resection_version_MINOR}.${_resection_version_PATCH}
  DESCRIPTION "Photogrammetric space resection by the parametric method, with its precision"
  LANGUAGES CXX)

option(RESECTION_BUILD_CLI "Build the resect command-line tool" ${RESECTION_TOP_LEVEL})
option(RESECTION_BUILD_TESTS "Build the tests" ${RESECTION_TOP_LEVEL})
option(RESECTION_BUILD_BENCH "Build the benchmark programs" ${RESECTION_TOP_LEVEL})
option(RESECTION_BENCH_PEERS "Benchmark against OpenCV and Ceres when they are found" ON)
option(RESECTION_INSTALL "Generate the install target" ${RESECTION_TOP_LEVEL})

if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()

add_library(resection INTERFACE)
add_library(resection::resection ALIAS resection)
target_include_directories(resection INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(resection INTERFACE Eigen3::Eigen)
target_compile_features(resection INTERFACE cxx_std_17)

# Warnings for the project's own executables only (never for the library's users).
function(resection_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  elseif(MSVC)
    target_compile_options(${target} PRIVATE /W4)
  endif()
endfunction()

# Extra compile options of the test programs' own sources and of resect's, after the build
# type's. The asan preset sets -O0: it halves the instrumented build, and the library code the
# tests spend their time in is compiled with the build type's flags in resection_instantiations.
set(RESECTION_TEST_COMPILE_OPTIONS "" CACHE STRING
  "Compile options of the tests' and resect's own sources (a list), after the build type's")
function(resection_test_options target)
  target_compile_options(${target} PRIVATE ${RESECTION_TEST_COMPILE_OPTIONS})
endfunction()

# The library's heaviest templates instantiated once for the project's own programs (see
# src/instantiations/instantiations.hpp); linking this target force-includes its header.
if(RESECTION_BUILD_CLI OR RESECTION_BUILD_TESTS)
  add_library(resection_instantiations STATIC src/instantiations/instantiations.cpp)
  target_link_libraries(resection_instantiations PUBLIC resection::resection)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(resection_instantiations INTERFACE
      -include "${CMAKE_CURRENT_SOURCE_DIR}/src/instantiations/instantiations.hpp")
  endif()
  resection_warnings(resection_instantiations)
endif()

if(RESECTION_BUILD_CLI)
  add_subdirectory(src/cli)
endif()

if(RESECTION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RESECTION_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(RESECTION_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(RESECTION_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/resection")
  install(TARGETS resection EXPORT resectionTargets)
  install(DIRECTORY include/resection DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(EXPORT resectionTargets NAMESPACE resection:: DESTINATION "${RESECTION_CMAKE_DIR}")
  configure_package_config_file(cmake/resectionConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/resectionConfig.cmake"
    INSTALL_DESTINATION "${RESECTION_CMAKE_DIR}")
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/resectionConfigVersion.cmake"
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/resectionConfig.cmake"
                "${CMAKE_CURRENT_BINARY_DIR}/resectionConfigVersion.cmake"
          DESTINATION "${RESECTION_CMAKE_DIR}")
endif()
