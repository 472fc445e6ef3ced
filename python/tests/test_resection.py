"""Tests of the Python module resection, run by ctest ("python: pytest").

Numbers come from independent sources: the exercise's reference solution (the source
document's seven points, tests/support/exercise.hpp), the synthetic truth of seeded scenes, and
cv2.solvePnP where OpenCV's Python bindings are installed (skipped otherwise).
"""

import gc
import os
import subprocess
import sys
import threading
import tracemalloc

import numpy as np
import pytest

import resection

DATA = os.environ.get("RESECTION_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data"))

# The exercise: x y [mm], X Y Z [m]; f = 153.010 mm, σ = 0.40 mm.
EXERCISE = np.array(
    [
        [57.880, 3.726, 3027.941, 4629.186, 920.184],
        [76.097, 48.110, 2953.797, 5222.251, 903.042],
        [-15.803, 58.601, 1903.811, 4765.178, 905.396],
        [-14.876, 86.594, 1730.967, 5061.563, 911.622],
        [-53.442, -28.298, 2039.821, 3603.992, 918.265],
        [-104.090, 6.251, 1298.400, 3665.744, 935.397],
        [17.817, -77.461, 3102.065, 3517.488, 915.447],
    ]
)
APPROX = (2400, 4200, 2800, 0, 0, 30)
# The reference solution of the exercise (tests/support/exercise.hpp): X0 Y0 Z0 [m], angles [deg].
REF_EOP = np.array([2429.34841, 4225.86489, 2800.53224, 0.2001848, -0.1179753, 30.0802019])
REF_STD = np.array([10.6189, 11.1217, 2.92535, 0.296453, 0.284448, 0.0845079])
REF_STD_APRIORI = np.array([14.2228, 14.8961, 3.91815, 0.397062, 0.380983, 0.113188])
REF_SIGMA0_SQUARED = 0.557436


def solve_exercise(**kw):
    return resection.solve(EXERCISE[:, :2], EXERCISE[:, 2:], f=153.010, sigma=0.40, approx=APPROX, **kw)


def check_exercise(r):
    assert r.status == "converged" and r.usable
    assert np.allclose(r.eop.as_array()[:3], REF_EOP[:3], atol=1e-4)
    assert np.allclose(r.eop.as_array()[3:], REF_EOP[3:], atol=1e-6)
    assert r.sigma0_squared == pytest.approx(REF_SIGMA0_SQUARED, abs=1e-6)
    assert np.allclose(r.std, REF_STD, rtol=1e-5)
    assert np.allclose(r.std_apriori, REF_STD_APRIORI, rtol=1e-5)
    assert r.redundancy == 8


def test_exercise_against_its_reference():
    r = solve_exercise()
    check_exercise(r)
    X0, Y0, Z0, omega, phi, kappa = r.eop  # a sequence of six values
    assert kappa == pytest.approx(30.0802019, abs=1e-6)
    # the covariances in m and degrees: their diagonals are the squared std devs
    assert np.allclose(np.sqrt(np.diag(r.covariance)), r.std)
    assert np.allclose(np.sqrt(np.diag(r.covariance_apriori)), r.std_apriori)
    assert np.allclose(r.covariance, r.covariance_apriori * r.sigma0_squared)
    assert r.correlation[0, 4] == pytest.approx(0.990938, abs=1e-5)
    assert r.residuals.shape == (7, 2)
    assert r.residuals[3, 0] == pytest.approx(-0.676495, abs=1e-5)  # vx of point 4 [mm]
    assert r.iterations > 0


def test_without_approximation_the_closed_form_start():
    r = resection.solve(EXERCISE[:, :2], EXERCISE[:, 2:], f=153.010, sigma=0.40)
    check_exercise(r)
    assert r.approximation_source == "closed_form"


def test_read_the_exercise_file():
    problems = resection.read(os.path.join(DATA, "exercise.txt"))
    assert len(problems) == 1
    p = problems[0]
    assert p.num_points == 7 and p.f == pytest.approx(153.010)
    assert p.approx.kappa == pytest.approx(30.0)
    check_exercise(resection.solve(p))


