//! Reading the page's earlier saved state: the links (`#v=1&speed_kmh=80&…
//! &profile=x:r,x:r`) and the localStorage records (`{fields, sign,
//! profile, criteria}`) written before scenarios were versioned documents.
//! Both carry the form's field ids; this turns them into a [`Scenario`], so
//! that old links still open with the inputs they were made with.

use super::*;
use crate::track::custom::{RailDampingInput, SpringDampingInput};
use std::collections::BTreeMap;

/// A form field's saved value: text (a link, or a number field) or a
/// checkbox state.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum LegacyValue {
    /// A checkbox.
    Bool(bool),
    /// A number.
    Number(f64),
    /// Text.
    Text(String),
}

impl LegacyValue {
    fn number(&self) -> f64 {
        match self {
            LegacyValue::Number(v) => *v,
            LegacyValue::Text(t) if !t.trim().is_empty() => t.trim().parse().unwrap_or(f64::NAN),
            _ => f64::NAN,
        }
    }

    fn text(&self) -> String {
        match self {
            LegacyValue::Text(t) => t.clone(),
            LegacyValue::Number(v) => v.to_string(),
            LegacyValue::Bool(b) => b.to_string(),
        }
    }

    fn on(&self) -> bool {
        match self {
            LegacyValue::Bool(b) => *b,
            LegacyValue::Number(v) => *v != 0.0,
            LegacyValue::Text(t) => t == "1" || t == "true" || t == "on",
        }
    }
}

/// Samples as the old state held them.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct LegacySamples {
    /// x, mm.
    pub x_mm: Vec<f64>,
    /// r, mm, dip positive.
    pub r_mm: Vec<f64>,
}

/// The page's earlier saved state (see the module docs).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(default)]
pub struct LegacyState {
    /// Form field id → value.
    pub fields: BTreeMap<String, LegacyValue>,
    /// The profile of a localStorage record.
    pub profile: Option<LegacySamples>,
    /// The profile of a link, `x:r,x:r,…` (mm, dip positive).
    pub profile_text: Option<String>,
    /// Edited acceptance criteria.
    pub criteria: Option<CriteriaDocument>,
}

