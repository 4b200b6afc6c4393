// One long job (a custom track's fit, a stretch fit, a verification) in a
// worker of its own (fit-worker.js, with its own wasm instance): progress as
// it comes, a clock for the status line, and cancel, which discards the
// worker (a wasm call cannot be interrupted otherwise). The page's short
// requests share one worker instead (calc.js inWorker).
import { $ } from './util.js';

/** Ids of the jobs started: a message with another id belongs to an earlier job. */
let jobs = 0;
/** A worker whose job finished, kept for the next job (its wasm already loaded). */
let idle = null;

/**
 * Starts `request` (a fit-worker.js message without its id) and returns
 * `{ done, cancel, elapsedMs }`:
 * - `done` resolves with the worker's answer `{ ok, …, message, field }`
 *   (`ok` false: the core's error), with `null` when cancelled, and rejects
 *   with an Error when the worker itself fails (it could not start);
 * - `onProgress(fraction, stage)` is called with each progress message;
 * - `onTick(seconds)` every `tickMs` ms (and once at the start), for a
 *   status line that shows the time taken;
 * - `cancel()` discards the worker; `done` then resolves with null. A worker
 *   whose job finished serves the next job (its wasm module loaded once).
 */
export function startJob(request, { onProgress = () => {}, onTick = null, tickMs = 500 } = {}) {
  const id = ++jobs;
  const t0 = performance.now();
  const worker = idle ?? new Worker(new URL('fit-worker.js', import.meta.url), { type: 'module' });
  idle = null;
  const elapsedMs = () => performance.now() - t0;
  let tick = 0;
  let settled = false;
  let finish = () => {};
  const done = new Promise((resolve, reject) => {
    // `keep`: the job finished, the worker serves the next one; else it is discarded.
    finish = (value, keep = false) => {
      if (settled) return;
      settled = true;
      clearInterval(tick);
      if (keep && !idle) idle = worker;
      else worker.terminate();
      resolve(value);
    };
    worker.onerror = (e) => {
      if (settled) return;
      settled = true;
      clearInterval(tick);
      worker.terminate();
      reject(new Error(e.message ?? 'could not start'));
    };
    worker.onmessage = ({ data }) => {
      if (data.id !== id) return;
      if (data.progress !== undefined) {
        onProgress(data.progress, data.stage);
        return;
      }
      finish(data, true);
    };
  });
  if (onTick) {
    onTick(0);
    tick = setInterval(() => onTick(elapsedMs() / 1000), tickMs);
  }
  worker.postMessage({ ...request, id });
  return { done, cancel: () => finish(null), elapsedMs };
}

/**
 * [`startJob`] with a status line: `show({ fraction, stage, seconds })` is
 * called with each progress message and each tick of the clock (the stage
 * is the last one the worker named, 'starting' before any), and the progress
 * bar `progressBar` (an element id) follows the fraction done.
 */
export function startJobWithStatus(request, { progressBar, show }) {
  const now = { fraction: 0, stage: 'starting', seconds: 0 };
  return startJob(request, {
    onProgress: (fraction, stage) => {
      now.fraction = fraction;
      now.stage = stage || now.stage;
      $(progressBar).value = fraction;
      show(now);
    },
    onTick: (seconds) => {
      now.seconds = seconds;
      show(now);
    },
  });
}

/**
 * Shows a job's controls while it runs (`on`) and hides them after: its
 * cancel button and progress bar (element ids; the bar back at 0), and the
 * button that starts it, disabled meanwhile (`start`, optional).
 */
export function showRunning(on, { cancel, progress, start = null }) {
  if (start) $(start).disabled = on;
  $(cancel).hidden = !on;
  $(progress).hidden = !on;
  if (on) $(progress).value = 0;
}
