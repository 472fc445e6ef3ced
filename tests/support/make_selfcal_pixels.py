#!/usr/bin/env python3
"""Writes data/selfcal_pixels.txt: a synthetic close-range image (known truth) in pixels,
with lens distortion, for self-calibration of f x0 y0 K1 and check points. Pure Python, written
independently of the library: M = R(kappa) R(phi) R(omega), the ideal point
p = -f (Qx, Qy)/Qz and the observed point u solving u + Delta(u) = p by fixed-point iteration.
Usage: python3 tests/support/make_selfcal_pixels.py > data/selfcal_pixels.txt"""
import math
import random

from rotation import rotation  # tests/support/rotation.py

W, H, PS = 6000, 4000, 0.006  # px, px, mm
F, X0P, Y0P, K1 = 35.2, 0.11, -0.07, 8e-5  # the truth: mm, mm, mm, mm^-2
EOP = (1000.3, 2000.7, 101.2, 88.0, 3.0, -2.0)  # m, degrees
SIGMA_PX = 0.3


def observed(X):
    M = rotation(*[math.radians(a) for a in EOP[3:]])
    d = [X[i] - EOP[i] for i in range(3)]
    Q = [sum(M[r][c] * d[c] for c in range(3)) for r in range(3)]
    p = (-F * Q[0] / Q[2], -F * Q[1] / Q[2])
    u = p
    for _ in range(100):  # u = p - Delta(u)
        r2 = u[0] ** 2 + u[1] ** 2
        u = (p[0] - u[0] * K1 * r2, p[1] - u[1] * K1 * r2)
    return (X0P + u[0], Y0P + u[1]), Q[2]


rng = random.Random(5)
rows = []
while len(rows) < 40:
    X = (1000 + 9 * rng.uniform(-1, 1), 2020 + 3 * rng.uniform(-1, 1), 101 + 6 * rng.uniform(-1, 1))
    (x, y), qz = observed(X)
    if qz >= 0 or abs(x) > 17.5 or abs(y) > 11.5:
        continue
    col = x / PS + W / 2 + rng.gauss(0, SIGMA_PX)
    row = H / 2 - y / PS + rng.gauss(0, SIGMA_PX)
    rows.append((col, row, X))

print("# Synthetic close-range image in pixels (tests/support/make_selfcal_pixels.py), for")
print("# self-calibration. Truth: f = %.3f mm, x0 = %.3f mm, y0 = %.3f mm, K1 = %g mm^-2;" % (F, X0P, Y0P, K1))
print("# X0 Y0 Z0 = %.1f %.1f %.1f m, omega phi kappa = %.1f %.1f %.1f degrees;" % EOP)
print("# noise %.1f px on column and row. The last 6 points are check points." % SIGMA_PX)
print("f 35.0                       # start value [mm] (estimated)")
print("pp 0 0                       # start value [mm] (estimated)")
print("radial 0                     # K1 start value (estimated)")
print("image %d %d %g         # width, height [px], pixel size [mm]" % (W, H, PS))
print("sigma %g                      # [px]" % SIGMA_PX)
print("estimate f x0 y0 K1")
print("approx 1001 2000 101.5 89 3 -2")
print("columns id x y X Y Z use")
print("# id      column [px]  row [px]    X [m]       Y [m]       Z [m]     use")
for i, (c, r, X) in enumerate(rows):
    use = "check" if i >= len(rows) - 6 else "control"
    print("C%-3d %12.3f %12.3f %11.4f %11.4f %10.4f  %s" % (i + 1, c, r, X[0], X[1], X[2], use))
