#![cfg(target_arch = "wasm32")]
//! Browser tests of the wasm API (`src/wasm.rs`), run by
//! `wasm-pack test --headless --chrome` in a real Chromium.

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};
use wheelrail::wasm;

/// A canvas of `css_w`×`css_h` CSS px with a backing store scaled by `ratio`,
/// attached to the document (plotters measures text through the DOM).
fn canvas(css_w: u32, css_h: u32, ratio: f64) -> HtmlCanvasElement {
    let document = web_sys::window().unwrap().document().unwrap();
    let canvas: HtmlCanvasElement = document
        .create_element("canvas")
        .unwrap()
        .dyn_into()
        .unwrap();
    canvas.set_width((f64::from(css_w) * ratio).round() as u32);
    canvas.set_height((f64::from(css_h) * ratio).round() as u32);
    canvas
        .set_attribute("style", &format!("width:{css_w}px;height:{css_h}px"))
        .unwrap();
    document.body().unwrap().append_child(&canvas).unwrap();
    canvas
}

/// RGBA pixels of the canvas, row-major.
fn pixels(canvas: &HtmlCanvasElement) -> Vec<u8> {
    let ctx: CanvasRenderingContext2d = canvas
        .get_context("2d")
        .unwrap()
        .unwrap()
        .dyn_into()
        .unwrap();
    let (w, h) = (canvas.width(), canvas.height());
    ctx.get_image_data(0.0, 0.0, f64::from(w), f64::from(h))
        .unwrap()
        .data()
        .0
}

/// Counts pixels inside the rectangle [x0, x1)×[y0, y1) that satisfy `pred`.
fn count(
    px: &[u8],
    width: u32,
    (x0, x1): (u32, u32),
    (y0, y1): (u32, u32),
    pred: impl Fn(&[u8]) -> bool,
) -> usize {
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| ((y * width + x) * 4) as usize))
        .filter(|&i| pred(&px[i..i + 4]))
        .count()
}

fn dark(p: &[u8]) -> bool {
    p[3] > 0 && p[0] < 110 && p[1] < 110 && p[2] < 110
}

/// The curve's colour, (31, 119, 180), up to anti-aliasing.
fn curve_blue(p: &[u8]) -> bool {
    p[2] > 140 && p[0] < 90 && (p[1] as i32 - 119).abs() < 40
}

#[wasm_bindgen_test]
fn version_is_the_crate_version() {
    assert_eq!(wasm::version(), env!("CARGO_PKG_VERSION"));
    assert_eq!(wasm::paper_hertz_constant(), 93.7);
}

// ---------------------------------------------------------------------------
// The calculator: scenarios through the wasm API
// ---------------------------------------------------------------------------

use js_sys::{Array, Float64Array, Object, Reflect};
use wheelrail::coefficients::CoefficientSet;
use wheelrail::irregularity::{
    ContactFilter, CsvOptions, Irregularity, MeasuredProfile, Placement, Weld, parse_profile_csv,
};
use wheelrail::scenario::{Scenario, TrackPath, WeldInput};
use wheelrail::simulate::moving::{MovingTrack, Run, SimResult, TrackForm, Vehicle};

const TABLE1: &str = include_str!("../data/fits/correa2012-table1.json");
const TABLE1_RFP: &str = include_str!("../data/fits/correa2012-table1-rfp-ga.json");
const WELD_5MM: &str = include_str!("../data/welds/synthetic-dip-0.15mm-5mm.csv");

fn weld_profile() -> MeasuredProfile {
    parse_profile_csv(WELD_5MM, &CsvOptions::default()).expect("shipped weld")
}

fn set(obj: &JsValue, key: &str, value: impl Into<JsValue>) {
    Reflect::set(obj, &key.into(), &value.into()).unwrap();
}

fn js_array(v: &[f64]) -> Array {
    v.iter().map(|&x| JsValue::from_f64(x)).collect()
}

/// A core value as the plain JS object the page would pass.
fn js<T: serde::Serialize>(v: &T) -> JsValue {
    js_sys::JSON::parse(&serde_json::to_string(v).unwrap()).unwrap()
}

/// The page's scenario as a plain JS object: the paper's vehicle at 80 km/h
/// over the shipped 5 mm synthetic weld, its deepest point 10 cm before a
/// sleeper (the default position).
fn paper_scenario(track_path: TrackPath) -> JsValue {
    js(&Scenario {
        track_path,
        weld: Some(WeldInput::inline(&weld_profile())),
        ..Scenario::default()
    })
}

/// The same run built directly on the core, SI units: 6 m from x = 0 over a
/// sleeper, output every 1 mm, weld anchored at (3 + 5/6)·L.
fn core_result(json: &str, form: TrackForm, speed_kmh: f64) -> SimResult {
    let set = CoefficientSet::from_json(json).expect("coefficient set");
    let l = set.track.sleeper_spacing_m;
    let track = MovingTrack::new(&set.track_fit(), form).expect("track");
    let weld = Weld::new(
        weld_profile(),
        Placement::new(l, 0.0, 3, 1.0 - 0.1 / l).expect("placement"),
    );
    let run = Run {
        vehicle: Vehicle::paper(),
        irregularity: Irregularity::Weld(weld),
        speed_m_per_s: speed_kmh / 3.6,
        x_start_m: 0.0,
        length_m: 6.0,
        output_step_m: 1e-3,
        method: wheelrail::simulate::moving::default_method(),
        solver: Default::default(),
    };
    track.simulate(&run).expect("core simulation")
}

/// Worst relative difference |a − b| / max(|b|, floor) over two series.
fn worst_rel(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(floor))
        .fold(0.0, f64::max)
}

fn get(obj: &JsValue, key: &str) -> JsValue {
    Reflect::get(obj, &key.into()).unwrap()
}

fn num(obj: &JsValue, key: &str) -> f64 {
    get(obj, key)
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number"))
}

/// The thrown error's `field` property and message.
fn field_and_message(err: JsValue) -> (String, String) {
    let field = get(&err, "field").as_string().unwrap_or_default();
    let e: js_sys::Error = err.dyn_into().expect("a JS Error");
    (field, e.message().into())
}

