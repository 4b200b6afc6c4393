#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run): setup, format, lints, native
# tests, browser tests, the release wasm build and an end-to-end page test.
# Prints which stage failed and exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
export PATH="$ROOT/.tools/node_modules/.bin:$HOME/.cargo/bin:$PATH"

STAGE="start"
SERVER_PID=""
T0=$SECONDS
STAGE_T0=$SECONDS
stage() {
  [ "$STAGE" = start ] || printf '[test] %s: ok (%ds)\n' "$STAGE" $((SECONDS - STAGE_T0))
  STAGE=$1
  STAGE_T0=$SECONDS
  printf '\n[test] ===== %s =====\n' "$STAGE"
}
finish() {
  rc=$?
  if [ -n "$SERVER_PID" ]; then kill "$SERVER_PID" 2>/dev/null || true; wait "$SERVER_PID" 2>/dev/null || true; fi
  if [ "$rc" -ne 0 ]; then
    printf '\n[test] FAILED at stage: %s (exit %d, after %ds)\n' "$STAGE" "$rc" $((SECONDS - T0)) >&2
    case $STAGE in
      "browser tests"*)
        echo "[test] hint: wasm-pack test compiles every tests/*.rs for wasm32; gate native-only files" \
          "(proptest, criterion, processes) with #![cfg(not(target_arch = \"wasm32\"))]" >&2 ;;
      "format"*) echo "[test] hint: cargo fmt (or rustfmt --edition 2024 <your files>)" >&2 ;;
    esac
  else
    printf '[test] %s: ok (%ds)\n\n[test] ALL STAGES PASSED (%ds)\n' "$STAGE" $((SECONDS - STAGE_T0)) $((SECONDS - T0))
  fi
  exit "$rc"
}
trap finish EXIT

stage "setup (scripts/setup.sh)"
bash scripts/setup.sh

stage "format (cargo fmt --check)"
cargo fmt --check

stage "lint native (cargo clippy --all-targets)"
cargo clippy --all-targets -- -D warnings

# src/wasm.rs and tests/web.rs only exist for wasm32: lint them there too (the
# native-only test files are left out: under wasm32 their tests are dead code).
stage "lint wasm32 (cargo clippy --target wasm32-unknown-unknown, page and worker features, browser tests)"
cargo clippy --target wasm32-unknown-unknown --lib -- -D warnings
cargo clippy --target wasm32-unknown-unknown --lib --features worker --test web --test web_track --test web_custom --test web_scenarios -- -D warnings

stage "native tests (cargo test, incl. doctests)"
cargo test

# Compiles every tests/*.rs for wasm32; browser tests live in tests/web*.rs
# (with the worker's `worker` feature, so the custom-track fit and the SVG
# exports are tested too).
stage "browser tests (wasm-pack test --headless --chrome --features worker)"
wasm-pack --log-level warn test --mode no-install --headless --chrome --chromedriver /usr/bin/chromedriver --features worker

stage "release wasm build (scripts/build-wasm.sh)"
bash scripts/build-wasm.sh

stage "end-to-end page test (node --test tests/e2e/)"
mkdir -p target
PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
python3 -m http.server --bind 127.0.0.1 --directory "$ROOT" "$PORT" >target/e2e-server.log 2>&1 &
SERVER_PID=$!
for _ in $(seq 50); do
  python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$PORT/www/')" 2>/dev/null && break
  kill -0 "$SERVER_PID" 2>/dev/null || { cat target/e2e-server.log >&2; exit 1; }
  sleep 0.2
done
rm -rf target/e2e
WHEELRAIL_E2E_URL="http://127.0.0.1:$PORT/www/" node --test --test-reporter=spec tests/e2e/*.test.mjs
echo "[test] screenshots: $(ls target/e2e/*.png | tr '\n' ' ')"
