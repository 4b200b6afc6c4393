//! Time-domain moving-wheel simulation.
//!
//! The wheel (Eq. 6, a mass m_w under its static load W) rides on the rail
//! through the Hertzian spring of Eq. (7) ([`crate::contact`]) over an
//! irregularity r(x) ([`crate::irregularity`]); the rail's response comes from
//! the track fits written as first-order ODEs. This module holds the pieces:
//!
//! - [`integrate`]: ODE integrators for y' = f(t, y) — fixed-step RK4 and
//!   adaptive Dormand–Prince 5(4) with dense output, fixed-interval sampling
//!   and event location (contact loss and re-contact, where Eq. 7 is
//!   non-smooth).

pub mod integrate;
pub mod moving;
