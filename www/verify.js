// "Verify with the full finite-element model": the case on screen run on the
// fast model and on the FE reference in a worker of its own (fit-worker.js,
// op 'verify'), with progress and cancel (the worker is discarded), then the
// figures side by side with their differences and times. A result whose
// inputs have changed since is marked out of date.
import { $, el, fmt, bump } from './util.js';
import { state } from './state.js';
import { readScenario, report } from './inputs.js';

let worker = null;
let runId = 0;
let shownKey = null;
let running = null; // { id, t0, key }

function setRunning(on) {
  $('verify-run').disabled = on;
  $('verify-cancel').hidden = !on;
  $('verify-progress').hidden = !on;
  if (on) $('verify-progress').value = 0;
}

function stopWorker() {
  worker?.terminate();
  worker = null;
  running = null;
  setRunning(false);
}

/** Cancels a verification in progress. */
export function cancel() {
  if (!running) return;
  stopWorker();
  $('verify-status').textContent = 'Cancelled.';
  delete document.body.dataset.verifying;
}

const signed = (v, d) => `${v >= 0 ? '+' : '−'}${fmt(Math.abs(v), d)}`;

function showResult(v) {
  const rows = v.differences.map((d) => {
    const dec = d.unit === 'kN' ? 1 : 3;
    const rel = d.relative == null ? '' : ` (${signed(100 * d.relative, 2)} %)`;
    return el('tr', { 'data-figure': d.figure },
      el('td', { textContent: d.figure }),
      el('td', { textContent: `${fmt(d.fast, dec)} ${d.unit}` }),
      el('td', { textContent: `${fmt(d.fe, dec)} ${d.unit}` }),
      el('td', { textContent: `${signed(d.difference, dec)} ${d.unit}${rel}` }));
  });
  rows.push(el('tr', {},
    el('td', { textContent: 'time' }),
    el('td', { textContent: `${fmt(v.fast_ms, 0)} ms` }),
    el('td', { textContent: `${fmt(v.fe_ms / 1000, 1)} s` }),
    el('td', { textContent: '' })));
  $('verify-table').tBodies[0].replaceChildren(...rows);
  $('verify-table').hidden = false;
}

/** Starts a verification of `scenario` (the inputs on screen unless given). */
export function start(scenario = readScenario()) {
  stopWorker();
  $('err-verify').textContent = '';
  const calc = state.calc;
  if (!calc) return Promise.resolve(null);
  const id = ++runId;
  const key = JSON.stringify(scenario);
  worker = new Worker(new URL('fit-worker.js', import.meta.url), { type: 'module' });
  running = { id, t0: performance.now(), key };
  setRunning(true);
  document.body.dataset.verifying = '1';
  $('verify-status').textContent = 'Running the finite-element model… 0 %';
  return new Promise((resolve) => {
    worker.onerror = (e) => {
      stopWorker();
      $('err-verify').textContent = `The verification worker failed: ${e.message ?? 'could not start'}`;
      resolve(null);
    };
    worker.onmessage = ({ data }) => {
      if (data.id !== id) return;
      if (data.progress !== undefined) {
        $('verify-progress').value = data.progress;
        const s = (performance.now() - running.t0) / 1000;
        $('verify-status').textContent = `Running the finite-element model… ${fmt(100 * data.progress, 0)} % (${fmt(s, 0)} s)`;
        return;
      }
      const wall = performance.now() - running.t0;
      stopWorker();
      delete document.body.dataset.verifying;
      if (!data.ok) {
        $('verify-status').textContent = '';
        $('err-verify').textContent = data.message;
        resolve(null);
        return;
      }
      const v = data.verification;
      shownKey = key;
      showResult(v);
      $('verify-table').classList.remove('stale');
      $('verify-status').textContent = `Verified in ${fmt(wall / 1000, 1)} s (${v.fe.coefficient_set}, ${fmt(v.fe.speed_kmh, 0)} km/h): ` +
        'both models on the same case, the finite-element track as the reference.';
      bump('verifications');
      resolve({ ...v, wall_ms: wall });
    };
    let set;
    try {
      set = calc.setFor(scenario);
    } catch (err) {
      stopWorker();
      delete document.body.dataset.verifying;
      $('verify-status').textContent = '';
      $('err-verify').textContent = err.message;
      resolve(null);
      return;
    }
    worker.postMessage({ id, op: 'verify', set, scenario });
  });
}

/** After a change of the inputs: a result for other inputs is marked out of date (and one in progress cancelled). */
export function checkCurrent(scenario) {
  const key = JSON.stringify(scenario);
  if (running && running.key !== key) {
    // The case being verified is no longer the one on screen.
    cancel();
    $('verify-status').textContent = 'Cancelled: the inputs changed. Press the button again to verify the new case.';
  }
  if (shownKey !== null && shownKey !== key) {
    $('verify-table').classList.add('stale');
    $('verify-status').textContent = 'Out of date: the inputs changed since this verification; press the button again.';
    shownKey = null;
  }
}

export function init() {
  $('verify-run').addEventListener('click', () => {
    start().catch((err) => report(err, 'verify'));
  });
  $('verify-cancel').addEventListener('click', cancel);
}
