// The custom track: its parameters per rail (prefilled from a standard track),
// fitted in a Web Worker (fit-worker.js, its own wasm instance) so that the page
// keeps drawing; an edit cancels a running fit and starts again after a pause.
// A finished fit becomes the page's calculator (state.js: calc).
import { $, bump } from './util.js';
import { fixed, significant } from './format.js';
import { state, set, update } from './state.js';
import { CUSTOM_NUMBERS, DAMPING_FIELDS, readCustomTrack, report, showError } from './inputs.js';
import { addCustomCalculator, customCalculator, customTrackParameters } from './calc.js';
import { startJob } from './worker-job.js';

/** Debounce of a custom-track fit after an edit of its parameters, ms. */
const FIT_DEBOUNCE_MS = 300;

// The fit's job and its bookkeeping (state.js has what others read: fit.running, ms, summary).
let job = null;
/** Id of the latest fit asked for: a result with another id is stale. */
let fitId = 0;
let debounce = 0;

const setFit = (patch) => update('fit', (f) => ({ ...f, ...patch }));

/** Fills the custom-track fields with the parameters of the standard track `id`. */
async function fillCustomFields(id) {
  const p = await customTrackParameters(id);
  for (const [k, v] of Object.entries(p)) {
    if (k === 'base') continue;
    if (DAMPING_FIELDS.includes(k)) {
      $(`${k}_kind`).value = v.kind;
      $(k).value = significant(v.value);
    } else {
      $(k).value = significant(v);
    }
  }
}

function fitStatus(text, busy = false) {
  const status = $('custom-fit-status');
  status.textContent = text;
  status.classList.toggle('busy', busy);
}

/** The status line of a finished fit ({ ms, summary } from the worker). */
function fittedText({ ms, summary: s }) {
  return `Fitted in ${fixed(ms / 1000, 1)} s: order ${s.order} (${s.status === 'Converged' ? 'converged' : 'iteration limit'}), ` +
    `worst |α| error ${fixed(s.worst_mag_max_db_above_100_hz, 2)} dB from 100 Hz up, ${fixed(s.worst_mag_max_db_below_100_hz, 2)} dB below; ` +
    `phase ${fixed(s.worst_phase_rms_deg, 1)}° RMS (${s.sections} sections, ${s.frequency_lines} lines). See the fit view below.`;
}

/** Stops a running fit (its worker, with its own wasm instance, is discarded). */
export function cancelFit() {
  clearTimeout(debounce);
  if (state.fit.running) {
    job?.cancel();
    job = null;
    setFit({ running: false });
    fitStatus('');
  }
}

function scheduleFit(delay = FIT_DEBOUNCE_MS) {
  clearTimeout(debounce);
  // An edit cancels the fit in flight at once (its result no longer matches
  // the fields), not only when the next fit starts after the debounce.
  if (state.fit.running) fitId++;
  debounce = setTimeout(startFit, delay);
}

/** Fits the custom track in a Web Worker; a later edit cancels it and starts again. */
function startFit() {
  for (const id of CUSTOM_NUMBERS.concat(['custom_base', 'custom_track'])) {
    const slot = $(`err-${id}`);
    if (slot) slot.textContent = '';
    $(id)?.classList.remove('invalid');
  }
  // The core checks every parameter in its unit (the worker reports the first problem).
  const params = readCustomTrack();
  const cached = customCalculator(params);
  if (cached) {
    cancelFit();
    fitStatus(fittedText(cached.fit));
    set({ calc: cached.calculator });
    return;
  }
  cancelFit();
  const id = ++fitId;
  setFit({ running: true });
  document.body.dataset.fitting = '1';
  job = startJob({ op: 'fit', parameters: params }, {
    tickMs: 100,
    onTick: (s) => fitStatus(`Fitting the custom track… ${fixed(s, 1)} s ` +
      '(receptance at 9 sections, 272 lines to 2.5 kHz, vector fit). Edit again to restart.', true),
  });
  job.done.then((data) => {
    if (!data || id !== fitId) return;
    job = null;
    setFit({ running: false });
    delete document.body.dataset.fitting;
    if (!data.ok) {
      fitStatus('Not fitted: fix the parameter marked in red (the charts show the last result).');
      showError(String(data.field ?? 'custom_track').replace(/^fit_options.*/, 'custom_track'), data.message);
      return;
    }
    let fitted;
    try {
      fitted = addCustomCalculator(params, data.json, { ms: data.ms, summary: data.summary });
    } catch (err) {
      report(err, 'custom_track');
      return;
    }
    setFit({ ms: data.ms, summary: data.summary });
    fitStatus(fittedText(fitted.fit));
    bump('customFits');
    set({ calc: fitted.calculator });
  }, (err) => {
    job = null;
    setFit({ running: false });
    fitStatus(`The fit worker failed: ${err.message}`);
  });
}

/** "Custom track" chosen in the track list: its parameters shown (prefilled once) and fitted. */
export function chooseCustomTrack() {
  const fill = $('rail_bending_stiffness_mn_m2').value ? Promise.resolve() : fillCustomFields($('custom_base').value);
  fill.then(() => scheduleFit(0), (err) => report(err, 'custom_base'));
}

export function init() {
  $('custom-track').addEventListener('input', (e) => {
    if (e.target.id === 'custom_base') {
      fillCustomFields(e.target.value).then(() => scheduleFit(0), (err) => report(err, 'custom_base'));
      return;
    }
    scheduleFit();
  });
}
