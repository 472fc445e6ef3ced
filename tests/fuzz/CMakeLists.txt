# libFuzzer targets (clang only): the reader on arbitrary bytes, solve() on what it accepts.
# Each runs a fixed number of inputs as a CTest test, from a seed corpus of data/, the CLI's bad
# files and the malformed-input corpus; new inputs it finds go to the build tree. Long runs: see
# the README ("Fuzzing").
set(RESECTION_FUZZ_RUNS 20000 CACHE STRING "inputs per fuzz target in its CTest test")
set(_seeds "${PROJECT_SOURCE_DIR}/data" "${PROJECT_SOURCE_DIR}/tests/cli/bad"
  "${PROJECT_SOURCE_DIR}/tests/malformed")
foreach(name reader solve)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  # header-only: the library code is instrumented for coverage with the target
  target_link_libraries(fuzz_${name} PRIVATE resection_header_only)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  resection_warnings(fuzz_${name})
  set(_corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus_${name}")
  file(MAKE_DIRECTORY "${_corpus}")
  add_test(NAME "fuzz: ${name}, ${RESECTION_FUZZ_RUNS} inputs"
    COMMAND fuzz_${name} -runs=${RESECTION_FUZZ_RUNS} -seed=1 -max_len=8192 -timeout=10
      -rss_limit_mb=2048 -print_final_stats=1 "${_corpus}" ${_seeds})
  # The longest tests of the asan run: started first, they overlap the others.
  set_tests_properties("fuzz: ${name}, ${RESECTION_FUZZ_RUNS} inputs" PROPERTIES COST 100)
endforeach()
