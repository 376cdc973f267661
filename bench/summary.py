#!/usr/bin/env python3
"""Prints the engine's criterion results as throughput and as ratios to the references
measured in the same run (bench/reference.py)."""
import json
import sys
from pathlib import Path

ref = json.loads(Path(sys.argv[1]).read_text())
root = Path(sys.argv[2])

# benchmark -> (reference key, what the reference is)
COMPARE = {
    "curve/positions": ("scipy_positions_per_s", "SciPy BSpline positions"),
    "curve/position_at_u": ("scipy_positions_per_s", "SciPy BSpline positions"),
    "curve/positions_and_derivatives": ("scipy_positions_and_derivatives_per_s", "SciPy BSpline p, p', p''"),
    "frames/rmf_query": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/rmf_batch": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/rmf": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/axis-angle": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/frenet": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/world-up": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/banked": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
}

print(f"{'benchmark':34} {'per second':>14} {'ratio':>8}  reference")
for est in sorted(root.glob("*/*/new/estimates.json")):
    bench_dir = est.parent.parent
    meta = json.loads((est.parent / "benchmark.json").read_text())
    name = meta["full_id"]
    elements = (meta.get("throughput") or {}).get("Elements")
    if not elements:
        continue
    ns = json.loads(est.read_text())["mean"]["point_estimate"]
    rate = elements / (ns * 1e-9)
    key, what = COMPARE.get(name, (None, ""))
    ratio = f"{rate / ref[key]:7.1f}x" if key else ""
    print(f"{name:34} {rate:14.4g} {ratio:>8}  {what}")
for k, v in ref.items():
    print(f"reference {k:40} {v:14.4g}")
