// Fits a custom track off the main thread: its own wasm module — the
// worker's build, `pkg-worker/`, the only one that carries the receptance
// and fitting code — computes the receptances and the vector fit, which
// take about a second, while the page stays responsive. The page terminates
// this worker to cancel a fit that an edit has made stale.
import init, { fitCustomTrack } from '../pkg-worker/wheelrail.js';

const ready = init();

self.onmessage = async ({ data }) => {
  await ready;
  const t0 = performance.now();
  try {
    const out = fitCustomTrack(data.parameters, data.options);
    self.postMessage({ id: data.id, ok: true, json: out.coefficient_set_json, summary: out.summary,
      ms: performance.now() - t0 });
  } catch (err) {
    // A panic (RuntimeError) is a bug: say so rather than blame a field.
    const bug = err instanceof WebAssembly.RuntimeError;
    self.postMessage({ id: data.id, ok: false, field: bug ? 'custom_track' : err.field,
      message: bug ? `internal error in the custom-track fit (please report): ${err.message}` : err.message });
  }
};
