#![cfg(not(target_arch = "wasm32"))]
//! The `wheelrail` binary answers `--version` and `--help`.

use std::process::Command;

fn run(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .expect("the wheelrail binary runs");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    (out.status.success(), text)
}

#[test]
fn version_prints_the_crate_version() {
    let (ok, out) = run(&["--version"]);
    assert!(ok);
    assert_eq!(
        out.trim(),
        format!("wheelrail {}", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn help_describes_the_tool() {
    let (ok, out) = run(&["--help"]);
    assert!(ok);
    assert!(out.contains("Usage: wheelrail"), "{out}");
    assert!(out.contains("wheel–rail"), "{out}");
}

#[test]
fn unknown_flag_fails() {
    let (ok, _) = run(&["--no-such-flag"]);
    assert!(!ok);
}

/// A reader that closes the pipe early (`wheelrail … | head`) ends the
/// tool quietly: no panic message on stderr.
#[cfg(unix)]
#[test]
fn closed_stdout_is_not_a_panic() {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args([
            "receptance",
            "--track",
            "pieringer2008",
            "--x",
            "0",
            "--freq",
            "1:3000:20000",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the wheelrail binary runs");
    let mut first = [0u8; 64];
    let mut stdout = child.stdout.take().expect("stdout");
    stdout.read_exact(&mut first).expect("some output");
    drop(stdout);
    let out = child.wait_with_output().expect("wait");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}
