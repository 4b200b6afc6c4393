// Compare runs: "Pin this result" keeps up to four runs (their series, the
// profile as the wheel saw it, figures and inputs). The charts draw them over
// the run on screen (charts.js reads state.pins), each named in the legend by
// what differs from the run on screen (the core's words: profile, speed, track,
// vehicle, supports, P2, …); a
// table puts their figures side by side, and a CSV holds all their series.
import { $, el } from './util.js';
import { fixed } from './format.js';
import { state, set, subscribe } from './state.js';
import { differences as coreDifferences, profileChart } from './calc.js';
import { download } from './exports.js';
import { showError } from './inputs.js';

export const MAX_PINS = 4;
const LETTERS = 'ABCD';

/**
 * What differs between scenarios `a` (a pinned run's) and `b` (the run on
 * screen), in the user's words and units: the core's answer (profile, its
 * place, speed, track, vehicle, flat, supports, P2, …).
 */
export function differences(a, b) {
  try {
    return coreDifferences(a, b);
  } catch (err) {
    if (err instanceof WebAssembly.RuntimeError) throw err;
    return ['inputs the model cannot read'];
  }
}

/** A pin's legend text against the run on screen. */
function label(pin, current) {
  const d = current ? differences(pin.scenario, current) : [];
  return `pinned ${pin.letter}: ${d.length ? d.join(', ') : 'same inputs'}`;
}

/** The overlays of `kind` ("force" | "wheel" | "profile") for the charts: [{ label, x, y }]. */
export function overlays(kind) {
  const current = state.seriesScenario;
  return state.pins.map((p) => {
    const text = label(p, current);
    if (kind === 'profile') return { label: text, x: p.profile.x, y: p.profile.y };
    return { label: text, x: p.series.x_m, y: kind === 'force' ? p.series.force_kn : p.series.wheel_mm };
  });
}

/** For tests: each pin's letter, legend text and summary. */
export function pinsView() {
  return state.pins.map((p) => ({ letter: p.letter, label: label(p, state.seriesScenario), summary: p.summary }));
}

function pin() {
  $('err-compare').textContent = '';
  const out = state.lastOut;
  if (!out || (document.body.dataset.stale ?? '').includes('results')) {
    showError('compare', 'compare: there is no up-to-date result to pin; fix the inputs marked in red first');
    return;
  }
  if (state.pins.length >= MAX_PINS) {
    showError('compare', `compare: ${MAX_PINS} runs are pinned already; remove one first`);
    return;
  }
  const scenario = state.seriesScenario;
  let profile = { x: [], y: [] };
  if (state.profile.x_mm.length) {
    const view = profileChart(state.profile, scenario.contact_filter);
    try {
      profile = view.filtered();
    } finally {
      view.free();
    }
  }
  const used = new Set(state.pins.map((p) => p.letter));
  const letter = [...LETTERS].find((l) => !used.has(l));
  const s = out.series;
  set({ pins: [...state.pins, {
    letter, scenario: structuredClone(scenario), summary: out.summary, verdict: state.assessment?.pass,
    series: { x_m: Array.from(s.x_m), force_kn: Array.from(s.force_kn), wheel_mm: Array.from(s.wheel_mm), rail_mm: Array.from(s.rail_mm) },
    profile,
  }] });
}

/** One CSV field, quoted; a leading = + - @ is defused (spreadsheets would run it). */
function csvField(text) {
  const t = /^[=+\-@]/.test(text) ? `'${text}` : text;
  return `"${t.replaceAll('"', '""')}"`;
}

function exportCsv() {
  const lines = ['# wheelrail pinned runs: one row per sample; forces kN, displacements mm positive down', 'pin,label,x_m,force_kn,wheel_mm,rail_mm'];
  for (const p of state.pins) {
    const l = csvField(label(p, state.seriesScenario));
    const s = p.series;
    for (let k = 0; k < s.x_m.length; k++) lines.push(`${p.letter},${l},${s.x_m[k]},${s.force_kn[k]},${s.wheel_mm[k]},${s.rail_mm[k]}`);
  }
  download('wheelrail-pinned-series.csv', `${lines.join('\n')}\n`);
}

const td = (text) => el('td', { textContent: text });

/** The side-by-side table: the run on screen and each pin. */
function renderTable() {
  const pins = state.pins;
  $('pins-wrap').hidden = pins.length === 0;
  $('export-pins').disabled = pins.length === 0;
  $('clear-pins').disabled = pins.length === 0;
  $('pin-run').disabled = !state.lastOut;
  if (!pins.length) return;
  const current = state.lastOut ? { scenario: state.seriesScenario, summary: state.lastOut.summary, verdict: state.assessment?.pass } : null;
  const cols = [...(current ? [{ head: 'on screen', ...current }] : []), ...pins.map((p) => ({ head: p.letter, ...p }))];
  const head = el('tr', {}, el('th', { scope: 'col', textContent: 'figure' }), ...cols.map((c) => {
    const th = el('th', { scope: 'col', textContent: c.head === 'on screen' ? 'on screen' : `pinned ${c.head}` });
    if (c.letter) {
      const rm = el('button', { type: 'button', textContent: '×', 'aria-label': `Remove pinned run ${c.letter}` });
      rm.addEventListener('click', () => set({ pins: state.pins.filter((p) => p.letter !== c.letter) }));
      th.append(' ', rm);
    }
    return th;
  }));
  const row = (name, f) => el('tr', {}, el('th', { scope: 'row', textContent: name }), ...cols.map((c) => td(f(c))));
  const rows = [
    row('differs from the run on screen', (c) => (c.letter ? (current ? differences(c.scenario, current.scenario).join('; ') || 'nothing' : '—') : '')),
    row('speed (km/h)', (c) => fixed(c.scenario.speed_kmh, 0)),
    row('max contact force (kN)', (c) => fixed(c.summary.max_force_kn, 1)),
    row('at x (m)', (c) => fixed(c.summary.max_force_x_m, 3)),
    row('dynamic increment (%)', (c) => fixed(c.summary.dynamic_increment_percent, 1)),
    row('min contact force (kN)', (c) => fixed(c.summary.min_force_kn, 1)),
    row('contact loss', (c) => (c.summary.contact_lost ? `yes, ${c.summary.contact_losses.length}×` : 'no')),
    row('max rail displacement (mm)', (c) => fixed(c.summary.max_rail_displacement_mm, 3)),
    row('geometry verdict', (c) => (c.verdict == null ? '—' : c.verdict ? 'pass' : 'fail')),
  ];
  $('pins-table').tHead.replaceChildren(head);
  $('pins-table').tBodies[0].replaceChildren(...rows);
}

export function init() {
  $('pin-run').addEventListener('click', pin);
  $('export-pins').addEventListener('click', exportCsv);
  $('clear-pins').addEventListener('click', () => set({ pins: [] }));
  subscribe((changed) => {
    if (changed.has('pins') || changed.has('lastOut')) renderTable();
  });
}
