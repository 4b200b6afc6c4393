// The page's one door to the wasm module (src/wasm.rs via ../pkg/wheelrail.js):
// every call into it goes through here, so that a change of the wasm API
// touches this file only. The other modules speak plain JS: the scenario
// (the core's versioned document of a case, built by inputs.js), profiles
// { x_mm, r_mm }, and the wrappers below; no wasm object leaves this module.
// Errors thrown by the module pass through unchanged (an Error with the
// scenario field it concerns in `.field`, its message in the field's units;
// a panic is a WebAssembly.RuntimeError).
//
// The page's module carries no fitting code; the fit worker (fit-worker.js)
// loads its own build with it (`pkg-worker/`) through fit.js.
import init, {
  version as wasmVersion, Calculator, ProfileView, parseProfileCsv as wasmParseProfileCsv,
  drawSweep as wasmDrawSweep, sweepSvg as wasmSweepSvg, customTrackParameters as wasmCustomTrackParameters,
  shippedCriteria as wasmShippedCriteria, defaultScenario as wasmDefaultScenario,
  parseScenario as wasmParseScenario, scenarioJson as wasmScenarioJson,
  scenarioFromLegacy as wasmScenarioFromLegacy, coefficientSetName as wasmCoefficientSetName,
} from '../pkg/wheelrail.js';
import { fetchText } from './util.js';

/** Loads and instantiates the wasm module (once per page). */
export function load() {
  return init();
}

/** The model's version, e.g. "0.1.0". */
export function version() {
  return wasmVersion();
}

/** The core's documented default scenario (the paper's weld case without a weld). */
export function defaultScenario() {
  return wasmDefaultScenario();
}

/** A scenario document (JSON text) read and checked for its schema version; throws naming the field. */
export function parseScenario(text) {
  return wasmParseScenario(text);
}

/** A scenario as its JSON document. */
export function scenarioJson(scenario) {
  return wasmScenarioJson(scenario);
}

/** The scenario of the page's earlier saved state ({ fields, profile, profile_text, criteria }: old links, old storage). */
export function scenarioFromLegacy(saved) {
  return wasmScenarioFromLegacy(saved);
}

/** The shipped coefficient set a scenario runs on (the paper's path may take `<track>-canonical`), or null for a custom track. */
export function coefficientSetName(scenario) {
  return wasmCoefficientSetName(scenario) ?? null;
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

  /** The scenario with every default filled in for this set (e.g. the weld's position in the bay). */
  resolved(scenario) {
    return this.#calc.resolved(scenario);
  }

  /** One run of `scenario`: a RunOutput (free it when replaced). */
  run(scenario) {
    return new RunOutput(this.#calc.run(scenario));
  }

  /** Largest contact force (kN, a Float64Array) at each speed (km/h) / weld position (fraction of the bay). */
  sweepSpeeds(scenario, speeds) {
    return this.#calc.sweepSpeeds(scenario, speeds);
  }

  sweepPositions(scenario, fractions) {
    return this.#calc.sweepPositions(scenario, fractions);
  }

  /** The worst case over the bay at `positions` weld positions: the core's BaySweep as a plain object (kN). */
  baySweep(scenario, positions) {
    return this.#calc.baySweep(scenario, positions);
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
      x_m: out.xM, t_s: out.tS, force_kn: out.forceKn, wheel_mm: out.wheelMm, rail_mm: out.railMm,
      irregularity_mm: out.irregularityMm, irregularity_raw_mm: out.irregularityRawMm,
    };
    this.summary = out.summary;
    this.assessment = out.assessment;
  }

  /** The series as the CSV every front end writes (the core's column order, the scenario in its comments). */
  seriesCsv(scenario) { return this.#out.seriesCsv(scenario); }
  drawForce(canvas, ratio) { return this.#out.drawForce(canvas, ratio); }
  drawDisplacements(canvas, ratio) { return this.#out.drawDisplacements(canvas, ratio); }
  forceSvg(w, h) { return this.#out.forceSvg(w, h); }
  displacementsSvg(w, h) { return this.#out.displacementsSvg(w, h); }
  /** Releases the wasm memory of the output. */
  free() { this.#out.free(); }
}

const shipped = new Map(); // set name → TrackCalculator
const custom = new Map(); // custom-track parameters (JSON text) → { calculator, fit }

/** The calculator of the shipped coefficient set `name` (data/fits/<name>.json), loaded once. */
export async function shippedCalculator(name) {
  if (!shipped.has(name)) {
    shipped.set(name, new TrackCalculator(await fetchText(`../data/fits/${name}.json`)));
  }
  return shipped.get(name);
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

  constructor(profile, contactFilter) {
    this.#view = new ProfileView({ x_mm: profile.x_mm, r_mm: profile.r_mm }, contactFilter);
  }

  /** The geometry assessment as a run of `scenario` makes it (its speed, criteria); later draws mark its figures. */
  assess(scenario) { return this.#view.assess(scenario); }
  /** Draws the chart (`highlight`: a sample to ring; `rLo`, `rHi`: a held r axis); returns the pixel mapping. */
  draw(canvas, ratio, highlight, rLo, rHi) { return this.#view.draw(canvas, ratio, highlight, rLo, rHi); }
  svg(w, h) { return this.#view.svg(w, h); }
  free() { this.#view.free(); }
}

/** A view of `profile` through a scenario's `contact_filter` ({ kind, length_mm | radius_mm }); free it after use. */
export function profileChart(profile, contactFilter) {
  return new ProfileChart(profile, contactFilter);
}
