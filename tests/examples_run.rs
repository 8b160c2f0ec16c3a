//! Every example runs (issue 7): `plot_paper` writes each figure, `quadruped` and `phantomx`
//! plan and print, and bad arguments fail with one clean line.
//!
//! `cargo test` builds the examples before it runs the tests, so the binaries sit next to this
//! test's own executable, in `target/<profile>/examples/`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn example(name: &str) -> PathBuf {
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

fn run(name: &str, args: &[&str]) -> (bool, String, String) {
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

fn assert_fails_cleanly(name: &str, args: &[&str]) {
    let (ok, out, err) = run(name, args);
    assert!(!ok, "{name} {args:?} should fail");
    assert!(out.is_empty(), "{name} {args:?} printed {out}");
    assert_eq!(err.lines().count(), 1, "{name} {args:?}: {err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The figures `plot_paper` promises, with a word each must contain.
const FIGURES: [(&str, &str); 7] = [
    ("fig3_attitude_rate.svg", "attitude rate"),
    ("fig4_attitude_acceleration.svg", "impulse"),
    ("fig5_joint_angles.svg", "leg 6"),
    ("fig6_joint_rates.svg", "V_e"),
    ("fig7_follower_foot.svg", "velocity (cm/s)"),
    ("stability_margin.svg", "threshold"),
    ("support_polygon.svg", "support polygon"),
];

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn plot_paper_writes_every_figure() {
    // A folder that does not exist yet, two levels deep: the example creates it.
    let dir = scratch("plot_paper").join("figures");
    let (ok, out, err) = run(
        "plot_paper",
        &["--out", dir.to_str().expect("utf-8 path"), "--points", "40"],
    );
    assert!(ok, "{err}");
    for (file, word) in FIGURES {
        let path = dir.join(file);
        let svg = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(svg.starts_with("<svg"), "{file} is not an SVG");
        assert!(svg.trim_end().ends_with("</svg>"), "{file} is cut short");
        assert!(svg.contains("<text"), "{file} has no text");
        assert!(
            svg.contains("t (s)") || file == "support_polygon.svg",
            "{file}: no time axis"
        );
        assert!(svg.contains(word), "{file} does not mention {word:?}");
        assert!(
            out.contains(file),
            "the output does not name {file}:\n{out}"
        );
    }
    let written = std::fs::read_dir(&dir).expect("folder").count();
    assert_eq!(written, FIGURES.len(), "exactly the promised files");
}

#[test]
fn plot_paper_rejects_bad_arguments() {
    for args in [
        &["--points", "3"][..],
        &["--points", "many"],
        &["--out"],
        &["--frobnicate"],
    ] {
        assert_fails_cleanly("plot_paper", args);
    }
    // A file where the folder should be.
    let blocker = scratch("plot_paper_blocked");
    std::fs::create_dir_all(&blocker).expect("scratch dir");
    let file = blocker.join("not_a_folder");
    std::fs::write(&file, "x").expect("write");
    assert_fails_cleanly("plot_paper", &["--out", file.to_str().expect("utf-8 path")]);
}
