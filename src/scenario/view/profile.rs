//! The weld profile as entered and as the wheel sees it, with the
//! assessment's marks: the page's profile chart.

use super::charts;
use crate::assess::Assessment;
use crate::format::short2;
use crate::irregularity::{
    ContactFilter, Irregularity, MeasuredProfile, Placement, Weld, WeldAnchor,
};
use crate::plot;
use crate::scenario::ScenarioError;

/// Most points of the filtered-profile curve.
pub const PROFILE_VIEW_POINTS: usize = 2000;

/// A line drawn over the profile chart (the straightedge, its reading, the
/// largest gradient): points in the chart's units (x mm, r mm dip positive).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileMark {
    /// Legend text.
    pub label: String,
    /// x, mm.
    pub x: Vec<f64>,
    /// r, mm (dip positive).
    pub y: Vec<f64>,
    /// Colour.
    pub color: plotters::style::RGBColor,
    /// Dashed.
    pub dashed: bool,
}

/// A weld profile ready to draw: the samples, and the profile the wheel
/// sees (chord removed, contact filter) in the profile's own x (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileView {
    /// The samples, x mm.
    pub x_mm: Vec<f64>,
    /// The samples, r mm (dip positive).
    pub r_mm: Vec<f64>,
    /// x of the filtered curve, mm.
    pub filtered_x_mm: Vec<f64>,
    /// The filtered, detrended r, mm (dip positive).
    pub filtered_r_mm: Vec<f64>,
    /// Profile x of the deepest filtered point (what the weld position
    /// places), mm.
    pub deepest_x_mm: f64,
    /// Legend text of the filtered curve.
    pub filter_label: String,
    /// Marks of the last assessment ([`ProfileView::mark`]).
    pub marks: Vec<ProfileMark>,
    /// Pinned runs' profiles as the wheel saw them, drawn over this one.
    pub overlays: Vec<plot::Overlay>,
}

fn filter_label(filter: ContactFilter) -> String {
    match filter {
        ContactFilter::MovingAverage { length_mm } if length_mm > 0.0 => {
            format!("as the wheel sees it ({} mm filter)", short2(length_mm))
        }
        ContactFilter::MovingAverage { .. } | ContactFilter::None => {
            "as the wheel sees it (chord removed, no filter)".into()
        }
        ContactFilter::RollingCircle { radius_mm } => format!(
            "as the wheel sees it (rolling circle, R = {} mm)",
            short2(radius_mm)
        ),
    }
}

impl ProfileView {
    /// Validates the samples and filters them exactly as a run does
    /// (the core's weld preparation, sampled on its 1 mm grid, at most
    /// [`PROFILE_VIEW_POINTS`] points).
    pub fn new(profile: &MeasuredProfile, filter: ContactFilter) -> Result<Self, ScenarioError> {
        let s = crate::scenario::Scenario {
            contact_filter: filter,
            ..Default::default()
        };
        s.check()?;
        let filter = filter.effective();
        let profile_error = |source| ScenarioError::Profile {
            field: match filter {
                ContactFilter::RollingCircle { .. } => "contact_filter.radius_mm".into(),
                _ => "weld".into(),
            },
            source,
        };
        let x = profile.x_mm();
        let (first, last) = (x[0], x[x.len() - 1]);
        let centre = 0.5 * (first + last);
        // Anchored at its centre at x = 0 of a unit-spaced track: track x
        // (m) = (profile x − centre)·1e-3.
        let weld = Weld {
            filter,
            anchor: WeldAnchor::Centre,
            ..Weld::new(
                profile.clone(),
                Placement::new(1.0, 0.0, 0, 0.0).map_err(profile_error)?,
            )
        };
        let grid = weld.grid_step_mm;
        let deepest = Weld {
            anchor: WeldAnchor::DeepestPoint,
            ..weld.clone()
        }
        .anchor_profile_x_mm()
        .map_err(profile_error)?;
        let rail = Irregularity::Weld(weld).prepare().map_err(profile_error)?;
        let half = match filter {
            ContactFilter::MovingAverage { length_mm } => 0.5 * length_mm,
            _ => 0.0,
        };
        // The core's grid: aligned on the first sample, padded by the filter.
        let pad = (half / grid).ceil() * grid;
        let (lo, hi) = (first - pad, last + pad);
        let n = (((hi - lo) / grid).round() as usize + 1).clamp(2, PROFILE_VIEW_POINTS);
        let step = (hi - lo) / (n - 1) as f64;
        let xs: Vec<f64> = (0..n).map(|i| lo + i as f64 * step).collect();
        let rs: Vec<f64> = xs
            .iter()
            .map(|&u| rail.r_m((u - centre) * 1e-3) * 1e3)
            .collect();
        Ok(Self {
            x_mm: x.to_vec(),
            r_mm: profile.r_mm().to_vec(),
            filtered_x_mm: xs,
            filtered_r_mm: rs,
            deepest_x_mm: deepest,
            filter_label: filter_label(filter),
            marks: Vec::new(),
            overlays: Vec::new(),
        })
    }

