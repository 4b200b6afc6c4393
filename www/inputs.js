// The form and the scenario: the fields read into the core's scenario document
// (readScenario, handed to the wasm module through calc.js) and filled from
// one (applyScenario: a saved state, a link, an old link). Every check of a
// value is the core's: an empty field is sent as null and the core answers
// "speed (km/h): enter a number". An error names the scenario field it
// concerns (e.g. "vehicle.wheel_load_kn"); showError puts it next to the
// form field that holds it.
import { $ } from './util.js';
import { fixed } from './format.js';
import { state, subscribe } from './state.js';
import { defaultDeviations, defaultScenario } from './calc.js';
import { applyVehicle, flatWheel, vehiclePart } from './vehicle.js';

/** Scenario field (its first segments) → the form field that holds it. */
const FIELD_OF = {
  speed_kmh: 'speed_kmh',
  'vehicle.wheel_load_kn': 'wheel_load_kn',
  'vehicle.unsprung_mass_kg': 'unsprung_mass_kg',
  'vehicle.hertz_gn_per_m15': 'hertz_gn_per_m15',
  'vehicle.bogie': 'vehicle_choice',
  'vehicle.wheels': 'vehicle_offsets_m',
  'vehicle.name': 'vehicle_choice',
  vehicle: 'vehicle_choice',
  flat_wheel: 'flat_wheel',
  'weld.position_fraction_of_bay': 'weld_position_fraction_of_bay',
  'weld.sleeper_at_mm': 'weld_sleeper_at_mm',
  'assessment.welds_x_mm': 'assessment_welds_x_mm',
  'contact_filter.length_mm': 'filter_mm',
  'contact_filter.radius_mm': 'wheel_radius_mm',
  'flat.depth_mm': 'flat_depth_mm',
  'flat.length_mm': 'flat_length_mm',
  'flat.position_fraction_of_bay': 'flat_position_fraction_of_bay',
  'custom_track.base': 'custom_base',
  'assessment.p2.dip_angle_mrad': 'p2_dip_angle_mrad',
  'assessment.p2.dip_base_mm': 'p2_dip_base_mm',
  'assessment.p2.track_stiffness_mn_per_m': 'p2_track_stiffness_mn_per_m',
  'assessment.p2.track_damping_kns_per_m': 'p2_track_damping_kns_per_m',
  'assessment.p2.track_mass_kg': 'p2_track_mass_kg',
  'assessment.p2': 'p2',
  track: 'track',
  track_path: 'track_path',
  weld: 'weld',
  custom_track: 'custom_track',
  deviations: 'deviations',
};
/** Where a field's message goes when it has no slot of its own. */
const SLOT_OF = {
  flat_depth_mm: 'flat', flat_length_mm: 'flat', flat_position_fraction_of_bay: 'flat', csv_options: 'csv',
  chart: 'general', scenario: 'general', run: 'general', general: 'general', speeds_kmh: 'sweep', fractions: 'sweep',
  kind: 'sweep', positions: 'assessment',
  p2_dip_angle_mrad: 'p2', p2_dip_base_mm: 'p2', p2_track_stiffness_mn_per_m: 'p2', p2_track_damping_kns_per_m: 'p2',
  p2_track_mass_kg: 'p2',
  vehicle_choice: 'vehicle', vehicle_offsets_m: 'vehicle', vehicle_unsprung_kg: 'vehicle', vehicle_loads_kn: 'vehicle',
  bogie_frame_mass_kg: 'vehicle', bogie_frame_pitch_inertia_kg_m2: 'vehicle', bogie_primary_stiffness_mn_per_m: 'vehicle',
  bogie_primary_damping_kn_s_per_m: 'vehicle', flat_wheel: 'flat',
};
/** A vehicle's wheel field → its form field ("vehicle.wheels[1].unsprung_kg" → "vehicle_unsprung_kg"). */
const WHEEL_FIELD = { offset_m: 'vehicle_offsets_m', unsprung_kg: 'vehicle_unsprung_kg', wheel_load_kn: 'vehicle_loads_kn' };
/** The custom track's number fields (ids = the core's CustomTrack fields). */
export const CUSTOM_NUMBERS = ['rail_bending_stiffness_mn_m2', 'rail_mass_kg_per_m', 'rail_damping',
  'pad_stiffness_kn_per_mm', 'pad_damping', 'sleeper_mass_kg', 'ballast_stiffness_kn_per_mm', 'ballast_damping',
  'sleeper_spacing_mm'];
export const DAMPING_FIELDS = ['rail_damping', 'pad_damping', 'ballast_damping'];

// ---------------------------------------------------------------- errors
export function clearErrors() {
  for (const e of document.querySelectorAll('.field-error')) e.textContent = '';
  for (const e of document.querySelectorAll('.invalid')) e.classList.remove('invalid');
}

