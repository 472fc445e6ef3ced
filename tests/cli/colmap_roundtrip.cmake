# --colmap and --export-colmap (issue 25): the synthetic model of data/colmap_model (stored poses
# moved from the truth by up to 5 cm and 0.2°) is resected with --snooping and written back with
# the adjusted poses; resected again, that model's stored poses are the least-squares optimum, so
# every usable photo must come back within 1e-9 of the scene (15 m) of its stored centre and
# 1e-9 rad (5.7e-8°) of its rotation. Also: the export is in the format read (text), and keeps
# the cameras and points as they were.
# -DRESECT=... -DMODEL=data/colmap_model -DOUT=<scratch dir>
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${RESECT}" --snooping --colmap "${MODEL}" --export-colmap "${OUT}/once"
  RESULT_VARIABLE rc1 OUTPUT_QUIET ERROR_VARIABLE err1)
if(NOT rc1 EQUAL 1 OR NOT err1 MATCHES "1 of 5 photos are not usable and keep the stored pose")
  message(FATAL_ERROR "first run: exit ${rc1} (expected 1: photo 5 has 2 matches)\n${err1}")
endif()
foreach(f cameras.txt images.txt points3D.txt)
  if(NOT EXISTS "${OUT}/once/${f}")
    message(FATAL_ERROR "--export-colmap wrote no ${f}")
  endif()
endforeach()
file(READ "${MODEL}/points3D.txt" p0)
file(READ "${OUT}/once/points3D.txt" p1)
string(REGEX MATCH "\n1 ([^ ]+) ([^ ]+) ([^ ]+)" m0 "${p0}")
set(x0 "${CMAKE_MATCH_1}")
string(REGEX MATCH "\n1 ([^ ]+) ([^ ]+) ([^ ]+)" m1 "${p1}")
if(NOT x0 EQUAL CMAKE_MATCH_1)
  message(FATAL_ERROR "point 1 moved in the export: ${x0} -> ${CMAKE_MATCH_1}")
endif()
execute_process(COMMAND "${RESECT}" --snooping --json --colmap "${OUT}/once"
  RESULT_VARIABLE rc2 OUTPUT_VARIABLE out2 ERROR_VARIABLE err2)
string(REGEX MATCHALL "\"difference\": *{\"position\": *[-0-9.e+]+, *\"rotation\": *[-0-9.e+]+"
       diffs "${out2}")
list(LENGTH diffs n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "expected the differences of 4 usable photos, found ${n}:\n${out2}\n${err2}")
endif()
foreach(d IN LISTS diffs)
  string(REGEX MATCH "\"position\": *([-0-9.e+]+), *\"rotation\": *([-0-9.e+]+)" _ "${d}")
  if(NOT CMAKE_MATCH_1 LESS 1.5e-8 OR NOT CMAKE_MATCH_2 LESS 5.7e-8)
    message(FATAL_ERROR "the optimum was not reproduced: ${d}")
  endif()
endforeach()
# An export directory that holds the other format (COLMAP and resect read .bin first) is refused:
# the model written would not be the one read back.
file(MAKE_DIRECTORY "${OUT}/stale")
file(WRITE "${OUT}/stale/cameras.bin" "")
execute_process(COMMAND "${RESECT}" --colmap "${MODEL}" --export-colmap "${OUT}/stale"
  RESULT_VARIABLE rc3 OUTPUT_QUIET ERROR_VARIABLE err3)
if(NOT rc3 EQUAL 2 OR NOT err3 MATCHES "cameras\\.bin is there: a model of the other format would be read"
   OR EXISTS "${OUT}/stale/images.txt")
  message(FATAL_ERROR "export beside a .bin model: exit ${rc3}\n${err3}")
endif()
message(STATUS "4 photos back within ${diffs}")
