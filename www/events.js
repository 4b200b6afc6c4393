// A long run's extra results: how it was laid out (and whether the series is
// decimated), the largest force events, and each weld of a long profile on its
// own stretch. Everything from the core's outcome, shown as text.
import { $, el, fmt } from './util.js';
import { download } from './exports.js';

/** The last events CSV, for the download (null: none). */
let eventsCsv = null;

function layoutText(layout) {
  const parts = [];
  parts.push(layout.coordinates === 'profile'
    ? `Positions in the profile's own x (m), with a sleeper at x = ${fmt(layout.sleeper_x_m, 3)} m.`
    : 'Positions from the sleeper where the run starts (x = 0).');
  parts.push(`The run: ${fmt(layout.length_m, 1)} m from x = ${fmt(layout.start_x_m, 2)} m.`);
  if (layout.series_decimated) {
    parts.push(`The charts show ${layout.series_samples.toLocaleString('en')} of the run's ` +
      `${layout.output_samples.toLocaleString('en')} samples (each stretch's smallest and largest force); ` +
      'the figures are at full resolution.');
  }
  return parts.join(' ');
}

function siteRow(w) {
  const a = w.assessment?.status === 'assessed' ? w.assessment : null;
  const verdict = a ? (a.pass ? 'PASS' : 'FAIL') : 'not assessed';
  const cell = (text, title) => el('td', title ? { textContent: text, title } : { textContent: text });
  return el('tr', { className: a && !a.pass ? 'fail' : '' },
    cell(fmt(w.x_mm, 0)),
    cell(w.marked ? 'marked' : `proposed (dip ${fmt(w.local_dip_mm, 3)} mm)`),
    cell(verdict, a ? '' : w.assessment?.reason ?? ''),
    cell(a ? `${fmt(a.straightedge.peak_high_mm, 3)} / ${fmt(a.straightedge.dip_low_mm, 3)}` : '—'),
    cell(a ? `${fmt(a.gradient.max_abs_slope_mrad, 2)} (limit ${fmt(a.gradient_limit_mrad, 2)})` : '—'),
    cell(w.p2?.status === 'computed' ? fmt(w.p2.p2_kn, 1) : '—'),
    cell(w.peak_force_kn != null ? `${fmt(w.peak_force_kn, 1)} at x = ${fmt(w.peak_force_x_m, 2)} m` : '—'));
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
    el('td', { textContent: fmt(e.x_m, 3) }),
    el('td', { textContent: fmt(e.force_kn, 1) }),
    el('td', { textContent: `${e.dynamic_increment_percent >= 0 ? '+' : ''}${fmt(e.dynamic_increment_percent, 1)}` }),
    el('td', { textContent: fmt(e.sleeper_x_m, 3) }))));
  $('sites-table').hidden = sites.length === 0;
  $('sites-table').tBodies[0].replaceChildren(...sites.map(siteRow));
}

export function init() {
  $('export-events').addEventListener('click', () => { if (eventsCsv) download('wheelrail-events.csv', eventsCsv); });
}
