//! Shared by the tests that run the examples (`tests/examples_run.rs` and, with `#[path]`,
//! `tools/tests/plot_paper.rs`): where `cargo test` put their binaries, running one to
//! completion, and checking a clean failure.
//!
//! `cargo test` builds the examples before it runs the tests, so the binaries sit next to the
//! test's own executable, in `target/<profile>/examples/`.

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// The path of example `name`'s binary (asserted to exist).
pub(crate) fn example(name: &str) -> PathBuf {
    let mut dir = std::env::current_exe().expect("test binary path");
    dir.pop(); // the test binary
    if dir.ends_with("deps") {
        dir.pop();
    }
    let path = dir.join("examples").join(name);
    assert!(
        path.exists(),
        "{} is not built; run through cargo test",
        path.display()
    );
    path
}

/// Runs example `name` with `args`: whether it succeeded, its stdout and its stderr.
pub(crate) fn run(name: &str, args: &[&str]) -> (bool, String, String) {
    let out = Command::new(example(name))
        .args(args)
        .output()
        .expect("the example runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs example `name` with `args` and asserts that it fails with one clean `error: ` line on
/// stderr and nothing on stdout.
pub(crate) fn assert_fails_cleanly(name: &str, args: &[&str]) {
    let (ok, out, err) = run(name, args);
    assert!(!ok, "{name} {args:?} should fail");
    assert!(out.is_empty(), "{name} {args:?} printed {out}");
    assert_eq!(err.lines().count(), 1, "{name} {args:?}: {err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
