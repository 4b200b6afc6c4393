//! What the page draws besides a run: the weld profile as entered and as the
//! wheel sees it (with the assessment's marks), and the fit view of a
//! coefficient set. Plain data with a chart builder each; the wasm binding
//! only hands them a canvas.

pub mod charts;
mod columns;
pub(in crate::scenario) mod profile;

pub use columns::{chart_columns, from_chart_columns};
pub use profile::{PROFILE_VIEW_POINTS, ProfileMark, ProfileView};

use super::ScenarioError;
use crate::coefficients::CoefficientSet;
use crate::format::short2;
use crate::plot;
use crate::track::receptance::{ReceptanceProblem, logspace, periodic};
use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};

/// The most sleepers a force or displacement chart marks (a 36 m run at a
/// 0.6 m bay); a longer run's charts leave them out, the events name the
/// nearest sleeper.
const MAX_SLEEPER_MARKS: f64 = 60.0;

/// The x-axis title of a vehicle's charts.
const VEHICLE_X_DESC: &str = "Leading wheel's position along the track x (m); S = sleeper";

/// The fit view's data: exact and fitted |α| at the sleeper and at midspan
/// on a log grid, and the set's stored errors there. Computed where the
/// exact receptance is (the browser's worker), drawn anywhere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitView {
    /// The chart's title.
    pub caption: String,
    /// Frequencies, Hz (5 Hz to the top of the fit band, log-spaced).
    pub freq_hz: Vec<f64>,
    /// The curves: exact then fit, per section.
    pub lines: Vec<FitViewLine>,
    /// The sections drawn with their stored errors.
    pub sections: Vec<FitViewSection>,
}

/// One curve of the [`FitView`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitViewLine {
    /// Legend text.
    pub label: String,
    /// |α| at each frequency, m/N.
    pub magnitude_m_per_n: Vec<f64>,
    /// Drawn dashed (the fit) or solid (the exact receptance).
    pub dashed: bool,
    /// Which section drawn (0: at the sleeper, 1: at midspan): its colour.
    pub section: usize,
}

/// A section of the [`FitView`] with the set's stored fit errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitViewSection {
    /// Position from the sleeper, m.
    pub x_m: f64,
    /// Weighted complex relative RMS error, %.
    pub rms_relative_percent: Option<f64>,
    /// RMS magnitude error, dB.
    pub magnitude_rms_db: Option<f64>,
    /// RMS phase error, degrees.
    pub phase_rms_deg: Option<f64>,
}

impl FitView {
    /// Evaluates the exact periodic receptance of the set's track and the
    /// fitted model at the first and the last section.
    pub fn of(set: &CoefficientSet) -> Result<Self, ScenarioError> {
        let n = set.sections_x_m.len();
        let picks = [0, n - 1];
        let f_hi = set.band_hz[1].max(100.0);
        let freq = logspace(5.0, f_hi, 240);
        let exact = periodic(&ReceptanceProblem {
            track: set.track.clone(),
            positions_m: picks.iter().map(|&j| set.sections_x_m[j]).collect(),
            freq_hz: freq.clone(),
        })
        .map_err(|e| ScenarioError::CoefficientSet {
            message: e.to_string(),
        })?;
        let mut lines = Vec::new();
        let mut sections = Vec::new();
        for (k, &j) in picks.iter().enumerate() {
            let x = set.sections_x_m[j];
            let what = if j == 0 { "sleeper" } else { "midspan" };
            let fit: Vec<f64> = freq
                .iter()
                .map(|&f| set.eval(j, f).map(|a| a.norm()))
                .collect::<Result<_, _>>()
                .map_err(ScenarioError::coefficients)?;
            let errors = set.errors.get(j);
            let overall = errors.and_then(|e| e.overall.as_ref());
            let (mag_db, phase_deg) = (
                overall.map(|o| o.mag_rms_db),
                overall.map(|o| o.phase_rms_deg),
            );
            lines.push(FitViewLine {
                label: format!("exact, {what} (x = {} m)", short2(x)),
                magnitude_m_per_n: exact.alpha[k].iter().map(|a| a.norm()).collect(),
                dashed: false,
                section: k,
            });
            lines.push(FitViewLine {
                label: match (mag_db, phase_deg) {
                    (Some(m), Some(p)) => {
                        format!("fit, {what} (RMS |α| {m:.2} dB, phase {p:.1}°)")
                    }
                    _ => format!("fit, {what}"),
                },
                magnitude_m_per_n: fit,
                dashed: true,
                section: k,
            });
            sections.push(FitViewSection {
                x_m: x,
                rms_relative_percent: errors.map(|e| 100.0 * e.rms_relative),
                magnitude_rms_db: mag_db,
                phase_rms_deg: phase_deg,
            });
        }
        Ok(Self {
            caption: format!(
                "Fitted track {}: {}, order {}, {} sections",
                set.track.id,
                match set.method {
                    crate::fit::MethodKind::VectorFitting => "vector fit (Gustavsen 2006)",
                    crate::fit::MethodKind::RfpGa => "rational fit per section (RFP–GA)",
                },
                set.order,
                n
            ),
            freq_hz: freq,
            lines,
            sections,
        })
    }

