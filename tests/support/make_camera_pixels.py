#!/usr/bin/env python3
"""Writes data/camera_opencv.txt: a synthetic image (known truth) of a camera of computer vision,
COLMAP's OPENCV model (fx fy cx cy k1 k2 p1 p2, the centre of the top-left pixel at (0.5, 0.5)),
with strong barrel distortion. Pure Python, written independently of the library: the camera
frame of computer vision is (Qx, -Qy, -Qz) of the photogrammetric image frame Q = M (X - X0),
M = R(kappa) R(phi) R(omega); (a, b) = (Xc/Zc, Yc/Zc) is distorted forward as COLMAP does and
u = fx a' + cx, v = fy b' + cy.
With --selfcal it writes data/camera_selfcal.txt instead: a close-range calibration field
(120 points 6-14 m deep over the whole image, 0.3 px of noise) whose file estimates every
parameter of the OPENCV model with the pose.
With --fold it writes tests/cli/camera_fold.txt: an OPENCV_FISHEYE camera whose distortion
folds over 1190 px from the principal point (an equidistant fisheye of this focal
length would reach the corners at 72°) (theta_d(theta) peaks at theta = 0.63 rad), 40
noise-free points inside 0.5 rad of the axis, and `estimate cx cy`: the adjusted model cannot
be inverted at the image corners.
With --fov it writes data/camera_fov.txt: the calibration field of --selfcal seen by COLMAP's
FOV camera (fx fy cx cy omega: x = u*atan(2r*tan(omega/2))/(omega*r)), every parameter
estimated.
Usage: python3 tests/support/make_camera_pixels.py > data/camera_opencv.txt
       python3 tests/support/make_camera_pixels.py --selfcal > data/camera_selfcal.txt
       python3 tests/support/make_camera_pixels.py --fold > tests/cli/camera_fold.txt
       python3 tests/support/make_camera_pixels.py --fov > data/camera_fov.txt"""
import math
import random
import sys

from rotation import rotation  # tests/support/rotation.py

W, H, PS = 4000, 3000, 0.004  # px, px, mm (the pixel size only scales the report's mm)
CAM = (2850.0, 2862.0, 2003.2, 1497.6, -0.28, 0.11, 8e-4, -5e-4)  # fx fy cx cy k1 k2 p1 p2
EOP = (512310.4, 7402087.9, 912.6, 3.0, -5.0, 131.0)  # m, degrees
SIGMA_PX = 0.5
FOV = "--fov" in sys.argv
SELFCAL = "--selfcal" in sys.argv or FOV
FOLD = "--fold" in sys.argv
if FOLD:  # COLMAP's OPENCV_FISHEYE: fx fy cx cy k1 k2 k3 k4 of theta^2 ... theta^8
    CAM = (2000.0, 2000.0, 2000.0, 1500.0, 0.1165, -1.821, 10.87, -19.94)
    EOP = (100.0, 200.0, 60.0, 0.0, 0.0, 20.0)
if SELFCAL:  # a wall of targets 10 m in front of a horizontal camera looking north
    CAM = (2850.0, 2862.0, 2003.2, 1497.6, -0.12, 0.05, 4e-4, -3e-4)
    EOP = (1000.0, 2000.0, 101.5, 90.0, 0.0, 0.0)
    SIGMA_PX = 0.3
if FOV:
    CAM = (2000.0, 2010.0, 2001.5, 1499.25, 0.9)


def pixel(X):
    M = rotation(*[math.radians(a) for a in EOP[3:]])
    d = [X[i] - EOP[i] for i in range(3)]
    Q = [sum(M[r][c] * d[c] for c in range(3)) for r in range(3)]
    xc, yc, zc = Q[0], -Q[1], -Q[2]
    a, b = xc / zc, yc / zc
    if FOV:
        fx, fy, cx, cy, w = CAM
        r = math.hypot(a, b)
        s = math.atan(2 * r * math.tan(w / 2)) / (w * r) if r > 0 else 2 * math.tan(w / 2) / w
        return fx * a * s + cx, fy * b * s + cy, zc
    if FOLD:
        fx, fy, cx, cy, k1, k2, k3, k4 = CAM
        r = math.hypot(a, b)
        t = math.atan(r)
        td = t * (1 + k1 * t**2 + k2 * t**4 + k3 * t**6 + k4 * t**8)
        s = td / r if r > 0 else 1.0
        return fx * a * s + cx, fy * b * s + cy, zc
    fx, fy, cx, cy, k1, k2, p1, p2 = CAM
    r2 = a * a + b * b
    radial = k1 * r2 + k2 * r2 * r2
    da = a * radial + 2 * p1 * a * b + p2 * (r2 + 2 * a * a)
    db = b * radial + 2 * p2 * a * b + p1 * (r2 + 2 * b * b)
    return fx * (a + da) + cx, fy * (b + db) + cy, zc


