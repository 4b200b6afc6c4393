// Track supports: sleepers whose support differs from the track's (a voided
// sleeper, a worn pad). Three ways in: a click on a sleeper mark (S) of the
// force or displacement chart, the "Track supports" list in the inputs (edit,
// remove, add at sleeper n: the keyboard's and the phone's way), and a saved
// case, a link or a file (the scenario's `deviations`, state.js: deviations).
// One dialog edits a sleeper's condition: nominal, voided, or custom values
// (each a factor or an absolute value in its unit).
//
// A run with deviations needs the track fitted over their stretch: calc.js
// says so (an error with `needsFit`) and fitStretch below fits it in a worker
// of its own (fit-worker.js, op 'stretch'), with progress and cancel (the
// worker is discarded); the fit is cached by the stretch hash of the track
// and the deviations (calc.js), so the same supports are never fitted twice.
// Every value is checked by the core (its message names the field); nothing
// here is inserted as HTML.
import { $, el, fmt, bump } from './util.js';
import { state, set, subscribe, update } from './state.js';
import { report } from './inputs.js';
import { addStretchedCalculator, describeSupports } from './calc.js';
import { charts, runMappings } from './charts.js';

/** The editable quantities: key, label, and the factor and absolute fields with their units. */
const QUANTITIES = [
  { key: 'pad_stiffness', label: 'Pad stiffness', factor: 'pad_stiffness_factor', absolute: 'pad_stiffness_kn_per_mm', unit: 'kN/mm', ballast: false },
  { key: 'pad_damping', label: 'Pad damping', factor: 'pad_damping_factor', absolute: 'pad_damping_kn_s_per_m', unit: 'kN·s/m', ballast: false },
  { key: 'ballast_stiffness', label: 'Ballast stiffness', factor: 'ballast_stiffness_factor', absolute: 'ballast_stiffness_kn_per_mm', unit: 'kN/mm', ballast: true },
  { key: 'ballast_damping', label: 'Ballast damping', factor: 'ballast_damping_factor', absolute: 'ballast_damping_kn_s_per_m', unit: 'kN·s/m', ballast: true },
  { key: 'sleeper_mass', label: 'Sleeper mass (under one rail)', factor: 'sleeper_mass_factor', absolute: 'sleeper_mass_kg', unit: 'kg', ballast: false },
];
/** How near a click must be to a sleeper mark, CSS px. */
const HIT_CSS_PX = 24;

const signed = (n) => (n > 0 ? `+${n}` : String(n));

// ---------------------------------------------------------------- where the sleepers are
/** The last run's reference sleeper (x, m) and spacing L (m), or null before a run. */
function sleeperFrame() {
  const out = state.lastOut;
  const l = state.calc?.bayM;
  const ref = out?.layout?.reference_sleeper_x_m;
  return Number.isFinite(ref) && l > 0 ? { ref, l } : null;
}

/** Position (m) of relative sleeper `n` in the last run's coordinates, or NaN. */
function sleeperX(n) {
  const f = sleeperFrame();
  return f ? Math.round((f.ref + n * f.l) * 1e6) / 1e6 : NaN;
}

/**
 * The relative sleeper under a click at `clientX` on chart `name`
 * ("force" | "displacement"): round((x − x_ref)/L), when the click is within
 * HIT_CSS_PX of that sleeper's mark; null elsewhere.
 */
export function sleeperAtClick(name, clientX) {
  const m = runMappings[name];
  const f = sleeperFrame();
  const canvas = charts[name];
  if (!m || !f) return null;
  const rect = canvas.getBoundingClientRect();
  if (!(rect.width > 0)) return null;
  const ratio = canvas.width / rect.width; // device px per CSS px
  const px = (clientX - rect.left) * ratio;
  const span = m.right_px - m.left_px;
  if (!(span > 0) || px < m.left_px - HIT_CSS_PX * ratio || px > m.right_px + HIT_CSS_PX * ratio) return null;
  const x = m.x_left + ((px - m.left_px) / span) * (m.x_right - m.x_left);
  const n = Math.round((x - f.ref) / f.l);
  const sx = f.ref + n * f.l;
  if (sx < Math.min(m.x_left, m.x_right) || sx > Math.max(m.x_left, m.x_right)) return null;
  const offCss = (Math.abs(sx - x) / Math.abs(m.x_right - m.x_left)) * span / ratio;
  return offCss <= HIT_CSS_PX ? n : null;
}

