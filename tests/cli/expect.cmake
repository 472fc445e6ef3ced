# Runs one resect command and checks its exit code and output.
#   -DCMD="exe|arg|..."   the command, '|' between its words
#   -DEXIT=N              the expected exit code (a regex: "0|1")
#   -DSTDOUT=regex        optional, must match standard output
#   -DSTDERR=regex        optional, must match standard error
#   -DSTDERR_NOT=regex    optional, must not match standard error
#   -DSTDOUT_NOT=regex    optional, must not match standard output
#   -DINPUT=file          optional, fed to standard input
#   -DOUTFILE=file        optional, a file the command writes (removed first) ...
#   -DOUTFILE_MATCH=regex ... whose contents must match
#   -DKEPT=file           optional, a file written "kept" first that the command must not touch
string(REPLACE "|" ";" CMD "${CMD}")
if(DEFINED OUTFILE)
  file(REMOVE "${OUTFILE}")
endif()
if(DEFINED KEPT)
  file(WRITE "${KEPT}" "kept\n")
endif()
if(DEFINED INPUT)
  execute_process(COMMAND ${CMD} INPUT_FILE "${INPUT}" RESULT_VARIABLE rc
    OUTPUT_VARIABLE out ERROR_VARIABLE err)
else()
  execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
endif()
if(NOT "${rc}" MATCHES "^(${EXIT})$")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXIT}\n--- stdout:\n${out}\n--- stderr:\n${err}")
endif()
if(DEFINED STDOUT AND NOT out MATCHES "${STDOUT}")
  message(FATAL_ERROR "stdout does not match '${STDOUT}':\n${out}\n--- stderr:\n${err}")
endif()
if(DEFINED STDERR AND NOT err MATCHES "${STDERR}")
  message(FATAL_ERROR "stderr does not match '${STDERR}':\n${err}")
endif()
if(DEFINED STDOUT_NOT AND out MATCHES "${STDOUT_NOT}")
  message(FATAL_ERROR "stdout matches '${STDOUT_NOT}':\n${out}")
endif()
if(DEFINED STDERR_NOT AND err MATCHES "${STDERR_NOT}")
  message(FATAL_ERROR "stderr matches '${STDERR_NOT}':\n${err}")
endif()
if(DEFINED OUTFILE)
  if(NOT EXISTS "${OUTFILE}")
    message(FATAL_ERROR "${OUTFILE} was not written")
  endif()
  file(READ "${OUTFILE}" written)
  if(NOT written MATCHES "${OUTFILE_MATCH}")
    message(FATAL_ERROR "${OUTFILE} does not match '${OUTFILE_MATCH}':\n${written}")
  endif()
endif()
if(DEFINED KEPT)
  file(READ "${KEPT}" kept)
  if(NOT kept STREQUAL "kept\n")
    message(FATAL_ERROR "${KEPT} was overwritten:\n${kept}")
  endif()
endif()
message(STATUS "ok: exit ${rc}")
