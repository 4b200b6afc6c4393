// The weld profile editor: drag points on the profile chart (neighbours follow),
// move them with the keyboard, edit the (x, r) table, paste a CSV, load an
// example, undo and redo. Every edit is a change of `profile` in state.js
// (live while a drag or a typed number is in progress); the re-run follows
// from there (run.js).
import { $, el, fmt, fetchText, cloneProfile } from './util.js';
import { state, set, subscribe } from './state.js';
import { clearErrors, report, showError } from './inputs.js';
import { parseProfileCsv } from './calc.js';
import { charts, drawProfile } from './charts.js';

/** Keyboard steps of a selected profile point, mm (Shift: the larger). */
const KEY_STEP_MM = 0.01;
const KEY_STEP_SHIFT_MM = 0.1;
/** Neighbours within this distance of a dragged sample follow it (raised cosine). */
const BRUSH_MM = 20;
/** Pick radius for dragging a sample, CSS px. */
const PICK_CSS_PX = 12;
/** Undo steps kept. */
const UNDO_DEPTH = 200;

// The editor's own gesture bookkeeping (not page state: nothing else reads it).
/** A keyboard move in progress: one undo step per run of moves of one point. */
let keyEdit = null;
/** The profile before a live edit in the table (committed to the history on "change"). */
let editBefore = null;

// ---------------------------------------------------------------- loading
/** The profile in the CSV at `url` (x mm, r mm; `sign` of r in the file). */
export async function profileFrom(url, sign = 'dip_positive') {
  return parseProfileCsv(await fetchText(url), sign);
}

/** The shipped example weld `file` (data/welds/), or no profile for ''. */
export async function exampleProfile(file) {
  if (!file) return { x_mm: [], r_mm: [] };
  return profileFrom(`../data/welds/${file}`);
}

// ---------------------------------------------------------------- history
/** Replaces the profile, remembering `before` (by default the current one) for undo. */
function commitProfile(next, before = state.profile) {
  keyEdit = null;
  const selected = state.selected != null && state.selected >= next.x_mm.length ? null : state.selected;
  set({ selected, undo: [...state.undo, cloneProfile(before)].slice(-UNDO_DEPTH), redo: [], profile: next });
}

function undo() {
  if (!state.undo.length) return;
  keyEdit = null;
  set({ redo: [...state.redo, state.profile], profile: state.undo.at(-1), undo: state.undo.slice(0, -1) });
}

function redo() {
  if (!state.redo.length) return;
  keyEdit = null;
  set({ undo: [...state.undo, state.profile], profile: state.redo.at(-1), redo: state.redo.slice(0, -1) });
}

function updateUndoButtons() {
  $('undo').disabled = state.undo.length === 0;
  $('redo').disabled = state.redo.length === 0;
}

/** The (x, r) table of the profile, and the Undo/Redo buttons. */
export function renderTable() {
  const { x_mm: x, r_mm: r } = state.profile;
  const number = (i, k, value, label) => el('input', { type: 'number', step: 'any', value: String(value),
    'data-i': i, 'data-k': k, 'aria-label': label });
  const rows = [];
  for (let i = 0; i < x.length; i++) {
    rows.push(el('tr', {},
      el('td', { textContent: String(i) }),
      el('td', {}, number(i, 'x_mm', x[i], `x of point ${i} (mm)`)),
      el('td', {}, number(i, 'r_mm', +r[i].toFixed(6), `r of point ${i} (mm, dip positive)`)),
      el('td', {}, el('button', { type: 'button', textContent: '×', 'data-del': i, 'aria-label': `delete point ${i}` }))));
  }
  $('profile-table').tBodies[0].replaceChildren(...rows);
  updateUndoButtons();
}

// ---------------------------------------------------------------- dragging
function pointerPx(e) {
  const rect = charts.profile.getBoundingClientRect();
  const ratio = window.devicePixelRatio || 1;
  return [(e.clientX - rect.left) * ratio, (e.clientY - rect.top) * ratio];
}

