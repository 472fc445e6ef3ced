#!/usr/bin/env python3
"""Writes the malformed-input corpus: one file per error of the observation-file format, and
MANIFEST, whose lines are `NAME LINE FRAGMENT`: `resect NAME` must exit with 2 and print
`NAME:LINE: ` followed by a message containing FRAGMENT (a CMake regex).

The expected line of each case is written here by hand, from where the error was put; it is
never taken from the program's output. Run from this directory: python3 make_corpus.py
"""

HEAD = [b"f 153.010", b"pp 0 0", b"sigma 0.40", b"approx 2400 4200 2800 0 0 30"]
ROWS = [
    b"1  57.880    3.726  3027.941  4629.186  920.184",
    b"2  76.097   48.110  2953.797  5222.251  903.042",
    b"3 -15.803   58.601  1903.811  4765.178  905.396",
    b"4 -14.876   86.594  1730.967  5061.563  911.622",
    b"5 -53.442  -28.298  2039.821  3603.992  918.265",
    b"6 -104.090   6.251  1298.400  3665.744  935.397",
    b"7  17.817  -77.461  3102.065  3517.488  915.447",
]
GOOD = HEAD + ROWS  # lines 1-4 the keywords, 5-11 the points


def text(lines, end=b"\n"):
    return end.join(lines) + end


def replace(line, new, base=GOOD):
    """The good file with 1-based line `line` replaced by `new` (a list of lines)."""
    out = list(base)
    out[line - 1 : line] = new if isinstance(new, list) else [new]
    return out


def insert(line, new, base=GOOD):
    """The good file with `new` inserted so that it becomes 1-based line `line`."""
    out = list(base)
    out[line - 1 : line - 1] = [new]
    return out


CASES = []  # (name, bytes, line, fragment)


def case(name, data, line, fragment):
    CASES.append((name, data, line, fragment))


# Characters and line structure.
case("empty.txt", b"", 1, "the file is empty")
case("only_bom.txt", b"\xef\xbb\xbf", 1, "the file is empty")
# A byte-order mark after the start (two files joined with cat): invisible, so named.
case("bom_mid_file.txt", text(replace(6, b"\xef\xbb\xbf" + GOOD[5])), 6, "byte-order mark")
case("bom_twice.txt", b"\xef\xbb\xbf" + text(replace(1, b"\xef\xbb\xbf" + GOOD[0])), 1,
     "byte-order mark")
case("only_comments.txt", b"# a comment\n\n   # another\n", 3, "without the principal distance")
case("lone_cr.txt", text(replace(3, b"sigma 0.40\rpp 1 1")), 3, "carriage return")
case("cr_line_ends.txt", text(GOOD, b"\r"), 1, "carriage return")
case("nul_byte.txt", text(replace(6, b"2  76.097\x00  48.110  2953.797  5222.251  903.042")), 6,
     "NUL byte")
case("control_char.txt", text(replace(2, b"pp 0 \x07 0")), 2, "control character \\(0x07\\)")
case("delete_char.txt", text(replace(9, b"5 -53.442 \x7f -28.298 2039.821 3603.992 918.265")), 9,
     "control character \\(0x7F\\)")
case("invalid_utf8.txt", text(replace(8, b"4 -14.876 86.594 1730.967 5061.563 911.622 # \xff")),
     8, "not valid UTF-8")
case("overlong_utf8.txt", text(insert(5, b"# \xc0\xaf overlong slash")), 5, "not valid UTF-8")
case("surrogate_utf8.txt", text(insert(3, b"# \xed\xa0\x80 surrogate")), 3, "not valid UTF-8")
case("truncated_utf8.txt", text(GOOD) + b"# Ressec\xc3", 12, "not valid UTF-8")
case("zeros.txt", b"\0" * 20000, 1, "a NUL byte: this is binary data")  # like /dev/zero
case("binary_after_rows.txt", text(GOOD) + bytes(range(256)) * 40, 12, "a NUL byte")
case("fix_all.txt", text(insert(5, b"fix X0 Y0 Z0 omega phi kappa")), 5,
     "every parameter is fixed: there is nothing to adjust")
case("sigma_tiny.txt", text(replace(3, b"sigma 1e-170")), 3, "must be within \\[1e-9, 1e9\\]")
case("sigma_huge.txt", text(replace(3, b"sigma 1e200")), 3, "must be within \\[1e-9, 1e9\\]")
case("ground_offset_1e15.txt",
     text(replace(7, b"3 -15.803 58.601 1000000000001903.811 4765.178 905.396")), 7,
     "value 3 of point 3, `1000000000001903.811`, is beyond .+1e12 m")
