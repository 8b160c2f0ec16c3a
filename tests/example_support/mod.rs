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

/// Checks the joint table after the `joint trajectories` line of `out`: its first header line
/// names the legs, its second the columns (`t (s)`, `yaw`, `pitch`, `roll`, then `q1 q2 q3` for
/// each leg shown). Every column label ends in the text column where its values end on every
/// row, and each leg's name where its `q3` column ends. Returns the number of legs shown.
pub(crate) fn assert_joint_table_aligned(out: &str) -> usize {
    let mut lines = out
        .lines()
        .skip_while(|l| !l.starts_with("joint trajectories"))
        .skip(1);
    let groups = lines.next().expect("a leg header line");
    let labels = lines.next().expect("a column header line");
    let rows: Vec<&str> = lines.take_while(|l| !l.trim().is_empty()).collect();
    assert!(!rows.is_empty(), "no rows in\n{out}");
    // Header labels are separated by two spaces or more (one space is inside `t (s)`), values
    // by whitespace; each gives the text columns where its items end.
    let ends = |line: &str, sep: &str| -> Vec<(String, usize)> {
        let mut v = Vec::new();
        let mut from = 0;
        for part in line.split(sep) {
            let item = part.trim();
            if !item.is_empty() {
                let start = from + part.find(item).expect("inside");
                v.push((item.to_string(), start + item.chars().count()));
            }
            from += part.len() + sep.len();
        }
        v
    };
    let columns = ends(labels, "  ");
    let names: Vec<&str> = columns.iter().map(|(s, _)| s.as_str()).collect();
    let legs = (names.len() - 4) / 3;
    let mut want = vec!["t (s)", "yaw", "pitch", "roll"];
    for _ in 0..legs {
        want.extend(["q1", "q2", "q3"]);
    }
    assert_eq!(names, want, "column labels in\n{labels}");
    for row in &rows {
        let values: Vec<usize> = ends(row, " ").into_iter().map(|(_, e)| e).collect();
        let label_ends: Vec<usize> = columns.iter().map(|(_, e)| *e).collect();
        assert_eq!(
            values, label_ends,
            "the labels do not end where the values do:\n{labels}\n{row}"
        );
    }
    let leg_names = ends(groups, "  ");
    assert_eq!(leg_names.len(), legs, "leg names in\n{groups}");
    for (k, (name, end)) in leg_names.iter().enumerate() {
        assert!(name.starts_with("leg "), "{name:?} in\n{groups}");
        let q3 = columns[4 + 3 * k + 2].1;
        assert_eq!(
            *end, q3,
            "{name} does not end over its q3 column:\n{groups}\n{labels}"
        );
    }
    legs
}
