# The resect CLI on the files in data/ and tests/cli/bad/: output and exit codes.
set(_expect "${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake")
set(_data "${PROJECT_SOURCE_DIR}/data")
set(_bad "${CMAKE_CURRENT_SOURCE_DIR}/bad")

# resection_cli_test(NAME EXIT code [STDOUT regex] [STDOUT_NOT regex] [STDERR regex]
#                    [STDERR_NOT regex] [INPUT file] [OUTFILE file OUTFILE_MATCH regex]
#                    [KEPT file] [ENV var=value] ARGS args...)  (expect.cmake says what each does)
function(resection_cli_test name)
  cmake_parse_arguments(T "" "EXIT;STDOUT;STDOUT_NOT;STDERR;STDERR_NOT;INPUT;OUTFILE;OUTFILE_MATCH;KEPT;ENV"
    "ARGS" ${ARGN})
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
  if(DEFINED T_STDERR_NOT)
    list(APPEND defs "-DSTDERR_NOT=${T_STDERR_NOT}")
  endif()
  if(DEFINED T_STDOUT_NOT)
    list(APPEND defs "-DSTDOUT_NOT=${T_STDOUT_NOT}")
  endif()
  if(DEFINED T_OUTFILE)
    list(APPEND defs "-DOUTFILE=${T_OUTFILE}" "-DOUTFILE_MATCH=${T_OUTFILE_MATCH}")
  endif()
  if(DEFINED T_KEPT)
    list(APPEND defs "-DKEPT=${T_KEPT}")
  endif()
  add_test(NAME "cli: ${name}" COMMAND ${CMAKE_COMMAND} ${defs} -P "${_expect}")
  if(DEFINED T_ENV)
    set_tests_properties("cli: ${name}" PROPERTIES ENVIRONMENT "${T_ENV}")
  endif()
endfunction()

# The seven-point exercise: the adjusted EOP with its precision (values of the 40-digit reference).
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
  STDERR "max_iterations: did not converge in 1 iteration; the last correction")
resection_cli_test(tolerances EXIT 0 ARGS --tol-position 0.01 --tol-angle 1e-6 "${_data}/exercise.txt"
  STDOUT "<= 0\\.01 m and .*<= 1e-06°")
# A tolerance so large that the first correction "converges", wherever it left the estimate:
# refused (at most 1 m, 0.01°).
resection_cli_test(tolerance_position_too_large EXIT 2 ARGS --tol-position 5 "${_data}/exercise.txt"
  STDERR "--tol-position: a number > 0 and at most 1 m is required, not 5")
resection_cli_test(tolerance_position_zero EXIT 2 ARGS --tol-position 0 "${_data}/exercise.txt"
  STDERR "--tol-position: a number > 0 and at most 1 m is required, not 0")
resection_cli_test(tolerance_angle_too_large EXIT 2 ARGS --tol-angle 1e300 "${_data}/exercise.txt"
  STDERR "--tol-angle: a number > 0 and at most 0\\.01 degrees is required, not 1e300")
resection_cli_test(help EXIT 0 ARGS --help STDOUT "Usage:.*--json.*Examples:")
resection_cli_test(version EXIT 0 ARGS --version STDOUT "resect ${PROJECT_VERSION}")

# Quality control (issue 3): the global test, r, w, MDB, snooping and robust estimation.
resection_cli_test(quality EXIT 0 ARGS "${_data}/exercise.txt"
  STDOUT "global test: vᵀPv/σ0² = 4\\.4595, χ²\\(8\\) bounds at α = 0\\.05: \\[2\\.180, 17\\.535\\]: passed.*\n  1 +0\\.747 +0\\.627 +0\\.281 +-0\\.158 +1\\.9129 +2\\.0877.*\n  4 +0\\.647 +0\\.505 +-2\\.103 .*largest \\|w\\| is 2\\.103 \\(point 4, x\\).*high correlation ρ\\(X0, phi\\) = 0\\.9909")
resection_cli_test(quality_json EXIT 0 ARGS --json "${_data}/exercise.txt"
  STDOUT "\"global_test\": {\n +\"statistic\": 4\\.4594[0-9]*,\n +\"dof\": 8,\n +\"lower\": 2\\.179[0-9]*,\n +\"upper\": 17\\.534[0-9]*,\n +\"alpha\": 0\\.05,\n +\"passed\": true.*\"rejected\": \\[\\].*\"id\": \"1\".*\"r_x\": 0\\.7466[0-9]*,\n +\"r_y\": 0\\.6268[0-9]*,\n +\"w_x\": 0\\.2807[0-9]*,\n +\"w_y\": -0\\.1578[0-9]*,.*\"mdb_x\": 1\\.912[0-9]*,\n +\"mdb_y\": 2\\.087[0-9]*")
resection_cli_test(quality_json_fields EXIT 0 ARGS --json "${_data}/exercise.txt"
  STDOUT "\"test\": {\n +\"statistic\": \"w\",\n +\"critical\": 3\\.2905[0-9]*,\n +\"alpha0\": 0\\.001,\n +\"beta\": 0\\.8,\n +\"delta0\": 4\\.1321[0-9]*\n.*\"high_correlations\": \\[\n +{\n +\"parameters\": \\[\n +\"X0\",\n +\"phi\"\n +\\],\n +\"rho\": 0\\.9909[0-9]*,\n +\"why\": \"in a near-vertical image.*\"id\": \"1\",.*\"used\": true,.*\"tau_x\": 0\\.3760[0-9]*,.*\"external_x\": {\n +\"X0\": [-0-9.e]+,.*\"external_max\": [0-9.]+,\n +\"flagged\": false")
resection_cli_test(global_test_fails EXIT 0 ARGS "${_data}/exercise_blunder.txt"
  STDOUT "^[^\n]*\n\nWARNING: the global test fails: vᵀPv/σ0² = 58\\.[0-9]+ is outside.*\n  3 .*<- beyond critical.*try --snooping or --robust")
resection_cli_test(snooping EXIT 0 ARGS --snooping "${_data}/exercise_blunder.txt"
  STDOUT "6 after data snooping.*  3 +removed: v = .*Data snooping: removed 1 point.*removed point 3: w_x = -7\\.42")
resection_cli_test(snooping_json EXIT 0 ARGS --json --snooping "${_data}/exercise_blunder.txt"
  STDOUT "\"rejected\": \\[\n +{\n +\"id\": \"3\",\n +\"coordinate\": \"x\",\n +\"w\": -7\\.42[0-9]*.*\"id\": \"3\".*\"used\": false")
resection_cli_test(robust_danish EXIT 0 ARGS --robust danish "${_data}/exercise_blunder.txt"
  STDOUT "weight.*  3 +removed: .* 0\\.000\n.*danish weights, [0-9]+ weighted adjustments: rejected 1 point.*rejected point 3: w_x = -8\\.")
resection_cli_test(robust_huber_json EXIT 0 ARGS --json --robust huber "${_data}/exercise_blunder.txt"
  STDOUT "\"method\": \"robust_huber\".*\"rejected\": \\[\n +{\n +\"id\": \"3\".*\"id\": \"1\".*\"weight\": 1\\.0.*\"id\": \"3\".*\"weight\": 0\\.[0-9]+")
resection_cli_test(tau EXIT 0 ARGS --tau "${_data}/exercise.txt" STDOUT "Pope's τ-test of every observation: critical value 2\\.541")
# Without `sigma` (issue 23): no global test against the σ = 1 mm that unit weights imply, the
# τ-test (its critical value for r = 8 as with --tau), no warning; JSON says why. With the
# blunder, data snooping (τ) and robust estimation (scaled by the median |v|) still find point 3.
set(_cli "${CMAKE_CURRENT_SOURCE_DIR}")
resection_cli_test(no_sigma EXIT 0 ARGS "${_cli}/exercise_no_sigma.txt"
  STDOUT "global test: not made: no a-priori σ was given.*Pope's τ-test of every observation: critical value 2\\.541"
  STDOUT_NOT "WARNING|FAILED|passed")
resection_cli_test(no_sigma_json EXIT 0 ARGS --json "${_cli}/exercise_no_sigma.txt"
  STDOUT "\"relative_precision\": true.*\"global_test\": {\n +\"statistic\": null,.*\"passed\": null,\n +\"defined\": false,\n +\"relative\": true\n.*\"test\": {\n +\"statistic\": \"tau\"")
resection_cli_test(no_sigma_snooping EXIT 0 ARGS --snooping --max-removed-share 0.3
  "${_cli}/blunder_no_sigma.txt" STDOUT "global test: not made.*removed point 3")
# Gross ground blunders (tests/cli/screening): from the consensus, found or refused.
set(_scr "${CMAKE_CURRENT_SOURCE_DIR}/screening")
foreach(mode "--snooping" "--robust|danish" "--robust|huber")
  string(REGEX REPLACE "[-|]+" "_" _m "${mode}")
  string(REPLACE "|" ";" _args "${mode}")
  resection_cli_test(ground_blunder_no_sigma${_m} EXIT 1
    ARGS ${_args} "${_scr}/ground_blunder_no_sigma.txt"
    STDOUT "Status: screening_failed: .* stopped: it would remove [0-9]+ of 9 points")
endforeach()
resection_cli_test(ground_blunder_huber EXIT 1 ARGS --robust huber "${_scr}/ground_blunder_huber.txt"
  STDOUT "Status: screening_failed: robust estimation stopped: it would remove [0-9] of 7 points, more than the 1")
resection_cli_test(ground_blunder_danish EXIT 0 ARGS --robust danish "${_scr}/ground_blunder_huber.txt"
  STDOUT "X0 = +-338\\.02[0-9]+ m.*from the consensus of the closed-form start .*rejected 1 point.*rejected point P2: ")
resection_cli_test(ground_blunder_snooping EXIT 0 ARGS --snooping "${_scr}/ground_blunder_huber.txt"
  STDOUT "X0 = +-338\\.02[0-9]+ m.*removed point P2")
# A plain fit far worse than sigma says is no answer (poor_fit, exit 1), in every output format:
# a systematic error (swapped columns), or gross blunders (the points outside the consensus).
resection_cli_test(poor_fit_systematic EXIT 1 ARGS "${_scr}/facade_swapped_en.txt"
  STDOUT "Status: poor_fit: converged, but vᵀPv = [0-9.]+ is more than 4 times the 99\\.9 % bound χ²\\(26\\).*agrees with [0-9] of 16 points: a systematic error, not blunders.*NOT USABLE.*X0 =")
resection_cli_test(poor_fit_blunder EXIT 1 ARGS "${_scr}/ground_blunder_huber.txt"
  STDOUT "Status: poor_fit: .*agrees with 6 of 7 points \\(outside it: P2\\), and those fit their own adjustment more than 3 times better \\(RMS\\) than this one: gross blunders")
resection_cli_test(poor_fit_sigma_optimistic EXIT 1 ARGS "${_scr}/sigma_optimistic.txt"
  STDOUT "Status: poor_fit: .*\\(σ̂0 = 2\\.[0-9]+\\); the best pose .*those fit their own adjustment about as badly: an error common to every point — σ too small")
resection_cli_test(poor_fit_no_sigma EXIT 1 ARGS "${_scr}/blunder_20mm_no_sigma.txt"
  STDOUT "Status: poor_fit: converged, but dragged away: .*agrees with 11 of 12 points \\(outside it: P1\\)")
