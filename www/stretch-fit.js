// The track fitted over the stretch of the deviating supports: a run with
// deviations needs it, calc.js says so (an error with `needsFit`), and
// fitStretch fits it in a worker of its own (worker-job.js; fit-worker.js,
// op 'stretch') with progress and cancel. The fit is cached by the stretch
// hash of the track and the deviations (calc.js), so the same supports are
// never fitted twice; the case then runs again (run.js). The fits are kept
// across reloads in this browser too (fit-cache.js, IndexedDB): a fit found
// there is used without the worker; "Clear cached fits" empties it.
import { $, bump } from './util.js';
import { fixed } from './format.js';
import { update } from './state.js';
import { report } from './inputs.js';
import { addStretchedCalculator } from './calc.js';
import { showRunning, startJobWithStatus } from './worker-job.js';
import * as cache from './fit-cache.js';

let job = null;
let running = null; // { hash }, the fit being looked up or made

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
  const mine = { hash: need.hash };
  running = mine;
  setRunning(true);
  document.body.dataset.stretchFitting = '1';
  update('stretchFit', (f) => ({ ...f, running: need.hash }));
  const t0 = performance.now();
  cache.lookup(need.hash).then((entry) => {
    if (running !== mine) return; // cancelled, or other supports meanwhile
    if (entry && restore(need, entry, t0)) return;
    fitInWorker(need);
  });
}

/** Uses a fit from the cache (fit-cache.js), looked up since `t0`; false when the core refuses it (then forgotten, to be fitted again). */
function restore(need, entry, t0) {
  try {
    addStretchedCalculator(need.hash, entry.json, need.customTrack);
  } catch {
    cache.forget(need.hash);
    return false;
  }
  const ms = performance.now() - t0;
  stopWorker();
  fitStatus(`Fit restored from this browser's cache in ${fixed(ms, 0)} ms (fitted earlier in ${fixed(entry.fit_ms / 1000, 1)} s) over ` +
    `${entry.bays_each_side} bays each side of the deviating sleepers (the receptance at the stretch's ends within ` +
    `${fixed(100 * entry.end_change, 2)} % of the periodic track's).`);
  bump('stretchFitsCached');
  update('stretchFit', (f) => ({ ...f, ms, cached: (f.cached ?? 0) + 1, fromCache: true, lastHash: need.hash }), { fitted: true });
  showCacheSize();
  return true;
}

/** The fit itself, in a worker (no cached fit for these supports). */
function fitInWorker(need) {
  const status = ({ fraction, stage, seconds }) => fitStatus(`Fitting the track over the deviating sleepers… ` +
    `${fixed(100 * fraction, 0)} % (${stage}; ${fixed(seconds, 0)} s). Usually a few seconds.`, true);
  const mine = startJobWithStatus({ op: 'stretch', set: need.set, deviations: need.deviations }, {
    progressBar: 'supports-progress',
    show: status,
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
    update('stretchFit', (f) => ({ ...f, ms: wall, fits: f.fits + 1, fromCache: false, lastHash: need.hash }), { fitted: true });
    cache.store(need.hash, st, wall).then(showCacheSize);
  }, (err) => {
    stopWorker();
    fitStatus('');
    $('err-deviations').textContent = `The fit worker failed: ${err.message}`;
  });
}

/** The cache's line beside its "Clear cached fits" button. */
async function showCacheSize() {
  const { count, bytes } = await cache.size();
  $('fit-cache-size').textContent = count
    ? `${count} track ${count === 1 ? 'fit' : 'fits'} kept in this browser (${fixed(bytes / 1e6, 1)} MB).`
    : 'No track fits kept in this browser.';
  $('fit-cache-clear').disabled = count === 0;
}

export function init() {
  $('supports-cancel').addEventListener('click', cancelFit);
  $('fit-cache-clear').addEventListener('click', async () => {
    try {
      await cache.clear();
      bump('fitCacheCleared');
    } catch (err) {
      $('err-deviations').textContent = `The cached fits could not be cleared: ${err.message}`;
    }
    showCacheSize();
  });
  showCacheSize();
}
