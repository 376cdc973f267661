#!/usr/bin/env bash
# The first build a newcomer waits for: a clean `cargo build --release` of a fresh clone of
# HEAD (crates already downloaded), with `--timings`, then the crates that cost most. The
# dependencies built without optimization (Cargo.toml's `profile.release.package` table)
# are marked; `bench/build.sh --all-optimized` builds with them optimized too, for
# comparison (run both in one sitting: this machine's speed moves between hours).
# The timings report is kept in target/bench-build/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=$root/target/bench-build
mkdir -p "$work"
clone=$(mktemp -d)
trap 'rm -rf "$clone"' EXIT
git clone -q "$root" "$clone/src"
cd "$clone/src"
extra=()
label="as Cargo.toml says"
if [ "${1:-}" = --all-optimized ]; then
    for pkg in $(awk -F'[].[]' '/^\[profile\.release\.package\./ { print $5 }' Cargo.toml); do
        extra+=(--config "profile.release.package.$pkg.opt-level=3")
    done
    label="every dependency optimized"
fi
start=$(date +%s.%N)
cargo build --release --timings "${extra[@]}" 2>"$work/build.log"
end=$(date +%s.%N)
cp target/cargo-timings/cargo-timing.html "$work/"
size=$(stat -c %s target/release/pathfollow)
python3 - "$work/cargo-timing.html" "$start" "$end" "$label" "$size" Cargo.toml "${1:-}" <<'PY'
import json, re, sys
html, start, end, label, size, cargo_toml, flag = sys.argv[1:]
units = json.loads(re.search(r"const UNIT_DATA = (\[.*?\]);", open(html).read(), re.S).group(1))
levels = {}
if flag != "--all-optimized":
    levels = dict(re.findall(r"^\[profile\.release\.package\.([\w-]+)\]\nopt-level = (\S+)", open(cargo_toml).read(), re.M))
total = sum(u["duration"] for u in units)
print(f"clean release build ({label}): {float(end) - float(start):.0f} s wall, "
      f"{total:.0f} s of crate builds over {len(units)} units; binary {int(size) / 1e6:.1f} MB")
for u in sorted(units, key=lambda u: -u["duration"])[:15]:
    mark = f"  (opt-level {levels[u['name']]})" if u["name"] in levels else ""
    what = " build script" if "build-script" in (u.get("target") or "") or u["mode"] == "run-custom-build" else ""
    print(f"  {u['duration']:6.1f} s  {u['name']} {u['version']}{what}{mark}")
PY