def test_pixels_give_the_same_answer():
    W, H, ps = 11500.0, 11500.0, 0.02  # px, px, mm
    col = EXERCISE[:, 0] / ps + W / 2
    row = H / 2 - EXERCISE[:, 1] / ps
    r = resection.solve(np.column_stack([col, row]), EXERCISE[:, 2:], f=153.010,
                        sigma=0.40 / ps, approx=APPROX, image=(W, H, ps))
    check_exercise(r)
    assert np.allclose(r.residuals_px[:, 0], r.residuals[:, 0] / ps)
    assert np.allclose(r.residuals_px[:, 1], -r.residuals[:, 1] / ps)  # rows grow downwards


def test_layouts_read_in_place_or_converted_once():
    base = solve_exercise().eop.as_array()
    wide = np.asfortranarray(EXERCISE)  # column-major: strided views, no copy
    r = resection.solve(wide[:, :2], wide[:, 2:], f=153.010, sigma=0.40, approx=APPROX)
    assert np.array_equal(r.eop.as_array(), base)
    every_other = np.repeat(EXERCISE, 2, axis=0)[::2]  # a row stride of two rows
    assert not every_other.flags.c_contiguous
    r = resection.solve(every_other[:, :2], every_other[:, 2:], f=153.010, sigma=0.40, approx=APPROX)
    assert np.array_equal(r.eop.as_array(), base)
    r = resection.solve(EXERCISE[:, :2].tolist(), EXERCISE[:, 2:].astype(np.float32), f=153.010,
                        sigma=0.40, approx=APPROX)  # lists and float32: converted
    assert np.allclose(r.eop.as_array()[:3], base[:3], atol=0.05)


def test_the_problem_reads_the_callers_array_and_keeps_it_alive():
    image = EXERCISE[:, :2].copy()
    p = resection.Problem(image, EXERCISE[:, 2:].copy(), f=153.010, sigma=0.40, approx=APPROX)
    del image
    gc.collect()
    check_exercise(resection.solve(p))
    # In place: a change of the caller's array after the Problem was made is seen by the solve.
    image = EXERCISE[:, :2].copy()
    p = resection.Problem(image, EXERCISE[:, 2:], f=153.010, sigma=0.40, approx=APPROX)
    image[3, 0] += 0.5
    assert resection.solve(p).residuals[3, 0] != pytest.approx(-0.676495, abs=1e-3)


def test_a_blunder_is_flagged_by_the_quality_control():
    rng = np.random.default_rng(4)
    image, ground, truth = scene(rng, 30)
    image[12] += (0.06, -0.04)  # 15σ of 0.005 mm... in mm: σ = 0.005
    r = resection.solve(image, ground, f=152.0, sigma=0.005, approx=truth + (20, -20, 30, 1, -1, 1))
    assert r.usable
    q = r.quality
    assert q.computed and q.worst_point == 12 and q.flagged[12]
    assert q.redundancy.shape == (30, 2) and np.all((q.redundancy >= 0) & (q.redundancy <= 1))
    assert q.redundancy.sum() == pytest.approx(2 * 30 - 6, rel=1e-9)  # Σ r_i = n − u
    assert np.all(q.mdb > 0)
    assert not q.global_test["passed"]


def test_a_blunder_is_screened_out_by_snooping_and_robust_estimation():
    rng = np.random.default_rng(5)
    image, ground, truth = scene(rng, 30)
    image[12] += (0.06, -0.04)
    ids = [f"P{k}" for k in range(30)]
    for screening in (resection.snooping(image, ground, f=152.0, sigma=0.004, ids=ids),
                      resection.robust(image, ground, f=152.0, sigma=0.004, ids=ids),
                      resection.robust(image, ground, f=152.0, sigma=0.004, ids=ids, function="huber")):
        assert screening.result.usable
        assert [r["row"] for r in screening.rejected] == [12]
        assert screening.rejected[0]["id"] == "P12"
        assert 12 not in screening.kept and len(screening.kept) == 29
        assert screening.result.residuals.shape == (29, 2)
        assert screening.result.quality.computed and not screening.result.quality.flagged.any()
        assert np.allclose(screening.result.eop.as_array()[:3], truth[:3], atol=0.5)
    with pytest.raises(ValueError, match="function must be"):
        resection.robust(image, ground, f=152.0, sigma=0.004, function="cauchy")