rng = random.Random(17)
rows = []
while len(rows) < (120 if SELFCAL else 40 if FOLD else 30):
    if FOLD:
        # Ground points 40-60 m below, within 0.5 rad of the nadir.
        t, az, h = 0.5 * math.sqrt(rng.random()), rng.uniform(0, 2 * math.pi), rng.uniform(40, 60)
        X = (EOP[0] + h * math.tan(t) * math.cos(az), EOP[1] + h * math.tan(t) * math.sin(az),
             EOP[2] - h)
    elif SELFCAL:
        # Targets on a field 6-14 m in front of the camera (north, +Y), filling the image.
        depth = rng.uniform(6, 14)
        X = (EOP[0] + depth * rng.uniform(-0.75, 0.75), EOP[1] + depth,
             EOP[2] + depth * rng.uniform(-0.55, 0.55))
    else:
        # Ground points on a terrain 800-900 m below the camera, +-40 m of relief.
        X = (EOP[0] + 200 * rng.uniform(-1, 1), EOP[1] + 160 * rng.uniform(-1, 1),
             40 * rng.uniform(-1, 1))
    u, v, zc = pixel(X)
    if zc <= 0 or not (20 < u < W - 20 and 20 < v < H - 20):
        continue
    noise = 0 if FOLD else SIGMA_PX
    rows.append((u + rng.gauss(0, noise), v + rng.gauss(0, noise), X))

if FOLD:
    print("# Synthetic image of a fisheye whose distortion folds over inside the image")
    print("# (tests/support/make_camera_pixels.py --fold); truth: camera OPENCV_FISHEYE")
    print("# " + " ".join("%g" % c for c in CAM) + ", the pose %g %g %g m, %g %g %g degrees." % EOP)
elif SELFCAL:
    print("# Synthetic image of a calibration field (tests/support/make_camera_pixels.py %s):"
          % ("--fov" if FOV else "--selfcal"))
    print("# COLMAP's %s model, every parameter estimated with the pose. Truth: camera %s"
          % (("FOV",) * 2 if FOV else ("OPENCV",) * 2))
    print("# " + " ".join("%g" % c for c in CAM) + ";")
else:
    print("# Synthetic image of a camera of computer vision (tests/support/make_camera_pixels.py):")
    print("# COLMAP's OPENCV model, rows in COLMAP's pixels. Truth: X0 Y0 Z0 = %.1f %.1f %.1f m," % EOP[:3])
if FOLD:
    pass
elif SELFCAL:
    print("# X0 Y0 Z0 = %.1f %.1f %.1f m, omega phi kappa = %.1f %.1f %.1f degrees;" % EOP)
    print("# noise %.1f px on column and row." % SIGMA_PX)
else:
    print("# omega phi kappa = %.1f %.1f %.1f degrees; noise %.1f px on column and row." % (EOP[3:] + (SIGMA_PX,)))
print("image %d %d %g                 # width, height [px], pixel size [mm]" % (W, H, PS))
if FOLD:
    print("camera OPENCV_FISHEYE " + " ".join("%g" % c for c in CAM))
    print("estimate cx cy")
    print("approx %g %g %g %g %g %g" % EOP)
elif SELFCAL:  # the start: a nominal camera without distortion
    if FOV:
        print("camera FOV 1950 1950 2000 1500 0.5")
        print("estimate fx fy cx cy omega")
    else:
        print("camera OPENCV 2800 2800 2000 1500 0 0 0 0")
        print("estimate fx fy cx cy k1 k2 p1 p2")
    print("approx %.1f %.1f %.1f %.1f %.1f %.1f" % (EOP[0] + 0.3, EOP[1] - 0.2, EOP[2] + 0.1, 89.0, 1.0, 0.5))
else:
    print("camera OPENCV " + " ".join("%g" % c for c in CAM))
print("sigma %g                           # [px]" % (0.0105 if FOLD else SIGMA_PX))
print("columns id x y X Y Z")
print("# id     column [px]   row [px]        X [m]          Y [m]       Z [m]")
for i, (u, v, X) in enumerate(rows):
    print("G%-3d %12.3f %10.3f %14.3f %14.3f %9.3f" % ((i + 1, u, v) + X))