    /// Keeps the marks of assessment `a` (of this profile) to draw: the
    /// straightedge between its feet, its reading, the largest gradient.
    pub fn mark(&mut self, a: &Assessment) -> Result<(), ScenarioError> {
        let profile =
            MeasuredProfile::new(self.x_mm.clone(), self.r_mm.clone()).map_err(|source| {
                ScenarioError::Profile {
                    field: "weld".into(),
                    source,
                }
            })?;
        let se = &a.straightedge;
        let [(x0, r0), (x1, r1)] = se.feet_mm(&profile);
        // The straightedge in r (dip positive): the chord between its feet.
        let chord = |x: f64| r0 + (x - x0) / (x1 - x0) * (r1 - r0);
        let r_lo = self.r_mm.iter().copied().fold(f64::INFINITY, f64::min);
        let r_hi = self.r_mm.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let xd = se.dip_low_x_mm;
        self.marks = vec![
            ProfileMark {
                label: format!(
                    "{} m straightedge (feet at x = {x0:.0}, {x1:.0} mm)",
                    short2(se.base_mm / 1000.0)
                ),
                x: vec![x0, x1],
                y: vec![r0, r1],
                color: plotters::style::RGBColor(60, 60, 60),
                dashed: true,
            },
            ProfileMark {
                label: format!(
                    "straightedge reading {:+.3} mm (rail low) at x = {:.0} mm",
                    se.dip_low_mm, xd
                ),
                x: vec![xd, xd],
                y: vec![chord(xd), profile.r_at_mm(xd)],
                color: plot::colors::RED,
                dashed: false,
            },
            ProfileMark {
                label: format!(
                    "max gradient {:.2} mrad at x = {:.0} mm",
                    a.gradient.max_abs_slope_mrad, a.gradient.x_mm
                ),
                x: vec![a.gradient.x_mm, a.gradient.x_mm],
                y: vec![r_lo, r_hi],
                color: plot::colors::GREEN,
                dashed: true,
            },
        ];
        Ok(())
    }

    /// The profile chart; `highlight` rings a sample (the one dragged),
    /// `r_range_mm` fixes the r axis (held during a drag).
    pub fn chart(
        &self,
        highlight: Option<usize>,
        r_range_mm: Option<(f64, f64)>,
    ) -> plot::LineChart<'_> {
        let mut chart = charts::profile_chart(
            &self.x_mm,
            &self.r_mm,
            &self.filtered_x_mm,
            &self.filtered_r_mm,
            &self.filter_label,
            highlight,
            r_range_mm,
        );
        chart.lines.extend(self.marks.iter().map(|m| plot::Line {
            label: &m.label,
            x: &m.x,
            y: &m.y,
            color: m.color,
            width_css: 1.6,
            dashed: m.dashed,
        }));
        chart.with_overlays(&self.overlays)
    }
}
