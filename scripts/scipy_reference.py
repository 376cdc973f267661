#!/usr/bin/env python3
"""Reference values for pathfollow's curve math, computed by SciPy.

SciPy's BSpline with unit-spaced knots 0, 1, ..., n+3 and degree 3 is the same curve as the
assignment's uniform cubic B-spline: segment i (1-based) at local t is spl(i + 2 + t). A closed
curve is the open curve of the control points wrapped by three (r_0, r_1, r_2 appended).
Arc lengths come from scipy.integrate.quad of |spl'(x)|, segment by segment.

    python3 scripts/scipy_reference.py            # rewrite the fixture
    python3 scripts/scipy_reference.py --check    # compare the fixture with SciPy now
"""
import json
import sys
from pathlib import Path

import warnings

import numpy as np
from scipy.integrate import quad
from scipy.interpolate import BSpline

FIXTURE = Path(__file__).resolve().parent.parent / "crates/pathfollow-core/tests/data/scipy_reference.json"

SPIRAL = [[0, 0, 0], [0, 10, 5], [10, 10, 10], [10, 0, 15], [0, 0, 20], [0, 10, 25],
          [10, 10, 30], [10, 0, 35], [0, 0, 40], [0, 10, 45], [10, 10, 50], [10, 0, 55]]


def cases():
    rng = np.random.default_rng(2024)
    yield "spiral", SPIRAL, False
    yield "random", rng.uniform(-100, 100, size=(9, 3)).round(6).tolist(), False
    yield "random-closed", rng.uniform(-5, 5, size=(7, 3)).round(6).tolist(), True
    # repeated points: a cusp, and a segment of zero length
    yield "repeated", [[0, 0, 0], [1, 0, 0], [2, 1, 0], [2, 1, 0], [2, 1, 0], [2, 1, 0],
                       [3, 3, 1], [4, 3, 1]], False


def reference(name, points, closed):
    pts = np.array(points, dtype=float)
    ctrl = np.vstack([pts, pts[:3]]) if closed else pts
    n = len(ctrl)
    spl = BSpline(np.arange(n + 4, dtype=float), ctrl, 3)
    d1, d2 = spl.derivative(1), spl.derivative(2)
    segments = n - 3
    samples = []
    for i in range(1, segments + 1):
        for t in (0.0, 0.25, 0.5, 0.77, 1.0):
            x = i + 2 + t
            samples.append({"segment": i, "t": t, "p": spl(x).tolist(),
                            "d1": d1(x).tolist(), "d2": d2(x).tolist()})
    speed = lambda x: float(np.linalg.norm(d1(x)))
    lengths = [quad(speed, i + 2, i + 3, epsabs=1e-13, epsrel=1e-13, limit=500)[0]
               for i in range(1, segments + 1)]
    return {"name": name, "closed": closed, "points": points, "segments": segments,
            "samples": samples, "segment_lengths": lengths, "length": float(sum(lengths))}


def main():
    warnings.simplefilter("ignore")
    import scipy
    doc = {"generator": f"scripts/scipy_reference.py with SciPy {scipy.__version__}",
           "cases": [reference(*c) for c in cases()]}
    if "--check" in sys.argv:
        old = json.loads(FIXTURE.read_text())
        for a, b in zip(old["cases"], doc["cases"]):
            assert a["points"] == b["points"], a["name"]
            for sa, sb in zip(a["samples"], b["samples"]):
                for k in ("p", "d1", "d2"):
                    assert np.allclose(sa[k], sb[k], rtol=0, atol=1e-12), (a["name"], sa)
            assert abs(a["length"] - b["length"]) <= 1e-11 * b["length"], a["name"]
        print(f"{FIXTURE.name} agrees with SciPy {scipy.__version__}")
        return
    FIXTURE.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {FIXTURE}")


if __name__ == "__main__":
    main()
