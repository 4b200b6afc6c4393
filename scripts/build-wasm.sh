#!/usr/bin/env bash
# Builds the two release wasm packages: pkg/ (wheelrail.js + wheelrail_bg.wasm),
# the page's module, without the fitting code; and pkg-worker/, the browser
# worker's module, with it, the exact receptance and the SVG exports (cargo
# feature `worker`). Run scripts/setup.sh first
# (serve.sh and test.sh do).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

# wasm-pack runs the first wasm-opt on PATH: it must be binaryen's npm build in
# .tools/, never Debian 12's binaryen 108 (its output breaks wasm-bindgen glue).
export PATH="$ROOT/.tools/node_modules/.bin:$HOME/.cargo/bin:$PATH"
wasm_opt=$(command -v wasm-opt || true)
if [ "$wasm_opt" != "$ROOT/.tools/node_modules/.bin/wasm-opt" ]; then
  echo "[build-wasm] expected wasm-opt from .tools/ (run scripts/setup.sh), found: ${wasm_opt:-none}" >&2
  exit 1
fi

# --mode no-install: use the wasm-bindgen installed by setup.sh, or fail fast
# instead of downloading or compiling another one.
# The page's module is optimised for size (opt-level z: it is downloaded
# before the page can compute; LLVM keeps IEEE semantics at every level, so
# its numbers are those of the CLI), the worker's for speed (the fit): this
# crate at opt-level 3. The dependencies are built once, at opt-level z, for
# both (their own code is small; what the fit runs through, nalgebra's
# generics and libm, is optimised again in the worker's single-unit LTO, at
# this crate's opt-level 3).
export CARGO_PROFILE_RELEASE_OPT_LEVEL=z
wasm-pack --log-level warn build --mode no-install --target web --release --out-dir pkg
wasm-pack --log-level warn build --mode no-install --target web --release --out-dir pkg-worker -- \
  --features worker --config 'profile.release.package.wheelrail.opt-level=3'


for wasm in pkg/wheelrail_bg.wasm pkg-worker/wheelrail_bg.wasm; do
  raw=$(stat -c %s "$wasm")
  gz=$(gzip -9 -c "$wasm" | wc -c)
  echo "[build-wasm] $wasm: $((raw / 1024)) KiB raw, $((gz / 1024)) KiB gzip -9 ($raw / $gz bytes)"
done

# The service worker's precache list and build id (www/sw.js imports it): the
# page's own files, and a hash of their contents, so that a new build gets a
# new cache and the old one is dropped.
# Every ES module of the page is listed (all of www/ but the worker itself).
files=(www/*.html www/*.css)
for f in www/*.js; do [[ $f == www/sw.js ]] || files+=("$f"); done
files+=(pkg/wheelrail.js pkg/wheelrail_bg.wasm pkg-worker/wheelrail.js pkg-worker/wheelrail_bg.wasm
  data/fits/*.json data/welds/*.csv data/vehicles/*.json)
id=$(cat "${files[@]}" | sha256sum | cut -c1-12)
{
  echo "// Written by scripts/build-wasm.sh: the service worker's build id and precache list."
  printf 'self.WHEELRAIL_BUILD = { id: "%s", files: [\n  "./",\n' "$id"
  for f in "${files[@]}"; do printf '  "../%s",\n' "$f"; done
  echo ']};'
} >pkg/build-id.js
echo "[build-wasm] pkg/build-id.js: build $id, ${#files[@]} files precached by www/sw.js"

# The page's own module stays small: the fitting and exact-receptance code live in the worker's.
# Its budget is 250 KiB gzip (gzip -9; the end-to-end test checks it by zlib level 9 too).
page_gz=$(gzip -9 -c pkg/wheelrail_bg.wasm | wc -c)
if [ "$page_gz" -gt $((250 * 1024)) ]; then
  echo "[build-wasm] pkg/wheelrail_bg.wasm is $((page_gz / 1024)) KiB gzip, over the page's 250 KiB budget" >&2
  exit 1
fi