resection_cli_test(poor_fit_no_sigma_snooping EXIT 0 ARGS --snooping "${_scr}/blunder_20mm_no_sigma.txt"
  STDOUT "X0 = +138[0-9]\\.[0-9]+ m.*removed point P1")
# Without sigma no test can call a fit poor, but no photo is measured so badly that the photo
# residuals are a quarter of its size: f in cm is poor_fit, and no screening makes it an answer.
resection_cli_test(poor_fit_f_in_cm_no_sigma EXIT 1 ARGS "${_scr}/f_in_cm_no_sigma.txt"
  STDOUT "Status: poor_fit: converged, but the photo residuals' scale \\(no σ given: σ̂0 of the unit weights\\) [0-9.]+ mm is [0-9]+ % of the photo's extent .*: no photo is measured that poorly; the best pose.*a systematic error .*NOT USABLE")
# A pixel file without sigma has unit weights of 1 px: its residuals' scale is σ̂0 px, not mm.
resection_cli_test(pixels_no_sigma EXIT 0 ARGS "${_scr}/pixels_no_sigma.txt"
  STDOUT "Status: converged after [0-9]+ iterations")
resection_cli_test(poor_fit_f_in_cm_no_sigma_snooping EXIT 1 ARGS --snooping
  "${_scr}/f_in_cm_no_sigma.txt"
  STDERR "screening_failed: the final adjustment of 12 points converged, but the photo residuals. scale .*a systematic error, not blunders")
# The JSON says how each point was removed: by the w-test, or (a 20 mm blunder without sigma,
# which drags the first fit) by the closed-form consensus, the screening started again from it.
resection_cli_test(rejected_by_test_json EXIT 0 ARGS --json --snooping "${_data}/exercise_blunder.txt"
  STDOUT "\"from_consensus\": false,.*\"id\": \"3\",\n +\"coordinate\": \"x\",\n +\"w\": -[0-9.]+,\n +\"by\": \"test\",\n +\"statistic\": \"w\"")
resection_cli_test(rejected_by_consensus_json EXIT 0 ARGS --json --snooping
  "${_scr}/blunder_20mm_no_sigma.txt"
  STDOUT "\"from_consensus\": true,.*\"id\": \"P1\",.*\"by\": \"consensus\",\n +\"statistic\": \"v/sigma\"")
# A screening reports where it started (its later rounds start from the previous round).
resection_cli_test(snooping_true_start EXIT 0 ARGS --snooping "${_scr}/blunder_20mm_no_sigma.txt"
  STDOUT "approximation                 closed-form start \\(P3P \\+ RANSAC\\), none given")
resection_cli_test(snooping_true_start_json EXIT 0 ARGS --json --snooping
  "${_scr}/blunder_20mm_no_sigma.txt"
  STDOUT "\"approximation\": null,\n *\"approximation_source\": \"closed_form\"")
resection_cli_test(poor_fit_json EXIT 1 ARGS --json --csv "${CMAKE_CURRENT_BINARY_DIR}/poor_fit.csv"
  --plot "${CMAKE_CURRENT_BINARY_DIR}/poor_fit.svg" "${_scr}/facade_swapped_en.txt"
  STDOUT "\"status\": \"poor_fit\",.*\"usable\": false,.*\"eop\": {.*\"points\": \\[.*\"vx\": -?[0-9].*\"w_x\": null.*\\]\n}\n")
# Its residuals show why: in the text report too, under the warning not to use the numbers.
resection_cli_test(poor_fit_residuals EXIT 1 ARGS "${_scr}/ground_blunder_huber.txt"
  STDOUT "NOT USABLE.*Residuals v = F\\(Xa\\) − Lb.*\n  P2 +-2\\.540 +-15\\.871 +-?[0-9]+\\.[0-9][0-9][0-9][0-9] ")
# screening_failed in every output format (the JSON, CSV and plot writers once crashed on it).
resection_cli_test(snooping_limit_json EXIT 1 ARGS --json --snooping "${_cli}/blunder_no_sigma.txt"
  STDOUT "\"status\": \"screening_failed\".*\"usable\": false")
resection_cli_test(snooping_limit_csv EXIT 1 ARGS --csv ${CMAKE_CURRENT_BINARY_DIR}/limit.csv
  --snooping "${_cli}/blunder_no_sigma.txt" STDERR "screening_failed")
# The same screening within the default limit (one point of seven) stops at the second removal.
resection_cli_test(snooping_limit EXIT 1 ARGS --snooping "${_cli}/blunder_no_sigma.txt"
  STDERR "screening_failed: data snooping stopped: it would remove 2 of 7 points, more than the 1 it may")
# Without sigma robust estimation takes the residuals' scale from their median, which seven
# points cannot give: refused, with the advice to give sigma or use snooping.
resection_cli_test(no_sigma_robust EXIT 1 ARGS --robust danish "${_cli}/blunder_no_sigma.txt"
  STDERR "screening_failed: robust estimation without an a-priori σ takes the scale of the residuals from their median .*needs at least 8 points; there are 7: give `sigma`.*--snooping")
# C22 of the self-calibration, which data snooping removes, is rejected by robust estimation
# too and stays rejected: its re-admission test counts the interior parameters' correlations
# (with the pose's 6×6 covariance alone it passed, and the plain adjustment flagged it).
resection_cli_test(robust_selfcal EXIT 0 ARGS --robust danish "${_data}/selfcal_pixels.txt"
  STDOUT "rejected 1 point.*rejected point C22: w_x = ")
resection_cli_test(snooping_selfcal EXIT 0 ARGS --snooping "${_data}/selfcal_pixels.txt"
  STDOUT "removed point C22: w_x = ")
resection_cli_test(robust_bad_function EXIT 2 ARGS --robust tukey "${_data}/exercise.txt")
resection_cli_test(snooping_and_robust EXIT 2 ARGS --snooping --robust huber "${_data}/exercise.txt")
resection_cli_test(bad_alpha EXIT 2 ARGS --alpha 2 "${_data}/exercise.txt")

# No approximations needed (issue 4): closed-form start, fallback, three points, diagnostics.
resection_cli_test(noapprox EXIT 0 ARGS "${_data}/exercise_noapprox.txt"
  STDOUT "approximation +closed-form start \\(P3P \\+ RANSAC\\), none given.*X0 = +2429\\.3484 m +± +10\\.6189 m.*κ  = +30\\.0802019°")
resection_cli_test(noapprox_json EXIT 0 ARGS --json "${_data}/exercise_noapprox.txt"
  STDOUT "\"approximation\": null,\n +\"approximation_source\": \"closed_form\",\n +\"start\": {.*\"eop\": {\n +\"X0\": 2429\\.3484.*\"alternatives\": \\[\\]")
resection_cli_test(kappa180 EXIT 0 ARGS "${_data}/exercise_kappa180.txt"
  STDOUT "closed-form start, after the given one failed.*Note: the adjustment from the given approximation .*the closed-form start was used instead.*X0 = +2429\\.3484 m")
resection_cli_test(kappa180_json EXIT 0 ARGS --json "${_data}/exercise_kappa180.txt"
  STDOUT "\"approximation\": {[^}]*\"kappa\": 210\\.0[0-9]*[^}]*},\n +\"approximation_source\": \"closed_form_after_given_failed\"")
resection_cli_test(three_points_json EXIT 0 ARGS --json "${_data}/three_points.txt"
  STDOUT "\"sigma0_squared\": null.*\"covariance\": null.*\"alternatives\": \\[\n +{\n +\"eop\": {\n +\"X0\": [0-9.]+,.*\"vtpv\": [0-9.e-]+\n +}.*\"notes\": \\[\n +\"1 other exact solution")
# σ = 1e-9 mm (the smallest the reader takes): the same orientation; σ̂0² = 0.557436·(0.4/1e-9)²
# = 8.91898e16, written with significant digits (as %.6f it had 24 digits). Such a fit is no
# answer (poor_fit, exit 1), and the message gives σ̂0. (At that σ points 3 and 4 are blunders:
# without point 4 the exercise's vᵀPv falls from 4.46 to 0.037.)
resection_cli_test(sigma_tiny EXIT 1 ARGS "${_cli}/sigma_tiny.txt"
  STDOUT "Status: poor_fit: .*\\(σ̂0 = 2\\.99e\\+08\\).*X0 = +2429\\.3484 m.*σ̂0² = vᵀPv / r = 8\\.91898e\\+16 \\(σ̂0 = 2\\.98647e\\+08\\)")
# `allow wide_angle` switches the field-of-view check off (the file is then adjusted, badly).
resection_cli_test(wide_angle_allowed EXIT "0|1" ARGS "${_cli}/wide_angle_allowed.txt"
  STDERR_NOT "field of view")
# Zero redundancy: the global test is not made, so it neither passed nor failed.
resection_cli_test(three_points_json_global EXIT 0 ARGS --json "${_data}/three_points.txt"
  STDOUT "\"global_test\": {[^}]*\"passed\": null,\n +\"defined\": false")
# E and N swapped: the mirror pose (below the points, looking up) is not an answer; a file that
# means it says `allow upward_view`.
resection_cli_test(swapped_en EXIT 1 ARGS "${CMAKE_CURRENT_SOURCE_DIR}/swapped_en.txt"
  STDOUT "NOT USABLE \\(see the status\\).*\n  Z0 = +-[0-9.]+ m"
  STDERR "camera_below_control: the adjustment converged to a camera [0-9.]+ m below the lowest control point, looking up.*E and N swapped")
resection_cli_test(swapped_en_snooping EXIT 1 ARGS --snooping "${CMAKE_CURRENT_SOURCE_DIR}/swapped_en.txt"
  STDERR "camera_below_control")
resection_cli_test(swapped_en_allowed EXIT 0 ARGS "${CMAKE_CURRENT_SOURCE_DIR}/swapped_en_allowed.txt"
  STDOUT "Status: converged")
resection_cli_test(allow_unknown EXIT 2 ARGS "${CMAKE_CURRENT_SOURCE_DIR}/allow_unknown.txt"
  STDERR "allow_unknown\\.txt:2: `allow`: unknown check `fish_eye` \\(known: upward_view wide_angle narrow_angle any_pixel_size outside_image\\)")
# Zero redundancy: the a-priori precision (σ is given), no ± nan, no tests, no correlation notes.
resection_cli_test(three_points_untested EXIT 0 ARGS "${_data}/three_points.txt"
  STDOUT "\\(± a-priori standard deviation σ0²·N⁻¹: without redundancy the data cannot show their own precision\\)\n  X0 = +[0-9.]+ m +± +[0-9]+\\.[0-9]+ m\n.*X0 \\[m\\] +- +[0-9.]+\n.*no redundancy \\(r = 0\\): the data cannot show their own precision, nor a blunder; nothing is tested"
  STDOUT_NOT "nan|high correlation|w-test")
resection_cli_test(three_points_no_sigma_snooping EXIT 0 ARGS --snooping
  "${CMAKE_CURRENT_SOURCE_DIR}/three_points_no_sigma.txt"
  STDOUT "Data snooping: nothing can be tested \\(no redundancy\\): nothing removed" STDOUT_NOT "nan")
