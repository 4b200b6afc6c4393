//! Two scenarios side by side: which of the inputs that change a run differ
//! ([`changed_inputs`]), what a pinned run had that the run on screen has
//! not, in the user's words and units ([`differences`]), and whether a sweep
//! drawn for one still holds for the other ([`sweep_is_current`]).
//!
//! One table ([`INPUTS`]) lists the inputs, each with its comparison and
//! its words; a new input (a vehicle of several wheels, say) is one more
//! row. Numbers compare as their JSON does (what the page sends): a field
//! left empty is `null` on both sides, and so the same.

use super::Scenario;
use super::view::SweepKind;
use crate::track::deviations::SupportDeviation;
use serde::{Deserialize, Serialize};

/// An input of a scenario that changes what a run computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Input {
    /// The weld's samples (x, r).
    Profile,
    /// The contact filter the wheel sees the profile through.
    ContactFilter,
    /// Where the weld sits: its fraction of the bay, or a sleeper placed in
    /// the profile's x.
    WeldPlacement,
    /// The speed.
    Speed,
    /// The track, its ODE form (path) and a custom track's parameters.
    Track,
    /// The wheel: load, unsprung mass, Hertz constant.
    Vehicle,
    /// A wheel flat (its size and position).
    Flat,
    /// The supports that differ from the track's.
    Deviations,
    /// The P2 force's inputs (dip angle, track values, low-pass).
    P2,
}

/// A difference between a pinned run's scenario and the one on screen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Difference {
    /// The input that differs.
    pub input: Input,
    /// The pinned run's value, in the user's words and units
    /// (`"80 km/h"`, `"flat 2.00 mm × 150 mm"`).
    pub text: String,
}

/// One row of [`INPUTS`]: whether two scenarios agree on the input, and
/// `a`'s value in words (`None` when another row already says it).
pub struct InputRow {
    /// The input.
    pub input: Input,
    /// Whether `a` and `b` agree on it.
    pub same: fn(&Scenario, &Scenario) -> bool,
    /// `a`'s value, as a pinned run's legend says it against `b`.
    pub describe: fn(&Scenario, &Scenario) -> Option<String>,
}

