"""Rotation-minimizing frames at equal accuracy against tinyspline: what bench/rmf_accuracy.py
(the binary) and bench/python.py (the Python module) share.

The curves: 12 random open uniform cubic B-splines of 8 segments, control points uniform in
[-100, 100] (seed = the curve's index). The reference is tinyspline's own RMF at 400 frames
a segment (its half-density run is checked to agree far below the errors compared;
tinyspline returns NaN normals where frames stand too close together, which keeps the curves
short; a NaN stops the script rather than pass as a zero). A method's roll error at a sample
is the angle about the tangent between its up vector and the reference normal, less that
angle at the start (the two libraries start from different normals); the figure is the
largest over the samples. pathfollow gives 10 frames a segment; tinyspline is asked for 10,
20, 40, ... and compared at the same 10 places.
"""
import math

import numpy as np
import tinyspline as ts

SEGMENTS = 8
CURVES = 12
OURS_PER_SEGMENT = 10
REFERENCE_PER_SEGMENT = 400
# the densities tried, each dividing the reference's so that their frames fall on its own
DENSITIES = [10, 20, 40, 80, 100, 200]
POINTS = SEGMENTS + 3


def curves():
    """The control points of the curves compared, `(11, 3)` each."""
    return [np.random.default_rng(seed).uniform(-100, 100, size=(POINTS, 3)) for seed in range(CURVES)]


def roll(up, normal, tangent):
    """The signed angle from `normal` to `up` about `tangent`, radians."""
    return math.atan2(float(np.dot(np.cross(normal, up), tangent)), float(np.dot(normal, up)))


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def tinyspline_frames(ctrl, per_segment):
    """tinyspline's RMF at `per_segment` frames a segment, at pathfollow's 10 places:
    (tangent, normal) pairs."""
    s = ts.BSpline(POINTS, 3, 3, ts.BSpline.Opened)
    s.control_points = ctrl.flatten().tolist()
    frames = s.compute_rmf(s.uniform_knot_seq(SEGMENTS * per_segment + 1))
    step = per_segment // OURS_PER_SEGMENT
    out = []
    for j in range(0, SEGMENTS * per_segment + 1, step):
        f = frames.at(j)
        out.append((np.array([f.tangent.x, f.tangent.y, f.tangent.z]),
                    np.array([f.normal.x, f.normal.y, f.normal.z])))
    return out


def max_roll_error(ups, reference):
    rolls = [roll(up, n, t) for up, (t, n) in zip(ups, reference)]
    assert len(ups) == len(reference) and not any(math.isnan(r) for r in rolls), "NaN frames"
    return max(abs(wrap(r - rolls[0])) for r in rolls)


def accuracy(ours_ups):
    """The worst roll errors over the curves: the reference's own check, pathfollow's
    (`ours_ups(ctrl)`: its up vectors at 10 frames a segment) and tinyspline's at each of
    DENSITIES."""
    reference_check = ours = 0.0
    theirs = {k: 0.0 for k in DENSITIES}
    for ctrl in curves():
        reference = tinyspline_frames(ctrl, REFERENCE_PER_SEGMENT)
        half = tinyspline_frames(ctrl, REFERENCE_PER_SEGMENT // 2)
        reference_check = max(reference_check, max_roll_error([n for _, n in half], reference))
        ours = max(ours, max_roll_error(list(ours_ups(ctrl)), reference))
        for k in DENSITIES:
            theirs[k] = max(theirs[k], max_roll_error([n for _, n in tinyspline_frames(ctrl, k)], reference))
    return reference_check, ours, theirs


def matched_density(ours, theirs):
    """The frames a segment tinyspline needs to be as accurate as pathfollow (between the two
    densities around it the error falls as a power of the density), or None."""
    previous = None
    for k in DENSITIES:
        if theirs[k] <= ours:
            if previous is None:
                return k
            k0, e0 = previous
            slope = math.log(theirs[k] / e0) / math.log(k / k0)
            return k0 * (ours / e0) ** (1 / slope)
        previous = (k, theirs[k])
    return None