/** The form field id of scenario field `field` ("vehicle.wheel_load_kn" → "wheel_load_kn"). */
export function formField(field) {
  const f = String(field ?? '');
  const custom = /^custom_track\.([a-z_0-9]+)/.exec(f);
  if (custom && custom[1] !== 'base') return custom[1];
  const sweep = /^(speeds_kmh|fractions)\[/.exec(f);
  if (sweep) return sweep[1];
  const wheel = /^vehicle\.wheels\[\d+\]\.([a-z_]+)/.exec(f);
  if (wheel && WHEEL_FIELD[wheel[1]]) return WHEEL_FIELD[wheel[1]];
  const bogie = /^vehicle\.bogie\.([a-z_0-9]+)/.exec(f);
  if (bogie) return `bogie_${bogie[1]}`;
  for (const [path, id] of Object.entries(FIELD_OF)) {
    if (f === path || f.startsWith(`${path}.`) || f.startsWith(`${path}[`)) return id;
  }
  return f.split(/[.[]/)[0];
}

/** Shows `message` next to the form field of scenario field `field`. */
export function showError(field, message) {
  const id = formField(field);
  const key = SLOT_OF[id] ?? id;
  const slot = $(`err-${key}`) ?? $('err-general');
  slot.textContent = slot.textContent ? `${slot.textContent}\n${message}` : message;
  const input = $(id);
  if (input && input !== slot) input.classList.add('invalid');
}

/** Reports a thrown error: a panic (RuntimeError) is a bug and propagates. */
export function report(err, fallbackField) {
  if (err instanceof WebAssembly.RuntimeError) throw err;
  showError(err.field ?? fallbackField, err.message ?? String(err));
}

// ---------------------------------------------------------------- reading
/** A number field's value, or null when it is empty (the core then asks for a number). */
function num(id) {
  const v = $(id).valueAsNumber;
  return Number.isFinite(v) ? v : ($(id).value.trim() === '' ? null : NaN);
}

/** The coefficient set chosen in the track list ("correa2012-table1.json" → "correa2012-table1"; "custom"). */
export function trackName() {
  return $('track').value.replace(/\.json$/, '');
}

/** The custom track's parameters from its fields (the core's CustomTrack). */
export function readCustomTrack() {
  const p = { base: $('custom_base').value };
  for (const id of CUSTOM_NUMBERS) {
    p[id] = DAMPING_FIELDS.includes(id) ? { kind: $(`${id}_kind`).value, value: num(id) } : num(id);
  }
  return p;
}

/** The form's contact filter, as the scenario's `contact_filter`. */
export function readContactFilter() {
  return $('contact_filter').value === 'rolling_circle'
    ? { kind: 'rolling_circle', radius_mm: num('wheel_radius_mm') }
    : { kind: 'moving_average', length_mm: num('filter_mm') };
}

/**
 * The track part of the scenario: the track the calculator in use was made
 * for (a custom track's parameters as fitted, not as being edited; the
 * shipped set while a first custom fit runs), or, with `fromForm`, the
 * form's choice.
 */
function trackPart(fromForm) {
  const calc = state.calc;
  const custom = trackName() === 'custom';
  if (!fromForm && calc?.customTrack) return { track: 'custom', custom_track: calc.customTrack };
  if (!fromForm && custom && calc?.set?.name) return { track: calc.set.name };
  return custom ? { track: 'custom', custom_track: readCustomTrack() } : { track: trackName() };
}

/**
 * The case on screen as the core's scenario document: the track of the
 * calculator in use (or, with `fromForm`, the form's choice), the form's
 * fields, the profile being edited (its name kept), the criteria as edited.
 */
export function readScenario({ fromForm = false } = {}) {
  const { x_mm, r_mm } = state.profile;
  // The core's documents (their schema versions, the run's and P2's defaults), the form's values over them.
  const d = defaultScenario();
  return {
    ...d,
    ...trackPart(fromForm),
    track_path: $('track_path').value,
    speed_kmh: num('speed_kmh'),
    vehicle: {
      wheel_load_kn: num('wheel_load_kn'),
      unsprung_mass_kg: num('unsprung_mass_kg'),
      hertz_gn_per_m15: num('hertz_gn_per_m15'),
      ...vehiclePart(),
    },
    flat_wheel: flatWheel(),
    weld: x_mm.length
      ? { ...(state.profileName ? { name: state.profileName } : {}), x_mm, r_mm,
        position_fraction_of_bay: num('weld_position_fraction_of_bay'),
        // Empty: the weld is placed in the bay (null); a number places the sleepers in the profile.
        ...($('weld_sleeper_at_mm').value.trim() === '' ? {} : { sleeper_at_mm: num('weld_sleeper_at_mm') }) }
      : null,
    flat: $('flat_on').checked
      ? { depth_mm: num('flat_depth_mm'), length_mm: num('flat_length_mm'),
        position_fraction_of_bay: num('flat_position_fraction_of_bay'), wheel_radius_mm: null }
      : null,
    contact_filter: readContactFilter(),
    // Supports that differ from the track's (none: the key is left out, every bay the same).
    ...(state.deviations.length ? { deviations: { ...defaultDeviations(), supports: state.deviations } } : {}),
    // The core's run: the whole profile (6 m, or to a bay past a longer profile's end), its output step.
    run: d.run,
    assessment: {
      ...d.assessment,
      criteria: state.criteria,
      // "12500, 37500" → [12500, 37500]; anything not a number goes as null, for the core to name.
      welds_x_mm: $('assessment_welds_x_mm').value.split(/[,;\s]+/).filter(Boolean)
        .map((t) => (Number.isFinite(Number(t)) ? Number(t) : null)),
      p2: {
        ...d.assessment.p2,
        // Empty: read from the profile (null); anything typed is checked by the core.
        dip_angle_mrad: $('p2_dip_angle_mrad').value.trim() === '' ? null : num('p2_dip_angle_mrad'),
        dip_base_mm: num('p2_dip_base_mm'),
        track_stiffness_mn_per_m: num('p2_track_stiffness_mn_per_m'),
        track_damping_kns_per_m: num('p2_track_damping_kns_per_m'),
        track_mass_kg: num('p2_track_mass_kg'),
      },
    },
  };
}

// ---------------------------------------------------------------- filling
const text = (v) => (v == null || Number.isNaN(v) ? '' : String(v));

/**
 * Fills the form from a scenario (the profile, its name and the criteria are
 * the caller's to put in the state). Unknown track names leave the list as is.
 */
export function applyScenario(s) {
  const track = $('track');
  const wanted = s.track === 'custom' ? 'custom' : `${s.track}.json`;
  if ([...track.options].some((o) => o.value === wanted)) track.value = wanted;
  $('track_path').value = s.track_path === 'paper' ? 'paper' : 'common-pole';
  $('speed_kmh').value = text(s.speed_kmh);
  $('wheel_load_kn').value = text(s.vehicle?.wheel_load_kn);
  $('unsprung_mass_kg').value = text(s.vehicle?.unsprung_mass_kg);
  $('hertz_gn_per_m15').value = text(s.vehicle?.hertz_gn_per_m15);
  applyVehicle(s);
  $('weld_position_fraction_of_bay').value = text(s.weld?.position_fraction_of_bay);
  $('weld_sleeper_at_mm').value = text(s.weld?.sleeper_at_mm);
  $('assessment_welds_x_mm').value = (s.assessment?.welds_x_mm ?? []).map(text).join(', ');
  const f = s.contact_filter ?? {};
  if (f.kind === 'rolling_circle') {
    $('contact_filter').value = 'rolling_circle';
    $('wheel_radius_mm').value = text(f.radius_mm);
  } else {
    $('contact_filter').value = 'moving_average';
    $('filter_mm').value = f.kind === 'none' ? '0' : text(f.length_mm);
  }
  $('flat_on').checked = Boolean(s.flat);
  if (s.flat) {
    $('flat_depth_mm').value = text(s.flat.depth_mm);
    $('flat_length_mm').value = text(s.flat.length_mm);
    $('flat_position_fraction_of_bay').value = text(s.flat.position_fraction_of_bay);
  }
  const p2 = s.assessment?.p2;
  if (p2) {
    $('p2_dip_angle_mrad').value = text(p2.dip_angle_mrad);
    $('p2_dip_base_mm').value = text(p2.dip_base_mm);
    $('p2_track_stiffness_mn_per_m').value = text(p2.track_stiffness_mn_per_m);
    $('p2_track_damping_kns_per_m').value = text(p2.track_damping_kns_per_m);
    $('p2_track_mass_kg').value = text(p2.track_mass_kg);
  }
  const c = s.custom_track;
  if (c) {
    $('custom_base').value = c.base;
    for (const id of CUSTOM_NUMBERS) {
      if (DAMPING_FIELDS.includes(id)) {
        $(`${id}_kind`).value = c[id]?.kind ?? $(`${id}_kind`).value;
        $(id).value = text(c[id]?.value);
      } else {
        $(id).value = text(c[id]);
      }
    }
  }
}

/** The hint under the weld position: where the deepest point is, in mm, for `fraction` of a bay of `bayM` m. */
export function showPositionHint(bayM, fraction) {
  const typed = $('weld_position_fraction_of_bay').value.trim() !== '';
  $('position-hint').textContent = Number.isFinite(fraction) && bayM
    ? `${typed ? '' : 'default, 10 cm before a sleeper: '}${fixed(fraction, 4)} of the bay = ` +
      `${fixed(fraction * bayM * 1000, 0)} mm after a sleeper, ${fixed((1 - fraction) * bayM * 1000, 0)} mm before the next ` +
      `(bay ${fixed(bayM * 1000, 0)} mm)`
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
