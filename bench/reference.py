#!/usr/bin/env python3
"""The references the engine benchmarks are measured against, on one core, in this run:
SciPy's BSpline (positions, and positions with both derivatives) and tinyspline's
rotation-minimizing frames, on random curves like the Rust benchmark's. Prints JSON."""
import json
import time

import numpy as np
from scipy.interpolate import BSpline
import tinyspline as ts


def best_rate(fn, count, repeats=5):
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return count / best


rng = np.random.default_rng(7)
n = 10_003  # 10,000 segments, as in benches/engine.rs
ctrl = rng.uniform(-100, 100, size=(n, 3))
spl = BSpline(np.arange(n + 4, dtype=float), ctrl, 3)
d1, d2 = spl.derivative(1), spl.derivative(2)
x = np.linspace(3.0, float(n), 10_000 * 100 + 1)
positions = best_rate(lambda: spl(x), len(x))
with_derivatives = best_rate(lambda: (spl(x), d1(x), d2(x)), len(x))

# tinyspline accepts at most 10,000 knots: 9,996 control points, 9,993 segments
m = 9_996
s = ts.BSpline(m, 3, 3, ts.BSpline.Opened)
s.control_points = rng.uniform(-100, 100, size=3 * m).tolist()
knots = s.uniform_knot_seq(9_993 * 10 + 1)
rmf = best_rate(lambda: s.compute_rmf(knots), len(knots))

print(json.dumps({
    "scipy_positions_per_s": positions,
    "scipy_positions_and_derivatives_per_s": with_derivatives,
    "tinyspline_rmf_frames_per_s": rmf,
}))
