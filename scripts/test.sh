#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run): setup, format, lints, native
# tests, browser tests, the release wasm build and the end-to-end page tests.
# Prints which stage failed and exits non-zero on any failure.
#
# After setup and format, three lanes run side by side (each a chain of
# stages that depend on each other; the lanes do not), so that one lane's
# serial work (a large crate's front end, the release build's single-unit
# LTO link, a test binary's slowest tests, the browser) leaves the other
# core to the others:
#   native   the native tests: the integration tests first (the longest
#            chain of the run: the library's build at opt-level 2, then the
#            274 tests), then the library's unit tests, then the doctests
#                                                         (target/debug)
#   browser  lint native, lint wasm32, then the browser tests
#                                                         (target/wasm-tests:
#            its own directory, so that it does not wait for the native
#            lane's lock on target/debug; the lints only check, and share
#            the host's build scripts and proc macros there with the wasm32
#            build)
#   page     the release wasm build, then the end-to-end page tests, three
#            files at a time      (target/release, target/wasm32-unknown-unknown/release)
# Each lane's output goes to target/test-logs/LANE.log and is printed when
# the lane ends; a failing lane stops the others.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
export PATH="$ROOT/.tools/node_modules/.bin:$HOME/.cargo/bin:$PATH"
LOGS="$ROOT/target/test-logs"
# No incremental compilation: a run builds each crate once, and the
# incremental cache (its query results, 256 codegen units at opt-level 2)
# only costs time then. (A plain `cargo test` afterwards rebuilds once.)
export CARGO_INCREMENTAL=0
T0=$SECONDS

# The stage being run, in the current lane ("main" before the lanes start).
LANE=main
STAGE=start
STAGE_T0=$SECONDS
# CPU seconds (user + system) of the commands this shell has run and waited
# for, from bash's `times`: a stage's line gives its wall time and its CPU
# time, so a slow stage shows whether it computes or waits for the machine.
# (`times` runs here, in this shell: in a subshell it would count the
# subshell's children only.)
cpu_now() {
  local _ children f="${TMPDIR:-/tmp}/wheelrail-test-times.$BASHPID"
  times >"$f"
  { read -r _; read -r children; } <"$f"
  rm -f "$f"
  CPU_NOW=$(awk -v t="$children" 'BEGIN { n = split(t, f, " "); s = 0; for (i = 1; i <= n; i++) { split(f[i], ms, "m"); s += ms[1] * 60 + ms[2] } printf "%d", s }')
}
cpu_now
STAGE_CPU=$CPU_NOW
stage_time() { # sets STAGE_TIME (a function, not $(…): see cpu_now)
  cpu_now
  STAGE_TIME="$((SECONDS - STAGE_T0)) s, $((CPU_NOW - STAGE_CPU)) s CPU"
}
exec 3>&1 # the terminal: stage lines go there live, from every lane
say() { # a stage line: to the lane's log and, from a lane, to the terminal too
  if [ "$LANE" = main ]; then printf '[test] %s\n' "$*"; else printf '[test] %s: %s\n' "$LANE" "$*" | tee -a "$LOGS/$LANE.log" >&3; fi
}
stage() {
  if [ "$STAGE" != start ]; then
    stage_time
    say "$STAGE: ok ($STAGE_TIME)"
  fi
  STAGE=$1
  STAGE_T0=$SECONDS
  cpu_now
  STAGE_CPU=$CPU_NOW
  say "===== $STAGE ====="
  [ "$LANE" = main ] || echo "$STAGE" >"$LOGS/$LANE.stage"
}
hint() { # stage name
  case $1 in
    "browser tests"*)
      echo "[test] hint: a tests/*.rs with wasm_bindgen_test tests must be a module of tests/browser.rs;" \
        "gate native-only files (proptest, criterion, processes) with #![cfg(not(target_arch = \"wasm32\"))]" ;;
    "format"*) echo "[test] hint: cargo fmt (or rustfmt --edition 2024 <your files>)" ;;
  esac
}
# A lane's end: its last stage's result (run in the lane's subshell).
lane_done() { # [exit status]
  rc=$?
  rc=${1:-$rc}
  echo "$rc" >"$LOGS/$LANE.done"
  if [ -e "$LOGS/stopped" ]; then
    say "stopped at stage: $STAGE (the run stopped: another lane failed or it was interrupted)"
  elif [ "$rc" -eq 0 ]; then
    stage_time
    say "$STAGE: ok ($STAGE_TIME)"
  else
    stage_time
    say "FAILED at stage: $STAGE (exit $rc, after $STAGE_TIME)"
  fi
  exit "$rc"
}

