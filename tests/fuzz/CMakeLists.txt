# libFuzzer targets (clang only): the reader on arbitrary bytes, solve() on what it accepts, and
# (with the CLI) resect's option parsing and JSON/CSV/SVG writers on arbitrary options and names.
# Each runs a fixed number of inputs as a CTest test, from a seed corpus of data/, the CLI's bad
# files and the malformed-input corpus; new inputs it finds go to the build tree. Long runs: see
# the README ("Fuzzing").
set(RESECTION_FUZZ_RUNS 10000 CACHE STRING "inputs per fuzz target in its CTest test")
# Header-only, the library code is instrumented for libFuzzer's coverage with the target (the
# fuzz preset, for long runs); the asan preset's short CTest runs link the precompiled library
# instead (ASan and UBSan still in it), which halves their compile time.
option(RESECTION_FUZZ_HEADER_ONLY "Fuzz targets compile the library header-only" ON)
set(_seeds "${PROJECT_SOURCE_DIR}/data" "${PROJECT_SOURCE_DIR}/tests/cli/bad"
  "${PROJECT_SOURCE_DIR}/tests/malformed")
# The CLI's target compiles every CLI header a second time (its biggest translation unit under
# ASan): the asan preset of CI leaves it to the fuzz preset (RESECTION_FUZZ_CLI OFF), whose long
# runs it is for; the CLI's tests still run under the sanitizers there.
option(RESECTION_FUZZ_CLI "Build the CLI's fuzz target (with RESECTION_BUILD_CLI)" ON)
set(_targets reader solve)
if(RESECTION_BUILD_CLI AND RESECTION_FUZZ_CLI)
  list(APPEND _targets cli)
  find_package(CLI11 2 REQUIRED CONFIG)
  find_package(nlohmann_json 3 REQUIRED CONFIG)
endif()
foreach(name IN LISTS _targets)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  # header-only: the library code is instrumented for coverage with the target (not for the
  # CLI's writers, whose target links the precompiled library: a third of its compile time)
  if(name STREQUAL "cli" OR NOT RESECTION_FUZZ_HEADER_ONLY)
    target_link_libraries(fuzz_${name} PRIVATE resection::resection)
  else()
    target_link_libraries(fuzz_${name} PRIVATE resection_header_only)
  endif()
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  resection_warnings(fuzz_${name})
  set(_target_seeds ${_seeds})
  if(name STREQUAL "cli")  # inputs `ARGS \0 NAME \0 FILE`
    target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
    target_include_directories(fuzz_cli PRIVATE "${PROJECT_SOURCE_DIR}/src/cli")
    set(_target_seeds "${CMAKE_CURRENT_SOURCE_DIR}/cli_seeds")
  endif()
  set(_runs ${RESECTION_FUZZ_RUNS})
  if(name STREQUAL "cli")  # each input is solved and written three ways: a tenth as many
    math(EXPR _runs "${RESECTION_FUZZ_RUNS} / 10")
  endif()
  set(_corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus_${name}")
  file(MAKE_DIRECTORY "${_corpus}")
  add_test(NAME "fuzz: ${name}, ${_runs} inputs"
    COMMAND fuzz_${name} -runs=${_runs} -seed=1 -max_len=8192 -timeout=10
      -rss_limit_mb=2048 -print_final_stats=1 "${_corpus}" ${_target_seeds})
  # The longest tests of the asan run: started first, they overlap the others.
  set_tests_properties("fuzz: ${name}, ${_runs} inputs" PROPERTIES COST 100)
endforeach()
