// The dialog that edits one sleeper's support: nominal, voided, or custom
// values (each a factor or an absolute value in its unit). Every value is
// checked by the core (in the page's worker) before the list takes it; the
// core's message names the field. The list of supports (state.js:
// deviations) is kept in sleeper order.
import { $, el } from './util.js';
import { fixed, sleeper } from './format.js';
import { state, set } from './state.js';
import { defaultDeviations } from './calc.js';
import { sleeperX } from './sleeper-marks.js';

/** The editable quantities: key, label, and the factor and absolute fields with their units. */
const QUANTITIES = [
  { key: 'pad_stiffness', label: 'Pad stiffness', factor: 'pad_stiffness_factor', absolute: 'pad_stiffness_kn_per_mm', unit: 'kN/mm', ballast: false },
  { key: 'pad_damping', label: 'Pad damping', factor: 'pad_damping_factor', absolute: 'pad_damping_kn_s_per_m', unit: 'kN·s/m', ballast: false },
  { key: 'ballast_stiffness', label: 'Ballast stiffness', factor: 'ballast_stiffness_factor', absolute: 'ballast_stiffness_kn_per_mm', unit: 'kN/mm', ballast: true },
  { key: 'ballast_damping', label: 'Ballast damping', factor: 'ballast_damping_factor', absolute: 'ballast_damping_kn_s_per_m', unit: 'kN·s/m', ballast: true },
  { key: 'sleeper_mass', label: 'Sleeper mass (under one rail)', factor: 'sleeper_mass_factor', absolute: 'sleeper_mass_kg', unit: 'kg', ballast: false },
];
/** The support of relative sleeper `n` in the list, or undefined. */
const supportOf = (n) => state.deviations.find((s) => s.relative_sleeper === n);

/** The list with sleeper `n`'s support replaced by `support` (null: removed), in sleeper order. */
export function withSupport(n, support) {
  const rest = state.deviations.filter((s) => s.relative_sleeper !== n);
  return (support ? [...rest, support] : rest).sort((a, b) => a.relative_sleeper - b.relative_sleeper);
}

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
  $('support-dialog-title').textContent = `Sleeper ${sleeper(n)}`;
  $('support-dialog-where').textContent = `${Number.isFinite(x) ? `At x = ${fixed(x, 3)} m; ` : ''}` +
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
      await state.calc.checkSupports({ ...defaultDeviations(), supports: next });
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

/** The dialog's row of quantity `q`: its label, its value, and factor or absolute value. */
function row(q) {
  return el('div', { className: 'support-row', id: `sd-row-${q.key}` },
    el('label', { htmlFor: `sd-${q.key}`, id: `sd-${q.key}-label`, textContent: `${q.label} (${unitLabel(q, 'factor')})` }), '\n',
    el('input', { id: `sd-${q.key}`, type: 'number', step: 'any', min: '0', inputMode: 'decimal' }), '\n',
    el('select', { id: `sd-${q.key}-unit`, 'aria-label': `${q.label}: factor or absolute value` },
      el('option', { value: 'factor', textContent: 'factor (−)' }),
      el('option', { value: 'absolute', textContent: `absolute (${q.unit})` })));
}

/** Builds the value rows (one per quantity) and wires the dialog: its conditions, units, Apply, Cancel, Enter, and the focus it returns. */
export function init() {
  $('support-rows').replaceChildren(...QUANTITIES.map(row));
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
}
