// The weld profile editor: drag points on the profile chart (neighbours follow),
// move them with the keyboard, edit the (x, r) table a page at a time, paste a
// CSV, open or drop a file, load an example, undo and redo. Every edit is a change of `profile` in state.js
// (live while a drag or a typed number is in progress); the re-run follows
// from there (run.js).
import { $, el, fetchText, cloneProfile } from './util.js';
import { fixed, count } from './format.js';
import { state, set, subscribe } from './state.js';
import { clearErrors, report, showError } from './inputs.js';
import { parseProfileCsv, previewProfileTable, readProfileTable } from './calc.js';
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
/** Samples kept in the undo history at most (a 100 000-point profile: 40 steps). */
const UNDO_SAMPLES = 4_000_000;
/** Rows of the sample table shown at a time. */
const PAGE_ROWS = 100;
/** On a dense profile the brush is at least this wide on screen, CSS px. */
const BRUSH_MIN_CSS_PX = 6;

// The editor's own gesture bookkeeping (not page state: nothing else reads it).
/** A keyboard move in progress: one undo step per run of moves of one point. */
let keyEdit = null;
/** The profile before a live edit in the table (committed to the history on "change"). */
let editBefore = null;
/** The table's page (0-based), PAGE_ROWS rows each. */
let page = 0;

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
/** The history with `entry` added, within UNDO_DEPTH steps and UNDO_SAMPLES samples. */
function pushed(history, entry) {
  const out = [...history, entry].slice(-UNDO_DEPTH);
  let samples = out.reduce((n, p) => n + p.x_mm.length, 0);
  while (out.length > 1 && samples > UNDO_SAMPLES) samples -= out.shift().x_mm.length;
  return out;
}

/** Replaces the profile, remembering `before` (by default the current one) for undo. */
function commitProfile(next, before = state.profile) {
  keyEdit = null;
  const selected = state.selected != null && state.selected >= next.x_mm.length ? null : state.selected;
  set({ selected, undo: pushed(state.undo, cloneProfile(before)), redo: [], profile: next });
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

/** Shows the table's page that holds point `i` (0-based). */
function showRow(i) {
  const p = Math.floor(i / PAGE_ROWS);
  if (p !== page) { page = p; renderTable(); }
}

/**
 * The (x, r) table of the profile, one page of PAGE_ROWS rows (numbered from 1),
 * its pager, and the Undo/Redo buttons.
 */
export function renderTable() {
  const { x_mm: x, r_mm: r } = state.profile;
  const pages = Math.max(1, Math.ceil(x.length / PAGE_ROWS));
  page = Math.min(Math.max(0, page), pages - 1);
  const number = (i, k, value, label) => el('input', { type: 'number', step: 'any', value: String(value),
    'data-i': i, 'data-k': k, 'aria-label': label });
  const rows = [];
  const first = page * PAGE_ROWS;
  for (let i = first; i < Math.min(x.length, first + PAGE_ROWS); i++) {
    const n = i + 1;
    rows.push(el('tr', { className: i === state.selected ? 'selected' : '' },
      el('td', { textContent: String(n) }),
      el('td', {}, number(i, 'x_mm', x[i], `x of point ${n} (mm)`)),
      el('td', {}, number(i, 'r_mm', +r[i].toFixed(6), `r of point ${n} (mm, dip positive)`)),
      el('td', {}, el('button', { type: 'button', textContent: '×', 'data-del': i, 'aria-label': `delete point ${n}` }))));
  }
  $('profile-table').tBodies[0].replaceChildren(...rows);
  const last = Math.min(x.length, first + PAGE_ROWS);
  $('table-range').textContent = x.length
    ? `points ${first + 1}–${last} of ${count(x.length)}` : 'no points';
  $('table-prev').disabled = page === 0;
  $('table-next').disabled = page >= pages - 1;
  const go = $('table-go');
  go.max = String(Math.max(1, x.length));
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
  // On a dense profile (many samples a pixel) the brush covers a few pixels.
  const mmPerPx = Math.abs(m.x_right - m.x_left) / Math.max(1, Math.abs(m.right_px - m.left_px));
  const brush = Math.max(BRUSH_MM, BRUSH_MIN_CSS_PX * (window.devicePixelRatio || 1) * mmPerPx);
  set({ selected: best, drag: { index: best, before: cloneProfile(state.profile), mapping: m, y0: yOfPx(m, py),
    brush, lo: Math.min(m.y_top, m.y_bottom), hi: Math.max(m.y_top, m.y_bottom) } });
  showRow(best);
}

/** How long each drag move took to edit and redraw the profile, ms (the last 200; for the e2e's timing). */
export const dragMs = [];

function onPointerMove(e) {
  const d = state.drag;
  if (!d) return;
  const t0 = performance.now();
  const [, py] = pointerPx(e);
  // The pointer's travel in r, in the mapping of the drag's start.
  set({ profile: brushed(d.before, d.index, yOfPx(d.mapping, py) - d.y0, d.brush) }, { live: true });
  drawProfile();
  dragMs.push(performance.now() - t0);
  if (dragMs.length > 200) dragMs.shift();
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
/** The first index whose x is ≥ `v` (x increasing). */
function lowerBound(x, v) {
  let lo = 0;
  let hi = x.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (x[mid] < v) lo = mid + 1; else hi = mid;
  }
  return lo;
}

/**
 * Moves point `index` and its neighbours within `brush` mm by `delta` mm, tapered
 * by a raised cosine (a drag and the arrow keys alike). Only the samples within
 * the brush are visited; x is shared with `before` (it does not change).
 */
function brushed(before, index, delta, brush = BRUSH_MM) {
  const x = before.x_mm;
  const xi = x[index];
  const r = before.r_mm.slice();
  for (let j = lowerBound(x, xi - brush); j < x.length && x[j] < xi + brush; j++) {
    const dist = Math.abs(x[j] - xi);
    if (dist < brush) r[j] += delta * 0.5 * (1 + Math.cos(Math.PI * dist / brush));
  }
  return { x_mm: x, r_mm: r };
}

function announcePoint() {
  const i = state.selected;
  const { x_mm, r_mm } = state.profile;
  if (i == null || i >= x_mm.length) return;
  const r = r_mm[i];
  $('profile-announce').textContent = `Point ${i + 1} of ${x_mm.length}: x = ${fixed(x_mm[i], 1)} mm, ` +
    `r = ${fixed(r, 3)} mm (${r > 0 ? 'dip' : r < 0 ? 'high' : 'level'})`;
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
      Object.assign(history, { undo: pushed(state.undo, cloneProfile(state.profile)), redo: [] });
      keyEdit = { index: i };
    }
    set({ ...history, selected: i, profile: brushed(state.profile, i, delta) });
  } else {
    set({ selected: i });
    drawProfile();
  }
  showRow(i);
  announcePoint();
}

