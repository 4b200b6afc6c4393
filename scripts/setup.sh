#!/usr/bin/env bash
# Idempotent setup for wheelrail on Debian 12 (root or sudo; registries only).
# Installs only what is missing; takes well under a second when all is there.
#   - rust target wasm32-unknown-unknown (+ clippy, rustfmt)
#   - apt: chromium, chromium-driver (browser tests), fonts-dejavu-core (without a
#     font, canvas text draws nothing)
#   - cargo install: wasm-bindgen-cli (= the version pinned in Cargo.toml) and
#     wasm-pack, side by side (6-8 min each, cold)
#   - npm into .tools/: binaryen (wasm-opt; Debian 12's binaryen 108 silently breaks
#     wasm-bindgen output) and playwright-core (drives Debian's Chromium, no download)
#   - pip into a venv .tools/docsite-venv: mkdocs and mkdocs-material (the documentation
#     site the embedding e2e test builds, tests/e2e/docsite.test.mjs); apt python3-venv
#     if python3 has no venv/ensurepip
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

# wasm-bindgen-cli must equal the wasm-bindgen in Cargo.lock exactly; Cargo.toml pins it "=x.y.z".
WBG_VERSION=$(sed -n 's/^wasm-bindgen = { version = "=\([0-9.]*\)".*/\1/p; s/^wasm-bindgen = "=\([0-9.]*\)"/\1/p' Cargo.toml | head -n1)
WASM_PACK_VERSION=0.15.1
BINARYEN_VERSION=132.0.0
PLAYWRIGHT_VERSION=1.66.0
MKDOCS_VERSION=1.6.1
MKDOCS_MATERIAL_VERSION=9.8.3
TOOLS_DIR="$ROOT/.tools"

log() { printf '[setup] %s\n' "$*" >&2; }
die() { log "ERROR: $*"; exit 1; }

[ -n "$WBG_VERSION" ] || die 'no wasm-bindgen = "=x.y.z" pin found in Cargo.toml'
grep -q "^name = \"wasm-bindgen\"\$" Cargo.lock 2>/dev/null &&
  ! grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | grep -q "^version = \"$WBG_VERSION\"\$" &&
  die "Cargo.lock's wasm-bindgen differs from the pin $WBG_VERSION in Cargo.toml"

export PATH="$HOME/.cargo/bin:$PATH"
for tool in cargo rustup npm node python3; do
  command -v "$tool" >/dev/null 2>&1 || die "$tool not found"
done

# 1. Rust: wasm target and lint/format components.
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi
cargo clippy --version >/dev/null 2>&1 || { log "rustup component add clippy"; rustup component add clippy; }
cargo fmt --version >/dev/null 2>&1 || { log "rustup component add rustfmt"; rustup component add rustfmt; }

# 2. Debian packages.
need_apt=()
[ -x /usr/bin/chromium ] || need_apt+=(chromium)
[ -x /usr/bin/chromedriver ] || need_apt+=(chromium-driver)
[ -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || need_apt+=(fonts-dejavu-core)
python3 -c 'import venv, ensurepip' 2>/dev/null || need_apt+=(python3-venv)
if [ ${#need_apt[@]} -gt 0 ]; then
  SUDO=()
  [ "$(id -u)" -eq 0 ] || SUDO=(sudo)
  log "apt-get install ${need_apt[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" apt-get update -qq
  "${SUDO[@]}" apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi

# 3. cargo-installed tools, side by side. --locked first; it can fail to resolve
#    against the registry, then retry without it.
has_version() { "$1" --version 2>/dev/null | grep -q " $2\$"; }
cargo_install() { # crate version
  local t0=$SECONDS
  cargo install -q "$1" --version "$2" --locked --force 2>"$ROOT/target/setup-$1.log" ||
    cargo install -q "$1" --version "$2" --force 2>>"$ROOT/target/setup-$1.log" ||
    { cat "$ROOT/target/setup-$1.log" >&2; return 1; }
  log "installed $1 $2 ($((SECONDS - t0)) s)"
}
mkdir -p "$ROOT/target"
pids=()
names=()
if ! has_version wasm-bindgen "$WBG_VERSION"; then
  log "cargo install wasm-bindgen-cli $WBG_VERSION (about 8 min cold)"
  cargo_install wasm-bindgen-cli "$WBG_VERSION" &
  pids+=($!); names+=(wasm-bindgen-cli)
fi
if ! has_version wasm-pack "$WASM_PACK_VERSION"; then
  log "cargo install wasm-pack $WASM_PACK_VERSION (about 6 min cold)"
  cargo_install wasm-pack "$WASM_PACK_VERSION" &
  pids+=($!); names+=(wasm-pack)
fi

# 4. npm tools into .tools/ (while cargo compiles), exact versions.
npm_version() { node -p "require('$TOOLS_DIR/node_modules/$1/package.json').version" 2>/dev/null || true; }
if [ "$(npm_version binaryen)" != "$BINARYEN_VERSION" ] ||
   [ "$(npm_version playwright-core)" != "$PLAYWRIGHT_VERSION" ]; then
  log "npm install binaryen@$BINARYEN_VERSION playwright-core@$PLAYWRIGHT_VERSION into .tools/"
  mkdir -p "$TOOLS_DIR"
  npm install --silent --no-audit --no-fund --save-exact --prefix "$TOOLS_DIR" \
    "binaryen@$BINARYEN_VERSION" "playwright-core@$PLAYWRIGHT_VERSION" >/dev/null
fi

# 5. pip tools into a venv in .tools/ (while cargo compiles), exact versions.
DOCSITE_VENV="$TOOLS_DIR/docsite-venv"
pip_version() { "$DOCSITE_VENV/bin/python" -c "import importlib.metadata as m; print(m.version('$1'))" 2>/dev/null || true; }
if [ "$(pip_version mkdocs)" != "$MKDOCS_VERSION" ] ||
   [ "$(pip_version mkdocs-material)" != "$MKDOCS_MATERIAL_VERSION" ]; then
  log "pip install mkdocs==$MKDOCS_VERSION mkdocs-material==$MKDOCS_MATERIAL_VERSION into .tools/docsite-venv/"
  mkdir -p "$TOOLS_DIR"
  [ -x "$DOCSITE_VENV/bin/pip" ] || python3 -m venv "$DOCSITE_VENV"
  "$DOCSITE_VENV/bin/pip" install -q --disable-pip-version-check \
    "mkdocs==$MKDOCS_VERSION" "mkdocs-material==$MKDOCS_MATERIAL_VERSION" >/dev/null
fi

failed=()
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" || failed+=("${names[$i]}")
done
[ ${#failed[@]} -eq 0 ] || die "cargo install failed: ${failed[*]}"

# 6. Check what the build and tests rely on.
has_version wasm-bindgen "$WBG_VERSION" || die "wasm-bindgen $WBG_VERSION missing"
has_version wasm-pack "$WASM_PACK_VERSION" || die "wasm-pack $WASM_PACK_VERSION missing"
"$TOOLS_DIR/node_modules/.bin/wasm-opt" --version >/dev/null || die "wasm-opt missing in .tools/"
[ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ] || die "chromium or chromedriver missing"
"$DOCSITE_VENV/bin/mkdocs" --version >/dev/null || die "mkdocs missing in .tools/docsite-venv/"
log "ready: $(wasm-bindgen --version), $(wasm-pack --version), $("$TOOLS_DIR/node_modules/.bin/wasm-opt" --version), $(/usr/bin/chromium --version 2>/dev/null)"
