//! `rockjet ... | head -1`: a reader that goes away ends the command quietly (exit 0, nothing
//! on stderr), never with a panic on the closed pipe.

mod common;

use std::process::Stdio;

/// Runs `args` with stdout a pipe whose reading end is closed before the child writes.
fn with_closed_stdout(args: &[&str]) -> std::process::Output {
    let mut child = common::rockjet()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

#[test]
fn printing_commands_end_quietly_when_their_reader_goes_away() {
    for args in [
        &["verify", "--list"][..],
        &[
            "eos",
            "--fluid",
            "co2",
            "--temperature",
            "330",
            "--pressure",
            "1e7",
        ],
        &[
            "nozzle",
            "--fluid",
            "co2",
            "--inlet-pressure",
            "6e7",
            "--inlet-temperature",
            "340",
            "--outlet-pressure",
            "1e5",
            "--format",
            "csv",
        ],
    ] {
        let out = with_closed_stdout(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}
