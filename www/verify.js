// "Verify with the full finite-element model": the case on screen run on the
// fast model and on the FE reference in a worker of its own (fit-worker.js,
// op 'verify'), with progress and cancel (the worker is discarded), then the
// figures side by side with their differences and times (a vehicle's for
// every wheel). A result whose inputs have changed since is marked out of date.
import { $, el, bump } from './util.js';
import { fixed, signed } from './format.js';
import { state } from './state.js';
import { wheelNames } from './calc.js';
import { readScenario, report } from './inputs.js';
import { showRunning, startJob } from './worker-job.js';

let job = null;
let shownKey = null;
let running = null; // { key }

const setRunning = (on) => showRunning(on, { cancel: 'verify-cancel', progress: 'verify-progress', start: 'verify-run' });

function stopWorker() {
  job?.cancel();
  job = null;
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

/** One figure of both models as a table row (`attrs`: a vehicle's wheel too). */
function differenceRow(d, attrs = {}) {
  const dec = d.unit === 'kN' ? 1 : 3;
  const rel = d.relative == null ? '' : ` (${signed(100 * d.relative, 2)} %)`;
  return el('tr', { 'data-figure': d.figure, ...attrs },
    el('td', { textContent: d.figure }),
    el('td', { textContent: `${fixed(d.fast, dec)} ${d.unit}` }),
    el('td', { textContent: `${fixed(d.fe, dec)} ${d.unit}` }),
    el('td', { textContent: `${signed(d.difference, dec)} ${d.unit}${rel}` }));
}

function showResult(v) {
  // A vehicle: each wheel's figures under a row naming it as the core does ("wheel 2, 2.5 m
  // behind"), the one the finite-element model finds most loaded said so.
  const wheels = v.wheels ?? [];
  const names = wheelNames(wheels.map((w) => w.offset_m));
  const heading = (w) => el('tr', { 'data-wheel-heading': String(w.wheel) },
    el('th', { scope: 'colgroup', colSpan: 4,
      textContent: `${names[w.wheel] ?? ''}${w.flat ? ', flat' : ''}${w.wheel === v.wheel ? ' (the most loaded)' : ''}` }));
  const rows = wheels.length === 0
    ? v.differences.map((d) => differenceRow(d))
    : wheels.flatMap((w) => [heading(w),
      ...w.differences.map((d) => differenceRow(d, { 'data-wheel': String(w.wheel) }))]);
  rows.push(el('tr', {},
    el('td', { textContent: 'time' }),
    el('td', { textContent: `${fixed(v.fast_ms, 0)} ms` }),
    el('td', { textContent: `${fixed(v.fe_ms / 1000, 1)} s` }),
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
  const key = JSON.stringify(scenario);
  let set;
  try {
    set = calc.setFor(scenario);
  } catch (err) {
    $('verify-status').textContent = '';
    $('err-verify').textContent = err.message;
    return Promise.resolve(null);
  }
  running = { key };
  setRunning(true);
  document.body.dataset.verifying = '1';
  $('verify-status').textContent = 'Running the finite-element model… 0 %';
  const mine = startJob({ op: 'verify', set, scenario }, {
    onProgress: (fraction) => {
      $('verify-progress').value = fraction;
      $('verify-status').textContent = `Running the finite-element model… ${fixed(100 * fraction, 0)} % ` +
        `(${fixed(mine.elapsedMs() / 1000, 0)} s)`;
    },
  });
  job = mine;
  return mine.done.then((data) => {
    if (!data) return null; // cancelled
    const wall = mine.elapsedMs();
    stopWorker();
    delete document.body.dataset.verifying;
    if (!data.ok) {
      $('verify-status').textContent = '';
      $('err-verify').textContent = data.message;
      return null;
    }
    const v = data.verification;
    shownKey = key;
    showResult(v);
    $('verify-table').classList.remove('stale');
    $('verify-status').textContent = `Verified in ${fixed(wall / 1000, 1)} s (${v.fe.coefficient_set}, ${fixed(v.fe.speed_kmh, 0)} km/h): ` +
      'both models on the same case, the finite-element track as the reference.';
    bump('verifications');
    return { ...v, wall_ms: wall };
  }, (err) => {
    stopWorker();
    delete document.body.dataset.verifying;
    $('err-verify').textContent = `The verification worker failed: ${err.message}`;
    return null;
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
