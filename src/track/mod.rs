//! Track models: definitions, receptance.
