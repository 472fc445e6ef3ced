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
option(RESECTION_BUILD_PYTHON
  "Build the Python module when Python 3, numpy and pybind11 are found" ${RESECTION_TOP_LEVEL})
# The tests that exist to compile the library header-only (the README example built that way,
# the heap-allocation count, which needs the library compiled with EIGEN_RUNTIME_NO_MALLOC, and
# solve() for float).
# The asan preset leaves them out: the sanitizers check the same code through the precompiled
# library, and CI builds them once, in the release preset.
option(RESECTION_HEADER_ONLY_TESTS "Build the tests that compile the library header-only" ON)

if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()
find_package(Threads REQUIRED)

# Header-only (the default), or precompiled: the double pipeline compiled once into a static
# library behind the same target, its headers only declaring it (include/resection/config.hpp).
option(RESECTION_PRECOMPILED
  "Compile the double-precision pipeline once into the resection library" OFF)
set(RESECTION_SOURCES src/resection/solve.cpp src/resection/quality.cpp
  src/resection/batch.cpp src/resection/io.cpp src/resection/kernels_avx2.cpp)
if(RESECTION_PRECOMPILED)
  add_library(resection STATIC ${RESECTION_SOURCES})
  target_compile_definitions(resection PUBLIC RESECTION_PRECOMPILED)
  set_target_properties(resection PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set(_resection_scope PUBLIC)
else()
  add_library(resection INTERFACE)
  set(_resection_scope INTERFACE)
endif()
add_library(resection::resection ALIAS resection)
target_include_directories(resection ${_resection_scope}
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(resection ${_resection_scope} Eigen3::Eigen Threads::Threads)
target_compile_features(resection ${_resection_scope} cxx_std_17)

# resection::geodesy: ground control in a coordinate reference system, through PROJ
# (include/resection/geodesy.hpp). Optional: the core library does not need PROJ; without it
# resect refuses a `crs` line.
option(RESECTION_WITH_PROJ "Build resection::geodesy (CRS support) when PROJ >= 8.1 is found" ON)
set(RESECTION_HAVE_PROJ OFF)
if(RESECTION_WITH_PROJ)
  find_package(PROJ CONFIG QUIET)
  if(PROJ_FOUND AND PROJ_VERSION VERSION_GREATER_EQUAL 8.1)
    set(RESECTION_HAVE_PROJ ON)
  elseif(PROJ_FOUND)
    message(STATUS "resection: PROJ ${PROJ_VERSION} is older than 8.1: no resection::geodesy")
  else()
    message(STATUS "resection: PROJ not found (libproj-dev): no resection::geodesy, no `crs`")
  endif()
endif()
if(RESECTION_HAVE_PROJ)
  add_library(resection_geodesy INTERFACE)
  add_library(resection::geodesy ALIAS resection_geodesy)
  set_target_properties(resection_geodesy PROPERTIES EXPORT_NAME geodesy)
  target_link_libraries(resection_geodesy INTERFACE resection PROJ::proj)
  target_compile_definitions(resection_geodesy INTERFACE RESECTION_HAVE_GEODESY)
endif()

# Warnings for the project's own executables only (never for the library's users).
function(resection_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  elseif(MSVC)
    target_compile_options(${target} PRIVATE /W4)
  endif()
endfunction()

# Extra compile options of the test programs' own sources, and of resect's, after the build
# type's. The library code the tests spend their time in is compiled with the build type's flags
# in the precompiled library, so the tests' own code needs little optimisation: the release
# preset sets -O1 for the tests (it cuts their compile by a fifth) and leaves resect at -O3; the
# asan preset sets -O0 for both (it halves the instrumented build).
set(RESECTION_TEST_COMPILE_OPTIONS "" CACHE STRING
  "Compile options of the tests' own sources (a list), after the build type's")
set(RESECTION_CLI_COMPILE_OPTIONS "" CACHE STRING
  "Compile options of resect's own sources (a list), after the build type's")
function(resection_test_options target)
  target_compile_options(${target} PRIVATE ${RESECTION_TEST_COMPILE_OPTIONS})
endfunction()

# The header-only library for the project's own programs that need it whatever
# RESECTION_PRECOMPILED says (the fuzz targets, the test that counts heap allocations, the
# README example built both ways).
if(RESECTION_BUILD_TESTS)
  add_library(resection_header_only INTERFACE)
  target_include_directories(resection_header_only INTERFACE
    "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_link_libraries(resection_header_only INTERFACE Eigen3::Eigen Threads::Threads)
  target_compile_features(resection_header_only INTERFACE cxx_std_17)
endif()
if(RESECTION_PRECOMPILED)
  resection_warnings(resection)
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

# After the tests: its pytest run is registered with them.
if(RESECTION_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(RESECTION_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(RESECTION_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/resection")
  install(TARGETS resection EXPORT resectionTargets
    ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  if(RESECTION_HAVE_PROJ)
    install(TARGETS resection_geodesy EXPORT resectionTargets)
  endif()
  install(DIRECTORY include/resection DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(EXPORT resectionTargets NAMESPACE resection:: DESTINATION "${RESECTION_CMAKE_DIR}")
  configure_package_config_file(cmake/resectionConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/resectionConfig.cmake"
    INSTALL_DESTINATION "${RESECTION_CMAKE_DIR}")
  # Header-only, the package suits any architecture; precompiled, only the one it was built for.
  if(RESECTION_PRECOMPILED)
    set(_resection_arch "")
  else()
    set(_resection_arch ARCH_INDEPENDENT)
  endif()
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/resectionConfigVersion.cmake"
    COMPATIBILITY SameMajorVersion ${_resection_arch})
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/resectionConfig.cmake"
                "${CMAKE_CURRENT_BINARY_DIR}/resectionConfigVersion.cmake"
          DESTINATION "${RESECTION_CMAKE_DIR}")
  # The documentation (share/doc/resection): what the man page refers to, and the licence.
  install(FILES README.md LICENSE CHANGELOG.md DESTINATION "${CMAKE_INSTALL_DOCDIR}")
  install(DIRECTORY docs/ DESTINATION "${CMAKE_INSTALL_DOCDIR}/docs")
  install(FILES data/exercise.txt data/exercise_noapprox.txt data/flight.txt
          DESTINATION "${CMAKE_INSTALL_DOCDIR}/examples")
endif()
