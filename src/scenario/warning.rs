//! Where the answer does not hold: validity warnings of a run, as typed
//! values with a stable code and a sentence a user understands. They come
//! with every [`Outcome`](super::Outcome) and bay sweep; the documented
//! default case gives none.

use super::Scenario;
use super::summary::Summary;
use crate::irregularity::{ContactFilter, DEFAULT_WHEEL_RADIUS_MM};
use serde::{Deserialize, Serialize};

/// The speeds at which the fast model was checked against the FE reference
/// (`docs/accuracy.md`, `wheelrail validate`), km/h.
pub const CHECKED_SPEEDS_KMH: [f64; 3] = [36.0, 100.0, 180.0];

/// A contact loss longer than this is a long flight, mm.
pub const LONG_FLIGHT_MM: f64 = 100.0;

/// The highest sleeper-passing harmonic a run must resolve inside the fit's
/// band (the sleeper-passing excitation is smooth; its harmonics above the
/// tenth carry little).
pub const SLEEPER_HARMONICS: f64 = 10.0;

/// The moving average's gain falls to one half at λ = L·π/1.8955 = 1.657 L:
/// the shortest wavelength it passes (sin z / z = 1/2 at z = 1.8955).
pub const MOVING_AVERAGE_HALF_GAIN: f64 = std::f64::consts::PI / 1.895_494_267_033_981;

/// On a hysteretic track, a run with a dynamic increment above this (%) or
/// a loss of contact is an impact, whose peak depends on how the fit treats
/// the receptance's low frequencies.
pub const HYSTERETIC_IMPACT_PERCENT: f64 = 30.0;

/// The range of static wheel loads W of real rail vehicles, kN (per wheel).
/// The heaviest axle loads in service are those of heavy-haul lines, up to
/// about 40 t (≈ 196 kN a wheel; International Heavy Haul Association,
/// *Guidelines to Best Practices for Heavy Haul Railway Operations: Wheel and
/// Rail Interface Issues*, 2001); 250 kN is a 51 t axle. Below 5 kN (a 1 t
/// axle) no railway vehicle runs: an empty two-axle wagon puts about 30 kN
/// on each wheel.
pub const PLAUSIBLE_WHEEL_LOAD_KN: [f64; 2] = [5.0, 250.0];

/// The range of unsprung masses m_w of real wheels, kg (a wheel's share of
/// its wheelset, axle box and axle-hung motor): from about 300 kg on a light
/// rail wheel to about 2,000 kg on a locomotive's with a nose-suspended
/// motor (Knothe and Grassie, *Modelling of railway track and
/// vehicle/track interaction at high frequencies*, Vehicle System Dynamics
/// 22, 1993); the bounds leave a factor of about 2.5 on each side.
pub const PLAUSIBLE_UNSPRUNG_KG: [f64; 2] = [100.0, 5000.0];

/// The range of Hertz constants C_H of steel on steel, GN/m^1.5 (Eq. 7).
/// Hertz's theory (Johnson, *Contact Mechanics*, Cambridge University Press,
/// 1985) gives C_H ≈ (4/3) E* √R_e with E* = E / (2(1 − ν²)) = 115 GPa for
/// E = 210 GPa, ν = 0.3, and R_e = √(R_w R_r): wheel radii R_w of 0.3–0.625 m
/// and rail-head radii R_r of 0.08–0.6 m give 61–120 GN/m^1.5 (the paper's
/// 93.7 for 0.46 m and 0.3 m). Outside 50–150 the contact is not steel on
/// steel.
pub const PLAUSIBLE_HERTZ_GN_PER_M15: [f64; 2] = [50.0, 150.0];

/// The longest plausible moving-average contact filter, mm. The contact
/// patch of a wheel on a rail is 10–20 mm long (Johnson 1985, for the loads
/// above), and the paper's filter is 25 mm long (Sect. 5); a window of
/// 200 mm averages away the dips the wheel meets.
pub const PLAUSIBLE_FILTER_MM: f64 = 200.0;

