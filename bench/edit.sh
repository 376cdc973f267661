#!/usr/bin/env bash
# The editor's frame rate while a control point is dragged, in the native viewer at
# 1280x720 on Mesa (llvmpipe) under Xvfb, with xdotool's real pointer: the built-in spiral
# (its 9th point) and the 100,000-point walk of bench/scale.sh (its middle point), each as
# control points and as through points (`--through`: every drag solves for the control
# points again, and the path is made again from the first control point that moved). The
# viewer counts the frames drawn while a gesture moves points; the idle frame rate of the
# same run is the reference. Needs xvfb, xdotool and a release build of pathfollow;
# `bash bench/scale.sh` writes the walk (or it is made here).
# Targets (issue 23): 30 frames/s on the spiral, 10 on the 100,000-point walk; through
# points (issue 34): 30 frames/s on the spiral, the walk's rate reported.
set -euo pipefail
cd "$(dirname "$0")/.."
# PATHFOLLOW_BIN: another binary to measure (an earlier build, for before and after)
if [ -n "${PATHFOLLOW_BIN:-}" ]; then
    bin=$PATHFOLLOW_BIN
else
    cargo build --release -q -p pathfollow
    bin=target/release/pathfollow
fi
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
        --quit-after 45 "$@" > "$dir/log.txt" 2>&1 &
    local viewer=$!
    for _ in $(seq 100); do [ -s "$dir/state.json" ] && break; sleep 0.2; done
    sleep 3
    local xy
    # the point of index INDEX, or for a long path the most isolated on screen of those
    # within 10% of the path around it (the pointer grabs the handle nearest it)
    xy=$(python3 -c "
import json, math
s = json.load(open('$dir/state.json')); pts = s['points']; n = len(pts); i0 = $index
near = range(max(0, i0 - n // 10), min(n, i0 + n // 10)) if n > 1000 else [i0]
cells = {}
for j, p in enumerate(pts):
    if p: cells.setdefault((int(p[0] // 12), int(p[1] // 12)), []).append(p)
def room(p):
    cx, cy = int(p[0] // 12), int(p[1] // 12)
    d = min((math.dist(p, q) for dx in (-1, 0, 1) for dy in (-1, 0, 1)
             for q in cells.get((cx + dx, cy + dy), []) if q is not p), default=99)
    return d
best = max((j for j in near if pts[j]), key=lambda j: room(pts[j]))
print(int(pts[best][0]), int(pts[best][1]), best)")
    set -- $xy
    local x=$1 y=$2 point=$3 window
    window=$(xdotool search --onlyvisible --pid $viewer | head -1)
    xdotool windowfocus "$window"
    xdotool mousemove "$x" "$y"; sleep 0.3
    xdotool mousedown 1
    for k in $(seq 120); do
        xdotool mousemove $((x + (k % 20) * 3)) $((y + (k % 13) * 2)); sleep 0.05
    done
    xdotool mouseup 1
    wait $viewer
    local dragged
    dragged=$(python3 -c "import json; s = json.load(open('$dir/state.json')); print(s['selected'], 'in', s['edits'], 'steps')")
    echo "$name (aimed at point $point, dragged $dragged): $(grep -h 'frames' "$dir/log.txt" | tr '\n' ' ')"
}
drag "spiral" 8
# the object kept before the point dragged, then after it (what is made again runs from
# the stretch before the point to the object)
drag "walk100k, object at u 25000" 50000 --path "$walk" --at 25000
drag "walk100k, object at u 75000" 50000 --path "$walk" --at 75000
drag "spiral, through points" 8 --through
drag "walk100k through points, object at u 25000" 50000 --path "$walk" --through --at 25000
