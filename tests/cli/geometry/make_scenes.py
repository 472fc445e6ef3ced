#!/usr/bin/env python3
"""Writes the weak-geometry scenes of tests/cli/geometry: each a synthetic truth (a pose, a
camera and ground points), the photo coordinates projected from it by the collinearity
equations with M = R(kappa) R(phi) R(omega) and perturbed by a seeded Gaussian noise of the
file's sigma. The tests assert the status and the cause resect names, which follow from the
construction written in each file's header. Run in this directory: python3 make_scenes.py"""
import math
import random


def rotation(o, p, k):
    so, co, sp, cp, sk, ck = (math.sin(o), math.cos(o), math.sin(p), math.cos(p),
                              math.sin(k), math.cos(k))
    return [[cp * ck, co * sk + so * sp * ck, so * sk - co * sp * ck],
            [-cp * sk, co * ck - so * sp * sk, so * ck + co * sp * sk],
            [sp, -so * cp, co * cp]]


def project(M, c, f, X):
    d = [X[i] - c[i] for i in range(3)]
    q = [sum(M[r][i] * d[i] for i in range(3)) for r in range(3)]
    return -f * q[0] / q[2], -f * q[1] / q[2]


def write(name, header, f, pose, points, sigma, seed, extra="", written_f=None, user=False):
    """user: the file as a user wrote it, with f as written_f, no sigma and no approx."""
    rnd = random.Random(seed)
    M = rotation(*[math.radians(a) for a in pose[3:]])
    with open(name, "w") as out:
        out.write("".join("# " + line + "\n" for line in header.strip().split("\n")))
        out.write("# The truth: X0 Y0 Z0 = %g %g %g m, omega phi kappa = %g %g %g degrees.\n"
                  % tuple(pose))
        out.write("# Written by make_scenes.py (the photo coordinates projected from the truth"
                  " with noise of sigma).\n")
        if user:
            out.write("f %g\n%s" % (written_f, extra))
        else:
            out.write("f %g\nsigma %g\n%sapprox %s\n" % (f, sigma, extra,
                                                     " ".join("%g" % v for v in pose)))
        out.write("# id       x [mm]      y [mm]        X [m]        Y [m]       Z [m]\n")
        for i, X in enumerate(points):
            x, y = project(M, pose[:3], f, X)
            out.write("P%-3d %12.5f %11.5f %12.3f %12.3f %11.3f\n"
                      % (i + 1, x + rnd.gauss(0, sigma), y + rnd.gauss(0, sigma), *X))


# Six control points within about 1 m of a 1200 m line (width/length about 0.2 %).
write("near_line.txt", """Weak geometry: six control points within about 1 m of a line 1200 m long.
The adjustment converges but N is ill-conditioned; the cause is the line, not a danger cylinder.""",
      153, (50, 300, 2400, 1, -2, 20),
      [(-600 + 240 * i, ((-1) ** i) * (1 if i % 3 else 0.5), 900 + 3 * i) for i in range(6)],
      0.005, 1)

# A flat field seen obliquely, with f, x0 and y0 estimated: 9 parameters from a homography's 8.
write("flat_oblique_selfcal.txt", """Self-calibration the geometry cannot support: twenty control points on the plane Z = 50 m seen
obliquely (omega = 35 degrees) with f, x0 and y0 estimated. One image of a plane determines eight
parameters (a homography), the pose and f, x0, y0 are nine: refused, naming the flat field.""",
      120, (100, -900, 1200, 35, 5, 3),
      [(x, y, 50) for x in (-400, -200, 0, 200, 400) for y in (-400, -100, 200, 400)],
      0.003, 3, "estimate f x0 y0\n")

# Five points, four interior parameters: redundancy 0.
write("few_points_selfcal.txt", """Self-calibration with too few points: five control points (ten observations) for the six
exterior and four interior parameters (f x0 y0 K1), a redundancy of 0.""",
      100, (20, 10, 1500, 2, 3, 10),
      [(-300, -200, 10), (250, -250, 40), (300, 280, 5), (-280, 300, 60), (0, 0, 120)],
      0.003, 4, "estimate f x0 y0 K1\n")

# Eight points 100 m across seen from 50 km with f = 300 mm: a 0.07 degree bundle.
write("narrow_bundle.txt", """Weak geometry: eight control points 100 m across seen from 50 km with f = 300 mm, so that the
rays lie within about 0.07 degrees of each other; a shift of the camera and a rotation move the
photo points alike (ill-conditioned).""",
      300, (10, -20, 50000, 0.5, -0.3, 15),
      [(-40, -35, 3), (38, -30, 12), (45, 41, 0), (-36, 44, 8), (2, -3, 20), (20, 10, 5),
       (-15, 25, 15), (30, -5, 2)],
      0.002, 5, "allow narrow_angle   # a half field of view of 0.07 degrees is meant\n")

# phi = 90 degrees: omega and kappa turn about the same axis.
# The optical axis -m3 = -(sin phi, -sin omega cos phi, cos omega cos phi) is -X at phi = 90°: the
# camera at X = 100 m looks back at the points near X = 0.
write("gimbal_lock.txt", """Gimbal lock: a terrestrial photo whose optical axis is horizontal along -X (phi = 90 degrees),
where omega and kappa turn about the same axis and the normal matrix is singular at the
approximation; the attitude itself is well determined by these eight points.""",
      50, (100, 0, 10, 0, 90, 0),
      [(0, -20, 0), (5, 25, 3), (-8, 10, 18), (10, -15, 22), (0, 0, 10), (-5, 18, 5), (12, 5, 14),
       (3, -8, 2)],
      0.002, 6)

# f = 100 mm written in cm, without sigma: no test can call the fit poor, but its scale can.
write("../screening/f_in_cm_no_sigma.txt", """f in cm, without sigma: a terrestrial photo (f = 100 mm, 36 x 24 mm) of a quarry face 100-160 m
away, its f written as 10 (cm) and no sigma. A half field of view of 65 degrees is plausible,
but the photo residuals of the best fit are over 20 % of the photo's size, which no measurement
is: poor_fit (exit 1), a systematic error.""",
      100, (0, 0, 1.6, 95, 1, 2),
      [(-20.828, 142.503, 24.504), (-12.733, 125.891, 12.117), (3.351, 104.355, 17.629),
       (-22.362, 122.468, 20.81), (9.344, 156.365, 6.353), (12.262, 100.778, 0.528),
       (-0.826, 120.795, 24.081), (-11.456, 100.87, 8.343), (-14.405, 128.628, 10.655),
       (-11.929, 112.461, 4.401), (-2.991, 101.162, 5.708), (13.322, 137.155, 15.868)],
      0.003, 1, written_f=10, user=True)

# Self-calibration of f from six points: redundancy 5 for 7 unknowns (allowed: r >= 2k = 2).
write("selfcal_six_points.txt", """Self-calibration of f from six points at 100-160 m depth of a quarry face (f = 100 mm, given
as its true value): 12 observations, 7 unknowns, redundancy 5 < 7. Allowed, with a warning that
the self-calibration rests on few observations; f given as the truth tests not significant.""",
      100, (0, 0, 1.6, 95, 1, 2),
      [(-20.828, 142.503, 24.504), (-12.733, 125.891, 12.117), (3.351, 104.355, 17.629),
       (-22.362, 122.468, 20.81), (9.344, 156.365, 6.353), (12.262, 100.778, 0.528)],
      0.002, 8, "estimate f\n")