# Plausibility (issue 23): numbers valid one by one, together in the wrong unit.
PX_HEAD = [b"f 35.0", b"image 6000 4000 0.006", b"sigma 0.3", b"approx 0 0 10 0 0 0"]
PX_ROWS = [b"1 1000 1000 -3 2 0", b"2 5000 1000 3 2 0", b"3 3000 3000 0 -1 0",
           b"4 1500 3500 -2 -2 0.5"]
PX_GOOD = PX_HEAD + PX_ROWS  # lines 1-4 the keywords, 5-8 the points
case("pixel_size_um.txt", text(replace(2, b"image 6000 4000 6", PX_GOOD)), 2,
     "the pixel size 6 mm is outside 0.0005.+0.1 mm .* is it in .+m")
case("pp_in_pixels.txt", text(insert(2, b"pp 3000 2000", PX_GOOD)), 2,
     "the principal point \\(3000, 2000\\) mm lies outside the image .*is it in pixels")
case("point_outside_image.txt", text(replace(7, b"3 9000 3000 0 -1 0", PX_GOOD)), 7,
     "point 3 lies at \\(column 9000, row 3000\\), outside the image of 6000 .+ 4000 px")
# A camera model of computer vision (`camera`, issue 25): its own errors, and what may not
# stand beside it.
CAM_HEAD = [b"image 6000 4000 0.006", b"camera OPENCV 5833 5840 3000.5 2000.5 -0.1 0.02 0 0",
            b"sigma 0.3", b"approx 0 0 10 0 0 0"]
CAM_GOOD = CAM_HEAD + PX_ROWS  # lines 1-4 the keywords, 5-8 the points
case("camera_unknown_model.txt", text(replace(2, b"camera OPENCV5 5833 5840 3000 2000", CAM_GOOD)),
     2, "`camera`: unknown camera model `OPENCV5` \\(known: SIMPLE_PINHOLE PINHOLE")
case("camera_wrong_count.txt",
     text(replace(2, b"camera OPENCV 5833 5840 3000 2000 -0.1 0.02 0", CAM_GOOD)), 2,
     "the camera model OPENCV takes 8 parameters \\(fx fy cx cy k1 k2 p1 p2\\), not 7")
case("camera_distcoeffs_count.txt",
     text(replace(2, b"camera OPENCV_DISTCOEFFS 5833 5840 3000 2000 -0.1 0.02 0 0 0 0", CAM_GOOD)),
     2, "OPENCV_DISTCOEFFS takes 8, 9, 12 or 16 parameters .*, not 10")
case("camera_fov.txt", text(replace(2, b"camera FOV 5833 5840 3000 2000 4", CAM_GOOD)), 2,
     "the field of view omega of FOV must lie within \\(-pi, pi\\) \\[rad\\]")
case("camera_not_number.txt",
     text(replace(2, b"camera OPENCV 5833 5840 3000 2000 k1 0.02 0 0", CAM_GOOD)), 2,
     "`camera`: the parameter `k1` is not a number")
case("camera_no_values.txt", text(replace(2, b"camera", CAM_GOOD)), 2,
     "`camera` takes a camera model and its parameters")
case("camera_zero_focal.txt",
     text(replace(2, b"camera SIMPLE_RADIAL 0 3000 2000 -0.1", CAM_GOOD)), 2,
     "the focal length of SIMPLE_RADIAL must be > 0 \\[px\\]")
case("camera_without_image.txt", text(CAM_GOOD[1:]), 1,
     "`camera` needs `image W H PIXEL_SIZE`: its rows are pixels")
case("camera_with_f.txt", text(insert(3, b"f 35", CAM_GOOD)), 3,
     "`f` beside `camera`: the camera model gives the principal distance")
case("camera_with_radial.txt", text(insert(5, b"radial 1e-5", CAM_GOOD)), 5,
     "`radial` beside `camera`")
case("camera_pp_outside.txt",
     text(replace(2, b"camera OPENCV 5833 5840 30005 2000.5 -0.1 0.02 0 0", CAM_GOOD)), 2,
     "the camera model's principal point \\(cx, cy\\) = \\(30005, 2000.5\\) px lies outside the "
     "image of 6000 .+ 4000 px")