/// Every input that changes a run, in the order a legend lists them.
/// (The criteria and the welds marked for the assessment change the verdict,
/// not the forces; the page runs every case over the whole profile at the
/// core's output step.)
pub const INPUTS: &[InputRow] = &[
    InputRow {
        input: Input::Profile,
        same: |a, b| same_samples(a, b),
        describe: |a, _| Some(format!("profile {}", profile_name(a))),
    },
    InputRow {
        input: Input::ContactFilter,
        same: |a, b| same_json(&a.contact_filter, &b.contact_filter),
        // With other samples the profile's row says it already.
        describe: |a, b| {
            same_samples(a, b)
                .then(|| format!("profile {} (other contact filter)", profile_name(a)))
        },
    },
    InputRow {
        input: Input::WeldPlacement,
        same: |a, b| {
            let (p, q) = (a.weld.as_ref(), b.weld.as_ref());
            same_json(
                &p.map(|w| w.position_fraction_of_bay),
                &q.map(|w| w.position_fraction_of_bay),
            ) && same_json(&p.map(|w| w.sleeper_at_mm), &q.map(|w| w.sleeper_at_mm))
        },
        // Other samples: the profile's row says it.
        describe: |a, b| {
            same_samples(a, b).then(|| {
                let w = a.weld.as_ref();
                match (
                    w.and_then(|w| w.sleeper_at_mm),
                    w.and_then(|w| w.position_fraction_of_bay),
                ) {
                    (Some(x), _) => format!("weld with a sleeper at {} mm", fixed(x, 0)),
                    (None, Some(f)) => format!("weld at {} of the bay", fixed(f, 3)),
                    (None, None) => "weld at the default place".into(),
                }
            })
        },
    },
    InputRow {
        input: Input::Speed,
        same: |a, b| same_json(&a.speed_kmh, &b.speed_kmh),
        describe: |a, _| Some(format!("{} km/h", fixed(a.speed_kmh, 0))),
    },
    InputRow {
        input: Input::Track,
        same: |a, b| {
            a.track == b.track
                && a.track_path == b.track_path
                && a.fit_file == b.fit_file
                && same_json(&a.custom_track, &b.custom_track)
        },
        describe: |a, _| {
            let paper = if a.track_path == super::TrackPath::Paper {
                " (paper form)"
            } else {
                ""
            };
            Some(format!("track {}{paper}", a.track))
        },
    },
    InputRow {
        input: Input::Vehicle,
        same: |a, b| same_json(&a.vehicle, &b.vehicle),
        describe: |a, _| {
            let v = &a.vehicle;
            let wheels = if v.wheels.len() > 1 {
                let offsets: Vec<String> = v.wheels.iter().map(|w| fixed(w.offset_m, 2)).collect();
                format!(", {} wheels at {} m", v.wheels.len(), offsets.join(" / "))
            } else {
                String::new()
            };
            let bogie = v.bogie.map_or(String::new(), |b| {
                format!(
                    ", bogie (primary {} MN/m, {} kN s/m)",
                    fixed(b.primary_stiffness_mn_per_m, 2),
                    fixed(b.primary_damping_kn_s_per_m, 1)
                )
            });
            Some(format!(
                "vehicle {}{wheels}{bogie}",
                figures(&[
                    ("W", v.wheel_load_kn, 1, "kN"),
                    ("m_w", v.unsprung_mass_kg, 0, "kg"),
                    ("C_H", v.hertz_gn_per_m15, 1, "GN/m^1.5"),
                ])
            ))
        },
    },
    InputRow {
        input: Input::Flat,
        same: |a, b| same_json(&a.flat, &b.flat) && a.flat_wheel == b.flat_wheel,
        describe: |a, _| {
            Some(a.flat.as_ref().map_or("no flat".into(), |f| {
                let wheel = if a.flat_wheel > 0 {
                    format!(" on wheels[{}]", a.flat_wheel)
                } else {
                    String::new()
                };
                format!(
                    "flat {} mm × {} mm{wheel}",
                    fixed(f.depth_mm, 2),
                    fixed(f.length_mm, 0)
                )
            }))
        },
    },
    InputRow {
        input: Input::Deviations,
        same: |a, b| {
            let (p, q) = (supports(a), supports(b));
            // Each sleeper once (the deviations' rule): the same supports,
            // in whatever order they were listed.
            p.len() == q.len()
                && p.iter().all(|d| {
                    q.iter()
                        .any(|e| e.relative_sleeper == d.relative_sleeper && same_json(d, e))
                })
        },
        describe: |a, _| {
            // As listed (the page keeps them in sleeper order).
            let s = supports(a);
            Some(if s.is_empty() {
                "nominal supports".into()
            } else {
                let each: Vec<String> = s
                    .iter()
                    .map(|d| format!("sleeper {} {}", signed(d.relative_sleeper), d.describe()))
                    .collect();
                format!("supports: {}", each.join("; "))
            })
        },
    },
    InputRow {
        input: Input::P2,
        same: |a, b| same_json(&a.assessment.p2, &b.assessment.p2),
        describe: |a, _| {
            let p = &a.assessment.p2;
            let angle = p.dip_angle_mrad.map_or("from the profile".into(), |v| {
                format!("{} mrad", fixed(v, 2))
            });
            Some(format!(
                "P2 dip angle {angle}, {}",
                figures(&[
                    ("Kt", p.track_stiffness_mn_per_m, 0, "MN/m"),
                    ("Ct", p.track_damping_kns_per_m, 0, "kN·s/m"),
                    ("Mt", p.track_mass_kg, 0, "kg"),
                ])
            ))
        },
    },
];

/// The inputs on which `a` and `b` differ, in the order of [`INPUTS`].
pub fn changed_inputs(a: &Scenario, b: &Scenario) -> Vec<Input> {
    INPUTS
        .iter()
        .filter(|row| !(row.same)(a, b))
        .map(|row| row.input)
        .collect()
}

