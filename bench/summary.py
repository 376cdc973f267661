#!/usr/bin/env python3
"""Prints the engine's criterion results as throughput, as the cost of each frame in times the
cost of the curve's p, p', p'' at one u (the floor every frame method stands on), and as
ratios to the references measured in the same run (bench/reference.py)."""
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
    "frames/rmf_batch": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/rmf": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/axis-angle": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/frenet": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/world-up": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
    "frames/banked": ("tinyspline_rmf_frames_per_s", "tinyspline RMF"),
}

def rate_of(est):
    meta = json.loads((est.parent / "benchmark.json").read_text())
    elements = (meta.get("throughput") or {}).get("Elements")
    ns = json.loads(est.read_text())["mean"]["point_estimate"]
    return meta["full_id"], elements, ns


# the floor every frame method stands on: the curve's p, p', p'' at one u, same run
curve = root / "curve" / "positions_and_derivatives" / "new" / "estimates.json"
_, curve_elements, curve_ns = rate_of(curve)
curve_rate = curve_elements / (curve_ns * 1e-9)

print(f"{'benchmark':34} {'per second':>11} {'ns each':>8} {'x curve':>8} {'ratio':>8}  reference")
for est in sorted(root.glob("*/*/new/estimates.json")):
    name, elements, ns = rate_of(est)
    if not elements:
        continue
    rate = elements / (ns * 1e-9)
    key, what = COMPARE.get(name, (None, ""))
    ratio = f"{rate / ref[key]:7.1f}x" if key else ""
    # how many times the cost of the curve's p, p', p'' each frame takes
    cost = f"{curve_rate / rate:7.1f}x" if name.startswith("frames") else ""
    print(f"{name:34} {rate:11.4g} {ns / elements:8.1f} {cost:>8} {ratio:>8}  {what}")
for k, v in ref.items():
    print(f"reference {k:40} {v:14.4g}")
