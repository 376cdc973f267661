#!/usr/bin/env python3
"""Reference values for pathfollow's orientation forms (pathfollow_core::forms), computed by
SciPy's Rotation: the matrix (as_matrix), the axis and angle (as_rotvec) and the Euler angles
of all 12 sequences, intrinsic and extrinsic (as_euler), of a set of quaternions (x, y, z, w):

* random rotations (seeded), half turns and the identity: every sequence;
* rotations at gimbal lock in every sequence (from_euler with the middle angle at its
  singularity), and near it: that sequence;
* the orientations pathfollow gives along the course's paths (../shared/testdata/paths),
  every method, taken from `pathfollow sample` when the fixture is written (the binary's
  quaternions are the inputs; every expected value is SciPy's): YXZ, ZYX and zxz.

    python3 scripts/scipy_rotations.py            # rewrite the fixture (builds the binary)
    python3 scripts/scipy_rotations.py --check    # compare the fixture with SciPy now
"""
import csv
import io
import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parent.parent
FIXTURE = ROOT / "crates/pathfollow-core/tests/data/scipy_rotations.json"
COURSE = ROOT.parent / "shared/testdata/paths"
METHODS = ["axis-angle", "frenet", "rmf", "world-up", "banked"]


def sequences():
    out = []
    for first in "xyz":
        for middle in "xyz":
            for last in "xyz":
                if first != middle and middle != last:
                    out.append(first + middle + last)
    return [s.upper() for s in out] + out


def inputs():
    rng = np.random.default_rng(17)
    every = sequences()
    cases = [("random", q, every)
             for q in Rotation.random(100, random_state=rng).as_quat().tolist()]
    cases += [("special", q, every) for q in
              [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, -0.6, 0.8, 0]]]
    for seq in sequences():
        proper = seq[0].lower() == seq[2].lower()
        for middle in ([0.0, 180.0] if proper else [90.0, -90.0]):
            for near in [0.0, 1e-3, 0.5]:
                angle = middle + (near if middle <= 0 else -near)
                q = Rotation.from_euler(seq, [37.0, angle, -23.0], degrees=True).as_quat()
                cases.append((f"lock {seq} {angle}", q.tolist(), [seq]))
    binary = ROOT / "target/release/pathfollow"
    if COURSE.is_dir():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "pathfollow"], cwd=ROOT,
                       check=True)
        for path in sorted(COURSE.glob("*.txt")):
            for method in METHODS:
                text = subprocess.run([str(binary), "sample", "--path", str(path), "--method",
                                       method, "--per-segment", "3"], check=True,
                                      capture_output=True, text=True).stdout
                for row in csv.DictReader(io.StringIO(text)):
                    q = [float(row[k]) for k in ("qx", "qy", "qz", "qw")]
                    cases.append((f"course {path.name} {method} u {row['u']}", q,
                                  ["YXZ", "ZYX", "zxz"]))
    else:
        print(f"note: {COURSE} is absent; the fixture has no course orientations", file=sys.stderr)
    return cases


def expected(q, seqs):
    r = Rotation.from_quat(q)
    rotvec = r.as_rotvec()
    euler = {seq: r.as_euler(seq).tolist() for seq in seqs}
    return {"matrix": r.as_matrix().reshape(9).tolist(), "rotvec": rotvec.tolist(),
            "euler": euler}


def main():
    warnings.simplefilter("ignore")  # SciPy warns of every gimbal lock
    import scipy
    if "--check" in sys.argv:
        doc = json.loads(FIXTURE.read_text())
        worst = 0.0
        for case in doc["cases"]:
            now = expected(case["q"], list(case["euler"]))
            worst = max(worst, max(abs(a - b) for a, b in zip(now["matrix"], case["matrix"])),
                        max(abs(a - b) for a, b in zip(now["rotvec"], case["rotvec"])),
                        max(abs(a - b) for seq in now["euler"]
                            for a, b in zip(now["euler"][seq], case["euler"][seq])))
        print(f"{len(doc['cases'])} rotations, SciPy {scipy.__version__} (fixture: "
              f"{doc['scipy']}): largest difference {worst:.3g}")
        if worst > 1e-12:
            sys.exit("the rotation fixture no longer agrees with SciPy")
        return
    cases = [{"name": name, "q": q, **expected(q, seqs)} for name, q, seqs in inputs()]
    doc = {"scipy": scipy.__version__, "cases": cases}
    FIXTURE.write_text(json.dumps(doc) + "\n")
    print(f"wrote {FIXTURE.relative_to(ROOT)}: {len(cases)} rotations")


if __name__ == "__main__":
    main()
