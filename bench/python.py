#!/usr/bin/env python3
"""pathfollow's Python module against SciPy and tinyspline, in one process.

    python bench/python.py        (with `pip install ./crates/pathfollow-py scipy tinyspline`)

1. Positions and first and second derivatives of a million parameters (random, in
   [0, u_max]) on a random curve of 1,000 segments: pathfollow's `positions` and
   `derivatives` against SciPy's `BSpline` on the same uniform knots (its value and its two
   derivative splines). Target: 10x.
2. Rotation-minimizing frames at equal accuracy against tinyspline's Python binding
   (`compute_rmf`), as bench/rmf_accuracy.py measures it: 12 random curves of 8 segments;
   the reference is tinyspline at 400 frames a segment; pathfollow is asked for 10 a
   segment, tinyspline for as many as it needs to be as accurate at those 10 places; the
   rates are the useful frames a second of each. Target: 10x.
3. One call at a single `u` (`positions(0.5)`, `orient(0.5)`), the best of several rounds
   of 10,000. Target: under 2 us.
4. The memory of a million orientations (`orient` of a million `u`, then its quaternions):
   the process's resident memory grown, against the bytes of the arrays returned. Target:
   no more than twice.
Ratios are of figures measured in this run.
"""
import math
import time
import timeit

import numpy as np
import tinyspline as ts
from scipy.interpolate import BSpline

import pathfollow
from tinyspline_rmf import DENSITIES, OURS_PER_SEGMENT, accuracy, matched_density


def best(f, rounds=5):
    """The best time of `rounds` calls of f, seconds."""
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


rng = np.random.default_rng(7)

# 1. positions and derivatives
control = rng.uniform(-100, 100, size=(1003, 3))
path = pathfollow.Path(control)
u = rng.uniform(0, path.u_max, size=1_000_000)
spline = BSpline(np.arange(-3.0, len(control) + 1.0), control, 3, extrapolate=False)
d1, d2 = spline.derivative(1), spline.derivative(2)
ours = best(lambda: (path.positions(u), path.derivatives(u)))
theirs = best(lambda: (spline(u), d1(u), d2(u)))
assert np.abs(path.positions(u[:1000]) - spline(u[:1000])).max() < 1e-9
print(f"positions and derivatives of 1,000,000 u: pathfollow {ours * 1e3:.1f} ms, SciPy BSpline "
      f"{theirs * 1e3:.1f} ms: {theirs / ours:.1f}x (target 10x)")

# 2. rmf at equal accuracy (bench/tinyspline_rmf.py: the curves and the reference)
def module_ups(ctrl):
    p = pathfollow.Path(ctrl)
    return p.orient(p.parameters(per_segment=OURS_PER_SEGMENT), "rmf").matrices[:, :, 1]


_, ours_error, theirs_error = accuracy(module_ups)
matched = matched_density(ours_error, theirs_error)
print(f"rmf roll error at {OURS_PER_SEGMENT} frames a segment: pathfollow {math.degrees(ours_error):.2e} deg; "
      + ", ".join(f"tinyspline at {k}: {math.degrees(e):.2e}" for k, e in theirs_error.items()))
# the rates: many frames of one long curve each, pathfollow at 10 a segment, tinyspline at
# the density that matches (rounded up to a whole number of frames a segment)
long_ctrl = rng.uniform(-100, 100, size=(2003, 3))
long_path = pathfollow.Path(long_ctrl)
us = long_path.parameters(per_segment=OURS_PER_SEGMENT)
# a new Path each round: the method's preparation is in the time (a Path keeps it)
ours_rate = len(us) / best(lambda: pathfollow.Path(long_ctrl).orient(us, "rmf").quaternions, rounds=3)
if matched is None:
    print(f"tinyspline does not reach pathfollow's accuracy at {DENSITIES[-1]} frames a segment")
else:
    need = math.ceil(matched)
    s = ts.BSpline(len(long_ctrl), 3, 3, ts.BSpline.Opened)
    s.control_points = long_ctrl.flatten().tolist()
    knots = s.uniform_knot_seq((len(long_ctrl) - 3) * need + 1)
    ts_seconds = best(lambda: s.compute_rmf(knots), rounds=3)
    useful = (len(long_ctrl) - 3) * OURS_PER_SEGMENT / ts_seconds
    print(f"rmf at equal accuracy (tinyspline needs {matched:.0f} frames a segment for pathfollow's {OURS_PER_SEGMENT}): "
          f"pathfollow {ours_rate:.3g} frames/s, tinyspline {useful:.3g} useful frames/s: "
          f"{ours_rate / useful:.1f}x (target 10x)")

# 3. one u: the statement alone, timed by timeit (no lambda around it)
spiral = pathfollow.Path.spiral()
statements = ["spiral.positions(0.5)"]
statements += [f"spiral.orient(0.5, {m!r})" for m in pathfollow.METHODS]
statements += ["spiral.orient(0.5).quaternions"]
for statement in statements:
    per_call = min(timeit.repeat(statement, globals={"spiral": spiral}, number=10_000, repeat=5)) / 10_000
    print(f"one call, {statement}: {per_call * 1e6:.2f} us (target under 2 us)")

# 4. memory of a million orientations
u = rng.uniform(0, path.u_max, size=1_000_000)
before = resident_bytes()
frames = path.orient(u, "rmf")
q = frames.quaternions
grown = resident_bytes() - before
print(f"a million orientations: resident memory grew {grown / 1e6:.1f} MB for {q.nbytes / 1e6:.1f} MB "
      f"of quaternions returned: {grown / q.nbytes:.2f}x (target at most 2x)")
