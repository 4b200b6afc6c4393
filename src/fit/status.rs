//! How the iterations of a fit ended. Reaching the iteration limit is a
//! status in the report, not an error (STYLE.md, after argmin): the model
//! is still usable. Both methods produce it; the report carries it.

use serde::{Deserialize, Serialize};

/// Whether the iterations of a fit met their tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FitStatus {
    /// The tolerance was met (for RFP–GA: by every section's final fit).
    Converged,
    /// The iteration limit was reached first; the model is still usable.
    IterationLimit,
}
