#!/usr/bin/python3
"""dopri45 (ours) against scipy's solve_ivp RK45 and DOP853 on the double pendulum.

Same equations, same initial state (theta1, theta2, omega1, omega2) = (1, 0.5, 0, 0), 20 s,
rtol 1e-8 and atol 1e-10 for everyone. Uses Debian's python3-scipy (hence /usr/bin/python3). Reports wall time (best of several runs), right-hand-side
evaluations, accepted steps and the final error against a very tight reference (DOP853 at
rtol = atol = 1e-13), and the ratios scipy / ours. Not run in CI.

    bench/scipy_double_pendulum.py [--driver build/bench/dopri45_double_pendulum]
"""
import argparse
import json
import math
import subprocess
import time

import numpy as np
from scipy.integrate import solve_ivp

G, M1, M2, L1, L2 = 9.81, 1.0, 1.0, 1.0, 1.0
Y0 = [1.0, 0.5, 0.0, 0.0]
T_END = 20.0
RTOL, ATOL = 1e-8, 1e-10


def rhs(t, y):
    t1, t2, w1, w2 = y
    d = t1 - t2
    den = 2 * M1 + M2 - M2 * math.cos(2 * t1 - 2 * t2)
    a1 = (-G * (2 * M1 + M2) * math.sin(t1) - M2 * G * math.sin(t1 - 2 * t2)
          - 2 * math.sin(d) * M2 * (w2 * w2 * L2 + w1 * w1 * L1 * math.cos(d))) / (L1 * den)
    a2 = (2 * math.sin(d) * (w1 * w1 * L1 * (M1 + M2) + G * (M1 + M2) * math.cos(t1)
                             + w2 * w2 * L2 * M2 * math.cos(d))) / (L2 * den)
    return [w1, w2, a1, a2]


def run_scipy(method, rtol, atol, repeats):
    best, sol = float("inf"), None
    for _ in range(repeats):
        start = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T_END), Y0, method=method, rtol=rtol, atol=atol)
        best = min(best, time.perf_counter() - start)
    assert sol.success, sol.message
    return {"y": sol.y[:, -1], "seconds": best, "rhs": sol.nfev, "steps": sol.t.size - 1}


def run_ours(driver, repeats):
    out = subprocess.run([driver, repr(RTOL), repr(ATOL), str(repeats * 10)],
                         check=True, capture_output=True, text=True).stdout
    r = json.loads(out)
    r["y"] = np.array(r["y"])
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--driver", default="build/bench/dopri45_double_pendulum")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()

    ref = solve_ivp(rhs, (0.0, T_END), Y0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    results = {"dopri45 (ours)": run_ours(args.driver, args.repeats),
               "scipy RK45": run_scipy("RK45", RTOL, ATOL, args.repeats),
               "scipy DOP853": run_scipy("DOP853", RTOL, ATOL, args.repeats)}
    ours = results["dopri45 (ours)"]
    print(f"double pendulum, {T_END:g} s, rtol {RTOL:g}, atol {ATOL:g}; "
          f"reference DOP853 rtol=atol=1e-13")
    print(f"{'solver':16} {'wall [ms]':>10} {'rhs evals':>10} {'steps':>7} {'final error':>12}"
          f" {'time ratio':>11} {'rhs ratio':>10} {'error ratio':>12}")
    for name, r in results.items():
        err = float(np.max(np.abs(np.asarray(r["y"]) - ref)))
        r["error"] = err
    for name, r in results.items():
        print(f"{name:16} {1e3 * r['seconds']:10.3f} {r['rhs']:10d} {r['steps']:7d}"
              f" {r['error']:12.3e} {r['seconds'] / ours['seconds']:11.1f}"
              f" {r['rhs'] / ours['rhs']:10.2f} {r['error'] / ours['error']:12.2f}")
    print("ratios are solver / dopri45 (ours); wall time is the best of several runs")


if __name__ == "__main__":
    main()
