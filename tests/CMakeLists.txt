find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(resection_catch_main STATIC support/catch_main.cpp)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # Catch2's runner needs no optimisation; unoptimised it builds in a fraction of the time.
  set_source_files_properties(support/catch_main.cpp PROPERTIES COMPILE_OPTIONS "-O0")
endif()
target_link_libraries(resection_catch_main PUBLIC Catch2::Catch2)
# The independent resection the tests check against, compiled once rather than in every test.
add_library(resection_test_reference STATIC support/reference_solver.cpp)
target_link_libraries(resection_test_reference PUBLIC Eigen3::Eigen)
resection_warnings(resection_test_reference)
resection_test_options(resection_test_reference)

# The CLI's two Catch2 programs (sources in cli/) are defined here, before the unit tests, and
# the unit tests largest first: ninja starts the translation units in this order, and the
# largest last left one core idle for 40 s at the end of the build.
if(RESECTION_BUILD_CLI)
  # The writers of the CLI (JSON points as text, names that are not UTF-8, CSV fields, options,
  # the steps).
  find_package(CLI11 2 REQUIRED CONFIG)
  find_package(nlohmann_json 3 REQUIRED CONFIG)
  add_executable(test_cli_reports cli/test_cli_reports.cpp)
  target_link_libraries(test_cli_reports PRIVATE resection::resection resection_catch_main
    CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_include_directories(test_cli_reports PRIVATE "${PROJECT_SOURCE_DIR}/src/cli")
  target_compile_definitions(test_cli_reports PRIVATE RESECTION_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  resection_warnings(test_cli_reports)
  resection_test_options(test_cli_reports)
  catch_discover_tests(test_cli_reports TEST_PREFIX "cli reports: ")
  # The text layer of the CLI (catalogue, decimal comma, angle units, XML escaping).
  add_executable(test_cli_text cli/test_cli_text.cpp)
  target_link_libraries(test_cli_text PRIVATE resection::resection resection_catch_main)
  target_include_directories(test_cli_text PRIVATE "${PROJECT_SOURCE_DIR}/src/cli")
  resection_warnings(test_cli_text)
  resection_test_options(test_cli_text)
  catch_discover_tests(test_cli_text TEST_PREFIX "cli text: ")
endif()

set(RESECTION_UNIT_TESTS camera_model camera_models colmap gauss_newton collinearity closed_form quality solve
  reliability io kernels rotation outliers precision statistics point_arrays refraction)
if(RESECTION_HEADER_ONLY_TESTS)
  list(PREPEND RESECTION_UNIT_TESTS no_malloc solve_float)
endif()
# Tests that spend seconds in Monte-Carlo loops: compiled without RESECTION_TEST_COMPILE_OPTIONS,
# since the linker may keep their copies of the library's inline code (Eigen's, the collinearity
# function's) for the whole program.
set(RESECTION_LONG_RUNNING_TESTS reliability closed_form)
foreach(name IN LISTS RESECTION_UNIT_TESTS)
  add_executable(test_${name} test_${name}.cpp)
  if(name STREQUAL "no_malloc")  # it compiles the library with EIGEN_RUNTIME_NO_MALLOC
    target_link_libraries(test_${name} PRIVATE resection_header_only resection_catch_main)
  else()
    target_link_libraries(test_${name} PRIVATE resection::resection resection_catch_main)
  endif()
  target_link_libraries(test_${name} PRIVATE resection_test_reference)
  target_include_directories(test_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_${name} PRIVATE
    RESECTION_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  resection_warnings(test_${name})
  if(NOT name IN_LIST RESECTION_LONG_RUNNING_TESTS)
    resection_test_options(test_${name})
  endif()
  catch_discover_tests(test_${name} TEST_PREFIX "${name}: ")
endforeach()

# resection::geodesy (PROJ) against PROJ's tools (cs2cs, cct: proj-bin) and the textbooks.
find_program(RESECTION_CS2CS cs2cs)
if(TARGET resection::geodesy AND RESECTION_CS2CS)
  add_executable(test_geodesy test_geodesy.cpp)
  target_link_libraries(test_geodesy PRIVATE resection::geodesy resection_catch_main)
  target_include_directories(test_geodesy PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  resection_warnings(test_geodesy)
  resection_test_options(test_geodesy)
  catch_discover_tests(test_geodesy TEST_PREFIX "geodesy: ")
elseif(TARGET resection::geodesy)
  message(WARNING "resection: cs2cs not found (proj-bin): the geodesy tests are not built")
endif()

if(RESECTION_BUILD_CLI)
  add_subdirectory(cli)
endif()

# Fuzz targets, when the compiler has libFuzzer (clang: the asan and fuzz presets).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
  check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] RESECTION_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(RESECTION_HAVE_LIBFUZZER)
    add_subdirectory(fuzz)
  endif()
endif()

if(RESECTION_INSTALL)
  add_subdirectory(package)
endif()

# The README's example program, run as a test, with the library as configured (precompiled in
# the presets). Header-only, a user's file that reads and solves is built by the package test
# through add_subdirectory (tests/package), and the library by test_no_malloc and
# test_solve_float: a header-only build of this file as well cost 35 s of the build's CPU.
add_executable(example_readme example_readme.cpp)
target_link_libraries(example_readme PRIVATE resection::resection)
resection_warnings(example_readme)
resection_test_options(example_readme)
add_test(NAME "example: README library program" COMMAND example_readme)
set_tests_properties("example: README library program" PROPERTIES
  PASS_REGULAR_EXPRESSION "X0 = 2429\\.348 m ± 10\\.619 m, kappa = 30\\.080202 deg")
add_test(NAME "example: README shows example_readme.cpp"
  COMMAND ${CMAKE_COMMAND} "-DREADME=${PROJECT_SOURCE_DIR}/README.md"
    "-DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/example_readme.cpp"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cmake")