    /// The chart to draw.
    pub fn chart(&self) -> plot::ReceptanceChart<'_> {
        plot::ReceptanceChart {
            caption: self.caption.clone(),
            freq_hz: &self.freq_hz,
            lines: self
                .lines
                .iter()
                .map(|l| plot::MagnitudeLine {
                    label: l.label.clone(),
                    magnitude_m_per_n: &l.magnitude_m_per_n,
                    color: if l.section == 0 {
                        plot::colors::BLUE
                    } else {
                        plot::colors::ORANGE
                    },
                    dashed: l.dashed,
                })
                .collect(),
        }
    }
}

/// An [`Outcome`](super::Outcome) ready to draw: the force chart (static
/// load, sleepers and the largest force marked) and the displacement chart
/// (wheel, rail, rail surface y + r).
#[derive(Debug, Clone, PartialEq)]
pub struct OutcomeView {
    /// The run.
    pub outcome: super::Outcome,
    max_force_label: String,
    rail_surface_mm: Vec<f64>,
    /// Pinned runs' contact forces (kN against x m), drawn over the force chart.
    pub force_overlays: Vec<plot::Overlay>,
    /// Pinned runs' wheel displacements (mm against x m), drawn over the displacement chart.
    pub wheel_overlays: Vec<plot::Overlay>,
    /// With a vehicle of several wheels: each wheel's legend text ("wheel 1
    /// (leading), flat", "wheel 2, 2.56 m behind"), in the vehicle's order
    /// (of its force, and of the rail under it).
    wheel_labels: Vec<String>,
}

/// The curves' colours of a vehicle's wheels, in the vehicle's order (tab10
/// blue, orange, green, cyan; neither the static load's red nor a pinned
/// run's colour).
pub const WHEEL_COLORS: [RGBColor; 4] = [
    plot::colors::BLUE,
    plot::colors::ORANGE,
    plot::colors::GREEN,
    RGBColor(23, 190, 207),
];

/// A wheel's name on the page and in reports: "wheel 1 (leading)", "wheel
/// 2, 2.56 m behind" (numbered from 1, the leading wheel first).
pub fn wheel_name(index: usize, offset_m: f64) -> String {
    if index == 0 {
        "wheel 1 (leading)".into()
    } else {
        format!("wheel {}, {} m behind", index + 1, short2(offset_m))
    }
}

impl OutcomeView {
    /// The views of `outcome`.
    pub fn new(outcome: super::Outcome) -> Self {
        let s = &outcome.summary;
        let (fx, fmax) = (s.max_force_x_m, s.max_force_kn);
        let names: Vec<String> = outcome
            .wheels
            .iter()
            .enumerate()
            .map(|(i, w)| wheel_name(i, w.offset_m) + if w.flat { ", flat" } else { "" })
            .collect();
        let wheel = s
            .max_force_wheel
            .map_or(String::new(), |k| format!(", wheel {}", k + 1));
        Self {
            max_force_label: format!("max force {fmax:.1} kN{wheel} at x = {fx:.3} m"),
            rail_surface_mm: outcome.series.rail_surface_mm(),
            force_overlays: Vec::new(),
            wheel_overlays: Vec::new(),
            wheel_labels: names,
            outcome,
        }
    }

    fn sleepers(&self) -> Vec<f64> {
        let x = &self.outcome.series.x_m;
        let (lo, hi) = (
            x.first().copied().unwrap_or(0.0),
            x.last().copied().unwrap_or(0.0),
        );
        // The sleepers of the run's layout (one at `layout.sleeper_x_m`: 0,
        // or in the profile's x); none marked when too many to read.
        let (l, s0) = (
            self.outcome.summary.sleeper_spacing_m,
            self.outcome.layout.sleeper_x_m,
        );
        if (hi - lo) / l > MAX_SLEEPER_MARKS {
            return Vec::new();
        }
        plot::sleepers_m(l, lo - s0, hi - s0)
            .into_iter()
            .map(|x| x + s0)
            .collect()
    }

