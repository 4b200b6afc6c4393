// The page's one door to the wasm module (src/wasm.rs via ../pkg/wheelrail.js):
// every call into it goes through here, so that a change of the wasm API
// touches this file only. The other modules speak plain JS: the page's inputs
// object (inputs.js), profiles { x_mm, r_mm }, the contact filter
// { contact_filter, filter_mm, wheel_radius_mm }, and the wrappers below; no
// wasm object leaves this module. Errors thrown by the module pass through
// unchanged (an Error with the field it concerns in `.field`; a panic is a
// WebAssembly.RuntimeError).
//
// Also imported by the fit worker (fit-worker.js), so nothing here touches the
// DOM when it loads.
import init, {
  version as wasmVersion, Calculator, ProfileView, parseProfileCsv as wasmParseProfileCsv,
  drawSweep as wasmDrawSweep, sweepSvg as wasmSweepSvg, customTrackParameters as wasmCustomTrackParameters,
  shippedCriteria as wasmShippedCriteria, fitCustomTrack as wasmFitCustomTrack,
} from '../pkg/wheelrail.js';
import { fetchText } from './util.js';

/** Loads and instantiates the wasm module (once per page or worker). */
export function load() {
  return init();
}

/** The model's version, e.g. "0.1.0". */
export function version() {
  return wasmVersion();
}

/**
 * The page's inputs object (see inputs.js: readInputs) as the wasm module
 * takes it. Today they are the same; this is the one place to change when the
 * module's "scenario" object replaces it.
 */
function toWasm(inputs) {
  return inputs;
}

/** The shipped acceptance criteria { bands, gradient_limits } (data/bands/). */
export function shippedCriteria() {
  return wasmShippedCriteria();
}

/** The custom-track parameters of the standard track `id`, in the page's units. */
export function customTrackParameters(id) {
  return wasmCustomTrackParameters(id);
}

/** Parses a profile CSV (x mm, r mm; `sign` "dip_positive" | "height_up") into plain arrays. */
export function parseProfileCsv(text, sign) {
  const p = wasmParseProfileCsv(text, { sign });
  return { x_mm: Array.from(p.x_mm), r_mm: Array.from(p.r_mm) };
}

/** Fits a custom track (receptance + vector fit; the fit worker's work): { coefficient_set_json, summary }. */
export function fitCustomTrack(parameters, options) {
  return wasmFitCustomTrack(parameters, options);
}

/** Draws a sweep (`kind` "speed" | "position") of max force `f` (kN) against `xs`, the static load marked. */
export function drawSweep(canvas, ratio, kind, xs, f, staticKn) {
  return wasmDrawSweep(canvas, ratio, kind, xs, f, staticKn);
}

/** The same sweep chart as SVG text of `w`×`h` CSS px. */
export function sweepSvg(w, h, kind, xs, f, staticKn) {
  return wasmSweepSvg(w, h, kind, xs, f, staticKn);
}

// ---------------------------------------------------------------- calculators
/** One fitted track's calculator (it builds the track's ODEs once and reuses them). */
class TrackCalculator {
  #calc;

  constructor(coefficientSetJson) {
    this.#calc = new Calculator(coefficientSetJson);
  }