// ---------------------------------------------------------------- table, CSV, examples
function onTableInput(e) {
  const input = e.target;
  if (!input.dataset.k) return;
  const v = input.valueAsNumber;
  if (!Number.isFinite(v)) {
    clearErrors();
    showError('weld', `weld: point ${Number(input.dataset.i) + 1}: enter a number (mm)`);
    input.classList.add('invalid');
    input.scrollIntoView({ block: 'nearest' });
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
  set({ undo: pushed(state.undo, editBefore), redo: [] });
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

/** The text being read and its name, while the column picker is open. */
let pending = null;

/** The reader's options from the picker and the sign radios (only what the user set). */
function readOptions() {
  const o = {};
  const sign = document.querySelector('input[name=csv-sign]:checked').value;
  if (sign) o.sign = sign;
  for (const [id, key] of [['csv-x-unit', 'x_unit'], ['csv-r-unit', 'r_unit'], ['csv-decimal', 'decimal']]) {
    if ($(id).value) o[key] = $(id).value;
  }
  for (const [id, key] of [['csv-x-col', 'x_column'], ['csv-r-col', 'r_column']]) {
    if ($(id).value) o[key] = Number($(id).value);
  }
  return o;
}

/** The picker: the file's first lines, its columns to choose from, what was detected. */
function showPicker(preview) {
  const names = preview.header ?? [];
  const cols = Array.from({ length: preview.columns }, (_, k) => k + 1);
  const unit = (u) => ({ millimetres: 'mm', metres: 'm', micrometres: 'µm', centimetres: 'cm', decimetres: 'dm',
    nanometres: 'nm', inches: 'in', feet: 'ft', thou: 'thou' })[u] ?? u;
  const read = (k) => (preview.column_units?.[k - 1] ? `, read in ${unit(preview.column_units[k - 1])}` : '');
  const label = (k) => (names[k - 1] ? `${k}: ${names[k - 1]}${read(k)}` : `column ${k}`);
  for (const [id, chosen] of [['csv-x-col', preview.x_column], ['csv-r-col', preview.r_column]]) {
    const select = $(id);
    const keep = select.value;
    select.replaceChildren(el('option', { value: '', textContent: chosen ? `detect (${label(chosen.index)})` : 'choose…' }),
      ...cols.map((k) => el('option', { value: String(k), textContent: label(k) })));
    select.value = cols.includes(Number(keep)) ? keep : '';
  }
  const head = $('csv-preview').tHead;
  head.replaceChildren(el('tr', {}, ...cols.map((k) => el('th', { scope: 'col', textContent: label(k) }))));
  $('csv-preview').tBodies[0].replaceChildren(...preview.first_rows.slice(0, 5).map((row) =>
    el('tr', {}, ...row.map((f) => el('td', { textContent: f })))));
  $('csv-detected').textContent = `${count(preview.data_lines)} data lines, ` +
    `${preview.delimiter}-separated, decimal ${preview.decimal}; x in ${unit(preview.x_unit)} (${preview.x_unit_source}), ` +
    `r in ${unit(preview.r_unit)} (${preview.r_unit_source}), ${preview.sign === 'height_up' ? 'height up' : 'dip positive'} ` +
    `(${preview.sign_source})` + (preview.columns_note ? `. ${preview.columns_note}` : '.');
  $('csv-picker').hidden = false;
}

/**
 * Reads profile `text` (a paste or a file called `name`) as the new profile, with
 * the columns, units and sign detected or chosen in the picker. A text the core
 * cannot read changes nothing: the profile on screen stays, and the message
 * names the line and the column.
 */
async function loadCsvText(text, name, fresh = true) {
  clearErrors();
  $('csv-text').classList.remove('invalid');
  if (fresh) {
    // A new file: what the last one's picker chose does not apply.
    for (const id of ['csv-x-col', 'csv-r-col', 'csv-x-unit', 'csv-r-unit', 'csv-decimal']) $(id).value = '';
  }
  pending = { text, name };
  const options = readOptions();
  let read;
  try {
    const preview = await previewProfileTable(text, options);
    showPicker(preview);
    if (!(preview.x_column || options.x_column) || !(preview.r_column || options.r_column)) {
      showError('csv', preview.columns_note ?? 'choose the x and r columns below');
      return false;
    }
    read = await readProfileTable(text, options);
  } catch (err) {
    report(err, 'csv');
    $('csv-text').classList.add('invalid');
    return false;
  }
  const p = read.profile;
  page = 0;
  set({ profileName: name }, { restore: true });
  commitProfile(p);
  const warnings = read.report.warnings ?? [];
  $('csv-source').textContent = `${name}: ${count(p.x_mm.length)} points, ` +
    `x from ${fixed(p.x_mm[0], 1)} to ${fixed(p.x_mm.at(-1), 1)} mm. ${read.summary}` +
    (warnings.length ? ` Warning: ${warnings.map((w) => w.message).join(' ')}` : '');
  $('csv-source').classList.toggle('alert', warnings.length > 0);
  return true;
}

function loadCsv() {
  return loadCsvText($('csv-text').value, 'pasted profile');
}

/** A profile file (the file button, or dropped on the editor). Large files are not copied into the paste box. */
async function loadFile(file) {
  if (!file) return;
  const text = await file.text();
  if (text.length <= 200_000) $('csv-text').value = text;
  await loadCsvText(text, file.name);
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
  $('table-prev').addEventListener('click', () => { page -= 1; renderTable(); });
  $('table-next').addEventListener('click', () => { page += 1; renderTable(); });
  $('table-go').addEventListener('change', (e) => {
    const n = e.target.valueAsNumber;
    if (Number.isFinite(n)) showRow(Math.min(Math.max(1, Math.round(n)), state.profile.x_mm.length) - 1);
  });
  $('csv-load').addEventListener('click', loadCsv);
  for (const id of ['csv-x-col', 'csv-r-col', 'csv-x-unit', 'csv-r-unit', 'csv-decimal']) {
    $(id).addEventListener('change', () => { if (pending) loadCsvText(pending.text, pending.name, false); });
  }
  $('csv-file').addEventListener('change', (e) => { loadFile(e.target.files[0]); e.target.value = ''; });
  const drop = $('csv-drop');
  drop.addEventListener('dragover', (e) => { e.preventDefault(); drop.classList.add('dropping'); });
  drop.addEventListener('dragleave', () => drop.classList.remove('dropping'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    drop.classList.remove('dropping');
    loadFile(e.dataTransfer?.files?.[0]);
  });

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