resection_cli_test(three_points_no_sigma EXIT 0 ARGS "${CMAKE_CURRENT_SOURCE_DIR}/three_points_no_sigma.txt"
  STDOUT "no redundancy and no sigma: no standard deviation can be given\\)\n  X0 = +[0-9.]+ m +± -\n"
  STDOUT_NOT "nan|high correlation")
# A converged adjustment that is not usable shows its numbers, under a heading that says so.
resection_cli_test(danger_cylinder_numbers EXIT 1 ARGS "${_data}/danger_cylinder.txt"
  STDOUT "Status: ill_conditioned: .*NOT USABLE \\(see the status\\).*\n  X0 = +[0-9.]+ m")
resection_cli_test(danger_cylinder_json EXIT 1 ARGS --json "${_data}/danger_cylinder.txt"
  STDOUT "\"status\": \"ill_conditioned\".*\"usable\": false.*\"eop\": {\n +\"X0\": [0-9.]+,.*\"last_iterate\": null")
resection_cli_test(danger_cylinder EXIT 1 ARGS "${_data}/danger_cylinder.txt"
  STDERR "ill_conditioned: .*condition number [0-9.]+e\\+[0-9]+\\): the camera is [0-9.]+ m from the danger cylinder through the three control points \\(.*radius 1000 m")
# The cause of a weak geometry, named from the numbers of each constructed scene
# (geometry/make_scenes.py): not the danger cylinder unless three points make one.
set(_geo "${CMAKE_CURRENT_SOURCE_DIR}/geometry")
resection_cli_test(hillside_from_foot EXIT 0 ARGS "${_geo}/hillside_from_foot.txt"
  STDOUT "Status: converged.*X0 = +-?0\\.[0-9]+ m.*Z0 = +1\\.[0-9]+ m")
resection_cli_test(weak_near_line EXIT 1 ARGS "${_geo}/near_line.txt"
  STDERR "ill_conditioned: .*: the control points lie nearly on a line \\(their width across it is 0\\.[0-9]+ % of their length"
  STDERR_NOT "danger")
resection_cli_test(weak_flat_oblique_selfcal EXIT 1 ARGS "${_geo}/flat_oblique_selfcal.txt"
  STDERR "undetermined_parameters: .*the control points are flat \\(relief 0 % .*homography")
resection_cli_test(weak_few_points_selfcal EXIT 1 ARGS "${_geo}/few_points_selfcal.txt"
  STDERR "undetermined_parameters: .*too few points for the self-calibration: 5 points leave a redundancy of 0 for 4 interior parameters")
resection_cli_test(weak_flat_square_on EXIT 1 ARGS "${_data}/flat_selfcal.txt"
  STDERR "undetermined_parameters: .*Z0 and f .*flat .*seen square-on \\(the optical axis 0\\.[0-9]+° from their normal\\)")
resection_cli_test(weak_narrow_bundle EXIT 1 ARGS "${_geo}/narrow_bundle.txt"
  STDERR "ill_conditioned: .*the rays to the control points lie within 0\\.0[0-9]+° of their mean direction \\(a narrow bundle\\)"
  STDERR_NOT "danger")
# The planar two-fold ambiguity: the mirror pose of the start's minimum adjusted and preferred
# when better (the optimum, X0 = 5043.4 m, from an independent solver), listed; a warning when
# an alternative cannot be told apart (found by the mirror or by the closed-form hypotheses);
# a note when `fix` keeps the mirror from being compared.
resection_cli_test(planar_mirror EXIT 0 ARGS "${_geo}/planar_mirror.txt"
  STDOUT "Note: planar ambiguity: .*fits better .*\n  X0 = +504[0-9]\\.[0-9]+ m .*alternative 1: X0 = 4755\\.[0-9]+ m"
  STDOUT_NOT "cannot tell")
resection_cli_test(planar_ambiguous EXIT 0 ARGS "${_geo}/planar_ambiguous.txt"
  STDOUT "WARNING: the data cannot tell the answer from an alternative \\(X0 = 5025\\.[0-9]+ m.*\n  X0 = +4999\\.[0-9]+ m .*alternative 1: X0 = 5025\\.[0-9]+ m")
resection_cli_test(planar_few_points EXIT 0 ARGS "${_geo}/planar_few_points.txt"
  STDOUT "WARNING: the data cannot tell the answer from an alternative \\(X0 = 4880\\.[0-9]+ m, Y0 = 5495\\.[0-9]+ m\\)")
resection_cli_test(planar_fixed EXIT 0 ARGS "${_geo}/planar_fixed.txt"
  STDOUT "Note: planar ambiguity not checked: .*some are fixed")
resection_cli_test(weak_gimbal_lock EXIT 1 ARGS "${_geo}/gimbal_lock.txt"
  STDERR "gimbal_lock: phi = 90\\.0+° .*Rotate the ground coordinates")
resection_cli_test(coincident EXIT 1 ARGS "${_data}/coincident.txt"
  STDERR "coincident_image_points: all photo points are at one place")
resection_cli_test(behind_camera EXIT 1 ARGS "${_data}/behind_camera.txt"
  STDERR "point_behind_camera: point H \\(line 18\\) is behind the camera")

# Bad input: exit 2 and FILE:LINE: what is wrong.
resection_cli_test(missing_f EXIT 2 ARGS "${_bad}/missing_f.txt" STDERR "missing_f\\.txt:5: .*`f VALUE`")
resection_cli_test(misspelt EXIT 2 ARGS "${_bad}/misspelt.txt" STDERR "misspelt\\.txt:2: .*did you mean `sigma`")
# --check: read and validate only.
resection_cli_test(check EXIT 0 ARGS --check "${_data}/exercise.txt"
  STDOUT "exercise\\.txt: 7 control points, 0 check points: ok")
resection_cli_test(check_bad EXIT 2 ARGS --check "${_bad}/duplicate_id.txt"
  STDERR "duplicate_id\\.txt:6: point id `2` is used twice")
resection_cli_test(duplicate_id EXIT 2 ARGS "${_bad}/duplicate_id.txt"
  STDERR "duplicate_id\\.txt:6: point id `2` is used twice: first on line 4, again on line 6")
resection_cli_test(nan_value EXIT 2 ARGS "${_bad}/nan_value.txt" STDERR "nan_value\\.txt:4: value 2 of point 2, `nan`")
# Some points with their own σ, others without and no `sigma`: they would get σ = 1 (issue 23).
resection_cli_test(sigma_some EXIT 2 ARGS "${_bad}/sigma_some.txt"
  STDERR "sigma_some\\.txt:10: point 7 has no σ of its own .*while point 1 \\(line 4\\) has one")
# Weighted ground points without `sigma`: the unit photo weights would weigh against them.
resection_cli_test(ground_no_sigma EXIT 2 ARGS "${_bad}/ground_no_sigma.txt"
  STDERR "ground_no_sigma\\.txt:7: the file gives weighted ground points .*point 1 first.* no `sigma`")
resection_cli_test(two_points EXIT 2 ARGS "${_bad}/two_points.txt" STDERR "two_points\\.txt:4: only 2 points")
resection_cli_test(empty EXIT 2 ARGS "${_bad}/empty.txt" STDERR "empty\\.txt:1: the file is empty")
resection_cli_test(binary EXIT 2 ARGS "${_bad}/binary.bin" STDERR "binary\\.bin:[0-9]+: ")
resection_cli_test(bad_option EXIT 2 ARGS --no-such-option "${_data}/exercise.txt")
resection_cli_test(bad_option_value EXIT 2 ARGS --max-iterations abc "${_data}/exercise.txt")
resection_cli_test(no_file_argument EXIT 2 ARGS)
# A file that cannot be read: exit 3.
resection_cli_test(unreadable EXIT 3 ARGS "${_data}/no_such_file.txt" STDERR "no_such_file\\.txt: cannot open")
resection_cli_test(directory EXIT 3 ARGS "${_data}" STDERR "is a directory")

# Issue 5: the camera and observation model.
resection_cli_test(ground EXIT 0 ARGS "${_data}/exercise_ground.txt"
  STDOUT "weighted ground control +7 point\\(s\\).*redundancy r = 8.*Weighted ground points.*\n  4 +1731\\.[0-9]+ +5061\\.[0-9]+")
resection_cli_test(ground_json EXIT 0 ARGS --json "${_data}/exercise_ground.txt"
  STDOUT "\"X_adjusted\": [0-9.]+,.*\"vX\": [-0-9.e]+,.*\"sZ\": 0\\.3[0-9]+")
resection_cli_test(check_points EXIT 0 ARGS "${_data}/exercise_check.txt"
  STDOUT "control points +6 .*Check points \\(not adjusted\\).*\n  7 +dx = .*RMS: x [0-9.]+ mm, y [0-9.]+ mm over 1 check point")
resection_cli_test(check_points_json EXIT 0 ARGS --json "${_data}/exercise_check.txt"
  STDOUT "\"check_points\": {[^}]*\"rms_x\": [0-9.]+,.*\"id\": \"7\",[^}]*\"dx\":.*\"use\": \"check\"")
resection_cli_test(prior EXIT 0 ARGS "${_data}/exercise_prior.txt"
  STDOUT "priors .*X0 = 2431\\.3 ± 5 m.*Priors: v = adjusted − prior.*test of the priors against the image data: T = [0-9.]+, χ²\\(6\\) bound 12\\.592: passed")
resection_cli_test(prior_json EXIT 0 ARGS --json "${_data}/exercise_prior.txt"
  STDOUT "\"prior_residuals\": {[^}]*\"X0\": -[0-9.]+,.*\"prior_test\": {[^}]*\"statistic\": [0-9.e-]+,[^}]*\"dof\": 6,")
resection_cli_test(selfcal_pixels EXIT 0 ARGS "${_data}/selfcal_pixels.txt"
  STDOUT "self-calibration of +f x0 y0 K1.*Adjusted interior orientation.*\n  f += +35\\.[12][0-9]+ +± .*Correlations of all adjusted parameters.*vx \\[px\\].*Check points.*RMS: x [0-9.]+ mm, y [0-9.]+ mm over 6 check point\\(s\\) \\([0-9.]+ px")
# A camera model of computer vision (COLMAP's OPENCV, data/camera_opencv.txt from
# tests/support/make_camera_pixels.py): the model echoed, the pose within 3σ of the generator's
# truth (X0 = 512310.4 ± 0.98 m, Z0 = 912.6 ± 0.23 m, kappa = 131° ± 0.014°), residuals in px.
resection_cli_test(camera_opencv EXIT 0 ARGS "${_data}/camera_opencv.txt"
  STDOUT "camera model +OPENCV 2850 2862 2003\\.2 1497\\.6 -0\\.28 0\\.11 0\\.0008 -0\\.0005 \\(COLMAP's pixels: the centre of the top-left pixel at \\(0\\.5, 0\\.5\\)\\).*Status: converged.*X0 = +5123(0[89]|1[0-3])\\.[0-9]+ m.*Z0 = +912\\.[0-9]+ m.*κ  = +131\\.0[0-4][0-9]+°.*vx \\[px\\] +vy \\[px\\]\n  G1 ")
resection_cli_test(camera_opencv_json EXIT 0 ARGS --json "${_data}/camera_opencv.txt"
  STDOUT "\"status\": \"converged\".*\"camera\": {\n +\"model\": \"OPENCV\",\n +\"params\": \\[\n +2850\\.0,.*\"pixel_centre_of_top_left\": \\[\n +0\\.5,")