case("camera_narrow_angle.txt",
     text(replace(2, b"camera OPENCV 583300 584000 3000.5 2000.5 -0.1 0.02 0 0", CAM_GOOD)), 2,
     "the camera model's fx = 583300 px on an image whose half diagonal is 3605.55 px gives a "
     "half field of view of 0.354")
case("camera_estimate_k1.txt", text(insert(5, b"estimate f K1", CAM_GOOD)), 5,
     "`estimate`: `K1` is not a parameter of OPENCV \\(known: f \\(or fx fy\\) cx cy k1 k2 p1 p2")
case("camera_k1_row.txt", text(insert(5, b"k1 -0.15 0 0 0 0", CAM_GOOD)), 5,
     "`k1` names a camera parameter in other calibration formats; this format gives it by "
     "`radial K1 K2 K3` .*, or, with a camera model of computer vision, as a value of `camera "
     "MODEL PARAMETERS` \\(adjusted by `estimate`\\)")
case("camera_estimate_fx_alone.txt", text(insert(5, b"estimate fx cx cy", CAM_GOOD)), 5,
     "`estimate`: fx alone: OPENCV adjusts fx and fy together \\(`estimate fx fy`\\), or their "
     "common scale with fy/fx held \\(`estimate f`\\)")
case("camera_estimate_f_and_fx.txt", text(insert(5, b"estimate f fx fy k1", CAM_GOOD)), 5,
     "`estimate`: `fx` names a parameter already named \\(f and fx are one, x0 and cx, y0 and cy\\)")
case("camera_estimate_named_twice.txt", text(insert(5, b"estimate k1 k2 k1", CAM_GOOD)), 5,
     "`estimate`: `k1` is named twice")
case("estimate_camera_coefficient.txt", text(insert(4, b"estimate f k1")), 4,
     "`estimate`: unknown parameter `k1` \\(known: f x0 y0 K1 K2 K3 P1 P2 B1 B2; a camera "
     "model's own with `camera`\\)")
# The exercise with its photo coordinates in hundredths of a mm (like pixels) and no `image`:
# point 6, (-10409, 625.1), is √(10409² + 625.1²) = 10427.75 mm from the principal point:
# atan(10427.75/153.01) = 89.16°.
case("fov_pixels_without_image.txt",
     text(HEAD + [b"%s %.1f %.1f %s" % (r.split()[0], float(r.split()[1]) * 100,
                                        float(r.split()[2]) * 100, b" ".join(r.split()[3:]))
                  for r in ROWS]), 10,
     "point 6 is 10427.8 mm from the principal point with f = 153.01 mm: a half field of "
     "view of 89.2.+over 75.*pixel coordinates without an `image")
# f in µm (153010) with photo coordinates in mm: the exercise's points are 58.0, 60.5, 60.7, 79.5,
# 87.9, 90.0 and 104.3 mm from the principal point; three quarters of them (the sixth, point 2:
# √(76.097² + 48.110²) = 90.0296 mm) are seen within atan(90.0296/153010) = 0.0337° of the axis; and
# with point 6 typed 100 times too far (x = -10409), the same; and an image of
# 6000 × 4000 px of 0.006 mm with f in pixels (f = 35 mm / 0.006 = 5833): its half diagonal,
# √(6000² + 4000²)·0.006/2 = 21.633 mm, at atan(21.633/5833) = 0.2125°.
case("f_in_micrometres.txt", text(replace(1, b"f 153010")), 1,
     "f = 153010 mm and photo coordinates three quarters of which lie within 90.0296 mm of the "
     "principal point give a half field of view of 0.0337.+under 0.5.*f in .+m or in pixels")
case("f_in_micrometres_one_far.txt",
     text(replace(10, b"6 -10409.0 6.251 1298.400 3665.744 935.397", replace(1, b"f 153010"))), 1,
     "f = 153010 mm and photo coordinates three quarters of which lie within 90.0296 mm")
case("f_in_pixels.txt", text(replace(1, b"f 5833", PX_GOOD)), 1,
     "f = 5833 mm and an image whose half diagonal is 21.6333 mm give a half field of view of "
     "0.212.+`allow narrow_angle`")
