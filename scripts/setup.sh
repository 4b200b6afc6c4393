#!/usr/bin/env bash
# Idempotent setup for wheelrail on Debian 12 (root, registries only).
# Installs only what is missing; fast when everything is already there.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

# The wasm-bindgen version pinned in Cargo.toml ("=x.y.z"); wasm-bindgen-cli must match exactly.
WBG_VERSION=$(sed -n 's/^wasm-bindgen = { version = "=\([0-9.]*\)".*/\1/p; s/^wasm-bindgen = "=\([0-9.]*\)"/\1/p' Cargo.toml | head -n1)
WASM_PACK_VERSION=0.15.1
BINARYEN_VERSION=132.0.0
PLAYWRIGHT_VERSION=1.66.0
TOOLS_DIR="$ROOT/.tools"

log() { printf '[setup] %s\n' "$*" >&2; }

export PATH="$HOME/.cargo/bin:$PATH"

# 1. Rust wasm target.
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "adding rust target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

# 2. Debian packages: Chromium + driver for browser tests, a font so canvas text renders.
need_apt=()
command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)
command -v chromedriver >/dev/null 2>&1 || need_apt+=(chromium-driver)
[ -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || need_apt+=(fonts-dejavu-core)
if [ ${#need_apt[@]} -gt 0 ]; then
  log "apt-get install ${need_apt[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi

# 3. cargo-installed tools, side by side (each takes minutes cold).
pids=()
if ! wasm-bindgen --version 2>/dev/null | grep -q " $WBG_VERSION\$"; then
  log "cargo install wasm-bindgen-cli $WBG_VERSION (several minutes cold)"
  ( cargo install -q wasm-bindgen-cli --version "$WBG_VERSION" --locked 2>/dev/null \
      || cargo install -q wasm-bindgen-cli --version "$WBG_VERSION" --force ) &
  pids+=($!)
fi
if ! wasm-pack --version 2>/dev/null | grep -q "$WASM_PACK_VERSION"; then
  log "cargo install wasm-pack $WASM_PACK_VERSION (several minutes cold)"
  ( cargo install -q wasm-pack --version "$WASM_PACK_VERSION" --locked 2>/dev/null \
      || cargo install -q wasm-pack --version "$WASM_PACK_VERSION" --force ) &
  pids+=($!)
fi

# 4. npm tools: wasm-opt (binaryen's Node build; Debian 12's binaryen 108 breaks
#    wasm-bindgen output) and playwright-core (drives Debian's Chromium, no download).
if [ ! -x "$TOOLS_DIR/node_modules/.bin/wasm-opt" ] || [ ! -d "$TOOLS_DIR/node_modules/playwright-core" ]; then
  log "npm install binaryen@$BINARYEN_VERSION playwright-core@$PLAYWRIGHT_VERSION into .tools/"
  mkdir -p "$TOOLS_DIR"
  npm install --silent --no-audit --no-fund --prefix "$TOOLS_DIR" \
    "binaryen@$BINARYEN_VERSION" "playwright-core@$PLAYWRIGHT_VERSION" >/dev/null
fi

for p in "${pids[@]}"; do wait "$p"; done
wasm-bindgen --version | grep -q " $WBG_VERSION\$" || { log "wasm-bindgen $WBG_VERSION missing"; exit 1; }
wasm-pack --version >/dev/null || { log "wasm-pack missing"; exit 1; }
log "ready: $(wasm-bindgen --version), $(wasm-pack --version), $("$TOOLS_DIR/node_modules/.bin/wasm-opt" --version)"
