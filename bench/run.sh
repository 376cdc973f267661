#!/usr/bin/env bash
# The engine benchmarks (criterion, one core) with their references measured in the same
# run, the ratios, and the RMF at equal accuracy against tinyspline. Takes a few minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --disable-pip-version-check scipy numpy tinyspline
mkdir -p target
python3 bench/reference.py > target/bench-reference.json
cargo bench -p pathfollow-core --bench engine -- --noplot
python3 bench/summary.py target/bench-reference.json target/criterion
# rotation-minimizing frames at equal accuracy against tinyspline (needs the release binary)
cargo build --release -q -p pathfollow
python3 bench/rmf_accuracy.py target/release/pathfollow target/criterion target/bench-reference.json
