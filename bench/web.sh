#!/usr/bin/env bash
# The web page against the native viewer, in one run on this machine: the wasm's size
# gzipped, the time from navigation to the first drawn frame and the frame rate at
# 1280x720 with the spiral in headless Chromium (SwiftShader), and the native viewer's frame
# rate at the same size on Mesa (llvmpipe/lavapipe) under Xvfb. Needs `bash web/build.sh`,
# `npm ci --prefix web`, Debian's chromium and xvfb, and a release build of pathfollow.
set -euo pipefail
cd "$(dirname "$0")/.."
wasm=web/dist/pathfollow_web_bg.wasm
gz=$(gzip -9 -c "$wasm" | wc -c)
js=$(gzip -9 -c web/dist/pathfollow_web.js | wc -c)
echo "wasm: $(stat -c %s "$wasm") bytes, $gz gzipped (+ $js of JS gzipped); target at most 4 MB"
web=$(node bench/web.mjs)
echo "web page: $web"
cargo build --release -q -p pathfollow
Xvfb :78 -screen 0 1600x900x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true' EXIT
sleep 1
native=$(DISPLAY=:78 target/release/pathfollow view --quit-after 8 2>&1 | grep "drew" || true)
echo "native viewer: $native"
python3 - "$web" "$native" <<'PY'
import json, re, sys
web = json.loads(sys.argv[1])
m = re.search(r"\(([\d.]+) frames/s\)", sys.argv[2])
native = float(m.group(1)) if m else float("nan")
print(f"first frame {web['first_frame_s']:.2f} s (target 1.5 s); "
      f"web {web['fps']:.1f} frames/s against native {native:.1f}: {web['fps'] / native:.2f}x (target 0.7x)")
PY
