#!/usr/bin/env bash
# Scale: how the commands grow with the path, the model and the output (issue 9), each
# figure next to its reference measured in the same run. Inputs are made here: random-walk
# control points of 100, 10,000 and 100,000 points, a smooth 100,000-point torus knot and a
# UV sphere of about a million triangles. Needs python3 with numpy (and Xvfb for the viewer
# part); takes a few minutes.
#
#   bash bench/scale.sh            # everything
#   bash bench/scale.sh render     # one part: render, sample, compare, model, viewer
#   PATHFOLLOW_BIN=old/pathfollow bash bench/scale.sh   # another binary (before and after)
set -euo pipefail
cd "$(dirname "$0")/.."
part=${1:-all}
# PATHFOLLOW_BIN: another binary to measure (an earlier build, for before and after)
if [ -n "${PATHFOLLOW_BIN:-}" ]; then
    bin=$PATHFOLLOW_BIN
else
    cargo build --release -q -p pathfollow
    bin=$PWD/target/release/pathfollow
fi
work=target/bench-scale
mkdir -p "$work"
python3 -m pip install --quiet --disable-pip-version-check numpy

python3 - "$work" <<'PY'
import math, os, random, sys
work = sys.argv[1]
def walk(n, name):
    path = os.path.join(work, name)
    if os.path.exists(path):
        return
    rng = random.Random(1)
    x = y = z = 0.0
    with open(path, "w") as f:
        for _ in range(n):
            x += rng.uniform(-1, 1); y += rng.uniform(-1, 1); z += rng.uniform(-1, 1)
            f.write(f"{x:.6f} {y:.6f} {z:.6f}\n")
for n, name in [(100, "walk100.txt"), (10_000, "walk10k.txt"), (100_003, "walk100k.txt")]:
    walk(n, name)
knot = os.path.join(work, "knot100k.txt")
if not os.path.exists(knot):
    with open(knot, "w") as f:
        n = 100_000
        for i in range(n):
            t = 2 * math.pi * i / n
            r = math.cos(11 * t) + 2.5
            f.write(f"{r*math.cos(3*t):.6f} {r*math.sin(3*t):.6f} {-math.sin(11*t):.6f}\n")
PY
# a UV sphere of 1,001,112 triangles
[ -f "$work/sphere1m.obj" ] || python3 bench/sphere.py 708 "$work/sphere1m.obj"

# seconds and peak memory (MB) of one run, the best of three
measure() {
    local best="" mem=""
    for _ in 1 2 3; do
        # a file named in $fresh is removed before each run: the run writes a new file
        # rather than also freeing the last run's (0.13 s for 290 MB on ext4)
        [ -z "${fresh:-}" ] || rm -f "$fresh"
        /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" >/dev/null 2>"$work/err.txt" || {
            cat "$work/err.txt" >&2
            return 1
        }
        read -r s kb <"$work/time.txt"
        if [ -z "$best" ] || python3 -c "import sys; sys.exit(0 if $s < $best else 1)"; then
            best=$s
            mem=$((kb / 1024))
        fi
    done
    echo "$best $mem"
}

row() { printf '%-58s %8s s %7s MB\n' "$1" "$2" "$3"; }

if [ "$part" = all ] || [ "$part" = render ]; then
    echo "== render --at 5, 640x480 (one picture)"
    read -r t100 m100 < <(measure "$bin" render --path "$work/walk100.txt" --at 5 --out "$work/r100.png")
    row "random walk, 100 points" "$t100" "$m100"
    for name in walk10k walk100k; do
        read -r t m < <(measure "$bin" render --path "$work/$name.txt" --at 5 --out "$work/r-$name.png")
        row "random walk, $name" "$t" "$m"
        python3 -c "print(f'  {$t / $t100:.1f}x the 100-point picture')"
    done
    read -r t m < <(measure "$bin" render --path "$work/knot100k.txt" --closed --at 5 --out "$work/r-knot.png")
    row "torus knot, 100,000 points" "$t" "$m"
    python3 -c "print(f'  {$t / $t100:.1f}x the 100-point picture')"
    read -r t m < <(measure "$bin" render --path "$work/walk100k.txt" --compare --at 5 --size 960x600 --out "$work/r-compare.png")
    row "random walk 100k, --compare (5 views, 960x600)" "$t" "$m"
    echo "== render --frames 40, 640x480 GIF (one camera: from the second frame the path's lines come from a layer)"
    read -r g100 gm100 < <(measure "$bin" render --path "$work/walk100.txt" --frames 40 --out "$work/g100.gif")
    row "random walk, 100 points" "$g100" "$gm100"
    read -r g m < <(measure "$bin" render --path "$work/walk100k.txt" --frames 40 --out "$work/g100k.gif")
    row "random walk, 100,000 points" "$g" "$m"
    python3 -c "print(f'  {$g / $g100:.1f}x the 100-point animation')"
fi