  /** The track's id (e.g. "correa2012-table1") and name. */
  get trackId() { return this.#calc.trackId; }
  get trackName() { return this.#calc.trackName; }
  /** Sleeper spacing, m. */
  get bayM() { return this.#calc.bayM; }
  /** Whether the "common-pole" track ODE form applies (not for the paper's per-section fits). */
  get supportsCommonPole() { return this.#calc.supportsCommonPole; }

  /** One run with `inputs`: a RunOutput (free it when replaced). */
  simulate(inputs) {
    return new RunOutput(this.#calc.simulate(toWasm(inputs)));
  }

  /** Largest contact force (kN, a Float64Array) at each speed (km/h) / weld position (fraction of the bay). */
  sweepSpeeds(inputs, speeds) {
    return this.#calc.sweepSpeeds(toWasm(inputs), speeds);
  }

  sweepPositions(inputs, fractions) {
    return this.#calc.sweepPositions(toWasm(inputs), fractions);
  }

  /** The worst case over the bay at `positions` weld positions: the core's BaySweep as a plain object (kN). */
  baySweep(inputs, positions) {
    return this.#calc.baySweep(toWasm(inputs), positions);
  }

  /** Draws the fit view; returns { sections, freq_hz, lines } (for the status line and the table). */
  drawFitView(canvas, ratio) {
    return this.#calc.drawFitView(canvas, ratio);
  }

  fitViewSvg(w, h) {
    return this.#calc.fitViewSvg(w, h);
  }
}

/** One run's output: the series (plain copies), the summary, the force and displacement charts. */
class RunOutput {
  #out;

  constructor(out) {
    this.#out = out;
    this.series = {
      x_m: out.xM, force_kn: out.forceKn, wheel_mm: out.wheelMm, rail_mm: out.railMm,
      irregularity_mm: out.irregularityMm, irregularity_raw_mm: out.irregularityRawMm,
    };
  }

  /** The run's summary (max force, dynamic increment, contact losses, …) as a plain object. */
  get summary() { return this.#out.summary; }
  drawForce(canvas, ratio) { return this.#out.drawForce(canvas, ratio); }
  drawDisplacements(canvas, ratio) { return this.#out.drawDisplacements(canvas, ratio); }
  forceSvg(w, h) { return this.#out.forceSvg(w, h); }
  displacementsSvg(w, h) { return this.#out.displacementsSvg(w, h); }
  /** Releases the wasm memory of the output. */
  free() { this.#out.free(); }
}

const shipped = new Map(); // file → TrackCalculator
const custom = new Map(); // custom-track parameters (JSON text) → { calculator, fit }

/** The calculator of the shipped coefficient set `file` (data/fits/), loaded once. */
export async function shippedCalculator(file) {
  if (!shipped.has(file)) {
    shipped.set(file, new TrackCalculator(await fetchText(`../data/fits/${file}`)));
  }
  return shipped.get(file);
}

/** A custom track already fitted with `parameters`: { calculator, fit }, or undefined. */
export function customCalculator(parameters) {
  return custom.get(JSON.stringify(parameters));
}

/** The calculator of a custom track fitted with `parameters` (the fit's `fit` info kept with it). */
export function addCustomCalculator(parameters, coefficientSetJson, fit) {
  const entry = { calculator: new TrackCalculator(coefficientSetJson), fit };
  custom.set(JSON.stringify(parameters), entry);
  return entry;
}

// ---------------------------------------------------------------- profile view
/** A weld profile as the wheel sees it through a contact filter: assessed, drawn, exported. */
class ProfileChart {
  #view;

  constructor(profile, filter) {
    const rolling = filter.contact_filter === 'rolling_circle';
    this.#view = new ProfileView(profile.x_mm, profile.r_mm, filter.filter_mm,
      rolling ? filter.wheel_radius_mm : undefined);
  }

  /** The geometry assessment at `speedKmh` against `criteria` (later draws mark its figures). */
  assess(speedKmh, criteria) { return this.#view.assess(speedKmh, criteria); }
  /** Draws the chart (`highlight`: a sample to ring; `rLo`, `rHi`: a held r axis); returns the pixel mapping. */
  draw(canvas, ratio, highlight, rLo, rHi) { return this.#view.draw(canvas, ratio, highlight, rLo, rHi); }
  svg(w, h) { return this.#view.svg(w, h); }
  free() { this.#view.free(); }
}

/** A view of `profile` with the contact `filter` { contact_filter, filter_mm, wheel_radius_mm }; free it after use. */
export function profileChart(profile, filter) {
  return new ProfileChart(profile, filter);
}
