# Configures, builds and runs the consumer project in one MODE: find_package (against a staged
# install of the resection build, made here) or add_subdirectory (of the source tree).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
if(MODE STREQUAL "find_package")
  run(${CMAKE_COMMAND} --install "${RESECTION_BUILD_DIR}" --prefix "${WORK_DIR}/stage")
  if(NOT EXISTS "${WORK_DIR}/stage/share/cmake/resection/resectionConfig.cmake")
    message(FATAL_ERROR "no resectionConfig.cmake in the staged install")
  endif()
  if(NOT EXISTS "${WORK_DIR}/stage/share/cmake/resection/resectionConfigVersion.cmake")
    message(FATAL_ERROR "no resectionConfigVersion.cmake in the staged install")
  endif()
  # The documentation the man page names (share/doc/resection), the licence with it.
  foreach(doc README.md LICENSE CHANGELOG.md docs/file-format.md docs/model.md docs/cli.md
              examples/exercise.txt)
    if(NOT EXISTS "${WORK_DIR}/stage/share/doc/resection/${doc}")
      message(FATAL_ERROR "no share/doc/resection/${doc} in the staged install")
    endif()
  endforeach()
endif()

foreach(mode ${MODE})
  set(b "${WORK_DIR}/${mode}")
  run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${b}" -G "${GENERATOR}"
      -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=  # no optimisation: the quickest build
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/stage
      -DCONSUMER_MODE=${mode} -DRESECTION_SOURCE_DIR=${RESECTION_SOURCE_DIR})
  run(${CMAKE_COMMAND} --build "${b}")
  run("${b}/consumer" "${DATA}")
  if(NOT last_output MATCHES "converged X0=2429\\.348")
    message(FATAL_ERROR "${mode}: unexpected consumer output: ${last_output}")
  endif()
  message(STATUS "${mode}: ${last_output}")
  if(GEODESY)  # resection was built with resection::geodesy: the consumer must have it too
    run("${b}/consumer_geodesy")
    message(STATUS "${mode}: ${last_output}")
  endif()
endforeach()