if [ "$part" = all ] || [ "$part" = viewer ]; then
    echo "== the viewer at 1280x720 under Xvfb (8 s each; the camera standing still, then chasing the model)"
    Xvfb :79 -screen 0 1600x900x24 -nolisten tcp >/dev/null 2>&1 &
    xvfb=$!
    sleep 1
    fps() { DISPLAY=:79 "$bin" view "$@" --quit-after 8 2>&1 | sed -n 's/.*(\([0-9.]*\) frames\/s).*/\1/p'; }
    spiral=$(fps)
    walk=$(fps --path "$work/walk100k.txt")
    knot=$(fps --path "$work/knot100k.txt" --closed)
    # the chase camera moves every frame: the path's lines are made and drawn anew each time
    chase_spiral=$(fps --chase)
    chase_walk=$(fps --chase --path "$work/walk100k.txt")
    chase_knot=$(fps --chase --path "$work/knot100k.txt" --closed)
    kill $xvfb 2>/dev/null || true
    echo "  spiral $spiral frames/s; 100k walk $walk ($(python3 -c "print(f'{$walk / $spiral:.2f}')")x); 100k knot $knot ($(python3 -c "print(f'{$knot / $spiral:.2f}')")x)"
    echo "  chase camera: spiral $chase_spiral frames/s; 100k walk $chase_walk ($(python3 -c "print(f'{$chase_walk / $chase_spiral:.2f}')")x); 100k knot $chase_knot ($(python3 -c "print(f'{$chase_knot / $chase_spiral:.2f}')")x)"
fi

if [ "$part" = all ] || [ "$part" = sample ]; then
    echo "== sample --per-segment 10 on the 100k walk: 1,000,001 CSV rows of 17 numbers"
    # numpy's file and ours are both new files (numpy's open would free an old one)
    read -r t m < <(fresh="$work/s.csv" measure "$bin" sample --path "$work/walk100k.txt" --per-segment 10 --out "$work/s.csv")
    row "pathfollow sample (shortest round-trip numbers)" "$t" "$m"
    # the target is for one core: the file system's work on the written pages counts too
    read -r t1 m1 < <(fresh="$work/s.csv" measure taskset -c 0 "$bin" sample --path "$work/walk100k.txt" --per-segment 10 --out "$work/s.csv")
    row "  the same on one core (taskset -c 0)" "$t1" "$m1"
    read -r tr mr < <(measure taskset -c 0 "$bin" sample --path "$work/walk100k.txt" --per-segment 10 --out "$work/s.csv")
    row "  on one core, replacing the last run's file" "$tr" "$mr"
    # one sample at the end needs the whole rmf and arc-length tables
    read -r ts ms < <(measure "$bin" sample --path "$work/walk100k.txt" --at 100000)
    row "  of which loading and preparing the path (sample --at u_max)" "$ts" "$ms"
    read -r tj mj < <(measure "$bin" sample --path "$work/walk100k.txt" --per-segment 10 --format json --out "$work/s.json")
    row "the same rows as JSON (525 MB, streamed like the CSV)" "$tj" "$mj"
    rm -f "$work/s.json"
    numpy=$(python3 - "$work/np.csv" <<'PY'
import os, sys, time
import numpy as np
rows = np.random.default_rng(1).standard_normal((1_000_001, 17)) * 50
if os.path.exists(sys.argv[1]):
    os.remove(sys.argv[1])
start = time.perf_counter()
np.savetxt(sys.argv[1], rows, fmt="%.17g", delimiter=",")
print(f"{time.perf_counter() - start:.2f}")
PY
)
    row "numpy savetxt, the same number of numbers (%.17g)" "$numpy" "-"
    python3 -c "print(f'  pathfollow is {$numpy / $t:.1f}x numpy (whole run against savetxt alone), {$numpy / $t1:.1f}x on one core, {$numpy / $tr:.1f}x replacing')"
fi

if [ "$part" = all ] || [ "$part" = compare ]; then
    echo "== compare on the 100k walk: memory against the number of samples"
    for n in 1 10 40; do
        read -r t m < <(measure "$bin" compare --path "$work/walk100k.txt" --per-segment "$n")
        row "compare --per-segment $n ($((n * 100000 + 1)) samples)" "$t" "$m"
    done
    read -r t m < <(measure "$bin" export --path "$work/walk100k.txt" --with-path --out "$work/walk.glb")
    row "export --with-path (glb)" "$t" "$m"
    echo "== export: memory against the number of keys (spiral, every method)"
    for d in 60 600 3600; do
        read -r t m < <(measure "$bin" export --all-methods --duration "$d" --fps 100 --out "$work/keys.glb")
        row "export --all-methods --duration $d --fps 100 ($((d * 100 + 1)) keys per method)" "$t" "$m"
    done
    rm -f "$work/keys.glb"
fi

if [ "$part" = all ] || [ "$part" = model ]; then
    echo "== the million-triangle sphere"
    size=$(stat -c %s "$work/sphere1m.obj")
    read -r t m < <(measure "$bin" info --model "$work/sphere1m.obj")
    row "info --model (load, check, measure)" "$t" "$m"
    python3 -c "print(f'  {$size / 1e6 / $t:.0f} MB/s of OBJ ({$size / 1e6:.1f} MB)')"
    read -r t m < <(measure "$bin" render --model "$work/sphere1m.obj" --at 5 --out "$work/r-sphere.png")
    row "render --at 5 with it" "$t" "$m"
    echo "  the reader alone against tobj, on the same text in memory (one core):"
    taskset -c 0 cargo bench -q -p pathfollow-io --bench obj -- --noplot 2>&1 |
        grep -E "^obj_|time:|thrpt:" | sed 's/^/    /'
fi
