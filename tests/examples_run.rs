//! Every example runs: `quadruped` and `phantomx` plan and print, `custom_driver` drives the
//! controller, `level_on_slope` levels the simulated robot, `prepare_lift` shifts the body before a lift,
//! `load_robot` reports every problem, and bad arguments fail with one clean line.
//! The figures example, `plot_paper`, is run by the `hexapose-tools` member
//! (`tools/tests/plot_paper.rs`).

mod example_support;

use example_support::{assert_fails_cleanly, assert_joint_table_aligned, run};

/// Checks a pitch-and-roll demo's output: every leg's role, the period, and a joint table whose
/// headers sit over their columns and whose first and last rows are t = 0 and t = T.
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
    // Every leg supports or follows: all are in the table.
    assert_eq!(assert_joint_table_aligned(&out), legs, "{out}");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip_while(|l| !l.starts_with("joint trajectories"))
        .skip(3)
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

/// The template's pretend IMU reads the attitude of the last step with a pitch-only bias: the
/// correction goes against the bias in pitch and nowhere else. (Stamped with the current step's
/// instant instead of the one it describes, each reading was a step behind the plan, the
/// controller took the plan's motion between steps for an attitude error, and "corrected" yaw
/// and roll as well.)
#[test]
fn custom_driver_corrects_a_pitch_bias_in_pitch_only() {
    let (ok, out, err) = run("custom_driver", &[]);
    assert!(ok, "{err}");
    let corrections: Vec<Vec<f64>> = out
        .lines()
        .filter_map(|l| l.split_once('[')?.1.strip_suffix(']'))
        .map(|c| {
            c.split(", ")
                .map(|x| x.parse().expect("a number"))
                .collect()
        })
        .collect();
    assert!(corrections.len() >= 10, "{out}");
    for c in &corrections {
        // Printed to 0.001°: yaw and roll print as ±0.000.
        assert!(c[0].abs() < 5e-4 && c[2].abs() < 5e-4, "{c:?} in\n{out}");
    }
    // The pretend bias is +0.2° of pitch; by the end the correction is well against it.
    let last = corrections.last().expect("rows");
    assert!(last[1] < -0.1, "{last:?}");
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

/// The robot on a 10° slope levels itself in closed loop: its body ends within a tenth of a
/// degree of horizontal (the simulated IMU's bias is what is left) at the height asked.
#[test]
fn level_on_slope_levels_the_body_in_closed_loop() {
    let (ok, out, err) = run("level_on_slope", &[]);
    assert!(ok, "{err}");
    let numbers = |line: &str| -> Vec<f64> {
        line.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
            .filter_map(|w| w.parse().ok())
            .collect()
    };
    let before = out
        .lines()
        .find(|l| l.starts_with("before:"))
        .expect("before");
    let after = out
        .lines()
        .find(|l| l.starts_with("after:"))
        .expect("after");
    let (b, a) = (numbers(before), numbers(after));
    // yaw, pitch, roll (°) and the height (cm).
    assert!(b[1].abs() > 8.0 && b[2].abs() > 4.0, "{before}");
    assert!(a[1].abs() < 0.1 && a[2].abs() < 0.1, "{after}");
    assert!((a[3] - 9.0).abs() < 0.05, "{after}");
    let (ok, out, err) = run("level_on_slope", &["--height", "7.5", "--slope", "6"]);
    assert!(ok, "{err}");
    let after = out
        .lines()
        .find(|l| l.starts_with("after:"))
        .expect("after");
    assert!((numbers(after)[3] - 7.5).abs() < 0.05, "{after}");
    assert_fails_cleanly("level_on_slope", &["--height", "x"]);
    assert_fails_cleanly("level_on_slope", &["--height", "500"]);
}

/// Preparing to lift leg 1: the shift raises the margin without it from 4.75 cm to above the
/// 6 cm asked for; asking for more than the other feet allow is one clean error line.
#[test]
fn prepare_lift_shifts_the_body_before_a_leg_lifts() {
    let (ok, out, err) = run("prepare_lift", &[]);
    assert!(ok, "{err}");
    let margin = |prefix: &str| -> f64 {
        let line = out.lines().find(|l| l.starts_with(prefix)).expect(prefix);
        let after = line.split("margin without leg 1: ").nth(1).expect("margin");
        after
            .split(' ')
            .next()
            .expect("number")
            .parse()
            .expect("number")
    };
    assert!(margin("before:") < 6.0, "{out}");
    assert!(margin("after:") >= 6.0, "{out}");
    assert_fails_cleanly("prepare_lift", &["--margin", "20"]);
    assert_fails_cleanly("prepare_lift", &["--leg", "7"]);
}
