// Whether the results on screen still match the inputs on screen. The run's
// figures (tiles, charts, warnings, assessment, P2, worst case over the bay)
// are marked stale, with the reason, when the inputs can no longer be
// computed; the sweep chart when its inputs have changed since it was drawn
// (the core's rule: calc.js sweepIsCurrent).
// A stale report is not printed.
import { $ } from './util.js';

/** The parts of the page a run fills. */
const RUN_PARTS = ['summary', 'warnings', 'charts-col', 'disp-col', 'assessment', 'series-details'];
let runReason = '';
let sweepReason = '';

function draw() {
  for (const id of RUN_PARTS) $(id)?.classList.toggle('stale', Boolean(runReason));
  $('sweep-figure').classList.toggle('stale', Boolean(sweepReason));
  $('sweep-details').classList.toggle('stale', Boolean(sweepReason));
  const banner = $('stale-banner');
  banner.hidden = !runReason;
  banner.textContent = runReason
    ? `Out of date: the figures, charts and verdict below are for the last inputs that could be computed, not for the inputs on screen (${runReason}).`
    : '';
  $('sweep-stale').textContent = sweepReason ? `Out of date: ${sweepReason}` : '';
  document.body.dataset.stale = [runReason && 'results', sweepReason && 'sweep'].filter(Boolean).join(' ');
}

/** The run's results no longer match the inputs, because of `reason` (empty: they do). */
export function setRunStale(reason) {
  runReason = reason ?? '';
  draw();
}

/** The sweep on screen no longer matches the inputs, because of `reason` (empty: it does). */
export function setSweepStale(reason) {
  sweepReason = reason ?? '';
  draw();
}

/** Why the results on screen may not be printed ('' when they may). */
export function printRefusal() {
  return runReason ? `Not printed: the results are out of date (${runReason}). Fix the inputs marked in red first.` : '';
}

/** The field errors on screen, one line (the reason results are out of date). */
export function errorsOnScreen() {
  const texts = [...document.querySelectorAll('.field-error')].map((e) => e.textContent.trim()).filter(Boolean);
  return texts.join('; ') || 'an input could not be computed';
}
