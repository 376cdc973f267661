#!/usr/bin/env bash
# Render and viewer speed: frames per second of `pathfollow render` to PNG (a sequence) and
# to GIF at 640x480 with the course plane (../shared/testdata/models/f16.obj, 4.6k
# triangles) and with a 50k-triangle model made here, and the viewer's frame rate at
# 1280x720 (under Xvfb when there is no display). Needs hyperfine and, for the viewer, Xvfb.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q
bin=target/release/pathfollow
work=target/bench-render
mkdir -p "$work"
# a UV sphere of 50,880 triangles
[ -f "$work/sphere50k.obj" ] || python3 bench/sphere.py 160 "$work/sphere50k.obj"
frames=60
models=("$work/sphere50k.obj")
[ -f ../shared/testdata/models/f16.obj ] && models=(../shared/testdata/models/f16.obj "${models[@]}")
for model in "${models[@]}"; do
    mkdir -p "$work/seq"
    for out in "$work/seq/f%04d.png" "$work/anim.gif"; do
        hyperfine -N --warmup 1 --runs 3 --export-json "$work/run.json" \
            "$bin render --model $model --frames $frames --size 640x480 --out $out" >/dev/null
        mean=$(python3 -c "import json;print(json.load(open('$work/run.json'))['results'][0]['mean'])")
        python3 -c "print(f'render {\"$(basename "$model")\":16} {\"$(basename "$out")\":12} {$frames/$mean:6.1f} frames/s  ({$mean:.2f} s for $frames)')"
    done
done
display=${DISPLAY:-}
if [ -z "$display" ] && command -v Xvfb >/dev/null; then
    Xvfb :93 -screen 0 1600x900x24 -nolisten tcp >/dev/null 2>&1 &
    xvfb=$!
    trap 'kill $xvfb 2>/dev/null || true' EXIT
    sleep 1
    display=:93
fi
if [ -n "$display" ]; then
    for model in "${models[@]}"; do
        DISPLAY=$display "$bin" view --model "$model" --quit-after 6 2>&1 | grep 'pathfollow view:' | sed "s|^|viewer $(basename "$model"): |"
    done
fi
