// Downloads: the last run's series and the edited profile as CSV, and the
// `download` helper the chart exports use too.
import { $ } from './util.js';
import { state } from './state.js';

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

/** The last result's series as the CSV every wheelrail front end writes (the core's: the scenario in its comments). */
function seriesCsv() {
  return state.lastOut.seriesCsv(state.seriesScenario);
}

function profileCsv() {
  const { x_mm, r_mm } = state.profile;
  const rows = x_mm.map((x, k) => `${x},${r_mm[k]}`);
  return `# weld profile edited in the wheelrail browser calculator; r positive = dip\nx_mm,r_mm\n${rows.join('\n')}\n`;
}

export function init() {
  $('export-series').addEventListener('click', () => { if (state.lastOut) download('wheelrail-series.csv', seriesCsv()); });
  $('export-profile').addEventListener('click', () => download('wheelrail-weld-profile.csv', profileCsv()));
}
