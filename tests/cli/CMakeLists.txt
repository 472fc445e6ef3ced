# The resect CLI on the files in data/ and tests/cli/bad/: output and exit codes.
set(_expect "${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake")
set(_data "${PROJECT_SOURCE_DIR}/data")
set(_bad "${CMAKE_CURRENT_SOURCE_DIR}/bad")

# resection_cli_test(NAME EXIT code [STDOUT regex] [STDERR regex] [INPUT file] ARGS args...)
function(resection_cli_test name)
  cmake_parse_arguments(T "" "EXIT;STDOUT;STDERR;INPUT" "ARGS" ${ARGN})
  # The command travels as one argument with '|' between its words (a ';' would split it).
  string(REPLACE ";" "|" args "${T_ARGS}")
  set(defs "-DCMD=$<TARGET_FILE:resect>|${args}" "-DEXIT=${T_EXIT}")
  if(DEFINED T_STDOUT)
    list(APPEND defs "-DSTDOUT=${T_STDOUT}")
  endif()
  if(DEFINED T_STDERR)
    list(APPEND defs "-DSTDERR=${T_STDERR}")
  endif()
  if(DEFINED T_INPUT)
    list(APPEND defs "-DINPUT=${T_INPUT}")
  endif()
  add_test(NAME "cli: ${name}" COMMAND ${CMAKE_COMMAND} ${defs} -P "${_expect}")
endfunction()

# The seed's exercise: the adjusted EOP with its precision (values of the 40-digit reference).
resection_cli_test(exercise EXIT 0 ARGS "${_data}/exercise.txt"
  STDOUT "converged after [0-9]+ iterations.*X0 = +2429\\.3484 m +± +10\\.6189 m.*κ  = +30\\.0802019° = +30° 04′ 48\\.73″.*σ̂0² = vᵀPv / r = 0\\.557436.*X0 +1\\.0000 .* 0\\.9909 .*\n  4 +-14\\.876 +86\\.594 +-0\\.6765")
resection_cli_test(exercise_json EXIT 0 ARGS --json "${_data}/exercise.txt"
  STDOUT "\"status\": \"converged\".*\"eop\": {[^}]*\"X0\": 2429\\.3484[0-9]*.*\"sigma0_squared\": 0\\.55743[0-9]*,.*\"redundancy\": 8,")
resection_cli_test(decimal_comma EXIT 0 ARGS "${_data}/exercise_comma.txt"
  STDOUT "X0 = +2429\\.3484 m")
resection_cli_test(utm EXIT 0 ARGS "${_data}/exercise_utm.txt"
  STDOUT "X0 = +502429\\.3484 m +± +10\\.6189 m.*Y0 = +7004225\\.8649 m")
resection_cli_test(stdin EXIT 0 ARGS - INPUT "${_data}/exercise.txt" STDOUT "Input: <stdin>")
resection_cli_test(collinear EXIT 1 ARGS "${_data}/collinear.txt"
  STDERR "collinear_points: the ground points are collinear")
resection_cli_test(collinear_json EXIT 1 ARGS --json "${_data}/collinear.txt"
  STDOUT "\"status\": \"collinear_points\".*\"usable\": false.*\"eop\": null")
resection_cli_test(max_iterations EXIT 1 ARGS --max-iterations 1 "${_data}/exercise.txt"
  STDERR "max_iterations: did not converge in 1 iterations")
resection_cli_test(tolerances EXIT 0 ARGS --tol-position 0.01 --tol-angle 1e-6 "${_data}/exercise.txt"
  STDOUT "<= 0\\.01 m and .*<= 1e-06°")
resection_cli_test(help EXIT 0 ARGS --help STDOUT "Usage:.*--json.*Examples:")
resection_cli_test(version EXIT 0 ARGS --version STDOUT "resect ${PROJECT_VERSION}")

# Bad input: exit 2 and FILE:LINE: what is wrong.
resection_cli_test(missing_f EXIT 2 ARGS "${_bad}/missing_f.txt" STDERR "missing_f\\.txt:5: .*`f VALUE`")
resection_cli_test(misspelt EXIT 2 ARGS "${_bad}/misspelt.txt" STDERR "misspelt\\.txt:2: .*did you mean `sigma`")
resection_cli_test(duplicate_id EXIT 2 ARGS "${_bad}/duplicate_id.txt"
  STDERR "duplicate_id\\.txt:6: point id `2` is used twice: first on line 4, again on line 6")
resection_cli_test(nan_value EXIT 2 ARGS "${_bad}/nan_value.txt" STDERR "nan_value\\.txt:4: value 2 of point 2, `nan`")
resection_cli_test(two_points EXIT 2 ARGS "${_bad}/two_points.txt" STDERR "two_points\\.txt:4: only 2 points")
resection_cli_test(empty EXIT 2 ARGS "${_bad}/empty.txt" STDERR "empty\\.txt:1: the file is empty")
resection_cli_test(binary EXIT 2 ARGS "${_bad}/binary.bin" STDERR "binary\\.bin:[0-9]+: ")
resection_cli_test(bad_option EXIT 2 ARGS --no-such-option "${_data}/exercise.txt")
resection_cli_test(bad_option_value EXIT 2 ARGS --max-iterations abc "${_data}/exercise.txt")
resection_cli_test(no_file_argument EXIT 2 ARGS)
# A file that cannot be read: exit 3.
resection_cli_test(unreadable EXIT 3 ARGS "${_data}/no_such_file.txt" STDERR "no_such_file\\.txt: cannot open")
resection_cli_test(directory EXIT 3 ARGS "${_data}" STDERR "is a directory")
