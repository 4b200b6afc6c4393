// The re-simulation: on every change of the inputs, the profile, the criteria
// or the track, one run of the wasm model and a redraw of everything (the
// charts, the summary tiles, the assessment panel, the status line).
import { $ } from './util.js';
import { fixed, plus } from './format.js';
import { state, set, subscribe } from './state.js';
import { clearErrors, readScenario, report, showPositionHint } from './inputs.js';
import { charts, drawProfile, drawRun, fillSeriesTable } from './charts.js';
import { scheduleBaySweep, showAssessment } from './assessment.js';
import { clearOutdatedLink, save } from './storage.js';
import { showRunWarnings } from './warnings.js';
import { showLongRun } from './events.js';
import { errorsOnScreen, setRunStale, setSweepStale } from './stale.js';
import { checkCurrent as checkVerification } from './verify.js';
import { showSupports } from './supports.js';
import { fitStretch } from './stretch-fit.js';
import { sameInputs, sweepIsCurrent, vehicleOutput, wheelNames } from './calc.js';
import * as vehicleRun from './vehicle-run.js';

/** Debounce of a full re-simulation after an input change, ms. */
const DEBOUNCE_MS = 40;
const NOT_RECOMPUTED = 'Not recomputed: fix the input marked in red (the charts show the last result).';

export function showStatus(text, isError = false) {
  const status = $('status');
  status.textContent = text;
  status.classList.toggle('error', isError);
}

function showSummary(s, wheels = []) {
  const tile = (id, main, sub) => {
    const el = $(id);
    el.textContent = main;
    const small = document.createElement('small');
    small.textContent = sub;
    el.append(' ', small);
    el.title = `${main} ${sub}`; // the tile may cut a long text
  };
  const k = s.max_force_wheel;
  const wheel = k == null ? '' : wheelNames(wheels.map((w) => w.offset_m))[k] ?? '';
  tile('sum-max-force', `${fixed(s.max_force_kn, 1)} kN`, `${wheel ? `${wheel}, ` : ''}at x = ${fixed(s.max_force_x_m, 2)} m`);
  // The phone's bar says which wheel too (phone.js).
  $('sum-max-force').dataset.wheel = k == null ? '' : `wheel ${k + 1}`;
  const inc = s.dynamic_increment_percent;
  tile('sum-increment', `${plus(inc, 1)} %`, `over W = ${fixed(s.static_force_kn, 1)} kN`);
  if (s.contact_lost) {
    const lengths = s.contact_losses.map((l) => (l.length_mm == null ? 'to the end' : `${fixed(l.length_mm, 1)} mm`));
    tile('sum-loss', `yes, ${s.contact_losses.length}×`, `in flight ${lengths.join(', ')}`);
  } else {
    tile('sum-loss', 'no', `min force ${fixed(s.min_force_kn, 1)} kN`);
  }
  $('sum-loss').classList.toggle('alert', s.contact_lost);
  tile('sum-rail', `${fixed(s.max_rail_displacement_mm, 3)} mm`, `at x = ${fixed(s.max_rail_displacement_x_m, 2)} m`);
}

/**
 * Re-simulates and redraws everything, synchronously. Keeps the last good
 * charts on bad input and shows why next to the field. Returns the time taken, ms.
 */
export function render() {
  const t0 = performance.now();
  clearErrors();
  const calc = state.calc;
  const scenario = readScenario();
  save(scenario);
  clearOutdatedLink(scenario);
  checkVerification(scenario);
  let fraction = NaN;
  try {
    fraction = calc?.resolved(scenario).weld?.position_fraction_of_bay ?? NaN;
  } catch {
    // The run below reports what is wrong with the scenario.
  }
  showPositionHint(calc?.bayM, fraction);
  const sweep = state.lastSweep;
  if (sweep) {
    setSweepStale(sweepIsCurrent(sweep.kind, sweep.scenario, scenario) ? ''
      : 'the inputs changed since this sweep was computed; press its button again');
  }
  const notRecomputed = () => {
    showStatus(NOT_RECOMPUTED, true);
    // Only once there is a result to be out of date.
    if (state.lastOut) setRunStale(errorsOnScreen());
    return NaN;
  };
  const profileOk = drawProfile(scenario);
  if (!calc || !profileOk) return notRecomputed();
  let out;
  try {
    out = calc.run(scenario);
  } catch (err) {
    if (err.needsVehicle) {
      // Several wheels: the worker runs them (vehicle-run.js), then show() draws the result.
      vehicleRun.runVehicle(err.needsVehicle);
      showStatus('Computing the vehicle in the background (see Vehicle); the figures follow when it is done.');
      if (state.lastOut) setRunStale('the vehicle is being computed');
      return NaN;
    }
    if (err.needsFit) {
      // The supports differ from the track's: the worker fits the stretch, then this runs again.
      fitStretch(err.needsFit);
      showStatus('Fitting the track over the deviating sleepers in the background (see Track supports); the figures follow when it is done.');
      if (state.lastOut) setRunStale('the track supports changed; the track is being fitted over the deviating sleepers');
      return NaN;
    }
    report(err, 'general');
    return notRecomputed();
  }
  return show(out, scenario, t0);
}

