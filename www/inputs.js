// The form: read into the page's inputs object (which calc.js hands to the
// wasm module), and field errors shown next to the fields they concern.
import { $, fmt } from './util.js';
import { state, subscribe } from './state.js';

const NUMBER_FIELDS = ['speed_kmh', 'wheel_load_kn', 'unsprung_mass_kg', 'hertz_gn_per_m15',
  'weld_position_fraction_of_bay', 'filter_mm', 'wheel_radius_mm', 'flat_depth_mm', 'flat_length_mm'];
const FIELD_UNITS = { speed_kmh: 'km/h', wheel_load_kn: 'kN', unsprung_mass_kg: 'kg',
  hertz_gn_per_m15: 'GN/m^1.5', weld_position_fraction_of_bay: 'fraction of the bay',
  filter_mm: 'mm', wheel_radius_mm: 'mm', flat_depth_mm: 'mm', flat_length_mm: 'mm' };

// ---------------------------------------------------------------- errors
export function clearErrors() {
  for (const el of document.querySelectorAll('.field-error')) el.textContent = '';
  for (const el of document.querySelectorAll('.invalid')) el.classList.remove('invalid');
}

/** Shows `message` next to the field it concerns (`field` as named by the wasm module). */
export function showError(field, message) {
  const base = String(field ?? '').split(/[.[]/)[0];
  const alias = { flat_depth_mm: 'flat', flat_length_mm: 'flat', csv_options: 'csv', chart: 'general', inputs: 'general',
    speeds_kmh: 'sweep', fractions: 'sweep', kind: 'sweep' };
  const key = alias[base] ?? base;
  const slot = $(`err-${key}`) ?? $('err-general');
  slot.textContent = slot.textContent ? `${slot.textContent}\n${message}` : message;
  const input = $(base) ?? $(key);
  if (input && input !== slot) input.classList.add('invalid');
}

/** Reports a thrown error: a panic (RuntimeError) is a bug and propagates. */
export function report(err, fallbackField) {
  if (err instanceof WebAssembly.RuntimeError) throw err;
  showError(err.field ?? fallbackField, err.message ?? String(err));
}

// ---------------------------------------------------------------- reading
/**
 * Reads the form into the page's inputs object (the weld is the profile being
 * edited); an empty field that is needed is reported here, and then null is
 * returned.
 */
export function readInputs() {
  const v = {};
  let ok = true;
  for (const id of NUMBER_FIELDS) {
    const el = $(id);
    v[id] = el.valueAsNumber;
    const rolling = $('contact_filter').value === 'rolling_circle';
    const needed = id.startsWith('flat_') ? $('flat_on').checked
      : id === 'wheel_radius_mm' ? rolling : id === 'filter_mm' ? !rolling : true;
    if (needed && !Number.isFinite(v[id])) {
      showError(id === 'flat_depth_mm' || id === 'flat_length_mm' ? 'flat' : id,
        `${id}: enter a number (${FIELD_UNITS[id]})`);
      el.classList.add('invalid');
      ok = false;
    }
  }
  const inputs = {
    speed_kmh: v.speed_kmh,
    wheel_load_kn: v.wheel_load_kn,
    unsprung_mass_kg: v.unsprung_mass_kg,
    hertz_gn_per_m15: v.hertz_gn_per_m15,
    weld: state.profile.x_mm.length ? state.profile : null,
    weld_position_fraction_of_bay: v.weld_position_fraction_of_bay,
    filter_mm: v.filter_mm,
    contact_filter: $('contact_filter').value,
    wheel_radius_mm: v.wheel_radius_mm,
    flat: $('flat_on').checked ? { depth_mm: v.flat_depth_mm, length_mm: v.flat_length_mm } : null,
    track_path: $('track_path').value,
  };
  return ok ? inputs : null;
}

/** The form's contact filter, for the profile view (an empty length = none; the radius only for the rolling circle). */
export function readContactFilter() {
  return {
    contact_filter: $('contact_filter').value,
    filter_mm: $('filter_mm').valueAsNumber || 0,
    wheel_radius_mm: $('wheel_radius_mm').valueAsNumber,
  };
}

/** The form's speed, km/h (NaN if empty). */
export function readSpeedKmh() {
  return $('speed_kmh').valueAsNumber;
}

/** The hint under the weld position: where that is in mm, in a bay of `bayM` m. */
export function showPositionHint(bayM) {
  const f = $('weld_position_fraction_of_bay').valueAsNumber;
  $('position-hint').textContent = Number.isFinite(f) && bayM
    ? `= ${fmt(f * bayM * 1000, 0)} mm after a sleeper, ${fmt((1 - f) * bayM * 1000, 0)} mm before the next (bay ${fmt(bayM * 1000, 0)} mm)`
    : '';
}

export function init() {
  // The paper's RFP–GA fits have one model per section: only the canonical form applies.
  subscribe((changed) => {
    if (!changed.has('calc') || !state.calc) return;
    const common = $('track_path').querySelector('option[value="common-pole"]');
    common.disabled = !state.calc.supportsCommonPole;
    if (common.disabled) $('track_path').value = 'paper';
  });
}
