// Stretch fits kept across reloads: the track fitted over the stretch of the
// deviating supports (stretch-fit.js, seconds in the worker) is stored in
// this browser's IndexedDB under its stretch hash (the core's key: the
// track's coefficient set and the deviations' canonical text, with its
// version), so a reload or another tab with the same supports finds it.
//
// Bounded: at most MAX_ENTRIES fits and MAX_BYTES of coefficient text; the
// least recently used go first. An entry is trusted only if it is whole (its
// checksum), of this format and page version, and under its own hash (`valid`); the caller also refits
// when the core refuses the stored set. Anything else is deleted and fitted
// again. Without IndexedDB (private modes, some embeddings) every call
// resolves as a miss and the page fits as before.
import { version } from './calc.js';

const DB = 'wheelrail-fit-cache';
const STORE = 'stretch';
/** The entry's layout; a change makes every stored entry a miss. */
export const FORMAT = 1;
export const MAX_ENTRIES = 24;
export const MAX_BYTES = 16 * 1024 * 1024;

let opening = null;
/** The last "used" stamp given: stamps strictly increase, so the eviction order has no ties. */
let lastStamp = 0;
const stamp = () => (lastStamp = Math.max(Date.now(), lastStamp + 1));

function request(r) {
  return new Promise((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error);
  });
}

function open() {
  if (!opening) {
    opening = new Promise((resolve, reject) => {
      if (!globalThis.indexedDB) {
        reject(new Error('no IndexedDB'));
        return;
      }
      const r = indexedDB.open(DB, 1);
      r.onupgradeneeded = () => r.result.createObjectStore(STORE, { keyPath: 'hash' });
      r.onsuccess = () => resolve(r.result);
      r.onerror = () => reject(r.error);
      r.onblocked = () => reject(new Error('the fit cache is blocked by another tab'));
    });
    opening.catch(() => { opening = null; });
  }
  return opening;
}

async function withStore(mode, body) {
  const db = await open();
  const tx = db.transaction(STORE, mode);
  const done = new Promise((resolve, reject) => {
    tx.oncomplete = resolve;
    tx.onerror = () => reject(tx.error);
    tx.onabort = () => reject(tx.error ?? new Error('aborted'));
  });
  done.catch(() => {}); // awaited below; a body that throws first must not leave it unhandled
  const out = await body(tx.objectStore(STORE));
  await done;
  return out;
}

/** FNV-1a (32 bits) of a text's UTF-16 code units: a stored set altered or cut is not trusted. */
export function checksum(text) {
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) {
    h ^= text.charCodeAt(i);
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  return h;
}

/** Whether a stored record is a whole entry of this format and page version, for `hash`. */
export function valid(entry, hash) {
  return Boolean(entry) && typeof entry === 'object' && entry.format === FORMAT && entry.version === version() &&
    entry.hash === hash && typeof entry.json === 'string' && entry.json.length === entry.bytes &&
    entry.check === checksum(entry.json) &&
    Number.isFinite(entry.bays_each_side) && Number.isFinite(entry.end_change) && Number.isFinite(entry.fit_ms);
}

/**
 * The stored fit under `hash` ({ json, bays_each_side, end_change, fit_ms, saved }), or null:
 * none, or an entry not to be trusted (then deleted). Marks it used (the eviction order).
 */
export async function lookup(hash) {
  try {
    return await withStore('readwrite', async (store) => {
      const entry = await request(store.get(hash));
      if (!entry) return null;
      if (!valid(entry, hash)) {
        store.delete(hash);
        return null;
      }
      store.put({ ...entry, used: stamp() });
      return entry;
    });
  } catch {
    return null;
  }
}

/** Forgets the entry under `hash` (the core refused its coefficient set). */
export async function forget(hash) {
  try {
    await withStore('readwrite', (store) => request(store.delete(hash)));
  } catch {
    // Nothing stored, nothing to forget.
  }
}

/** Stores a fit made in the worker (the core's StretchFit: coefficient_set_json, bays_each_side, end_change), then evicts beyond the bounds. */
export async function store(hash, stretch, fitMs) {
  const json = stretch.coefficient_set_json;
  const now = stamp();
  const entry = { hash, format: FORMAT, version: version(), json, bytes: json.length, check: checksum(json),
    bays_each_side: stretch.bays_each_side, end_change: stretch.end_change, fit_ms: fitMs, saved: now, used: now };
  if (entry.bytes > MAX_BYTES) return;
  try {
    await withStore('readwrite', async (s) => {
      s.put(entry);
      const all = await request(s.getAll());
      all.sort((a, b) => (b.used ?? 0) - (a.used ?? 0)); // most recently used first
      let bytes = 0;
      all.forEach((e, i) => {
        bytes += typeof e.bytes === 'number' ? e.bytes : MAX_BYTES;
        if (i >= MAX_ENTRIES || bytes > MAX_BYTES) s.delete(e.hash);
      });
    });
  } catch {
    // Not stored: the next reload fits again.
  }
}

/** What is stored: { count, bytes } (zeros without IndexedDB). */
export async function size() {
  try {
    return await withStore('readonly', async (s) => {
      const all = await request(s.getAll());
      return { count: all.length, bytes: all.reduce((n, e) => n + (Number(e.bytes) || 0), 0) };
    });
  } catch {
    return { count: 0, bytes: 0 };
  }
}

/** Deletes every stored fit. */
export async function clear() {
  await withStore('readwrite', (s) => request(s.clear()));
}
