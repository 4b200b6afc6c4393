//! Profile table reader: the layouts engineers have (delimiters, decimal
//! commas, extra columns, units and sign from the header), the report,
//! plausibility warnings, ambiguity refused, typed errors naming line and
//! column, limits, and properties (round trip in every locale and layout,
//! never panics).
#![cfg(not(target_arch = "wasm32"))]

use wheelrail::irregularity::{
    ColumnRef, CsvError, CsvOptions, DecimalMark, Delimiter, LengthUnit, MeasuredProfile,
    ProfileRead, SignConvention, Source, WarningCode, parse_profile_csv, preview_profile_table,
    read_profile,
};

fn parse(text: &str) -> Result<MeasuredProfile, CsvError> {
    parse_profile_csv(text, &CsvOptions::default())
}

fn read(text: &str) -> ProfileRead {
    read_profile(text, &CsvOptions::default()).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn codes(r: &ProfileRead) -> Vec<WarningCode> {
    r.report.warnings.iter().map(|w| w.code).collect()
}

/// Exact decimal values read back: parsing "0.05" gives the nearest double,
/// the same as the literal 0.05, so equality is exact.
#[test]
fn header_comments_blank_lines_and_separators() {
    let text = "\u{feff}# measured weld, r positive = dip\n\
                position (mm), dip (mm)\n\
                \n\
                0, 0.0\r\n\
                1,0.05\n\
                // a comment in the middle\n\
                2 ,\t0.1\n\
                # another one\n\
                3,   0.15\n\
                \n\
                4 ,  -0.2e-1  \n";
    let r = read(text);
    assert_eq!(r.profile.x_mm(), &[0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_eq!(r.profile.r_mm(), &[0.0, 0.05, 0.1, 0.15, -0.02]);
    assert_eq!(r.report.header_line, Some(2));
    assert_eq!(r.report.delimiter, Delimiter::Comma);
    // 2 comments, 2 blank lines, 1 `//` comment and the header.
    assert_eq!(r.report.skipped_lines, 6);
    assert_eq!(r.report.data_lines, 5);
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
        // Linear interpolation between exact samples: round-off only.
        assert!((p.r_at_mm(502.5) - 0.05025).abs() < 1e-12);
    }
}

#[test]
fn metres_and_height_up() {
    let opts = CsvOptions {
        x_unit: Some(LengthUnit::Metres),
        r_unit: Some(LengthUnit::Metres),
        sign: Some(SignConvention::HeightUp),
        ..CsvOptions::default()
    };
    // Height positive up: a dip is negative in the file, positive once read.
    let p = parse_profile_csv("x_m,z_m\n0.0,0\n0.5,-0.0002\n1.0,0\n", &opts).unwrap();
    assert_eq!(p.x_mm(), &[0.0, 500.0, 1000.0]);
    // 0.0002 m × 1000: one rounding of the product.
    assert!((p.r_mm()[1] - 0.2).abs() < 1e-12);
    assert_eq!(p.r_mm()[0], 0.0);
    // x in m, r in mm.
    let opts = CsvOptions {
        x_unit: Some(LengthUnit::Metres),
        ..CsvOptions::default()
    };
    let p = parse_profile_csv("0,0\n0.001,0.3\n", &opts).unwrap();
    assert_eq!(p.x_mm(), &[0.0, 1.0]);
    assert_eq!(p.r_mm(), &[0.0, 0.3]);
}

// ---------------------------------------------------------------------------
// Layouts
// ---------------------------------------------------------------------------

#[test]
fn semicolon_and_decimal_comma() {
    let r = read("x [mm];r [mm]\n0;0,25\n1,5;-0,5\n3;1e-3\n");
    assert_eq!(r.profile.x_mm(), &[0.0, 1.5, 3.0]);
    assert_eq!(r.profile.r_mm(), &[0.25, -0.5, 1e-3]);
    assert_eq!(r.report.delimiter, Delimiter::Semicolon);
    assert_eq!(r.report.decimal, DecimalMark::Comma);
    assert_eq!(r.report.decimal_source, Source::Detected);
    // A spreadsheet's trailing semicolons and empty rows.
    let r = read("x;r;\n0;0,1;\n;;\n10;0,2;\n");
    assert_eq!(r.profile.r_mm(), &[0.1, 0.2]);
    assert_eq!(r.report.columns, 2);
}

#[test]
fn tab_and_decimal_comma() {
    // A German export: the height (Höhe) is up positive, so negated.
    let r = read("Position\tHöhe\n0\t-0,125\n2,5\t-0,25\n5\t0\n");
    assert_eq!(r.report.delimiter, Delimiter::Tab);
    assert_eq!(r.report.decimal, DecimalMark::Comma);
    assert_eq!(r.report.sign, SignConvention::HeightUp);
    assert_eq!(r.profile.x_mm(), &[0.0, 2.5, 5.0]);
    assert_eq!(r.profile.r_mm(), &[0.125, 0.25, -0.0]);
    // Whitespace with decimal commas.
    let r = read("0,0 0,5\n1,5 0,25\n");
    assert_eq!(r.report.delimiter, Delimiter::Whitespace);
    assert_eq!(r.profile.x_mm(), &[0.0, 1.5]);
    assert_eq!(r.profile.r_mm(), &[0.5, 0.25]);
}

#[test]
fn index_x_r_three_columns() {
    // The index column (0, 1, 2) is not x: the header names x.
    let r = read("index,x_mm,r_mm\n0,100,0.1\n1,105,0.2\n2,110,0.1\n");
    assert_eq!(r.profile.x_mm(), &[100.0, 105.0, 110.0]);
    assert_eq!(r.report.x_column.index, 2);
    assert_eq!(r.report.x_column.source, Source::Header);
    assert_eq!(r.report.r_column.index, 3);
    assert_eq!(r.report.ignored_columns, vec![1]);
    // Two position-like names: the one holding consecutive integers is an index.
    let r = read("s;distance;dip\n1;0,0;0,1\n2;2,5;0,2\n3;5,0;0\n");
    assert_eq!(r.report.x_column.index, 2);
    assert_eq!(r.profile.x_mm(), &[0.0, 2.5, 5.0]);
    // Without a header, three columns are refused, naming the options.
    let e = parse("0,100,0.1\n1,105,0.2\n").unwrap_err();
    assert!(matches!(e, CsvError::ColumnsNotGiven { .. }), "{e:?}");
    let m = e.to_string();
    assert!(
        m.contains("3 columns and no header") && m.contains("x_column") && m.contains("--x-col"),
        "{m}"
    );
    // Given the columns, it reads.
    let opts = CsvOptions {
        x_column: Some(ColumnRef::Index(2)),
        r_column: Some(ColumnRef::Index(3)),
        ..CsvOptions::default()
    };
    let p = parse_profile_csv("0,100,0.1\n1,105,0.2\n", &opts).unwrap();
    assert_eq!(p.x_mm(), &[100.0, 105.0]);
    assert_eq!(p.r_mm(), &[0.1, 0.2]);
}

#[test]
fn x_left_right_by_name_and_by_index() {
    let text = "x (mm),left rail (mm),right rail (mm)\n0,0.1,0.3\n5,0.2,0.4\n";
    // Two candidates for r: refused, listing them.
    let e = parse(text).unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("several columns could be r") && m.contains("\"right rail (mm)\" (3)"),
        "{m}"
    );
    for r_column in [
        ColumnRef::Name("RIGHT".into()),
        ColumnRef::Name("right rail (mm)".into()),
        ColumnRef::Name("right rail".into()),
        ColumnRef::Index(3),
    ] {
        let opts = CsvOptions {
            r_column: Some(r_column.clone()),
            ..CsvOptions::default()
        };
        let r = read_profile(text, &opts).unwrap();
        assert_eq!(r.profile.r_mm(), &[0.3, 0.4], "{r_column:?}");
        assert_eq!(r.report.r_column.source, Source::Option);
        assert_eq!(r.report.r_column.name.as_deref(), Some("right rail (mm)"));
        assert_eq!(r.report.x_column.index, 1);
        assert_eq!(r.report.ignored_columns, vec![2]);
    }
    // A prefix matching two columns, an unknown name, a bad number.
    let with = |c: ColumnRef| {
        parse_profile_csv(
            text,
            &CsvOptions {
                r_column: Some(c),
                ..CsvOptions::default()
            },
        )
        .unwrap_err()
    };
    assert!(matches!(
        with(ColumnRef::Name("x (mm),".into())),
        CsvError::UnknownColumn { .. }
    ));
    // A unique prefix reads ("r" → "right rail (mm)"); two matches do not.
    let opts = CsvOptions {
        r_column: Some(ColumnRef::Name("r".into())),
        ..CsvOptions::default()
    };
    assert_eq!(parse_profile_csv(text, &opts).unwrap().r_mm(), &[0.3, 0.4]);
    let e = parse_profile_csv(
        "x,r1,r2
0,1,2
1,2,3
",
        &opts,
    )
    .unwrap_err();
    assert!(matches!(e, CsvError::AmbiguousColumn { .. }), "{e:?}");
    assert!(e.to_string().contains("\"r1\" (2), \"r2\" (3)"), "{e}");
    assert_eq!(
        with(ColumnRef::Index(4)),
        CsvError::ColumnOutOfRange {
            option: "r_column",
            index: 4,
            columns: 3
        }
    );
    assert!(matches!(
        with(ColumnRef::Index(0)),
        CsvError::ColumnOutOfRange { .. }
    ));
    let same = CsvOptions {
        x_column: Some(ColumnRef::Name("x".into())),
        r_column: Some(ColumnRef::Index(1)),
        ..CsvOptions::default()
    };
    assert!(matches!(
        parse_profile_csv(text, &same).unwrap_err(),
        CsvError::SameColumn { column: 1, .. }
    ));
    // JSON: a number or a name.
    let o: CsvOptions = serde_json::from_str(r#"{"x_column": 1, "r_column": "right"}"#).unwrap();
    assert_eq!(o.x_column, Some(ColumnRef::Index(1)));
    assert_eq!(o.r_column, Some(ColumnRef::Name("right".into())));
}

#[test]
fn units_from_each_header_token_style() {
    // (header, x scale to mm, r scale to mm)
    let cases = [
        ("x [mm],r [mm]", 1.0, 1.0),
        ("x [m],r [mm]", 1e3, 1.0),
        ("x (mm),r (µm)", 1.0, 1e-3),
        ("x (mm),r (um)", 1.0, 1e-3),
        ("x(m),r(μm)", 1e3, 1e-3),
        ("x_mm,r_um", 1.0, 1e-3),
        ("x_m,r_mm", 1e3, 1.0),
        ("x mm,dip mm", 1.0, 1.0),
        ("x/m,r/mm", 1e3, 1.0),
        ("distance in metres,depth in micrometres", 1e3, 1e-3),
    ];
    for (h, sx, sr) in cases {
        let r = read(&format!("{h}\n0.5,200\n1.5,400\n"));
        assert_eq!(r.profile.x_mm(), &[0.5 * sx, 1.5 * sx], "{h}");
        assert_eq!(r.profile.r_mm(), &[200.0 * sr, 400.0 * sr], "{h}");
        assert_eq!(r.report.x_unit_source, Source::Header, "{h}");
        assert_eq!(r.report.r_unit_source, Source::Header, "{h}");
    }
    // A units line under the header (spreadsheet exports).
    let r = read("x;r\nm;mm\n0;0,1\n0,5;0,2\n");
    assert_eq!(r.profile.x_mm(), &[0.0, 500.0]);
    assert_eq!(r.report.x_unit, LengthUnit::Metres);
    assert_eq!(r.report.header.as_ref().unwrap()[0], "x [m]");
    // Whitespace header with bracketed units.
    let r = read("x (m)   r (mm)\n0 0.1\n0.5 0.2\n");
    assert_eq!(r.report.x_unit, LengthUnit::Metres);
    assert_eq!(r.profile.x_mm(), &[0.0, 500.0]);
    // No unit anywhere: mm, by default.
    let r = read("x,r\n0,0.1\n100,0.2\n");
    assert_eq!(r.report.x_unit_source, Source::Default);
    // A length unit the reader does not convert: refused.
    let e = parse("chainage (km),r (mm)\n0,0.1\n1,0.2\n").unwrap_err();
    assert!(
        matches!(&e, CsvError::UnsupportedUnit { unit, column: 1, .. } if unit == "km"),
        "{e:?}"
    );
}

#[test]
fn metres_misread_warning() {
    // x in metres in a file without units: 1.2 "mm" long, warned.
    let text: String = (0..=12)
        .map(|i| format!("{},{}\n", i as f64 * 0.1, 0.01 * i as f64))
        .collect();
    let r = read(&text);
    assert_eq!(codes(&r), vec![WarningCode::XSpanShort]);
    let m = &r.report.warnings[0].message;
    assert!(m.contains("x_unit m") && m.contains("1.2 mm"), "{m}");
    // A 1 m profile read in mm: no warning.
    let r = read("0,0\n1000,0.1\n");
    assert!(r.report.warnings.is_empty(), "{:?}", r.report.warnings);
    // x in µm read as m: > 100 km.
    let opts = CsvOptions {
        x_unit: Some(LengthUnit::Metres),
        ..CsvOptions::default()
    };
    let r = read_profile("0,0\n1000000,0.1\n", &opts).unwrap();
    assert_eq!(r.report.warnings[0].code, WarningCode::XSpanLong);
    assert!(r.report.warnings[0].message.contains("x_unit mm"));
}

#[test]
fn micrometre_depth_warning() {
    // r in µm without a unit: a 150 "mm" dip, warned.
    let r = read("x,r\n0,0\n500,150\n1000,0\n");
    assert_eq!(codes(&r), vec![WarningCode::RRangeLarge]);
    assert!(
        r.report.warnings[0].message.contains("r_unit µm"),
        "{}",
        r.report.warnings[0].message
    );
    // Declared in the header: read right, no warning.
    let r = read("x,r_um\n0,0\n500,150\n1000,0\n");
    assert!(r.report.warnings.is_empty());
    // 150 µm × 1e-3: one rounding of the product.
    assert!((r.profile.r_mm()[1] - 0.15).abs() < 1e-15);
    // r in metres read as mm: 0.00015 "mm".
    let r = read("x,r\n0,0\n500,0.00005\n1000,0\n");
    assert_eq!(codes(&r), vec![WarningCode::RRangeSmall]);
    assert!(r.report.warnings[0].message.contains("r_unit m"));
}

#[test]
fn height_header_flips_the_sign_and_says_so() {
    let r = read("x_mm;height_mm\n0;0\n10;-0,2\n20;0\n");
    assert_eq!(r.profile.r_mm(), &[-0.0, 0.2, -0.0]);
    assert_eq!(r.report.sign, SignConvention::HeightUp);
    assert_eq!(r.report.sign_source, Source::Header);
    assert!(
        r.report.sign_reason.contains("height"),
        "{}",
        r.report.sign_reason
    );
    let s = r.report.summary();
    assert!(
        s.contains("sign height up, negated (header \"height_mm\": height)"),
        "{s}"
    );
    for h in ["elevation (mm)", "Level", "top of rail [mm]", "surface_mm"] {
        let r = read(&format!("x,{h}\n0,0\n10,-0.2\n"));
        assert_eq!(r.profile.r_mm(), &[-0.0, 0.2], "{h}");
    }
}

#[test]
fn dip_header_keeps_the_sign() {
    for h in [
        "dip_mm",
        "depression (mm)",
        "irregularity",
        "r",
        "surface irregularity",
    ] {
        let r = read(&format!("x,{h}\n0,0\n10,0.2\n"));
        assert_eq!(r.profile.r_mm(), &[0.0, 0.2], "{h}");
        assert_eq!(r.report.sign, SignConvention::DipPositive);
        assert_eq!(r.report.sign_source, Source::Header, "{h}");
    }
    // A neutral name: the default, said.
    let r = read("x,value\n0,0\n10,0.2\n");
    assert_eq!(r.report.sign_source, Source::Default);
}

#[test]
fn options_override_the_header() {
    let opts = CsvOptions {
        x_unit: Some(LengthUnit::Millimetres),
        sign: Some(SignConvention::DipPositive),
        ..CsvOptions::default()
    };
    let r = read_profile("x_m;height_mm\n0;0\n1000;-0,2\n", &opts).unwrap();
    assert_eq!(r.profile.x_mm(), &[0.0, 1000.0]);
    assert_eq!(r.profile.r_mm(), &[0.0, -0.2]);
    assert_eq!(r.report.x_unit_source, Source::Option);
    assert_eq!(r.report.sign_source, Source::Option);
    let w: Vec<&str> = r
        .report
        .warnings
        .iter()
        .map(|w| w.message.as_str())
        .collect();
    assert_eq!(
        codes(&r),
        vec![WarningCode::OptionOverridesHeader; 2],
        "{w:?}"
    );
    assert!(
        w[0].contains("x_unit mm (option) overrides the header's m"),
        "{w:?}"
    );
    // The old JSON of the options still reads.
    let o: CsvOptions =
        serde_json::from_str(r#"{"x_unit":"metres","r_unit":"millimetres","sign":"height_up"}"#)
            .unwrap();
    assert_eq!(o.x_unit, Some(LengthUnit::Metres));
    assert_eq!(o.sign, Some(SignConvention::HeightUp));
    let o: CsvOptions =
        serde_json::from_str(r#"{"r_unit":"micrometres","decimal":"comma","delimiter":"tab"}"#)
            .unwrap();
    assert_eq!(o.r_unit, Some(LengthUnit::Micrometres));
    assert!(serde_json::from_str::<CsvOptions>(r#"{"x_colum":1}"#).is_err());
    assert_eq!(serde_json::to_string(&CsvOptions::default()).unwrap(), "{}");
}

#[test]
fn ambiguous_file_is_refused_with_explanation() {
    let e = parse("1,5,2,5\n3,5,4,5\n").unwrap_err();
    assert!(matches!(e, CsvError::Ambiguous { line: 1, .. }), "{e:?}");
    let m = e.to_string();
    assert!(
        m.contains("2 numbers with decimal commas or 4 numbers") && m.contains("decimal option"),
        "{m}"
    );
    // The same with a two-name header: ambiguous too.
    assert!(matches!(
        parse("x,r\n1,5,2,5\n3,5,4,5\n").unwrap_err(),
        CsvError::Ambiguous { .. }
    ));
    // Told: read.
    let opts = CsvOptions {
        decimal: Some(DecimalMark::Point),
        x_column: Some(ColumnRef::Index(1)),
        r_column: Some(ColumnRef::Index(2)),
        ..CsvOptions::default()
    };
    assert_eq!(
        parse_profile_csv("1,5,2,5\n3,5,4,5\n", &opts)
            .unwrap()
            .x_mm(),
        &[1.0, 3.0]
    );
    // Decimal comma with a comma delimiter: refused.
    let opts = CsvOptions {
        decimal: Some(DecimalMark::Comma),
        ..CsvOptions::default()
    };
    assert!(matches!(
        parse_profile_csv("1,5,2,5\n3,5,4,5\n", &opts).unwrap_err(),
        CsvError::Conflict { .. }
    ));
    // A four-name header confirms four integer columns.
    let opts = CsvOptions {
        r_column: Some(ColumnRef::Name("b".into())),
        ..CsvOptions::default()
    };
    let p = parse_profile_csv("x,a,b,c\n1,5,2,5\n3,5,4,5\n", &opts).unwrap();
    assert_eq!(p.r_mm(), &[2.0, 4.0]);
    // Both decimal marks: refused.
    assert!(matches!(
        parse("0.5;1\n1;0,5\n").unwrap_err(),
        CsvError::MixedDecimalMarks {
            point_line: 1,
            comma_line: 2,
            ..
        }
    ));
    // Thousands separators: refused, naming the field.
    let e = parse("x;r\n1.000,5;0,1\n2.000,5;0,2\n").unwrap_err();
    assert!(
        matches!(
            &e,
            CsvError::ThousandsSeparator {
                line: 2,
                column: 1,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("thousands separator"));
    let opts = CsvOptions {
        decimal: Some(DecimalMark::Point),
        ..CsvOptions::default()
    };
    let e = parse_profile_csv("x;r\n1,000.5;0.1\n2000;0.2\n", &opts).unwrap_err();
    assert!(
        matches!(e, CsvError::ThousandsSeparator { line: 2, .. }),
        "{e:?}"
    );
}

#[test]
fn bom_crlf_comments_and_title_lines() {
    let text = "\u{feff}Rail weld survey, site A\r\n# operator: someone\r\nWeld 17 (thermite)\r\n\
                Position [mm];Dip [mm]\r\n;;\r\n0;0,00\r\n// mid-file comment\r\n5;0,12\r\n\r\n10;0,05\r\n";
    let r = read(text);
    assert_eq!(r.profile.x_mm(), &[0.0, 5.0, 10.0]);
    assert_eq!(r.profile.r_mm(), &[0.0, 0.12, 0.05]);
    assert_eq!(r.report.header_line, Some(4));
    assert_eq!(
        r.report.header.as_ref().unwrap(),
        &["Position [mm]", "Dip [mm]"]
    );
    // 2 title lines, the header, 1 comment, 1 empty row, 1 mid comment, 1 blank.
    assert_eq!(r.report.skipped_lines, 7);
}

#[test]
fn size_limits() {
    // Over MAX_DATA_LINES: refused on the first line over, without reading on.
    let n = wheelrail::irregularity::MAX_DATA_LINES + 1;
    let mut text = String::with_capacity(n * 4);
    for _ in 0..n {
        text.push_str("0 0\n");
    }
    assert_eq!(
        parse(&text).unwrap_err(),
        CsvError::TooManyLines {
            line: n,
            limit: wheelrail::irregularity::MAX_DATA_LINES
        }
    );
    let big = " ".repeat(wheelrail::irregularity::MAX_TEXT_BYTES + 1);
    assert!(matches!(
        parse(&big).unwrap_err(),
        CsvError::TooLarge { .. }
    ));
}

#[test]
fn errors_name_line_and_column() {
    let m = parse("x,r\n0,0\n2,0\n1,0\n").unwrap_err();
    assert_eq!(
        m,
        CsvError::UnsortedX {
            line: 4,
            previous_line: 3,
            column: 1,
            name: Some("x".into()),
            x_mm: 1.0,
            previous_x_mm: 2.0,
            text: "1".into(),
            previous_text: "2".into(),
            unit: LengthUnit::Millimetres,
        }
    );
    assert_eq!(
        m.to_string(),
        "line 4, column 1 (\"x\"): x = 1 mm is smaller than 2 mm on line 3; x must increase"
    );
    // In the file's unit, as written.
    let e = parse("x_m;r_mm\n0;0\n0,5;0\n0,5;0,1\n").unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 4, column 1 (\"x_m\"): duplicate x = 0,5 m (same as line 3)"
    );
    assert!(matches!(
        parse("0,0\n\n1,0\n1,0.5\n").unwrap_err(),
        CsvError::DuplicateX {
            line: 4,
            previous_line: 3,
            ..
        }
    ));
    assert_eq!(
        parse("0,0\n1,NaN\n").unwrap_err(),
        CsvError::NonFinite {
            line: 2,
            column: 2,
            name: None,
            text: "NaN".into()
        }
    );
    assert!(matches!(
        parse("0,0\ninf,1\n").unwrap_err(),
        CsvError::NonFinite {
            line: 2,
            column: 1,
            ..
        }
    ));
    // Overflow on unit conversion is caught too.
    let opts = CsvOptions {
        x_unit: Some(LengthUnit::Metres),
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
    let e = parse("x,r\n0,0\nend of data\n").unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 3, column 1 (\"x\"): 'end of data' is not a number"
    );
    // A numeric x with a bad r is an error even on the first line (a typo,
    // not a header).
    let e = parse("0,0.O1\n1,0\n").unwrap_err();
    assert_eq!(e.to_string(), "line 1, column 2: '0.O1' is not a number");
    // The column's header name, in a decimal-comma file.
    let e = parse("Position [mm];Höhe [mm]\n0;0,1\n1;0,x\n").unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 3, column 2 (\"Höhe [mm]\"): '0,x' is not a number (read with decimal commas)"
    );
    // Rows longer than the first, and too short.
    let e = parse("0,0\n1,0,5\n").unwrap_err();
    assert!(
        matches!(
            e,
            CsvError::TooManyColumns {
                line: 2,
                found: 3,
                expected: 2,
                first_line: 1,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("decimal commas"), "{e}");
    assert_eq!(
        parse("0,0\n1\n").unwrap_err(),
        CsvError::TooFewColumns {
            line: 2,
            found: 1,
            needed: 2
        }
    );
    assert_eq!(
        parse("x,r\n0,0\n").unwrap_err(),
        CsvError::TooFewPoints { found: 1 }
    );
    assert_eq!(parse("").unwrap_err(), CsvError::TooFewPoints { found: 0 });
    // A header naming fewer columns than the data has.
    let e = parse("x;r\n0;1;2\n1;2;3\n").unwrap_err();
    assert!(
        matches!(
            e,
            CsvError::HeaderMismatch {
                line: 1,
                names: 2,
                data_line: 2,
                columns: 3,
                ..
            }
        ),
        "{e:?}"
    );
    // A column name without a header.
    let opts = CsvOptions {
        x_column: Some(ColumnRef::Name("x".into())),
        ..CsvOptions::default()
    };
    assert!(matches!(
        parse_profile_csv("0,0\n1,1\n", &opts).unwrap_err(),
        CsvError::NoHeader { .. }
    ));
}

#[test]
fn report_summary_and_preview() {
    let text = "idx;x_mm;height_mm;right_mm\n0;0;0;0\n1;5;-0,1;0\n2;10;0;0\n";
    let opts = CsvOptions {
        r_column: Some(ColumnRef::Name("height".into())),
        ..CsvOptions::default()
    };
    let r = read_profile(text, &opts).unwrap();
    assert_eq!(
        r.report.summary(),
        "columns x = 2 (\"x_mm\") (header), r = 3 (\"height_mm\") (option) of 4, column(s) 1, 4 not used; units x mm (header), r mm (header); sign height up, negated (header \"height_mm\": height); semicolon delimiter, decimal comma (detected); 3 data lines, 1 skipped"
    );
    let json = serde_json::to_value(&r.report).unwrap();
    assert_eq!(json["x_column"]["index"], 2);
    assert_eq!(json["sign"], "height_up");
    assert_eq!(json["sign_source"], "header");
    assert_eq!(json["delimiter"], "semicolon");
    // The preview: guessed columns, or a note saying what to choose.
    let p = preview_profile_table(text, &CsvOptions::default(), 2).unwrap();
    assert_eq!(p.columns, 4);
    assert_eq!(p.data_lines, 3);
    assert_eq!(
        p.first_rows,
        vec![vec!["0", "0", "0", "0"], vec!["1", "5", "-0,1", "0"]]
    );
    // x is told by its name; r is not (height or right?).
    assert_eq!(p.x_column.as_ref().map(|c| c.index), Some(2));
    assert!(p.r_column.is_none());
    assert!(
        p.columns_note
            .as_ref()
            .unwrap()
            .contains("several columns could be r")
    );
    let p = preview_profile_table(text, &opts, 10).unwrap();
    assert_eq!(p.r_column.as_ref().map(|c| c.index), Some(3));
    assert_eq!(p.sign, SignConvention::HeightUp);
    assert_eq!(p.decimal, DecimalMark::Comma);
    assert!(
        serde_json::to_string(&p)
            .unwrap()
            .contains("\"header\":[\"idx\"")
    );
}

mod props {
    use super::*;
    use proptest::prelude::*;

    /// One table layout of the round trip.
    #[derive(Debug, Clone, Copy)]
    enum Layout {
        TwoColumns,
        IndexXR,
        XLeftRight,
    }

    /// Writes `x`, `r` as a table in a locale and layout; returns the text
    /// and the options needed (none when the header tells).
    fn write_table(
        x: &[f64],
        r: &[f64],
        delim: &str,
        comma: bool,
        layout: Layout,
        header: bool,
        units: bool,
    ) -> (String, CsvOptions) {
        let num = |v: f64| {
            // `{:?}` prints the shortest text that parses back exactly.
            let s = format!("{v:?}");
            if comma { s.replace('.', ",") } else { s }
        };
        let u = if units { " [mm]" } else { "" };
        let mut t = String::new();
        let mut opts = CsvOptions::default();
        if header {
            let names: Vec<String> = match layout {
                Layout::TwoColumns => vec![format!("x{u}"), format!("r{u}")],
                Layout::IndexXR => vec!["index".into(), format!("x{u}"), format!("r{u}")],
                Layout::XLeftRight => {
                    vec![format!("x{u}"), format!("left{u}"), format!("right{u}")]
                }
            };
            t.push_str(&names.join(delim));
            t.push('\n');
            if let Layout::XLeftRight = layout {
                opts.r_column = Some(ColumnRef::Name("left".into()));
            }
        } else if !matches!(layout, Layout::TwoColumns) {
            let (xc, rc) = match layout {
                Layout::IndexXR => (2, 3),
                _ => (1, 2),
            };
            opts.x_column = Some(ColumnRef::Index(xc));
            opts.r_column = Some(ColumnRef::Index(rc));
        }
        for (i, (&xv, &rv)) in x.iter().zip(r).enumerate() {
            let row = match layout {
                Layout::TwoColumns => vec![num(xv), num(rv)],
                Layout::IndexXR => vec![i.to_string(), num(xv), num(rv)],
                Layout::XLeftRight => vec![num(xv), num(rv), num(-rv)],
            };
            t.push_str(&row.join(delim));
            t.push('\n');
        }
        (t, opts)
    }

    proptest! {
        /// Random tables in each locale (decimal point with `,` `;` tab and
        /// space; decimal comma with `;` tab and space) and layout read back
        /// the same numbers exactly (printed with `{:?}`, shortest round-trip).
        #[test]
        fn round_trip_every_locale_and_layout(
            steps in proptest::collection::vec(0.001f64..50.0, 1..40),
            r in proptest::collection::vec(-2.0f64..2.0, 40),
            x0 in -500.0f64..500.0,
            locale in 0usize..7,
            layout in 0usize..3,
            header in any::<bool>(),
            units in any::<bool>(),
        ) {
            let mut x = vec![x0];
            for s in &steps {
                let next = x[x.len() - 1] + s;
                prop_assume!(next > x[x.len() - 1]);
                x.push(next);
            }
            let r = &r[..x.len()];
            let (delim, comma) = [(",", false), (";", false), ("\t", false), (" ", false),
                                  (";", true), ("\t", true), (" ", true)][locale];
            let layout = [Layout::TwoColumns, Layout::IndexXR, Layout::XLeftRight][layout];
            let (text, opts) = write_table(&x, r, delim, comma, layout, header, units);
            let got = read_profile(&text, &opts);
            let got = match got {
                Ok(g) => g,
                Err(e) => return Err(TestCaseError::fail(format!("{e}\n{text}"))),
            };
            prop_assert_eq!(got.profile.x_mm(), &x[..]);
            prop_assert_eq!(got.profile.r_mm(), r);
            if comma {
                prop_assert_eq!(got.report.decimal, DecimalMark::Comma);
            }
        }

        /// Arbitrary text: an error or a valid profile, never a panic.
        #[test]
        fn never_panics_on_arbitrary_text(text in "\\PC*") {
            if let Ok(p) = parse(&text) {
                prop_assert!(p.x_mm().len() >= 2);
                prop_assert!(p.x_mm().windows(2).all(|w| w[0] < w[1]));
            }
            let _ = preview_profile_table(&text, &CsvOptions::default(), 5);
        }

        /// Text made of number-like tokens, separators and header words,
        /// closer to real input, with any options.
        #[test]
        fn never_panics_on_number_soup(
            text in "([0-9eE+\\-.,;\t #xrNaninf\"\\[\\]()mu_/]{0,14}\n){0,20}",
            metres in any::<bool>(),
            up in any::<bool>(),
            col in proptest::option::of(0usize..5),
            decimal in proptest::option::of(any::<bool>()),
        ) {
            let opts = CsvOptions {
                x_unit: metres.then_some(LengthUnit::Metres),
                sign: up.then_some(SignConvention::HeightUp),
                r_column: col.map(ColumnRef::Index),
                decimal: decimal.map(|c| if c { DecimalMark::Comma } else { DecimalMark::Point }),
                ..CsvOptions::default()
            };
            if let Ok(p) = parse_profile_csv(&text, &opts) {
                prop_assert!(p.x_mm().iter().chain(p.r_mm()).all(|v| v.is_finite()));
                prop_assert!(p.x_mm().windows(2).all(|w| w[0] < w[1]));
            }
            let _ = preview_profile_table(&text, &opts, 3);
        }
    }
}
