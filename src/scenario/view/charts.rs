//! The chart presets of a run and of a profile: the contact force, the
//! displacements, the weld profile and a sweep as [`LineChart`]s of plain
//! slices, and the marks of a run's deviating supports. What
//! [`super::OutcomeView`] and [`super::ProfileView`] build their charts from.

use crate::format::short;
use crate::plot::{Line, LineChart, Markers, SupportMark, colors};
use crate::scenario::DeviatingSleeper;
use plotters::style::RGBColor;

/// The marks of a run's deviating sleepers: each at its position, labelled
/// with its relative sleeper and its condition ("voided", "changed",
/// "nominal").
pub fn support_marks(sleepers: &[DeviatingSleeper]) -> Vec<SupportMark> {
    sleepers
        .iter()
        .map(|d| SupportMark {
            x: d.x_m,
            label: format!(
                "{}{} {}",
                if d.relative_sleeper > 0 { "+" } else { "" },
                d.relative_sleeper,
                d.condition.name()
            ),
        })
        .collect()
}

/// A curve: `label`, its points (x, y), colour, stroke width (CSS px) and
/// whether it is dashed.
fn line<'a>(
    label: &'a str,
    (x, y): (&'a [f64], &'a [f64]),
    color: RGBColor,
    width_css: f64,
    dashed: bool,
) -> Line<'a> {
    Line {
        label,
        x,
        y,
        color,
        width_css,
        dashed,
    }
}

/// The static load W (kN) as a labelled reference line.
fn static_load(static_kn: f64) -> (f64, String) {
    (
        static_kn,
        format!("static load W = {} kN", short(static_kn)),
    )
}

/// A chart of a run along the track: `lines` against the contact position
/// x (m), the sleepers marked "S".
fn along_track<'a>(
    caption: String,
    y_desc: &'a str,
    lines: Vec<Line<'a>>,
    sleepers_m: Vec<f64>,
) -> LineChart<'a> {
    LineChart {
        caption,
        x_desc: "Contact position along the track x (m); S = sleeper",
        y_desc,
        lines,
        v_marks: sleepers_m,
        v_mark_label: "S",
        ..Default::default()
    }
}

/// The contact force chart: f (kN) against the contact position x (m),
/// with the static load W and the sleepers ("S") marked.
pub fn force_chart<'a>(
    x_m: &'a [f64],
    force_kn: &'a [f64],
    static_kn: f64,
    sleepers_m: Vec<f64>,
    caption: String,
) -> LineChart<'a> {
    let force = line("contact force f", (x_m, force_kn), colors::BLUE, 1.8, false);
    LineChart {
        h_refs: vec![static_load(static_kn)],
        ..along_track(caption, "Contact force f (kN)", vec![force], sleepers_m)
    }
}

/// The displacement chart: wheel x_w, rail y at the contact, and the rail
/// surface y + r (mm) against x (m), drawn positive downward as in the
/// paper (Figs. 12–14).
pub fn displacement_chart<'a>(
    x_m: &'a [f64],
    wheel_mm: &'a [f64],
    rail_mm: &'a [f64],
    rail_surface_mm: &'a [f64],
    sleepers_m: Vec<f64>,
) -> LineChart<'a> {
    // The surface first, so the rail line is drawn over it where they
    // coincide (everywhere but at the irregularity).
    let lines = vec![
        line(
            "rail surface y + r",
            (x_m, rail_surface_mm),
            colors::GREEN,
            1.2,
            false,
        ),
        line("rail y", (x_m, rail_mm), colors::BLUE, 1.8, false),
        line("wheel x_w", (x_m, wheel_mm), colors::ORANGE, 1.8, true),
    ];
    let caption = "Displacements at the contact".into();
    LineChart {
        y_down: true,
        ..along_track(
            caption,
            "Displacement (mm), positive down",
            lines,
            sleepers_m,
        )
    }
}