# Self-calibration of a camera model's own parameters (data/camera_selfcal.txt from
# tests/support/make_camera_pixels.py --selfcal: a calibration field, truth OPENCV 2850 2862
# 2003.2 1497.6 -0.12 0.05 4e-4 -3e-4, 0.3 px of noise, a start without distortion): each
# parameter in the model's names and pixels within 4.5σ of the truth (σ: 0.36 0.36 0.57 0.43 px,
# 4.4e-4, 5.3e-4, 4.5e-5, 5.4e-5).
resection_cli_test(camera_selfcal EXIT 0 ARGS "${_data}/camera_selfcal.txt"
  STDOUT "self-calibration of +f x0 y0 fy/fx k1 k2 p1 p2\n.*Status: converged.*as the camera model OPENCV \\(± a-posteriori σ̂. px, the coefficients unitless\\)\n +fx += +28(48\\.[5-9]|49\\.|50\\.|51\\.[0-5])[0-9]* +± [0-9.]+\n +fy += +28(60\\.[5-9]|61\\.|62\\.|63\\.[0-5])[0-9]* +± [0-9.]+\n +cx += +200(0\\.[6-9]|[1-4]\\.|5\\.[0-7])[0-9]* +± [0-9.]+\n +cy += +149(5\\.[7-9]|[6-8]\\.|9\\.[0-4])[0-9]* +± [0-9.]+\n +k1 += +-0\\.1(1[89]|2[01])[0-9]* +± [0-9.e-]+\n +k2 += +0\\.0(4[7-9]|5[0-2])[0-9]* +± [0-9.e-]+\n +p1 += +0\\.000[2-5][0-9]* +± [0-9.e-]+\n +p2 += +-(0\\.000[1-5][0-9]*|[6-9][0-9.]*e-05) +± [0-9.e-]+\n  as the file writes it: camera OPENCV 28")
resection_cli_test(camera_selfcal_json EXIT 0 ARGS --json "${_data}/camera_selfcal.txt"
  STDOUT "\"iop\": {\n +\"f\": [0-9.]+,\n +\"x0\": [0-9.e-]+,\n +\"y0\": [0-9.e-]+,\n +\"fy/fx\": 1\\.00[0-9]+,\n +\"k1\": -0\\.1[0-9]+,\n +\"k2\": [0-9.e-]+,\n +\"p1\": [0-9.e-]+,\n +\"p2\": [0-9.e-]+\n +},.*\"parameters\": \\[[^]]*\"fy/fx\",\n +\"k1\",.*\"camera_adjusted\": \\[\n +28[45][0-9.]+,.*\"std_camera_adjusted\": \\[\n +0\\.[0-9]+,\n +0\\.[0-9]+,\n +0\\.[0-9]+,\n +0\\.[0-9]+,\n +0\\.000[0-9]+,\n +0\\.000[0-9]+,\n +[0-9.e-]+,\n +[0-9.e-]+\n +\\],.*\"folds\": false")
# COLMAP's FOV model self-calibrated (data/camera_fov.txt, make_camera_pixels.py --fov: truth
# FOV 2000 2010 2001.5 1499.25 0.9, 0.3 px): each parameter within 4.5σ of the truth (σ 0.26
# 0.26 0.66 0.51 px, 3.6e-4), its omega reported as fov_omega beside the attitude's.
resection_cli_test(camera_fov EXIT 0 ARGS "${_data}/camera_fov.txt"
  STDOUT "self-calibration of +f x0 y0 fy/fx fov_omega\n.*Status: converged.*\n +fx += +(1998\\.9|1999\\.|2000\\.|2001\\.0)[0-9]* +± [0-9.]+\n +fy += +(2008\\.9|2009\\.|2010\\.|2011\\.0)[0-9]* +± [0-9.]+\n +cx += +(1998\\.[5-9]|1999\\.|200[0-3]\\.|2004\\.[0-4])[0-9]* +± [0-9.]+\n +cy += +(1496\\.9|149[7-9]\\.|1500\\.|1501\\.[0-5])[0-9]* +± [0-9.]+\n +omega += +0\\.(898[4-9]|899|900|901[0-5])[0-9]* +± [0-9.e-]+\n")
# `estimate f` beside a model with fx and fy (tests/cli/camera_estimate_f.txt): their common
# scale, fy/fx held and shown so (2811.789474/2800); fy moves with fx and has a σ.
resection_cli_test(camera_estimate_f EXIT 0 ARGS "${_cli}/camera_estimate_f.txt"
  STDOUT "self-calibration of +f x0 y0\n.*  fy/fx = +1\\.0042105[0-9]*  held \\(`estimate f`: fx and fy scale together\\)\n.*\n +fx += +[0-9.]+  ± [0-9.]+\n +fy += +[0-9.]+  ± [0-9.]+\n +cx += +[0-9.]+  ± [0-9.]+\n +cy += +[0-9.]+  ± [0-9.]+\n +k1 += +-0\\.12  held\n")
resection_cli_test(camera_selfcal_opencv EXIT 0 ARGS --json "${_data}/camera_selfcal.txt"
  STDOUT "\"camera_adjusted_opencv\": {\n +\"K\": \\[\n +\\[\n +2850\\.[0-9]+,\n +0\\.0,\n +2004\\.38[0-9]+\n +\\],\n +\\[\n +0\\.0,\n +2862\\.[0-9]+,\n +1497\\.18[0-9]+\n +\\],.*\"dist\": \\[\n +-0\\.1200[0-9]+,\n +0\\.0497[0-9]+,")
# Without redundancy (7 points, 14 unknowns: tests/cli/camera_selfcal_r0.txt) the adjusted
# parameters are shown with their a-priori σ, labelled so, never as "held" or NaN.
resection_cli_test(camera_selfcal_r0 EXIT 0 ARGS "${_cli}/camera_selfcal_r0.txt"
  STDOUT "Adjusted interior orientation \\(± a-priori standard deviation σ0²·N⁻¹: without redundancy[^\n]*\n  f += +11\\.[0-9]+  ± 0\\.0[0-9]+ .*as the camera model OPENCV \\(± a-priori σ. px[^\n]*\n +fx += +28[0-9.]+  ± [0-9.]+\n"
  STDOUT_NOT "held|nan")
# A self-calibration whose camera model folds over inside the image (tests/cli/camera_fold.txt,
# tests/support/make_camera_pixels.py --fold: OPENCV_FISHEYE, θd(θ) peaks at 0.63 rad, 1190 px
# from the principal point, the points within 0.5 rad): warned, in the text and the JSON.
resection_cli_test(camera_fold EXIT 0 ARGS "${_cli}/camera_fold.txt"
  STDOUT "Status: converged.*WARNING: the camera model cannot be inverted at an image corner: its distortion folds over before it")
resection_cli_test(camera_fold_json EXIT 0 ARGS --json "${_cli}/camera_fold.txt"
  STDOUT "\"distortion_at_corner\": {\n +\"at\": \"image_corner\",\n +\"r\": null,\n +\"magnitude\": null,\n +\"magnitude_px\": null,\n +\"folds\": true")
resection_cli_test(camera_far_start EXIT 1 ARGS "${_cli}/camera_far_start.txt"
  STDERR "diverged: vᵀPv grew from [0-9.e+]+ to [0-9.e+]+ before the normal matrix became singular: the start \\(approx, and the interior orientation given\\) is probably too far")
# Pixel users see pixels: the file's σ = 0.3 px (0.3 × 0.006 = 0.0018 mm), ∇ in px beside mm,
# a removed point's misclosure in px, the plot's scale bar in px (0.002 mm / 0.006 = 0.333 px).
resection_cli_test(pixels_everywhere EXIT 0 ARGS --snooping --plot
  "${CMAKE_CURRENT_BINARY_DIR}/pixels.svg" "${_data}/selfcal_pixels.txt"
  STDOUT "σx = 0\\.300 px, σy = 0\\.300 px \\(0\\.00180 mm, 0\\.00180 mm; σ0 = 1\\).*∇x \\[mm\\]  ∇y \\[mm\\]  ext \\[σ\\]  ∇x \\[px\\]  ∇y \\[px\\]\n  C1 +[0-9.]+ +[0-9.]+ +[-0-9.]+ +[-0-9.]+ +0\\.00[0-9]+ +0\\.00[0-9]+ +[0-9.]+ +1\\.[0-9][0-9] +1\\.[0-9][0-9]\n.*removed: v = \\([-0-9.]+, [-0-9.]+\\) mm = \\([-0-9.]+, [-0-9.]+\\) px from the final orientation"
  OUTFILE "${CMAKE_CURRENT_BINARY_DIR}/pixels.svg" OUTFILE_MATCH "residual of 0\\.002 mm = 0\\.333333 px")
resection_cli_test(pixels_everywhere_json EXIT 0 ARGS --json --snooping "${_data}/selfcal_pixels.txt"
  STDOUT "\"id\": \"C1\",[^}]*\"col\": 3828\\.49[0-9]*,[^}]*\"mdb_x_px\": 1\\.29[0-9]*,.*\"id\": \"C22\",[^}]*\"used\": false,[^}]*\"vx_px\": 1\\.25[0-9]*,")
resection_cli_test(selfcal_pixels_json EXIT 0 ARGS --json "${_data}/selfcal_pixels.txt"
  STDOUT "\"iop\": {[^}]*\"f\": 35\\.[12][0-9]*,[^}]*\"K1\": [0-9.e-]+,.*\"std_iop\": {[^}]*\"f\": [0-9.e-]+,[^}]*\"K1\": [0-9.e-]+[^}]*}.*\"vx_px\": [-0-9.e]+,[^}]*\"vy_px\"")
resection_cli_test(selfcal_refused EXIT 1 ARGS "${_data}/flat_selfcal.txt"
  STDERR "undetermined_parameters: self-calibration refused: (Z0 and f|f and Z0) cannot be separated")
resection_cli_test(fix_no_approx EXIT 2 ARGS "${_bad}/fix_no_approx.txt"
  STDERR "fix_no_approx\\.txt:3: `fix` holds parameters at the approximation")
resection_cli_test(bad_use EXIT 2 ARGS "${_bad}/bad_use.txt"
  STDERR "bad_use\\.txt:5: point 2: `use` is `control`, `check` or `off`, not `maybe`")

# The malformed-input corpus (tests/malformed, written by its make_corpus.py): every error of the
# file format, each with exit code 2 and `FILE:LINE: message` naming the line it was put on.
# The sanitizer build leaves these message tests to the release build
# (RESECTION_MALFORMED_MESSAGE_TESTS OFF): its reader fuzz target runs every file of the corpus
# through the reader under ASan + UBSan, and the CLI's printing of a reader error is exercised
# by the other tests there.
option(RESECTION_MALFORMED_MESSAGE_TESTS "the message test of every malformed-corpus file" ON)
set(_malformed "${PROJECT_SOURCE_DIR}/tests/malformed")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_malformed}/MANIFEST")
set(_cases "")
if(RESECTION_MALFORMED_MESSAGE_TESTS)
  file(STRINGS "${_malformed}/MANIFEST" _cases REGEX "^[^#]")
