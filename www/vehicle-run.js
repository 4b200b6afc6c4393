// A vehicle of several wheels runs in a worker (worker-job.js; fit-worker.js,
// op 'vehicle'): the page's module carries no such run. The worker fits the
// track's receptance matrix for the wheel spacing the first time it meets it
// (its calculator keeps the fit under the core's key, so the same spacing on
// the same track is fitted once) and runs the case. One job at a time: inputs
// changed meanwhile wait for it (a fit is not thrown away half done) and the
// latest of them runs next; a result for earlier inputs is not shown. Cancel
// discards the worker; the figures on screen stay marked out of date.
import { $ } from './util.js';
import { fixed } from './format.js';
import { showRunning, startJobWithStatus } from './worker-job.js';
import { severalWheels } from './vehicle.js';

let job = null; // the job running: { need, handle }
let queued = null; // the latest request waiting for it
let onResult = () => {};
/** The last fit made: { offsets, ms } (for tests: window.wheelrail.vehicleFit). */
export const lastFit = { ms: null, fits: 0, offsets: null };

const setRunning = (on) => showRunning(on, { cancel: 'vehicle-cancel', progress: 'vehicle-progress' });

function status(text, busy = false) {
  $('vehicle-status').textContent = text;
  $('vehicle-status').classList.toggle('busy', busy);
}

const key = (need) => JSON.stringify([need.set, need.scenario]);

/**
 * Runs `need` ({ set, scenario }: calc.js's `needsVehicle`) in the worker;
 * the same case already running is left to finish.
 */
export function runVehicle(need) {
  if (job && key(job.need) === key(need)) {
    queued = null;
    return;
  }
  queued = need;
  if (!job) next();
}

function next() {
  const need = queued;
  queued = null;
  if (!need) return;
  const show = ({ fraction, stage, seconds }) =>
    status(`Computing the vehicle in the background… ${fixed(100 * fraction, 0)} % (${stage}; ${fixed(seconds, 1)} s).`, true);
  setRunning(true);
  document.body.dataset.vehicleRunning = '1';
  const handle = startJobWithStatus({ op: 'vehicle', set: need.set, scenario: need.scenario }, {
    progressBar: 'vehicle-progress',
    show,
  });
  job = { need, handle };
  handle.done.then((data) => finish(need, data, handle.elapsedMs()), (err) => {
    finish(need, { ok: false, field: 'vehicle', message: `The page's worker failed: ${err.message}` }, 0);
  });
}

function finish(need, data, wallMs) {
  job = null;
  setRunning(false);
  delete document.body.dataset.vehicleRunning;
  if (!data) return; // cancelled
  if (data.ok && data.fitted) {
    const offsets = need.scenario.vehicle.wheels?.map((w) => w.offset_m) ?? [0];
    Object.assign(lastFit, { ms: data.fit_ms, fits: lastFit.fits + 1, offsets });
    document.body.dataset.vehicleFitMs = String(Math.round(data.fit_ms));
  }
  if (queued) {
    // Newer inputs: this result is already out of date.
    next();
    return;
  }
  if (data.ok) {
    const offsets = need.scenario.vehicle.wheels?.map((w) => w.offset_m).join(', ') ?? '0';
    const matrix = severalWheels(need.scenario) ? ` (the track's matrix for wheels at ${offsets} m already fitted)` : '';
    status(data.fitted
      ? `The track's receptance matrix for wheels at ${offsets} m fitted in ${fixed(data.fit_ms / 1000, 1)} s (kept for this spacing); run in ${fixed(wallMs / 1000, 1)} s in all.`
      : `Computed in the background in ${fixed(wallMs, 0)} ms${matrix}.`);
  } else {
    status('Not computed: see the message below.');
  }
  onResult(need, data);
}

/** Cancels the vehicle's job (its worker is discarded); the results on screen stay marked out of date. */
export function cancel() {
  if (!job) return;
  queued = null;
  job.handle.cancel();
  status('Cancelled: the figures are still for the last inputs computed. Change an input to compute again.');
}

/** Whether a vehicle's job is running. */
export function running() {
  return Boolean(job);
}

/** `done(need, data)` is called with each job's answer that is still current (`data.ok` false: the core's error). */
export function init(done) {
  onResult = done;
  $('vehicle-cancel').addEventListener('click', cancel);
}
