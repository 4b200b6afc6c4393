//! Rational fits of receptances.
