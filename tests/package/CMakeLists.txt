# The package as users see it: a consumer project built against a staged install
# (find_package) and through add_subdirectory.
add_test(NAME "package: find_package and add_subdirectory"
  COMMAND ${CMAKE_COMMAND}
    -DRESECTION_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DRESECTION_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCXX=${CMAKE_CXX_COMPILER}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DDATA=${PROJECT_SOURCE_DIR}/data/exercise.txt
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
# COST: the longest test (about a minute) starts first, so that it overlaps the others under
# `ctest -j`.
set_tests_properties("package: find_package and add_subdirectory" PROPERTIES TIMEOUT 300
  COST 1000)
