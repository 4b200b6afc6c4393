// The printed report, one page (A4 or US Letter): the report header (weld
// ID, line and km, date, engineer, notes), only the inputs that take part
// (an unticked flat, the other contact filter's length and the custom
// track's fields when unused are left out; lists print their whole choice),
// the profile's real name, the figures and verdict, and the charts as vector
// images (SVG from the same plotters code) drawn at the printed aspect ratio,
// so their text is not squashed. No controls, focus rings, spinners or
// editing hints. A stale report is not printed (stale.js).
import { $, el } from './util.js';
import { fixed } from './format.js';
import { state, subscribe } from './state.js';
import { version } from './calc.js';
import { printRefusal } from './stale.js';
import { readReport } from './storage.js';
import { chartSvg } from './charts.js';
import { fillReport as fillSupports } from './supports-report.js';

/** The printed charts' size in CSS px (the page's text width at the print scale): width × height. */
const PRINT_SIZES = { force: [760, 175], displacement: [760, 182], profile: [760, 198] };
const HEADER_NAMES = { weld_id: 'Weld ID', line_km: 'Line and km', date: 'Date', engineer: 'Engineer', notes: 'Notes' };

/** The profile's name as the report prints it: the example's own words, or what it was loaded from. */
function profileName() {
  const p = state.profile;
  if (!p.x_mm.length) return 'smooth rail (no weld profile)';
  const option = [...$('example').options].find((o) => o.value && o.value === state.profileName);
  const name = option ? `example ${option.textContent}` : (state.profileName ?? 'edited profile');
  const edited = state.undo.length ? ', as edited' : '';
  return `${name}${edited}; ${p.x_mm.length} samples from x = ${fixed(p.x_mm[0], 0)} to ${fixed(p.x_mm.at(-1), 0)} mm`;
}

/** Marks the inputs that take no part in the run (not printed) and gives each list its printed text. */
function markActiveInputs() {
  const off = new Set();
  if (!$('flat_on').checked) off.add('flat-inputs');
  off.add($('contact_filter').value === 'rolling_circle' ? 'filter_mm' : 'wheel_radius_mm');
  off.add('report-fields');
  // The single wheel: no vehicle to name (the wheel's fields say it all), and the flat is on it.
  if (!$('vehicle_choice').value) off.add('vehicle_choice');
  if ($('flat_wheel').disabled) off.add('flat_wheel');
  // The supports are printed as the report's own table (supports.js).
  off.add('supports');
  // The long-profile fields, when not used (the weld is placed in the bay, its welds proposed).
  for (const id of ['weld_sleeper_at_mm', 'assessment_welds_x_mm']) if (!$(id).value.trim()) off.add(id);
  // With its sleepers placed in the profile, the weld's place in the bay is not used.
  if ($('weld_sleeper_at_mm').value.trim()) off.add('weld_position_fraction_of_bay');
  for (const e of document.querySelectorAll('.print-off')) e.classList.remove('print-off');
  for (const id of off) {
    $(id)?.classList.add('print-off');
    document.querySelector(`label[for="${id}"]`)?.classList.add('print-off');
  }
  for (const select of $('inputs').querySelectorAll('select')) {
    let text = select.nextElementSibling?.classList.contains('print-value') ? select.nextElementSibling : null;
    if (!text) {
      text = el('span', { className: 'print-value' });
      select.after(text);
    }
    text.textContent = select.id === 'example' ? profileName() : (select.selectedOptions[0]?.textContent ?? '');
    // A list left out (the single wheel's vehicle chooser) leaves out its printed text too.
    text.classList.toggle('print-off', select.classList.contains('print-off'));
  }
}

/** "Vehicle: <its name>. " for a vehicle chosen, else nothing (the single wheel). */
function vehicleName() {
  return $('vehicle_choice').value ? `Vehicle: ${$('vehicle_choice').selectedOptions[0]?.textContent ?? ''}. ` : '';
}

function fillHeader() {
  const refusal = printRefusal();
  $('print-meta').textContent = (refusal ? `OUT OF DATE. ${refusal} ` : '') + `wheelrail v${version()} (model of Correa et al., J. Sound Vib. 331 (2012)), ` +
    `${state.calc?.trackName ?? ''}; printed ${new Date().toISOString().slice(0, 16).replace('T', ' ')} UTC. ` +
    `Weld profile: ${profileName()}. ${vehicleName()}Displacements positive down; irregularity r positive = dip; straightedge rail high +, rail low −.`;
  const report = readReport();
  $('print-header').replaceChildren(...Object.entries(HEADER_NAMES).filter(([k]) => report[k])
    .flatMap(([k, name]) => [el('dt', { textContent: name }), el('dd', { textContent: report[k] })]));
}

/** Puts each chart's SVG (at its printed size) beside its canvas, as an image; resolves when they are decoded. */
async function printCharts() {
  const waits = [];
  for (const [name, [w, h]] of Object.entries(PRINT_SIZES)) {
    const canvas = $(`${name}-chart`);
    let img = canvas.parentElement.querySelector('img.print-chart');
    let svg = null;
    try {
      svg = await chartSvg(name, w, h);
    } catch {
      svg = null; // the canvas is printed instead
    }
    if (!svg) {
      img?.remove();
      canvas.classList.remove('has-print-chart');
      continue;
    }
    if (!img) {
      img = el('img', { className: 'print-chart', alt: canvas.getAttribute('aria-label') ?? name });
      canvas.after(img);
    }
    // An image: an SVG shown this way runs no script, whatever text it holds.
    img.src = `data:image/svg+xml;charset=utf-8,${encodeURIComponent(svg)}`;
    canvas.classList.add('has-print-chart');
    waits.push(img.decode().catch(() => {}));
  }
  await Promise.all(waits);
}

/** Everything the report needs, ready (a promise). */
export async function preparePrint() {
  document.activeElement?.blur?.();
  markActiveInputs();
  fillHeader();
  fillSupports();
  await printCharts();
  document.body.dataset.printReady = String(Number(document.body.dataset.printReady ?? 0) + 1);
}

/** Under the example list: what the profile on screen is, when it is not the example the list names. */
function showProfileSource() {
  const name = state.profileName;
  const isExample = [...$('example').options].some((o) => o.value && o.value === name);
  const p = state.profile;
  $('profile-source').textContent = p.x_mm.length && !isExample
    ? `Profile on screen: ${name ?? 'edited profile'} (${p.x_mm.length} samples), not one of the examples.` : '';
}

export function init() {
  subscribe((changed) => {
    if (changed.has('profile') || changed.has('profileName')) showProfileSource();
  });
  $('print-report').addEventListener('click', async () => {
    const refusal = printRefusal();
    $('err-print').textContent = refusal;
    if (refusal) return;
    await preparePrint();
    window.print();
  });
  // The browser's own Print (Ctrl+P): the texts at once, the charts as fast as they come.
  window.addEventListener('beforeprint', () => {
    markActiveInputs();
    fillHeader();
    fillSupports();
    printCharts();
  });
}