/// The calculator against the core; `plausible`: also check the weld peak
/// lies 5–60 % above the static load (the paper: +44 % for its weld).
fn round_trip(json: &str, path: TrackPath, form: TrackForm, plausible: bool) {
    let mut calc = wasm::Calculator::new(json).expect("calculator");
    let out = calc.run(paper_scenario(path)).expect("run");
    let core = core_result(json, form, 80.0);
    let s = &core.series;
    // Same inputs, same core code in the same wasm instance: the only
    // differences are the unit conversions at the boundary (a few ulps).
    // 1e-9 relative, with a floor of 1 µm / 1 N where values cross zero.
    let rel = 1e-9;
    assert_eq!(out.len(), s.len());
    assert!(worst_rel(&out.x_m().to_vec(), &s.x_m, 1.0) < rel);
    let force_kn: Vec<f64> = s.force_n.iter().map(|f| f * 1e-3).collect();
    let wheel_mm: Vec<f64> = s.wheel_m.iter().map(|v| v * 1e3).collect();
    let rail_mm: Vec<f64> = s.rail_m.iter().map(|v| v * 1e3).collect();
    let irr_mm: Vec<f64> = s.irregularity_m.iter().map(|v| v * 1e3).collect();
    let d = worst_rel(&out.force_kn().to_vec(), &force_kn, 1e-3);
    assert!(d < rel, "{path:?}: force differs by {d}");
    assert!(worst_rel(&out.wheel_mm().to_vec(), &wheel_mm, 1e-3) < rel);
    assert!(worst_rel(&out.rail_mm().to_vec(), &rail_mm, 1e-3) < rel);
    assert!(worst_rel(&out.irregularity_mm().to_vec(), &irr_mm, 1e-3) < rel);
    assert!(worst_rel(&out.t_s().to_vec(), &s.t_s, 1e-6) < rel);

    let sum: JsValue = out.summary().expect("summary");
    let c = &core.summary;
    for (key, want) in [
        ("max_force_kn", c.max_force_n * 1e-3),
        ("min_force_kn", c.min_force_n * 1e-3),
        ("static_force_kn", 100.0),
        ("dynamic_increment_percent", 100.0 * c.dynamic_increment),
        ("max_rail_displacement_mm", c.max_rail_displacement_m * 1e3),
        ("max_force_x_m", c.max_force_x_m),
    ] {
        let got = num(&sum, key);
        assert!(
            (got - want).abs() <= rel * want.abs().max(1e-3),
            "{path:?}: {key} = {got}, core {want}"
        );
    }
    assert_eq!(get(&sum, "completed").as_bool(), Some(true));
    let losses = Array::from(&get(&sum, "contact_losses")).length() as usize;
    assert_eq!(losses, c.contact_losses.len());
    assert_eq!(get(&sum, "contact_lost").as_bool(), Some(losses > 0));
    if plausible {
        // A peak above the static 100 kN (paper: 144 kN for its weld).
        let max = num(&sum, "max_force_kn");
        assert!(max > 105.0 && max < 160.0, "{path:?}: max {max} kN");
        assert_eq!(losses, 0);
    }
    // The raw profile placed on the track peaks at the weld's deepest point,
    // where the summary says the weld was placed.
    let raw = out.irregularity_raw_mm().to_vec();
    let k = (0..raw.len())
        .max_by(|&i, &j| raw[i].total_cmp(&raw[j]))
        .unwrap();
    let x_deep = out.x_m().to_vec()[k];
    assert!((x_deep - 2.3).abs() < 0.01, "raw dip at {x_deep} m");
    assert!((num(&sum, "weld_deepest_point_x_m") - 2.3).abs() < 1e-12);
    assert!(raw.iter().all(|v| v.is_finite()));
    // The geometry assessment comes with the run.
    let a = out.assessment().unwrap();
    assert_eq!(get(&a, "status").as_string().as_deref(), Some("assessed"));
}

#[wasm_bindgen_test]
fn calculator_matches_the_core_on_the_common_pole_path() {
    round_trip(TABLE1, TrackPath::CommonPole, TrackForm::default(), true);
}

/// The calculator on `path` equals the core: the same result, or the same
/// refusal (the core may refuse a fit on a path, e.g. the canonical form of a
/// high-order or per-section fit), thrown on the `track_path` field.
fn same_as_core(json: &str, path: TrackPath, form: TrackForm) {
    let set = CoefficientSet::from_json(json).unwrap();
    match MovingTrack::new(&set.track_fit(), form) {
        Ok(_) => round_trip(json, path, form, false),
        Err(e) => {
            let mut calc = wasm::Calculator::new(json).unwrap();
            let err = calc.run(paper_scenario(path)).err().unwrap();
            assert_eq!(
                field_and_message(err),
                (
                    "track_path".to_string(),
                    format!("track ODE form {}: {e}", path.name())
                )
            );
        }
    }
}

#[wasm_bindgen_test]
fn calculator_matches_the_core_on_the_paper_path() {
    // At the time of writing the core refuses both these Table 1 sets on
    // the canonical form (VF order 18: ill-conditioned; RFP-GA: the
    // interpolated static receptance leaves its sections; the paper's path
    // takes the shipped -canonical set instead); whatever it says, so does
    // the calculator.
    same_as_core(TABLE1, TrackPath::Paper, TrackForm::PAPER);
    same_as_core(TABLE1_RFP, TrackPath::Paper, TrackForm::PAPER);
    // Which set the paper's path runs on.
    assert_eq!(
        wasm::coefficient_set_name(paper_scenario(TrackPath::Paper)).unwrap(),
        Some("correa2012-table1-canonical".into())
    );
}

#[wasm_bindgen_test]
fn sweeps_equal_single_runs() {
    let mut calc = wasm::Calculator::new(TABLE1).unwrap();
    let scenario = paper_scenario(TrackPath::CommonPole);
    let speeds = vec![40.0, 80.0];
    let f = calc
        .sweep_speeds(scenario.clone(), speeds.clone())
        .unwrap()
        .to_vec();
    for (i, &v) in speeds.iter().enumerate() {
        let want = core_result(TABLE1, TrackForm::default(), v)
            .summary
            .max_force_n
            * 1e-3;
        assert!((f[i] - want).abs() < 1e-9 * want, "{v} km/h");
    }
    // Paper, Fig. 15: the peak grows with speed.
    assert!(f[1] > f[0]);
    let p = calc
        .sweep_positions(scenario.clone(), vec![0.0, 0.25, 0.5, 0.75])
        .unwrap()
        .to_vec();
    assert_eq!(p.len(), 4);
    assert!(p.iter().all(|&f| f.is_finite() && f > 100.0), "{p:?}");
    // A bad speed in the list names its index and speaks in km/h.
    let (field, m) = field_and_message(calc.sweep_speeds(scenario, vec![80.0, -5.0]).unwrap_err());
    assert_eq!(field, "speeds_kmh[1]");
    assert_eq!(m, "speeds_kmh[1]: speed -5 km/h: must be > 0");
}

