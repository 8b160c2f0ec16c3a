//! The comparison's claim, on the default simulated robot: the paper's S-curve's largest
//! attitude-rate deviation is well below the linear method's, on every axis and for several
//! noise seeds, and it leaves the body ringing less after the end. Also runs the
//! `compare_methods` example itself and checks its table and CSV.
//!
//! The margins asserted are ones the simulation shows with room to spare (the linear method's
//! velocity step gives about 100 % of the peak rate on every axis; the S-curve stays below about
//! 30 %), not the paper's figures.

#![cfg(feature = "sim")]

mod example_support;
mod hal_support;

use std::process::Command;

use example_support::example;

use hal_support::plans;
use hexapose::sim::{run, Experiment};

#[test]
fn smooth_deviates_far_less_than_linear() {
    let [linear, _, smooth, _] = plans();
    for seed in [1, 2, 3] {
        let mut exp = Experiment::default();
        exp.sim.imu.seed = seed;
        let lin = run(linear, &exp).unwrap().summary;
        let smo = run(smooth, &exp).unwrap().summary;
        for axis in 0..3 {
            let (l, s) = (lin.deviations[axis], smo.deviations[axis]);
            assert!(
                s.of_peak < 0.5 * l.of_peak,
                "seed {seed} axis {axis}: smooth {:.3} vs linear {:.3}",
                s.of_peak,
                l.of_peak
            );
            assert!(l.of_peak > 0.8, "the linear step is a full-rate jump");
        }
        assert!(smo.residual_rate < 0.5 * lin.residual_rate);
        assert!(smo.residual_swing < 0.5 * lin.residual_swing);
        assert!(smo.planned_peak_jerk.is_finite() && !lin.planned_peak_jerk.is_finite());
        assert_eq!(smo.fallbacks, 0);
    }
}

#[test]
fn the_example_prints_a_table_per_method_and_writes_csv() {
    let csv = std::env::temp_dir().join(format!("hexapose_compare_{}.csv", std::process::id()));
    let out = Command::new(example("compare_methods"))
        .args(["--settle", "0.2", "--csv"])
        .arg(&csv)
        .output()
        .expect("the example runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for method in ["linear", "trapezoidal", "smooth", "jerk-limited"] {
        for axis in ["yaw", "pitch", "roll"] {
            let row = stdout
                .lines()
                .find(|l| {
                    let mut w = l.split_whitespace();
                    w.next() == Some(method) && w.next() == Some(axis)
                })
                .unwrap_or_else(|| panic!("no {method} {axis} row in\n{stdout}"));
            let cols: Vec<f64> = row
                .split_whitespace()
                .skip(2)
                .map(|x| x.parse().expect("a number"))
                .collect();
            assert_eq!(cols.len(), 6, "{row}");
        }
    }
    let text = std::fs::read_to_string(&csv).expect("the CSV was written");
    std::fs::remove_file(&csv).ok();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "method");
    assert_eq!(header[1], "t");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let steps = ((1.98889 + 0.2) * 500.0f64).ceil() as usize + 1;
    assert_eq!(rows.len(), 4 * steps);
    let bad = Command::new(example("compare_methods"))
        .arg("--rate")
        .arg("fast")
        .output()
        .unwrap();
    assert!(!bad.status.success());
}