/** Shows a run's output `out` of `scenario` (charts, tiles, panels, status); `t0` when the run started. Returns the time taken, ms. */
function show(out, scenario, t0) {
  const calc = state.calc;
  setRunStale('');
  // Kept (copied out of wasm) for the CSV export.
  set({ series: out.series, seriesScenario: scenario });
  $('export-series').disabled = false;
  fillSeriesTable(state.series);
  try {
    drawRun(out);
    const summary = out.summary;
    showSummary(summary, out.wheels);
    showRunWarnings(out.warnings);
    showLongRun(out);
    showAssessment(summary, out.p2);
    showSupports(out);
    scheduleBaySweep(scenario);
  } catch (err) {
    report(err, 'general');
  } finally {
    // Kept for the SVG export until the next run replaces it.
    state.lastOut?.free();
    set({ lastOut: out });
  }
  const ms = performance.now() - t0;
  set({ runs: state.runs + 1, lastMs: ms });
  const s = out.summary;
  const where = [s.weld_deepest_point_x_m != null ? `the weld's deepest point at x = ${fixed(s.weld_deepest_point_x_m, 3)} m`
    : 'smooth rail',
  s.flat_first_contact_x_m != null ? `the flat met at x = ${fixed(s.flat_first_contact_x_m, 3)} m` : '']
    .filter(Boolean).join(', ');
  const l = out.layout;
  const extent = l.coordinates === 'profile'
    ? `${fixed(l.length_m, 1)} m in the profile's own x`
    : `${fixed(l.length_m, 1)} m from x = 0 over a sleeper`;
  const wheels = out.wheels.length ? `a vehicle of ${out.wheels.length} wheels, in the page's worker; ` : '';
  showStatus(`Computed and drawn in ${fixed(ms, 0)} ms (${wheels}${calc.trackId}, ${s.track_path} form, ` +
    `${extent}; ${where}).`);
  document.body.dataset.runs = String(state.runs);
  document.body.dataset.ready = '1';
  return ms;
}

let timer = 0;
/** A re-simulation after `delay` ms (a later call restarts the wait). */
export function schedule(delay = DEBOUNCE_MS) {
  clearTimeout(timer);
  timer = setTimeout(render, delay);
}

/** A vehicle's answer from the worker (vehicle-run.js): shown if the inputs are still those it was computed for. */
function vehicleDone(need, data) {
  const now = readScenario();
  if (!sameInputs(now, need.scenario)) {
    schedule(0);
    return;
  }
  clearErrors();
  if (!data.ok) {
    report({ field: data.field, message: data.message }, 'vehicle');
    showStatus(NOT_RECOMPUTED, true);
    if (state.lastOut) setRunStale(errorsOnScreen());
    return;
  }
  const t0 = performance.now();
  let out;
  try {
    out = vehicleOutput(data);
  } catch (err) {
    report(err, 'general');
    return;
  }
  drawProfile(now);
  show(out, now, t0);
}

export function init() {
  vehicleRun.init(vehicleDone);
  subscribe((changed, meta) => {
    if (meta.restore) return;
    if (changed.has('profile') || changed.has('criteria') || changed.has('pins') || (changed.has('calc') && state.calc) ||
      changed.has('deviations') || (changed.has('stretchFit') && meta.fitted)) {
      schedule(meta.live ? DEBOUNCE_MS : 0);
    }
  });
  // A new chart size (window, zoom, device pixel ratio): redraw at it.
  let pending = 0;
  const resize = new ResizeObserver(() => {
    cancelAnimationFrame(pending);
    pending = requestAnimationFrame(() => schedule(0));
  });
  for (const c of [charts.force, charts.displacement, charts.profile]) resize.observe(c);
}
