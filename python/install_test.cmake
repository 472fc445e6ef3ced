# The Python package as `cmake --install` puts it: installed into a scratch prefix, imported from
# there (not from the build tree) and used once. -DBUILD_DIR -DPREFIX -DSITE (the package's
# directory, relative to the prefix) -DPYTHON -DDATA
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${err}")
endif()
foreach(f __init__.py __init__.pyi py.typed)
  if(NOT EXISTS "${PREFIX}/${SITE}/resection/${f}")
    message(FATAL_ERROR "the install has no ${SITE}/resection/${f}")
  endif()
endforeach()
execute_process(COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${PREFIX}/${SITE}"
    "${PYTHON}" -c "import resection, sys; p = resection.read(sys.argv[1])[0]; r = resection.solve(p); assert resection.__file__.startswith(sys.argv[2]), resection.__file__; assert r.usable and abs(r.eop.X0 - 2429.34841) < 1e-3, r; print(r.eop)"
    "${DATA}" "${PREFIX}"
  WORKING_DIRECTORY "${PREFIX}"  # not the build tree, whose resection/ would be imported
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the installed package does not work: ${out}${err}")
endif()
message(STATUS "ok: ${out}")