endif()
foreach(_case IN LISTS _cases)
  string(REGEX MATCH "^([^ ]+) ([0-9]+) (.*)$" _m "${_case}")
  set(_name "${CMAKE_MATCH_1}")
  string(REPLACE "." "\\." _name_re "${_name}")
  resection_cli_test("malformed ${_name}" EXIT 2 ARGS "${_malformed}/${_name}"
    STDERR "^resect: [^\n]*/${_name_re}:${CMAKE_MATCH_2}: [^\n]*${CMAKE_MATCH_3}")
endforeach()

# resect simulate (issue 7): the predicted σ of X0 is the a-priori one of the exercise's answer,
# 10.6189 m / σ̂0 = 10.6189 / √0.557436 = 14.2227 m; the empirical one must agree within 4 %.
resection_cli_test(simulate EXIT 0 ARGS simulate --runs 4000 --seed 3 -j 2 "${_data}/exercise.txt"
  STDOUT "4000 noisy realisations \\(seed 3\\).*usable adjustments: 4000 of 4000.*\n  X0 +m +14\\.22[0-9]* +1[34]\\.[0-9]+ +(0\\.9[6-9]|1\\.0[0-4])[0-9]*.*mean σ̂0² = (0\\.9[5-9]|1\\.0[0-5])[0-9]* \\(expected 1; r = 8\\)")
resection_cli_test(simulate_bad EXIT 2 ARGS simulate "${_bad}/nan_value.txt"
  STDERR "nan_value\\.txt:4: ")
resection_cli_test(simulate_unusable EXIT 1 ARGS simulate "${_data}/collinear.txt"
  STDERR "not usable \\(collinear_points.*simulate takes its orientation as the truth")
resection_cli_test(simulate_runs EXIT 2 ARGS simulate --runs 1 "${_data}/exercise.txt"
  STDERR "--runs")
resection_cli_test(no_file EXIT 2 ARGS --json STDERR "FILE \\(or --colmap DIR\\) is required")

# Many images (issue 8): photo blocks, several files, -j, JSON Lines, a broken image among good
# ones. The numbers are the exercise's (40-digit reference); `east` is the exercise moved 1000 m east
# (X0 + 1000 m); `wide` has σ doubled, so σ̂0 halves (0.7466 / 2) and the EOP stay.
resection_cli_test(flight EXIT 0 ARGS "${_data}/flight.txt"
  STDOUT "^==== Image 1 of 3: [^\n]*flight\\.txt, photo exercise \\(line 10\\) ====\n\n.*X0 = +2429\\.3484 m +± +10\\.6189 m.*==== Image 3 of 3: [^\n]*photo east \\(line 31\\).*==== Summary: 3 images, 3 usable ====.*\n  exercise +converged +0\\.7466 +2429\\.3484 +4225\\.8649 +2800\\.5322 +0\\.200185 +-0\\.117975 +30\\.080202 +2\\.103 +-\n  blunder +converged +[0-9.]+ .* 7\\.42[0-9] +-\n  east +converged +0\\.7466 +3429\\.3484 +4225\\.8649 +2800\\.5322 +0\\.200185 +-0\\.117975 +30\\.080202 +2\\.103 +-\n$")
resection_cli_test(flight_json_lines EXIT 0 ARGS --json -j 2 "${_data}/flight.txt"
  STDOUT "^{\"schema_version\":2,\"file\":\"[^\n]*flight\\.txt\",\"image\":\"exercise\",\"units\":{[^}]*},\"status\":\"converged\"[^\n]*\"eop\":{\"X0\":2429\\.3484[^\n]*}\n{[^\n]*\"image\":\"blunder\"[^\n]*}\n{[^\n]*\"image\":\"east\"[^\n]*\"eop\":{\"X0\":3429\\.3484[^\n]*}\n$")
# One image has the same keys as each image of many: schema_version, file, image, units first.
resection_cli_test(json_one_shape EXIT 0 ARGS --json "${_data}/selfcal_pixels.txt"
  STDOUT "^{\n  \"schema_version\": 2,\n  \"file\": \"[^\n]*selfcal_pixels\\.txt\",\n  \"image\": null,\n  \"units\": {\n    \"ground\": \"m\",.*\"angles\": \"degrees\".*\"status\": \"converged\".*\"input\": {.*\"image\": {\n +\"width\": 6000\\.0,\n +\"height\": 4000\\.0,\n +\"pixel_size\": 0\\.006\n +},\n +\"sigma_px\": \\[\n +0\\.3")
# Self-calibration: each interior parameter tested against the value given (t against Student's
# t: t(58; 0.975) = 2.002, t(5; 0.975) = 2.571 from the tables), the distortion at the image corner
# (K1 = 8e-5 mm^-2 of the truth at the 21.6 mm half diagonal: 0.81 mm = 135 px of 6 µm), one
# correlation matrix, and a warning when the redundancy is below the number of unknowns.
resection_cli_test(selfcal_tests EXIT 0 ARGS "${_data}/selfcal_pixels.txt"
  STDOUT "critical value t\\(58; 1 − α/2\\) = 2\\.002 \\(α = 0\\.05\\)\n  f += +35\\.[0-9]+ +± [0-9.]+ +given 35 +t = +[0-9.]+  significant\n.*  K1 .* significant\n  distortion at the image corner \\(r = 21\\.[0-9]+ mm\\): \\|Δ\\| = 8[0-4][0-9]\\.[0-9] µm = 1[34][0-9]\\.[0-9]+ px\n")
resection_cli_test(selfcal_one_correlation_matrix EXIT 0 ARGS "${_data}/selfcal_pixels.txt"
  STDOUT_NOT "Correlation matrix")
resection_cli_test(selfcal_few_observations EXIT 0 ARGS "${_geo}/selfcal_six_points.txt"
  STDOUT "t\\(5; 1 − α/2\\) = 2\\.571.*given 100 +t = +-?[0-9.]+  not significant \\(could be held at p₀\\)\n  WARNING: the redundancy r = 5 is less than the u = 7 unknowns")
# resect simulate as a planning tool: a plan (columns id X Y Z, approx the planned pose) of the
# exercise's points with sigma 4 µm. Its predicted sigma are a hundredth of the exercise's a-priori
# ones (14.2228 m at 0.4 mm), its redundancy numbers those of the exercise's geometry (point 1:
# r_x = 0.747) and ∇x = δ0·σ/√r = 4.1321·0.004/√0.747 = 0.0191 mm. `resect PLAN` refuses it.
resection_cli_test(simulate_plan EXIT 0 ARGS simulate --runs 50 "${_data}/plan.txt"
  STDOUT "truth: the planned pose \\(`approx`\\).*X0     m +0\\.14222[0-9] .*Predicted reliability at the truth.*\n  1 +0\\.747 +0\\.627 +0\\.0191 ")
resection_cli_test(simulate_plan_json EXIT 0 ARGS simulate --json --runs 50 "${_data}/plan.txt"
  STDOUT "\"schema_version\": 2,.*\"mode\": \"simulate\",\n  \"status\": \"converged\",\n  \"usable\": true,\n  \"planned\": true,.*\"predicted_std\": {\n    \"X0\": 0\\.14222.*\"points\": \\[\n    {\n      \"id\": \"1\",.*\"mdb_x\": 0\\.0191")
# Without sigma the noise is the data's own: the predicted σ of X0 is then the plain run's
# a-posteriori one (10.6189 m for the exercise). A fit resect refuses is no truth; a plan needs
# sigma; an option simulate would ignore is refused.
resection_cli_test(simulate_no_sigma EXIT 0 ARGS simulate --runs 20 "${_cli}/exercise_no_sigma.txt"
  STDOUT "σx σy = 0\\.299 0\\.299 mm \\(no sigma given.*X0     m +10\\.6189")
resection_cli_test(simulate_poor_fit EXIT 1 ARGS simulate --runs 20 "${_scr}/facade_swapped_en.txt"
  STDERR "not usable \\(poor_fit")
resection_cli_test(simulate_plan_no_sigma EXIT 2 ARGS simulate "${_cli}/plan_no_sigma.txt"
  STDERR "a plan needs `sigma`")
resection_cli_test(simulate_unused_option EXIT 2 ARGS simulate --plot x.svg "${_data}/plan.txt"
  STDERR "simulate does not take --plot")
resection_cli_test(simulate_json_before EXIT 0 ARGS --json simulate --runs 20 "${_data}/exercise.txt"
  STDOUT "^{\n  \"schema_version\": 2,")
resection_cli_test(simulate_help EXIT 0 ARGS simulate --help
  STDOUT "Examples:\n  resect simulate data/exercise.txt.*a plan")
resection_cli_test(simulate_help_own EXIT 0 ARGS simulate --help STDOUT_NOT "resect --snooping FILE")
resection_cli_test(plan_refused EXIT 2 ARGS "${_data}/plan.txt"
  STDERR "plan\\.txt:[0-9]+: a plan: its point rows have no photo coordinates .*`resect simulate`")
resection_cli_test(plan_check EXIT 0 ARGS --check "${_data}/plan.txt" STDOUT "ok \\(a plan, for resect simulate\\)")
# A file of several images is simulated image by image: a flight plan of two photos (the first
# that of data/plan.txt: the same prediction), a heading each; JSON Lines, an image that
# cannot be simulated a line with its error, the others simulated, the worst exit code.
resection_cli_test(plan_check_images EXIT 0 ARGS --check "${_cli}/flight_plan.txt"
  STDOUT "photo first: 7 control points, 0 check points: ok \\(a plan, for resect simulate\\)\n[^\n]*photo second: 7 control points, 0 check points: ok \\(a plan")
resection_cli_test(simulate_images EXIT 0 ARGS simulate --runs 50 "${_cli}/flight_plan.txt"
  STDOUT "^==== Image 1 of 2: [^\n]*flight_plan\\.txt, photo first ====\n\nSimulation of [^\n]*photo first: 50 noisy.*\n  X0     m            0\\.142227 .*\n==== Image 2 of 2: [^\n]*photo second ====\n\nSimulation of [^\n]*photo second: 50 noisy.*  truth: the planned pose \\(`approx`\\), X0 Y0 Z0 = 2729\\.3500 ")
resection_cli_test(simulate_images_json EXIT 2 ARGS simulate --json --runs 20 "${_data}/flight_broken.txt"
  STDOUT "^{\"schema_version\":2,\"file\":\"[^\"]*flight_broken\\.txt\",\"image\":\"good\",[^\n]*\"mode\":\"simulate\"[^\n]*\n{\"schema_version\":2,\"file\":\"[^\"]*flight_broken\\.txt\",\"image\":\"broken\",\"mode\":\"simulate\",\"status\":\"invalid_input\",\"usable\":false,\"error\":\"[^\"]*flight_broken\\.txt:19: [^\n]*\n{[^\n]*\"image\":\"wide\",[^\n]*\"mode\":\"simulate\"[^\n]*\n$"
  STDERR "flight_broken\\.txt:19: a point row has 6 fields")
resection_cli_test(images_broken EXIT 2 ARGS -j 2 "${_data}/flight_broken.txt" "${_data}/exercise.txt"
  STDOUT "==== Summary: 4 images, 3 usable ====.*\n  good +converged +0\\.7466 +2429\\.3484 [^\n]*\n  broken +unreadable +[^\n]*flight_broken\\.txt:19: a point row has 6 fields[^\n]*\n  wide +converged +0\\.3733 +2429\\.3484 +4225\\.8649 +2800\\.5322 +0\\.200185 +-0\\.117975 +30\\.080202 +1\\.051 [^\n]*\n  [^\n]*exercise\\.txt +converged +0\\.7466 +2429\\.3484"
  STDERR "flight_broken\\.txt:19: a point row has 6 fields")