/// Every field of the page, refused in its interface unit and named as the
/// scenario names it.
#[wasm_bindgen_test]
fn bad_inputs_throw_naming_the_field_in_interface_units() {
    let mut calc = wasm::Calculator::new(TABLE1).unwrap();
    // (object path, key, value, field, message)
    let cases: [(&[&str], &str, JsValue, &str, &str); 10] = [
        (
            &[],
            "speed_kmh",
            (-10.0).into(),
            "speed_kmh",
            "speed -10 km/h: must be > 0",
        ),
        (
            &[],
            "speed_kmh",
            f64::NAN.into(),
            "speed_kmh",
            "speed (km/h): enter a number",
        ),
        (
            &[],
            "speed_kmh",
            JsValue::NULL,
            "speed_kmh",
            "speed (km/h): enter a number",
        ),
        (
            &["vehicle"],
            "wheel_load_kn",
            0.0.into(),
            "vehicle.wheel_load_kn",
            "wheel load W 0 kN: must be > 0",
        ),
        (
            &["vehicle"],
            "unsprung_mass_kg",
            (-1.0).into(),
            "vehicle.unsprung_mass_kg",
            "unsprung mass m_w -1 kg: must be > 0",
        ),
        (
            &["vehicle"],
            "hertz_gn_per_m15",
            0.0.into(),
            "vehicle.hertz_gn_per_m15",
            "Hertz constant C_H 0 GN/m^1.5: must be > 0",
        ),
        (
            &["weld"],
            "position_fraction_of_bay",
            1.5.into(),
            "weld.position_fraction_of_bay",
            "weld position 1.5 of the bay: must be in [0, 1) (0 = over a sleeper)",
        ),
        (
            &["contact_filter"],
            "length_mm",
            (-5.0).into(),
            "contact_filter.length_mm",
            "moving-average length -5 mm: must be ≥ 0 (0 = no filter)",
        ),
        (
            &["run"],
            "length_m",
            0.0.into(),
            "run.length_m",
            "distance rolled 0 m: must be > 0",
        ),
        (
            &["run"],
            "output_step_mm",
            0.0.into(),
            "run.output_step_mm",
            "output step 0 mm: must be > 0",
        ),
    ];
    for (path, key, value, field, text) in cases {
        let s = paper_scenario(TrackPath::CommonPole);
        let mut o = s.clone();
        for p in path {
            o = get(&o, p);
        }
        set(&o, key, value);
        let (f, m) = field_and_message(calc.run(s).err().expect("must throw"));
        assert_eq!((f.as_str(), m.as_str()), (field, text), "{key}");
    }
    // A text where a number belongs: the JSON path and the type.
    let s = paper_scenario(TrackPath::CommonPole);
    set(&s, "speed_kmh", "fast");
    let (f, m) = field_and_message(calc.run(s).err().unwrap());
    assert_eq!(f, "speed_kmh");
    assert!(m.contains("invalid type"), "{m}");

    // An unsorted profile: the core's message names the sample.
    let s = paper_scenario(TrackPath::CommonPole);
    let weld = get(&s, "weld");
    set(&weld, "x_mm", js_array(&[0.0, 10.0, 5.0]));
    set(&weld, "r_mm", js_array(&[0.0, 0.1, 0.0]));
    let (f, m) = field_and_message(calc.run(s).err().unwrap());
    assert_eq!(f, "weld");
    assert_eq!(
        m,
        "weld profile: profile: x_mm must increase: x_mm[2] = 5 after 10"
    );

    // Unknown path, unknown field.
    let s = paper_scenario(TrackPath::CommonPole);
    set(&s, "track_path", "fast");
    let (f, m) = field_and_message(calc.run(s).err().unwrap());
    assert_eq!(f, "track_path", "{m}");
    let s = paper_scenario(TrackPath::CommonPole);
    set(&s, "speed", 80.0);
    let (_, m) = field_and_message(calc.run(s).err().unwrap());
    assert!(m.contains("unknown field `speed`"), "{m}");

    // The common-pole path needs a common-pole fit.
    let mut rfp = wasm::Calculator::new(TABLE1_RFP).unwrap();
    assert!(!rfp.supports_common_pole());
    let (f, m) = field_and_message(
        rfp.run(paper_scenario(TrackPath::CommonPole))
            .err()
            .unwrap(),
    );
    assert_eq!(f, "track_path");
    assert!(m.contains("common-pole form needs one pole set"), "{m}");

    // Not a coefficient set.
    let (f, m) = field_and_message(
        wasm::Calculator::new("{\"schema_version\": 1}")
            .err()
            .unwrap(),
    );
    assert_eq!(f, "track");
    assert!(m.starts_with("track: "), "{m}");

    // The flat's fields, and the rolling circle's radius.
    let s = paper_scenario(TrackPath::CommonPole);
    set(
        &s,
        "flat",
        js(&wheelrail::scenario::FlatInput {
            depth_mm: 1.0,
            length_mm: -3.0,
            ..Default::default()
        }),
    );
    let (f, m) = field_and_message(calc.run(s).err().unwrap());
    assert_eq!(
        (f.as_str(), m.as_str()),
        ("flat.length_mm", "flat length l -3 mm: must be > 0")
    );
    let s = paper_scenario(TrackPath::CommonPole);
    set(
        &s,
        "contact_filter",
        js(&ContactFilter::RollingCircle { radius_mm: -1.0 }),
    );
    let (f, m) = field_and_message(calc.run(s).err().unwrap());
    assert_eq!(
        (f.as_str(), m.as_str()),
        (
            "contact_filter.radius_mm",
            "rolling-circle wheel radius R -1 mm: must be > 0"
        )
    );
}

