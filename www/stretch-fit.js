// The track fitted over the stretch of the deviating supports: a run with
// deviations needs it, calc.js says so (an error with `needsFit`), and
// fitStretch fits it in a worker of its own (worker-job.js; fit-worker.js,
// op 'stretch') with progress and cancel. The fit is cached by the stretch
// hash of the track and the deviations (calc.js), so the same supports are
// never fitted twice; the case then runs again (run.js).
import { $, bump } from './util.js';
import { fixed } from './format.js';
import { update } from './state.js';
import { report } from './inputs.js';
import { addStretchedCalculator } from './calc.js';
import { showRunning, startJob } from './worker-job.js';

let job = null;
let running = null; // { hash }

function fitStatus(text, busy = false) {
  $('supports-fit-status').textContent = text;
  $('supports-fit-status').classList.toggle('busy', busy);
}

const setRunning = (on) => showRunning(on, { cancel: 'supports-cancel', progress: 'supports-progress' });

function stopWorker() {
  job?.cancel();
  job = null;
  running = null;
  setRunning(false);
  delete document.body.dataset.stretchFitting;
  update('stretchFit', (f) => ({ ...f, running: null }));
}

/** Cancels the fit in progress (its worker is discarded); the results on screen stay marked out of date. */
export function cancelFit() {
  if (!running) return;
  stopWorker();
  fitStatus('Fit cancelled: the figures are still for the last supports computed. Change the supports (or any input) to fit again.');
}

/**
 * Fits the track over the stretch of `need.deviations` in a worker (calc.js's
 * `needsFit`: { hash, deviations, set, customTrack }); the same fit already
 * running is left to finish, another one replaces it. When done, the fit is
 * cached under its hash and the case runs again (run.js).
 */
export function fitStretch(need) {
  if (running?.hash === need.hash) return;
  stopWorker();
  running = { hash: need.hash };
  setRunning(true);
  document.body.dataset.stretchFitting = '1';
  update('stretchFit', (f) => ({ ...f, running: need.hash }));
  let fraction = 0;
  let stage = 'starting';
  let seconds = 0;
  const status = () => fitStatus(`Fitting the track over the deviating sleepers… ${fixed(100 * fraction, 0)} % ` +
    `(${stage}; ${fixed(seconds, 0)} s). Usually a few seconds.`, true);
  const mine = startJob({ op: 'stretch', set: need.set, deviations: need.deviations }, {
    onProgress: (f, s) => {
      fraction = f;
      stage = s || stage;
      $('supports-progress').value = fraction;
      status();
    },
    onTick: (s) => {
      seconds = s;
      status();
    },
  });
  job = mine;
  mine.done.then((data) => {
    if (!data) return; // cancelled
    const wall = mine.elapsedMs();
    stopWorker();
    if (!data.ok) {
      fitStatus('Not fitted: see the message below.');
      report({ field: 'deviations', message: data.message }, 'deviations');
      return;
    }
    const st = data.stretch;
    try {
      addStretchedCalculator(need.hash, st.coefficient_set_json, need.customTrack);
    } catch (err) {
      report(err, 'deviations');
      return;
    }
    fitStatus(`Fitted in ${fixed(wall / 1000, 1)} s over ${st.bays_each_side} bays each side of the deviating sleepers ` +
      `(the receptance at the stretch's ends within ${fixed(100 * st.end_change, 2)} % of the periodic track's).`);
    bump('stretchFits');
    update('stretchFit', (f) => ({ ...f, ms: wall, fits: f.fits + 1, lastHash: need.hash }), { fitted: true });
  }, (err) => {
    stopWorker();
    fitStatus('');
    $('err-deviations').textContent = `The fit worker failed: ${err.message}`;
  });
}

export function init() {
  $('supports-cancel').addEventListener('click', cancelFit);
}
