#!/usr/bin/env python3
"""Writes data/camera_opencv.txt: a synthetic image (known truth) of a camera of computer vision,
COLMAP's OPENCV model (fx fy cx cy k1 k2 p1 p2, the centre of the top-left pixel at (0.5, 0.5)),
with strong barrel distortion. Pure Python, written independently of the library: the camera
frame of computer vision is (Qx, -Qy, -Qz) of the photogrammetric image frame Q = M (X - X0),
M = R(kappa) R(phi) R(omega); (a, b) = (Xc/Zc, Yc/Zc) is distorted forward as COLMAP does and
u = fx a' + cx, v = fy b' + cy.
Usage: python3 tests/support/make_camera_pixels.py > data/camera_opencv.txt"""
import math
import random

from rotation import rotation  # tests/support/rotation.py

W, H, PS = 4000, 3000, 0.004  # px, px, mm (the pixel size only scales the report's mm)
CAM = (2850.0, 2862.0, 2003.2, 1497.6, -0.28, 0.11, 8e-4, -5e-4)  # fx fy cx cy k1 k2 p1 p2
EOP = (512310.4, 7402087.9, 912.6, 3.0, -5.0, 131.0)  # m, degrees
SIGMA_PX = 0.5


def pixel(X):
    M = rotation(*[math.radians(a) for a in EOP[3:]])
    d = [X[i] - EOP[i] for i in range(3)]
    Q = [sum(M[r][c] * d[c] for c in range(3)) for r in range(3)]
    xc, yc, zc = Q[0], -Q[1], -Q[2]
    a, b = xc / zc, yc / zc
    fx, fy, cx, cy, k1, k2, p1, p2 = CAM
    r2 = a * a + b * b
    radial = k1 * r2 + k2 * r2 * r2
    da = a * radial + 2 * p1 * a * b + p2 * (r2 + 2 * a * a)
    db = b * radial + 2 * p2 * a * b + p1 * (r2 + 2 * b * b)
    return fx * (a + da) + cx, fy * (b + db) + cy, zc


rng = random.Random(17)
rows = []
while len(rows) < 30:
    # Ground points on a terrain 800-900 m below the camera, +-40 m of relief.
    X = (EOP[0] + 200 * rng.uniform(-1, 1), EOP[1] + 160 * rng.uniform(-1, 1), 40 * rng.uniform(-1, 1))
    u, v, zc = pixel(X)
    if zc <= 0 or not (20 < u < W - 20 and 20 < v < H - 20):
        continue
    rows.append((u + rng.gauss(0, SIGMA_PX), v + rng.gauss(0, SIGMA_PX), X))

print("# Synthetic image of a camera of computer vision (tests/support/make_camera_pixels.py):")
print("# COLMAP's OPENCV model, rows in COLMAP's pixels. Truth: X0 Y0 Z0 = %.1f %.1f %.1f m," % EOP[:3])
print("# omega phi kappa = %.1f %.1f %.1f degrees; noise %.1f px on column and row." % (EOP[3:] + (SIGMA_PX,)))
print("image %d %d %g                 # width, height [px], pixel size [mm]" % (W, H, PS))
print("camera OPENCV " + " ".join("%g" % c for c in CAM))
print("sigma %g                           # [px]" % SIGMA_PX)
print("columns id x y X Y Z")
print("# id     column [px]   row [px]        X [m]          Y [m]       Z [m]")
for i, (u, v, X) in enumerate(rows):
    print("G%-3d %12.3f %10.3f %14.3f %14.3f %9.3f" % ((i + 1, u, v) + X))
