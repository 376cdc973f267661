"""pathfollow's Python module against the binary and against SciPy.

Run from a virtual environment with the module installed (``pip install ./crates/pathfollow-py``)
and the binary built (``cargo build``: ``target/debug/pathfollow``, or ``PATHFOLLOW_BIN``).
The course's paths are read from ``../shared/testdata/paths`` where that folder is there;
the repository's own fixtures always.
"""

import csv
import io
import json
import os
import subprocess
import sys
import threading
import warnings
from pathlib import Path as FilePath

import numpy as np
import pytest
from scipy.interpolate import BSpline
from scipy.spatial.transform import Rotation

import pathfollow

ROOT = FilePath(__file__).resolve().parents[3]
FIXTURES = ROOT / "web" / "test" / "fixtures"
COURSE = ROOT.parent / "shared" / "testdata" / "paths"


def binary():
    """The pathfollow binary the module is compared with."""
    given = os.environ.get("PATHFOLLOW_BIN")
    if given:
        return given
    # cargo's own target folder, or the one CARGO_TARGET_DIR names
    target = FilePath(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for profile in ("debug", "release"):
        candidate = target / profile / "pathfollow"
        if candidate.exists():
            return str(candidate)
    pytest.fail("no pathfollow binary: run `cargo build` first or set PATHFOLLOW_BIN")


def run(*args):
    """`pathfollow ARGS`, its standard output."""
    done = subprocess.run([binary(), *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def path_files(tmp_path_factory):
    """The files compared: the fixtures, the course's paths where they are, and a tilted
    copy of one."""
    files = [FIXTURES / "loop.txt", FIXTURES / "s-curve.txt", FIXTURES / "vertical.txt"]
    if COURSE.is_dir():
        files += sorted(COURSE.glob("*.txt"))
    else:
        print("SKIPPED: ../shared/testdata is not there; the course paths were not compared")
    tilted = tmp_path_factory.mktemp("tilted") / "tilted-loop.txt"
    rows = [l.split() for l in (FIXTURES / "loop.txt").read_text().splitlines() if l and not l.startswith("#")]
    tilted.write_text("".join(f"{' '.join(r)} {7.5 * k - 10}\n" for k, r in enumerate(rows)))
    return files + [tilted]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return path_files(tmp_path_factory)


def sample_csv(file, closed, method, per_segment=10):
    args = ["sample", "--path", str(file), "--method", method, "--per-segment", str(per_segment)]
    if closed:
        args.append("--closed")
    rows = list(csv.DictReader(io.StringIO(run(*args))))
    return rows


@pytest.mark.parametrize("closed", [False, True])
def test_every_methods_quaternions_are_the_binarys_to_the_bit(files, closed):
    compared = 0
    for file in files:
        path = pathfollow.Path.read(file, closed=closed)
        us = path.parameters(per_segment=10)
        for method in pathfollow.METHODS:
            rows = sample_csv(file, closed, method)
            want_u = np.array([float(r["u"]) for r in rows])
            assert np.array_equal(us, want_u), f"{file} u"
            want = np.array([[float(r[k]) for k in ("qx", "qy", "qz", "qw")] for r in rows])
            got = path.orient(us, method).quaternions
            assert got.shape == want.shape
            assert np.array_equal(got, want), f"{file} closed={closed} {method}: {np.abs(got - want).max()}"
            compared += 1
    assert compared >= 4 * 5


def test_options_reach_the_methods_as_the_binarys_flags(files):
    file = files[1]
    path = pathfollow.Path.read(file)
    us = path.parameters(per_segment=10)
    rows = list(csv.DictReader(io.StringIO(run(
        "sample", "--path", str(file), "--method", "banked", "--speed", "3", "--gravity", "2",
        "--forward", "+x", "--up", "+z", "--world-up", "+z"))))
    want = np.array([[float(r[k]) for k in ("qx", "qy", "qz", "qw")] for r in rows])
    got = path.orient(us, "banked", speed=3, gravity=2, forward="+x", up="+z", world_up="+z").quaternions
    assert np.array_equal(got, want)


def scipy_curve(path):
    """SciPy's B-spline on the same uniform knots as the path's curve."""
    c = path.control_points
    if path.closed:
        c = np.vstack([c, c[:3]])
    knots = np.arange(-3.0, len(c) + 1.0)
    return BSpline(knots, c, 3, extrapolate=False)


@pytest.mark.parametrize("closed", [False, True])
def test_positions_and_derivatives_are_scipys_bspline(files, closed):
    for file in files:
        path = pathfollow.Path.read(file, closed=closed)
        spline = scipy_curve(path)
        us = np.linspace(0.0, path.u_max, 997)
        size = np.abs(path.control_points).max()
        assert np.abs(path.positions(us) - spline(us)).max() <= 1e-12 * size, file
        d1, d2 = path.derivatives(us)
        assert np.abs(d1 - spline.derivative(1)(us)).max() <= 1e-12 * size * 10, file
        assert np.abs(d2 - spline.derivative(2)(us)).max() <= 1e-12 * size * 100, file


def test_arrays_come_back_in_the_shape_asked():
    path = pathfollow.Path.read(FIXTURES / "s-curve.txt")
    assert path.positions(0.5).shape == (3,)
    grid = np.linspace(0, path.u_max, 12).reshape(3, 4)
    assert path.positions(grid).shape == (3, 4, 3)
    assert np.array_equal(path.positions(grid)[1, 2], path.positions(grid[1, 2]))
    assert path.positions([0.0, 1.0]).shape == (2, 3)
    assert isinstance(path.s_of_u(1.0), float)
    frames = path.orient(grid, "frenet")
    assert frames.quaternions.shape == (3, 4, 4)
    assert frames.matrices.shape == (3, 4, 3, 3)
    assert frames.fell_back.shape == (3, 4)
    angles, lock = frames.euler("ZYX")
    assert angles.shape == (3, 4, 3) and lock.shape == (3, 4)
    assert len(frames) == 12


def test_arc_length_and_its_inverse():
    path = pathfollow.Path.read(FIXTURES / "loop.txt", closed=True)
    s = np.linspace(0, path.length, 50)
    assert np.abs(path.s_of_u(path.u_of_s(s)) - s).max() < 1e-9 * path.length
    assert path.s_of_u(path.u_max) == pytest.approx(path.length, rel=1e-15)
    even = path.parameters(count=11)
    steps = np.diff(path.s_of_u(even))
    assert np.abs(steps - path.length / 10).max() < 1e-9 * path.length
    assert len(path.parameters(arc_step=path.length / 4)) == 5


def test_the_angle_forms_are_scipys_rotation(files):
    for file in files:
        path = pathfollow.Path.read(file)
        frames = path.orient(path.parameters(per_segment=7), "rmf")
        r = Rotation.from_quat(frames.quaternions)
        assert np.abs(frames.matrices - r.as_matrix()).max() < 1e-12
        angle, axis = frames.axis_angle()
        assert np.abs(np.radians(angle)[:, None] * axis - r.as_rotvec()).max() < 1e-9
        for seq in ("YXZ", "ZYX", "xyz", "zxz"):
            angles, lock = frames.euler(seq)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # SciPy's gimbal-lock warning
                want = r.as_euler(seq, degrees=True)
            free = ~lock
            if free.any():
                diff = (angles[free] - want[free] + 180.0) % 360.0 - 180.0
                assert np.abs(diff).max() < 1e-9, (file, seq)
            # where locked, the rotation the angles make is still the frame
            if lock.any():
                back = Rotation.from_euler(seq, angles[lock], degrees=True)
                assert (back.inv() * r[lock]).magnitude().max() < 1e-9


def test_the_comparison_is_compares_json(files):
    for file in files[:4]:
        path = pathfollow.Path.read(file)
        want = json.loads(run("compare", "--path", str(file), "--format", "json"))
        assert path.compare() == want, file
    path = pathfollow.Path.read(files[0], closed=True)
    want = json.loads(run("compare", "--path", str(files[0]), "--closed", "--format", "json",
                          "--per-segment", "25"))
    assert path.compare(25) == want


def test_the_key_comparison_is_compares_json(files):
    for file in files[:3]:
        path = pathfollow.Path.read(file)
        for keys, seq in ((4, "YXZ"), (2, "zxz")):
            want = json.loads(run("compare", "--path", str(file), "--keys", str(keys),
                                  "--euler", seq, "--format", "json"))
            assert path.compare_keys(keys, seq=seq) == want, (file, keys, seq)


def test_a_models_arrays_are_what_info_says():
    models = [FIXTURES / "dart.obj", FIXTURES / "dart.glb"]
    course = ROOT.parent / "shared" / "testdata" / "models"
    if course.is_dir():
        models += sorted(course.glob("*.obj"))[:3]
    for file in models:
        model = pathfollow.read_model(file)
        info = json.loads(run("info", "--model", str(file), "--format", "json"))
        v = model["vertices"]
        assert v.shape == (info["mesh_vertices"], 3) and model["normals"].shape == v.shape
        assert model["triangles"].shape[1] == 3
        assert model["triangles"].max() < len(v)
        assert np.allclose(v.min(axis=0), info["bbox_min"]) and np.allclose(v.max(axis=0), info["bbox_max"])
        assert np.abs(np.linalg.norm(model["normals"], axis=1) - 1).max() < 1e-5
        assert (model["colors"] is None) == (info["colors"] == 0)


def test_an_export_is_exports_bytes(tmp_path):
    file = FIXTURES / "s-curve.txt"
    path = pathfollow.Path.read(file)
    others = [m for m in pathfollow.METHODS if m != "frenet"]
    cases = [
        ("plain.glb", {}, []),
        ("model.gltf", {"model": FIXTURES / "dart.obj", "duration": 4.0, "fps": 24.0},
         ["--model", str(FIXTURES / "dart.obj"), "--duration", "4", "--fps", "24"]),
        ("all.glb", {"methods": ["frenet", *others], "with_path": True, "tolerance_deg": 1.0},
         ["--method", "frenet", "--all-methods", "--with-path", "--tolerance-deg", "1"]),
    ]
    for name, kwargs, flags in cases:
        ours, theirs = tmp_path / f"py-{name}", tmp_path / f"cli-{name}"
        path.export(ours, **kwargs)
        run("export", "--path", str(file), "--out", str(theirs), *flags)
        assert ours.read_bytes() == theirs.read_bytes(), name
    with pytest.raises(ValueError, match="file=.*glb"):
        path.export(tmp_path / "animation.fbx")
    with pytest.raises(OSError):
        path.export(file.with_suffix(".glb").parent / "no-such-folder" / "x.glb")


def test_a_path_and_its_frames_are_shared_between_threads():
    path = pathfollow.Path.read(FIXTURES / "s-curve.txt")
    us = path.parameters(per_segment=50)
    alone = path.orient(us, "banked").quaternions
    results = [None] * 4

    def work(i):
        results[i] = path.orient(us, "banked").quaternions

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(r, alone) for r in results)


BAD = [
    # what a person does, and the start of what they are told
    ("pathfollow.Path.read(BAD)", "InputError", "bad.txt:"),
    ("pathfollow.Path([[0, 0, 0], [1, 0, 0], [2, 1, 0]])", "ValueError", "points:"),
    ("pathfollow.Path(np.zeros((5, 2)))", "ValueError", "points takes an (n, 3) array"),
    ("pathfollow.Path([[0, 0, 0], [1, 0, 0], [2, np.nan, 0], [3, 1, 1]])", "ValueError", "points[2, 1] is NaN"),
    ("pathfollow.Path.read(LOOP).orient(0.5, 'wobbly')", "ValueError", "method=\"wobbly\" is not a method"),
    ("pathfollow.Path.read(LOOP).orient(0.5, speed=-1)", "ValueError", "speed=-1"),
    ("pathfollow.Path.read(LOOP).orient(0.5, forward='+q')", "ValueError", "forward=\"+q\""),
    ("pathfollow.Path.read(LOOP).orient(0.5, colour='red')", "TypeError", "colour"),
    ("pathfollow.Path.read(LOOP).parameters(count=-3)", "ValueError", "count=-3"),
    ("pathfollow.Path.read(LOOP).positions('abc')", "TypeError", "u takes a number"),
    ("pathfollow.Path.read(LOOP).orient(0.5).euler('YXQ')", "ValueError", "seq=\"YXQ\""),
    ("pathfollow.read_model(MISSING)", "InputError", "missing.obj"),
]


@pytest.mark.parametrize("code,kind,start", BAD)
def test_bad_input_raises_and_never_aborts(code, kind, start):
    # in a child interpreter: an abort (a Rust panic across the boundary) would be seen
    script = f"""
import numpy as np, pathfollow
BAD = {str(FIXTURES / 'bad.txt')!r}
LOOP = {str(FIXTURES / 'loop.txt')!r}
MISSING = {str(FIXTURES / 'missing.obj')!r}
try:
    {code}
except Exception as e:
    print(type(e).__name__, isinstance(e, ValueError), e)
else:
    print("no error")
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    name, is_value_error, message = done.stdout.strip().split(" ", 2)
    assert name == kind, done.stdout
    assert start in message, done.stdout
    assert "\n" not in message and "os error" not in message and ".rs" not in message
    if kind == "InputError":
        assert is_value_error == "True"
