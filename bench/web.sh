#!/usr/bin/env bash
# The web page against the native viewer, in one run on this machine, at 1280x720: the
# wasm's size gzipped; for each scene (the spiral; the 100,000-point walk playing and
# paused; a 1,001,112-triangle sphere as .glb) the page's time from navigation to the first
# picture of its views, its frame rate, its memory, the time of each frame phase and of the GPU's
# work by what it draws into in headless Chromium (SwiftShader), and the native viewer's
# frame rate on Mesa (lavapipe or llvmpipe) under Xvfb. Frame rates and first pictures
# are the medians of PATHFOLLOW_BENCH_RUNS runs (default 3; one run's page or desktop
# varies by up to a tenth), each run the page's scenes then the desktop's; the phases,
# memory and GPU times are the first run's. Needs `bash web/build.sh`,
# `npm ci --prefix web`, Debian's chromium and xvfb.
set -euo pipefail
cd "$(dirname "$0")/.."
work=target/bench-web
mkdir -p "$work"
[ -f "$work/walk100k.txt" ] || python3 - "$work/walk100k.txt" <<'PY'
import random, sys
rng = random.Random(1)
x = y = z = 0.0
with open(sys.argv[1], "w") as f:
    for _ in range(100_000):
        x += rng.uniform(-1, 1); y += rng.uniform(-1, 1); z += rng.uniform(-1, 1)
        f.write(f"{x:.5f} {y:.5f} {z:.5f}\n")
PY
[ -f "$work/sphere.glb" ] || python3 bench/sphere.py 708 "$work/sphere.glb"
wasm=web/dist/pathfollow_web_bg.wasm
gz=$(gzip -9 -c "$wasm" | wc -c)
js=$(gzip -9 -c web/dist/pathfollow_web.js | wc -c)
echo "wasm: $(stat -c %s "$wasm") bytes, $gz gzipped (+ $js of JS gzipped); target at most 4 MB"

export PATHFOLLOW_BENCH_DIR=$PWD/$work
export PATHFOLLOW_SCENES='{"spiral": "", "walk": "?path=extra/walk100k.txt", "walk paused": "?path=extra/walk100k.txt&u=0.5", "sphere": "?model=extra/sphere.glb"}'
runs=${PATHFOLLOW_BENCH_RUNS:-3}
cargo build --release -q -p pathfollow
Xvfb :78 -screen 0 1600x900x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
results=$(mktemp)
trap 'kill $xvfb 2>/dev/null || true; rm -f "$results"' EXIT
sleep 1
native() {
    DISPLAY=:78 target/release/pathfollow view --quit-after 10 "$@" 2>&1 | grep "drew" || true
}
for run in $(seq "$runs"); do
    # the GPU's timing once: it takes as long as the rest and does not vary with the run
    gpu=$([ "$run" = 1 ] && echo 1 || echo 0)
    page=$(PATHFOLLOW_BENCH_GPU=$gpu node bench/web.mjs)
    desktop=$(printf '%s\n' "$(native)" "$(native --path "$work/walk100k.txt")" \
        "$(native --path "$work/walk100k.txt" --at 0.5)" "$(native --model "$work/sphere.glb")" |
        python3 -c 'import json, re, sys; print(json.dumps([float(m.group(1)) if (m := re.search(r"\(([\d.]+) frames/s\)", l)) else float("nan") for l in sys.stdin]))')
    echo "{\"page\": $page, \"desktop\": $desktop}" >>"$results"
done
python3 - "$results" <<'PY'
import json, statistics, sys
runs = [json.loads(line) for line in open(sys.argv[1])]
names = ["spiral", "walk", "walk paused", "sphere"]
web = runs[0]["page"]
def median(f):
    return statistics.median(f(r) for r in runs)
for name in web:
    web[name]["fps"] = median(lambda r: r["page"][name]["fps"])
    web[name]["first_picture_s"] = median(lambda r: r["page"][name]["first_picture_s"])
native = {name: median(lambda r: r["desktop"][i]) for i, name in enumerate(names)}
print(f"{len(runs)} runs; frames a second, page then desktop, each run:")
for name in names:
    rates = "  ".join(f"{r['page'][name]['fps']:5.2f}/{r['desktop'][names.index(name)]:5.2f}" for r in runs)
    print(f"  {name:12} {rates}")
for i, r in enumerate(runs):
    p, d = r["page"], r["desktop"]
    print(f"  run {i + 1}: sphere against spiral, page {p['sphere']['fps'] / p['spiral']['fps']:.3f} and "
          f"desktop {d[3] / d[0]:.3f}; spiral, page against desktop {p['spiral']['fps'] / d[0]:.2f}x")
print(f"{'scene':12} {'page':>8} {'desktop':>8} {'page/desk':>9} {'1st picture':>11} {'JS heap':>8} {'wasm':>8}")
for name, w in web.items():
    n = native[name]
    print(f"{name:12} {w['fps']:8.2f} {n:8.2f} {w['fps'] / n:8.2f}x {w['first_picture_s']:10.2f}s"
          f" {w['js_heap_mb']:6.1f}MB {w['wasm_mb']:6.0f}MB")
s = web["spiral"]["fps"]
print(f"walk on the page against the page's spiral: playing {web['walk']['fps'] / s:.2f}x, "
      f"paused {web['walk paused']['fps'] / s:.2f}x (target 0.5x)")
print(f"sphere against spiral: page {web['sphere']['fps'] / s:.3f}, desktop "
      f"{native['sphere'] / native['spiral']:.3f} (target: the page's at least the desktop's)")
print(f"spiral, page against desktop: {s / native['spiral']:.2f}x (target 0.5x)")
print("the page's frame phases, ms a frame (the GPU's own time is not among them):")
for name, w in web.items():
    print(f"  {name:12} " + "  ".join(f"{k} {v:.2f}" for k, v in w["phases"].items()))
print("the page's GPU work (SwiftShader), ms a frame by what it draws into, each call waited for:")
for name, w in web.items():
    print(f"  {name:12} " + "  ".join(f"{k} {v:.2f}" for k, v in w["gpu"].items()))
PY