// ---------------------------------------------------------------- the list
/** The support of relative sleeper `n` in the list, or undefined. */
const supportOf = (n) => state.deviations.find((s) => s.relative_sleeper === n);

/** The list with sleeper `n`'s support replaced by `support` (null: removed), in sleeper order. */
function withSupport(n, support) {
  const rest = state.deviations.filter((s) => s.relative_sleeper !== n);
  return (support ? [...rest, support] : rest).sort((a, b) => a.relative_sleeper - b.relative_sleeper);
}

/** Redraws the "Track supports" list from state.deviations (descriptions from the core). */
function renderList() {
  const list = $('supports-list');
  const items = state.deviations;
  let words = [];
  try {
    words = items.length ? describeSupports({ schema_version: 1, supports: items }) : [];
  } catch {
    words = []; // a refused document: the run reports it next to the list
  }
  $('supports-none').hidden = items.length > 0;
  list.replaceChildren(...items.map((s, i) => {
    const n = s.relative_sleeper;
    const x = sleeperX(n);
    const edit = el('button', { type: 'button', textContent: 'Edit', 'aria-label': `Edit sleeper ${signed(n)}` });
    edit.addEventListener('click', () => openEditor(n, edit));
    const remove = el('button', { type: 'button', textContent: 'Remove', 'aria-label': `Remove sleeper ${signed(n)} (back to nominal)` });
    remove.addEventListener('click', () => set({ deviations: withSupport(n, null) }));
    return el('li', { 'data-sleeper': n },
      el('span', { className: 'support-where', textContent: `Sleeper ${signed(n)}${Number.isFinite(x) ? ` (x = ${fmt(x, 3)} m)` : ''}:` }), ' ',
      el('span', { className: 'support-what', textContent: words[i] ?? '' }), ' ',
      el('span', { className: 'support-buttons' }, edit, ' ', remove));
  }));
  $('supports').classList.toggle('has-supports', items.length > 0);
}

/** After a run: the list's positions, and the run's figures (run.js). */
export function showSupports() {
  renderList();
}

// ---------------------------------------------------------------- the editor
let editing = null; // { n, opener }

function conditionChosen() {
  return document.querySelector('input[name=support-condition]:checked')?.value ?? 'nominal';
}

/** Enables the value rows the chosen condition uses (voided: all but the ballast's, which it sets). */
function syncRows() {
  const c = conditionChosen();
  for (const q of QUANTITIES) {
    const off = c === 'nominal' || (c === 'voided' && q.ballast);
    $(`sd-${q.key}`).disabled = off;
    $(`sd-${q.key}-unit`).disabled = off;
    $(`sd-row-${q.key}`).classList.toggle('off', off);
  }
}

function unitLabel(q, kind) {
  return kind === 'absolute' ? q.unit : '−';
}

/** Opens the editor for relative sleeper `n` (from a chart click, the list or "add"); focus returns to `opener`. */
export function openEditor(n, opener = null) {
  if (!Number.isInteger(n)) return;
  editing = { n, opener };
  const s = supportOf(n) ?? { relative_sleeper: n };
  const x = sleeperX(n);
  $('support-dialog-title').textContent = `Sleeper ${signed(n)}`;
  $('support-dialog-where').textContent = `${Number.isFinite(x) ? `At x = ${fmt(x, 3)} m; ` : ''}` +
    `counted from the reference sleeper 0, the one nearest the weld's deepest point (or the flat's first contact, or the middle of the run).`;
  const given = QUANTITIES.some((q) => s[q.factor] != null || s[q.absolute] != null);
  const condition = s.preset === 'voided' ? 'voided' : (given ? 'custom' : (supportOf(n) ? 'custom' : 'nominal'));
  for (const r of document.querySelectorAll('input[name=support-condition]')) r.checked = r.value === condition;
  for (const q of QUANTITIES) {
    const abs = s[q.absolute] != null;
    $(`sd-${q.key}-unit`).value = abs ? 'absolute' : 'factor';
    const v = abs ? s[q.absolute] : s[q.factor];
    $(`sd-${q.key}`).value = v == null ? '' : String(v);
    $(`sd-${q.key}`).classList.remove('invalid');
    $(`sd-${q.key}-label`).textContent = `${q.label} (${unitLabel(q, abs ? 'absolute' : 'factor')})`;
  }
  $('err-support-dialog').textContent = '';
  syncRows();
  const dialog = $('support-dialog');
  if (!dialog.open) dialog.showModal();
  document.querySelector('input[name=support-condition]:checked')?.focus();
}

