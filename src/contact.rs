//! Non-linear Hertzian wheel–rail contact, paper Eq. (7).
//!
//! ```text
//! f_contact = C_H · δ^{3/2}   when δ = x_w − y − r > 0
//! f_contact = 0               when δ ≤ 0            (loss of contact)
//! ```
//!
//! with x_w the wheel's vertical displacement, y the rail's vertical
//! displacement at the contact point (both positive downward, m), and r the
//! irregularity (m, **positive = dip** in the rail, negative = asperity; see
//! [`crate::irregularity`]). δ is the contact compression in m and f the
//! contact force in N, positive in compression. C_H is the Hertz constant,
//! stored in N/m^1.5 (the paper quotes it in GN·m^{-3/2}: 93.7 GN/m^1.5 for its
//! Table 1 track; see [`PAPER_C_H_GN_PER_M15`]).
//!
//! ```
//! use wheelrail::contact::Contact;
//! let c = Contact::from_gn_per_m15(93.7).unwrap();
//! let delta0 = c.static_compression_m(100e3).unwrap(); // W = 100 kN
//! assert!((c.force_n(delta0) - 100e3).abs() < 1e-6);
//! ```

use serde::{Deserialize, Serialize};

/// C_H used by the paper for its Table 1 track (Sections 4 and 5), GN/m^1.5.
pub const PAPER_C_H_GN_PER_M15: f64 = 93.7;

/// Converts a Hertz constant from GN/m^1.5 (interface unit) to N/m^1.5 (core unit).
pub fn gn_per_m15_to_n_per_m15(c_h_gn_per_m15: f64) -> f64 {
    c_h_gn_per_m15 * 1e9
}

/// Converts a Hertz constant from N/m^1.5 (core unit) to GN/m^1.5 (interface unit).
pub fn n_per_m15_to_gn_per_m15(c_h_n_per_m15: f64) -> f64 {
    c_h_n_per_m15 * 1e-9
}

/// Invalid contact input: names the field and the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// A field that must be a finite number was NaN or infinite.
    #[error("contact: {field} must be finite, got {value}")]
    NotFinite { field: &'static str, value: f64 },
    /// A field that must be strictly positive was zero or negative.
    #[error("contact: {field} must be > 0, got {value}")]
    NotPositive { field: &'static str, value: f64 },
    /// A field that must be zero or positive was negative.
    #[error("contact: {field} must be ≥ 0, got {value}")]
    Negative { field: &'static str, value: f64 },
}

/// Hertzian contact spring of Eq. (7), validated: `C_H` finite and > 0.
///
/// Deserialisation validates too (`serde(try_from)`), so a `Contact` read from
/// JSON is always usable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ContactRaw")]
pub struct Contact {
    /// Hertz constant C_H, N/m^1.5 (Eq. 7).
    c_h_n_per_m15: f64,
}

#[derive(Deserialize)]
struct ContactRaw {
    c_h_n_per_m15: f64,
}

impl TryFrom<ContactRaw> for Contact {
    type Error = ContactError;
    fn try_from(raw: ContactRaw) -> Result<Self, Self::Error> {
        Contact::new(raw.c_h_n_per_m15)
    }
}

fn check_positive(field: &'static str, value: f64) -> Result<f64, ContactError> {
    if !value.is_finite() {
        Err(ContactError::NotFinite { field, value })
    } else if value <= 0.0 {
        Err(ContactError::NotPositive { field, value })
    } else {
        Ok(value)
    }
}

impl Contact {
    /// A contact with Hertz constant `c_h_n_per_m15` in N/m^1.5 (Eq. 7).
    pub fn new(c_h_n_per_m15: f64) -> Result<Self, ContactError> {
        check_positive("c_h_n_per_m15", c_h_n_per_m15)?;
        Ok(Self { c_h_n_per_m15 })
    }

    /// A contact with Hertz constant given in GN/m^1.5 (the paper's unit).
    pub fn from_gn_per_m15(c_h_gn_per_m15: f64) -> Result<Self, ContactError> {
        check_positive("c_h_gn_per_m15", c_h_gn_per_m15)?;
        Self::new(gn_per_m15_to_n_per_m15(c_h_gn_per_m15))
    }

    /// The paper's contact, C_H = 93.7 GN/m^1.5.
    pub fn paper() -> Self {
        Self {
            c_h_n_per_m15: gn_per_m15_to_n_per_m15(PAPER_C_H_GN_PER_M15),
        }
    }

    /// C_H in N/m^1.5.
    pub fn c_h_n_per_m15(&self) -> f64 {
        self.c_h_n_per_m15
    }

    /// C_H in GN/m^1.5.
    pub fn c_h_gn_per_m15(&self) -> f64 {
        n_per_m15_to_gn_per_m15(self.c_h_n_per_m15)
    }

    /// Contact compression δ = x_w − y − r, m (Eq. 7). All inputs in m,
    /// displacements positive downward, r positive = rail dip.
    #[inline]
    pub fn compression_m(wheel_m: f64, rail_m: f64, irregularity_m: f64) -> f64 {
        wheel_m - rail_m - irregularity_m
    }

    /// Contact force f = C_H·δ^{3/2} for δ > 0, else 0, in N (Eq. 7).
    ///
    /// Never negative; continuous (indeed C¹) at δ = 0. A NaN compression gives
    /// 0 N (treated as no contact); integrators detect NaN states separately.
    #[inline]
    pub fn force_n(&self, compression_m: f64) -> f64 {
        if compression_m > 0.0 {
            self.c_h_n_per_m15 * compression_m * compression_m.sqrt()
        } else {
            0.0
        }
    }

    /// Contact stiffness df/dδ = (3/2)·C_H·δ^{1/2} for δ > 0, else 0, in N/m
    /// (derivative of Eq. 7; for implicit solvers and linearisation).
    #[inline]
    pub fn stiffness_n_per_m(&self, compression_m: f64) -> f64 {
        if compression_m > 0.0 {
            1.5 * self.c_h_n_per_m15 * compression_m.sqrt()
        } else {
            0.0
        }
    }

    /// Force (N) and stiffness df/dδ (N/m) together, sharing one square root.
    #[inline]
    pub fn force_and_stiffness(&self, compression_m: f64) -> (f64, f64) {
        if compression_m > 0.0 {
            let s = compression_m.sqrt();
            (
                self.c_h_n_per_m15 * compression_m * s,
                1.5 * self.c_h_n_per_m15 * s,
            )
        } else {
            (0.0, 0.0)
        }
    }

    /// Static compression δ0 = (W/C_H)^{2/3}, m, under a static wheel load W in N
    /// (Eq. 7 with f = W, the static balance of Eq. 6). W must be finite and ≥ 0.
    pub fn static_compression_m(&self, load_n: f64) -> Result<f64, ContactError> {
        if !load_n.is_finite() {
            return Err(ContactError::NotFinite {
                field: "load_n",
                value: load_n,
            });
        }
        if load_n < 0.0 {
            return Err(ContactError::Negative {
                field: "load_n",
                value: load_n,
            });
        }
        Ok(crate::math::pow(load_n / self.c_h_n_per_m15, 2.0 / 3.0))
    }

    /// Linearised contact stiffness at the static load W (N), in N/m:
    /// k_H = (3/2)·C_H^{2/3}·W^{1/3}, the slope of Eq. (7) at δ0.
    pub fn static_stiffness_n_per_m(&self, load_n: f64) -> Result<f64, ContactError> {
        let d0 = self.static_compression_m(load_n)?;
        Ok(self.stiffness_n_per_m(d0))
    }
}
