#!/usr/bin/env bash
# Builds the release wasm package into pkg/ (wheelrail.js + wheelrail_bg.wasm),
# as loaded by www/index.html. Run scripts/setup.sh first (serve.sh and test.sh do).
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
wasm-pack --log-level warn build --mode no-install --target web --release --out-dir pkg

wasm=pkg/wheelrail_bg.wasm
raw=$(stat -c %s "$wasm")
gz=$(gzip -9 -c "$wasm" | wc -c)
echo "[build-wasm] $wasm: $((raw / 1024)) KiB raw, $((gz / 1024)) KiB gzip -9 ($raw / $gz bytes)"