def scene(rng, n, noise=0.004):
    """A near-vertical photo: f = 152 mm, 1500 m above ±50 m of terrain; returns image (n, 2)
    [mm], ground (n, 3) [m] and the true EOP (m, degrees)."""
    truth = np.array([1000.0 + rng.uniform(-50, 50), 2000.0 + rng.uniform(-50, 50), 1600.0,
                      rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-180, 180)])
    ground = np.column_stack([truth[0] + rng.uniform(-700, 700, n), truth[1] + rng.uniform(-700, 700, n),
                              rng.uniform(-50, 50, n)])
    w, p, k = np.radians(truth[3:])
    Rw = np.array([[1, 0, 0], [0, np.cos(w), np.sin(w)], [0, -np.sin(w), np.cos(w)]])
    Rp = np.array([[np.cos(p), 0, -np.sin(p)], [0, 1, 0], [np.sin(p), 0, np.cos(p)]])
    Rk = np.array([[np.cos(k), np.sin(k), 0], [-np.sin(k), np.cos(k), 0], [0, 0, 1]])
    M = Rk @ Rp @ Rw
    Q = (ground - truth[:3]) @ M.T
    image = -152.0 * Q[:, :2] / Q[:, 2:3] + rng.normal(0, noise, (n, 2))
    return image, ground, truth


def test_synthetic_truth_and_the_rotation_conventions():
    rng = np.random.default_rng(7)
    image, ground, truth = scene(rng, 50)
    r = resection.solve(image, ground, f=152.0, sigma=0.004)
    assert r.usable
    assert np.allclose(r.eop.as_array()[:3], truth[:3], atol=0.5)
    M = r.rotation_matrix
    assert np.allclose(M @ M.T, np.eye(3), atol=1e-12)
    w, x, y, z = r.quaternion
    Q = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    assert np.allclose(Q, M, atol=1e-12)
    rvec, tvec = r.to_opencv()
    theta = np.linalg.norm(rvec)
    a = rvec / theta
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    R_cv = np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K  # Rodrigues
    assert np.allclose(R_cv, np.diag([1, -1, -1]) @ M, atol=1e-12)
    C = r.eop.as_array()[:3]
    assert np.allclose(tvec, -R_cv @ C, rtol=1e-12, atol=1e-9)


def test_the_same_answer_as_cv2_solvepnp():
    cv2 = pytest.importorskip("cv2")
    for seed in range(5):
        rng = np.random.default_rng(100 + seed)
        image, ground, truth = scene(rng, 40)
        start = truth + (15, -10, 20, 0.5, -0.5, 1.0)
        r = resection.solve(image, ground, f=152.0, sigma=0.004, approx=start)
        assert r.usable
        # OpenCV's frame: pixel (x, -y) with fx = fy = f, cx = cy = 0, from the same start.
        g = ground.mean(axis=0)
        s = resection.solve(image, ground, f=152.0, sigma=0.004, approx=start, max_iterations=0)
        rvec0, tvec0 = s.to_opencv()
        R0 = cv2.Rodrigues(rvec0)[0]
        tvec0 = (tvec0 + R0 @ g).reshape(3, 1)  # the ground reduced to g, as for cv2
        K = np.array([[152.0, 0, 0], [0, 152.0, 0], [0, 0, 1]])
        ok, rvec, tvec = cv2.solvePnP((ground - g).reshape(-1, 1, 3), (image * (1, -1)).reshape(-1, 1, 2),
                                      K, None, rvec0.reshape(3, 1).copy(), tvec0, True,
                                      cv2.SOLVEPNP_ITERATIVE)
        assert ok
        R = cv2.Rodrigues(rvec)[0]
        C = -R.T @ tvec.ravel() + g
        assert np.allclose(C, r.eop.as_array()[:3], atol=1e-4)
        assert np.allclose(np.diag([1, -1, -1]) @ R, r.rotation_matrix, atol=1e-8)


