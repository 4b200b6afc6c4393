//! Time-domain moving-wheel simulation.
