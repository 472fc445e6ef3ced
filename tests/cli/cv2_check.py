#!/usr/bin/env python3
"""The camera models against OpenCV itself: noise-free pixels from cv2.projectPoints (distCoeffs
of 4, 5, 8 and 12 coefficients) and cv2.fisheye.projectPoints, written as observation files with
`camera OPENCV_DISTCOEFFS` (OpenCV's pixels) and `camera OPENCV_FISHEYE` (COLMAP's pixels: OpenCV's
plus 0.5), must give back the pose they were made from, compared as the camera centre and the
rotation matrix M = diag(1, -1, -1) R_cv (the photogrammetric image frame is (x, -y, -z) of the
camera frame of computer vision). And a photo of data/colmap_model resected: the K, dist, rvec
and tvec of its JSON, given to cv2.projectPoints, must put every point on its adjusted
observation. Exit 77 (skipped) without OpenCV's Python bindings.
Usage: cv2_check.py RESECT WORK_DIR"""
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from rotation import rotation  # noqa: E402  (tests/support/rotation.py)

try:
    import cv2
    import numpy as np
except ImportError:
    print("OpenCV's Python bindings (python3-opencv) are not installed: skipped")
    sys.exit(77)

resect, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
W, H = 4000, 3000
K = np.array([[2850.0, 0, 2003.2], [0, 2862.0, 1497.6], [0, 0, 1]])
rvec = np.array([[0.31], [-2.6], [0.42]])
tvec = np.array([[12.0], [-7.5], [160.0]])
rng = np.random.default_rng(3)


def world_points(k_focal):
    """40 points seen 20-80 m in front of the camera, over the image."""
    R, _ = cv2.Rodrigues(rvec)
    pts = []
    while len(pts) < 40:
        u, v, z = rng.uniform(100, W - 100), rng.uniform(100, H - 100), rng.uniform(20, 80)
        xc = np.array([(u - K[0, 2]) / k_focal[0] * z, (v - K[1, 2]) / k_focal[1] * z, z])
        pts.append(R.T @ (xc - tvec.ravel()))
    return np.array(pts)


def check(name, camera_line, pixels, X):
    path = os.path.join(work, name + ".txt")
    with open(path, "w") as f:
        f.write("image %d %d 0.004\n%s\nsigma 0.001\nallow upward_view\ncolumns id x y X Y Z\n"
                % (W, H, camera_line))
        for i, (uv, x) in enumerate(zip(pixels, X)):
            f.write("P%d %.12f %.12f %.12f %.12f %.12f\n" % (i + 1, uv[0], uv[1], x[0], x[1], x[2]))
    out = subprocess.run([resect, "--json", path], capture_output=True, text=True)
    if out.returncode != 0:
        print(name, "failed:", out.stdout[-2000:], out.stderr)
        return False
    j = json.loads(out.stdout)
    e = j["eop"]
    M = np.array(rotation(*[math.radians(e[k]) for k in ("omega", "phi", "kappa")]))
    R, _ = cv2.Rodrigues(rvec)
    centre = -R.T @ tvec.ravel()
    dM = np.abs(M - np.diag([1.0, -1.0, -1.0]) @ R).max()
    dC = np.abs(np.array([e["X0"], e["Y0"], e["Z0"]]) - centre).max()
    ok = dM < 1e-9 and dC < 1e-6
    print("%-22s |dM| = %.2e, |dC| = %.2e m: %s" % (name, dM, dC, "ok" if ok else "DIFFERENT"))
    return ok


ok = True
for n in (4, 5, 8, 12):
    dist = np.array([-0.21, 0.08, 6e-4, -4e-4, -0.01, 0.02, -0.005, 0.001, 1e-3, -2e-4, -8e-4, 3e-4])[:n]
    X = world_points((K[0, 0], K[1, 1]))
    px, _ = cv2.projectPoints(X, rvec, tvec, K, dist)
    line = "camera OPENCV_DISTCOEFFS %.10g %.10g %.10g %.10g " % (K[0, 0], K[1, 1], K[0, 2], K[1, 2])
    ok &= check("distcoeffs_%d" % n, line + " ".join("%.10g" % d for d in dist),
                px.reshape(-1, 2), X)

D = np.array([0.05, -0.02, 0.004, -0.001])
Kf = K.copy()
Kf[0, 0], Kf[1, 1] = 1300.0, 1310.0
X = world_points((Kf[0, 0], Kf[1, 1]))
px, _ = cv2.fisheye.projectPoints(X.reshape(-1, 1, 3), rvec, tvec, Kf, D)
line = "camera OPENCV_FISHEYE %.10g %.10g %.10g %.10g " % (Kf[0, 0], Kf[1, 1], Kf[0, 2] + 0.5, Kf[1, 2] + 0.5)
ok &= check("fisheye_colmap_pixels", line + " ".join("%.10g" % d for d in D), px.reshape(-1, 2) + 0.5, X)

# The other way: a photo of a COLMAP model (data/colmap_model), resected; its JSON's camera as
# OpenCV takes it (input.camera.opencv: K, dist) with its rvec and tvec must project each
# ground point where resect's adjusted observation is: col + vx_px (COLMAP's pixels) less 0.5.
model = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "colmap_model")
out = subprocess.run([resect, "--json", "--colmap", model], capture_output=True, text=True)
first = json.loads(out.stdout.splitlines()[0])
cam = first["input"]["camera"]["opencv"]
cv = first["rotation"]["opencv"]
pts = [p for p in first["points"] if p["used"]]
X = np.array([[p["X"], p["Y"], p["Z"]] for p in pts])
px, _ = cv2.projectPoints(X, np.array(cv["rvec"]), np.array(cv["tvec"]), np.array(cam["K"]),
                          np.array(cam["dist"]))
adjusted = np.array([[p["col"] + p["vx_px"] - 0.5, p["row"] + p["vy_px"] - 0.5] for p in pts])
d = np.abs(px.reshape(-1, 2) - adjusted).max()
print("%-22s |d| = %.2e px: %s" % ("colmap_model K dist", d, "ok" if d < 1e-6 else "DIFFERENT"))
ok &= d < 1e-6
sys.exit(0 if ok else 1)
