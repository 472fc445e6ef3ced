# The package as users see it: a consumer project built against a staged install
# (find_package) and through add_subdirectory.
# Two tests, so that under `ctest -j` they build in parallel; COST: the longest tests (about 40 s
# each) start first and overlap the others.
if(TARGET resection::geodesy)
  set(_geodesy ON)
else()
  set(_geodesy OFF)
endif()
foreach(mode find_package add_subdirectory)
  add_test(NAME "package: ${mode}"
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DRESECTION_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DRESECTION_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work_${mode}
      -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DCXX=${CMAKE_CXX_COMPILER}
      -DGENERATOR=${CMAKE_GENERATOR}
      -DDATA=${PROJECT_SOURCE_DIR}/data/exercise.txt
      -DGEODESY=${_geodesy}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
  set_tests_properties("package: ${mode}" PROPERTIES TIMEOUT 300 COST 1000)
endforeach()