resection_cli_test(images_unreadable EXIT 3 ARGS "${_data}/exercise.txt" "${_data}/no_such_file.txt"
  STDOUT "Summary: 2 images, 1 usable.*no_such_file\\.txt: cannot open the file"
  STDERR "no_such_file\\.txt: cannot open")
resection_cli_test(images_check EXIT 2 ARGS --check "${_data}/flight_broken.txt"
  STDOUT "flight_broken\\.txt, photo good: 7 control points, 0 check points: ok\n[^\n]*photo wide: 7 control points"
  STDERR "flight_broken\\.txt:19: ")

# --csv: the point table; the exercise's r, w and ∇ of point 1 are the values the quality tests
# check against a dense computation; snooping marks the removed point.
set(_csv "${CMAKE_CURRENT_BINARY_DIR}/points.csv")
resection_cli_test(csv EXIT 0 ARGS --csv "${_csv}" "${_data}/exercise.txt"
  OUTFILE "${_csv}" OUTFILE_MATCH "^file,image,id,x,y,vx,vy,r_x,r_y,w_x,w_y,mdb_x,mdb_y,use,col,row,vx_px,vy_px,mdb_x_px,mdb_y_px\n[^,\n]*exercise\\.txt,,1,57\\.88,3\\.726,[-0-9.e]+,[-0-9.e]+,0\\.7466[0-9]*,0\\.6268[0-9]*,0\\.2807[0-9]*,-0\\.1578[0-9]*,1\\.912[0-9]*,2\\.087[0-9]*,control,,,,,,\n.*\n[^,\n]*exercise\\.txt,,7,17\\.817,-77\\.461,[^\n]*,control,,,,,,\n$")
set(_csv2 "${CMAKE_CURRENT_BINARY_DIR}/points_snooping.csv")
resection_cli_test(csv_images EXIT 0 ARGS --snooping --csv "${_csv2}" "${_data}/exercise_check.txt" "${_data}/flight.txt"
  OUTFILE "${_csv2}" OUTFILE_MATCH ",7,17\\.817,-77\\.461,[-0-9.e]+,[-0-9.e]+,,,,,,,check,,,,,,\n.*\n[^,\n]*flight\\.txt,blunder,3,-11\\.803,58\\.601,-3\\.[0-9]+,[-0-9.e]+,,,,,,,removed,,,,,,\n.*\n[^,\n]*flight\\.txt,east,7,17\\.817,[^\n]*,control,,,,,,\n$")
# An input in pixels: its column and row, v and ∇ in pixels too (C1 of selfcal_pixels.txt: x =
# 4.970952 mm is column 4.970952/0.006 + 3000 = 3828.492; ∇ 0.00778 mm is 1.297 px).
set(_csv4 "${CMAKE_CURRENT_BINARY_DIR}/points_pixels.csv")
resection_cli_test(csv_pixels EXIT 0 ARGS --csv "${_csv4}" "${_data}/selfcal_pixels.txt"
  OUTFILE "${_csv4}" OUTFILE_MATCH "\n[^,\n]*selfcal_pixels\\.txt,,C1,4\\.970952,[^\n]*,0\\.0077828[0-9]*,[-0-9.e]+,control,3828\\.49[0-9]*,[-0-9.e]+,[-0-9.e]+,[-0-9.e]+,1\\.297[0-9]*,[-0-9.e]+\n")

# The man page names every option that --help lists (so that the two cannot drift apart).
add_test(NAME "cli: man page covers --help and the file format"
  COMMAND ${CMAKE_COMMAND} "-DRESECT=$<TARGET_FILE:resect>"
    "-DMAN=${PROJECT_SOURCE_DIR}/src/cli/resect.1"
    "-DKEYWORDS=${PROJECT_SOURCE_DIR}/include/resection/io/keywords.hpp" -P "${CMAKE_CURRENT_SOURCE_DIR}/man_page.cmake")

# COLMAP models (issue 25): data/colmap_model from tests/support/make_colmap_model.py (5 photos,
# SIMPLE_RADIAL, 0.5 px noise; photo 2 sees a 3D point twice, photo 4 has a 25 px blunder on its
# 7th match, photo 5 has 2 matches; the stored poses are the truth moved by up to 5 cm / 0.2°).
resection_cli_test(colmap_text EXIT 1 ARGS --colmap "${_data}/colmap_model"
  STDOUT "==== Image 1 of 5: [^\n]*colmap_model, photo IMG_0101\\.JPG ====.*camera model +SIMPLE_RADIAL 1500 1000\\.5 750\\.25 -0\\.07 .*COLMAP pose of image 1 \\(cam_from_world.*adjusted qvec = \\([-0-9.]+, [-0-9.]+, [-0-9.]+, [-0-9.]+\\), tvec = \\(-?0\\.00[0-9]+, -?0\\.00[0-9]+, 15\\.29[0-9]+\\)\n  stored +qvec.*difference: projection centre 0\\.0[0-9]+ \\(model units\\), rotation 0\\.[0-9]+°.*==== Summary: 5 photos of the COLMAP model, 4 usable ====.*\n  IMG_0102\\.JPG converged +81/81 +0 +0\\.[0-9]+ .*\n  IMG_0104\\.JPG converged +80/80 +1 +[0-9.]+ .*\n  IMG_0105\\.JPG too_few_points +2/2 +0 +-\n"
  STDERR "colmap_model, photo IMG_0105\\.JPG: too_few_points: at least 3 control points are needed")
resection_cli_test(colmap_snooping EXIT 1 ARGS --snooping --colmap "${_data}/colmap_model"
  STDOUT "\n  IMG_0104\\.JPG converged +79/80 +1 +0\\.[0-9]+ ")
resection_cli_test(colmap_json EXIT 1 ARGS --json -j 2 --colmap "${_data}/colmap_model"
  STDOUT "^{\"schema_version\":2,\"file\":\"[^\"]*colmap_model\",\"image\":\"IMG_0101\\.JPG\".*\"camera\":{\"model\":\"SIMPLE_RADIAL\",\"params\":\\[1500\\.0,1000\\.5,750\\.25,-0\\.07\\],\"pixel_centre_of_top_left\":\\[0\\.5,0\\.5\\],\"opencv\":{\"K\":\\[\\[1500\\.0,0\\.0,1000\\.0\\],\\[0\\.0,1500\\.0,749\\.75\\],.*\"dist\":\\[-0\\.07,0\\.0,0\\.0,0\\.0\\].*\"colmap\":{\"qvec\":\\[.*\"colmap\":{\"image_id\":1,\"stored\":{\"qvec\":.*\"difference\":{\"position\":0\\.0[0-9]+,\"rotation\":0\\.[0-9]+}.*\n{.*\"image\":\"IMG_0105\\.JPG\",\"units\":{[^}]*},\"status\":\"too_few_points\"")
resection_cli_test(colmap_pt EXIT 1 ARGS --lang pt --colmap "${_data}/colmap_model" ENV RESECT_STRICT_LANG=1
  STDOUT "Pose do COLMAP da imagem 1.*==== Resumo: 5 fotos do modelo do COLMAP, 4 utilizáveis ====")
resection_cli_test(colmap_empty EXIT 2 ARGS --colmap "${CMAKE_CURRENT_SOURCE_DIR}/colmap_empty"
  STDERR "colmap_empty: the model has no registered images")
# data/colmap_model with photo 1 at the identity pose (one COLMAP has not posed), made here.
set(_identity "${CMAKE_CURRENT_BINARY_DIR}/colmap_identity")
file(MAKE_DIRECTORY "${_identity}")
foreach(_f cameras.txt points3D.txt)
  configure_file("${_data}/colmap_model/${_f}" "${_identity}/${_f}" COPYONLY)
endforeach()
file(READ "${_data}/colmap_model/images.txt" _images)
string(REGEX REPLACE "\n1 [^\n]* 1 IMG_0101\\.JPG\n" "\n1 1 0 0 0 0 0 0 1 IMG_0101.JPG\n"
       _images "${_images}")
file(WRITE "${_identity}/images.txt" "${_images}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_data}/colmap_model/images.txt")
resection_cli_test(colmap_identity EXIT 1 ARGS --colmap "${_identity}"
  STDOUT "approximation +closed-form start.*COLMAP pose of image 1 [^\n]*\n  adjusted qvec = \\(0\\.60858[0-9]+, 0\\.74190[0-9]+, [^\n]*\n  stored   none \\(the identity: the model had not posed this photo\\)\n.*\n  IMG_0101\\.JPG converged +80/80 +0 +0\\.4604 *\n")
resection_cli_test(colmap_missing EXIT 3 ARGS --colmap "${CMAKE_CURRENT_BINARY_DIR}/no_such_model"
  STDERR "no_such_model: is not a directory")
resection_cli_test(colmap_and_file EXIT 2 ARGS --colmap "${_data}/colmap_model" "${_data}/exercise.txt"
  STDERR "--colmap reads the photos of a COLMAP model instead of FILE")
resection_cli_test(colmap_export_needs EXIT 2 ARGS --export-colmap out "${_data}/exercise.txt"
  STDERR "--export-colmap requires --colmap")
resection_cli_test(colmap_export_over EXIT 2 ARGS --colmap "${_data}/colmap_model" --export-colmap "${_data}/colmap_model"
  STDERR "is the directory of the model read \\(--colmap\\); it would be overwritten")
resection_cli_test(colmap_csv_over_model EXIT 2 ARGS --colmap "${_data}/colmap_model" --csv "${_data}/colmap_model/images.txt"
  STDERR "--csv [^\n]*images\\.txt: is a file of the COLMAP model read; it would be overwritten")
resection_cli_test(colmap_plot_in_export EXIT 2 ARGS --colmap "${_data}/colmap_model" --export-colmap "${CMAKE_CURRENT_BINARY_DIR}/colmap_out" --plot "${CMAKE_CURRENT_BINARY_DIR}/colmap_out/points3D.txt"
  STDERR "--plot [^\n]*points3D\\.txt: is a file --export-colmap writes")
resection_cli_test(colmap_sigma_zero EXIT 2 ARGS --colmap "${_data}/colmap_model" --colmap-sigma 0
  STDERR "a standard deviation within \\[1e-9, 1e9\\] px is required, not 0")