/// What `a` (a pinned run's scenario) has that `b` (the run on screen) has
/// not, one entry per differing input that has words of its own; empty:
/// the same inputs.
pub fn differences(a: &Scenario, b: &Scenario) -> Vec<Difference> {
    INPUTS
        .iter()
        .filter(|row| !(row.same)(a, b))
        .filter_map(|row| {
            (row.describe)(a, b).map(|text| Difference {
                input: row.input,
                text,
            })
        })
        .collect()
}

/// The input a sweep of `kind` varies in `s`, as the calculator's sweeps do
/// ([`super::Calculator::sweep_speeds`], [`super::Calculator::sweep_positions`]):
/// the speed; or the weld's place in the bay, or, with a flat and no weld,
/// the flat's.
fn swept(kind: SweepKind, s: &Scenario) -> Scenario {
    let mut s = s.clone();
    match kind {
        SweepKind::Speed => s.speed_kmh = f64::NAN,
        SweepKind::Position => match (&mut s.weld, &mut s.flat) {
            (Some(w), _) => w.position_fraction_of_bay = None,
            (None, Some(f)) => f.position_fraction_of_bay = f64::NAN,
            (None, None) => {}
        },
    }
    s
}

/// Whether a sweep of `kind` computed for `drawn` still holds for `now`:
/// they differ in nothing but what the sweep varies.
pub fn sweep_is_current(kind: SweepKind, drawn: &Scenario, now: &Scenario) -> bool {
    changed_inputs(&swept(kind, drawn), &swept(kind, now)).is_empty()
}

/// Two values as the same JSON (NaN is `null`, as the page sends an empty
/// field). Compared as text: the page's module carries no JSON value type.
fn same_json<T: Serialize>(a: &T, b: &T) -> bool {
    serde_json::to_string(a).ok() == serde_json::to_string(b).ok()
}

/// The weld samples of `a` and `b` are the same (no weld on both is the
/// same); compared number by number: a profile may have 100 000 samples.
fn same_samples(a: &Scenario, b: &Scenario) -> bool {
    let eq = |x: &[f64], y: &[f64]| {
        x.len() == y.len()
            && x.iter()
                .zip(y)
                .all(|(p, q)| p == q || (p.is_nan() && q.is_nan()))
    };
    match (&a.weld, &b.weld) {
        (None, None) => true,
        (Some(p), Some(q)) => eq(&p.x_mm, &q.x_mm) && eq(&p.r_mm, &q.r_mm) && p.file == q.file,
        _ => false,
    }
}

/// The profile's name as a legend says it.
fn profile_name(s: &Scenario) -> String {
    match &s.weld {
        None => "smooth rail".into(),
        Some(w) => w.name.clone().unwrap_or_else(|| "edited".into()),
    }
}

/// The deviating supports, as listed (none = `[]`). Never sorted: the
/// page's module carries no sort.
fn supports(s: &Scenario) -> &[SupportDeviation] {
    s.deviations.as_ref().map_or(&[], |d| d.supports.as_slice())
}

/// `v` with `d` decimals, or an em dash for what is not a number.
fn fixed(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}")
    } else {
        "—".into()
    }
}

/// `W = 100.0 kN, m_w = 600 kg`: each (symbol, value, decimals, unit).
fn figures(list: &[(&str, f64, usize, &str)]) -> String {
    let each: Vec<String> = list
        .iter()
        .map(|&(symbol, v, d, unit)| format!("{symbol} = {} {unit}", fixed(v, d)))
        .collect();
    each.join(", ")
}