#[wasm_bindgen_test]
fn a_flat_loses_contact_and_reports_the_flight() {
    let mut calc = wasm::Calculator::new(TABLE1).unwrap();
    let s = js(&Scenario {
        speed_kmh: 86.4,                                       // 24 m/s, paper Fig. 7
        flat: Some(wheelrail::scenario::FlatInput::default()), // 2 × 150 mm
        ..Scenario::default()
    });
    let out = calc.run(s).unwrap();
    let sum = out.summary().unwrap();
    assert_eq!(get(&sum, "contact_lost").as_bool(), Some(true));
    let losses = Array::from(&get(&sum, "contact_losses"));
    let first = losses.get(0);
    let len = num(&first, "length_mm");
    assert!(len > 1.0 && len < 1000.0, "flight {len} mm");
    // Paper: above 500 kN after the first loss of contact.
    assert!(num(&sum, "max_force_kn") > 300.0);
    assert!(
        out.force_kn()
            .to_vec()
            .iter()
            .all(|f| f.is_finite() && *f >= 0.0)
    );
    // No weld: no assessment.
    assert!(out.assessment().unwrap().is_null());
}

#[wasm_bindgen_test]
fn parses_csv_with_either_sign() {
    let opts = Object::new();
    set(&opts, "sign", "height_up");
    let p = wasm::parse_profile_csv_js("x,h\n0,0\n10,-0.2\n20,0\n", opts.into()).unwrap();
    let r = Float64Array::from(get(&p, "r_mm")).to_vec();
    assert_eq!(r, vec![0.0, 0.2, 0.0]);
    let p = wasm::parse_profile_csv_js(WELD_5MM, JsValue::UNDEFINED).unwrap();
    let x = Float64Array::from(get(&p, "x_mm")).to_vec();
    assert_eq!(x, weld_profile().x_mm());
    let (f, m) = field_and_message(
        wasm::parse_profile_csv_js("x,r\n0,0\n10,abc\n", JsValue::UNDEFINED)
            .err()
            .unwrap(),
    );
    assert_eq!(f, "csv");
    assert_eq!(m, "line 3, column 2 (\"r\"): 'abc' is not a number");
    let bad = Object::new();
    set(&bad, "sign", "up");
    let (f, _) = field_and_message(
        wasm::parse_profile_csv_js("0,0\n1,1\n", bad.into())
            .err()
            .unwrap(),
    );
    assert!(f.starts_with("csv_options"), "{f}");
}

#[wasm_bindgen_test]
fn reads_profile_tables_with_a_report_and_previews_them() {
    // A European export: semicolons, decimal commas, a height column.
    let text = "idx;x_mm;height_mm\n0;0;0\n1;10;-0,2\n2;20;0\n";
    let p = wasm::read_profile_table_js(text, JsValue::UNDEFINED).unwrap();
    assert_eq!(
        Float64Array::from(get(&p, "x_mm")).to_vec(),
        vec![0.0, 10.0, 20.0]
    );
    assert_eq!(
        Float64Array::from(get(&p, "r_mm")).to_vec(),
        vec![-0.0, 0.2, -0.0]
    );
    let report = get(&p, "report");
    assert_eq!(get(&report, "sign").as_string().unwrap(), "height_up");
    assert_eq!(get(&report, "sign_source").as_string().unwrap(), "header");
    assert_eq!(num(&get(&report, "x_column"), "index"), 2.0);
    assert_eq!(get(&report, "decimal").as_string().unwrap(), "comma");
    // Options: a column by name and by number (JSON string or number).
    let opts = Object::new();
    set(&opts, "x_column", 2.0);
    set(&opts, "r_column", "height");
    set(&opts, "sign", "dip_positive");
    let p = wasm::read_profile_table_js(text, opts.into()).unwrap();
    assert_eq!(
        Float64Array::from(get(&p, "r_mm")).to_vec(),
        vec![0.0, -0.2, 0.0]
    );
    // Three columns without a header: refused, naming the options.
    let (f, m) = field_and_message(
        wasm::read_profile_table_js("0,1,2\n1,2,3\n", JsValue::UNDEFINED)
            .err()
            .unwrap(),
    );
    assert_eq!(f, "csv");
    assert!(m.contains("x_column"), "{m}");
    // The preview for a column picker.
    let v = wasm::preview_profile_table_js(text, 2, JsValue::UNDEFINED).unwrap();
    assert_eq!(num(&v, "columns"), 3.0);
    assert_eq!(Array::from(&get(&v, "first_rows")).length(), 2);
    assert_eq!(num(&get(&v, "r_column"), "index"), 3.0);
    assert_eq!(get(&v, "sign").as_string().unwrap(), "height_up");
}

fn profile_view(p: &MeasuredProfile, filter: ContactFilter) -> wasm::ProfileView {
    wasm::ProfileView::new(p.x_mm().to_vec(), p.r_mm().to_vec(), js(&filter)).unwrap()
}

#[wasm_bindgen_test]
fn draws_the_three_charts_sharp_with_a_usable_mapping() {
    let ratio = 2.0;
    let mut calc = wasm::Calculator::new(TABLE1).unwrap();
    let out = calc.run(paper_scenario(TrackPath::CommonPole)).unwrap();
    for which in ["force", "displacements"] {
        let c = canvas(900, 300, ratio);
        let m = if which == "force" {
            out.draw_force(&c, ratio).unwrap()
        } else {
            out.draw_displacements(&c, ratio).unwrap()
        };
        let (w, h) = (c.width(), c.height());
        assert_eq!((w, h), (1800, 600));
        // The plotting area lies inside the canvas and spans 0–6 m.
        assert!(num(&m, "left_px") > 60.0 && num(&m, "right_px") < f64::from(w));
        assert!(num(&m, "x_left") <= 0.0 && num(&m, "x_right") >= 5.999);
        let px = pixels(&c);
        let blue = count(&px, w, (0, w), (0, h), curve_blue);
        assert!(blue > 2000, "{which}: curve pixels {blue}");
        let y_title = count(&px, w, (0, 60), (0, h), dark);
        assert!(y_title > 200, "{which}: y-axis title pixels {y_title}");
        c.remove();
    }
    // Force axis upward, displacement and profile axes drawn positive-down.
    let c = canvas(900, 300, ratio);
    let m = out.draw_force(&c, ratio).unwrap();
    assert!(num(&m, "y_top") > num(&m, "y_bottom"));
    let m = out.draw_displacements(&c, ratio).unwrap();
    assert!(num(&m, "y_top") < num(&m, "y_bottom"));
    let view = profile_view(&weld_profile(), ContactFilter::default());
    let m = view.draw(&c, ratio, Some(3), None, None).unwrap();
    assert!(num(&m, "y_top") < 0.0 && num(&m, "y_bottom") > 0.15);
    // The deepest filtered point sits at the dip (540 mm in the synthetic shape).
    assert!((view.deepest_x_mm() - 540.0).abs() <= 5.0);
    let m = view.draw(&c, ratio, None, Some(-0.1), Some(0.3)).unwrap();
    assert_eq!((num(&m, "y_top"), num(&m, "y_bottom")), (-0.1, 0.3));
    let err = view
        .draw(&c, ratio, None, Some(0.3), Some(-0.1))
        .err()
        .unwrap();
    assert!(field_and_message(err).1.contains("axis range"));
    c.remove();
}

