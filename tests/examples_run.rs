//! Every example runs (issue 7): `plot_paper` writes each figure, `quadruped` and `phantomx`
//! plan and print, and bad arguments fail with one clean line.

mod example_support;

use std::path::{Path, PathBuf};

use example_support::run;

fn assert_fails_cleanly(name: &str, args: &[&str]) {
    let (ok, out, err) = run(name, args);
    assert!(!ok, "{name} {args:?} should fail");
    assert!(out.is_empty(), "{name} {args:?} printed {out}");
    assert_eq!(err.lines().count(), 1, "{name} {args:?}: {err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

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

/// Checks a pitch-and-roll demo's output: every leg's role, the period, and a joint table whose
/// first and last rows are t = 0 and t = T.
fn check_demo(name: &str, legs: usize) {
    let (ok, out, err) = run(name, &["--rate", "5"]);
    assert!(ok, "{name}: {err}");
    assert!(out.contains(&format!("{legs} legs")), "{out}");
    for i in 1..=legs {
        assert!(
            out.contains(&format!("  leg {i}: support"))
                || out.contains(&format!("  leg {i}: follower")),
            "{name}: no role for leg {i} in\n{out}"
        );
    }
    assert!(out.contains("mount yaw ψ =   45.0°"), "{out}");
    assert!(out.contains("period T = 1.98889 s"), "{out}");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip_while(|l| !l.starts_with("joint trajectories"))
        .skip(2)
        .map(|l| {
            l.split_whitespace()
                .map(|x| x.parse().expect("number"))
                .collect()
        })
        .collect();
    // t = 0, 0.2, ..., 1.8 and T; each row: t, yaw, pitch, roll and three angles per leg.
    assert_eq!(rows.len(), 11, "{out}");
    assert!(rows.iter().all(|r| r.len() == 4 + 3 * legs), "{out}");
    assert_eq!(rows[0][0], 0.0);
    let last = rows.last().expect("rows");
    assert!((last[0] - 1.989).abs() < 1e-9, "{out}");

    let (ok, out, err) = run(name, &["--shortest", "--to", "0,-5,4", "--rate", "50"]);
    assert!(ok, "{name} --shortest: {err}");
    assert!(out.contains("the shortest that the joint limits"), "{out}");
    let period: f64 = out
        .lines()
        .find_map(|l| l.strip_prefix("period T = "))
        .and_then(|l| l.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .expect("a period line");
    assert!(period > 0.0 && period < 1.0, "{period}");

    for args in [
        &["--to", "1,2"][..],
        &["--to", "0,inf,0"],
        &["--rate", "0"],
        &["--to", "0,80,0"],
        &["--frobnicate"],
    ] {
        assert_fails_cleanly(name, args);
    }
}

#[test]
fn quadruped_plans_and_prints() {
    check_demo("quadruped", 4);
}

#[test]
fn phantomx_plans_and_prints() {
    check_demo("phantomx", 6);
    // Nose down 24°: the front-left leg cannot keep its foot and steps.
    let (ok, out, err) = run("phantomx", &["--to", "0,-24,-3"]);
    assert!(ok, "{err}");
    assert!(out.contains("  leg 1: follower"), "{out}");
    for i in 2..=6 {
        assert!(out.contains(&format!("  leg {i}: support")), "{out}");
    }
    assert!(out.contains("follower leg 1 steps to"), "{out}");
}

#[test]
fn custom_driver_runs_the_plan_through_the_controller() {
    let (ok, out, err) = run("custom_driver", &[]);
    assert!(ok, "{err}");
    // One header and a row every 20 steps, the last at the end of the plan.
    assert!(out.lines().count() >= 10, "{out}");
    assert!(
        out.lines().last().is_some_and(|l| l.contains("1.99")),
        "{out}"
    );
    // A bus failure is returned, the command held, and the abort stops along the path.
    let (ok, out, err) = run("custom_driver", &["--fail-at", "30"]);
    assert!(ok, "{err}");
    assert!(
        out.contains("driver error: joint actuators driver: communication failure"),
        "{out}"
    );
    assert!(out.contains("abort: a jerk-limited stop"), "{out}");
    assert_fails_cleanly("custom_driver", &["--steps", "x"]);
}

#[test]
#[cfg(all(feature = "json", feature = "toml"))]
fn load_robot_reports_every_problem() {
    let (ok, out, _) = run("load_robot", &["robots/paper_prototype.toml"]);
    assert!(ok && out.contains("a valid robot with 6 legs"), "{out}");
    let (ok, _, err) = run("load_robot", &["tests/data/broken_paper.toml"]);
    assert!(!ok);
    assert!(
        err.contains("legs[3].limits.tibia: min must not exceed max"),
        "{err}"
    );
    assert!(err.lines().count() >= 6, "{err}");
}