/// What a warning is about; stable, for programs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    /// The profile, a flat or the sleeper passing excite frequencies above
    /// the band the track's receptance was fitted over.
    ExcitationBeyondFit,
    /// A flat deeper than its length allows on the wheel's radius.
    FlatTooDeep,
    /// A speed outside the range the fast model was checked at.
    SpeedOutsideCheckedRange,
    /// The wheel left the rail over a long stretch.
    LongContactLoss,
    /// The integrator stopped at its limit before the end of the run.
    IntegratorLimit,
    /// A hysteretic track in the time domain, on an impact.
    HystereticTrack,
    /// The stretch fitted around deviating supports ends where the track
    /// still differs from the periodic one by more than 1 %.
    StretchEndsDisturbed,
    /// A static wheel load outside the range of real wheels
    /// ([`PLAUSIBLE_WHEEL_LOAD_KN`]).
    WheelLoadImplausible,
    /// An unsprung mass outside the range of real wheels
    /// ([`PLAUSIBLE_UNSPRUNG_KG`]).
    UnsprungMassImplausible,
    /// A Hertz constant far from steel on steel
    /// ([`PLAUSIBLE_HERTZ_GN_PER_M15`]).
    HertzConstantImplausible,
    /// A moving-average contact filter longer than the profile or than
    /// [`PLAUSIBLE_FILTER_MM`].
    ContactFilterTooLong,
}

impl WarningCode {
    /// The code as it is written in JSON and CSV (`excitation_beyond_fit`).
    pub fn name(self) -> &'static str {
        match self {
            WarningCode::ExcitationBeyondFit => "excitation_beyond_fit",
            WarningCode::FlatTooDeep => "flat_too_deep",
            WarningCode::SpeedOutsideCheckedRange => "speed_outside_checked_range",
            WarningCode::LongContactLoss => "long_contact_loss",
            WarningCode::IntegratorLimit => "integrator_limit",
            WarningCode::HystereticTrack => "hysteretic_track",
            WarningCode::StretchEndsDisturbed => "stretch_ends_disturbed",
            WarningCode::WheelLoadImplausible => "wheel_load_implausible",
            WarningCode::UnsprungMassImplausible => "unsprung_mass_implausible",
            WarningCode::HertzConstantImplausible => "hertz_constant_implausible",
            WarningCode::ContactFilterTooLong => "contact_filter_too_long",
        }
    }
}

/// One validity warning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// What it is about.
    pub code: WarningCode,
    /// What it means, in a sentence.
    pub message: String,
}

impl Warning {
    fn new(code: WarningCode, message: String) -> Self {
        Self { code, message }
    }
}

/// What the warnings need to know of the track.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackFacts {
    /// Top of the fitted band, Hz.
    pub f_max_hz: f64,
    /// Sleeper spacing, m.
    pub bay_m: f64,
    /// Whether the damping is causal (viscous), not hysteretic.
    pub causal: bool,
    /// The set's fitted stretch, if any: N bays each side and the largest
    /// relative change of the receptance at its ends from the periodic
    /// track's (-).
    pub stretch: Option<(usize, f64)>,
}

impl TrackFacts {
    /// The facts of coefficient set `set`.
    pub fn of(set: &crate::coefficients::CoefficientSet) -> Self {
        Self {
            f_max_hz: set.band_hz[1],
            bay_m: set.track.sleeper_spacing_m,
            causal: set.track.is_causal(),
            stretch: set
                .stretch
                .as_ref()
                .map(|st| (st.bays_each_side, st.end_change)),
        }
    }
}

/// What the warnings need to know of the weld's profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeldFacts {
    /// Depth of the dip as the wheel sees it (largest |r| after the contact
    /// filter), mm: the rolling circle's shortest wavelength depends on it.
    pub depth_mm: f64,
    /// Smallest spacing of the measured samples, mm.
    pub min_spacing_mm: f64,
    /// Length the samples cover (last x − first x), mm.
    pub span_mm: f64,
}