def test_bad_arguments_raise_value_error():
    xy, XYZ = EXERCISE[:, :2], EXERCISE[:, 2:]
    with pytest.raises(ValueError, match=r"image_xy must have shape \(n, 2\)"):
        resection.solve(EXERCISE, XYZ, f=153.0)
    with pytest.raises(ValueError, match=r"ground_xyz must have shape \(n, 3\)"):
        resection.solve(xy, xy, f=153.0)
    with pytest.raises(ValueError, match="one row per point"):
        resection.solve(xy, XYZ[:6], f=153.0)
    with pytest.raises(ValueError, match="must hold real numbers"):
        resection.solve([["a", "b"]] * 7, XYZ, f=153.0)
    with pytest.raises(ValueError, match="f must be"):
        resection.solve(xy, XYZ, f=-153.0)
    bad = xy.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="point #2 has a coordinate that is not a finite number"):
        resection.solve(bad, XYZ, f=153.0, approx=APPROX)
    with pytest.raises(ValueError, match="standard deviations of the photo coordinates"):
        resection.solve(xy, XYZ, f=153.0, sigma=-0.4, approx=APPROX)
    sig = np.full((7, 2), 0.4)
    sig[5, 0] = -1
    with pytest.raises(ValueError, match="point #5 has a standard deviation"):
        resection.solve(xy, XYZ, f=153.0, sigma=sig, approx=APPROX)
    with pytest.raises(ValueError, match="approx must be"):
        resection.solve(xy, XYZ, f=153.0, approx=(1, 2, 3))
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_iteration'"):
        resection.solve(xy, XYZ, f=153.0, max_iteration=3)
    with pytest.raises(TypeError, match="f, the principal distance"):
        resection.solve(xy, XYZ)


def test_arguments_of_the_wrong_kind_are_refused():
    xy, XYZ = EXERCISE[:, :2], EXERCISE[:, 2:]
    p = resection.Problem(xy, XYZ, f=153.010, sigma=0.40)
    for bad in (xy.astype(complex), xy > 0, xy.astype("datetime64[s]"), xy.astype(str)):
        with pytest.raises(ValueError, match="image_xy must hold real numbers"):
            resection.solve(bad, XYZ, f=153.0)
    with pytest.raises(ValueError, match="sigma of point #3 is not a finite number"):
        s = np.full((7, 2), 0.4)
        s[3] = np.nan
        resection.solve(xy, XYZ, f=153.0, sigma=s)
    for kw in ({"sigma": -5}, {"approx": APPROX}, {"pp": (5, 5)}, {"image": (1, 1, 1)}, {"ids": ["x"] * 7}):
        with pytest.raises(TypeError, match="a Problem holds its own data"):
            resection.solve(p, **kw)
    for key, value in (("alpha0", np.nan), ("alpha0", 0.0), ("alpha0", 2.0), ("alpha0", 1e-300),
                       ("beta", 1.0), ("position_tolerance", -1.0), ("angle_tolerance", np.nan),
                       ("max_iterations", -1)):
        with pytest.raises(ValueError):
            resection.snooping(p, **{key: value})
    for key, value in (("max_iterations", 1.5), ("max_iterations", "3"), ("tau_test", "yes"),
                       ("allow_upward_view", 1)):
        with pytest.raises(TypeError):
            resection.solve(p, **{key: value})
    with pytest.raises(TypeError, match="f must be a real number"):
        resection.solve(xy, XYZ, f="153")
    with pytest.raises(TypeError, match="f must be a real number"):
        resection.solve(xy, XYZ, f=True)
    with pytest.raises(TypeError, match="ids must be str"):
        resection.solve(xy, XYZ, f=153.0, ids=list(range(7)))
    with pytest.raises(TypeError, match="ids must be a sequence of str"):
        resection.solve(xy, XYZ, f=153.0, ids="abcdefg")
    with pytest.raises(ValueError, match="the point id a is given twice"):
        resection.solve(xy, XYZ, f=153.0, ids=["a"] * 7)
    with pytest.raises(TypeError, match="snooping\\(\\) got an unexpected keyword argument 'alpha'"):
        resection.snooping(p, alpha=0.05)
    with pytest.raises(TypeError, match="image_xy is required"):
        resection.solve(None)
    with pytest.raises(TypeError, match=r"problems\[1\] is None"):
        resection.solve_batch([p, None])
    with pytest.raises(ValueError, match="threads"):
        resection.solve_batch([p], threads=-1)


def test_read_takes_path_objects(tmp_path):
    import pathlib
    problems = resection.read(pathlib.Path(DATA) / "exercise.txt")
    check_exercise(resection.solve(problems[0]))


