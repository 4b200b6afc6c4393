// Track supports: sleepers whose support differs from the track's (a voided
// sleeper, a worn pad). Three ways in: a click on a sleeper mark (S) of the
// force or displacement chart (sleeper-marks.js), the "Track supports" list
// in the inputs (this module: edit, remove, add at sleeper n: the
// keyboard's and the phone's way), and a saved case, a link or a file (the
// scenario's `deviations`, state.js: deviations). One dialog edits a
// sleeper's condition (support-editor.js); a run with deviations needs the
// track fitted over their stretch (stretch-fit.js); the report lists them
// (supports-report.js). Nothing here is inserted as HTML.
import { $, el } from './util.js';
import { fixed, sleeper } from './format.js';
import { state, set, subscribe } from './state.js';
import { defaultDeviations, describeSupports } from './calc.js';
import { charts } from './charts.js';
import { sleeperAtClick, sleeperX } from './sleeper-marks.js';
import { init as initEditor, openEditor, withSupport } from './support-editor.js';
import { init as initFit } from './stretch-fit.js';

/** Redraws the "Track supports" list from state.deviations (descriptions from the core). */
function renderList() {
  const list = $('supports-list');
  const items = state.deviations;
  let words = [];
  try {
    words = items.length ? describeSupports({ ...defaultDeviations(), supports: items }) : [];
  } catch {
    words = []; // a refused document: the run reports it next to the list
  }
  $('supports-none').hidden = items.length > 0;
  list.replaceChildren(...items.map((s, i) => {
    const n = s.relative_sleeper;
    const x = sleeperX(n);
    const edit = el('button', { type: 'button', textContent: 'Edit', 'aria-label': `Edit sleeper ${sleeper(n)}` });
    edit.addEventListener('click', () => openEditor(n, edit));
    const remove = el('button', { type: 'button', textContent: 'Remove', 'aria-label': `Remove sleeper ${sleeper(n)} (back to nominal)` });
    remove.addEventListener('click', () => set({ deviations: withSupport(n, null) }));
    return el('li', { 'data-sleeper': n },
      el('span', { className: 'support-where', textContent: `Sleeper ${sleeper(n)}${Number.isFinite(x) ? ` (x = ${fixed(x, 3)} m)` : ''}:` }), ' ',
      el('span', { className: 'support-what', textContent: words[i] ?? '' }), ' ',
      el('span', { className: 'support-buttons' }, edit, ' ', remove));
  }));
  $('supports').classList.toggle('has-supports', items.length > 0);
}

/** After a run: the list's positions, and the run's figures (run.js). */
export function showSupports() {
  renderList();
}

// ---------------------------------------------------------------- wiring
export function init() {
  // A click on a sleeper mark of the force or displacement chart opens its editor.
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
  initEditor();
  initFit();
  // The list follows the supports (a click, an edit, a restored case).
  subscribe((changed) => {
    if (changed.has('deviations')) renderList();
  });
  renderList();
}
