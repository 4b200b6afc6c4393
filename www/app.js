// The browser calculator (issue #7): edit a weld profile and the inputs, see the
// contact force and the displacements at once. All physics runs in the wasm
// module (src/wasm.rs); this file only reads the form, keeps the profile being
// edited (with undo/redo and localStorage), and calls the module.
import init, {
  version, Calculator, ProfileView, parseProfileCsv, drawSweep, sweepSvg, customTrackParameters, shippedCriteria,
} from '../pkg/wheelrail.js';

const STORAGE_KEY = 'wheelrail.calculator.v1';
/** `?embed=1` (and the <wheelrail-calculator> element): no page chrome, no localStorage (the embedding page's attributes are the inputs). */
const EMBED = new URLSearchParams(location.search).get('embed') === '1';
/** Keyboard steps of a selected profile point, mm (Shift: the larger). */
const KEY_STEP_MM = 0.01;
const KEY_STEP_SHIFT_MM = 0.1;
/** Debounce of a custom-track fit after an edit of its parameters, ms. */
const FIT_DEBOUNCE_MS = 300;
/** The custom track's parameter fields (ids = the wasm module's field names). */
const CUSTOM_NUMBERS = { rail_bending_stiffness_mn_m2: 'MN·m²', rail_mass_kg_per_m: 'kg/m', rail_damping: '',
  pad_stiffness_kn_per_mm: 'kN/mm', pad_damping: '', sleeper_mass_kg: 'kg', ballast_stiffness_kn_per_mm: 'kN/mm',
  ballast_damping: '', sleeper_spacing_mm: 'mm' };
const DAMPING_FIELDS = ['rail_damping', 'pad_damping', 'ballast_damping'];
/** Neighbours within this distance of a dragged sample follow it (raised cosine). */
const BRUSH_MM = 20;
/** Pick radius for dragging a sample, CSS px. */
const PICK_CSS_PX = 12;
/** Debounce of a full re-simulation after an input change, ms. */
const DEBOUNCE_MS = 40;
const NUMBER_FIELDS = ['speed_kmh', 'wheel_load_kn', 'unsprung_mass_kg', 'hertz_gn_per_m15',
  'weld_position_fraction_of_bay', 'filter_mm', 'wheel_radius_mm', 'flat_depth_mm', 'flat_length_mm'];
const FIELD_UNITS = { speed_kmh: 'km/h', wheel_load_kn: 'kN', unsprung_mass_kg: 'kg',
  hertz_gn_per_m15: 'GN/m^1.5', weld_position_fraction_of_bay: 'fraction of the bay',
  filter_mm: 'mm', wheel_radius_mm: 'mm', flat_depth_mm: 'mm', flat_length_mm: 'mm' };

const $ = (id) => document.getElementById(id);
const form = $('inputs');
const charts = { force: $('force-chart'), displacement: $('displacement-chart'), profile: $('profile-chart'), sweep: $('sweep-chart'),
  fit: $('fit-chart') };
const status = $('status');

/** The profile being edited, undo/redo stacks of earlier profiles. */
const state = {
  profile: { x_mm: [], r_mm: [] },
  undo: [],
  redo: [],
  calculators: new Map(), // file → Calculator
  calc: null,
  profileMapping: null,
  runs: 0,
  lastMs: NaN,
  drag: null,
  /** Index of the profile point selected for keyboard moves (or null). */
  selected: null,
  /** A keyboard move in progress: the profile before it (one undo step per point). */
  keyEdit: null,
  /** The last simulation's output (kept for the SVG export; freed on the next). */
  lastOut: null,
  lastSweep: null,
  /** Custom-track fits: parameters JSON → Calculator; the running fit. */
  customCalcs: new Map(),
  fit: { worker: null, id: 0, running: false, t0: 0, ms: NaN, summary: null, timer: 0, tick: 0 },
  /** Acceptance criteria { bands, gradient_limits } (editable; shipped by default). */
  criteria: null,
  /** The last geometry assessment (or the error that prevented it). */
  assessment: null,
  assessmentError: null,
  bayTimer: 0,
};

// ---------------------------------------------------------------- formatting
/** A number with `d` decimals, or an em dash for anything not finite: never "NaN" on the page. */
function fmt(v, d) {
  return Number.isFinite(v) ? v.toFixed(d) : '—';
}

function showStatus(text, isError = false) {
  status.textContent = text;
  status.classList.toggle('error', isError);
}

// ---------------------------------------------------------------- errors
function clearErrors() {
  for (const el of document.querySelectorAll('.field-error')) el.textContent = '';
  for (const el of document.querySelectorAll('.invalid')) el.classList.remove('invalid');
}

