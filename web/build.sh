#!/usr/bin/env bash
# Builds the web page: the viewer compiled to WebAssembly, bound by wasm-bindgen, and
# index.html, into web/dist/ (a static site with relative URLs: serve it from any folder,
# e.g. `python3 -m http.server -d web/dist`). Installs what it needs the first time: the
# wasm32 target and the wasm-bindgen-cli of the version in Cargo.lock (cached in ~/.cargo).
set -euo pipefail
cd "$(dirname "$0")/.."

target=wasm32-unknown-unknown
rustup target list --installed | grep -qx "$target" || rustup target add "$target"

version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
if ! wasm-bindgen --version 2>/dev/null | grep -q " $version\$"; then
    echo "installing wasm-bindgen-cli $version (once)"
    cargo install wasm-bindgen-cli --version "$version"
fi

cargo build -p pathfollow-web --profile web --target "$target"
rm -rf web/dist
mkdir -p web/dist
wasm-bindgen --target web --no-typescript --out-dir web/dist \
    "target/$target/web/pathfollow_web.wasm"
cp web/index.html web/analysis.js web/dist/
echo "web/dist: $(du -sh web/dist | cut -f1), $(gzip -9 -c web/dist/pathfollow_web_bg.wasm | wc -c) bytes of wasm gzipped"