/// The weld profile chart: the samples (editable markers and the raw line)
/// and the profile as the wheel sees it (chord removed, contact-filtered),
/// r in mm, dip positive and drawn downward, against the profile's own x (mm).
pub fn profile_chart<'a>(
    x_mm: &'a [f64],
    r_mm: &'a [f64],
    filtered_x_mm: &'a [f64],
    filtered_r_mm: &'a [f64],
    filter_label: &'a str,
    highlight: Option<usize>,
    y_range: Option<(f64, f64)>,
) -> LineChart<'a> {
    // Markers only where they can be told apart (and picked).
    let markers = Markers {
        x: x_mm,
        y: r_mm,
        color: colors::BLUE,
        radius_css: if x_mm.len() <= 300 { 2.5 } else { 1.2 },
        highlight,
    };
    LineChart {
        caption: "Weld profile and what the wheel sees of it".into(),
        x_desc: "Position along the profile (mm)",
        y_desc: "Dip r (mm), drawn down",
        y_down: true,
        lines: vec![
            line("samples (raw)", (x_mm, r_mm), colors::BLUE, 1.2, false),
            line(
                filter_label,
                (filtered_x_mm, filtered_r_mm),
                colors::ORANGE,
                2.0,
                false,
            ),
        ],
        markers: Some(markers),
        include_zero: true,
        y_range,
        ..Default::default()
    }
}

