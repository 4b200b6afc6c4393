#![cfg(not(target_arch = "wasm32"))]
//! What users read names publications, never the project's own trackers:
//! no "issue #12" or "issue 8" in the page, the data files, the README or
//! the reports wheelrail writes.

use std::path::{Path, PathBuf};
use wheelrail::assess::Criteria;
use wheelrail::batch::{self, BatchOptions};
use wheelrail::scenario::{Calculator, Scenario, WeldInput};

/// An internal reference: "issue" followed by a number, with or without
/// "#" ("issue #8", "issue 12", "Issue #13").
fn internal_reference(text: &str) -> Option<String> {
    let lower = text.to_lowercase();
    let mut from = 0;
    while let Some(i) = lower[from..].find("issue") {
        let at = from + i;
        let rest = lower[at + 5..].trim_start_matches([' ', '#']);
        if rest.starts_with(|c: char| c.is_ascii_digit()) {
            let end = (at + 30).min(text.len());
            return Some(text[at..end].to_string());
        }
        from = at + 5;
    }
    None
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

#[test]
fn the_reference_finder_finds_what_it_should() {
    assert!(internal_reference("as quoted in wheelrail issue #8 (not").is_some());
    assert!(internal_reference("see Issue 12").is_some());
    assert!(internal_reference("an issue with the fit").is_none());
    assert!(
        internal_reference("tissue #3").is_some(),
        "a false alarm is fine"
    );
}

#[test]
fn the_page_the_data_and_the_readme_cite_no_internal_references() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = vec![root.join("README.md")];
    files(&root.join("www"), &mut all);
    files(&root.join("data"), &mut all);
    let mut found = Vec::new();
    for f in all {
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        if let Some(r) = internal_reference(&text) {
            found.push(format!("{}: {r}", f.display()));
        }
    }
    assert!(found.is_empty(), "{found:#?}");
}

#[test]
fn the_reports_cite_no_internal_references() {
    // The assessment's CSV and HTML reports, the series CSV and the shipped
    // criteria's sources, as written for the shipped welds.
    let set = wheelrail::fixtures::shipped_set("correa2012-table1");
    let options = BatchOptions::new(&set, 120.0, Criteria::shipped().unwrap());
    let calc = Calculator::new(set.clone());
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/welds");
    let files = batch::find_profiles(&dir).unwrap();
    let rows = batch::run(&calc, &files, &options, &|_, _| {});
    let mut csv = Vec::new();
    batch::write_csv(&rows, &options, &mut csv).unwrap();
    let html = batch::html_report(&rows, &options);
    let s = Scenario {
        weld: Some(WeldInput::inline(&wheelrail::fixtures::weld_profile(
            "synthetic-dip-0.15mm-5mm.csv",
        ))),
        ..Scenario::default()
    };
    let series = Calculator::new(set).run(&s).unwrap().series_csv(&s);
    let c = Criteria::shipped().unwrap();
    for (what, text) in [
        ("assess CSV", String::from_utf8(csv).unwrap()),
        ("assess HTML", html),
        ("series CSV", series),
        ("band source", c.bands.source.clone()),
        ("gradient source", c.gradient_limits.source.clone()),
    ] {
        assert_eq!(internal_reference(&text), None, "{what}");
    }
    // The gradient limits name their publication.
    assert!(
        c.gradient_limits
            .source
            .contains("Steenbergen and C. Esveld")
    );
    assert!(c.gradient_limits.source.contains("Proc. IMechE Part F"));
    assert!(c.bands.source.starts_with("example acceptance values"));
}
