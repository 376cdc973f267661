#!/usr/bin/env bash
# The editor's frame rate while a control point is dragged, in the native viewer at
# 1280x720 on Mesa (llvmpipe) under Xvfb, with xdotool's real pointer: the built-in spiral
# (its 9th point) and the 100,000-point walk of bench/scale.sh (its middle point). The
# viewer counts the frames drawn while a gesture moves points; the idle frame rate of the
# same run is the reference. Needs xvfb, xdotool and a release build of pathfollow;
# `bash bench/scale.sh` writes the walk (or it is made here).
# Targets (issue 23): 30 frames/s on the spiral, 10 on the 100,000-point walk.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p pathfollow
bin=target/release/pathfollow
dir=$(mktemp -d)
trap 'kill $xvfb 2>/dev/null || true; rm -rf "$dir"' EXIT
walk=target/bench-scale/walk100k.txt
[ -f "$walk" ] || bash bench/scale.sh none >/dev/null
Xvfb :79 -screen 0 1280x720x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
sleep 1
export DISPLAY=:79
# drag(NAME, PATH-ARGS..., INDEX): the viewer in edit mode, the point's place from the
# state file, then 6 s of pointer motion with the button held
drag() {
    local name=$1 index=$2
    shift 2
    rm -f "$dir/state.json"
    PATHFOLLOW_VIEWER_STATE="$dir/state.json" "$bin" view --edit --no-antialiasing \
        --quit-after 20 "$@" > "$dir/log.txt" 2>&1 &
    local viewer=$!
    for _ in $(seq 100); do [ -s "$dir/state.json" ] && break; sleep 0.2; done
    sleep 3
    local xy
    xy=$(python3 -c "
import json,sys; s=json.load(open('$dir/state.json')); p=s['points'][$index]
print(int(p[0]), int(p[1]))")
    set -- $xy
    local x=$1 y=$2 window
    window=$(xdotool search --onlyvisible --pid $viewer | head -1)
    xdotool windowfocus "$window"
    xdotool mousemove "$x" "$y"; sleep 0.3
    xdotool mousedown 1
    for k in $(seq 120); do
        xdotool mousemove $((x + (k % 20) * 3)) $((y + (k % 13) * 2)); sleep 0.05
    done
    xdotool mouseup 1
    wait $viewer
    echo "$name: $(grep -h 'frames' "$dir/log.txt" | tr '\n' ' ')"
}
drag "spiral" 8
# the object kept before the point dragged, then after it (what is made again runs from
# the stretch before the point to the object)
drag "walk100k, object at u 25000" 50000 --path "$walk" --at 25000
drag "walk100k, object at u 75000" 50000 --path "$walk" --at 75000