const pxOfX = (m, x) => m.left_px + (x - m.x_left) / (m.x_right - m.x_left) * (m.right_px - m.left_px);
const pxOfY = (m, y) => m.top_px + (y - m.y_top) / (m.y_bottom - m.y_top) * (m.bottom_px - m.top_px);
const yOfPx = (m, py) => m.y_top + (py - m.top_px) / (m.bottom_px - m.top_px) * (m.y_bottom - m.y_top);

function onPointerDown(e) {
  const m = state.profileMapping;
  if (!m || e.button !== 0) return;
  const [px, py] = pointerPx(e);
  const { x_mm: x, r_mm: r } = state.profile;
  const pick = PICK_CSS_PX * (window.devicePixelRatio || 1);
  let best = -1;
  let bestD = Infinity;
  for (let i = 0; i < x.length; i++) {
    const d = Math.hypot(pxOfX(m, x[i]) - px, pxOfY(m, r[i]) - py);
    if (d < bestD) { bestD = d; best = i; }
  }
  if (best < 0 || bestD > pick) return;
  e.preventDefault();
  charts.profile.focus({ preventScroll: true });
  keyEdit = null;
  charts.profile.setPointerCapture(e.pointerId);
  charts.profile.classList.add('dragging');
  set({ selected: best, drag: { index: best, before: cloneProfile(state.profile), mapping: m, y0: yOfPx(m, py),
    lo: Math.min(m.y_top, m.y_bottom), hi: Math.max(m.y_top, m.y_bottom) } });
}

function onPointerMove(e) {
  const d = state.drag;
  if (!d) return;
  const [, py] = pointerPx(e);
  // The pointer's travel in r, in the mapping of the drag's start.
  set({ profile: brushed(d.before, d.index, yOfPx(d.mapping, py) - d.y0) }, { live: true });
  drawProfile();
}

function onPointerUp(e) {
  const d = state.drag;
  if (!d) return;
  set({ drag: null });
  charts.profile.classList.remove('dragging');
  if (charts.profile.hasPointerCapture(e.pointerId)) charts.profile.releasePointerCapture(e.pointerId);
  commitProfile(state.profile, d.before);
  announcePoint();
}

// ---------------------------------------------------------------- keyboard editing
/** Moves point `index` (and its neighbours, as a drag does) by `delta` mm. */
function brushed(before, index, delta) {
  const x = before.x_mm;
  const xi = x[index];
  const r = before.r_mm.slice();
  for (let j = 0; j < x.length; j++) {
    const dist = Math.abs(x[j] - xi);
    if (dist < BRUSH_MM) r[j] += delta * 0.5 * (1 + Math.cos(Math.PI * dist / BRUSH_MM));
  }
  return { x_mm: x.slice(), r_mm: r };
}

function announcePoint() {
  const i = state.selected;
  const { x_mm, r_mm } = state.profile;
  if (i == null || i >= x_mm.length) return;
  const r = r_mm[i];
  $('profile-announce').textContent = `Point ${i + 1} of ${x_mm.length}: x = ${fmt(x_mm[i], 1)} mm, ` +
    `r = ${fmt(r, 3)} mm (${r > 0 ? 'dip' : r < 0 ? 'high' : 'level'})`;
}

/** Arrow keys on the focused profile chart: pick a point, move it by 0.01 mm (Shift: 0.1 mm). */
function onProfileKey(e) {
  const n = state.profile.x_mm.length;
  if (!n || e.ctrlKey || e.metaKey || e.altKey) return;
  let i = state.selected ?? state.profile.r_mm.indexOf(Math.max(...state.profile.r_mm));
  const step = e.shiftKey ? KEY_STEP_SHIFT_MM : KEY_STEP_MM;
  let delta = 0;
  switch (e.key) {
    case 'ArrowLeft': i = Math.max(0, i - 1); break;
    case 'ArrowRight': i = Math.min(n - 1, i + 1); break;
    case 'Home': i = 0; break;
    case 'End': i = n - 1; break;
    // The r axis is drawn downward (dip positive): Down deepens the dip.
    case 'ArrowDown': delta = step; break;
    case 'ArrowUp': delta = -step; break;
    default: return;
  }
  e.preventDefault();
  if (i !== state.selected) keyEdit = null;
  if (delta) {
    const history = {};
    if (!keyEdit) {
      // One undo step per run of moves of one point.
      Object.assign(history, { undo: [...state.undo, cloneProfile(state.profile)], redo: [] });
      keyEdit = { index: i };
    }
    set({ ...history, selected: i, profile: brushed(state.profile, i, delta) });
  } else {
    set({ selected: i });
    drawProfile();
  }
  announcePoint();
}

