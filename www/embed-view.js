// The compact embedded views, chosen by the URL (?embed=1&view=…&controls=…,
// which <wheelrail-calculator view=… controls=…> sets): view=force shows the
// force chart with sliders for the chosen inputs; view=assessment the verdict
// and figures; view=full (the default) the whole calculator. `controls`
// lists the inputs shown as sliders ("speed,weld-position,wheel-load"; the
// force view shows the speed by default). A slider sets the form field it
// stands for, so the run, the checks and the errors are the page's own.
import { $, el, EMBED } from './util.js';
import { fixed } from './format.js';

const params = new URLSearchParams(location.search);
/** The view asked for: "force", "assessment" or "full". */
export const VIEW = EMBED && ['force', 'assessment'].includes(params.get('view')) ? params.get('view') : 'full';

/** Each control: the form field it sets, its label with the unit, its range and step, its decimals. */
const CONTROLS = {
  speed: { field: 'speed_kmh', label: 'Speed (km/h)', min: 10, max: 300, step: 1, d: 0 },
  'weld-position': { field: 'weld_position_fraction_of_bay', label: 'Deepest point in the bay (fraction of the sleeper spacing)', min: 0, max: 0.99, step: 0.01, d: 2 },
  'wheel-load': { field: 'wheel_load_kn', label: 'Static wheel load W (kN)', min: 20, max: 250, step: 1, d: 0 },
};

/** The controls asked for (known names only), in the order given. */
function chosenControls() {
  const asked = params.get('controls');
  const names = asked == null ? (VIEW === 'force' ? ['speed'] : []) : asked.split(',').map((s) => s.trim());
  return [...new Set(names)].filter((n) => Object.hasOwn(CONTROLS, n));
}

function slider(name) {
  const c = CONTROLS[name];
  const field = $(c.field);
  const id = `embed-${name}`;
  const current = () => (Number.isFinite(field.valueAsNumber) ? field.valueAsNumber : (name === 'weld-position' ? 0.83 : c.min));
  const input = el('input', { type: 'range', id, min: String(c.min), max: String(c.max), step: String(c.step), value: String(current()) });
  const out = el('output', { htmlFor: id, textContent: fixed(current(), c.d) });
  input.addEventListener('input', () => {
    field.value = input.value;
    out.textContent = fixed(input.valueAsNumber, c.d);
    field.dispatchEvent(new Event('input', { bubbles: true }));
  });
  // The form may be filled later (the fragment is read after this): follow it.
  field.addEventListener('change', () => { input.value = String(current()); out.textContent = fixed(current(), c.d); });
  return el('div', { className: 'embed-control' }, el('label', { htmlFor: id, textContent: c.label }), input, out);
}

export function init() {
  if (VIEW === 'full') return;
  document.body.classList.add(`view-${VIEW}`);
  const names = chosenControls();
  if (!names.length) return;
  const bar = el('div', { id: 'embed-controls', className: 'embed-controls' }, ...names.map(slider));
  document.querySelector('.results').prepend(bar);
  // Once the fragment has filled the form, the sliders show its values.
  const sync = () => {
    for (const n of names) {
      const f = $(CONTROLS[n].field);
      if (Number.isFinite(f.valueAsNumber)) {
        $(`embed-${n}`).value = String(f.valueAsNumber);
        $(`embed-${n}`).nextElementSibling.textContent = fixed(f.valueAsNumber, CONTROLS[n].d);
      }
    }
  };
  new MutationObserver(sync).observe(document.body, { attributes: true, attributeFilter: ['data-ready'] });
}