/** The support the editor describes, or null for nominal; throws naming the input of a value that is not a number. */
function readEditor(n) {
  const c = conditionChosen();
  if (c === 'nominal') return null;
  const s = { relative_sleeper: n };
  if (c === 'voided') s.preset = 'voided';
  for (const q of QUANTITIES) {
    const input = $(`sd-${q.key}`);
    if (input.disabled) continue;
    const kind = $(`sd-${q.key}-unit`).value;
    if (input.validity.badInput || (input.value.trim() !== '' && !Number.isFinite(input.valueAsNumber))) {
      throw Object.assign(new Error(`${q.label.toLowerCase()} (${unitLabel(q, kind)}): enter a number, or leave it empty for the nominal value`),
        { input: input.id });
    }
    if (input.value.trim() === '') continue;
    s[kind === 'absolute' ? q.absolute : q.factor] = input.valueAsNumber;
  }
  // Custom with nothing given: the nominal support.
  return Object.keys(s).length > 1 ? s : null;
}

/** The editor's input of a core field path ("deviations.supports[2].pad_stiffness_factor"), if any. */
function inputOfField(field) {
  const last = String(field ?? '').split('.').pop();
  const q = QUANTITIES.find((q) => q.factor === last || q.absolute === last || (q.ballast && last === 'preset'));
  return q ? `sd-${q.key}` : null;
}

/** Applies the editor to the list: every value checked by the core first (the error shown in the editor, nothing changed). */
async function applyEditor() {
  const { n } = editing;
  const err = $('err-support-dialog');
  err.textContent = '';
  for (const q of QUANTITIES) $(`sd-${q.key}`).classList.remove('invalid');
  let support;
  try {
    support = readEditor(n);
  } catch (e) {
    err.textContent = e.message;
    $(e.input)?.classList.add('invalid');
    $(e.input)?.focus();
    return false;
  }
  const next = withSupport(n, support);
  if (next.length && state.calc) {
    const apply = $('support-apply');
    apply.disabled = true;
    try {
      await state.calc.checkSupports({ schema_version: 1, supports: next });
    } catch (e) {
      if (e instanceof WebAssembly.RuntimeError) throw e;
      // The core's message names the support and field ("deviations.supports[0].pad_stiffness_factor: …").
      err.textContent = e.message;
      const id = inputOfField(e.field);
      if (id) { $(id).classList.add('invalid'); $(id).focus(); }
      return false;
    } finally {
      apply.disabled = false;
    }
    // The editor was closed, or opened on another sleeper, while the worker checked.
    if (editing?.n !== n || !$('support-dialog').open) return false;
  }
  closeEditor();
  set({ deviations: next });
  return true;
}

function closeEditor() {
  const dialog = $('support-dialog');
  if (dialog.open) dialog.close();
}

// ---------------------------------------------------------------- the fit
let worker = null;
let fitId = 0;
let running = null; // { id, hash, t0 }
let tick = 0;

function fitStatus(text, busy = false) {
  $('supports-fit-status').textContent = text;
  $('supports-fit-status').classList.toggle('busy', busy);
}

function setRunning(on) {
  $('supports-cancel').hidden = !on;
  $('supports-progress').hidden = !on;
  if (on) $('supports-progress').value = 0;
}