case("long_line.txt", text(insert(7, b"# " + b"x" * 5000)), 7, "longer than 4096 bytes: is this an observation file")
case("megabyte_line.txt", text(insert(2, b"1" * (1 << 20))), 2, "longer than 4096 bytes")
case("binary.bin", bytes(range(256)) * 4, 1, "NUL byte")

# Truncated files.
case("truncated_in_row.txt", text(GOOD[:-1]) + b"7  17.817  -77.461  3102.0", 11,
     "a point row has 6 fields .*`7` is followed by 3 values")
case("truncated_in_number.txt", text(GOOD[:-1]) + b"7  17.817  -77.461  3102.065  3517.488  9.1e",
     11, "value 5 of point 7, `9\\.1e`, is not a number")
case("truncated_in_keyword.txt", b"f 153.010\npp 0 0\nsigma 0.40\napprox 2400 4200 28", 4,
     "`approx` takes 6 values")
case("truncated_after_header.txt", text(HEAD), 4, "without any point rows")
case("truncated_two_rows.txt", text(HEAD + ROWS[:2]), 6, "only 2 points")

# Numbers.
case("digits_400.txt", text(replace(5, b"1 57.880 3.726 " + b"9" * 400 + b" 4629.186 920.184")), 5,
     "value 3 of point 1, `9+`, is out of the range")
case("tiny_400.txt", text(replace(10, b"6 -104.090 6.251 1298.400 0." + b"0" * 400 + b"1 935.397")),
     10, "value 4 of point 6, .*is out of the range")
case("nan.txt", text(replace(7, b"3 -15.803 nan 1903.811 4765.178 905.396")), 7,
     "value 2 of point 3, `nan`, is not a finite number")
case("infinity.txt", text(replace(1, b"f inf")), 1, "`inf`, is not a finite number")
case("two_separators.txt", text(replace(11, b"7 17.817 -77.461 3102.065 3.517,488 915.447")), 11,
     "more than one decimal separator")
case("hex_number.txt", text(replace(2, b"pp 0x10 0")), 2, "`0x10`, is not a number")
case("letters.txt", text(replace(8, b"4 -14.876 86.594 1730.967 5061.563 nine")), 8,
     "value 5 of point 4, `nine`, is not a number \\(column Z\\)")
case("double_sign.txt", text(replace(4, b"approx 2400 4200 2800 0 --1 30")), 4,
     "value 5 of `approx`, `--1`, is not a number")

# Keywords.
case("f_zero.txt", text(replace(1, b"f 0")), 1, "must be > 0")
case("f_negative.txt", text(replace(1, b"f -153.010")), 1, "must be > 0")
case("f_no_value.txt", text(replace(1, b"f")), 1, "`f` takes 1 value")
case("f_two_values.txt", text(replace(1, b"f 153 154")), 1, "`f` takes 1 value .*not 2")
case("f_twice.txt", text(insert(3, b"f 152")), 3, "`f` is given twice \\(first on line 1\\)")
case("f_missing.txt", text(GOOD[1:]), 10, "without the principal distance")
case("pp_one_value.txt", text(replace(2, b"pp 0")), 2, "`pp` takes 2 values")
case("sigma_three.txt", text(replace(3, b"sigma 1 2 3")), 3, "`sigma` takes 1 value .* not 3")
case("sigma_negative.txt", text(replace(3, b"sigma -0.4")), 3, "must be > 0")
case("sigma_zero.txt", text(replace(3, b"sigma 0.4 0")), 3, "must be > 0")
case("approx_five.txt", text(replace(4, b"approx 2400 4200 2800 0 0")), 4,
     "`approx` takes 6 values .*not 5")
case("approx_twice.txt", text(insert(6, b"approx 2400 4200 2800 0 0 30")), 6,
     "`approx` is given twice \\(first on line 4\\)")
case("radial_four.txt", text(insert(3, b"radial 1e-5 0 0 0")), 3, "`radial` takes 1 to 3 values")
case("decentering_one.txt", text(insert(3, b"decentering 1e-6")), 3,
     "`decentering` takes 2 values")
case("affinity_three.txt", text(insert(3, b"affinity 1 2 3")), 3, "`affinity` takes 2 values")
case("image_two.txt", text(insert(3, b"image 4000 3000")), 3, "`image` takes 3 values")
case("image_zero_pixel.txt", text(insert(3, b"image 4000 3000 0")), 3, "must be > 0")
case("sigma_ground_two.txt", text(insert(4, b"sigma_ground 0.1 0.2")), 4,
     "`sigma_ground` takes 1 value .* not 2")
