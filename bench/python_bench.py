#!/usr/bin/env python3
"""The Python module's overhead (issue 26), beside the C++ benchmark's numbers for the same work:

  PYTHONPATH=build/bench/python python3 bench/python_bench.py build/bench/bench/resection-bench

1. resection.solve() of the seven-point exercise (a prebuilt Problem, and from arrays) against
   resection-bench's "exercise" case (solve() with its whole report, in C++): the difference is
   what Python adds to one call.
2. resection.solve_batch() of 10^5 near-vertical problems of 7-20 points given as numpy arrays
   (seeded here, the C++ case's sizes and geometry), one thread, against resection-bench's
   "batch" case: the share of the C++ rate the module keeps; as a list of Problems, and as
   stacked arrays (counts=...).
Medians of 5 repetitions (min for the single call, as timeit advises).
"""
import json
import subprocess
import sys
import time
import timeit

import numpy as np

import resection

EXERCISE = np.array(
    [[57.880, 3.726, 3027.941, 4629.186, 920.184], [76.097, 48.110, 2953.797, 5222.251, 903.042],
     [-15.803, 58.601, 1903.811, 4765.178, 905.396], [-14.876, 86.594, 1730.967, 5061.563, 911.622],
     [-53.442, -28.298, 2039.821, 3603.992, 918.265], [-104.090, 6.251, 1298.400, 3665.744, 935.397],
     [17.817, -77.461, 3102.065, 3517.488, 915.447]])
APPROX = (2400, 4200, 2800, 0, 0, 30)


def rotation(omega, phi, kappa):
    w, p, k = np.radians([omega, phi, kappa])
    Rw = np.array([[1, 0, 0], [0, np.cos(w), np.sin(w)], [0, -np.sin(w), np.cos(w)]])
    Rp = np.array([[np.cos(p), 0, -np.sin(p)], [0, 1, 0], [np.sin(p), 0, np.cos(p)]])
    Rk = np.array([[np.cos(k), np.sin(k), 0], [-np.sin(k), np.cos(k), 0], [0, 0, 1]])
    return Rk @ Rp @ Rw


def near_vertical(rng, n):
    """tests/support/scenes.hpp's near_vertical(): f = 152 mm, 1500 m above ±60 m, 0.005 mm."""
    truth = np.array([3000 + 37 * rng.uniform(-1, 1), 5000 + 41 * rng.uniform(-1, 1), 1900.0,
                      2 * rng.uniform(-1, 1), 2 * rng.uniform(-1, 1), 180 * rng.uniform(-1, 1)])
    half = 0.45 * 1500
    ground = np.column_stack([truth[0] + half * rng.uniform(-1, 1, n),
                              truth[1] + half * rng.uniform(-1, 1, n), 400 + 60 * rng.uniform(-1, 1, n)])
    Q = (ground - truth[:3]) @ rotation(*truth[3:]).T
    image = 0.012 - 152.0 * Q[:, :2] / Q[:, 2:3] + rng.normal(0, 0.005, (n, 2))
    image[:, 1] += -0.021 - 0.012
    approx = truth + (25, -30, 40, 0, 0, 0)
    return resection.Problem(image, ground, f=152.0, pp=(0.012, -0.021), sigma=0.005, approx=approx)


def cpp_case(bench, case):
    out = subprocess.run([bench, "--json", "--case", case], capture_output=True, text=True, check=True)
    rows = json.loads(out.stdout)
    return next(r["median_us"] for r in rows if r["case"] == case and r["solver"] == "resection")


def main():
    bench = sys.argv[1] if len(sys.argv) > 1 else None
    p = resection.Problem(EXERCISE[:, :2].copy(), EXERCISE[:, 2:].copy(), f=153.010, sigma=0.40,
                          approx=APPROX)
    n = 100000
    one = min(timeit.repeat(lambda: resection.solve(p), number=n, repeat=5)) / n * 1e6
    arrays = min(timeit.repeat(lambda: resection.solve(EXERCISE[:, :2], EXERCISE[:, 2:], f=153.010,
                                                       sigma=0.40, approx=APPROX),
                               number=n, repeat=5)) / n * 1e6
    rng = np.random.default_rng(7)
    problems = [near_vertical(rng, int(k)) for k in rng.integers(7, 21, 100000)]
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        b = resection.solve_batch(problems, threads=1)
        times.append((time.perf_counter() - t0) / len(problems) * 1e6)
    batch = float(np.median(times))
    # the same problems stacked: one (N, 2) and one (N, 3) array, counts and approx (m, 6)
    image = np.concatenate([q.image_xy for q in problems])
    ground = np.concatenate([q.ground_xyz for q in problems])
    counts = np.array([q.num_points for q in problems])
    approx = np.array([q.approx.as_array() for q in problems])
    stacked_times = []
    for _ in range(5):
        t0 = time.perf_counter()
        s = resection.solve_batch(image, ground, counts=counts, f=152.0, pp=(0.012, -0.021),
                                  sigma=0.005, approx=approx, threads=1)
        stacked_times.append((time.perf_counter() - t0) / len(problems) * 1e6)
    stacked = float(np.median(stacked_times))
    print(f"resection {resection.__version__}, Python module")
    print(f"exercise, solve(problem)              {one:8.2f} us")
    print(f"exercise, solve(arrays, f=..., ...)   {arrays:8.2f} us")
    print(f"batch of 10^5 (7-20 points), 1 thread {batch:8.2f} us per problem "
          f"({b.usable.sum()} usable), a list of Problems")
    print(f"the same, stacked arrays, 1 thread    {stacked:8.2f} us per problem "
          f"({s.usable.sum()} usable)")
    if bench:
        ex, bt = cpp_case(bench, "exercise"), cpp_case(bench, "batch")
        print(f"C++ (resection-bench): exercise {ex:.2f} us, batch {bt:.2f} us per problem")
        print(f"Python adds {one - ex:.2f} us to solve(problem), {arrays - ex:.2f} us from arrays; "
              f"solve_batch runs at {100 * bt / batch:.0f} % of the C++ batch rate from Problems, "
              f"{100 * bt / stacked:.0f} % from stacked arrays")


if __name__ == "__main__":
    main()