/** Shows `message` next to the field it concerns (`field` as named by the wasm module). */
function showError(field, message) {
  const base = String(field ?? '').split(/[.[]/)[0];
  const alias = { flat_depth_mm: 'flat', flat_length_mm: 'flat', csv_options: 'csv', chart: 'general', inputs: 'general',
    speeds_kmh: 'sweep', fractions: 'sweep', kind: 'sweep' };
  const key = alias[base] ?? base;
  const slot = $(`err-${key}`) ?? $('err-general');
  slot.textContent = slot.textContent ? `${slot.textContent}\n${message}` : message;
  const input = $(base) ?? $(key);
  if (input && input !== slot) input.classList.add('invalid');
}

/** Reports a thrown error: a panic (RuntimeError) is a bug and propagates. */
function report(err, fallbackField) {
  if (err instanceof WebAssembly.RuntimeError) throw err;
  showError(err.field ?? fallbackField, err.message ?? String(err));
}

// ---------------------------------------------------------------- storage
function save() {
  if (EMBED) return;
  const fields = {};
  for (const el of form.elements) {
    if (!el.id) continue;
    fields[el.id] = el.type === 'checkbox' ? el.checked : el.value;
  }
  const sign = document.querySelector('input[name=csv-sign]:checked')?.value;
  try {
    localStorage.setItem(STORAGE_KEY, JSON.stringify({ fields, sign, profile: state.profile, criteria: state.criteria }));
  } catch {
    // Storage full or disabled: the page still works, it just forgets.
  }
}

/** The form fields and the profile as a URL fragment ("#v1&speed_kmh=80&…&profile=x:r,x:r"). */
function permalink() {
  const q = new URLSearchParams();
  q.set('v', '1');
  for (const el of form.elements) {
    if (!el.id) continue;
    q.set(el.id, el.type === 'checkbox' ? (el.checked ? '1' : '0') : el.value);
  }
  q.set('profile', state.profile.x_mm.map((x, k) => `${x}:${+state.profile.r_mm[k].toPrecision(8)}`).join(','));
  return `${location.origin}${location.pathname}#${q.toString()}`;
}

/** A saved state from the URL fragment (see permalink), or null. */
function fromHash() {
  if (!location.hash.startsWith('#')) return null;
  const q = new URLSearchParams(location.hash.slice(1));
  if (q.get('v') !== '1') return null;
  const fields = {};
  for (const [k, v] of q) {
    if (k === 'v' || k === 'profile') continue;
    const el = form.elements.namedItem(k);
    fields[k] = el?.type === 'checkbox' ? v === '1' : v;
  }
  // profile_url: a CSV (x mm, r mm) to fetch, e.g. from <wheelrail-calculator profile-src>.
  if (q.has('profile_url')) return { fields, profileUrl: q.get('profile_url'), sign: q.get('sign') };
  if (!q.has('profile')) return { fields };
  const x_mm = [];
  const r_mm = [];
  for (const pair of q.get('profile').split(',').filter(Boolean)) {
    const [x, r] = pair.split(':').map(Number);
    x_mm.push(x);
    r_mm.push(r);
  }
  return { fields, profile: { x_mm, r_mm } };
}

/** Restores the inputs from the URL fragment or localStorage; returns whether a profile came with them. */
function restore() {
  let saved = fromHash();
  if (saved && !EMBED) {
    // Applied once: from now on the page's own state (localStorage) is what a
    // reload restores, so later edits are not undone by a stale link. (An
    // embedded page keeps it: its inputs are the element's attributes.)
    history.replaceState(null, '', `${location.pathname}${location.search}`);
  } else if (!saved && !EMBED) {
    try {
      saved = JSON.parse(localStorage.getItem(STORAGE_KEY) ?? 'null');
    } catch {
      saved = null;
    }
  }
  if (!saved || typeof saved !== 'object') return false;
  for (const [id, value] of Object.entries(saved.fields ?? {})) {
    const el = form.elements.namedItem(id);
    if (!el || el instanceof RadioNodeList) continue;
    if (el.type === 'checkbox') el.checked = Boolean(value);
    else if (el.tagName === 'SELECT') {
      if ([...el.options].some((o) => o.value === value)) el.value = value;
    } else el.value = String(value);
  }
  const radio = document.querySelector(`input[name=csv-sign][value="${saved.sign}"]`);
  if (radio) radio.checked = true;
  if (saved.criteria && typeof saved.criteria === 'object') state.criteria = saved.criteria;
  state.profileUrl = saved.profileUrl ?? null;
  state.profileSign = saved.sign ?? null;
  if (state.profileUrl) return true;
  const p = saved.profile;
  if (p && Array.isArray(p.x_mm) && Array.isArray(p.r_mm) && p.x_mm.length === p.r_mm.length) {
    state.profile = { x_mm: p.x_mm.map(Number), r_mm: p.r_mm.map(Number) };
    return true;
  }
  return false;
}

// ---------------------------------------------------------------- data
async function fetchText(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
  return res.text();
}

async function calculatorFor(file) {
  if (!state.calculators.has(file)) {
    state.calculators.set(file, new Calculator(await fetchText(`../data/fits/${file}`)));
  }
  return state.calculators.get(file);
}

async function profileFrom(url, sign = 'dip_positive') {
  const p = parseProfileCsv(await fetchText(url), { sign });
  return { x_mm: Array.from(p.x_mm), r_mm: Array.from(p.r_mm) };
}

async function exampleProfile(file) {
  if (!file) return { x_mm: [], r_mm: [] };
  return profileFrom(`../data/welds/${file}`);
}

// ---------------------------------------------------------------- profile edits
function cloneProfile(p) {
  return { x_mm: p.x_mm.slice(), r_mm: p.r_mm.slice() };
}

/** Replaces the profile, remembering the previous one for undo. */
function commitProfile(next) {
  state.keyEdit = null;
  if (state.selected != null && state.selected >= next.x_mm.length) state.selected = null;
  state.undo.push(cloneProfile(state.profile));
  if (state.undo.length > 200) state.undo.shift();
  state.redo = [];
  state.profile = next;
  renderTable();
  schedule(0);
}

function undo() {
  if (!state.undo.length) return;
  state.keyEdit = null;
  state.redo.push(state.profile);
  state.profile = state.undo.pop();
  renderTable();
  schedule(0);
}

function redo() {
  if (!state.redo.length) return;
  state.keyEdit = null;
  state.undo.push(state.profile);
  state.profile = state.redo.pop();
  renderTable();
  schedule(0);
}

function updateUndoButtons() {
  $('undo').disabled = state.undo.length === 0;
  $('redo').disabled = state.redo.length === 0;
}

function renderTable() {
  const body = $('profile-table').tBodies[0];
  const { x_mm: x, r_mm: r } = state.profile;
  const rows = [];
  for (let i = 0; i < x.length; i++) {
    rows.push(`<tr><td>${i}</td>` +
      `<td><input type="number" step="any" data-i="${i}" data-k="x_mm" value="${x[i]}" aria-label="x of point ${i} (mm)"></td>` +
      `<td><input type="number" step="any" data-i="${i}" data-k="r_mm" value="${+r[i].toFixed(6)}" aria-label="r of point ${i} (mm, dip positive)"></td>` +
      `<td><button type="button" data-del="${i}" aria-label="delete point ${i}">×</button></td></tr>`);
  }
  body.innerHTML = rows.join('');
  updateUndoButtons();
}

// ---------------------------------------------------------------- inputs
/** Reads the form into the wasm module's input object; empty fields are reported here. */
function readInputs() {
  const v = {};
  let ok = true;
  for (const id of NUMBER_FIELDS) {
    const el = $(id);
    v[id] = el.valueAsNumber;
    const rolling = $('contact_filter').value === 'rolling_circle';
    const needed = id.startsWith('flat_') ? $('flat_on').checked
      : id === 'wheel_radius_mm' ? rolling : id === 'filter_mm' ? !rolling : true;
    if (needed && !Number.isFinite(v[id])) {
      showError(id === 'flat_depth_mm' || id === 'flat_length_mm' ? 'flat' : id,
        `${id}: enter a number (${FIELD_UNITS[id]})`);
      el.classList.add('invalid');
      ok = false;
    }
  }
  const inputs = {
    speed_kmh: v.speed_kmh,
    wheel_load_kn: v.wheel_load_kn,
    unsprung_mass_kg: v.unsprung_mass_kg,
    hertz_gn_per_m15: v.hertz_gn_per_m15,
    weld: state.profile.x_mm.length ? state.profile : null,
    weld_position_fraction_of_bay: v.weld_position_fraction_of_bay,
    filter_mm: v.filter_mm,
    contact_filter: $('contact_filter').value,
    wheel_radius_mm: v.wheel_radius_mm,
    flat: $('flat_on').checked ? { depth_mm: v.flat_depth_mm, length_mm: v.flat_length_mm } : null,
    track_path: $('track_path').value,
  };
  return ok ? inputs : null;
}

// ---------------------------------------------------------------- drawing
/** Sizes a canvas's backing store to its CSS box × devicePixelRatio (only on change: it clears). */
function fitBackingStore(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const rect = canvas.getBoundingClientRect();
  const width = Math.max(1, Math.round(rect.width * ratio));
  const height = Math.max(1, Math.round(rect.height * ratio));
  if (canvas.width !== width || canvas.height !== height) {
    canvas.width = width;
    canvas.height = height;
  }
  return ratio;
}

/** The profile as the wheel sees it with the form's contact filter. */
function newProfileView(x_mm, r_mm) {
  const rolling = $('contact_filter').value === 'rolling_circle';
  return new ProfileView(x_mm, r_mm, $('filter_mm').valueAsNumber || 0,
    rolling ? $('wheel_radius_mm').valueAsNumber : undefined);
}

function drawProfile() {
  const canvas = charts.profile;
  const ratio = fitBackingStore(canvas);
  const { x_mm, r_mm } = state.profile;
  if (!x_mm.length) {
    const ctx = canvas.getContext('2d');
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.fillStyle = '#555';
    ctx.font = `${14 * ratio}px sans-serif`;
    ctx.fillText('Smooth rail: no weld profile (choose an example or paste a CSV)', 20 * ratio, 30 * ratio);
    state.profileMapping = null;
    state.assessment = null;
    state.assessmentError = 'no weld profile: nothing to assess';
    return true;
  }
  let view;
  try {
    view = newProfileView(x_mm, r_mm);
  } catch (err) {
    report(err, 'weld');
    return false;
  }
  try {
    const d = state.drag;
    let lo, hi;
    if (d) {
      // Hold the r axis while dragging (widened only if the point leaves it),
      // so the pixel mapping stays put under the pointer.
      const span = d.hi - d.lo;
      lo = Math.min(d.lo, Math.min(...r_mm) - 0.05 * span);
      hi = Math.max(d.hi, Math.max(...r_mm) + 0.05 * span);
      d.lo = lo;
      d.hi = hi;
    }
    assessOn(view);
    state.profileMapping = view.draw(canvas, ratio, d?.index ?? state.selected ?? undefined, lo, hi);
  } finally {
    view.free();
  }
  return true;
}

function showSummary(s) {
  const set = (id, main, sub) => {
    const el = $(id);
    el.textContent = main;
    const small = document.createElement('small');
    small.textContent = sub;
    el.append(' ', small);
    el.title = `${main} ${sub}`; // the tile may cut a long text
  };
  set('sum-max-force', `${fmt(s.max_force_kn, 1)} kN`, `at x = ${fmt(s.max_force_x_m, 2)} m`);
  const inc = s.dynamic_increment_percent;
  set('sum-increment', `${inc >= 0 ? '+' : ''}${fmt(inc, 1)} %`, `over W = ${fmt(s.static_force_kn, 1)} kN`);
  const loss = $('sum-loss');
  if (s.contact_lost) {
    const lengths = s.contact_losses.map((l) => (l.length_mm == null ? 'to the end' : `${fmt(l.length_mm, 1)} mm`));
    set('sum-loss', `yes, ${s.contact_losses.length}×`, `in flight ${lengths.join(', ')}`);
  } else {
    set('sum-loss', 'no', `min force ${fmt(s.min_force_kn, 1)} kN`);
  }
  loss.classList.toggle('alert', s.contact_lost);
  set('sum-rail', `${fmt(s.max_rail_displacement_mm, 3)} mm`, `at x = ${fmt(s.max_rail_displacement_x_m, 2)} m`);
}

function positionHint(bayM) {
  const f = $('weld_position_fraction_of_bay').valueAsNumber;
  $('position-hint').textContent = Number.isFinite(f) && bayM
    ? `= ${fmt(f * bayM * 1000, 0)} mm after a sleeper, ${fmt((1 - f) * bayM * 1000, 0)} mm before the next (bay ${fmt(bayM * 1000, 0)} mm)`
    : '';
}

/**
 * Re-simulates and redraws everything, synchronously. Keeps the last good
 * charts on bad input and shows why next to the field. Returns the time taken, ms.
 */
function render() {
  const t0 = performance.now();
  clearErrors();
  updateUndoButtons();
  const calc = state.calc;
  positionHint(calc?.bayM);
  const profileOk = drawProfile();
  const inputs = readInputs();
  save();
  if (!calc || !inputs || !profileOk) {
    showStatus('Not recomputed: fix the input marked in red (the charts show the last result).', true);
    return NaN;
  }
  let out;
  try {
    out = calc.simulate(inputs);
  } catch (err) {
    report(err, 'general');
    showStatus('Not recomputed: fix the input marked in red (the charts show the last result).', true);
    return NaN;
  }
  // Kept (copied out of wasm) for the CSV export.
  state.series = {
    x_m: out.xM, force_kn: out.forceKn, wheel_mm: out.wheelMm, rail_mm: out.railMm,
    irregularity_mm: out.irregularityMm, irregularity_raw_mm: out.irregularityRawMm,
  };
  state.seriesInputs = inputs;
  $('export-series').disabled = false;
  fillSeriesTable(state.series);
  try {
    const r1 = fitBackingStore(charts.force);
    out.drawForce(charts.force, r1);
    const r2 = fitBackingStore(charts.displacement);
    out.drawDisplacements(charts.displacement, r2);
    showSummary(out.summary);
    showAssessment(out.summary);
    scheduleBaySweep(inputs);
  } catch (err) {
    report(err, 'general');
  } finally {
    // Kept for the SVG export until the next run replaces it.
    state.lastOut?.free();
    state.lastOut = out;
  }
  const ms = performance.now() - t0;
  state.runs += 1;
  state.lastMs = ms;
  const at = `x = ${fmt((3 + inputs.weld_position_fraction_of_bay) * calc.bayM, 3)} m`;
  const where = [inputs.weld ? `the weld's deepest point at ${at}` : 'smooth rail',
    inputs.flat ? `the flat met at ${at}` : ''].filter(Boolean).join(', ');
  showStatus(`Computed and drawn in ${fmt(ms, 0)} ms (${calc.trackId}, ${inputs.track_path} form, ` +
    `6 m from x = 0 over a sleeper; ${where}).`);
  document.body.dataset.runs = String(state.runs);
  document.body.dataset.ready = '1';
  return ms;
}

let timer = 0;
function schedule(delay = DEBOUNCE_MS) {
  clearTimeout(timer);
  timer = setTimeout(render, delay);
}

/** A text alternative to the charts: every 100 mm (every 100th sample at the 1 mm step). */
function fillSeriesTable(s) {
  const rows = [];
  for (let k = 0; k < s.x_m.length; k += 100) {
    rows.push(`<tr><td>${fmt(s.x_m[k], 2)}</td><td>${fmt(s.force_kn[k], 2)}</td><td>${fmt(s.wheel_mm[k], 4)}</td>` +
      `<td>${fmt(s.rail_mm[k], 4)}</td><td>${fmt(s.irregularity_mm[k], 4)}</td></tr>`);
  }
  $('series-table').tBodies[0].innerHTML = rows.join('');
}

// ---------------------------------------------------------------- exports
/** Saves `data` (a Blob, or text of MIME type `type`) as the file `name`. */
function download(name, data, type = 'text/csv') {
  const url = URL.createObjectURL(data instanceof Blob ? data : new Blob([data], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** The last result's series as CSV, with the inputs in # comment lines. */
function seriesCsv() {
  const s = state.series;
  const i = state.seriesInputs;
  const head = [
    `# wheelrail v${version()} browser calculator: ${state.calc?.trackId} (${$('track').value}), ${i.track_path} form`,
    `# speed_kmh=${i.speed_kmh} wheel_load_kn=${i.wheel_load_kn} unsprung_mass_kg=${i.unsprung_mass_kg} ` +
      `hertz_gn_per_m15=${i.hertz_gn_per_m15} weld_position_fraction_of_bay=${i.weld_position_fraction_of_bay} ` +
      `filter_mm=${i.filter_mm} contact_filter=${i.contact_filter}` +
      `${i.contact_filter === 'rolling_circle' ? ` wheel_radius_mm=${i.wheel_radius_mm}` : ''} flat=${i.flat ? `${i.flat.depth_mm}x${i.flat.length_mm} mm` : 'none'}`,
    '# displacements positive down; irregularity positive = dip (raw: the weld samples as entered)',
    'x_m,force_kn,wheel_mm,rail_mm,irregularity_mm,irregularity_raw_mm',
  ];
  const cols = ['x_m', 'force_kn', 'wheel_mm', 'rail_mm', 'irregularity_mm', 'irregularity_raw_mm'];
  const rows = [];
  for (let k = 0; k < s.x_m.length; k++) rows.push(cols.map((c) => +s[c][k].toPrecision(10)).join(','));
  return `${head.concat(rows).join('\n')}\n`;
}

function profileCsv() {
  const { x_mm, r_mm } = state.profile;
  const rows = x_mm.map((x, k) => `${x},${r_mm[k]}`);
  return `# weld profile edited in the wheelrail browser calculator; r positive = dip\nx_mm,r_mm\n${rows.join('\n')}\n`;
}

// ---------------------------------------------------------------- assessment (issue #8)
/** Assesses the profile of `view` at the form's speed (the view then marks the figures). */
function assessOn(view) {
  const v = $('speed_kmh').valueAsNumber;
  try {
    state.assessment = view.assess(v, state.criteria);
    state.assessmentError = null;
  } catch (err) {
    if (err instanceof WebAssembly.RuntimeError) throw err;
    state.assessment = null;
    state.assessmentError = { field: err.field, message: err.message };
  }
}

function setCell(id, text, ok) {
  const el = $(id);
  el.textContent = text;
  if (ok !== undefined) {
    el.className = ok ? 'pass' : 'fail';
  }
}

/** Fills the assessment panel from the last geometry assessment and the run's summary. */
function showAssessment(summary) {
  const a = state.assessment;
  $('err-assessment').textContent = '';
  $('err-criteria').textContent = '';
  const verdict = $('assess-verdict');
  if (!a) {
    for (const id of ['as-dip', 'as-peak', 'as-band', 'as-grad', 'as-grad-limit']) setCell(id, '—');
    for (const id of ['as-dip-ok', 'as-peak-ok', 'as-grad-ok']) setCell(id, '');
    verdict.textContent = '';
    verdict.className = 'verdict';
    const e = state.assessmentError;
    if (e) {
      const slot = String(e.field ?? '').startsWith('criteria') ? 'err-criteria' : 'err-assessment';
      $(slot).textContent = e.message ?? String(e);
      if (slot === 'err-criteria') {
        $('criteria-details').open = true;
        // "criteria.bands.bands[1].from_kmh" → the field with data-path "bands.bands.1.from_kmh".
        const path = String(e.field).replace(/^criteria\./, '').replace(/\[(\d+)\]/g, '.$1');
        document.querySelector(`#criteria-editor [data-path="${path}"]`)?.classList.add('invalid');
      }
    }
  } else {
    const se = a.straightedge;
    const b = a.band;
    const range = `${fmt(b.from_kmh, 0)}–${b.to_kmh == null ? '' : `${fmt(b.to_kmh, 0)} `}km/h`;
    setCell('as-dip', `${se.dip_low_mm >= 0 ? '' : '−'}${fmt(Math.abs(se.dip_low_mm), 3)} mm`);
    setCell('as-dip-ok', se.dip_low_mm >= b.dip_low_min_mm ? 'pass' : 'fail', se.dip_low_mm >= b.dip_low_min_mm);
    setCell('as-peak', `+${fmt(se.peak_high_mm, 3)} mm`);
    setCell('as-peak-ok', se.peak_high_mm <= b.peak_high_max_mm ? 'pass' : 'fail', se.peak_high_mm <= b.peak_high_max_mm);
    setCell('as-band', `${b.dip_low_min_mm < 0 ? '−' : ''}${fmt(Math.abs(b.dip_low_min_mm), 2)} / +${fmt(b.peak_high_max_mm, 2)} mm (${range})`);
    setCell('as-grad', `${fmt(a.gradient.max_abs_slope_mrad, 2)} mrad at x = ${fmt(a.gradient.x_mm, 0)} mm`);
    setCell('as-grad-ok', a.gradient_pass ? 'pass' : 'fail', a.gradient_pass);
    setCell('as-grad-limit', `${fmt(a.gradient_limit_mrad, 2)} mrad at ${fmt(a.speed_kmh, 0)} km/h`);
    verdict.textContent = a.pass ? 'PASS' : 'FAIL';
    verdict.className = `verdict ${a.pass ? 'pass' : 'fail'}`;
    $('as-sources').textContent = `Band: ${a.band_source}. Gradient limit: ${a.gradient_source}.`;
  }
  document.body.dataset.verdict = a ? (a.pass ? 'pass' : 'fail') : 'none';
  if (summary) {
    setCell('as-force', `${fmt(summary.max_force_kn, 1)} kN at x = ${fmt(summary.max_force_x_m, 2)} m`);
    const inc = summary.dynamic_increment_percent;
    setCell('as-inc', `${inc >= 0 ? '+' : ''}${fmt(inc, 1)} % over W = ${fmt(summary.static_force_kn, 1)} kN`);
    setCell('as-loss', summary.contact_lost ? `yes (${summary.contact_losses.length}×)` : 'no', !summary.contact_lost);
  }
}

/** The worst case over the bay (9 weld positions at this speed), after the edits settle. */
function scheduleBaySweep(inputs) {
  clearTimeout(state.bayTimer);
  setCell('as-bay', inputs.weld ? 'computing…' : '— (smooth rail)');
  if (!inputs.weld) return;
  const calc = state.calc;
  state.bayTimer = setTimeout(() => {
    const t0 = performance.now();
    try {
      const b = calc.baySweep(inputs, 9);
      const ms = performance.now() - t0;
      setCell('as-bay', `${fmt(b.worst_max_force_kn, 1)} kN (+${fmt(100 * b.dynamic_increment, 1)} %) with the deepest point at ` +
        `${fmt(b.worst_fraction, 2)} of the bay`);
      $('as-bay').title = `9 positions at ${fmt(b.speed_kmh, 0)} km/h in ${fmt(ms, 0)} ms: ` +
        b.max_force_kn.map((f, k) => `${fmt(b.fractions[k], 2)}: ${fmt(f, 1)} kN`).join(', ');
      state.lastBay = { ...b, ms };
      document.body.dataset.bays = String(Number(document.body.dataset.bays ?? 0) + 1);
    } catch (err) {
      if (err instanceof WebAssembly.RuntimeError) throw err;
      setCell('as-bay', '—');
      $('err-assessment').textContent = err.message;
    }
  }, 250);
}

/** The criteria editor: bands and gradient-limit points as number fields, sources as text. */
function renderCriteria() {
  const c = state.criteria;
  const num = (path, v, label) => `<input type="number" step="any" data-path="${path}" value="${v ?? ''}" aria-label="${label}">`;
  const bands = c.bands.bands.map((b, k) => `<tr><td>${num(`bands.bands.${k}.from_kmh`, b.from_kmh, `band ${k + 1} from (km/h)`)}</td>` +
    `<td>${num(`bands.bands.${k}.to_kmh`, b.to_kmh, `band ${k + 1} to (km/h, empty = no upper limit)`)}</td>` +
    `<td>${num(`bands.bands.${k}.dip_low_min_mm`, b.dip_low_min_mm, `band ${k + 1} rail low limit (mm, negative)`)}</td>` +
    `<td>${num(`bands.bands.${k}.peak_high_max_mm`, b.peak_high_max_mm, `band ${k + 1} rail high limit (mm)`)}</td></tr>`).join('');
  const points = c.gradient_limits.points.map((p, k) => `<tr><td>${num(`gradient_limits.points.${k}.speed_kmh`, p.speed_kmh, `gradient point ${k + 1} speed (km/h)`)}</td>` +
    `<td>${num(`gradient_limits.points.${k}.limit_mrad`, p.limit_mrad, `gradient point ${k + 1} limit (mrad)`)}</td></tr>`).join('');
  $('criteria-editor').innerHTML =
    `<table><caption>Straightedge bands on a ${fmt(c.bands.base_mm, 0)} mm base</caption>` +
    '<thead><tr><th>from (km/h)</th><th>to (km/h)</th><th>rail low ≥ (mm)</th><th>rail high ≤ (mm)</th></tr></thead>' +
    `<tbody>${bands}</tbody></table>` +
    '<label for="criteria-band-source">Source of the bands</label>' +
    `<textarea id="criteria-band-source" data-path="bands.source" rows="3">${c.bands.source}</textarea>` +
    '<table><caption>Gradient-index limit against speed</caption><thead><tr><th>speed (km/h)</th><th>limit (mrad)</th></tr></thead>' +
    `<tbody>${points}</tbody></table>` +
    '<label for="criteria-grad-source">Source of the gradient limits</label>' +
    `<textarea id="criteria-grad-source" data-path="gradient_limits.source" rows="3">${c.gradient_limits.source}</textarea>`;
}

/** An edit in the criteria editor: written into state.criteria (null for an empty "to"), then a re-run. */
function onCriteriaInput(e) {
  const path = e.target.dataset.path;
  if (!path) return;
  const keys = path.split('.');
  let o = state.criteria;
  for (const k of keys.slice(0, -1)) o = o[k];
  const last = keys.at(-1);
  if (e.target.type === 'number') {
    const v = e.target.valueAsNumber;
    o[last] = Number.isFinite(v) ? v : (last === 'to_kmh' ? null : NaN);
  } else {
    o[last] = e.target.value;
  }
  schedule();
}

// ---------------------------------------------------------------- chart exports
/** The CSS size of a chart's canvas, rounded: the SVG's size. */
function cssSize(canvas) {
  const r = canvas.getBoundingClientRect();
  return [Math.round(r.width), Math.round(r.height)];
}

/** SVG text of chart `name` at its on-page size (plotters' SVG backend, in wasm). */
function chartSvg(name) {
  const [w, h] = cssSize(charts[name]);
  switch (name) {
    case 'force': return state.lastOut?.forceSvg(w, h);
    case 'displacement': return state.lastOut?.displacementsSvg(w, h);
    case 'profile': {
      const { x_mm, r_mm } = state.profile;
      if (!x_mm.length) return null;
      const view = newProfileView(x_mm, r_mm);
      try {
        assessOn(view);
        return view.svg(w, h);
      } finally {
        view.free();
      }
    }
    case 'sweep': {
      const s = state.lastSweep;
      return s && sweepSvg(w, h, s.kind, Float64Array.from(s.xs), Float64Array.from(s.f), s.staticKn);
    }
    case 'fit': return state.calc?.fitViewSvg(w, h);
    default: return null;
  }
}

/** Downloads chart `name` as PNG (the canvas at devicePixelRatio) or SVG. */
function exportChart(name, format) {
  $('err-general').textContent = '';
  const file = `wheelrail-${name}.${format}`;
  if (format === 'png') {
    charts[name].toBlob((blob) => {
      if (blob) download(file, blob);
      else showError('general', `chart: the ${name} chart could not be encoded as PNG`);
    }, 'image/png');
    return;
  }
  try {
    const svg = chartSvg(name);
    if (!svg) {
      showError('general', `chart: nothing to export yet in the ${name} chart`);
      return;
    }
    download(file, svg, 'image/svg+xml');
  } catch (err) {
    report(err, 'general');
  }
}

// ---------------------------------------------------------------- tables for screen readers
function fillSweepTable(s) {
  $('sweep-details').hidden = false;
  $('sweep-col').textContent = s.kind === 'speed' ? 'speed (km/h)' : 'deepest point in the bay (fraction)';
  $('sweep-table').tBodies[0].innerHTML = s.xs.map((x, k) =>
    `<tr><td>${fmt(x, s.kind === 'speed' ? 1 : 3)}</td><td>${fmt(s.f[k], 2)}</td></tr>`).join('');
}

function fillFitTable(view) {
  const t = $('fit-table');
  t.tHead.innerHTML = `<tr><th scope="col">f (Hz)</th>${view.lines.map((l) => `<th scope="col">${l.label}</th>`).join('')}</tr>`;
  const rows = [];
  for (let k = 0; k < view.freq_hz.length; k += 12) {
    rows.push(`<tr><td>${fmt(view.freq_hz[k], 1)}</td>${view.lines.map((l) => `<td>${fmt(l.magnitude_m_per_n[k] * 1e9, 3)}</td>`).join('')}</tr>`);
  }
  t.tBodies[0].innerHTML = rows.join('');
}

// ---------------------------------------------------------------- sweeps
/** Runs a sweep of `kind` ("speed" | "position") with the form's inputs and draws it. */
function runSweep(kind) {
  clearErrors();
  const inputs = readInputs();
  if (!inputs || !state.calc) return;
  const xs = kind === 'speed'
    ? Array.from({ length: 20 }, (_, k) => 20 + (140 * k) / 19)
    : Array.from({ length: 20 }, (_, k) => k / 20);
  const t0 = performance.now();
  let f;
  try {
    f = kind === 'speed' ? state.calc.sweepSpeeds(inputs, xs) : state.calc.sweepPositions(inputs, xs);
  } catch (err) {
    report(err, 'sweep');
    return;
  }
  const ms = performance.now() - t0;
  $('sweep-figure').hidden = false; // shown from the first sweep on (no blank box before)
  try {
    drawSweep(charts.sweep, fitBackingStore(charts.sweep), kind, xs, f, inputs.wheel_load_kn);
  } catch (err) {
    report(err, 'sweep');
    return;
  }
  state.lastSweep = { kind, xs, f: Array.from(f), staticKn: inputs.wheel_load_kn };
  fillSweepTable(state.lastSweep);
  const k = f.indexOf(Math.max(...f));
  const at = kind === 'speed' ? `${fmt(xs[k], 0)} km/h` : `${fmt(xs[k], 2)} of the bay`;
  $('sweep-status').textContent = `${xs.length} runs in ${fmt(ms, 0)} ms; largest ${fmt(f[k], 1)} kN at ${at}. ` +
    'Press again after changing the inputs.';
  document.body.dataset.sweeps = String(Number(document.body.dataset.sweeps ?? 0) + 1);
}

// ---------------------------------------------------------------- fit view
/** Draws the fit view of the current track, if its panel is open. */
function drawFit() {
  if (!$('fit-details').open || !state.calc) return;
  $('err-fit').textContent = '';
  const t0 = performance.now();
  try {
    const out = state.calc.drawFitView(charts.fit, fitBackingStore(charts.fit));
    fillFitTable(out);
    const parts = out.sections.map((s) => `x = ${fmt(s.x_m, 2)} m: RMS |α| error ${fmt(s.magnitude_rms_db, 2)} dB, ` +
      `phase ${fmt(s.phase_rms_deg, 1)}°, complex ${fmt(s.rms_relative_percent, 1)} %`);
    $('fit-status').textContent = `${state.calc.trackId}: ${parts.join('; ')} (drawn in ${fmt(performance.now() - t0, 0)} ms). ` +
      'Solid: the exact periodic receptance of the track; dashed: the fitted rational model the simulation uses.';
    document.body.dataset.fits = String(Number(document.body.dataset.fits ?? 0) + 1);
  } catch (err) {
    report(err, 'fit');
  }
}

// ---------------------------------------------------------------- track choice
/** Applies a newly loaded calculator: the form selector, a re-run, the fit view. */
function useCalculator(calc) {
  state.calc = calc;
  // The paper's RFP–GA fits have one model per section: only the canonical form applies.
  const common = $('track_path').querySelector('option[value="common-pole"]');
  common.disabled = !calc.supportsCommonPole;
  if (common.disabled) $('track_path').value = 'paper';
  schedule(0);
  drawFit();
}

async function selectTrack() {
  const file = $('track').value;
  const custom = file === 'custom';
  $('custom-track').hidden = !custom;
  if (custom) {
    if (!$('rail_bending_stiffness_mn_m2').value) fillCustomFields($('custom_base').value);
    scheduleFit(0);
    return;
  }
  cancelFit();
  try {
    useCalculator(await calculatorFor(file));
  } catch (err) {
    state.calc = null;
    clearErrors();
    report(err, 'track');
  }
}

// ---------------------------------------------------------------- custom track (Web Worker)
/** Fills the custom-track fields with the parameters of the standard track `id`. */
function fillCustomFields(id) {
  const p = customTrackParameters(id);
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

/** The custom-track fields as the wasm module's parameters, or null (errors shown) if one is empty. */
function readCustomTrack() {
  const p = { base: $('custom_base').value };
  let ok = true;
  for (const [id, unit] of Object.entries(CUSTOM_NUMBERS)) {
    const v = $(id).valueAsNumber;
    if (!Number.isFinite(v)) {
      showError(id, `${id}: enter a number${unit ? ` (${unit})` : ''}`);
      ok = false;
    }
    p[id] = DAMPING_FIELDS.includes(id) ? { kind: $(`${id}_kind`).value, value: v } : v;
  }
  return ok ? p : null;
}

function fitStatus(text, busy = false) {
  const el = $('custom-fit-status');
  el.textContent = text;
  el.classList.toggle('busy', busy);
}

/** Stops a running fit (its worker, with its own wasm instance, is discarded). */
function cancelFit() {
  const f = state.fit;
  clearTimeout(f.timer);
  clearInterval(f.tick);
  if (f.running) {
    f.worker.terminate();
    f.worker = null;
    f.running = false;
    fitStatus('');
  }
}

function scheduleFit(delay = FIT_DEBOUNCE_MS) {
  clearTimeout(state.fit.timer);
  // An edit cancels the fit in flight at once (its result no longer matches
  // the fields), not only when the next fit starts after the debounce.
  if (state.fit.running) state.fit.id++;
  state.fit.timer = setTimeout(startFit, delay);
}

/** Fits the custom track in a Web Worker; a later edit cancels it and starts again. */
function startFit() {
  for (const id of Object.keys(CUSTOM_NUMBERS).concat(['custom_base', 'custom_track'])) {
    const slot = $(`err-${id}`);
    if (slot) slot.textContent = '';
    $(id)?.classList.remove('invalid');
  }
  const params = readCustomTrack();
  if (!params) return;
  const key = JSON.stringify(params);
  if (state.customCalcs.has(key)) {
    cancelFit();
    fitStatus(state.customCalcs.get(key).text);
    useCalculator(state.customCalcs.get(key).calc);
    return;
  }
  cancelFit();
  const f = state.fit;
  if (!f.worker) {
    f.worker = new Worker(new URL('fit-worker.js', import.meta.url), { type: 'module' });
    f.worker.onerror = (e) => {
      f.running = false;
      clearInterval(f.tick);
      fitStatus(`The fit worker failed: ${e.message ?? 'could not start'}`);
    };
  }
  const id = ++f.id;
  f.running = true;
  f.t0 = performance.now();
  document.body.dataset.fitting = '1';
  const elapsed = () => fitStatus(`Fitting the custom track… ${fmt((performance.now() - f.t0) / 1000, 1)} s ` +
    '(receptance at 9 sections, 272 lines to 2.5 kHz, vector fit). Edit again to restart.', true);
  elapsed();
  f.tick = setInterval(elapsed, 100);
  f.worker.onmessage = ({ data }) => {
    if (data.id !== id || id !== f.id) return;
    f.running = false;
    clearInterval(f.tick);
    delete document.body.dataset.fitting;
    if (!data.ok) {
      fitStatus('Not fitted: fix the parameter marked in red (the charts show the last result).');
      const alias = { base: 'custom_base' };
      const field = String(data.field ?? 'custom_track').replace(/^fit_options.*/, 'custom_track');
      showError(alias[field] ?? field, data.message);
      return;
    }
    let calc;
    try {
      calc = new Calculator(data.json);
    } catch (err) {
      report(err, 'custom_track');
      return;
    }
    f.ms = data.ms;
    f.summary = data.summary;
    const s = data.summary;
    const text = `Fitted in ${fmt(data.ms / 1000, 1)} s: order ${s.order} (${s.status === 'Converged' ? 'converged' : 'iteration limit'}), ` +
      `worst |α| error ${fmt(s.worst_mag_max_db_above_100_hz, 2)} dB from 100 Hz up, ${fmt(s.worst_mag_max_db_below_100_hz, 2)} dB below; ` +
      `phase ${fmt(s.worst_phase_rms_deg, 1)}° RMS (${s.sections} sections, ${s.frequency_lines} lines). See the fit view below.`;
    state.customCalcs.set(key, { calc, text });
    fitStatus(text);
    document.body.dataset.customFits = String(Number(document.body.dataset.customFits ?? 0) + 1);
    useCalculator(calc);
  };
  f.worker.postMessage({ id, parameters: params });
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
  state.selected = best;
  state.keyEdit = null;
  charts.profile.setPointerCapture(e.pointerId);
  charts.profile.classList.add('dragging');
  state.drag = { index: best, before: cloneProfile(state.profile), mapping: m, y0: yOfPx(m, py),
    lo: Math.min(m.y_top, m.y_bottom), hi: Math.max(m.y_top, m.y_bottom) };
}

function onPointerMove(e) {
  const d = state.drag;
  if (!d) return;
  const [, py] = pointerPx(e);
  // The pointer's travel in r, in the mapping of the drag's start.
  state.profile = brushed(d.before, d.index, yOfPx(d.mapping, py) - d.y0);
  drawProfile();
  schedule();
}

function onPointerUp(e) {
  const d = state.drag;
  if (!d) return;
  state.drag = null;
  charts.profile.classList.remove('dragging');
  if (charts.profile.hasPointerCapture(e.pointerId)) charts.profile.releasePointerCapture(e.pointerId);
  const moved = state.profile;
  state.profile = d.before;
  commitProfile(moved);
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
  if (i !== state.selected) state.keyEdit = null;
  state.selected = i;
  if (delta) {
    if (!state.keyEdit) {
      // One undo step per run of moves of one point.
      state.undo.push(cloneProfile(state.profile));
      state.redo = [];
      state.keyEdit = { index: i };
    }
    state.profile = brushed(state.profile, i, delta);
    renderTable();
    schedule(0);
  } else {
    drawProfile();
  }
  announcePoint();
}

// ---------------------------------------------------------------- start-up helpers
/** The profile at start-up: from a profile_url, as restored, or the selected example. */
async function loadStartProfile(hadProfile) {
  try {
    if (state.profileUrl) {
      state.profile = await profileFrom(new URL(state.profileUrl, location.href).href,
        state.profileSign ?? 'dip_positive');
    } else if (!hadProfile) {
      state.profile = await exampleProfile($('example').value);
    }
  } catch (err) {
    report(err, 'weld');
  }
}

/** In an iframe (the custom element), tells the embedding page the content height. */
function postHeight() {
  if (window.parent === window) return;
  new ResizeObserver(() => {
    // The body's own height (the document's scroll height never shrinks below the iframe's).
    const cs = getComputedStyle(document.body);
    const height = document.body.offsetHeight + parseFloat(cs.marginTop) + parseFloat(cs.marginBottom);
    window.parent.postMessage({ wheelrail: 'height', height }, '*');
  }).observe(document.body);
}

/** Offline after the first load: sw.js caches the page's own files. */
function registerServiceWorker() {
  if (!('serviceWorker' in navigator)) return;
  navigator.serviceWorker.register('sw.js').then(() => {
    document.body.dataset.sw = 'registered';
  }, (err) => {
    // Not fatal: the page works online without it (e.g. pkg/build-id.js missing).
    document.body.dataset.sw = `failed: ${err.message}`;
  });
}

// ---------------------------------------------------------------- wiring
async function main() {
  try {
    await init();
  } catch (err) {
    showStatus(`Failed to load the WebAssembly module: ${err.message}`, true);
    throw err;
  }
  $('version').textContent = `v${version()}`;
  document.body.classList.toggle('embed', EMBED);
  const hadProfile = restore();

  form.addEventListener('input', (e) => {
    if (e.target.id === 'track' || e.target.id === 'example') return;
    if (e.target.id === 'custom_base') {
      fillCustomFields(e.target.value);
      scheduleFit(0);
      return;
    }
    if (e.target.closest('#custom-track')) {
      scheduleFit();
      return;
    }
    schedule();
  });
  form.addEventListener('submit', (e) => { e.preventDefault(); schedule(0); });
  $('track').addEventListener('change', selectTrack);
  $('example').addEventListener('change', async () => {
    try {
      commitProfile(await exampleProfile($('example').value));
    } catch (err) {
      report(err, 'weld');
    }
  });
  $('reset').addEventListener('click', async () => {
    try {
      commitProfile(await exampleProfile($('example').value));
    } catch (err) {
      report(err, 'weld');
    }
  });
  $('undo').addEventListener('click', undo);
  $('redo').addEventListener('click', redo);
  document.addEventListener('keydown', (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.target.matches('input, textarea, select')) return;
    if (e.key === 'z' && !e.shiftKey) { e.preventDefault(); undo(); }
    if (e.key === 'y' || (e.key === 'z' && e.shiftKey)) { e.preventDefault(); redo(); }
  });

  const table = $('profile-table');
  table.addEventListener('input', (e) => {
    const el = e.target;
    if (!el.dataset.k) return;
    const v = el.valueAsNumber;
    if (!Number.isFinite(v)) {
      clearErrors();
      showError('weld', `weld: point ${el.dataset.i}: enter a number (mm)`);
      el.classList.add('invalid');
      return;
    }
    // Live edit; committed to the undo history on "change".
    if (!state.drag && !state.editBefore) state.editBefore = cloneProfile(state.profile);
    state.profile[el.dataset.k][Number(el.dataset.i)] = v;
    schedule();
  });
  table.addEventListener('change', () => {
    if (!state.editBefore) return;
    state.undo.push(state.editBefore);
    state.redo = [];
    state.editBefore = null;
    updateUndoButtons();
  });
  table.addEventListener('click', (e) => {
    const i = e.target.dataset?.del;
    if (i === undefined) return;
    const p = cloneProfile(state.profile);
    p.x_mm.splice(Number(i), 1);
    p.r_mm.splice(Number(i), 1);
    commitProfile(p);
  });
  $('add-row').addEventListener('click', () => {
    const p = cloneProfile(state.profile);
    const n = p.x_mm.length;
    const step = n >= 2 ? p.x_mm[n - 1] - p.x_mm[n - 2] : 10;
    p.x_mm.push(n ? p.x_mm[n - 1] + step : 0);
    p.r_mm.push(0);
    commitProfile(p);
  });

  $('csv-load').addEventListener('click', () => {
    clearErrors();
    const sign = document.querySelector('input[name=csv-sign]:checked').value;
    let p;
    try {
      p = parseProfileCsv($('csv-text').value, { sign });
    } catch (err) {
      report(err, 'csv');
      $('csv-text').classList.add('invalid');
      return;
    }
    commitProfile({ x_mm: Array.from(p.x_mm), r_mm: Array.from(p.r_mm) });
  });

  $('export-series').addEventListener('click', () => { if (state.series) download('wheelrail-series.csv', seriesCsv()); });
  $('export-profile').addEventListener('click', () => download('wheelrail-weld-profile.csv', profileCsv()));
  $('make-link').addEventListener('click', () => {
    const link = permalink();
    $('permalink').value = link;
    $('permalink').select();
  });
  $('fit-details').addEventListener('toggle', drawFit);
  $('sweep-speed').addEventListener('click', () => runSweep('speed'));
  $('sweep-position').addEventListener('click', () => runSweep('position'));

  charts.profile.addEventListener('keydown', onProfileKey);
  charts.profile.addEventListener('focus', () => {
    // Keyboard users start on the deepest point.
    const r = state.profile.r_mm;
    if (state.selected == null && r.length) {
      state.selected = r.indexOf(Math.max(...r));
      drawProfile();
    }
    announcePoint();
  });
  charts.profile.addEventListener('blur', () => { state.keyEdit = null; });
  for (const b of document.querySelectorAll('button[data-export]')) {
    b.addEventListener('click', () => exportChart(b.dataset.export, b.dataset.format));
  }
  charts.profile.addEventListener('pointerdown', onPointerDown);
  charts.profile.addEventListener('pointermove', onPointerMove);
  charts.profile.addEventListener('pointerup', onPointerUp);
  charts.profile.addEventListener('pointercancel', onPointerUp);

  let pending = 0;
  new ResizeObserver(() => {
    cancelAnimationFrame(pending);
    pending = requestAnimationFrame(() => schedule(0));
  }).observe(charts.force);

  if (!state.criteria) state.criteria = shippedCriteria();
  renderCriteria();
  $('criteria-editor').addEventListener('input', onCriteriaInput);
  $('criteria-reset').addEventListener('click', () => {
    state.criteria = shippedCriteria();
    renderCriteria();
    schedule(0);
  });
  $('print-report').addEventListener('click', () => window.print());
  window.addEventListener('beforeprint', () => {
    $('print-meta').textContent = `wheelrail v${version()} (model of Correa et al., J. Sound Vib. 331 (2012)), ` +
      `${state.calc?.trackName ?? ''}; printed ${new Date().toISOString().slice(0, 16).replace('T', ' ')} UTC. ` +
      `Weld profile: ${state.profile.x_mm.length} samples from x = ${fmt(state.profile.x_mm[0], 0)} to ` +
      `${fmt(state.profile.x_mm.at(-1), 0)} mm (as edited; the example list names only where it started). ` +
      'Displacements positive down; irregularity r positive = dip; straightedge rail high +, rail low −.';
  });
  await loadStartProfile(hadProfile);
  renderTable();
  await selectTrack();
  if (EMBED) {
    // A new fragment from the embedding element: apply it as a fresh start.
    window.addEventListener('hashchange', async () => {
      const p = restore();
      await loadStartProfile(p);
      state.undo = [];
      state.redo = [];
      renderTable();
      await selectTrack();
    });
    postHeight();
  }
  registerServiceWorker();

  // For tests and the curious: read-only views and timing hooks.
  window.wheelrail = {
    get profile() { return cloneProfile(state.profile); },
    get profileMapping() { return state.profileMapping; },
    get runs() { return state.runs; },
    get history() { return { undo: state.undo.length, redo: state.redo.length, dragging: Boolean(state.drag) }; },
    get selected() { return state.selected; },
    get assessment() { return state.assessment; },
    get bay() { return state.lastBay; },
    /** The last custom-track fit: worker time (ms) and its error summary. */
    get fit() { return { running: state.fit.running, ms: state.fit.ms, summary: state.fit.summary }; },
    /** One synchronous re-simulation + redraw, ms. */
    renderNow: render,
    /** Max force (kN) at each speed (km/h), with the other inputs as in the form. */
    sweepSpeeds(speeds) {
      return Array.from(state.calc.sweepSpeeds(readInputs(), Float64Array.from(speeds)));
    },
    sweepPositions(fractions) {
      return Array.from(state.calc.sweepPositions(readInputs(), Float64Array.from(fractions)));
    },
  };
}

main();