function stopWorker() {
  worker?.terminate();
  worker = null;
  running = null;
  clearInterval(tick);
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
  const id = ++fitId;
  worker = new Worker(new URL('fit-worker.js', import.meta.url), { type: 'module' });
  running = { id, hash: need.hash, t0: performance.now() };
  setRunning(true);
  document.body.dataset.stretchFitting = '1';
  update('stretchFit', (f) => ({ ...f, running: need.hash }));
  let fraction = 0;
  let stage = 'starting';
  const elapsed = () => {
    if (!running) return;
    const s = (performance.now() - running.t0) / 1000;
    fitStatus(`Fitting the track over the deviating sleepers… ${fmt(100 * fraction, 0)} % (${stage}; ${fmt(s, 0)} s). ` +
      'Usually a few seconds.', true);
  };
  elapsed();
  tick = setInterval(elapsed, 500);
  worker.onerror = (e) => {
    stopWorker();
    fitStatus('');
    $('err-deviations').textContent = `The fit worker failed: ${e.message ?? 'could not start'}`;
  };
  worker.onmessage = ({ data }) => {
    if (data.id !== id || !running) return;
    if (data.progress !== undefined) {
      fraction = data.progress;
      stage = data.stage || stage;
      $('supports-progress').value = fraction;
      elapsed();
      return;
    }
    const wall = performance.now() - running.t0;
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
    fitStatus(`Fitted in ${fmt(wall / 1000, 1)} s over ${st.bays_each_side} bays each side of the deviating sleepers ` +
      `(the receptance at the stretch's ends within ${fmt(100 * st.end_change, 2)} % of the periodic track's).`);
    bump('stretchFits');
    update('stretchFit', (f) => ({ ...f, ms: wall, fits: f.fits + 1, lastHash: need.hash }), { fitted: true });
  };
  worker.postMessage({ id, op: 'stretch', set: need.set, deviations: need.deviations });
}

// ---------------------------------------------------------------- the report
/** Fills the report's list of deviating sleepers (from the run on screen) and the note on the stretch fit. */
export function fillReport() {
  const out = state.lastOut;
  const rows = out?.deviatingSleepers ?? [];
  const section = $('print-supports');
  section.hidden = rows.length === 0;
  $('print-supports-table').tBodies[0].replaceChildren(...rows.map((d) => el('tr', {},
    el('td', { textContent: signed(d.relative_sleeper) }),
    el('td', { textContent: fmt(d.x_m, 3) }),
    el('td', { textContent: d.description }))));
  const st = out?.stretch;
  $('print-supports-note').textContent = rows.length
    ? `Every other sleeper bay has the track's nominal support. The model's fit was extended over a stretch of ` +
      `${st?.bays_each_side ?? '?'} bays each side of the deviating sleepers` +
      (st ? ` (${st.sections} sections; the receptance at the stretch's ends within ${fmt(100 * st.end_change, 2)} % of the periodic track's).` : '.')
    : '';
}

// ---------------------------------------------------------------- wiring
export function init() {
  for (const name of ['force', 'displacement']) {
    const canvas = charts[name];
    canvas.addEventListener('click', (e) => {
      const n = sleeperAtClick(name, e.clientX);
      if (n !== null) openEditor(n, canvas);
    });
    canvas.addEventListener('pointermove', (e) => {
      canvas.classList.toggle('over-sleeper', sleeperAtClick(name, e.clientX) !== null);
    });
  }
  $('support-add').addEventListener('click', () => {
    const input = $('support-add-sleeper');
    const n = input.valueAsNumber;
    $('err-deviations').textContent = '';
    input.classList.remove('invalid');
    if (!Number.isInteger(n)) {
      $('err-deviations').textContent = 'sleeper (relative, −): enter a whole number, 0 for the reference sleeper';
      input.classList.add('invalid');
      return;
    }
    openEditor(n, $('support-add'));
  });
  for (const r of document.querySelectorAll('input[name=support-condition]')) r.addEventListener('change', syncRows);
  for (const q of QUANTITIES) {
    $(`sd-${q.key}-unit`).addEventListener('change', (e) => {
      $(`sd-${q.key}-label`).textContent = `${q.label} (${unitLabel(q, e.target.value)})`;
    });
  }
  $('support-apply').addEventListener('click', applyEditor);
  $('support-cancel').addEventListener('click', closeEditor);
  $('support-dialog').addEventListener('keydown', (e) => {
    if (e.key === 'Enter' && e.target.tagName === 'INPUT') { e.preventDefault(); applyEditor(); }
  });
  $('support-dialog').addEventListener('close', () => {
    editing?.opener?.focus?.();
    editing = null;
  });
  $('supports-cancel').addEventListener('click', cancelFit);
  // The list follows the supports (a click, an edit, a restored case).
  subscribe((changed) => {
    if (changed.has('deviations')) renderList();
  });
  renderList();
}
