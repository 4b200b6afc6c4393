// Small helpers shared by the page's modules: element lookup and creation
// (never from HTML text), fetching text, the counters the
// e2e test waits on. Nothing here touches the DOM when the module loads, so
// the fit worker can import calc.js (which imports this) too.

/** `?embed=1` (and the <wheelrail-calculator> element): no page chrome, no localStorage (the embedding page's attributes are the inputs). */
export const EMBED = new URLSearchParams(location.search).get('embed') === '1';

export const $ = (id) => document.getElementById(id);

/**
 * A new `tag` element. `props` are set as properties (`textContent`, `value`,
 * `type`, …; `type` first if given), except names with a dash (`aria-label`,
 * `data-path`), set as attributes; `children` (nodes or strings) are appended.
 * No HTML is parsed: text from data stays text.
 */
export function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k.includes('-')) e.setAttribute(k, String(v));
    else e[k] = v;
  }
  e.append(...children);
  return e;
}

export async function fetchText(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
  return res.text();
}

/** Counts an event in `<body data-name>` (the e2e test waits on these). */
export function bump(name) {
  document.body.dataset[name] = String(Number(document.body.dataset[name] ?? 0) + 1);
}

export function cloneProfile(p) {
  return { x_mm: p.x_mm.slice(), r_mm: p.r_mm.slice() };
}
