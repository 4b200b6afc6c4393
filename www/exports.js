// Downloads: the last run's series and the edited profile as CSV, and the
// `download` helper the chart exports use too.
import { $ } from './util.js';
import { state } from './state.js';
import { version } from './calc.js';

/** Saves `data` (a Blob, or text of MIME type `type`) as the file `name`. */
export function download(name, data, type = 'text/csv') {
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

export function init() {
  $('export-series').addEventListener('click', () => { if (state.series) download('wheelrail-series.csv', seriesCsv()); });
  $('export-profile').addEventListener('click', () => download('wheelrail-weld-profile.csv', profileCsv()));
}
