//! Profile table reader: quoted fields (a delimiter inside quotes) read
//! like the plain file, and every unit a header names is converted (against
//! its closed-form factor) or refused naming it, never ignored; an inch
//! file gives its millimetre original's samples and largest force.
#![cfg(not(target_arch = "wasm32"))]

use approx::assert_relative_eq;
use wheelrail::fixtures::shipped_set;
use wheelrail::irregularity::{
    CsvError, CsvOptions, LengthUnit, MeasuredProfile, ProfileRead, Source, preview_profile_table,
    read_profile,
};
use wheelrail::scenario::{Calculator, Scenario, WeldInput};

fn read(text: &str) -> ProfileRead {
    read_profile(text, &CsvOptions::default()).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn quoted_fields_read_like_the_plain_file() {
    // (delimiter, decimal mark): a comma-delimited table uses points.
    for (d, comma) in [
        (",", false),
        (";", true),
        (";", false),
        ("\t", true),
        ("\t", false),
    ] {
        let num = |v: &str| {
            if comma {
                v.replace('.', ",")
            } else {
                v.to_string()
            }
        };
        let rows = [
            ("0", "0"),
            ("0.5", "0.1"),
            ("1.5", "-0.25"),
            ("2.5", "0.125"),
        ];
        let plain: String = std::iter::once(format!("x mm{d}r mm\n"))
            .chain(
                rows.iter()
                    .map(|(x, r)| format!("{}{d}{}\n", num(x), num(r))),
            )
            .collect();
        let quoted: String = std::iter::once(format!("\"x, mm\"{d}\"r, mm\"\n"))
            .chain(
                rows.iter()
                    .map(|(x, r)| format!("\"{}\"{d}\"{}\"\n", num(x), num(r))),
            )
            .collect();
        let (p, mut q) = (read(&plain), read(&quoted));
        let case = format!("delimiter {d:?}, decimal comma {comma}");
        assert_eq!(q.profile, p.profile, "{case}");
        assert_eq!(p.profile.x_mm(), &[0.0, 0.5, 1.5, 2.5], "{case}");
        assert_eq!(p.profile.r_mm(), &[0.0, 0.1, -0.25, 0.125], "{case}");
        // The same report, but for the names as written.
        assert_eq!(
            q.report.header.as_deref(),
            Some(&["x, mm".to_string(), "r, mm".to_string()][..]),
            "{case}"
        );
        q.report.header = p.report.header.clone();
        q.report.x_column.name = p.report.x_column.name.clone();
        q.report.r_column.name = p.report.r_column.name.clone();
        q.report.sign_reason = q.report.sign_reason.replace("r, mm", "r mm");
        assert_eq!(q.report, p.report, "{case}");
        assert_eq!(q.report.x_unit_source, Source::Header, "{case}");
    }
}

/// Each unit's closed-form factor, mm per unit (exact by definition: the
/// international inch is 25.4 mm, the foot 12 in, the thou 0.001 in).
const UNITS: &[(&str, f64, LengthUnit)] = &[
    ("mm", 1.0, LengthUnit::Millimetres),
    ("millimetres", 1.0, LengthUnit::Millimetres),
    ("m", 1e3, LengthUnit::Metres),
    ("cm", 10.0, LengthUnit::Centimetres),
    ("dm", 100.0, LengthUnit::Decimetres),
    ("µm", 1e-3, LengthUnit::Micrometres),
    ("μm", 1e-3, LengthUnit::Micrometres),
    ("um", 1e-3, LengthUnit::Micrometres),
    ("nm", 1e-6, LengthUnit::Nanometres),
    ("in", 25.4, LengthUnit::Inches),
    ("inch", 25.4, LengthUnit::Inches),
    ("inches", 25.4, LengthUnit::Inches),
    ("ft", 12.0 * 25.4, LengthUnit::Feet),
    ("feet", 12.0 * 25.4, LengthUnit::Feet),
    ("thou", 0.001 * 25.4, LengthUnit::Thou),
    ("mil", 0.001 * 25.4, LengthUnit::Thou),
];

#[test]
fn every_header_style_converts_every_unit() {
    for &(u, factor, unit) in UNITS {
        let styles = [
            format!("x_{u},r_{u}\n"),
            format!("x ({u}),r ({u})\n"),
            format!("x [{u}],r [{u}]\n"),
            format!("\"x, {u}\",\"r, {u}\"\n"),
            format!("x in {u};r in {u}\n"),
            format!("x;r\n{u};{u}\n"),
            format!("x ({u})  r ({u})\n"),
        ];
        for header in styles {
            let d = if header.contains(';') {
                ";"
            } else if header.contains(',') {
                ","
            } else {
                " "
            };
            let text = format!("{header}1.5{d}0.25\n2.5{d}0.5\n");
            let r = read(&text);
            // One multiplication per value: within an ulp of the closed form.
            for (got, want) in r.profile.x_mm().iter().zip([1.5, 2.5]) {
                assert_relative_eq!(*got, want * factor, max_relative = 1e-15);
            }
            for (got, want) in r.profile.r_mm().iter().zip([0.25, 0.5]) {
                assert_relative_eq!(*got, want * factor, max_relative = 1e-15);
            }
            assert_eq!((r.report.x_unit, r.report.r_unit), (unit, unit), "{text}");
            assert_eq!(r.report.x_unit_source, Source::Header, "{text}");
        }
    }
    // The inch and foot symbols (a semicolon export: no quoting needed).
    for (h, factor) in [
        ("x (\");r (\")", 25.4),
        ("x [′];r [′]", 304.8),
        ("x\";r\"", 25.4),
    ] {
        let r = read(&format!("{h}\n1;0.5\n2;1\n"));
        assert_eq!(r.profile.x_mm(), &[factor, 2.0 * factor], "{h}");
    }
}

#[test]
fn unknown_and_unconverted_units_are_refused_naming_them() {
    for (header, unit) in [
        ("x [yd],r [mm]", "yd"),
        ("x [parsec],r [mm]", "parsec"),
        ("x (furlong),r (mm)", "furlong"),
        ("x_km,r_mm", "km"),
        ("x (°),r (mm)", "°"),
        ("x;r\nyd;mm", "yd"),
    ] {
        let d = if header.contains(';') { ";" } else { "," };
        let text = format!("{header}\n1{d}0.1\n2{d}0.2\n");
        let e = read_profile(&text, &CsvOptions::default()).unwrap_err();
        assert!(
            matches!(&e, CsvError::UnsupportedUnit { unit: u, column: 1, option: "x_unit", .. } if u == unit),
            "{header}: {e:?}"
        );
        let m = e.to_string();
        assert!(
            m.contains(&format!("'{unit}'")) && m.contains("column 1 (\""),
            "{m}"
        );
        // The option overrides a wrong header.
        let opts = CsvOptions {
            x_unit: Some(LengthUnit::Millimetres),
            ..CsvOptions::default()
        };
        assert_eq!(
            read_profile(&text, &opts)
                .expect("with the option")
                .profile
                .x_mm(),
            &[1.0, 2.0]
        );
    }
    // An r unit too, naming the r column.
    let e = read_profile("x_mm,r_yd\n1,0.1\n2,0.2\n", &CsvOptions::default()).unwrap_err();
    assert!(
        matches!(&e, CsvError::UnsupportedUnit { unit, column: 2, option: "r_unit", .. } if unit == "yd"),
        "{e:?}"
    );
}

#[test]
fn names_that_only_look_like_units_are_not_units() {
    // `in`, `index`, `m` alone are names, not units; `x in mm` is mm.
    for (header, xu, ru) in [
        ("x,in", Source::Default, Source::Default),
        ("in,r", Source::Default, Source::Default),
        ("x,m", Source::Default, Source::Default),
        ("x in mm,r in mm", Source::Header, Source::Header),
        ("x (left),r (right)", Source::Default, Source::Default),
        ("x_index,r", Source::Default, Source::Default),
    ] {
        let r = read(&format!("{header}\n1,0.1\n2,0.2\n"));
        assert_eq!(r.profile.x_mm(), &[1.0, 2.0], "{header}");
        assert_eq!(r.profile.r_mm(), &[0.1, 0.2], "{header}");
        assert_eq!(
            (r.report.x_unit_source, r.report.r_unit_source),
            (xu, ru),
            "{header}"
        );
        assert_eq!(r.report.x_unit, LengthUnit::Millimetres, "{header}");
    }
    // An index column beside x is not read as inches, nor as x.
    let r = read("index,x_in,r_in\n0,1,0.001\n1,2,0.002\n");
    assert_eq!(r.report.x_column.index, 2);
    assert_eq!(r.report.x_unit, LengthUnit::Inches);
    assert_eq!(r.profile.x_mm(), &[25.4, 50.8]);
}

fn shipped_mm() -> String {
    let path = format!(
        "{}/data/welds/synthetic-dip-0.15mm-1mm.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("shipped weld")
}

/// The shipped millimetre weld written in inches, as a trolley would.
fn in_inches(p: &MeasuredProfile) -> String {
    let mut t = String::from("x_in,r_in\n");
    for (x, r) in p.x_mm().iter().zip(p.r_mm()) {
        t.push_str(&format!("{},{}\n", x / 25.4, r / 25.4));
    }
    t
}

fn largest_force_kn(p: &MeasuredProfile) -> f64 {
    let mut calc = Calculator::new(shipped_set("correa2012-table1"));
    let s = Scenario {
        weld: Some(WeldInput::inline(p)),
        ..Scenario::default()
    };
    calc.run(&s).expect("run").summary.max_force_kn
}

#[test]
fn an_inch_file_gives_its_millimetre_original() {
    let mm = read(&shipped_mm()).profile;
    let text = in_inches(&mm);
    let inches = read(&text);
    assert_eq!(inches.report.x_unit, LengthUnit::Inches);
    assert_eq!(inches.report.r_unit, LengthUnit::Inches);
    // Written with the shortest round-trip digits, divided and multiplied
    // by 25.4: a few ulps.
    for (a, b) in inches.profile.x_mm().iter().zip(mm.x_mm()) {
        assert_relative_eq!(*a, *b, max_relative = 1e-12);
    }
    for (a, b) in inches.profile.r_mm().iter().zip(mm.r_mm()) {
        assert_relative_eq!(*a, *b, max_relative = 1e-12, epsilon = 1e-15);
    }
    let (f_mm, f_in) = (largest_force_kn(&mm), largest_force_kn(&inches.profile));
    // Samples equal to 1e-12: the run agrees far below the 1e-9 to which
    // the CLI and the page are held.
    assert_relative_eq!(f_in, f_mm, max_relative = 1e-9);
    // Read as millimetres (the unit ignored), the force is another one.
    let misread = read_profile(
        &text,
        &CsvOptions {
            x_unit: Some(LengthUnit::Millimetres),
            r_unit: Some(LengthUnit::Millimetres),
            ..CsvOptions::default()
        },
    )
    .expect("forced mm")
    .profile;
    let f_misread = largest_force_kn(&misread);
    assert!(
        (f_misread - f_mm).abs() > 0.01 * f_mm,
        "{f_misread} vs {f_mm} kN"
    );
}

#[test]
fn the_preview_reports_the_units_it_read() {
    let p = preview_profile_table("x_in,r_thou\n1,2\n2,3\n", &CsvOptions::default(), 5)
        .expect("preview");
    assert_eq!(
        (p.x_unit, p.x_unit_source),
        (LengthUnit::Inches, Source::Header)
    );
    assert_eq!(
        (p.r_unit, p.r_unit_source),
        (LengthUnit::Thou, Source::Header)
    );
    assert_eq!(
        p.column_units,
        vec![Some(LengthUnit::Inches), Some(LengthUnit::Thou)]
    );
    // A refused unit: the note names it.
    let p =
        preview_profile_table("x [yd],r\n1,2\n2,3\n", &CsvOptions::default(), 5).expect("preview");
    assert!(
        p.columns_note
            .as_deref()
            .is_some_and(|n| n.contains("'yd'")),
        "{p:?}"
    );
    assert_eq!(p.column_units, vec![None, None]);
}
