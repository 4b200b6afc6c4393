// On a narrow screen (style.css, below 700 px) the figures and the force
// chart come before the inputs; this module keeps the two things CSS cannot:
// - the verdict tile beside the figures (a copy of the assessment panel's
//   verdict, shown on narrow screens only);
// - a compact summary fixed at the top of the screen once the tiles have
//   scrolled away (the largest force and, for a vehicle, its wheel, the verdict, "out of date" when the
//   results no longer match the inputs), so the answer stays in sight while
//   the inputs and the profile are edited further down.
// Both copy text (textContent) from the elements the run fills; neither is
// announced again (the tiles are the live region; the bar is aria-hidden).
import { $ } from './util.js';

/** The tile's main figure: its text before the small sub-line ("123.4 kN"). */
function mainText(tile) {
  const first = tile.firstChild;
  return (first?.nodeType === Node.TEXT_NODE ? first.textContent : tile.textContent).trim() || '—';
}

function copy() {
  const force = mainText($('sum-max-force'));
  const verdict = $('assess-verdict');
  const v = verdict.textContent.trim();
  const kind = verdict.classList.contains('pass') ? 'pass' : verdict.classList.contains('fail') ? 'fail' : '';
  const tile = $('sum-verdict');
  tile.textContent = v || '—';
  tile.className = `v ${kind}`.trim();
  $('bar-force').textContent = force;
  // A vehicle's: which wheel (run.js puts it on the tile).
  const wheel = $('sum-max-force').dataset.wheel ?? '';
  $('bar-wheel').textContent = wheel;
  $('bar-wheel').hidden = !wheel;
  const bv = $('bar-verdict');
  bv.textContent = v;
  bv.className = `verdict ${kind}`.trim();
  bv.hidden = !v;
  const stale = (document.body.dataset.stale ?? '').split(' ').includes('results');
  $('bar-stale').hidden = !stale;
  $('sticky-summary').classList.toggle('stale-bar', stale);
}

export function init() {
  const bar = $('sticky-summary');
  const watch = new MutationObserver(copy);
  for (const id of ['sum-max-force', 'assess-verdict']) {
    watch.observe($(id), { childList: true, characterData: true, subtree: true, attributes: true, attributeFilter: ['class', 'data-wheel'] });
  }
  watch.observe(document.body, { attributes: true, attributeFilter: ['data-stale'] });
  copy();
  // The bar once the tiles are above the top of the screen (CSS shows it on narrow screens only).
  new IntersectionObserver(([entry]) => {
    const above = !entry.isIntersecting && entry.boundingClientRect.bottom < 0;
    bar.hidden = !above;
    document.body.classList.toggle('bar-on', above);
  }).observe($('summary'));
}