#[wasm_bindgen_test]
fn draws_a_sweep_and_refuses_bad_ones() {
    let c = canvas(800, 300, 1.0);
    let speeds = vec![40.0, 60.0, 80.0];
    let m = wasm::draw_sweep(
        &c,
        1.0,
        "speed".into(),
        speeds.clone(),
        vec![112.0, 118.0, 123.0],
        100.0,
    )
    .unwrap();
    assert_eq!((num(&m, "x_left"), num(&m, "x_right")), (40.0, 80.0));
    let px = pixels(&c);
    assert!(count(&px, c.width(), (0, c.width()), (0, c.height()), curve_blue) > 500);
    let err = wasm::draw_sweep(
        &c,
        1.0,
        "weight".into(),
        speeds.clone(),
        vec![1.0; 3],
        100.0,
    )
    .err()
    .unwrap();
    assert_eq!(field_and_message(err).0, "kind");
    let err = wasm::draw_sweep(&c, 1.0, "position".into(), speeds, vec![1.0; 2], 100.0)
        .err()
        .unwrap();
    let (f, m) = field_and_message(err);
    assert_eq!(f, "chart");
    assert!(m.contains("3 x values but 2 y values"), "{m}");
    c.remove();
}

#[wasm_bindgen_test]
fn draws_the_fit_view_from_the_workers_data() {
    // The worker computes the view (the exact receptance against the fit)
    // and draws it as SVG, which the page shows.
    let out = wasm::fit_view(TABLE1).unwrap();
    let sections = Array::from(&get(&out, "sections"));
    assert_eq!(sections.length(), 2);
    assert_eq!(num(&sections.get(0), "x_m"), 0.0);
    assert!((num(&sections.get(1), "x_m") - 0.3).abs() < 1e-12);
    for k in 0..2 {
        let rms = num(&sections.get(k), "rms_relative_percent");
        assert!((0.0..50.0).contains(&rms), "rms {rms} %");
        let db = num(&sections.get(k), "magnitude_rms_db");
        assert!((0.0..3.0).contains(&db), "{db} dB");
    }
    // Drawn on the page's canvas.
    let c = canvas(900, 300, 2.0);
    wasm::draw_fit_view(&c, 2.0, out.clone()).unwrap();
    let px = pixels(&c);
    assert!(count(&px, c.width(), (0, c.width()), (0, c.height()), curve_blue) > 1000);
    c.remove();
    // And as SVG: four curves (exact and fit at two sections) and the axes.
    let svg = wasm::fit_view_svg(out, 900, 300).unwrap();
    assert!(svg.matches("<polyline").count() >= 4, "fit view curves");
    assert!(svg.contains("Receptance"), "no axis title");
    // The frequency axis is logarithmic: its decades 10, 100 and 1000 Hz are
    // labelled at equal steps (a linear axis would put 100 → 1000 ten times
    // as far as 10 → 100); 1 px: plotters rounds each position to a pixel.
    // (x, y) of each tick label `label` (the y axis has a "10" too).
    let texts = svg_texts(&svg);
    let at = |label: &str| -> Vec<(f64, f64)> {
        let attr = |attrs: &str, name: &str| -> f64 {
            let v = attrs.split(&format!(" {name}=\"")).nth(1).unwrap();
            v.split('"').next().unwrap().parse().unwrap()
        };
        let found: Vec<(f64, f64)> = texts
            .iter()
            .filter(|(_, t)| *t == label)
            .map(|(attrs, _)| (attr(attrs, "x"), attr(attrs, "y")))
            .collect();
        assert!(!found.is_empty(), "no tick label {label:?} in {texts:?}");
        found
    };
    // The frequency axis's labels: the lowest row of text.
    let bottom = |label: &str| {
        let p = at(label);
        p.into_iter()
            .fold((0.0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a })
    };
    let (x10, x100, x1000) = (bottom("10").0, bottom("100").0, bottom("1000").0);
    assert!(x10 < x100 && x100 < x1000, "{x10} {x100} {x1000}");
    assert!(
        ((x1000 - x100) - (x100 - x10)).abs() <= 1.0,
        "decades {x10}, {x100}, {x1000} px"
    );
    // The magnitudes' decades (nm/N) are labelled too, at equal steps.
    let y_of = |label: &str| at(label)[0].1;
    let (y01, y1) = (y_of("0.1"), y_of("1"));
    let y10 = at("10").iter().map(|p| p.1).fold(f64::MAX, f64::min);
    assert!(
        ((y01 - y1) - (y1 - y10)).abs() <= 1.0,
        "decades {y01}, {y1}, {y10} px"
    );
}

/// The `<text>` elements of an SVG document: (attributes, text).
fn svg_texts(svg: &str) -> Vec<(&str, &str)> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let (attrs, rest) = t.split_once('>')?;
            Some((attrs, rest.split_once("</text>")?.0.trim()))
        })
        .collect()
}