case("sigma_ground_negative.txt", text(insert(4, b"sigma_ground -0.1")), 4, "must be >= 0")
case("prior_five.txt", text(insert(5, b"prior 2400 4200 2800 0 0")), 5, "`prior` takes 6 values")
case("prior_sigma_zero.txt",
     text(insert(6, b"prior_sigma 0 1 1 - - -", insert(5, b"prior 2400 4200 2800 - - -"))), 6,
     "standard deviation of X0 must be > 0")
case("prior_without_sigma.txt", text(insert(5, b"prior 2400 4200 2800 0 0 30")), 5,
     "`prior` needs `prior_sigma`")
case("prior_sigma_without_prior.txt", text(insert(5, b"prior_sigma 1 1 1 0.1 0.1 0.1")), 5,
     "`prior_sigma` without `prior`")
case("prior_half.txt",
     text(insert(6, b"prior_sigma 1 1 1 - - -", insert(5, b"prior 2400 4200 2800 0 - -"))), 5,
     "the prior on omega needs both a value and a std dev")
case("fix_unknown.txt", text(insert(5, b"fix X0 yaw")), 5, "`fix`: unknown parameter `yaw`")
case("fix_twice.txt", text(insert(5, b"fix kappa kappa")), 5, "`kappa` is named twice")
case("fix_empty.txt", text(insert(5, b"fix")), 5, "`fix` takes the names of parameters")
case("fix_no_approx.txt", text(insert(4, b"fix kappa", GOOD[:3] + ROWS)), 4,
     "`fix` holds parameters at the approximation: add an `approx` line")
case("estimate_unknown.txt", text(insert(5, b"estimate f K4")), 5,
     "`estimate`: unknown parameter `K4`")
case("estimate_empty.txt", text(insert(5, b"estimate")), 5, "`estimate` takes the names")
case("misspelt_keyword.txt", text(replace(4, b"aprox 2400 4200 2800 0 0 30")), 4,
     "did you mean `approx`")

# Columns and point rows.
case("columns_unknown.txt", text(insert(5, b"columns id x y X Y Z sigma")), 5,
     "unknown column `sigma`")
case("columns_twice.txt", text(insert(5, b"columns id x y X Y Z x")), 5, "`x` is named twice")
case("columns_missing_Z.txt", text(insert(5, b"columns id x y X Y")), 5, "must name `Z`")
case("columns_after_rows.txt", text(insert(8, b"columns id x y X Y Z")), 8,
     "must come before the point rows \\(the first is on line 5\\)")
case("columns_sy_alone.txt", text(insert(5, b"columns id x y X Y Z sy")), 5, "`sy` needs `sx`")
case("columns_rxy_alone.txt", text(insert(5, b"columns id x y X Y Z rxy")), 5,
     "`rxy` needs `sx`")
case("columns_sZ_alone.txt", text(insert(5, b"columns id x y X Y Z sZ")), 5,
     "`sY` and `sZ` need `sX`")
case("columns_given_twice.txt",
     text(insert(6, b"columns id x y X Y Z", insert(5, b"columns id x y X Y Z"))), 6,
     "`columns` is given twice")
WITH_SIGMA = [b"columns id x y X Y Z sx sy rxy sX sY sZ use"] + [
    r + b" 0.4 0.4 0 - - - control" for r in ROWS]
case("row_sx_zero.txt", text(HEAD + replace(4, ROWS[2] + b" 0 0.4 0 - - - control", WITH_SIGMA)),
     8, "point 3: sx must be > 0")
case("row_rxy_one.txt", text(HEAD + replace(6, ROWS[4] + b" 0.4 0.4 1 - - - control", WITH_SIGMA)),
     10, "point 5: rxy must lie in \\(-1, 1\\)")
case("row_sX_negative.txt",
     text(HEAD + replace(2, ROWS[0] + b" 0.4 0.4 0 -1 1 1 control", WITH_SIGMA)), 6,
     "point 1: sX must be >= 0")
case("row_sx_half.txt", text(HEAD + replace(3, ROWS[1] + b" 0.4 - 0 - - - control", WITH_SIGMA)),
     7, "point 2: give both sx and sy")
case("row_sXYZ_half.txt",
     text(HEAD + replace(8, ROWS[6] + b" 0.4 0.4 0 1 - 1 control", WITH_SIGMA)), 12,
     "point 7: give all of sX sY sZ")
