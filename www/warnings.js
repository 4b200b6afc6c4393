// Where the answer may not hold: the core's validity warnings of the last run
// (and of the bay sweep), listed beside the figures. Each is a code and a
// sentence from the core, shown as text.
import { $, el } from './util.js';

let run = [];
let bay = [];

function draw() {
  const list = $('warnings');
  const seen = new Set(run.map((w) => w.code));
  const items = [
    ...run.map((w) => [w, '']),
    ...bay.filter((w) => !seen.has(w.code)).map((w) => [w, 'Over the bay: ']),
  ];
  list.replaceChildren(...items.map(([w, where]) =>
    el('li', { 'data-code': w.code }, el('strong', { textContent: 'Warning: ' }), where + w.message)));
  list.hidden = items.length === 0;
  document.body.dataset.warnings = items.map(([w]) => w.code).join(' ');
}

/** The warnings of a new run (the bay sweep's are cleared until it reports). */
export function showRunWarnings(list) {
  run = list ?? [];
  bay = [];
  draw();
}

/** The bay sweep's warnings, added where they differ from the run's. */
export function showBayWarnings(list) {
  bay = list ?? [];
  draw();
}
