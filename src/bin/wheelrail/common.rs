//! What the subcommands share: loading tracks and coefficient sets, and
//! writing files atomically.

use wheelrail::coefficients::{CoefficientSet, shipped_json};
use wheelrail::track::Track;

/// Loads a standard track by id, or a track definition file.
pub fn load_track(arg: &str) -> Result<Track, String> {
    if Track::standard_ids().contains(&arg) {
        return Track::standard(arg).map_err(|e| e.to_string());
    }
    let text = std::fs::read_to_string(arg).map_err(|e| {
        format!(
            "--track {arg:?} is neither a standard track ({}) nor a readable file: {e}",
            Track::standard_ids().join(", ")
        )
    })?;
    Track::from_json(&text).map_err(|e| format!("{arg}: {e}"))
}

/// The coefficient set of `--fit FILE`, or the shipped set `name`.
pub fn coefficient_set(
    fit: Option<&std::path::Path>,
    name: &str,
) -> Result<CoefficientSet, String> {
    if let Some(p) = fit {
        let text = std::fs::read_to_string(p).map_err(|e| format!("--fit {}: {e}", p.display()))?;
        return CoefficientSet::from_json(&text).map_err(|e| format!("{}: {e}", p.display()));
    }
    let text = shipped_json(name).ok_or_else(|| {
        format!(
            "--track {name:?}: no shipped fit; the shipped sets are: {}",
            wheelrail::coefficients::SHIPPED_SETS.join(", ")
        )
    })?;
    CoefficientSet::from_json(text).map_err(|e| e.to_string())
}

/// Writes beside the target and renames, so a failed write leaves no
/// partial file and an existing one intact.
pub fn write_atomically(path: &std::path::Path, text: &str) -> Result<(), String> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| format!("--out {}: {e}", path.display()))
}
