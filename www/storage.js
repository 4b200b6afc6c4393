// The page's memory: the scenario on screen (the core's versioned document:
// inputs, profile, criteria) saved to localStorage after each run and
// restored on load, and the same document in the link ("#scenario=…",
// base64url of its JSON). Earlier links ("#v=1&speed_kmh=80&…&profile=x:r,…")
// and earlier saved records still open: the core reads them into a scenario.
// An embedded page (?embed=1) stores nothing: its inputs are the embedding
// element's attributes, in the fragment.
import { $, EMBED } from './util.js';
import { set } from './state.js';
import { applyScenario, readScenario } from './inputs.js';
import { parseScenario, scenarioFromLegacy, scenarioJson } from './calc.js';

const STORAGE_KEY = 'wheelrail.calculator.v2';
/** The record of earlier versions of the page ({ fields, sign, profile, criteria }). */
const LEGACY_STORAGE_KEY = 'wheelrail.calculator.v1';

/** The checked sign of the CSV paste box. */
const csvSign = () => document.querySelector('input[name=csv-sign]:checked')?.value;

/** Saves `scenario` (the one just run) with the page's own choices (the example list, the paste sign). */
export function save(scenario) {
  if (EMBED) return;
  try {
    localStorage.setItem(STORAGE_KEY, JSON.stringify({ scenario, example: $('example').value, sign: csvSign() }));
  } catch {
    // Storage full or disabled: the page still works, it just forgets.
  }
}

/** UTF-8 text as base64url (no padding). */
function toBase64Url(text) {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(bin).replaceAll('+', '-').replaceAll('/', '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  const bin = atob(text.replaceAll('-', '+').replaceAll('_', '/'));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}

/** The link to the case on screen: the scenario document in the fragment. */
export function permalink(scenario) {
  return `${location.origin}${location.pathname}#scenario=${toBase64Url(scenarioJson(scenario))}`;
}

/**
 * What the URL fragment carries, or null: { scenario } from a link, or, from
 * an earlier link or the embedding element, the scenario its fields describe
 * and a profile_url to fetch.
 */
async function fromHash() {
  if (!location.hash.startsWith('#')) return null;
  const q = new URLSearchParams(location.hash.slice(1));
  if (q.has('scenario')) return { scenario: parseScenario(fromBase64Url(q.get('scenario'))) };
  if (q.get('v') !== '1') return null;
  const fields = {};
  for (const [k, v] of q) {
    if (!['v', 'profile', 'profile_url', 'sign'].includes(k)) fields[k] = v;
  }
  return {
    scenario: await scenarioFromLegacy({ fields, profile_text: q.get('profile') }),
    example: q.get('example'),
    // A CSV (x mm, r mm) to fetch, e.g. from <wheelrail-calculator profile-src>.
    profileUrl: q.get('profile_url'),
    profileSign: q.get('sign'),
  };
}

/** What localStorage holds, or null: this page's record, or an earlier page's read by the core. */
async function fromStorage() {
  try {
    const saved = JSON.parse(localStorage.getItem(STORAGE_KEY) ?? 'null');
    if (saved?.scenario) {
      return { scenario: parseScenario(JSON.stringify(saved.scenario)), example: saved.example, sign: saved.sign };
    }
    const old = JSON.parse(localStorage.getItem(LEGACY_STORAGE_KEY) ?? 'null');
    if (old && typeof old === 'object') {
      return {
        scenario: await scenarioFromLegacy({ fields: old.fields ?? {}, profile: old.profile ?? null, criteria: old.criteria ?? null }),
        example: old.fields?.example,
        sign: old.sign,
      };
    }
  } catch (err) {
    if (err instanceof WebAssembly.RuntimeError) throw err;
    // An unreadable record: start afresh (the page then saves a new one).
  }
  return null;
}

/**
 * Restores the case from the URL fragment or localStorage (a fresh start:
 * no re-run of its own). Returns { hadProfile, profileUrl, profileSign }:
 * whether a profile came with it, or the URL of a CSV profile to load.
 */
export async function restore() {
  const none = { hadProfile: false, profileUrl: null, profileSign: null };
  let saved = null;
  try {
    saved = await fromHash();
  } catch (err) {
    if (err instanceof WebAssembly.RuntimeError) throw err;
    $('err-general').textContent = `The link could not be read: ${err.message}`;
  }
  if (saved && !EMBED) {
    // Applied once: from now on the page's own state (localStorage) is what a
    // reload restores, so later edits are not undone by a stale link. (An
    // embedded page keeps it: its inputs are the element's attributes.)
    history.replaceState(null, '', `${location.pathname}${location.search}`);
  } else if (!saved && !EMBED) {
    saved = await fromStorage();
  }
  if (!saved) return none;
  const s = saved.scenario;
  applyScenario(s);
  const example = saved.example ?? s.weld?.name;
  if (example != null && [...$('example').options].some((o) => o.value === example)) $('example').value = example;
  for (const radio of document.querySelectorAll('input[name=csv-sign]')) {
    if (radio.value === saved.sign) radio.checked = true;
  }
  const criteria = s.assessment?.criteria;
  if (criteria && typeof criteria === 'object') set({ criteria }, { restore: true });
  const start = { hadProfile: false, profileUrl: saved.profileUrl ?? null, profileSign: saved.profileSign ?? null };
  if (start.profileUrl) return { ...start, hadProfile: true };
  if (s.weld?.x_mm?.length) {
    set({ profile: { x_mm: Array.from(s.weld.x_mm), r_mm: Array.from(s.weld.r_mm) }, profileName: s.weld.name ?? null },
      { restore: true });
    return { ...start, hadProfile: true };
  }
  return start;
}

let linked = null;

/** After a change of the inputs: a link made for other inputs is cleared (it would not open what is on screen). */
export function clearOutdatedLink(scenario) {
  if (linked !== null && JSON.stringify(scenario) !== linked) {
    linked = null;
    $('permalink').value = '';
  }
}

export function init() {
  $('make-link').addEventListener('click', () => {
    const scenario = readScenario();
    const link = permalink(scenario);
    linked = JSON.stringify(scenario);
    $('permalink').value = link;
    $('permalink').select();
  });
}
