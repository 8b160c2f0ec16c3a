//! The figures example runs: `plot_paper` writes each figure it promises, and bad arguments fail
//! with one clean line.

#[path = "../../tests/example_support/mod.rs"]
mod example_support;

use std::path::{Path, PathBuf};

use example_support::{assert_fails_cleanly, run};

/// The figures `plot_paper` promises, with a word each must contain.
const FIGURES: [(&str, &str); 8] = [
    ("fig3_attitude_rate.svg", "attitude rate"),
    ("fig4_attitude_acceleration.svg", "impulse"),
    ("fig5_joint_angles.svg", "leg 6"),
    ("fig6_joint_rates.svg", "V_e"),
    ("fig7_follower_foot.svg", "velocity (cm/s)"),
    ("stability_margin.svg", "threshold"),
    ("support_polygon.svg", "support polygon"),
    ("closed_loop_rates.svg", "simulated IMU"),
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
