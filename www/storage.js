// The page's memory: the form fields, the profile and the criteria saved to
// localStorage after each run and restored on load, and the permalink (the
// same in the URL fragment). An embedded page (?embed=1) stores nothing: its
// inputs are the embedding element's attributes, in the fragment.
import { $, EMBED } from './util.js';
import { state, set } from './state.js';

const STORAGE_KEY = 'wheelrail.calculator.v1';
const form = $('inputs');

export function save() {
  if (EMBED) return;
  const fields = {};
  for (const el of form.elements) {
    if (!el.id) continue;
    fields[el.id] = el.type === 'checkbox' ? el.checked : el.value;
  }
  const sign = document.querySelector('input[name=csv-sign]:checked')?.value;
  try {
    localStorage.setItem(STORAGE_KEY, JSON.stringify({ fields, sign, profile: state.profile, criteria: state.criteria }));
  } catch {
    // Storage full or disabled: the page still works, it just forgets.
  }
}

/** The form fields and the profile as a URL fragment ("#v1&speed_kmh=80&…&profile=x:r,x:r"). */
export function permalink() {
  const q = new URLSearchParams();
  q.set('v', '1');
  for (const el of form.elements) {
    if (!el.id) continue;
    q.set(el.id, el.type === 'checkbox' ? (el.checked ? '1' : '0') : el.value);
  }
  q.set('profile', state.profile.x_mm.map((x, k) => `${x}:${+state.profile.r_mm[k].toPrecision(8)}`).join(','));
  return `${location.origin}${location.pathname}#${q.toString()}`;
}

/** A saved state from the URL fragment (see permalink), or null. */
function fromHash() {
  if (!location.hash.startsWith('#')) return null;
  const q = new URLSearchParams(location.hash.slice(1));
  if (q.get('v') !== '1') return null;
  const fields = {};
  for (const [k, v] of q) {
    if (k === 'v' || k === 'profile') continue;
    const el = form.elements.namedItem(k);
    fields[k] = el?.type === 'checkbox' ? v === '1' : v;
  }
  // profile_url: a CSV (x mm, r mm) to fetch, e.g. from <wheelrail-calculator profile-src>.
  if (q.has('profile_url')) return { fields, profileUrl: q.get('profile_url'), sign: q.get('sign') };
  if (!q.has('profile')) return { fields };
  const x_mm = [];
  const r_mm = [];
  for (const pair of q.get('profile').split(',').filter(Boolean)) {
    const [x, r] = pair.split(':').map(Number);
    x_mm.push(x);
    r_mm.push(r);
  }
  return { fields, profile: { x_mm, r_mm } };
}

/**
 * Restores the inputs from the URL fragment or localStorage (a fresh start:
 * no re-run of its own). Returns { hadProfile, profileUrl, profileSign }:
 * whether a profile came with them, or the URL of a CSV profile to load.
 */
export function restore() {
  const none = { hadProfile: false, profileUrl: null, profileSign: null };
  let saved = fromHash();
  if (saved && !EMBED) {
    // Applied once: from now on the page's own state (localStorage) is what a
    // reload restores, so later edits are not undone by a stale link. (An
    // embedded page keeps it: its inputs are the element's attributes.)
    history.replaceState(null, '', `${location.pathname}${location.search}`);
  } else if (!saved && !EMBED) {
    try {
      saved = JSON.parse(localStorage.getItem(STORAGE_KEY) ?? 'null');
    } catch {
      saved = null;
    }
  }
  if (!saved || typeof saved !== 'object') return none;
  for (const [id, value] of Object.entries(saved.fields ?? {})) {
    const el = form.elements.namedItem(id);
    if (!el || el instanceof RadioNodeList) continue;
    if (el.type === 'checkbox') el.checked = Boolean(value);
    else if (el.tagName === 'SELECT') {
      if ([...el.options].some((o) => o.value === value)) el.value = value;
    } else el.value = String(value);
  }
  const radio = document.querySelector(`input[name=csv-sign][value="${saved.sign}"]`);
  if (radio) radio.checked = true;
  if (saved.criteria && typeof saved.criteria === 'object') set({ criteria: saved.criteria }, { restore: true });
  const start = { hadProfile: false, profileUrl: saved.profileUrl ?? null, profileSign: saved.sign ?? null };
  if (start.profileUrl) return { ...start, hadProfile: true };
  const p = saved.profile;
  if (p && Array.isArray(p.x_mm) && Array.isArray(p.r_mm) && p.x_mm.length === p.r_mm.length) {
    set({ profile: { x_mm: p.x_mm.map(Number), r_mm: p.r_mm.map(Number) } }, { restore: true });
    return { ...start, hadProfile: true };
  }
  return start;
}

export function init() {
  $('make-link').addEventListener('click', () => {
    const link = permalink();
    $('permalink').value = link;
    $('permalink').select();
  });
}