/// Each chart exports as an SVG document with its axis titles and curves;
/// an out-of-range size throws naming the field.
#[wasm_bindgen_test]
fn charts_export_as_svg() {
    let mut calc = wasm::Calculator::new(TABLE1).unwrap();
    let out = calc.run(paper_scenario(TrackPath::CommonPole)).unwrap();
    let view = profile_view(&weld_profile(), ContactFilter::default());
    let speeds = vec![40.0, 80.0, 120.0];
    let sweep = vec![120.0, 130.0, 140.0];
    let svgs = [
        (out.force_svg(900, 300).unwrap(), "Contact force f (kN)"),
        (
            out.displacements_svg(900, 300).unwrap(),
            "Displacement (mm), positive down",
        ),
        (view.svg(900, 330).unwrap(), "Dip r (mm), drawn down"),
        (
            wasm::sweep_svg(900, 300, "speed".into(), speeds, sweep, 100.0).unwrap(),
            "Speed V (km/h)",
        ),
        (
            wasm::fit_view_svg(wasm::fit_view(TABLE1).unwrap(), 900, 300).unwrap(),
            "Fitted track correa2012-table1: vector fit",
        ),
    ];
    for (svg, title) in &svgs {
        assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
        assert!(svg.contains(r#"width="9"#) || svg.contains(r#"width="900""#));
        assert!(svg.contains(title), "no {title:?} in the SVG");
        // Curves: plotters writes line series as <polyline> elements.
        assert!(svg.matches("<polyline").count() >= 1, "{title}: no curve");
        assert!(svg.trim_end().ends_with("</svg>"));
    }
    for (w, h) in [(50, 300), (900, 5000)] {
        let (f, m) = field_and_message(out.force_svg(w, h).unwrap_err());
        assert_eq!(f, "chart");
        assert!(m.contains("out of range"), "{m}");
    }
}

/// The series CSV of the page is the core's: one column order, the
/// scenario in its comment lines.
#[wasm_bindgen_test]
fn series_csv_is_the_cores() {
    let mut calc = wasm::Calculator::new(TABLE1).unwrap();
    let s = paper_scenario(TrackPath::CommonPole);
    let out = calc.run(s.clone()).unwrap();
    let csv = out.series_csv(s).unwrap();
    let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    assert_eq!(header, wheelrail::scenario::SERIES_COLUMNS.join(","));
    assert_eq!(csv.lines().filter(|l| !l.starts_with('#')).count(), 6002);
    assert!(
        csv.contains("\"speed_kmh\":80.0"),
        "the scenario is in the comments"
    );
}

// ---------------------------------------------------------------------------
// Weld assessment
// ---------------------------------------------------------------------------

/// A cosine dip of `depth_mm` over `length_mm` centred in 1 m, 5 mm samples.
fn cosine_dip(depth_mm: f64, length_mm: f64) -> MeasuredProfile {
    let x: Vec<f64> = (0..=200).map(|k| 5.0 * f64::from(k)).collect();
    let r = x
        .iter()
        .map(|&x| {
            let u = x - (500.0 - 0.5 * length_mm);
            if (0.0..=length_mm).contains(&u) {
                0.5 * depth_mm * (1.0 - (2.0 * std::f64::consts::PI * u / length_mm).cos())
            } else {
                0.0
            }
        })
        .collect();
    MeasuredProfile::new(x, r).unwrap()
}

/// The geometry figures cross the boundary as the core computes them; a
/// deeper dip fails the shipped band; bad criteria name their field.
#[wasm_bindgen_test]
fn assesses_the_profile_against_the_shipped_criteria() {
    let p = cosine_dip(0.1, 400.0);
    let mut view = profile_view(&p, ContactFilter::default());
    let s = js(&Scenario::default()); // 80 km/h, shipped criteria
    let a = view.assess(s.clone()).unwrap();
    let se = get(&a, "straightedge");
    // Straightedge on the level ends: rail low = −depth exactly.
    assert!((num(&se, "dip_low_mm") + 0.1).abs() < 1e-12);
    assert_eq!(get(&a, "pass").as_bool(), Some(true));
    let core = wheelrail::assess::assess_geometry(
        &p,
        80.0,
        &wheelrail::assess::Criteria::shipped().unwrap(),
        &Default::default(),
    )
    .unwrap();
    let g = get(&a, "gradient");
    assert_eq!(
        num(&g, "max_abs_slope_mrad"),
        core.gradient.max_abs_slope_mrad
    );
    assert_eq!(num(&a, "gradient_limit_mrad"), core.gradient_limit_mrad);
    assert!(
        get(&a, "band_source")
            .as_string()
            .unwrap()
            .contains("not values from an EN standard")
    );
    // The marks are drawn: the chart has a legend entry per mark, in the SVG.
    let svg = view.svg(900, 330).unwrap();
    assert!(svg.contains("1 m straightedge"), "no straightedge mark");
    assert!(svg.contains("max gradient"), "no gradient mark");
    assert!(
        svg.contains("straightedge reading -0.100 mm"),
        "no reading mark"
    );

    let mut deep = profile_view(&cosine_dip(0.3, 400.0), ContactFilter::default());
    let a = deep.assess(s.clone()).unwrap();
    assert_eq!(get(&a, "straightedge_pass").as_bool(), Some(false));
    assert_eq!(get(&a, "pass").as_bool(), Some(false));

    // Edited criteria: a gap between bands names the field under the
    // scenario's assessment.criteria.
    let c = wasm::shipped_criteria().unwrap();
    let bands = Array::from(&get(&get(&c, "bands"), "bands"));
    set(&bands.get(1), "from_kmh", 150.0);
    let edited = js(&Scenario::default());
    set(&get(&edited, "assessment"), "criteria", c);
    let (f, m) = field_and_message(deep.assess(edited).unwrap_err());
    assert_eq!(f, "assessment.criteria.bands.bands[1].from_kmh", "{m}");
    assert!(m.contains("must join without gap or overlap"), "{m}");
    // Non-object criteria and a bad speed.
    let bad = js(&Scenario::default());
    set(&get(&bad, "assessment"), "criteria", "strict");
    let (f, _) = field_and_message(deep.assess(bad).unwrap_err());
    assert!(f.starts_with("assessment.criteria"), "{f}");
    let slow = js(&Scenario::default());
    set(&slow, "speed_kmh", -5.0);
    let (f, m) = field_and_message(deep.assess(slow).unwrap_err());
    assert_eq!(
        (f.as_str(), m.as_str()),
        ("speed_kmh", "speed -5 km/h: must be > 0")
    );
    // Shorter than the 1 m straightedge: the weld is at fault.
    let mut short = profile_view(
        &MeasuredProfile::new(vec![0.0, 300.0, 600.0], vec![0.0, 0.1, 0.0]).unwrap(),
        ContactFilter::default(),
    );
    let (f, m) = field_and_message(short.assess(s).unwrap_err());
    assert_eq!(f, "weld", "{m}");
    assert!(m.contains("shorter than the 1000 mm straightedge"), "{m}");
}

/// The worst case over the bay equals the core's bay sweep; too few
/// positions and a smooth rail are refused with their field.
#[wasm_bindgen_test]
fn bay_sweep_matches_the_core() {
    let mut calc = wasm::Calculator::new(TABLE1).unwrap();
    let s = paper_scenario(TrackPath::CommonPole);
    let out = calc.bay_sweep(s.clone(), 9).unwrap();
    let set_ = CoefficientSet::from_json(TABLE1).unwrap();
    let track = MovingTrack::new(&set_.track_fit(), TrackForm::default()).unwrap();
    let core = wheelrail::scenario::bay_sweep(
        &track,
        &wheelrail::scenario::TrackFacts::of(&set_),
        &Scenario {
            weld: Some(WeldInput::inline(&weld_profile())),
            ..Scenario::default()
        },
        &Default::default(),
    )
    .unwrap();
    let worst = num(&out, "worst_max_force_kn");
    assert!((worst - core.worst_max_force_kn).abs() <= 1e-9 * core.worst_max_force_kn);
    assert_eq!(Array::from(&get(&out, "fractions")).length(), 9);
    let (f, m) = field_and_message(calc.bay_sweep(s.clone(), 3).unwrap_err());
    assert_eq!(
        (f.as_str(), m.as_str()),
        ("positions", "bay positions 3: must be at least 9")
    );
    set(&s, "weld", JsValue::NULL);
    let (f, m) = field_and_message(calc.bay_sweep(s, 9).unwrap_err());
    assert_eq!(f, "weld", "{m}");
}

/// The rolling-circle contact filter: a run on the core's rolling-circle
/// path of the weld, equal to a core run on that path; a bad radius names
/// its field.
#[wasm_bindgen_test]
fn rolling_circle_filter_runs_the_core_path() {
    let mut calc = wasm::Calculator::new(TABLE1).unwrap();
    let rolling = ContactFilter::RollingCircle { radius_mm: 460.0 };
    let s = paper_scenario(TrackPath::CommonPole);
    set(&s, "contact_filter", js(&rolling));
    let out = calc.run(s.clone()).unwrap();
    // The same run on the core: the weld replaced by its rolling-circle
    // path, no further filter.
    let set_ = CoefficientSet::from_json(TABLE1).unwrap();
    let l = set_.track.sleeper_spacing_m;
    let track = MovingTrack::new(&set_.track_fit(), TrackForm::default()).unwrap();
    let path =
        wheelrail::irregularity::rolling_circle(&weld_profile().chord_removed(), 460.0).unwrap();
    let weld = Weld {
        filter: ContactFilter::None,
        ..Weld::new(path, Placement::new(l, 0.0, 3, 1.0 - 0.1 / l).unwrap())
    };
    let run = Run {
        vehicle: Vehicle::paper(),
        irregularity: Irregularity::Weld(weld),
        speed_m_per_s: 80.0 / 3.6,
        x_start_m: 0.0,
        length_m: 6.0,
        output_step_m: 1e-3,
        method: wheelrail::simulate::moving::default_method(),
        solver: Default::default(),
    };
    let core = track.simulate(&run).unwrap();
    let f = out.force_kn().to_vec();
    let fc: Vec<f64> = core.series.force_kn();
    // Same inputs, same core code: equal within 1e-9 relative.
    assert!(worst_rel(&f, &fc, 1.0) < 1e-9);
    // It differs from the moving average run.
    let ma = calc.run(paper_scenario(TrackPath::CommonPole)).unwrap();
    assert!(worst_rel(&ma.force_kn().to_vec(), &f, 1.0) > 1e-6);
    // The profile view labels it.
    let view = profile_view(&weld_profile(), rolling);
    assert!(
        view.svg(900, 330)
            .unwrap()
            .contains("rolling circle, R = 460 mm")
    );
}

/// The page's earlier links and saved records open as scenarios.
#[wasm_bindgen_test]
fn old_links_open_as_scenarios() {
    let state = js_sys::JSON::parse(
        r#"{"fields": {"track": "pieringer2008.json", "speed_kmh": "120", "flat_on": "0",
            "weld_position_fraction_of_bay": "0.25", "filter_mm": "25"},
            "profile_text": "0:0,500:0.1,1000:0"}"#,
    )
    .unwrap();
    let s = wasm::scenario_from_legacy(state).unwrap();
    assert_eq!(
        get(&s, "track").as_string().as_deref(),
        Some("pieringer2008")
    );
    assert_eq!(num(&s, "speed_kmh"), 120.0);
    assert_eq!(num(&get(&s, "weld"), "position_fraction_of_bay"), 0.25);
    wasm::check_scenario(s.clone()).unwrap();
    // A document round-trips through its JSON text.
    let text: String = js_sys::JSON::stringify(&s).unwrap().into();
    let back = wasm::parse_scenario(&text).unwrap();
    assert_eq!(num(&back, "speed_kmh"), 120.0);
    let (f, _) = field_and_message(wasm::parse_scenario(r#"{"schema_version": 9}"#).unwrap_err());
    assert_eq!(f, "schema_version");
}

/// A deviations document as the page sends it.
fn deviations(json: &str) -> JsValue {
    js_sys::JSON::parse(json).unwrap()
}

#[wasm_bindgen_test]
fn stretch_hash_is_the_cores_key_and_names_a_bad_value() {
    use wheelrail::track::deviations::Deviations;
    let calc = wasm::Calculator::new(TABLE1).unwrap();
    let text = r#"{"schema_version": 1, "supports": [{"relative_sleeper": 1, "pad_stiffness_factor": 0.5},
        {"relative_sleeper": 0, "preset": "voided"}]}"#;
    let hash = calc.stretch_hash(deviations(text)).expect("hash");
    let table1 = CoefficientSet::from_json(TABLE1).unwrap();
    let core =
        wheelrail::coefficients::stretch_hash(&table1.track, &Deviations::from_json(text).unwrap());
    assert_eq!(hash, core);
    // The order the supports are listed in does not change the key (the page's cache).
    let swapped = r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "preset": "voided"},
        {"relative_sleeper": 1, "pad_stiffness_factor": 0.5}]}"#;
    assert_eq!(calc.stretch_hash(deviations(swapped)).unwrap(), hash);
    // A value out of range: the core's message, the field named.
    let bad = r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "pad_stiffness_factor": -1}]}"#;
    let (field, msg) = field_and_message(calc.stretch_hash(deviations(bad)).unwrap_err());
    assert_eq!(field, "deviations.supports[0].pad_stiffness_factor");
    assert!(msg.contains("supports[0].pad_stiffness_factor"), "{msg}");
    // The preset sets the ballast: a ballast factor with it is refused.
    let both = r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "preset": "voided", "ballast_stiffness_factor": 0.5}]}"#;
    let (field, _) = field_and_message(calc.stretch_hash(deviations(both)).unwrap_err());
    assert_eq!(field, "deviations.supports[0].ballast_stiffness_factor");
    // A periodic set has no stretch; a run with deviations asks for the fit.
    assert!(calc.stretch().unwrap().is_null());
    let mut calc = calc;
    let scenario = paper_scenario(TrackPath::CommonPole);
    set(&scenario, "deviations", deviations(text));
    let (field, _) = field_and_message(calc.run(scenario).err().expect("not fitted"));
    assert_eq!(field, "deviations");
    let described = wasm::describe_supports(deviations(text)).unwrap();
    assert_eq!(
        described,
        [
            "pad stiffness × 0.5",
            "voided (ballast stiffness and damping × 0.1)"
        ]
    );
}

