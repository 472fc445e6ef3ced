#!/usr/bin/env python3
"""Writes data/colmap_model/: a small synthetic COLMAP sparse model in COLMAP's text format
(cameras.txt, images.txt, points3D.txt), with known poses: one SIMPLE_RADIAL camera, 5 photos on
an arc around 80 3D points, 0.5 px of noise on every 2D point, a 2D point without a 3D point in
each photo, photo 2 seeing one 3D point twice, photo 4 with a blunder of 25 px on its 7th 2D
point, and photo 5 with only 2 matches. The stored poses are the truth moved by up to 5 cm and
0.2 degrees (as a model from another adjustment would be). Pure Python, independent of the
library: X_cam = R(q) X + t (COLMAP's cam_from_world), u = f (a + a k r^2) + cx.
Usage: python3 tests/support/make_colmap_model.py data/colmap_model"""
import math
import os
import random
import sys

F, CX, CY, K = 1500.0, 1000.5, 750.25, -0.07
W, H = 2000, 1500
rng = random.Random(11)


def quat_to_matrix(w, x, y, z):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def matrix_to_quat(R):
    w = math.sqrt(max(0.0, 1 + R[0][0] + R[1][1] + R[2][2])) / 2
    return (w, (R[2][1] - R[1][2]) / (4 * w), (R[0][2] - R[2][0]) / (4 * w), (R[1][0] - R[0][1]) / (4 * w))


def look_at(C):
    z = [-c for c in C]
    n = math.sqrt(sum(v * v for v in z))
    z = [v / n for v in z]
    x = [z[1], -z[0], 0.0]  # z x (0, 0, 1)
    n = math.sqrt(sum(v * v for v in x))
    x = [v / n for v in x]
    y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
    return [x, y, z]


def mul(R, v):
    return [sum(R[r][c] * v[c] for c in range(3)) for r in range(3)]


def pixel(R, t, X):
    c = [a + b for a, b in zip(mul(R, X), t)]
    a, b = c[0] / c[2], c[1] / c[2]
    r2 = a * a + b * b
    return F * (a + a * K * r2) + CX, F * (b + b * K * r2) + CY


points = [(6 * rng.uniform(-1, 1), 4 * rng.uniform(-1, 1), 2 * rng.uniform(-1, 1)) for _ in range(80)]
images = []
for i in range(5):
    a = 0.5 * i - 1.0
    C = [15 * math.cos(a), 15 * math.sin(a), 3.0]
    R = look_at(C)
    t = [-v for v in mul(R, C)]
    obs = []
    for j, X in enumerate(points):
        u, v = pixel(R, t, X)
        if 0 < u < W and 0 < v < H:
            obs.append([u + rng.gauss(0, 0.5), v + rng.gauss(0, 0.5), j + 1])
    obs.append([10.0, 10.0, -1])
    if i == 1:
        obs.append([obs[0][0] + 0.8, obs[0][1] - 0.6, obs[0][2]])
    if i == 3:
        obs[6][0] += 25.0
    if i == 4:
        obs = obs[:2]
    # The stored pose: the truth turned by up to 0.2 degrees and moved by up to 5 cm.
    d = [math.radians(0.2) * rng.uniform(-1, 1) for _ in range(3)]
    Rd = [[1, -d[2], d[1]], [d[2], 1, -d[0]], [-d[1], d[0], 1]]
    q = matrix_to_quat([[sum(Rd[r][k] * R[k][c] for k in range(3)) for c in range(3)] for r in range(3)])
    n = math.sqrt(sum(v * v for v in q))
    q = [v / n for v in q]
    Rs = quat_to_matrix(*q)
    Cs = [c + 0.05 * rng.uniform(-1, 1) for c in C]
    ts = [-v for v in mul(Rs, Cs)]
    images.append((i + 1, q, ts, "IMG_%04d.JPG" % (101 + i), obs))

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "cameras.txt"), "w") as f:
    f.write("# A synthetic model (tests/support/make_colmap_model.py)\n")
    f.write("#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n")
    f.write("1 SIMPLE_RADIAL %d %d %r %r %r %r\n" % (W, H, F, CX, CY, K))
with open(os.path.join(out, "images.txt"), "w") as f:
    f.write("#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n")
    f.write("#   POINTS2D[] as (X, Y, POINT3D_ID)\n")
    for iid, q, t, name, obs in images:
        f.write("%d %.12f %.12f %.12f %.12f %.9f %.9f %.9f 1 %s\n" % ((iid,) + tuple(q) + tuple(t) + (name,)))
        f.write(" ".join("%.4f %.4f %d" % (u, v, p) for u, v, p in obs) + "\n")
with open(os.path.join(out, "points3D.txt"), "w") as f:
    f.write("#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n")
    for j, X in enumerate(points):
        track = []
        for iid, q, t, name, obs in images:
            track += ["%d %d" % (iid, k) for k, o in enumerate(obs) if o[2] == j + 1]
        f.write("%d %.6f %.6f %.6f 128 128 128 0.5 %s\n" % (j + 1, X[0], X[1], X[2], " ".join(track)))
