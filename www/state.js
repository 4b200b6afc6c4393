// The page's one state owner. It holds what the page knows besides the form
// fields (which live in the DOM and are read by inputs.js): the weld profile
// being edited and its undo/redo history, the selected point and a drag in
// progress, the acceptance criteria, the track's calculator and the last
// results. Other modules read `state` (read-only: assigning to it throws) and
// change it only through `set`/`update`, which tell the subscribers which
// keys changed. Values are replaced, never mutated in place.
//
// Who listens (each module subscribes in its own init()):
//   run.js            profile, criteria, calc, pins → re-simulate (debounced for a live edit)
//   compare.js        pins, lastOut → the side-by-side table
//   profile-editor.js profile → the (x, r) table; undo, redo → the Undo/Redo buttons
//   assessment.js     criteria → the criteria editor
//   charts.js         calc → the fit view
//   inputs.js         calc → the track ODE form choices
//   run.js            deviations, stretchFit (a fit done) → re-simulate
//   supports.js       deviations, lastOut → the "Track supports" list
//
// A change may carry `meta` for the subscribers:
//   { live: true }    an edit in progress (a drag, typing in a field): the
//                     re-run is debounced, and views that would disturb the
//                     edit (the table, the criteria editor) are not rebuilt;
//   { restore: true } a fresh start from a saved state or a link: no re-run
//                     of its own (the track selection that follows runs).

const data = {
  /** The weld profile being edited: x mm increasing, r mm (dip positive). */
  profile: { x_mm: [], r_mm: [] },
  /** What the profile is (an example's file name, "pasted profile", …): the scenario's weld name. */
  profileName: null,
  /** Earlier profiles (undo) and undone ones (redo), oldest first. */
  undo: [],
  redo: [],
  /** Index of the profile point selected for keyboard moves (or null). */
  selected: null,
  /** A drag of a profile point in progress (or null): see profile-editor.js. */
  drag: null,
  /** Acceptance criteria { bands, gradient_limits } (editable; shipped by default). */
  criteria: null,
  /** The selected track's calculator (calc.js), or null. */
  calc: null,
  /** The profile chart's pixel ↔ data mapping, from its last draw. */
  profileMapping: null,
  /** The last geometry assessment, or the error that prevented it. */
  assessment: null,
  assessmentError: null,
  /** The last run: its series (copied out of wasm), its scenario, the output (kept for the SVG export). */
  series: null,
  seriesScenario: null,
  lastOut: null,
  /** The last speed/position sweep and bay sweep. */
  lastSweep: null,
  lastBay: null,
  /** Pinned runs to compare (compare.js), at most four. */
  pins: [],
  /** Runs so far and the last one's time, ms. */
  runs: 0,
  lastMs: NaN,
  /**
   * The sleepers whose support differs from the track's: the scenario's
   * `deviations.supports` ([{ relative_sleeper, preset | …_factor | absolute values }]), empty = every bay the same.
   */
  deviations: [],
  /** The worker's fit over the stretch of the deviations: one running (its hash), the last one's time (ms), fits made. */
  stretchFit: { running: null, ms: NaN, fits: 0, lastHash: null },
  /** The custom-track fit: one running, and the last one's worker time (ms) and error summary. */
  fit: { running: false, ms: NaN, summary: null },
};

const readOnly = () => {
  throw new TypeError('state is read-only: change it with set() or update() from state.js');
};

/** The state, read-only. */
export const state = new Proxy(data, { set: readOnly, deleteProperty: readOnly, defineProperty: readOnly });

const subscribers = new Set();

/** Calls `fn(changed, meta)` after every change (`changed`: a Set of keys); returns the unsubscribe function. */
export function subscribe(fn) {
  subscribers.add(fn);
  return () => subscribers.delete(fn);
}

/** Sets the keys of `patch` and notifies the subscribers (for every key given, changed in value or not). */
export function set(patch, meta = {}) {
  for (const k of Object.keys(patch)) {
    if (!(k in data)) throw new TypeError(`state has no key ${k}`);
  }
  Object.assign(data, patch);
  const changed = new Set(Object.keys(patch));
  for (const fn of subscribers) fn(changed, meta);
}

/** Replaces `key` by `fn(its current value)`: `update('fit', (f) => ({ ...f, running: false }))`. */
export function update(key, fn, meta = {}) {
  set({ [key]: fn(data[key]) }, meta);
}