/// The scenario an earlier link or saved record describes. Numbers that do
/// not parse become empty fields (reported by [`Scenario::check`] as "enter
/// a number"), unknown fields are ignored, and the wheel flat is placed
/// where those pages placed it: at the weld's position in the bay.
pub fn from_legacy(state: &LegacyState) -> Result<Scenario, ScenarioError> {
    let f = &state.fields;
    let num = |k: &str, default: f64| f.get(k).map_or(default, LegacyValue::number);
    let text = |k: &str| f.get(k).map(LegacyValue::text);
    let on = |k: &str| f.get(k).is_some_and(LegacyValue::on);
    let d = Scenario::default();
    let mut s = Scenario {
        speed_kmh: num("speed_kmh", d.speed_kmh),
        vehicle: VehicleInput {
            wheel_load_kn: num("wheel_load_kn", d.vehicle.wheel_load_kn),
            unsprung_mass_kg: num("unsprung_mass_kg", d.vehicle.unsprung_mass_kg),
            hertz_gn_per_m15: num("hertz_gn_per_m15", d.vehicle.hertz_gn_per_m15),
            ..VehicleInput::default()
        },
        ..d
    };
    if let Some(t) = text("track") {
        s.track = t.trim_end_matches(".json").to_string();
    }
    if text("track_path").as_deref() == Some("paper") {
        s.track_path = TrackPath::Paper;
    }
    s.contact_filter = if text("contact_filter").as_deref() == Some("rolling_circle") {
        ContactFilter::RollingCircle {
            radius_mm: num(
                "wheel_radius_mm",
                crate::irregularity::DEFAULT_WHEEL_RADIUS_MM,
            ),
        }
    } else {
        ContactFilter::MovingAverage {
            length_mm: num("filter_mm", ContactFilter::PAPER_LENGTH_MM),
        }
        .effective()
    };
    let fraction = f
        .get("weld_position_fraction_of_bay")
        .map(LegacyValue::number);
    let samples = match (&state.profile, &state.profile_text) {
        (Some(p), _) => Some((p.x_mm.clone(), p.r_mm.clone())),
        (None, Some(t)) => {
            let mut x = Vec::new();
            let mut r = Vec::new();
            for pair in t.split(',').filter(|p| !p.is_empty()) {
                let (a, b) = pair.split_once(':').unwrap_or((pair, ""));
                x.push(a.trim().parse().unwrap_or(f64::NAN));
                r.push(b.trim().parse().unwrap_or(f64::NAN));
            }
            Some((x, r))
        }
        (None, None) => None,
    };
    if let Some((x_mm, r_mm)) = samples.filter(|(x, _)| !x.is_empty()) {
        s.weld = Some(WeldInput {
            name: text("example").filter(|e| !e.is_empty()),
            x_mm,
            r_mm,
            position_fraction_of_bay: fraction,
            ..WeldInput::default()
        });
    }
    if on("flat_on") {
        s.flat = Some(FlatInput {
            depth_mm: num("flat_depth_mm", f64::NAN),
            length_mm: num("flat_length_mm", f64::NAN),
            // Those pages met the flat at the weld's position (the embedding
            // element may give its own).
            position_fraction_of_bay: num("flat_position_fraction_of_bay", fraction.unwrap_or(0.0)),
            wheel_radius_mm: None,
        });
    }
    if s.track == "custom" {
        let base = text("custom_base").unwrap_or_else(|| DEFAULT_TRACK.into());
        let spring = |kind: &str, value: f64| {
            if text(kind).as_deref() == Some("viscous_kn_s_per_m") {
                SpringDampingInput::ViscousKnSPerM(value)
            } else {
                SpringDampingInput::LossFactor(value)
            }
        };
        let start = CustomTrack::standard(&base)?;
        s.custom_track = Some(CustomTrack {
            base,
            rail_bending_stiffness_mn_m2: num(
                "rail_bending_stiffness_mn_m2",
                start.rail_bending_stiffness_mn_m2,
            ),
            rail_mass_kg_per_m: num("rail_mass_kg_per_m", start.rail_mass_kg_per_m),
            rail_damping: {
                let v = num("rail_damping", f64::NAN);
                if text("rail_damping_kind").as_deref() == Some("stiffness_proportional_us") {
                    RailDampingInput::StiffnessProportionalUs(v)
                } else {
                    RailDampingInput::LossFactor(v)
                }
            },
            pad_stiffness_kn_per_mm: num("pad_stiffness_kn_per_mm", start.pad_stiffness_kn_per_mm),
            pad_damping: spring("pad_damping_kind", num("pad_damping", f64::NAN)),
            sleeper_mass_kg: num("sleeper_mass_kg", start.sleeper_mass_kg),
            ballast_stiffness_kn_per_mm: num(
                "ballast_stiffness_kn_per_mm",
                start.ballast_stiffness_kn_per_mm,
            ),
            ballast_damping: spring("ballast_damping_kind", num("ballast_damping", f64::NAN)),
            sleeper_spacing_mm: num("sleeper_spacing_mm", start.sleeper_spacing_mm),
        });
    }
    s.assessment.criteria = state.criteria.clone();
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(pairs: &[(&str, &str)]) -> BTreeMap<String, LegacyValue> {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), LegacyValue::Text(v.to_string())))
            .collect()
    }

    #[test]
    fn an_old_link_gives_the_inputs_it_was_made_with() {
        // As the page's earlier "Link to these inputs" wrote it (form ids).
        let state = LegacyState {
            fields: fields(&[
                ("track", "pieringer2008.json"),
                ("track_path", "common-pole"),
                ("speed_kmh", "120"),
                ("wheel_load_kn", "90"),
                ("unsprung_mass_kg", "600"),
                ("hertz_gn_per_m15", "93.7"),
                ("example", "synthetic-dip-0.15mm-5mm.csv"),
                ("weld_position_fraction_of_bay", "0.25"),
                ("contact_filter", "moving_average"),
                ("filter_mm", "25"),
                ("wheel_radius_mm", "460"),
                ("flat_on", "1"),
                ("flat_depth_mm", "0.9"),
                ("flat_length_mm", "100"),
            ]),
            profile_text: Some("0:0,400:0.05,500:0.1,600:0.05,1000:0".into()),
            ..Default::default()
        };
        let s = from_legacy(&state).unwrap();
        assert_eq!(s.track, "pieringer2008");
        assert_eq!(s.speed_kmh, 120.0);
        assert_eq!(s.vehicle.wheel_load_kn, 90.0);
        let w = s.weld.as_ref().unwrap();
        assert_eq!(w.x_mm, vec![0.0, 400.0, 500.0, 600.0, 1000.0]);
        assert_eq!(w.r_mm[2], 0.1);
        assert_eq!(w.position_fraction_of_bay, Some(0.25));
        assert_eq!(w.name.as_deref(), Some("synthetic-dip-0.15mm-5mm.csv"));
        let f = s.flat.unwrap();
        assert_eq!((f.depth_mm, f.length_mm), (0.9, 100.0));
        assert_eq!(f.position_fraction_of_bay, 0.25);
        s.check().unwrap();
    }

    #[test]
    fn an_empty_number_is_reported_in_its_unit() {
        let state = LegacyState {
            fields: fields(&[("speed_kmh", ""), ("contact_filter", "rolling_circle")]),
            ..Default::default()
        };
        let s = from_legacy(&state).unwrap();
        assert_eq!(
            s.contact_filter,
            ContactFilter::RollingCircle { radius_mm: 460.0 }
        );
        assert_eq!(
            s.check().unwrap_err().to_string(),
            "speed (km/h): enter a number"
        );
    }

    #[test]
    fn a_saved_custom_track_keeps_its_parameters() {
        let state = LegacyState {
            fields: fields(&[
                ("track", "custom"),
                ("custom_base", "pieringer2008"),
                ("pad_stiffness_kn_per_mm", "120"),
                ("pad_damping_kind", "viscous_kn_s_per_m"),
                ("pad_damping", "10"),
                ("rail_damping_kind", "stiffness_proportional_us"),
                ("rail_damping", "5"),
                ("ballast_damping", "1"),
            ]),
            ..Default::default()
        };
        let s = from_legacy(&state).unwrap();
        let c = s.custom_track.unwrap();
        assert_eq!(c.pad_stiffness_kn_per_mm, 120.0);
        assert_eq!(c.pad_damping, SpringDampingInput::ViscousKnSPerM(10.0));
        assert_eq!(
            c.rail_damping,
            RailDampingInput::StiffnessProportionalUs(5.0)
        );
        assert_eq!(c.ballast_damping, SpringDampingInput::LossFactor(1.0));
        c.to_track().unwrap();
    }
}
