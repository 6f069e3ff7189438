//! Helpers shared by the integration tests: the binary under test and the check that it
//! succeeded, scratch folders and the committed tiny scene (`tests/common/tiny.toml`).
// Each test crate uses only some of these.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The `rockjet` binary of this build, ready for arguments.
pub fn rockjet() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rockjet"))
}

/// Runs `rockjet` with `args` and collects its output.
pub fn run(args: &[&str]) -> Output {
    rockjet().args(args).output().expect("the binary runs")
}

/// Asserts that a run exited 0, showing its stdout and stderr if not.
pub fn assert_succeeded(output: &Output) {
    assert!(
        output.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// A path for one test, unique to this process, with nothing at it.
pub fn fresh_path(name: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("rockjet-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&path);
    let _ = std::fs::remove_file(&path);
    path
}

/// A fresh empty folder for one test, unique to this process.
pub fn scratch(name: &str) -> PathBuf {
    let dir = fresh_path(name);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// The tiny scene as committed.
pub const TINY_SCENE: &str = include_str!("tiny.toml");

/// The tiny scene run to `end_us` with outputs every `output_us`.
pub fn tiny_scene(end_us: f64, output_us: f64) -> String {
    TINY_SCENE
        .replace("end_time_us = 4.0", &format!("end_time_us = {end_us}"))
        .replace(
            "output_interval_us = 2.0",
            &format!("output_interval_us = {output_us}"),
        )
}

/// A fresh folder holding `scene.toml` with `text`; returns the file's path.
pub fn scene_file(name: &str, text: &str) -> PathBuf {
    let path = scratch(name).join("scene.toml");
    std::fs::write(&path, text).expect("scene file");
    path
}
