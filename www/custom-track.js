// The custom track: its parameters per rail (prefilled from a standard track),
// fitted in a Web Worker (fit-worker.js, its own wasm instance) so that the page
// keeps drawing; an edit cancels a running fit and starts again after a pause.
// A finished fit becomes the page's calculator (state.js: calc).
import { $, fmt, bump } from './util.js';
import { state, set, update } from './state.js';
import { CUSTOM_NUMBERS, DAMPING_FIELDS, readCustomTrack, report, showError } from './inputs.js';
import { addCustomCalculator, customCalculator, customTrackParameters } from './calc.js';

/** Debounce of a custom-track fit after an edit of its parameters, ms. */
const FIT_DEBOUNCE_MS = 300;

// The worker and its bookkeeping (state.js has what others read: fit.running, ms, summary).
let worker = null;
/** Id of the latest fit asked for: a result with another id is stale. */
let fitId = 0;
let debounce = 0;
let tick = 0;
let t0 = 0;

const setFit = (patch) => update('fit', (f) => ({ ...f, ...patch }));

/** Fills the custom-track fields with the parameters of the standard track `id`. */
async function fillCustomFields(id) {
  const p = await customTrackParameters(id);
  for (const [k, v] of Object.entries(p)) {
    if (k === 'base') continue;
    if (DAMPING_FIELDS.includes(k)) {
      $(`${k}_kind`).value = v.kind;
      $(k).value = String(+v.value.toPrecision(6));
    } else {
      $(k).value = String(+v.toPrecision(6));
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
  return `Fitted in ${fmt(ms / 1000, 1)} s: order ${s.order} (${s.status === 'Converged' ? 'converged' : 'iteration limit'}), ` +
    `worst |α| error ${fmt(s.worst_mag_max_db_above_100_hz, 2)} dB from 100 Hz up, ${fmt(s.worst_mag_max_db_below_100_hz, 2)} dB below; ` +
    `phase ${fmt(s.worst_phase_rms_deg, 1)}° RMS (${s.sections} sections, ${s.frequency_lines} lines). See the fit view below.`;
}

/** Stops a running fit (its worker, with its own wasm instance, is discarded). */
export function cancelFit() {
  clearTimeout(debounce);
  clearInterval(tick);
  if (state.fit.running) {
    worker.terminate();
    worker = null;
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
  if (!worker) {
    worker = new Worker(new URL('fit-worker.js', import.meta.url), { type: 'module' });
    worker.onerror = (e) => {
      setFit({ running: false });
      clearInterval(tick);
      fitStatus(`The fit worker failed: ${e.message ?? 'could not start'}`);
    };
  }
  const id = ++fitId;
  setFit({ running: true });
  t0 = performance.now();
  document.body.dataset.fitting = '1';
  const elapsed = () => fitStatus(`Fitting the custom track… ${fmt((performance.now() - t0) / 1000, 1)} s ` +
    '(receptance at 9 sections, 272 lines to 2.5 kHz, vector fit). Edit again to restart.', true);
  elapsed();
  tick = setInterval(elapsed, 100);
  worker.onmessage = ({ data }) => {
    if (data.id !== id || id !== fitId) return;
    setFit({ running: false });
    clearInterval(tick);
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
  };
  worker.postMessage({ id, parameters: params });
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