#[wasm_bindgen_test]
fn the_default_deviations_are_the_cores_and_hash_like_any_other() {
    let d = wasm::default_deviations().unwrap();
    let text: String = js_sys::JSON::stringify(&d).unwrap().into();
    let core = wheelrail::scenario::supports::default_deviations();
    assert_eq!(
        wheelrail::track::deviations::Deviations::from_json(&text).unwrap(),
        core
    );
    // The page adds supports to it.
    let supports = js_sys::JSON::parse(r#"[{"relative_sleeper": 0, "preset": "voided"}]"#).unwrap();
    js_sys::Reflect::set(&d, &"supports".into(), &supports).unwrap();
    let calc = wasm::Calculator::new(TABLE1).unwrap();
    let table1 = CoefficientSet::from_json(TABLE1).unwrap();
    let with = wheelrail::track::deviations::Deviations::from_json(
        r#"{"schema_version": 1, "supports": [{"relative_sleeper": 0, "preset": "voided"}]}"#,
    )
    .unwrap();
    assert_eq!(
        calc.stretch_hash(d).unwrap(),
        wheelrail::coefficients::stretch_hash(&table1.track, &with)
    );
}

#[wasm_bindgen_test]
fn differences_name_the_supports_and_p2() {
    let on_screen = paper_scenario(TrackPath::CommonPole);
    let pinned = paper_scenario(TrackPath::CommonPole);
    set(
        &pinned,
        "deviations",
        deviations(
            r#"{"schema_version": 1, "supports": [{"relative_sleeper": 1, "preset": "voided"}]}"#,
        ),
    );
    let d = wasm::scenario_differences(pinned.clone(), on_screen.clone()).unwrap();
    let d: js_sys::Array = d.dyn_into().unwrap();
    assert_eq!(d.length(), 1);
    let first = d.get(0);
    let get = |k: &str| {
        js_sys::Reflect::get(&first, &k.into())
            .unwrap()
            .as_string()
            .unwrap()
    };
    assert_eq!(get("input"), "deviations");
    assert!(
        get("text").starts_with("supports: sleeper +1 voided"),
        "{}",
        get("text")
    );
    // The same inputs: nothing.
    let same = wasm::scenario_differences(on_screen.clone(), on_screen.clone()).unwrap();
    assert_eq!(same.dyn_into::<js_sys::Array>().unwrap().length(), 0);
    // A bad document names its field.
    let bad = js_sys::JSON::parse(r#"{"schema_version": 1, "speed_kmh": "fast"}"#).unwrap();
    let (field, _) = field_and_message(wasm::scenario_differences(bad, on_screen).unwrap_err());
    assert_eq!(field, "speed_kmh");
}

#[wasm_bindgen_test]
fn a_flat_only_position_sweep_stays_current_when_the_flat_moves() {
    let flat = |fraction: f64| {
        js_sys::JSON::parse(&format!(
            r#"{{"schema_version": 1, "flat": {{"depth_mm": 1, "length_mm": 100, "position_fraction_of_bay": {fraction}}}}}"#
        ))
        .unwrap()
    };
    let position: JsValue = "position".into();
    let speed: JsValue = "speed".into();
    assert!(wasm::sweep_is_current(position.clone(), flat(0.0), flat(0.4)).unwrap());
    assert!(!wasm::sweep_is_current(speed, flat(0.0), flat(0.4)).unwrap());
    let (field, _) = field_and_message(
        wasm::sweep_is_current("sideways".into(), flat(0.0), flat(0.0)).unwrap_err(),
    );
    assert_eq!(field, "kind");
}

/// Whether a vehicle's result still holds is the core's rule
/// (`changed_inputs`), not the text of the two scenarios: the same inputs
/// written in another order are the same run; another wheel offset is not.
#[wasm_bindgen_test]
fn the_same_inputs_are_those_the_core_compares() {
    let doc = |text: &str| js_sys::JSON::parse(text).unwrap();
    let drawn = doc(
        r#"{"schema_version": 1, "speed_kmh": 80, "vehicle": {"wheels": [{"offset_m": 0}, {"offset_m": 2.5}]}}"#,
    );
    let reordered = doc(
        r#"{"vehicle": {"wheels": [{"offset_m": 0}, {"offset_m": 2.5}]}, "speed_kmh": 80, "schema_version": 1}"#,
    );
    let moved = doc(
        r#"{"schema_version": 1, "speed_kmh": 80, "vehicle": {"wheels": [{"offset_m": 0}, {"offset_m": 2.56}]}}"#,
    );
    let text = |v: &JsValue| js_sys::JSON::stringify(v).unwrap().as_string();
    assert_ne!(text(&drawn), text(&reordered));
    assert!(wasm::same_inputs(drawn.clone(), reordered).unwrap());
    assert!(!wasm::same_inputs(drawn.clone(), moved).unwrap());
    let bad = doc(r#"{"schema_version": 1, "speed_kmh": "fast"}"#);
    let (field, _) = field_and_message(wasm::same_inputs(bad, drawn).unwrap_err());
    assert_eq!(field, "speed_kmh");
}

/// The page's wheel names are the core's.
#[wasm_bindgen_test]
fn wheel_names_are_the_cores() {
    let offsets = [0.0, 2.56, 5.0];
    let names = wasm::wheel_names(offsets.to_vec());
    assert_eq!(names[..2], ["wheel 1 (leading)", "wheel 2, 2.56 m behind"]);
    for (i, &x) in offsets.iter().enumerate() {
        assert_eq!(names[i], wheelrail::scenario::view::wheel_name(i, x));
    }
}