add_test(NAME "cli: colmap model written back and resected again"
  COMMAND ${CMAKE_COMMAND} "-DRESECT=$<TARGET_FILE:resect>" "-DMODEL=${_data}/colmap_model"
    "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/colmap_roundtrip"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/colmap_roundtrip.cmake")

# The camera models against OpenCV itself (cv2.projectPoints, cv2.fisheye.projectPoints): a
# noise-free image of each gives back its pose to 1e-9, and the K, dist, rvec, tvec of a COLMAP
# photo's JSON project onto its adjusted observations. Debian's python3 (where python3-opencv
# installs cv2) before any other; skipped (77) without the bindings.
find_program(RESECTION_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(RESECTION_SYSTEM_PYTHON3 python3)
if(RESECTION_SYSTEM_PYTHON3)
  add_test(NAME "cli: camera models against OpenCV (cv2)"
    COMMAND "${RESECTION_SYSTEM_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/cv2_check.py"
      "$<TARGET_FILE:resect>" "${CMAKE_CURRENT_BINARY_DIR}/cv2_check")
  set_tests_properties("cli: camera models against OpenCV (cv2)" PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Other conventions in JSON (conventions.hpp): M and OpenCV's tvec from the exercise's 40-digit answer
# (m11 = cos φ cos κ = 0.8653228, m12 = 0.5012025, tvec_x = −M row 1 · C = −4230.0786 m).
resection_cli_test(rotation_json EXIT 0 ARGS --json "${_data}/exercise.txt"
  STDOUT "\"rotation\": {\n +\"M\": \\[\n +\\[\n +0\\.8653228[0-9]*,\n +0\\.5012024[0-9]*,.*\"quaternion\": {\n +\"w\": 0\\.96574[0-9]*,.*\"opencv\": {\n +\"rvec\": \\[.*\"tvec\": \\[\n +-4230\\.078[0-9]*,")

# Heading, pitch, roll (conventions.hpp) of the exercise's answer, computed independently from the
# 40-digit reference's ω φ κ by the axes of M: the image's +y axis is row 2 of M in east-north-up,
# so heading = atan2(m21, m22) = 329.9198026°, pitch = asin(m23) = 0.1140944°, and roll =
# atan2(−m13, m33) = −0.2024218°.
resection_cli_test(heading_pitch_roll EXIT 0 ARGS "${_data}/exercise.txt"
  STDOUT "\n  heading = +329\\.919802[56]°  ± +0\\.0845[0-9]+°\n  pitch   = +0\\.114094[34]°  ± [^\n]+\n  roll    = +-0\\.202421[89]°")
resection_cli_test(heading_pitch_roll_json EXIT 0 ARGS --json "${_data}/exercise.txt"
  STDOUT "\"heading_pitch_roll\": {\n +\"heading\": 329\\.91980[0-9]*,\n +\"pitch\": 0\\.11409[0-9]*,\n +\"roll\": -0\\.20242[0-9]*,\n +\"std\": {\n +\"heading\": 0\\.0845[0-9]*,.*\"definition\": \"degrees; R_nb = P\\*M\\^T\\*P")

# --angles: the exercise's answer (κ = 30.0802019°, ω = 0.2001848°) in gon (× 400/360), radians
# (× π/180) and ° ′ ″ (0.0802019° = 4′ 48.727″).
resection_cli_test(angles_gon EXIT 0 ARGS --angles gon "${_data}/exercise.txt"
  STDOUT "dω dφ dκ \\[gon\\].*ω  = +0\\.222427[56] gon  ± .*κ  = +33\\.422446[67] gon  ± .*ω  \\[gon\\] +0\\.3293[0-9]+.*\n  exercise|\n  κ  \\[gon\\]")
resection_cli_test(angles_rad EXIT 0 ARGS --angles rad "${_data}/exercise.txt"
  STDOUT "ω = 0\\.00000000 rad, φ = 0\\.00000000 rad, κ = 0\\.52359878 rad.*ω  = +0\\.003493884 rad.*κ  = +0\\.52499856[23] rad")
resection_cli_test(angles_dms EXIT 0 ARGS --angles dms "${_data}/exercise.txt"
  STDOUT "κ = 30° 00′ 00\\.00″.*ω  = +0° 12′ 00\\.66[56]″  ± .*κ  = +30° 04′ 48\\.727″  ± +0° 05′ 04\\.[0-9]+″.*heading = +329° 55′ 11\\.2[89][0-9]″")
resection_cli_test(angles_summary EXIT 0 ARGS --angles gon "${_data}/flight.txt"
  STDOUT "ω φ κ \\[gon\\].*\n  exercise +converged +0\\.7466 +2429\\.3484 +4225\\.8649 +2800\\.5322 +0\\.22242[78] +-0\\.13108[34] +33\\.422447 ")
resection_cli_test(angles_bad EXIT 2 ARGS --angles grad "${_data}/exercise.txt" STDERR "--angles")
resection_cli_test(angles_json_degrees EXIT 0 ARGS --json --angles gon "${_data}/exercise.txt"
  STDOUT "\"eop\": {[^}]*\"kappa\": 30\\.0802019[0-9]*")

# --lang pt and --decimal-comma: the exercise's answer in Portuguese terms with decimal commas;
# RESECT_STRICT_LANG makes resect name on stderr any text that has no Portuguese translation.
set(_strict "RESECT_STRICT_LANG=1")
resection_cli_test(portuguese EXIT 0 ENV "${_strict}" STDERR "^$"
  ARGS --lang pt --decimal-comma "${_data}/exercise.txt"
  STDOUT "ressecção espacial pelo método paramétrico.*distância focal f +153,010 mm.*POE ajustados: parâmetros de orientação exterior.*X0 = +2429,3484 m +± +10,6189 m.*κ  = +30,0802019° = +30° 04′ 48,73″.*σ̂0² = vᵀPv / r = 0,557436.*fotocoordenadas ajustadas.*\n  4 +-14,876 +86,594 +-0,6765.*teste global: vᵀPv/σ0² = 4,4595, limites χ²\\(8\\) com α = 0,05: \\[2,180, 17,535\\]: não rejeitado")
# The Portuguese of a screening: "6 iterações", "não rejeitado", "ponto 3 removido", "após a
# detecção de erros grosseiros (data snooping)", the summary in Portuguese, "ponto" as the column.
resection_cli_test(portuguese_snooping EXIT 0 ENV "${_strict}" STDERR_NOT "no Portuguese"
  ARGS --lang pt --snooping "${_data}/exercise_blunder.txt"
  STDOUT "7, 6 após a detecção de erros grosseiros \\(data snooping\\).*Estado: convergiu após 6 iterações\n.*\n  ponto +x +y .*: não rejeitado\n.*\n  ponto +r_x +r_y .*Detecção de erros grosseiros \\(data snooping\\): 1 ponto\\(s\\) removido\\(s\\); nenhuma observação do ajustamento final está além do valor crítico 3.29\n  ponto 3 removido: w_x = ")
resection_cli_test(portuguese_robust_summary EXIT 0 ENV "${_strict}" STDERR_NOT "no Portuguese"
  ARGS --lang pt --robust danish "${_data}/exercise_blunder.txt"
  STDOUT "Estimação robusta: pesos danish, [0-9]+ ajustamentos: 1 ponto\\(s\\) rejeitado\\(s\\); a precisão é a de um ajustamento simples dos demais\n  ponto 3 rejeitado: w_x = ")
foreach(_case "pixels|--snooping|${_data}/selfcal_pixels.txt" "prior|${_data}/exercise_prior.txt"
    "ground|${_data}/exercise_ground.txt" "check|${_data}/exercise_check.txt"
    "robust|--robust|danish|${_data}/exercise_blunder.txt" "blunder|${_data}/exercise_blunder.txt"
    "noapprox|${_data}/exercise_noapprox.txt" "flight|-j|2|${_data}/flight.txt|${_data}/flight_broken.txt"
    "collinear|${_data}/collinear.txt" "gon|--angles|dms|${_data}/flat_selfcal.txt"
    "no_sigma|--robust|danish|${_cli}/blunder_no_sigma.txt" "steps|--steps|${_data}/exercise.txt"
    "steps_refused|--steps|${_data}/flat_selfcal.txt")
  string(REPLACE "|" ";" _words "${_case}")
  list(POP_FRONT _words _name)
  resection_cli_test(portuguese_${_name} EXIT "[0-9]" ENV "${_strict}" STDERR_NOT "no Portuguese"
    ARGS --lang pt ${_words} STDOUT "ressecção espacial")
endforeach()
# Every library message the test inputs produce, in Portuguese (in the release build only: 150
# runs; the asan preset leaves out "lang:").
add_test(NAME "lang: every message of the test inputs in Portuguese" COMMAND ${CMAKE_COMMAND}
  "-DRESECT=$<TARGET_FILE:resect>"
  "-DDIRS=${_data}|${_cli}|${_scr}|${_geo}|${CMAKE_CURRENT_SOURCE_DIR}/bad"
  -P "${CMAKE_CURRENT_SOURCE_DIR}/lang_sweep.cmake")
# --steps: the parametric method step by step (the matrices are tested in test_cli_reports.cpp
# against the source's derivatives), its refusals, its truncation over 12 points.
resection_cli_test(steps EXIT 0 ARGS --steps "${_data}/exercise.txt"
  STDOUT "Status: converged after 5 iterations.*\nThe parametric method step by step \\(La = F\\(Xa\\)\\).*\nIteration 1\n  X0, the parameters of this iteration\n    X0 \\[m\\] +2400\\.0000000000\n.*\n  N = AᵀPA\n.*\nIteration 5\n.*\nAfter iteration 5 \\(every correction within the tolerances\\)\n  V = AX \\+ L \\[mm\\]\n.*\n    4 +-0\\.676495 .*σ̂0² = VᵀPV / r = 0\\.557436\n  ΣXa = σ̂0²·N⁻¹")
resection_cli_test(steps_not_plain EXIT 1 ARGS --steps "${_data}/flat_selfcal.txt"
  STDOUT "The parametric method step by step: not shown: the file fixes or adds parameters")
resection_cli_test(steps_camera EXIT 0 ARGS --steps "${_data}/camera_opencv.txt"
  STDOUT "The parametric method step by step: not shown: the file gives a camera model of computer vision \\(`camera`\\)")
resection_cli_test(steps_truncated EXIT "[01]" ARGS --steps "${_geo}/planar_ambiguous.txt"
  STDOUT "  … 3 points left out \\(--steps-dir writes every row\\)")
resection_cli_test(steps_json EXIT 2 ARGS --steps --json "${_data}/exercise.txt" STDERR "--json excludes --steps")
resection_cli_test(steps_dir_not_plain EXIT 2 ARGS --steps-dir "${CMAKE_CURRENT_BINARY_DIR}/steps_refused" "${_data}/flat_selfcal.txt"
  STDERR "--steps-dir: the file fixes or adds parameters")
resection_cli_test(steps_dir_two EXIT 2 ARGS --steps-dir "${CMAKE_CURRENT_BINARY_DIR}/steps_two" "${_data}/flight.txt"
  STDERR "--steps-dir writes the steps of one image, not 3" STDOUT_NOT ".")
resection_cli_test(steps_dir_not_started EXIT 1 ARGS --steps-dir "${CMAKE_CURRENT_BINARY_DIR}/steps_collinear" "${_data}/collinear.txt"
  STDERR "--steps-dir: not written: the adjustment did not start")
resection_cli_test(steps_no_iteration EXIT 1 ARGS --steps --max-iterations 0 "${_data}/exercise.txt"
  STDOUT "step by step: not shown: no iteration was made \\(--max-iterations 0\\)\n$")
set(_steps "${CMAKE_CURRENT_BINARY_DIR}/steps_exercise")
resection_cli_test(steps_dir EXIT 0 ARGS --steps-dir "${_steps}" "${_data}/exercise.txt"
  OUTFILE "${_steps}/summary.csv" OUTFILE_MATCH "^quantity,value\nvtpv,4\\.4594(89[5-9]|9[0-4])[0-9]*\nr,8\nsigma0_squared,0\\.55743[0-9]*\niterations,5\nconverged,1\n$")
# `fix` and `estimate` as many: each flag counts (the run crashed and the JSON gave the plain
# model's answer).
resection_cli_test(fix_and_estimate EXIT 1 ARGS "${_cli}/fix_and_estimate.txt"
  STDOUT "Status: undetermined_parameters: self-calibration refused: Z0 and f correlate at ρ = 0\\.99")
# --decimal-comma changes the numbers of a library message, not a point id that looks like one.
resection_cli_test(decimal_comma_id EXIT 1 ARGS --decimal-comma "${_cli}/id_with_dot.txt"
  STDOUT "Status: point_behind_camera: point 1\\.5 \\(line 18\\) is behind")
resection_cli_test(simulate_json_unreadable EXIT 2 ARGS simulate --json "${_bad}/missing_f.txt"
  STDOUT "^{\n  \"schema_version\": 2,.*\"mode\": \"simulate\",\n  \"status\": \"invalid_input\",\n  \"usable\": false,\n  \"error\": \"[^\"]*missing_f\\.txt:5: ")
resection_cli_test(empty_csv_equals EXIT 2 ARGS --csv= "${_data}/exercise.txt" "${_data}/exercise.txt"
  STDERR "--csv=: an empty name")
resection_cli_test(simulate_two_files EXIT 2 ARGS simulate "${_data}/plan.txt" "${_data}/exercise.txt"
  STDERR "simulate takes one FILE")
resection_cli_test(seed_negative EXIT 2 ARGS simulate --seed -1 "${_data}/plan.txt" STDERR "--seed")
resection_cli_test(seed_too_large EXIT 2 ARGS simulate --seed 18446744073709551616 "${_data}/plan.txt"
  STDERR "a whole number from 0 to 18446744073709551615 is required")
resection_cli_test(check_json EXIT 2 ARGS --check --json "${_data}/exercise.txt" STDERR "--json excludes --check")
resection_cli_test(decimal_comma_english EXIT 0 ARGS --decimal-comma "${_data}/exercise.txt"
  STDOUT "Input: [^\n]*exercise\\.txt\n.*X0 = +2429,3484 m.*Residuals v = F\\(Xa\\) − Lb")
resection_cli_test(decimal_comma_json EXIT 0 ARGS --json --lang pt --decimal-comma "${_data}/exercise.txt"
  STDOUT "\"status\": \"converged\".*\"X0\": 2429\\.3484")
set(_csv3 "${CMAKE_CURRENT_BINARY_DIR}/points_comma.csv")
# A single input that cannot be read: its error in the JSON too, and no CSV or plot written
# over a file of that name (a header-only CSV would read as an image of no points).
resection_cli_test(json_unreadable EXIT 2 ARGS --json "${_bad}/missing_f.txt"
  STDOUT "^{\n  \"schema_version\": 2,\n  \"file\": \"[^\"]*missing_f\\.txt\",\n  \"image\": null,\n  \"status\": \"invalid_input\",\n  \"usable\": false,\n  \"error\": \"[^\"]*missing_f\\.txt:5: end of file without the principal distance"
  STDERR "missing_f\\.txt:5: end of file without the principal distance")
resection_cli_test(json_plan_refused EXIT 2 ARGS --json "${_data}/plan.txt"
  STDOUT "\"status\": \"invalid_input\",.*\"error\": \"[^\"]*plan\\.txt:8: a plan: ")
set(_kept_csv "${CMAKE_CURRENT_BINARY_DIR}/kept.csv")
resection_cli_test(csv_unreadable_kept EXIT 2 KEPT "${_kept_csv}"
  ARGS --csv "${_kept_csv}" "${_data}/plan.txt")
set(_kept_svg "${CMAKE_CURRENT_BINARY_DIR}/kept.svg")
resection_cli_test(plot_unreadable_kept EXIT 2 KEPT "${_kept_svg}"
  ARGS --plot "${_kept_svg}" "${_bad}/missing_f.txt" "${_bad}/two_points.txt")
resection_cli_test(decimal_comma_csv EXIT 0 ARGS --decimal-comma --csv "${_csv3}" "${_data}/exercise.txt"
  OUTFILE "${_csv3}" OUTFILE_MATCH ",1,57\\.88,3\\.726,[-0-9.e]+,")
resection_cli_test(lang_bad EXIT 2 ARGS --lang de "${_data}/exercise.txt" STDERR "--lang")

# --plot: the SVG is well-formed XML (xmllint, when found), holds one <g class="point"> per
# point of the input and one page per image, and renders (rsvg-convert, when found).
find_program(RESECTION_XMLLINT xmllint)
find_program(RESECTION_RSVG rsvg-convert)
function(resection_svg_test name points pages removed)
  add_test(NAME "cli: plot ${name}" COMMAND ${CMAKE_COMMAND}
    "-DCMD=$<TARGET_FILE:resect>|${ARGN}" "-DSVG=${CMAKE_CURRENT_BINARY_DIR}/plot_${name}.svg"
    "-DPOINTS=${points}" "-DPAGES=${pages}" "-DREMOVED=${removed}"
    "-DXMLLINT=${RESECTION_XMLLINT}" "-DRSVG=${RESECTION_RSVG}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/svg_check.cmake")
endfunction()
# The exercise: 7 points; exercise_check: 6 control + 1 check; flight: 3 blocks of 7, with
# snooping removing the misread point 3 of `blunder`; flight_broken: the unreadable block is a
# page with its error and no points; selfcal_pixels: its 40 rows (34 control, 6 check).
resection_svg_test(exercise 7 1 0 "${_data}/exercise.txt")
resection_svg_test(images 35 5 1 --snooping|${_data}/exercise_check.txt|${_data}/flight.txt|${_data}/exercise.txt)
resection_svg_test(broken 21 4 0 ${_data}/flight_broken.txt|${_data}/exercise.txt)
resection_svg_test(pixels 40 1 1 --snooping|--lang|pt|--decimal-comma|${_data}/selfcal_pixels.txt)

# The same answers for an image alone, in a file of three images and among several files (in
# one and in two threads): the JSON of each image, field by field.
if(NOT CMAKE_VERSION VERSION_LESS 3.19)  # string(JSON)
  add_test(NAME "cli: images give the answers of each image alone" COMMAND ${CMAKE_COMMAND}
    "-DRESECT=$<TARGET_FILE:resect>" "-DDATA=${_data}" "-DEAST=${CMAKE_CURRENT_SOURCE_DIR}/east.txt"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/same_answers.cmake")
endif()

resection_cli_test(plot_unwritable EXIT 3 ARGS --plot /nonexistent-dir/plot.svg "${_data}/exercise.txt"
  STDERR "plot\\.svg: cannot write the SVG file")

# Issue 24: full and closed outputs, binary and endless input under a memory and a time limit,
# a directory as standard input, names that are not UTF-8, output files that are the input.
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set(_sanitized 1)
else()
  set(_sanitized 0)
endif()
add_test(NAME "cli: hardening (outputs, endless input, names, limits)"
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/hardening.sh" "$<TARGET_FILE:resect>" "${_data}"
    ${_sanitized})

# Control in a CRS (resection::geodesy, PROJ): a photo simulated in the geocentric frame
# (bench/crs_effect) resects to the true projection centre its file's comment gives, from UTM
# and from latitude and longitude in d:m:s; the errors of a CRS name the line.
if(TARGET resection::geodesy)
  # the numbers: crs_same_pose.py; here what the report says
  resection_cli_test(crs_utm EXIT 0 ARGS "${_data}/aerial_utm.txt"
    STDOUT "^Ground frame: the local east-north-up frame at latitude -23\\.00000153°.*global test: .*passed.*SIRGAS 2000 / UTM zone 23S \\(crs EPSG:31983, heights ellipsoidal\\).*Easting E +44875[89]\\.[0-9]+ metre +± 0\\.09[0-9]+ m.*Northing N +745639[23]\\.[0-9]+ metre.*Ellipsoidal height h +5389\\.9[0-9]+ metre.*local level frame.*κ  = +(30\\.0|29\\.9)[0-9]*°.*heading = +330\\.0.*map grid.*γ = 0\\.195")
  resection_cli_test(crs_latlon_dms EXIT 0 ARGS "${_data}/aerial_latlon.txt"
    STDOUT "Geodetic latitude Lat +-23\\.0000[0-9]*° = -23° 00′ 00\\.[0-9]+″.*Geodetic longitude Lon +-45\\.49999[0-9]*° = -45° 29′ 59\\.99[0-9]+″.*Ellipsoidal height h +5389\\.9"
    STDOUT_NOT "map grid")
  resection_cli_test(crs_json EXIT 0 ARGS --json "${_data}/aerial_utm.txt"
    STDOUT "\"georeference\": {.*\"crs\": \"EPSG:31983\".*\"projection_centre\": \\[")
  if(RESECTION_SYSTEM_PYTHON3)
    add_test(NAME "cli: crs_same_pose (UTM and lat/lon d:m:s, cs2cs, the truth)"
      COMMAND "${RESECTION_SYSTEM_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/crs_same_pose.py"
        "$<TARGET_FILE:resect>" "${_data}")
  endif()
  resection_cli_test(crs_pt EXIT 0 ARGS --lang pt "${_data}/aerial_utm.txt"
    ENV RESECT_STRICT_LANG=1 STDOUT "No sistema de referência de coordenadas.*Centro perspectivo")
  resection_cli_test(crs_two_photos EXIT 0 ARGS "${_cli}/crs_two_photos.txt"
    STDOUT "with `crs`: X0 Y0 Z0 in the CRS.*\n  a +converged +[0-9.]+ +448758\.78[12][0-9] +7456392\.87[45][0-9] +5390\.000[0-9] .* 30\.195[0-9]*.*\n  b +converged +[0-9.]+ +448758\.78[12][0-9] +7456392\.87[45][0-9] +5390\.000[0-9]")
  resection_cli_test(crs_unknown EXIT 2 ARGS "${_bad}/crs_unknown.txt"
    STDERR "crs_unknown\\.txt:1: `EPSG:99999` is not a coordinate reference system PROJ knows")
  resection_cli_test(crs_no_height EXIT 2 ARGS "${_bad}/crs_no_height.txt"
    STDERR "crs_no_height\\.txt:1: .*has no height axis: .*heights ellipsoidal")
  resection_cli_test(crs_missing_grid EXIT 2 ARGS "${_bad}/crs_missing_grid.txt"
    STDERR "crs_missing_grid\\.txt:2: .*geoid grid us_nga_egm08_25\\.tif, which is not installed")
  resection_cli_test(crs_outside EXIT 2 ARGS "${_bad}/crs_outside.txt"
    STDERR "crs_outside\\.txt:7: point 3: .*outside the area of use")
endif()
resection_cli_test(refraction_below_sea EXIT 2 ARGS "${_bad}/refraction_below_sea.txt"
  STDERR "refraction_below_sea\\.txt: `refraction standard` \\(line 8\\): point 2 \\(line 13\\) lies 97\\.0 m below sea level")
resection_cli_test(refraction EXIT 0 ARGS "${_data}/exercise_refraction.txt"
  STDOUT "Atmospheric refraction: photo coordinates corrected \\(standard atmosphere; camera at 2800\\.[0-9] m, ground at 915\\.6 m")