// ---------------------------------------------------------------- table, CSV, examples
function onTableInput(e) {
  const input = e.target;
  if (!input.dataset.k) return;
  const v = input.valueAsNumber;
  if (!Number.isFinite(v)) {
    clearErrors();
    showError('weld', `weld: point ${input.dataset.i}: enter a number (mm)`);
    input.classList.add('invalid');
    return;
  }
  // Live edit; committed to the undo history on "change".
  if (!state.drag && !editBefore) editBefore = cloneProfile(state.profile);
  const next = cloneProfile(state.profile);
  next[input.dataset.k][Number(input.dataset.i)] = v;
  set({ profile: next }, { live: true });
}

function onTableChange() {
  if (!editBefore) return;
  set({ undo: [...state.undo, editBefore], redo: [] });
  editBefore = null;
}

function onTableClick(e) {
  const i = e.target.dataset?.del;
  if (i === undefined) return;
  const p = cloneProfile(state.profile);
  p.x_mm.splice(Number(i), 1);
  p.r_mm.splice(Number(i), 1);
  commitProfile(p);
}

function addRow() {
  const p = cloneProfile(state.profile);
  const n = p.x_mm.length;
  const step = n >= 2 ? p.x_mm[n - 1] - p.x_mm[n - 2] : 10;
  p.x_mm.push(n ? p.x_mm[n - 1] + step : 0);
  p.r_mm.push(0);
  commitProfile(p);
}

async function loadCsv() {
  clearErrors();
  const sign = document.querySelector('input[name=csv-sign]:checked').value;
  let p;
  try {
    p = await parseProfileCsv($('csv-text').value, sign);
  } catch (err) {
    report(err, 'csv');
    $('csv-text').classList.add('invalid');
    return;
  }
  set({ profileName: 'pasted profile' }, { restore: true });
  commitProfile(p);
}

/** The selected example as the new profile (also "Reset to example"). */
async function loadExample() {
  try {
    const file = $('example').value;
    const p = await exampleProfile(file);
    set({ profileName: file || null }, { restore: true });
    commitProfile(p);
  } catch (err) {
    report(err, 'weld');
  }
}

export function init() {
  subscribe((changed, meta) => {
    // Not rebuilt during a live edit: it would take the focus from a typed number.
    if (changed.has('profile') && !meta.live) renderTable();
    else if (changed.has('undo') || changed.has('redo')) updateUndoButtons();
  });
  $('example').addEventListener('change', loadExample);
  $('reset').addEventListener('click', loadExample);
  $('undo').addEventListener('click', undo);
  $('redo').addEventListener('click', redo);
  document.addEventListener('keydown', (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.target.matches('input, textarea, select')) return;
    if (e.key === 'z' && !e.shiftKey) { e.preventDefault(); undo(); }
    if (e.key === 'y' || (e.key === 'z' && e.shiftKey)) { e.preventDefault(); redo(); }
  });

  const table = $('profile-table');
  table.addEventListener('input', onTableInput);
  table.addEventListener('change', onTableChange);
  table.addEventListener('click', onTableClick);
  $('add-row').addEventListener('click', addRow);
  $('csv-load').addEventListener('click', loadCsv);

  const canvas = charts.profile;
  canvas.addEventListener('keydown', onProfileKey);
  canvas.addEventListener('focus', () => {
    // Keyboard users start on the deepest point.
    const r = state.profile.r_mm;
    if (state.selected == null && r.length) {
      set({ selected: r.indexOf(Math.max(...r)) });
      drawProfile();
    }
    announcePoint();
  });
  canvas.addEventListener('blur', () => { keyEdit = null; });
  canvas.addEventListener('pointerdown', onPointerDown);
  canvas.addEventListener('pointermove', onPointerMove);
  canvas.addEventListener('pointerup', onPointerUp);
  canvas.addEventListener('pointercancel', onPointerUp);
}
