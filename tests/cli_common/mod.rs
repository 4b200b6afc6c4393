//! Running the `wheelrail` binary, shared by the CLI tests.
#![allow(dead_code)]

use std::process::Command;

/// Runs `wheelrail args…`: the exit status, stdout and stderr.
pub fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .expect("the wheelrail binary runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
