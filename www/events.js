// A long run's extra results: how it was laid out (and whether the series is
// decimated), the largest force events, and each weld of a long profile on its
// own stretch. Everything from the core's outcome, shown as text.
import { $, el } from './util.js';
import { fixed, plus, count } from './format.js';
import { download } from './exports.js';

/** The last events CSV, for the download (null: none). */
let eventsCsv = null;

function layoutText(layout) {
  const parts = [];
  parts.push(layout.coordinates === 'profile'
    ? `Positions in the profile's own x (m), with a sleeper at x = ${fixed(layout.sleeper_x_m, 3)} m.`
    : 'Positions from the sleeper where the run starts (x = 0).');
  parts.push(`The run: ${fixed(layout.length_m, 1)} m from x = ${fixed(layout.start_x_m, 2)} m.`);
  if (layout.series_decimated) {
    parts.push(`The charts show ${count(layout.series_samples)} of the run's ` +
      `${count(layout.output_samples)} samples (each stretch's smallest and largest force); ` +
      'the figures are at full resolution.');
  }
  return parts.join(' ');
}

function siteRow(w) {
  const a = w.assessment?.status === 'assessed' ? w.assessment : null;
  const verdict = a ? (a.pass ? 'PASS' : 'FAIL') : 'not assessed';
  const cell = (text, title) => el('td', title ? { textContent: text, title } : { textContent: text });
  return el('tr', { className: a && !a.pass ? 'fail' : '' },
    cell(fixed(w.x_mm, 0)),
    cell(w.marked ? 'marked' : `proposed (dip ${fixed(w.local_dip_mm, 3)} mm)`),
    cell(verdict, a ? '' : w.assessment?.reason ?? ''),
    cell(a ? `${fixed(a.straightedge.peak_high_mm, 3)} / ${fixed(a.straightedge.dip_low_mm, 3)}` : '—'),
    cell(a ? `${fixed(a.gradient.max_abs_slope_mrad, 2)} (limit ${fixed(a.gradient_limit_mrad, 2)})` : '—'),
    cell(w.p2?.status === 'computed' ? fixed(w.p2.p2_kn, 1) : '—'),
    cell(w.peak_force_kn != null ? `${fixed(w.peak_force_kn, 1)} at x = ${fixed(w.peak_force_x_m, 2)} m` : '—'));
}

/**
 * Shows the long-run results of `out` (a wasm Outcome): only for a run that is
 * more than one weld's (decimated, in profile coordinates, or with welds).
 */
export function showLongRun(out) {
  const layout = out.layout;
  const events = out.events ?? [];
  const sites = out.weldSites ?? [];
  const long = layout.series_decimated || layout.coordinates === 'profile' || sites.length > 0;
  $('long-run').hidden = !long;
  eventsCsv = out.eventsCsv();
  document.body.dataset.events = String(events.length);
  if (!long) return;
  $('long-run-layout').textContent = layoutText(layout);
  $('events-table').tBodies[0].replaceChildren(...events.map((e, i) => el('tr', {},
    el('td', { textContent: String(i + 1) }),
    el('td', { textContent: fixed(e.x_m, 3) }),
    el('td', { textContent: fixed(e.force_kn, 1) }),
    el('td', { textContent: `${plus(e.dynamic_increment_percent, 1)}` }),
    el('td', { textContent: fixed(e.sleeper_x_m, 3) }))));
  $('sites-table').hidden = sites.length === 0;
  $('sites-table').tBodies[0].replaceChildren(...sites.map(siteRow));
}

export function init() {
  $('export-events').addEventListener('click', () => { if (eventsCsv) download('wheelrail-events.csv', eventsCsv); });
}