    /// The contact force chart, the largest force marked.
    pub fn force_chart(&self) -> plot::LineChart<'_> {
        let (s, series) = (&self.outcome.summary, &self.outcome.series);
        let mut chart = charts::force_chart(
            &series.x_m,
            &series.force_kn,
            s.static_force_kn,
            self.sleepers(),
            format!(
                "Contact force at {} km/h: max {:.1} kN",
                short2(s.speed_kmh),
                s.max_force_kn
            ),
        );
        // A vehicle's: one curve per wheel against the leading wheel's x;
        // the peak drawn where the leading wheel was when it happened.
        let mut peak_x = s.max_force_x_m;
        if !series.wheel_force_kn.is_empty() {
            chart.x_desc = VEHICLE_X_DESC;
            chart.lines = self.wheel_lines(&series.wheel_force_kn, &self.wheel_labels);
            let k = s.max_force_wheel.unwrap_or(0);
            peak_x += self.outcome.wheels.get(k).map_or(0.0, |w| w.offset_m);
        }
        chart.peak = Some(plot::PeakMark {
            x: peak_x,
            y: s.max_force_kn,
            label: self.max_force_label.clone(),
        });
        chart.supports = charts::support_marks(&self.outcome.deviating_sleepers);
        chart.with_overlays(&self.force_overlays)
    }

    /// One curve per wheel of `ys` (the vehicle's order), each in its
    /// [`WHEEL_COLORS`] colour, against the leading wheel's x.
    fn wheel_lines<'a>(&'a self, ys: &'a [Vec<f64>], labels: &'a [String]) -> Vec<plot::Line<'a>> {
        ys.iter()
            .zip(labels)
            .enumerate()
            .map(|(i, (y, label))| plot::Line {
                label,
                x: &self.outcome.series.x_m,
                y,
                color: WHEEL_COLORS[i % WHEEL_COLORS.len()],
                width_css: if i == 0 { 1.8 } else { 1.5 },
                dashed: i >= WHEEL_COLORS.len(),
            })
            .collect()
    }

    /// The displacement chart (wheel, rail, rail surface y + r).
    pub fn displacement_chart(&self) -> plot::LineChart<'_> {
        let series = &self.outcome.series;
        let mut chart = charts::displacement_chart(
            &series.x_m,
            &series.wheel_mm,
            &series.rail_mm,
            &self.rail_surface_mm,
            self.sleepers(),
        );
        // A vehicle's: the rail under each wheel, and the leading wheel.
        if !series.wheel_rail_mm.is_empty() {
            chart.caption = "Rail displacement y under each wheel".into();
            chart.x_desc = VEHICLE_X_DESC;
            let wheel = chart.lines.pop();
            chart.lines = self.wheel_lines(&series.wheel_rail_mm, &self.wheel_labels);
            chart.lines.extend(wheel.map(|w| plot::Line {
                label: "wheel 1 x_w",
                color: plot::colors::RED,
                ..w
            }));
        }
        chart.supports = charts::support_marks(&self.outcome.deviating_sleepers);
        chart.with_overlays(&self.wheel_overlays)
    }
}

/// What a sweep varied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepKind {
    /// The speed, km/h.
    Speed,
    /// The weld's deepest point in the bay, fraction of the spacing.
    Position,
}

/// A sweep chart: the largest force (kN) against what was swept, the static
/// load marked.
pub fn sweep_chart<'a>(
    kind: SweepKind,
    x: &'a [f64],
    max_force_kn: &'a [f64],
    static_kn: f64,
) -> plot::LineChart<'a> {
    let (x_desc, what) = match kind {
        SweepKind::Speed => ("Speed V (km/h)", "speed"),
        SweepKind::Position => (
            "Deepest point of the weld in the bay (fraction of the sleeper spacing; 0 = over a sleeper)",
            "weld position",
        ),
    };
    let mut chart = charts::sweep_chart(
        x,
        max_force_kn,
        x_desc,
        static_kn,
        format!("Largest contact force against {what}"),
    );
    chart.peak = x
        .iter()
        .zip(max_force_kn)
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(&x, &f)| plot::PeakMark {
            x,
            y: f,
            label: format!("largest {f:.1} kN"),
        });
    chart
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn the_fit_view_draws_as_svg() {
        let set = crate::fixtures::shipped_set("correa2012-table1");
        let view = FitView::of(&set).unwrap();
        // Two sections, exact and fit each.
        assert_eq!(view.lines.len(), 4);
        let mut svg = String::new();
        plot::draw_receptance_chart(
            plotters::prelude::SVGBackend::with_string(&mut svg, (900, 300)),
            &view.chart(),
            1.0,
        )
        .unwrap();
        assert!(svg.matches("<polyline").count() >= 4);
    }
}
