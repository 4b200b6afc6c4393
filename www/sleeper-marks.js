// Where the sleepers are in the last run, and which sleeper mark (S) of the
// force or displacement chart a click is on: the way into a sleeper's
// support from the charts (supports.js wires the clicks).
import { state } from './state.js';
import { charts, runMappings } from './charts.js';

/** How near a click must be to a sleeper mark, CSS px. */
const HIT_CSS_PX = 24;

// ---------------------------------------------------------------- where the sleepers are
/** The last run's reference sleeper (x, m) and spacing L (m), or null before a run. */
function sleeperFrame() {
  const out = state.lastOut;
  const l = state.calc?.bayM;
  const ref = out?.layout?.reference_sleeper_x_m;
  return Number.isFinite(ref) && l > 0 ? { ref, l } : null;
}

/** Position (m) of relative sleeper `n` in the last run's coordinates, or NaN. */
export function sleeperX(n) {
  const f = sleeperFrame();
  return f ? Math.round((f.ref + n * f.l) * 1e6) / 1e6 : NaN;
}

/**
 * The relative sleeper under a click at `clientX` on chart `name`
 * ("force" | "displacement"): round((x − x_ref)/L), when the click is within
 * HIT_CSS_PX of that sleeper's mark; null elsewhere.
 */
export function sleeperAtClick(name, clientX) {
  const m = runMappings[name];
  const f = sleeperFrame();
  const canvas = charts[name];
  if (!m || !f) return null;
  const rect = canvas.getBoundingClientRect();
  if (!(rect.width > 0)) return null;
  const ratio = canvas.width / rect.width; // device px per CSS px
  const px = (clientX - rect.left) * ratio;
  const span = m.right_px - m.left_px;
  if (!(span > 0) || px < m.left_px - HIT_CSS_PX * ratio || px > m.right_px + HIT_CSS_PX * ratio) return null;
  const x = m.x_left + ((px - m.left_px) / span) * (m.x_right - m.x_left);
  const n = Math.round((x - f.ref) / f.l);
  const sx = f.ref + n * f.l;
  if (sx < Math.min(m.x_left, m.x_right) || sx > Math.max(m.x_left, m.x_right)) return null;
  const offCss = (Math.abs(sx - x) / Math.abs(m.x_right - m.x_left)) * span / ratio;
  return offCss <= HIT_CSS_PX ? n : null;
}