/// `+2`, `0`, `-1`.
fn signed(n: i64) -> String {
    if n > 0 {
        format!("+{n}")
    } else {
        n.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{FlatInput, WeldInput};
    use crate::track::deviations::Deviations;

    fn weld() -> WeldInput {
        WeldInput {
            name: Some("dip.csv".into()),
            x_mm: vec![0.0, 100.0, 200.0, 300.0],
            r_mm: vec![0.0, 0.1, 0.05, 0.0],
            ..WeldInput::default()
        }
    }

    fn with_weld() -> Scenario {
        Scenario {
            weld: Some(weld()),
            ..Scenario::default()
        }
    }

    fn voided(n: i64) -> Deviations {
        Deviations::from_json(&format!(
            r#"{{"schema_version": 1, "supports": [{{"relative_sleeper": {n}, "preset": "voided"}}]}}"#
        ))
        .unwrap()
    }

    /// Each row, changed alone, is found, and no other.
    #[test]
    fn each_input_changed_alone_is_the_only_difference() {
        let base = with_weld();
        type Change = Box<dyn Fn(&mut Scenario)>;
        let cases: Vec<(Input, Change)> = vec![
            (
                Input::Profile,
                Box::new(|s| s.weld.as_mut().unwrap().r_mm[1] = 0.2),
            ),
            (
                Input::ContactFilter,
                Box::new(|s| {
                    s.contact_filter =
                        crate::irregularity::ContactFilter::RollingCircle { radius_mm: 460.0 }
                }),
            ),
            (
                Input::WeldPlacement,
                Box::new(|s| s.weld.as_mut().unwrap().position_fraction_of_bay = Some(0.5)),
            ),
            (
                Input::WeldPlacement,
                Box::new(|s| s.weld.as_mut().unwrap().sleeper_at_mm = Some(150.0)),
            ),
            (Input::Speed, Box::new(|s| s.speed_kmh = 120.0)),
            (Input::Track, Box::new(|s| s.track = "pieringer2008".into())),
            (
                Input::Track,
                Box::new(|s| s.track_path = crate::scenario::TrackPath::Paper),
            ),
            (
                Input::Track,
                Box::new(|s| {
                    s.track = "custom".into();
                    s.custom_track =
                        Some(crate::track::custom::CustomTrack::standard("pieringer2008").unwrap());
                }),
            ),
            (
                Input::Vehicle,
                Box::new(|s| s.vehicle.wheel_load_kn = 120.0),
            ),
            (
                Input::Vehicle,
                Box::new(|s| s.vehicle.unsprung_mass_kg = 500.0),
            ),
            (
                Input::Vehicle,
                Box::new(|s| s.vehicle.hertz_gn_per_m15 = 90.0),
            ),
            (
                Input::Flat,
                Box::new(|s| s.flat = Some(FlatInput::default())),
            ),
            (
                Input::Deviations,
                Box::new(|s| s.deviations = Some(voided(0))),
            ),
            (
                Input::P2,
                Box::new(|s| s.assessment.p2.dip_angle_mrad = Some(8.0)),
            ),
            (
                Input::P2,
                Box::new(|s| s.assessment.p2.track_mass_kg = 300.0),
            ),
        ];
        for (input, change) in cases {
            let mut b = base.clone();
            change(&mut b);
            assert_eq!(changed_inputs(&b, &base), vec![input], "{input:?}");
            assert_eq!(changed_inputs(&base, &b), vec![input], "{input:?}");
        }
        assert!(changed_inputs(&base, &base.clone()).is_empty());
    }

    /// The flat's position alone is a difference of the flat.
    #[test]
    fn the_flat_position_is_part_of_the_flat() {
        let a = Scenario {
            flat: Some(FlatInput::default()),
            ..Scenario::default()
        };
        let mut b = a.clone();
        b.flat.as_mut().unwrap().position_fraction_of_bay = 0.5;
        assert_eq!(changed_inputs(&a, &b), vec![Input::Flat]);
    }

    /// What the page sends for an empty field (null, read as NaN) is the
    /// same on both sides, as its JSON is.
    #[test]
    fn an_empty_field_is_the_same_on_both_sides() {
        let mut a = Scenario {
            speed_kmh: f64::NAN,
            ..Scenario::default()
        };
        a.vehicle.wheel_load_kn = f64::NAN;
        assert!(changed_inputs(&a, &a.clone()).is_empty());
    }

    /// The order the supports are listed in is no difference; none and an
    /// empty list are the same.
    #[test]
    fn supports_compare_by_sleeper() {
        let two = |first: i64, second: i64| Scenario {
            deviations: Some(
                Deviations::from_json(&format!(
                    r#"{{"schema_version": 1, "supports": [
                        {{"relative_sleeper": {first}, "preset": "voided"}},
                        {{"relative_sleeper": {second}, "pad_stiffness_factor": 0.5}}]}}"#
                ))
                .unwrap(),
            ),
            ..Scenario::default()
        };
        let mut swapped = two(0, 1);
        swapped.deviations.as_mut().unwrap().supports.reverse();
        assert!(changed_inputs(&two(0, 1), &swapped).is_empty());
        assert_eq!(
            changed_inputs(&two(0, 1), &two(1, 0)),
            vec![Input::Deviations]
        );
        let empty = Scenario {
            deviations: Some(Deviations {
                schema_version: 1,
                supports: Vec::new(),
            }),
            ..Scenario::default()
        };
        assert!(changed_inputs(&empty, &Scenario::default()).is_empty());
    }

    /// The legend's words: the same as the page wrote, plus the supports
    /// and P2 it used to leave out.
    #[test]
    fn differences_in_words() {
        let b = with_weld();
        let mut a = b.clone();
        a.speed_kmh = 120.0;
        a.flat = Some(FlatInput::default());
        a.vehicle.wheel_load_kn = 112.5;
        let texts: Vec<String> = differences(&a, &b).into_iter().map(|d| d.text).collect();
        assert_eq!(
            texts,
            [
                "120 km/h",
                "vehicle W = 112.5 kN, m_w = 600 kg, C_H = 93.7 GN/m^1.5",
                "flat 2.00 mm × 150 mm"
            ]
        );
        // Other samples and another filter: said once, by the profile.
        let mut c = b.clone();
        c.weld.as_mut().unwrap().r_mm[1] = 0.3;
        c.contact_filter = crate::irregularity::ContactFilter::None;
        let d = differences(&c, &b);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].text, "profile dip.csv");
        // The filter alone.
        let mut e = b.clone();
        e.contact_filter = crate::irregularity::ContactFilter::None;
        assert_eq!(
            differences(&e, &b)[0].text,
            "profile dip.csv (other contact filter)"
        );
        // The placement.
        let mut f = b.clone();
        f.weld.as_mut().unwrap().position_fraction_of_bay = Some(0.25);
        assert_eq!(differences(&f, &b)[0].text, "weld at 0.250 of the bay");
        assert_eq!(differences(&b, &f)[0].text, "weld at the default place");
        // Smooth rail against a weld.
        assert_eq!(
            differences(&Scenario::default(), &b)[0].text,
            "profile smooth rail"
        );
    }

    /// Two pinned runs that differ only in their supports are not "the
    /// same inputs".
    #[test]
    fn runs_that_differ_only_in_their_supports_differ() {
        let b = with_weld();
        let mut a = b.clone();
        a.deviations = Some(voided(1));
        let d = differences(&a, &b);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].input, Input::Deviations);
        assert!(
            d[0].text.starts_with("supports: sleeper +1 voided"),
            "{}",
            d[0].text
        );
        assert_eq!(differences(&b, &a)[0].text, "nominal supports");
    }

    /// …nor those that differ only in their P2 inputs.
    #[test]
    fn runs_that_differ_only_in_p2_differ() {
        let b = with_weld();
        let mut a = b.clone();
        a.assessment.p2.dip_angle_mrad = Some(8.0);
        let d = differences(&a, &b);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].input, Input::P2);
        assert!(
            d[0].text.starts_with("P2 dip angle 8.00 mrad"),
            "{}",
            d[0].text
        );
        assert!(
            differences(&b, &a)[0]
                .text
                .starts_with("P2 dip angle from the profile"),
        );
    }

    #[test]
    fn a_speed_sweep_holds_at_any_speed_only() {
        let a = with_weld();
        let mut b = a.clone();
        b.speed_kmh = 140.0;
        assert!(sweep_is_current(SweepKind::Speed, &a, &b));
        assert!(!sweep_is_current(SweepKind::Position, &a, &b));
        b.vehicle.wheel_load_kn = 90.0;
        assert!(!sweep_is_current(SweepKind::Speed, &a, &b));
    }

    #[test]
    fn a_position_sweep_holds_at_any_weld_position() {
        let a = with_weld();
        let mut b = a.clone();
        b.weld.as_mut().unwrap().position_fraction_of_bay = Some(0.3);
        assert!(sweep_is_current(SweepKind::Position, &a, &b));
        assert!(!sweep_is_current(SweepKind::Speed, &a, &b));
        // With a weld the sweep moves the weld, not the flat.
        let mut c = a.clone();
        c.flat = Some(FlatInput::default());
        let mut d = c.clone();
        d.flat.as_mut().unwrap().position_fraction_of_bay = 0.4;
        assert!(!sweep_is_current(SweepKind::Position, &c, &d));
    }

    /// Without a weld the position sweep moves the flat: a flat-only sweep
    /// holds at any flat position (the page's own rule said otherwise).
    #[test]
    fn a_flat_only_position_sweep_holds_at_any_flat_position() {
        let a = Scenario {
            flat: Some(FlatInput::default()),
            ..Scenario::default()
        };
        let mut b = a.clone();
        b.flat.as_mut().unwrap().position_fraction_of_bay = 0.45;
        assert!(sweep_is_current(SweepKind::Position, &a, &b));
        b.flat.as_mut().unwrap().depth_mm = 1.0;
        assert!(!sweep_is_current(SweepKind::Position, &a, &b));
    }

    /// The rule above is the calculator's: a flat-only position sweep gives
    /// the same forces whatever the flat's own position was (natively: the
    /// shipped sets are read natively only).
    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn the_rule_is_what_the_calculator_sweeps() {
        let set = crate::coefficients::shipped_json("correa2012-table1").unwrap();
        let mut calc = crate::scenario::Calculator::from_json(set).unwrap();
        let a = Scenario {
            flat: Some(FlatInput {
                depth_mm: 1.0,
                length_mm: 100.0,
                ..FlatInput::default()
            }),
            run: crate::scenario::RunOptions {
                length_m: Some(2.4),
                ..Default::default()
            },
            ..Scenario::default()
        };
        let mut b = a.clone();
        b.flat.as_mut().unwrap().position_fraction_of_bay = 0.45;
        let fractions = [0.1, 0.6];
        let fa = calc.sweep_positions(&a, &fractions).unwrap();
        let fb = calc.sweep_positions(&b, &fractions).unwrap();
        // The same runs: bit for bit.
        assert_eq!(fa, fb);
        // And the flat's position does matter to a run (else the test above
        // could not fail).
        let one = calc.run(&a).unwrap().summary.max_force_kn;
        let other = calc.run(&b).unwrap().summary.max_force_kn;
        assert!((one - other).abs() > 1e-3, "{one} vs {other}");
    }

    /// A vehicle's wheels and bogie, and the flat's wheel, are rows of the
    /// table in the user's words.
    #[test]
    fn the_vehicle_and_the_flats_wheel_are_inputs() {
        let a = Scenario::default();
        let mut b = a.clone();
        b.set_vehicle(
            &crate::vehicle::VehicleDoc::from_json(
                r#"{"schema_version": 1, "name": "b", "wheels": [{"offset_m": 0}, {"offset_m": 2.5}],
                    "bogie": {"frame_mass_kg": 2600, "frame_pitch_inertia_kg_m2": 1500,
                              "primary_stiffness_mn_per_m": 1.2, "primary_damping_kn_s_per_m": 12}}"#,
            )
            .unwrap(),
        );
        let d = differences(&b, &a);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].input, Input::Vehicle);
        assert!(
            d[0].text
                .ends_with(", 2 wheels at 0.00 / 2.50 m, bogie (primary 1.20 MN/m, 12.0 kN s/m)"),
            "{}",
            d[0].text
        );
        let mut c = b.clone();
        c.flat = Some(FlatInput::default());
        let mut e = c.clone();
        e.flat_wheel = 1;
        let d = differences(&e, &c);
        assert_eq!(d.len(), 1);
        assert!(d[0].text.ends_with(" on wheels[1]"), "{}", d[0].text);
    }
}
