// The printed report's list of deviating sleepers (from the run on screen)
// and its note on the stretch the fit was extended over.
import { $, el } from './util.js';
import { fixed, sleeper } from './format.js';
import { state } from './state.js';

/** Fills the report's list of deviating sleepers (from the run on screen) and the note on the stretch fit. */
export function fillReport() {
  const out = state.lastOut;
  const rows = out?.deviatingSleepers ?? [];
  const section = $('print-supports');
  section.hidden = rows.length === 0;
  $('print-supports-table').tBodies[0].replaceChildren(...rows.map((d) => el('tr', {},
    el('td', { textContent: sleeper(d.relative_sleeper) }),
    el('td', { textContent: fixed(d.x_m, 3) }),
    el('td', { textContent: d.description }))));
  const st = out?.stretch;
  $('print-supports-note').textContent = rows.length
    ? `Every other sleeper bay has the track's nominal support. The model's fit was extended over a stretch of ` +
      `${st?.bays_each_side ?? '?'} bays each side of the deviating sleepers` +
      (st ? ` (${st.sections} sections; the receptance at the stretch's ends within ${fixed(100 * st.end_change, 2)} % of the periodic track's).` : '.')
    : '';
}