def test_solver_failures_are_statuses():
    xy, XYZ = EXERCISE[:3, :2], EXERCISE[:3, 2:].copy()
    line = np.column_stack([np.linspace(0, 100, 5), np.linspace(0, 200, 5), np.full(5, 900.0)])
    r = resection.solve(EXERCISE[:5, :2], line, f=153.0, approx=APPROX)
    assert r.status == "collinear_points" and not r.usable
    assert "collinear" in r.message
    r = resection.solve(xy[:2], XYZ[:2], f=153.0, approx=APPROX)
    assert r.status == "too_few_points"
    assert np.isnan(r.eop.X0)


def test_files_with_errors_raise_input_error(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("f 153.010\nsigma 0.4\n1 57.880 3.726 3027.941 4629.186\n")
    with pytest.raises(resection.InputError) as e:
        resection.read(str(bad))
    assert e.value.file == str(bad) and e.value.line == 3
    assert "`1` is followed by 4 values" in e.value.message
    assert isinstance(e.value, ValueError)
    with pytest.raises(resection.InputError) as e:
        resection.read(str(tmp_path / "missing.txt"))
    assert e.value.line == 0
    # what resect does before the adjustment and the module does not: refused, not ignored
    with open(os.path.join(DATA, "exercise.txt"), encoding="utf-8") as exercise:
        text = exercise.read()
    for keyword in ("crs EPSG:31983\nheights ellipsoidal", "refraction standard"):
        f = tmp_path / "crs.txt"
        f.write_text(text + keyword + "\n")
        with pytest.raises(resection.InputError) as e:
            resection.read(str(f))
        assert e.value.line == text.count("\n") + 1
        assert keyword.split()[0] in e.value.message


def test_solve_batch_agrees_with_solve_and_releases_the_gil():
    rng = np.random.default_rng(11)
    problems, singles = [], []
    for _ in range(40):
        image, ground, truth = scene(rng, int(rng.integers(7, 20)))
        start = truth + (10, -10, 15, 0.5, 0.5, 0.5)
        p = resection.Problem(image, ground, f=152.0, sigma=0.004, approx=start)
        problems.append(p)
        singles.append(resection.solve(p).eop.as_array())
    b = resection.solve_batch(problems, threads=2)
    assert len(b) == 40 and b.usable.all()
    assert np.allclose(b.eop, np.array(singles), rtol=0, atol=1e-9)
    assert b.std.shape == (40, 6) and np.all(b.std > 0)


def test_solve_batch_of_stacked_arrays():
    rng = np.random.default_rng(12)
    scenes = [scene(rng, int(rng.integers(7, 20))) for _ in range(30)]
    image = np.concatenate([sc[0] for sc in scenes])
    ground = np.concatenate([sc[1] for sc in scenes])
    counts = np.array([len(sc[0]) for sc in scenes])
    approx = np.array([sc[2] + (10, -10, 15, 0.5, 0.5, 0.5) for sc in scenes])
    approx[4] = np.nan  # this one from the closed-form start
    b = resection.solve_batch(image, ground, counts=counts, f=152.0, sigma=0.004, approx=approx, threads=2)
    assert len(b) == 30 and b.usable.all()
    for k, sc in enumerate(scenes):
        one = resection.solve(sc[0], sc[1], f=152.0, sigma=0.004,
                              approx=None if k == 4 else approx[k])
        assert np.allclose(b.eop[k], one.eop.as_array(), rtol=0, atol=1e-9)
        assert np.allclose(b.std[k], one.std, rtol=1e-9)
    without = resection.solve_batch(image, ground, counts=counts, f=152.0, sigma=0.004)
    assert np.allclose(without.eop, b.eop, atol=1e-6)
    with pytest.raises(ValueError, match="counts sum to"):
        resection.solve_batch(image, ground, counts=counts[:-1], f=152.0)
    with pytest.raises(ValueError, match="counts.* is negative"):
        resection.solve_batch(image, ground, counts=np.r_[-1, counts[1:], 1 + counts[0]], f=152.0)
    with pytest.raises(ValueError, match="approx has 29 rows for 30 problems"):
        resection.solve_batch(image, ground, counts=counts, f=152.0, approx=approx[1:])


def test_many_solves_from_several_threads():
    expected = solve_exercise().eop.as_array()
    errors = []

    def work():
        for _ in range(300):
            if not np.array_equal(solve_exercise().eop.as_array(), expected):
                errors.append("differs")

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc (Linux)")
def test_no_leak_over_many_calls():
    for _ in range(2000):  # warm up the allocator and numpy's caches
        solve_exercise().quality.w
    gc.collect()
    tracemalloc.start()
    traced, resident = tracemalloc.get_traced_memory()[0], resident_bytes()
    for _ in range(100000):
        r = solve_exercise()
        r.eop, r.covariance, r.residuals, r.quality.w
    del r
    gc.collect()
    traced = tracemalloc.get_traced_memory()[0] - traced  # Python objects
    tracemalloc.stop()
    resident = resident_bytes() - resident  # the C++ reports too (about 3 kB a call if kept)
    assert traced < 100_000
    assert resident < 20_000_000


def test_the_docs_example_plot(tmp_path):
    pytest.importorskip("matplotlib")
    script = os.path.join(os.path.dirname(__file__), "..", "examples", "plot_residuals.py")
    out = tmp_path / "residuals.svg"
    subprocess.run([sys.executable, script, str(out)], check=True, env=dict(os.environ, RESECTION_DATA_DIR=DATA))
    text = out.read_text()
    assert text.startswith("<?xml") and "residuals × 100" in text


def test_a_camera_model_of_opencv_exactly():
    cv2 = pytest.importorskip("cv2")
    rng = np.random.default_rng(21)
    K = np.array([[1500.0, 0, 960.3], [0, 1502.0, 541.7], [0, 0, 1]])
    dist = np.array([-0.12, 0.05, 0.0007, -0.0004, 0.0])
    W, H = 1920, 1080
    ground = np.column_stack([rng.uniform(-8, 8, 60), rng.uniform(-5, 5, 60), rng.uniform(18, 26, 60)])
    rvec0, tvec0 = np.array([0.05, -0.1, 0.02]), np.array([0.3, -0.2, 1.0])
    px = cv2.projectPoints(ground, rvec0, tvec0, K, dist)[0].reshape(-1, 2)
    camera = ("OPENCV_DISTCOEFFS", [K[0, 0], K[1, 1], K[0, 2], K[1, 2], *dist])
    r = resection.solve(px, ground, camera=camera, image=(W, H), sigma=0.5, allow_upward_view=True)
    assert r.usable, r.message
    rvec, tvec = r.to_opencv()
    assert np.allclose(rvec, rvec0, atol=1e-9) and np.allclose(tvec, tvec0, atol=1e-8)
    assert np.abs(r.residuals_px).max() < 1e-6  # noise-free: exact
    with pytest.raises(ValueError, match="unknown camera model `OPENCV5`"):
        resection.solve(px, ground, camera=("OPENCV5", [1, 2]), image=(W, H))
    with pytest.raises(ValueError, match="takes"):
        resection.solve(px, ground, camera=("OPENCV", [1500, 1500, 960]), image=(W, H))
    with pytest.raises(ValueError, match="needs image"):
        resection.solve(px, ground, camera=camera)
    with pytest.raises(ValueError, match="not both"):
        resection.solve(px, ground, camera=camera, image=(W, H), f=4.0)


def test_read_a_colmap_model():
    problems = resection.read_colmap(os.path.join(DATA, "colmap_model"), sigma_px=0.5)
    assert len(problems) == 5
    assert problems[0].name == "IMG_0101.JPG"
    results = [resection.solve(p) for p in problems]
    assert [r.status for r in results].count("converged") == 4  # resect --colmap: 4 usable
    assert results[4].status == "too_few_points"
    with pytest.raises(resection.InputError):
        resection.read_colmap(os.path.join(DATA, "no_such_model"))


def test_simulate_predicts_the_precision():
    image, ground, truth = scene(np.random.default_rng(8), 15, noise=0.0)  # exact photo points
    p = resection.Problem(image, ground, f=152.0, sigma=0.004, approx=truth)
    sim = resection.simulate(p, runs=2000, seed=3, threads=2)
    assert sim["status"] == "converged" and sim["usable_runs"] == 2000
    assert sim["parameters"] == ["X0", "Y0", "Z0", "omega", "phi", "kappa"]
    # the prediction is the a-priori precision of the noise-free adjustment at the truth
    assert np.allclose(sim["predicted_std"], resection.solve(p).std_apriori, rtol=1e-6)
    assert np.allclose(sim["empirical_std"], sim["predicted_std"], rtol=0.08)  # 2000 runs: ±3 %
    assert sim["mean_sigma0_squared"] == pytest.approx(1.0, abs=0.05)