impl WeldFacts {
    /// The facts of `profile` (as measured), seen `depth_mm` deep.
    pub fn new(profile: &crate::irregularity::MeasuredProfile, depth_mm: f64) -> Self {
        let min_spacing_mm = profile
            .x_mm()
            .windows(2)
            .map(|p| p[1] - p[0])
            .fold(f64::INFINITY, f64::min);
        let x = profile.x_mm();
        let span_mm = match (x.first(), x.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        Self {
            depth_mm,
            min_spacing_mm,
            span_mm,
        }
    }
}

fn km_h(v: f64) -> String {
    crate::format::short2(v)
}

/// The warnings of scenario `s` on a track with `track`'s facts; `summary`
/// is the run's (None before a run: only the input warnings); `weld` the
/// facts of the weld's profile (None: none known yet, or no weld).
pub fn warnings(
    s: &Scenario,
    track: TrackFacts,
    weld: Option<WeldFacts>,
    summary: Option<&Summary>,
) -> Vec<Warning> {
    let mut out = Vec::new();
    // 0. Deviations whose influence reaches past the fitted stretch.
    if let (Some(d), Some((n, change))) = (&s.deviations, track.stretch)
        && !d.supports.is_empty()
        && (change.is_nan() || change > crate::coefficients::stretch::STRETCH_END_TOL)
    {
        out.push(Warning::new(
            WarningCode::StretchEndsDisturbed,
            format!(
                "The track model was fitted over {n} bays each side of the deviating supports, \
                 where the receptance still differs from that of a track with every bay the \
                 same by {:.1} % (more than 1 %); beyond the stretch the model takes the \
                 undisturbed track, so forces a few bays from the deviations are approximate.",
                100.0 * change
            ),
        ));
    }
    let v_m_s = s.speed_kmh / 3.6;
    let f_max = track.f_max_hz;
    // 1. What the weld's profile excites.
    if let (Some(_), Some(w)) = (&s.weld, weld) {
        let (lambda_mm, what) = match s.contact_filter.effective() {
            ContactFilter::MovingAverage { length_mm } => (
                MOVING_AVERAGE_HALF_GAIN * length_mm,
                format!("seen through its {} mm moving average", km_h(length_mm)),
            ),
            ContactFilter::RollingCircle { radius_mm } => {
                // A wheel of radius R follows a sinusoid of amplitude a and
                // wavelength λ while its curvature a(2π/λ)² stays below 1/R.
                let a = 0.5 * w.depth_mm.abs();
                (
                    2.0 * std::f64::consts::PI * (a * radius_mm).sqrt(),
                    format!(
                        "seen through the rolling circle of R = {} mm",
                        km_h(radius_mm)
                    ),
                )
            }
            ContactFilter::None => (
                2.0 * w.min_spacing_mm,
                format!("unfiltered, sampled every {} mm", km_h(w.min_spacing_mm)),
            ),
        };
        if lambda_mm > 0.0 && lambda_mm.is_finite() {
            let f = v_m_s / (lambda_mm * 1e-3);
            if f > f_max {
                out.push(Warning::new(
                    WarningCode::ExcitationBeyondFit,
                    format!(
                        "At {} km/h the weld profile, {what}, holds wavelengths down to \
                         {:.0} mm, which excite up to {:.0} Hz, beyond the {:.0} Hz to which the \
                         track's receptance was fitted: the model does not know the track there, \
                         and the force it gives may be too low.",
                        km_h(s.speed_kmh),
                        lambda_mm,
                        f,
                        f_max
                    ),
                ));
            }
        }
    }
    // A flat's main lobe: wavelengths down to l/2 (Eq. 8's raised cosine).
    if let Some(fl) = &s.flat {
        let f = v_m_s / (0.5 * fl.length_mm * 1e-3);
        if f > f_max {
            out.push(Warning::new(
                WarningCode::ExcitationBeyondFit,
                format!(
                    "At {} km/h a flat {} mm long excites up to {:.0} Hz (wavelengths down to \
                     half its length), beyond the {:.0} Hz to which the track's receptance was \
                     fitted: the impact it gives is not reliable.",
                    km_h(s.speed_kmh),
                    km_h(fl.length_mm),
                    f,
                    f_max
                ),
            ));
        }
    }
    let sleeper_hz = v_m_s / track.bay_m;
    if SLEEPER_HARMONICS * sleeper_hz > f_max {
        out.push(Warning::new(
            WarningCode::ExcitationBeyondFit,
            format!(
                "At {} km/h the wheel passes {:.0} sleepers a second: the sleeper-passing \
                 excitation's harmonics reach beyond the {:.0} Hz to which the track's receptance \
                 was fitted.",
                km_h(s.speed_kmh),
                sleeper_hz,
                f_max
            ),
        ));
    }
    // 2. A flat no wheel can have.
    if let Some(fl) = &s.flat {
        let (r, assumed) = match fl.wheel_radius_mm {
            Some(r) => (r, String::new()),
            None => (
                DEFAULT_WHEEL_RADIUS_MM,
                format!(
                    " (assumed: {} mm, a 920 mm wheel; give the flat's wheel radius)",
                    km_h(DEFAULT_WHEEL_RADIUS_MM)
                ),
            ),
        };
        let d_max = fl.length_mm * fl.length_mm / (16.0 * r);
        if fl.depth_mm > d_max {
            out.push(Warning::new(
                WarningCode::FlatTooDeep,
                format!(
                    "A flat {} mm long on a wheel of radius {} mm{assumed} is l²/(16R) = {} mm \
                     deep once rounded (the depth Eq. 8's flat takes for its length): a flat {} mm \
                     deep is deeper than this wheel's geometry gives, and the impact computed for \
                     it is not one a real wheel would make.",
                    km_h(fl.length_mm),
                    km_h(r),
                    crate::format::sig3_fixed(d_max),
                    km_h(fl.depth_mm)
                ),
            ));
        }
    }
    // 3. Outside the checked speeds.
    let (lo, hi) = (CHECKED_SPEEDS_KMH[0], CHECKED_SPEEDS_KMH[2]);
    if !(lo..=hi).contains(&s.speed_kmh) {
        out.push(Warning::new(
            WarningCode::SpeedOutsideCheckedRange,
            format!(
                "{} km/h is outside {}–{} km/h, the speeds at which the fast model was checked \
                 against the full finite-element model (docs/accuracy.md): verify this case with \
                 the finite-element model.",
                km_h(s.speed_kmh),
                km_h(lo),
                km_h(hi)
            ),
        ));
    }
    implausible_inputs(s, weld, &mut out);
    let Some(sum) = summary else {
        return out;
    };
    // 4. A long flight.
    let longest = sum
        .contact_losses
        .iter()
        .map(|l| l.length_mm.unwrap_or(f64::INFINITY))
        .fold(0.0, f64::max);
    if longest > LONG_FLIGHT_MM {
        let at = sum
            .contact_losses
            .iter()
            .find(|l| l.length_mm.unwrap_or(f64::INFINITY) == longest)
            .map_or(0.0, |l| l.start_x_m);
        out.push(Warning::new(
            WarningCode::LongContactLoss,
            if longest.is_finite() {
                format!(
                    "The wheel left the rail over {longest:.0} mm from x = {at:.2} m: the model's \
                     wheel is a mass on a Hertzian spring, and over such a flight the suspension \
                     and the axle's other wheel, which it leaves out, steer the wheel."
                )
            } else {
                format!(
                    "The wheel left the rail at x = {at:.2} m and had not landed at the end of the \
                     run: roll further, and read the figures as those of a wheel in flight."
                )
            },
        ));
    }
    // 5. The integrator's limit.
    if !sum.completed {
        out.push(Warning::new(
            WarningCode::IntegratorLimit,
            format!(
                "The integrator stopped at its step limit after {} steps, before the end of the \
                 run: the figures cover only the stretch it reached.",
                sum.steps
            ),
        ));
    }
    // 6. A hysteretic track on an impact.
    let impact = sum.contact_lost || sum.dynamic_increment_percent > HYSTERETIC_IMPACT_PERCENT;
    if !track.causal && impact {
        out.push(Warning::new(
            WarningCode::HystereticTrack,
            format!(
                "This track's damping is hysteretic (a loss factor), which no time-domain model \
                 follows exactly, so this impact ({:+.0} % over the static load) is uncertain: \
                 against a causal equivalent in the full finite-element model the shipped fits \
                 come out 2 to 5 % high on a wheel flat and about 3 % high on a weld, and fits \
                 of the same track on other frequency lines differ by up to 12 %.",
                sum.dynamic_increment_percent
            ),
        ));
    }
    out
}

/// Inputs no real wheel, rail or contact has: each is computed as given, and
/// flagged.
fn implausible_inputs(s: &Scenario, weld: Option<WeldFacts>, out: &mut Vec<Warning>) {
    let v = &s.vehicle;
    // (code, value, plausible range, what it is, unit, the range's meaning).
    let checks = [
        (
            WarningCode::WheelLoadImplausible,
            v.wheel_load_kn,
            PLAUSIBLE_WHEEL_LOAD_KN,
            "A static wheel load",
            "kN",
            "the range of real wheels (the heaviest heavy-haul axles, 40 t, put about 196 kN \
             on each wheel): check that the load is per wheel, in kN.",
        ),
        (
            WarningCode::UnsprungMassImplausible,
            v.unsprung_mass_kg,
            PLAUSIBLE_UNSPRUNG_KG,
            "An unsprung mass",
            "kg",
            "the range of real wheels (a wheel's share of its wheelset, about 300 kg on light \
             rail to 2,000 kg on a locomotive): check that the mass is per wheel, in kg.",
        ),
        (
            WarningCode::HertzConstantImplausible,
            v.hertz_gn_per_m15,
            PLAUSIBLE_HERTZ_GN_PER_M15,
            "A Hertz constant",
            "GN/m^1.5",
            "the values of steel wheels on steel rails (Hertz's theory gives 61–120 for real \
             wheel and rail-head radii; the paper takes 93.7): the contact stiffness is not \
             that of a wheel on a rail.",
        ),
    ];
    for (code, value, [lo, hi], what, unit, meaning) in checks {
        if !(lo..=hi).contains(&value) {
            out.push(Warning::new(
                code,
                format!(
                    "{what} of {} {unit} is outside {}–{} {unit}, {meaning}",
                    km_h(value),
                    km_h(lo),
                    km_h(hi)
                ),
            ));
        }
    }
    if let ContactFilter::MovingAverage { length_mm } = s.contact_filter.effective() {
        let span = weld.filter(|_| s.weld.is_some()).map(|w| w.span_mm);
        if let Some(span) = span.filter(|&span| length_mm > span) {
            out.push(Warning::new(
                WarningCode::ContactFilterTooLong,
                format!(
                    "The {} mm moving average is longer than the {} mm the profile covers: it \
                     averages the profile away, and the run no longer sees the weld.",
                    km_h(length_mm),
                    km_h(span)
                ),
            ));
        } else if length_mm > PLAUSIBLE_FILTER_MM {
            out.push(Warning::new(
                WarningCode::ContactFilterTooLong,
                format!(
                    "A {} mm moving average is longer than {} mm, many times a wheel's contact \
                     patch (10–20 mm; the paper takes 25 mm): it averages away dips the wheel \
                     meets, and the force it gives may be too low.",
                    km_h(length_mm),
                    km_h(PLAUSIBLE_FILTER_MM)
                ),
            ));
        }
    }
}