# ---- the lanes ----

lane_native() {
  # Everything `cargo test` runs, in three steps. The integration tests
  # (tests/native.rs, tests/simulate_track.rs, tests/browser.rs, empty
  # natively) first: they need the library at opt-level 2 and run longest.
  stage "native tests (cargo test --test '*': the integration tests)"
  cargo test --test '*'

  # The library's unit tests (its #[cfg(test)] modules, about 90 small
  # tests that run in well under a second): their harness is a second
  # compile of the whole library, here at opt-level 0, which costs a
  # fraction of opt-level 2's and gives the same f64 results.
  stage "unit tests (cargo test --lib, the harness at opt-level 0)"
  cargo test --lib --config 'profile.dev.package.wheelrail.opt-level=0'

  stage "doctests (cargo test --doc)"
  cargo test --doc
}

# The browser tests are one test target, tests/browser.rs, whose modules are
# the files with wasm_bindgen_test tests (the other targets compile to
# nothing for wasm32: they are gated to native, and the library's own unit
# tests are native #[test]s). A file with browser tests that is no module of
# it would never run: the stage fails (the native test every_test_file_is_run
# checks the same).
check_browser_modules() {
  local f missing=()
  for f in $(grep -lE 'wasm_bindgen_test\)?\]' tests/*.rs); do
    case $f in tests/native.rs | tests/browser.rs) continue ;; esac
    grep -qF "#[path = \"${f#tests/}\"]" tests/browser.rs || missing+=("$f")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "[test] browser tests in files that are no module of tests/browser.rs (never run): ${missing[*]}" >&2
    return 1
  fi
}

lane_browser() {
  export CARGO_TARGET_DIR="$ROOT/target/wasm-tests"
  # Lint: natively every target, then wasm32, where src/wasm.rs and
  # tests/web.rs exist (the native-only test files are left out there: under
  # wasm32 their tests are dead code).
  stage "lint native (cargo clippy --all-targets)"
  cargo clippy --all-targets -- -D warnings

  stage "lint wasm32 (cargo clippy --target wasm32-unknown-unknown, page and worker features, browser tests)"
  cargo clippy --target wasm32-unknown-unknown --lib -- -D warnings
  cargo clippy --target wasm32-unknown-unknown --lib --features worker --test browser -- -D warnings

  # The browser tests (tests/browser.rs: tests/web*.rs, and the core's tests
  # in tests/fit_*.rs that also run in the browser), with the worker's
  # `worker` feature, so the custom-track fit and the SVG exports are tested
  # too. Every cargo option after the `--` (wasm-pack keeps a second `--` for
  # the test binaries): its `cargo build --tests` and its `cargo test` then
  # both see the feature and build (dev, then test: the same profile, see
  # Cargo.toml, so the second reuses the first) and run only this binary.
  # `cargo build --tests` also builds the library's own unit-test harness for
  # wasm32, which is empty there (src/lib.rs: those tests are native), so it
  # costs seconds, not a second compile of the library.
  # WASM_BINDGEN_TEST_TIMEOUT is the runner's budget for the whole binary in
  # the browser (default 20 s): its 48 tests take 6 s on an idle machine and
  # 17–25 s beside the native tests and the release build, so it guards
  # against a hang here, not the speed (that is benchmarked).
  stage "browser tests (wasm-pack test --headless --chrome --features worker --test browser)"
  check_browser_modules
  WASM_BINDGEN_TEST_TIMEOUT=300 wasm-pack --log-level warn test --mode no-install --headless --chrome \
    --chromedriver /usr/bin/chromedriver -- --features worker --test browser
}

lane_page() {
  local server_pid port
  stage "release wasm build (scripts/build-wasm.sh)"
  bash scripts/build-wasm.sh

  # The e2e tests start once the page is built, beside the other lanes'
  # last stages: they mostly wait on the browser (about half a core), and
  # their timing limits are loose (an interactive re-run under a second, a
  # stretch fit under 30 s, the main thread's longest pause relative to the
  # fit's length); the figures they print are for reading, not asserted.
  # The files run three at a time (WHEELRAIL_E2E_CONCURRENCY), longest
  # first: each has its own browser (its own profile directory, so its own
  # storage and service worker) and its own screenshot names in target/e2e/;
  # they share only the static server.
  local jobs=${WHEELRAIL_E2E_CONCURRENCY:-3}
  stage "end-to-end page tests (node --test --test-concurrency=$jobs tests/e2e/)"
  port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  python3 -m http.server --bind 127.0.0.1 --directory "$ROOT" "$port" >"$ROOT/target/e2e-server.log" 2>&1 &
  server_pid=$!
  # shellcheck disable=SC2064 # the pid now
  trap "rc=\$?; kill $server_pid 2>/dev/null; lane_done \$rc" EXIT
  for _ in $(seq 50); do
    python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$port/www/')" 2>/dev/null && break
    kill -0 "$server_pid" 2>/dev/null || { cat "$ROOT/target/e2e-server.log" >&2; exit 1; }
    sleep 0.2
  done
  rm -rf target/e2e
  # Longest first (measured alone, s: workbench 100, page 70, page-tracks
  # 60, supports 50, long-profile 45, page-assess 45, docsite 35, vehicle
  # 20), then any other file.
  local files=() f
  for f in workbench page page-tracks supports long-profile page-assess docsite vehicle; do
    [ -e "tests/e2e/$f.test.mjs" ] && files+=("tests/e2e/$f.test.mjs")
  done
  for f in tests/e2e/*.test.mjs; do
    case " ${files[*]} " in *" $f "*) ;; *) files+=("$f") ;; esac
  done
  export WHEELRAIL_E2E_URL="http://127.0.0.1:$port/www/"
  node --test --test-concurrency="$jobs" --test-reporter=spec "${files[@]}"
  echo "[test] screenshots: $(ls target/e2e/*.png | tr '\n' ' ')"
}

# ---- the run ----

# One function, read whole before it runs (editing this file during a run
# cannot derail it).
run() {

  LANE_PIDS=()
  LANE_NAMES=()
  finish() {
    rc=$?
    [ -d "$LOGS" ] && touch "$LOGS/stopped"
    for pid in "${LANE_PIDS[@]}"; do kill -- -"$pid" 2>/dev/null || true; done
    if [ "$rc" -ne 0 ]; then
      printf '\n[test] FAILED (exit %d, after %ds)\n' "$rc" $((SECONDS - T0)) >&2
    else
      cpu_now
      printf '\n[test] ALL STAGES PASSED (%ds, %d s CPU)\n' $((SECONDS - T0)) "$CPU_NOW"
    fi
  }
  trap finish EXIT

  stage "setup (scripts/setup.sh)"
  bash scripts/setup.sh

  stage "format (cargo fmt --check)"
  cargo fmt --check || { hint "$STAGE" >&2; exit 1; }
  stage_time
  say "$STAGE: ok ($STAGE_TIME)"

  rm -rf "$LOGS"
  mkdir -p "$LOGS"
  # Each lane in its own process group (job control), so that a failure can
  # stop a lane with everything it started.
  set -m
  for lane in native browser page; do
    (
      LANE=$lane
      STAGE=start
      trap lane_done EXIT
      trap 'exit 143' TERM # stopped: never reported as passed
      "lane_$lane"
    ) >>"$LOGS/$lane.log" 2>&1 &
    LANE_PIDS+=($!)
    LANE_NAMES+=("$lane")
  done
  set +m

  failed=""
  pending=("${LANE_PIDS[@]}")
  while [ ${#pending[@]} -gt 0 ]; do
    rc=0
    wait -n -p done_pid "${pending[@]}" || rc=$?
    left=()
    for pid in "${pending[@]}"; do [ "$pid" = "$done_pid" ] || left+=("$pid"); done
    pending=("${left[@]}")
    for i in "${!LANE_PIDS[@]}"; do [ "${LANE_PIDS[$i]}" = "$done_pid" ] && lane=${LANE_NAMES[$i]}; done
    printf '\n[test] ---------- lane %s: output (target/test-logs/%s.log) ----------\n' "$lane" "$lane"
    cat "$LOGS/$lane.log"
    if [ "$rc" -ne 0 ]; then
      failed=$lane
      break
    fi
  done
  if [ -n "$failed" ]; then
    stage_failed=$(cat "$LOGS/$failed.stage" 2>/dev/null || echo "?")
    touch "$LOGS/stopped"
    for pid in "${LANE_PIDS[@]}"; do kill -- -"$pid" 2>/dev/null || true; done
    printf '\n[test] FAILED at stage: %s (lane %s; the other lanes were stopped)\n' "$stage_failed" "$failed" >&2
    hint "$stage_failed" >&2
    exit 1
  fi
}
run
exit