/// A sweep chart: the largest contact force (kN) against a swept input
/// (speed in km/h, weld position as a fraction of the bay), points joined,
/// with the static load marked.
pub fn sweep_chart<'a>(
    x: &'a [f64],
    max_force_kn: &'a [f64],
    x_desc: &'a str,
    static_kn: f64,
    caption: String,
) -> LineChart<'a> {
    LineChart {
        caption,
        x_desc,
        y_desc: "Largest contact force (kN)",
        lines: vec![line(
            "largest contact force",
            (x, max_force_kn),
            colors::BLUE,
            1.8,
            false,
        )],
        markers: Some(Markers {
            x,
            y: max_force_kn,
            color: colors::BLUE,
            radius_css: 3.0,
            highlight: None,
        }),
        h_refs: vec![static_load(static_kn)],
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{
        ChartMapping, Overlay, PeakMark, PlotError, draw_line_chart, sleepers_m, svg_texts,
    };
    use crate::track::receptance::linspace;
    use approx::assert_relative_eq;
    use plotters::prelude::SVGBackend;

    fn render(chart: &LineChart, size: (u32, u32), pr: f64) -> (String, ChartMapping) {
        let mut svg = String::new();
        let m = draw_line_chart(SVGBackend::with_string(&mut svg, size), chart, pr).unwrap();
        (svg, m)
    }

    #[test]
    fn force_chart_has_units_static_load_and_sleepers() {
        let x = linspace(0.0, 6.0, 601);
        let f: Vec<f64> = x.iter().map(|x| 100.0 + 10.0 * (x * 10.0).sin()).collect();
        let chart = force_chart(&x, &f, 100.0, sleepers_m(0.6, 0.0, 6.0), "Force".into());
        let (svg, m) = render(&chart, (1200, 400), 1.0);
        let texts = svg_texts(&svg);
        for want in [
            "Contact force f (kN)",
            "Contact position along the track x (m); S = sleeper",
            "static load W = 100 kN",
            "contact force f",
            "Force",
        ] {
            assert!(texts.contains(&want), "missing {want:?} in {texts:?}");
        }
        // One "S" per sleeper at 0, 0.6, …, 6.0 m.
        assert_eq!(texts.iter().filter(|t| **t == "S").count(), 11);
        // The mapping: x runs 0 → 6 m left to right, force upward.
        assert_eq!((m.x_left, m.x_right), (0.0, 6.0));
        assert!(m.y_top > 110.0 && m.y_bottom < 90.0);
        assert!(m.left_px > 50.0 && m.right_px < 1200.0 && m.top_px < m.bottom_px);
        assert_relative_eq!(m.px_of_x(m.x_of_px(333.0)), 333.0, max_relative = 1e-12);
        assert_relative_eq!(m.y_of_px(m.px_of_y(97.5)), 97.5, max_relative = 1e-12);
    }

    #[test]
    fn displacement_axis_is_drawn_positive_down_with_true_tick_values() {
        let x = linspace(0.0, 6.0, 101);
        let y: Vec<f64> = x.iter().map(|x| 0.7 + 0.1 * x.sin()).collect();
        let w: Vec<f64> = y.iter().map(|v| v + 0.1).collect();
        let chart = displacement_chart(&x, &w, &y, &y, vec![]);
        let (svg, m) = render(&chart, (1200, 400), 1.0);
        let texts = svg_texts(&svg);
        assert!(texts.contains(&"Displacement (mm), positive down"));
        // Larger displacements lower on the screen.
        assert!(m.y_top < m.y_bottom, "{m:?}");
        assert!(m.px_of_y(0.9) > m.px_of_y(0.7));
        // Tick labels show the displacement itself, not its negative.
        assert!(
            texts.contains(&"0.70") && texts.contains(&"0.80"),
            "{texts:?}"
        );
        assert!(!texts.iter().any(|t| t.starts_with("-0.")), "{texts:?}");
    }

    #[test]
    fn profile_chart_draws_dips_down_and_holds_a_given_range() {
        let x = linspace(0.0, 400.0, 41);
        let r: Vec<f64> = x
            .iter()
            .map(|x| 0.1 * (1.0 - (2.0 * std::f64::consts::PI * x / 400.0).cos()))
            .collect();
        let chart = profile_chart(&x, &r, &x, &r, "filtered", Some(20), None);
        let (svg, m) = render(&chart, (900, 330), 2.0);
        assert!(svg_texts(&svg).contains(&"Dip r (mm), drawn down"));
        assert!(m.y_top <= 0.0 && m.y_bottom >= 0.2, "{m:?}");
        assert!(m.px_of_y(0.2) > m.px_of_y(0.0), "a dip is drawn downward");
        let held = profile_chart(&x, &r, &x, &r, "filtered", None, Some((-0.1, 0.5)));
        let (_, m) = render(&held, (900, 330), 2.0);
        assert_eq!((m.y_top, m.y_bottom), (-0.1, 0.5));
        let bad = profile_chart(&x, &r, &x, &r, "filtered", None, Some((0.5, -0.1)));
        let mut svg = String::new();
        let err = draw_line_chart(SVGBackend::with_string(&mut svg, (900, 330)), &bad, 1.0);
        assert!(matches!(err, Err(PlotError::InvalidRange { .. })));
    }

    #[test]
    fn line_chart_rejects_nan_mismatch_and_empty_data() {
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, f64::NAN, 1.0];
        let draw = |chart: &LineChart| {
            let mut svg = String::new();
            draw_line_chart(SVGBackend::with_string(&mut svg, (400, 300)), chart, 1.0)
        };
        let chart = force_chart(&x, &y, 100.0, vec![], String::new());
        assert_eq!(
            draw(&chart).unwrap_err().to_string(),
            "cannot draw: contact force f has a non-finite value"
        );
        let chart = force_chart(&x, &y[..2], 100.0, vec![], String::new());
        assert!(matches!(
            draw(&chart),
            Err(PlotError::LengthMismatch {
                x_len: 3,
                y_len: 2,
                ..
            })
        ));
        let chart = force_chart(&[], &[], 100.0, vec![], String::new());
        assert_eq!(draw(&chart), Err(PlotError::Empty));
    }

    #[test]
    fn sweep_chart_names_its_axes() {
        let v = [40.0, 60.0, 80.0];
        let f = [112.0, 118.0, 123.0];
        let chart = sweep_chart(&v, &f, "Speed (km/h)", 100.0, "Sweep".into());
        let (svg, m) = render(&chart, (800, 300), 1.0);
        let texts = svg_texts(&svg);
        for want in [
            "Speed (km/h)",
            "Largest contact force (kN)",
            "static load W = 100 kN",
        ] {
            assert!(texts.contains(&want), "missing {want:?} in {texts:?}");
        }
        assert_eq!((m.x_left, m.x_right), (40.0, 80.0));
        assert!(m.y_bottom < 100.0 && m.y_top > 123.0);
    }
    #[test]
    fn a_100k_sample_profile_draws_its_deepest_point() {
        let n = 100_000;
        let x = linspace(0.0, 100_000.0, n);
        let mut r: Vec<f64> = x.iter().map(|x| 0.01 * (x / 700.0).sin()).collect();
        r[54_321] = 0.9; // one sample deep
        let chart = profile_chart(&x, &r, &x, &r, "filtered", None, None);
        let t0 = std::time::Instant::now();
        let (svg, m) = render(&chart, (1200, 400), 1.0);
        eprintln!(
            "100,000-sample profile chart drawn in {:?} ({} bytes of SVG)",
            t0.elapsed(),
            svg.len()
        );
        // The polyline reaches the dip's pixel row (within a pixel).
        let deepest = m.px_of_y(0.9);
        let ys: Vec<f64> = svg
            .split("points=\"")
            .skip(1)
            .flat_map(|s| {
                s.split('"')
                    .next()
                    .unwrap_or("")
                    .split(' ')
                    .filter_map(|p| p.split(',').nth(1)?.parse().ok())
                    .collect::<Vec<f64>>()
            })
            .collect();
        assert!(
            ys.iter().any(|y| (y - deepest).abs() <= 1.0),
            "no point near y = {deepest} px"
        );
        assert!(svg.len() < 2_000_000, "decimated: {} bytes", svg.len());
    }

    #[test]
    fn small_areas_draw_with_fewer_ticks_and_the_legend_above_the_plot() {
        let x = linspace(0.0, 6.0, 6001);
        let f: Vec<f64> = x.iter().map(|x| 100.0 + 20.0 * (x * 10.0).sin()).collect();
        let mut chart = force_chart(&x, &f, 100.0, sleepers_m(0.6, 0.0, 6.0), "Force".into());
        chart.peak = Some(PeakMark {
            x: 0.157,
            y: 120.0,
            label: "max force 120.0 kN".into(),
        });
        for (size, pr) in [
            ((320, 200), 1.0),
            ((640, 400), 2.0),
            ((351, 160), 1.0),
            ((1400, 420), 1.0),
        ] {
            let (svg, m) = render(&chart, size, pr);
            let texts = svg_texts(&svg);
            for want in [
                "static load W = 100 kN",
                "contact force f",
                "max force 120.0 kN",
            ] {
                assert!(texts.contains(&want), "{size:?}: missing {want:?}");
            }
            // Every legend text sits above the plotting area.
            for label in ["static load W = 100 kN", "max force 120.0 kN"] {
                let at = svg.find(label).unwrap();
                let tag = &svg[svg[..at].rfind("<text").unwrap()..at];
                let y: f64 = tag
                    .split("y=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap();
                assert!(
                    y < m.top_px,
                    "{size:?}: {label} at y = {y}, plot from {}",
                    m.top_px
                );
            }
            let x_ticks = texts
                .iter()
                .filter(|t| t.parse::<f64>().is_ok_and(|v| (0.0..=6.0).contains(&v)))
                .count();
            if size.0 as f64 / pr < 400.0 {
                assert!(x_ticks <= 10, "{size:?}: {x_ticks} numeric labels");
            }
        }
    }

    #[test]
    fn overlays_are_drawn_in_their_colours_and_named_in_the_legend() {
        let x = linspace(0.0, 6.0, 601);
        let f: Vec<f64> = x.iter().map(|x| 100.0 + 10.0 * (x * 10.0).sin()).collect();
        let pins = [
            Overlay {
                label: "pinned A: 60 km/h".into(),
                x: x.clone(),
                y: f.iter().map(|v| v + 5.0).collect(),
            },
            Overlay {
                label: "pinned B: 120 km/h".into(),
                x: x.clone(),
                y: f.iter().map(|v| v - 5.0).collect(),
            },
        ];
        let chart = force_chart(&x, &f, 100.0, vec![], "Force".into()).with_overlays(&pins);
        let (svg, m) = render(&chart, (1000, 400), 1.0);
        let texts = svg_texts(&svg);
        assert!(texts.contains(&"pinned A: 60 km/h") && texts.contains(&"pinned B: 120 km/h"));
        assert!(svg.contains("stroke=\"#9467BD\"") && svg.contains("stroke=\"#8C564B\""));
        // The range covers the overlays too.
        assert!(m.y_top > 115.0 && m.y_bottom < 85.0, "{m:?}");
    }
}
