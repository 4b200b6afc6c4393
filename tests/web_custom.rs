#![cfg(all(target_arch = "wasm32", feature = "worker"))]
//! Browser tests of the custom-track fit (`fitCustomTrack`,
//! `customTrackParameters`): the parameters of a shipped track round-trip to
//! its definition, a fit in wasm gives a usable calculator, and bad
//! parameters throw naming the interface field. Built with the
//! `worker` feature (the worker's module).

use js_sys::Reflect;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;
use wheelrail::track::Track;
use wheelrail::track::custom::CustomTrack;
use wheelrail::wasm;

fn get(obj: &JsValue, key: &str) -> JsValue {
    Reflect::get(obj, &key.into()).unwrap()
}

fn set(obj: &JsValue, key: &str, value: impl Into<JsValue>) {
    Reflect::set(obj, &key.into(), &value.into()).unwrap();
}

/// The thrown error's `field` property and message.
fn field_and_message(err: JsValue) -> (String, String) {
    let field = get(&err, "field").as_string().unwrap_or_default();
    let e: js_sys::Error = err.dyn_into().expect("a JS Error");
    (field, e.message().into())
}

fn now_ms() -> f64 {
    js_sys::Date::now()
}

/// Interface parameters → track definition gives back the shipped track
/// (up to the unit conversions' rounding), for both damping models.
#[wasm_bindgen_test]
fn parameters_of_a_shipped_track_round_trip() {
    for id in ["correa2012-table1", "pieringer2008"] {
        let js = wasm::custom_track_parameters(id).expect("parameters");
        let input: CustomTrack = serde_wasm_bindgen::from_value(js).expect("read back");
        let t = input.to_track().expect("track");
        let base = Track::standard(id).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(t.rail.second_moment_m4, base.rail.second_moment_m4));
        assert!(close(t.rail.area_m2, base.rail.area_m2));
        assert!(close(t.pad.stiffness_n_per_m, base.pad.stiffness_n_per_m));
        assert!(close(
            t.ballast.stiffness_n_per_m,
            base.ballast.stiffness_n_per_m
        ));
        assert!(close(t.sleeper_spacing_m, base.sleeper_spacing_m));
        assert_eq!(t.sleeper_mass_kg, base.sleeper_mass_kg);
        assert_eq!(
            format!("{:?}", t.pad.damping).split('(').next(),
            format!("{:?}", base.pad.damping).split('(').next()
        );
    }
    // Interface units: 60E1's EI = 210 GPa · 3038.3 cm⁴ = 6.38 MN·m², 60.2 kg/m.
    let p = CustomTrack::of(&Track::standard("correa2012-table1").unwrap()).unwrap();
    assert!((p.rail_bending_stiffness_mn_m2 - 6.380_43).abs() < 1e-4);
    assert!((p.rail_mass_kg_per_m - 60.21).abs() < 0.01);
    assert!((p.pad_stiffness_kn_per_mm - 348.6).abs() < 1e-9);
    assert!((p.sleeper_spacing_mm - 600.0).abs() < 1e-9);
}

/// A softer pad, fitted in wasm with the page's options: a usable set whose
/// static compliance exceeds the shipped track's, within the stated error.
#[wasm_bindgen_test]
fn fits_a_custom_track_into_a_working_calculator() {
    let js = wasm::custom_track_parameters("correa2012-table1").unwrap();
    set(&js, "pad_stiffness_kn_per_mm", 120.0);
    let t0 = now_ms();
    let out = wasm::fit_custom_track(js, JsValue::UNDEFINED).expect("fit");
    let ms = now_ms() - t0;
    let summary = get(&out, "summary");
    let order = get(&summary, "order").as_f64().unwrap();
    let above = get(&summary, "worst_mag_max_db_above_100_hz")
        .as_f64()
        .unwrap();
    wasm_bindgen_test::console_log!(
        "custom fit in wasm (default options): {ms:.0} ms, order {order}, worst |α| error ≥ 100 Hz {above:.2} dB"
    );
    assert!(order >= 2.0);
    // The order rule's target is 0.75 dB (or the best within 10 %); natively
    // this track gives order 14 at 0.57 dB.
    assert!(above < 0.75, "{above} dB");
    assert!(order >= 6.0);
    let json = get(&out, "coefficient_set_json").as_string().unwrap();
    let set_ = wheelrail::coefficients::CoefficientSet::from_json(&json).expect("valid set");
    assert_eq!(set_.sections_x_m.len(), 9);
    assert_eq!(set_.track.id, "custom");
    let soft = set_.eval(0, 0.0).unwrap().norm();
    let shipped = wheelrail::coefficients::CoefficientSet::from_json(include_str!(
        "../data/fits/correa2012-table1.json"
    ))
    .unwrap()
    .eval(0, 0.0)
    .unwrap()
    .norm();
    assert!(soft > shipped * 1.02, "softer pad: {soft} vs {shipped} m/N");
    assert!(wasm::Calculator::new(&json).is_ok());
}

#[wasm_bindgen_test]
fn bad_parameters_throw_naming_the_field() {
    let cases: [(&str, JsValue, &str, &str); 5] = [
        (
            "pad_stiffness_kn_per_mm",
            (-5.0).into(),
            "custom_track.pad_stiffness_kn_per_mm",
            "pad stiffness -5 kN/mm: must be > 0",
        ),
        (
            "rail_bending_stiffness_mn_m2",
            f64::NAN.into(),
            "custom_track.rail_bending_stiffness_mn_m2",
            "rail bending stiffness EI (MN·m²): enter a number",
        ),
        (
            "sleeper_spacing_mm",
            0.0.into(),
            "custom_track.sleeper_spacing_mm",
            "sleeper spacing 0 mm: must be > 0",
        ),
        (
            "base",
            "nowhere".into(),
            "custom_track.base",
            "custom track, base \"nowhere\": unknown track id \"nowhere\"; the standard tracks are: correa2012-table1, pieringer2008",
        ),
        (
            "sleeper_mass_kg",
            "heavy".into(),
            "custom_track.sleeper_mass_kg",
            "custom_track.sleeper_mass_kg: invalid type: string \"heavy\", expected f64",
        ),
    ];
    for (key, value, field, text) in cases {
        let js = wasm::custom_track_parameters("pieringer2008").unwrap();
        set(&js, key, value);
        let err = wasm::fit_custom_track(js, JsValue::UNDEFINED).expect_err(key);
        let (f, m) = field_and_message(err);
        assert_eq!((f.as_str(), m.as_str()), (field, text), "{key}");
    }
    // A damping given with a negative loss factor names the damping field.
    let js = wasm::custom_track_parameters("correa2012-table1").unwrap();
    let d = js_sys::Object::new();
    set(&d, "kind", "loss_factor");
    set(&d, "value", -0.1);
    set(&js, "ballast_damping", d);
    let (f, m) = field_and_message(wasm::fit_custom_track(js, JsValue::UNDEFINED).unwrap_err());
    assert_eq!(
        (f.as_str(), m.as_str()),
        (
            "custom_track.ballast_damping",
            "ballast loss factor η -0.1: must be ≥ 0"
        )
    );
    // Options too.
    let js = wasm::custom_track_parameters("correa2012-table1").unwrap();
    let opts = js_sys::Object::new();
    set(&opts, "sections", 1.0);
    let (f, m) = field_and_message(wasm::fit_custom_track(js, opts.into()).unwrap_err());
    assert_eq!(
        (f.as_str(), m.as_str()),
        (
            "fit_options.sections",
            "sections over half a bay 1: must be at least 2"
        )
    );
}
