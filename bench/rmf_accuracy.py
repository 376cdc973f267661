#!/usr/bin/env python3
"""Rotation-minimizing frames at equal accuracy: pathfollow against tinyspline.

Both compute the RMF of the same random open uniform cubic B-splines (12 curves of 8
segments, control points uniform in [-100, 100], like the engine benchmark's curve). The
reference is tinyspline's own RMF at 400 frames a segment (its half-density run is checked
to agree far below the errors compared; tinyspline returns NaN normals where frames stand
too close together (800 frames a segment here), which keeps the curves short; a NaN stops
the script rather than pass as a zero). A method's roll error at a sample is the angle about the
tangent between its up vector and the reference normal, less that angle at the start (the
two libraries start from different normals); the figure is the largest over the samples.

pathfollow is asked for 10 frames a segment (`pathfollow sample --per-segment 10`);
tinyspline at 10, 20, 40, ... frames a segment, compared at the same 10 places. Where
tinyspline's error first comes down to pathfollow's, it computes k frames to deliver 10 of
that accuracy: at equal accuracy its rate is its frames per second times 10 / k.

Usage: rmf_accuracy.py PATHFOLLOW [CRITERION_DIR REFERENCE_JSON]
With the criterion folder and bench/reference.py's JSON of the same run it prints the
throughput ratio at equal accuracy (bench/run.sh passes them)."""
import csv
import io
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from tinyspline_rmf import (CURVES, DENSITIES, OURS_PER_SEGMENT, REFERENCE_PER_SEGMENT, SEGMENTS,
                            accuracy, matched_density)


def pathfollow_ups(ctrl):
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        for p in ctrl:
            f.write(" ".join(repr(float(v)) for v in p) + "\n")
        points = f.name
    text = subprocess.run(
        [sys.argv[1], "sample", "--path", points, "--per-segment", str(OURS_PER_SEGMENT),
         "--method", "rmf"], check=True, capture_output=True, text=True).stdout
    Path(points).unlink()
    ups = []
    for row in csv.DictReader(io.StringIO(text)):
        x, y, z, w = (float(row[k]) for k in ("qx", "qy", "qz", "qw"))
        # the quaternion applied to +Y
        ups.append(np.array([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)]))
    return ups


reference_check, ours, theirs = accuracy(pathfollow_ups)
print(f"{CURVES} curves of {SEGMENTS} segments; reference converged: tinyspline at {REFERENCE_PER_SEGMENT // 2} against {REFERENCE_PER_SEGMENT} "
      f"frames a segment differ by {math.degrees(reference_check):.2e} deg")
print(f"pathfollow, {OURS_PER_SEGMENT} frames a segment: worst roll error {math.degrees(ours):.2e} deg")
for k in DENSITIES:
    print(f"tinyspline, {k:5} frames a segment: worst roll error {math.degrees(theirs[k]):.2e} deg")
matched = matched_density(ours, theirs)
if matched is None:
    print(f"tinyspline does not reach pathfollow's accuracy at {DENSITIES[-1]} frames a segment")
else:
    print(f"equal accuracy: tinyspline needs {matched:.0f} frames a segment for pathfollow's {OURS_PER_SEGMENT}")
if matched and len(sys.argv) > 3:
    est = Path(sys.argv[2]) / "frames" / "rmf" / "new" / "estimates.json"
    meta = json.loads((est.parent / "benchmark.json").read_text())
    ns = json.loads(est.read_text())["mean"]["point_estimate"]
    our_rate = meta["throughput"]["Elements"] / (ns * 1e-9)
    ts_rate = json.loads(Path(sys.argv[3]).read_text())["tinyspline_rmf_frames_per_s"]
    useful = ts_rate * OURS_PER_SEGMENT / matched
    print(f"end to end at equal accuracy: pathfollow {our_rate:.3g} frames/s, tinyspline "
          f"{useful:.3g} useful frames/s ({ts_rate:.3g} computed): {our_rate / useful:.1f}x")
