# The Python module `resection` (pybind11, numpy): built when Python 3 with its headers, numpy
# and pybind11 are found (Debian: python3-dev python3-numpy pybind11-dev), into
# <build>/python/resection, where the tests (pytest, under ctest) import it from.
# Without an interpreter given (-DPython3_EXECUTABLE=...), the system's /usr/bin/python3 is
# preferred where it exists: the one Debian's numpy and pybind11 belong to.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "resection: without the Python module (needs python3-dev, python3-numpy, "
                 "pybind11-dev)")
  return()
endif()
message(STATUS "resection: the Python module for ${Python3_EXECUTABLE} (${Python3_VERSION})")

set(_package_dir "${PROJECT_BINARY_DIR}/python/resection")
pybind11_add_module(resection_python MODULE src/module.cpp)
target_link_libraries(resection_python PRIVATE resection::resection)
set_target_properties(resection_python PROPERTIES
  OUTPUT_NAME _resection
  LIBRARY_OUTPUT_DIRECTORY "${_package_dir}")
resection_warnings(resection_python)
# The package's Python files beside the module, copied again whenever they change.
set(_copies "")
foreach(_file __init__.py __init__.pyi py.typed)
  add_custom_command(OUTPUT "${_package_dir}/${_file}"
    COMMAND "${CMAKE_COMMAND}" -E copy "${CMAKE_CURRENT_SOURCE_DIR}/resection/${_file}"
      "${_package_dir}/${_file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/resection/${_file}")
  list(APPEND _copies "${_package_dir}/${_file}")
endforeach()
add_custom_target(resection_python_files ALL DEPENDS ${_copies})
add_dependencies(resection_python resection_python_files)

if(RESECTION_BUILD_TESTS)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest"
    RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest)
    message(STATUS "resection: the Python tests need pytest (python3-pytest)")
  else()
    add_test(NAME "python: pytest"
      COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
        "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    set_tests_properties("python: pytest" PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RESECTION_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  endif()
endif()

if(RESECTION_INSTALL)
  # Where this interpreter finds packages under the install prefix (site_dir.py), unless
  # RESECTION_PYTHON_INSTALL_DIR says otherwise.
  execute_process(COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/site_dir.py"
    "${CMAKE_INSTALL_PREFIX}" OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
  # relative to the prefix where it lies under it, so that `cmake --install --prefix` moves it
  string(FIND "${_site}/" "${CMAKE_INSTALL_PREFIX}/" _at)
  if(_at EQUAL 0)
    file(RELATIVE_PATH _site "${CMAKE_INSTALL_PREFIX}" "${_site}")
  endif()
  set(RESECTION_PYTHON_INSTALL_DIR "${_site}" CACHE PATH
    "Where cmake --install puts the Python package resection (relative: to the prefix)")
  install(TARGETS resection_python LIBRARY DESTINATION "${RESECTION_PYTHON_INSTALL_DIR}/resection")
  install(FILES resection/__init__.py resection/__init__.pyi resection/py.typed
    DESTINATION "${RESECTION_PYTHON_INSTALL_DIR}/resection")
endif()

# (only where the package's directory is relative to the prefix: an absolute one would be
# written by the test, whatever its prefix)
if(RESECTION_INSTALL AND RESECTION_BUILD_TESTS AND NOT IS_ABSOLUTE "${RESECTION_PYTHON_INSTALL_DIR}")
  add_test(NAME "python: cmake --install"
    COMMAND "${CMAKE_COMMAND}" -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_test -DSITE=${RESECTION_PYTHON_INSTALL_DIR}
      -DPYTHON=${Python3_EXECUTABLE} -DDATA=${PROJECT_SOURCE_DIR}/data/exercise.txt
      -P "${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake")
endif()
