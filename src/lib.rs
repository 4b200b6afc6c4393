//! # wheelrail
//!
//! Vertical wheel–rail interaction over rail welds and wheel flats, after
//! Correa, Vadillo, Santamaria & Gómez, *A rational fraction polynomials model to
//! study vertical dynamic wheel–rail interaction*, J. Sound Vib. 331 (2012) 1844–1858.
//!
//! The pipeline is the paper's:
//! 1. [`track`]: the point receptance α(x, ω) of a discretely supported rail at
//!    positions x along a sleeper bay;
//! 2. [`fit`]: a stable rational fit of each receptance;
//! 3. the fits become ODEs whose coefficients vary with the wheel's position;
//! 4. [`contact`]: a non-linear Hertzian spring couples them to a wheel mass;
//! 5. [`simulate`]: integrate in time as the wheel rolls over an
//!    [`irregularity`].
//!
//! Conventions everywhere in the core: SI units, time dependence e^{iωt},
//! displacements positive downward, irregularity r positive = dip (paper, Eq. 7).

// The library's unit tests are native `#[test]`s: built as a test harness
// for wasm32 (as `wasm-pack test`'s `cargo build --tests` does), the crate
// is empty, so that the browser tests' build does not compile the library a
// second time.
#![cfg(not(all(test, target_arch = "wasm32")))]

// Front ends above the scenario (native only): the folder run of
// `wheelrail assess` and the accuracy table of `wheelrail validate`.
#[cfg(not(target_arch = "wasm32"))]
pub mod accuracy;
pub mod assess;
#[cfg(not(target_arch = "wasm32"))]
pub mod batch;
pub mod coefficients;
pub mod contact;
pub mod fit;
pub mod format;
pub mod input;
// Reference cases shared by the tests and the benchmarks; not API.
#[doc(hidden)]
pub mod fixtures;
pub mod irregularity;
pub mod json;
pub mod math;
pub mod plot;
pub mod reference;
pub mod scenario;
pub mod simulate;
pub mod track;
pub mod vehicle;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

/// Complex double, as used for receptances (m/N) under the e^{iωt} convention.
pub type C64 = nalgebra::Complex<f64>;

/// The crate version, as reported by the CLI and written into generated data.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
