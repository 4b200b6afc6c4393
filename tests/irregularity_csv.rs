//! Profile CSV parser: formats, units, sign switch, typed errors with line
//! numbers, and a property test that it never panics.

use wheelrail::irregularity::{
    CsvError, CsvOptions, LengthUnit, SignConvention, parse_profile_csv,
};

fn parse(text: &str) -> Result<wheelrail::irregularity::MeasuredProfile, CsvError> {
    parse_profile_csv(text, &CsvOptions::default())
}

#[test]
fn header_comments_blank_lines_and_separators() {
    let text = "\u{feff}# measured weld, r positive = dip\n\
                position (mm), dip (mm)\n\
                \n\
                0, 0.0\r\n\
                1;0.05\n\
                2\t0.1\n\
                # a comment in the middle\n\
                3   0.15\n\
                \n\
                4 ,  -0.2e-1  \n";
    let p = parse(text).unwrap();
    assert_eq!(p.x_mm(), &[0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_eq!(p.r_mm(), &[0.0, 0.05, 0.1, 0.15, -0.02]);
}

#[test]
fn several_header_lines_are_skipped() {
    let p = parse("Weld 17\nx_mm,r_mm\n0,0\n5,0.1\n10,0\n").unwrap();
    assert_eq!(p.x_mm(), &[0.0, 5.0, 10.0]);
}

#[test]
fn spacing_1mm_and_5mm() {
    for dx in [1usize, 5] {
        let text: String = (0..=1000)
            .step_by(dx)
            .map(|x| format!("{x},{}\n", 1e-4 * x as f64))
            .collect();
        let p = parse(&text).unwrap();
        assert_eq!(p.x_mm().len(), 1000 / dx + 1);
        assert_eq!(p.length_mm(), 1000.0);
        assert!((p.r_at_mm(502.5) - 0.05025).abs() < 1e-12);
    }
}

#[test]
fn metres_and_height_up() {
    let opts = CsvOptions {
        x_unit: LengthUnit::Metres,
        r_unit: LengthUnit::Metres,
        sign: SignConvention::HeightUp,
    };
    // Height positive up: a dip is negative in the file, positive once read.
    let p = parse_profile_csv("x_m,z_m\n0.0,0\n0.5,-0.0002\n1.0,0\n", &opts).unwrap();
    assert_eq!(p.x_mm(), &[0.0, 500.0, 1000.0]);
    assert!((p.r_mm()[1] - 0.2).abs() < 1e-12);
    assert_eq!(p.r_mm()[0], 0.0);
    // x in m, r in mm.
    let opts = CsvOptions {
        x_unit: LengthUnit::Metres,
        ..CsvOptions::default()
    };
    let p = parse_profile_csv("0,0\n0.001,0.3\n", &opts).unwrap();
    assert_eq!(p.x_mm(), &[0.0, 1.0]);
    assert_eq!(p.r_mm(), &[0.0, 0.3]);
}

#[test]
fn errors_name_the_line() {
    assert_eq!(
        parse("x,r\n0,0\n2,0\n1,0\n").unwrap_err(),
        CsvError::UnsortedX {
            line: 4,
            previous_line: 3,
            x_mm: 1.0,
            previous_x_mm: 2.0
        }
    );
    assert_eq!(
        parse("0,0\n\n1,0\n1,0.5\n").unwrap_err(),
        CsvError::DuplicateX {
            line: 4,
            previous_line: 3,
            x_mm: 1.0
        }
    );
    assert_eq!(
        parse("0,0\n1,NaN\n").unwrap_err(),
        CsvError::NonFinite {
            line: 2,
            column: 2,
            text: "NaN".into()
        }
    );
    assert_eq!(
        parse("0,0\ninf,1\n").unwrap_err(),
        CsvError::NonFinite {
            line: 2,
            column: 1,
            text: "inf".into()
        }
    );
    // Overflow on unit conversion is caught too.
    let opts = CsvOptions {
        x_unit: LengthUnit::Metres,
        ..CsvOptions::default()
    };
    assert!(matches!(
        parse_profile_csv("0,0\n1e307,0\n", &opts).unwrap_err(),
        CsvError::NonFinite {
            line: 2,
            column: 1,
            ..
        }
    ));
    // Text after the data started is an error, not a header.
    assert_eq!(
        parse("x,r\n0,0\nend of data\n").unwrap_err(),
        CsvError::NotANumber {
            line: 3,
            column: 1,
            text: "end".into()
        }
    );
    // A numeric x with a bad r is an error even on the first line (a typo,
    // not a header).
    assert_eq!(
        parse("0,0.O1\n1,0\n").unwrap_err(),
        CsvError::NotANumber {
            line: 1,
            column: 2,
            text: "0.O1".into()
        }
    );
    // Decimal commas split into extra columns.
    assert_eq!(
        parse("0;0,25\n1;0,5\n").unwrap_err(),
        CsvError::TooManyColumns { line: 1, found: 3 }
    );
    assert_eq!(
        parse("0,0\n1\n").unwrap_err(),
        CsvError::TooFewColumns { line: 2, found: 1 }
    );
    assert_eq!(
        parse("x,r\n0,0\n").unwrap_err(),
        CsvError::TooFewPoints { found: 1 }
    );
    assert_eq!(parse("").unwrap_err(), CsvError::TooFewPoints { found: 0 });
    // Messages carry the line.
    let msg = parse("0,0\n2,0\n1,0\n").unwrap_err().to_string();
    assert!(msg.contains("line 3"), "{msg}");
}

#[cfg(not(target_arch = "wasm32"))]
mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Arbitrary text: an error or a valid profile, never a panic.
        #[test]
        fn never_panics_on_arbitrary_text(text in "\\PC*") {
            if let Ok(p) = parse(&text) {
                prop_assert!(p.x_mm().len() >= 2);
                prop_assert!(p.x_mm().windows(2).all(|w| w[0] < w[1]));
            }
        }

        /// Text made of number-like tokens and separators, closer to real input.
        #[test]
        fn never_panics_on_number_soup(
            text in "([0-9eE+\\-.,;\t #xNaninf]{0,12}\n){0,20}",
            metres in any::<bool>(),
            up in any::<bool>(),
        ) {
            let opts = CsvOptions {
                x_unit: if metres { LengthUnit::Metres } else { LengthUnit::Millimetres },
                r_unit: LengthUnit::Millimetres,
                sign: if up { SignConvention::HeightUp } else { SignConvention::DipPositive },
            };
            if let Ok(p) = parse_profile_csv(&text, &opts) {
                prop_assert!(p.x_mm().iter().chain(p.r_mm()).all(|v| v.is_finite()));
                prop_assert!(p.x_mm().windows(2).all(|w| w[0] < w[1]));
            }
        }

        /// Sorted numeric rows always parse back to the same values.
        #[test]
        fn round_trip(rows in proptest::collection::vec(-1e3f64..1e3, 2..50)) {
            let text: String = rows
                .iter()
                .enumerate()
                .map(|(i, r)| format!("{},{r}\n", i as f64 * 0.5))
                .collect();
            let p = parse(&text).unwrap();
            prop_assert_eq!(p.r_mm(), &rows[..]);
        }
    }
}