case("row_use_bad.txt", text(HEAD + replace(5, ROWS[3] + b" 0.4 0.4 0 - - - maybe", WITH_SIGMA)),
     9, "point 4: `use` is `control`, `check` or `off`, not `maybe`")
case("row_five_fields.txt", text(replace(9, b"5 -53.442 -28.298 2039.821 3603.992")), 9,
     "a point row has 6 fields .*`5` is followed by 4 values")
case("row_seven_fields.txt", text(replace(10, ROWS[5] + b" 1.0")), 10,
     "`6` is followed by 6 values")
case("duplicate_id.txt", text(replace(10, b"2 -104.090 6.251 1298.400 3665.744 935.397")), 10,
     "point id `2` is used twice: first on line 6, again on line 10")
case("duplicate_before_error.txt",
     text(replace(11, b"7 17.817 x 3102.065 3517.488 915.447",
                  replace(8, b"1 -14.876 86.594 1730.967 5061.563 911.622"))), 8,
     "point id `1` is used twice")
case("keyword_like_id.txt", text(insert(5, b"distortion 0.0001 0 0 0 0   # k1 k2 p1 p2 k3")), 5,
     "the id `distortion`, but `distortion` names a camera parameter")
case("no_control_points.txt",
     text(HEAD + [b"columns id x y X Y Z use"] + [r + b" check" for r in ROWS]), 12,
     "without any point rows used as control")
case("two_control_points.txt",
     text(HEAD + [b"columns id x y X Y Z use"] + [r + (b" control" if i < 2 else b" off")
                                                 for i, r in enumerate(ROWS)]), 12,
     "only 2 points used as control")

# Plans (`columns` without x y): the ground points only, projected at the planned pose.
PLAN_ROWS = [b" ".join(r.split()[:1] + r.split()[3:]) for r in ROWS]  # id X Y Z
case("plan_without_approx.txt",
     text(HEAD[:3] + [b"columns id X Y Z"] + PLAN_ROWS), 5,
     "a plan \\(`columns` without `x y`\\) needs the planned pose: add an `approx` line")
case("plan_x_without_y.txt", text(HEAD + [b"columns id x X Y Z"] + PLAN_ROWS), 5,
     "give both `x` and `y`, or neither")
case("plan_with_sx.txt", text(HEAD + [b"columns id X Y Z sx"] + [r + b" 0.1" for r in PLAN_ROWS]),
     5, "a plan \\(no `x y`\\) has no measured photo coordinates")
case("plan_point_behind.txt",
     text(HEAD + [b"columns id X Y Z"] + PLAN_ROWS[:6] + [b"7 3102.065 3517.488 2900"]), 12,
     "point 7 is behind the camera at the planned pose")
case("plan_point_off_image.txt",
     # 2000 px of 0.05 mm: ±50 mm, and point 1 lies near x = 58 mm (the exercise's photo)
     text(HEAD[:3] + [b"image 2000 2000 0.05", HEAD[3], b"columns id X Y Z"] + PLAN_ROWS), 7,
     "point 1 projects at \\(column 2[0-9.]+, row [0-9.]+\\), off the image of `image`")

# A plan whose pose, 20 m above point 1 looking straight down, sees point 6 (1980 m away, 4.6 m
# below the camera) nearly 90 degrees off the axis; and one so far away that the points lie
# within 0.5 degrees of the axis.
case("plan_wide_angle.txt",
     text(HEAD[:3] + [b"approx 3027.941 4629.186 940 0 0 30", b"columns id X Y Z"] +
          PLAN_ROWS), 11,
     "at the planned pose point 6 is seen [0-9.]+.* off the optical axis \\(over 75")
case("plan_narrow_angle.txt",
     text(HEAD[:3] + [b"approx 2400 4200 1e7 0 0 30", b"columns id X Y Z"] + PLAN_ROWS), 4,
     "at the planned pose the points lie within [0-9.]+.* of the optical axis \\(under 0.5.*: "
     "check `approx`")


def main():
    with open("MANIFEST", "w", encoding="ascii") as manifest:
        manifest.write("# NAME LINE FRAGMENT (written by make_corpus.py)\n")
        for name, data, line, fragment in CASES:
            with open(name, "wb") as f:
                f.write(data)
            manifest.write(f"{name} {line} {fragment}\n")


if __name__ == "__main__":
    main()
