//! The paper's comparison (Section 6.1, Table 5), on the simulated robot: the Section 5
//! maneuver with each time law on the same period, in closed loop.
//!
//! ```text
//! cargo run --release --example compare_methods                 # the tables
//! cargo run --release --example compare_methods -- --csv runs.csv
//! ```
//!
//! Options:
//! - `--csv PATH`: also write every control step of every run to PATH;
//! - `--rate HZ`: the control rate (default 500);
//! - `--settle SECONDS`: how long to watch after the end (default 1);
//! - `--seed N`: the IMU noise seed (default 1);
//! - `--ideal`: ideal servos, a rigid body and an ideal IMU;
//! - `--open-loop`: no attitude correction (both gains zero).
//!
//! All four methods run on the paper's period T = 1.98889 s: the S-curve at its own period,
//! trapezoidal and linear built on T, the jerk-limited profile scaled to T. Angles are printed
//! in degrees. The figures are whatever the simulation gives; the simulated robot is described
//! in `hexapose::sim`.
//!
//! The CSV has a header line, then one row per method and control step:
//! `method,t,target_yaw,..,target_yaw_rate,..,imu_t,imu_target_yaw_rate,..,imu_yaw_rate,..,
//! body_yaw,..,body_yaw_rate,..,body_jerk` in seconds, degrees, degrees per second and degrees
//! per second cubed.

use std::fmt::Write as _;
use std::process::ExitCode;

use hexapose::control::ControllerConfig;
use hexapose::sim::{run, Experiment, Run, SimConfig};
use hexapose::{AnyProfile, PeriodChoice, PlanRequest, PlannerConfig, PosturePlanner};

struct Args {
    csv: Option<String>,
    experiment: Experiment,
}

fn parse() -> Result<Args, String> {
    let mut args = Args {
        csv: None,
        experiment: Experiment::default(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--csv" => args.csv = Some(value("--csv")?),
            "--rate" => {
                args.experiment.control_rate_hz = value("--rate")?
                    .parse()
                    .map_err(|e| format!("--rate: {e}"))?
            }
            "--settle" => {
                args.experiment.settle_time = value("--settle")?
                    .parse()
                    .map_err(|e| format!("--settle: {e}"))?
            }
            "--seed" => {
                args.experiment.sim.imu.seed = value("--seed")?
                    .parse()
                    .map_err(|e| format!("--seed: {e}"))?
            }
            "--ideal" => {
                let seed = args.experiment.sim.imu.seed;
                args.experiment.sim = SimConfig::ideal();
                args.experiment.sim.imu.seed = seed;
            }
            "--open-loop" => args.experiment.controller = ControllerConfig::open_loop(),
            "-h" | "--help" => {
                return Err(
                    "usage: compare_methods [--csv PATH] [--rate HZ] [--settle S] [--seed N] [--ideal] [--open-loop]"
                        .into(),
                )
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    Ok(args)
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    match compare(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn compare(args: &Args) -> Result<(), String> {
    let request = PlanRequest::<f64, 6>::paper_section5();
    let smooth = PosturePlanner::new(PlannerConfig::paper())
        .plan(&request)
        .map_err(|e| e.to_string())?;
    let period = smooth.period();
    let methods = [
        ("linear", AnyProfile::linear(period), PeriodChoice::Natural),
        (
            "trapezoidal",
            AnyProfile::trapezoidal(period),
            PeriodChoice::Natural,
        ),
        ("smooth", Ok(AnyProfile::paper()), PeriodChoice::Natural),
        (
            "jerk-limited",
            AnyProfile::jerk_limited(1.0, 4.0, 20.0),
            PeriodChoice::Fixed(period),
        ),
    ];
    let exp = &args.experiment;
    println!(
        "Section 5 maneuver E_f = [0, 5, 0]° -> E_a = [5, 18, 10]°, T = {period:.5} s, \
         closed loop at {} Hz, {} s watched after the end.",
        exp.control_rate_hz, exp.settle_time
    );
    println!(
        "Target n: the plan's Euler rate at the IMU reading's timestamp; measured m: the Euler \
         rate from the IMU's gyro."
    );
    println!(
        "The point is the reading with the largest |m - n| during the plan; λ = |m - n|/|n| \
         (the paper's deviation), λ_peak = |m - n|/max|n|.\n"
    );
    println!(
        "{:<13} {:<6} {:>8} {:>12} {:>12} {:>10} {:>9} {:>9}",
        "method", "axis", "t (s)", "n (°/s)", "m (°/s)", "m-n (°/s)", "λ (%)", "λ_peak %"
    );
    let mut runs: Vec<(&str, Run)> = Vec::new();
    for (name, profile, period_choice) in methods {
        let config = PlannerConfig {
            profile: profile.map_err(|e| format!("{name}: {e}"))?,
            period: period_choice,
            ..PlannerConfig::paper()
        };
        let plan = PosturePlanner::new(config)
            .plan(&request)
            .map_err(|e| format!("{name}: {e}"))?;
        let r = run(&plan, exp).map_err(|e| format!("{name}: {e}"))?;
        for (axis, d) in ["yaw", "pitch", "roll"].iter().zip(&r.summary.deviations) {
            println!(
                "{:<13} {:<6} {:>8.3} {:>12.3} {:>12.3} {:>10.3} {:>9.1} {:>9.1}",
                name,
                axis,
                d.time,
                deg(d.target),
                deg(d.measured),
                deg(d.deviation),
                100.0 * d.of_target,
                100.0 * d.of_peak
            );
        }
        runs.push((name, r));
    }
    println!();
    println!(
        "{:<13} {:>18} {:>18} {:>10} {:>20} {:>20} {:>9} {:>8}",
        "method",
        "plan jerk (°/s³)",
        "body jerk (°/s³)",
        "at t (s)",
        "after end: |ω| (°/s)",
        "after end: swing (°)",
        "fallback",
        "clamped"
    );
    for (name, r) in &runs {
        let s = &r.summary;
        let planned = if s.planned_peak_jerk.is_finite() {
            format!("{:.1}", deg(s.planned_peak_jerk))
        } else {
            "unbounded".to_string()
        };
        println!(
            "{:<13} {:>18} {:>18.1} {:>10.3} {:>20.3} {:>20.4} {:>9} {:>8}",
            name,
            planned,
            deg(s.body_peak_jerk),
            s.body_peak_jerk_time,
            deg(s.residual_rate),
            deg(s.residual_swing),
            s.fallbacks,
            s.limited_steps
        );
    }
    if let Some(path) = &args.csv {
        std::fs::write(path, csv(&runs)).map_err(|e| format!("{path}: {e}"))?;
        println!("\nwrote {path}");
    }
    Ok(())
}

fn csv(runs: &[(&str, Run)]) -> String {
    let mut out = String::from(
        "method,t,target_yaw,target_pitch,target_roll,target_yaw_rate,target_pitch_rate,\
         target_roll_rate,imu_t,imu_target_yaw_rate,imu_target_pitch_rate,imu_target_roll_rate,\
         imu_yaw_rate,imu_pitch_rate,imu_roll_rate,body_yaw,body_pitch,body_roll,body_yaw_rate,\
         body_pitch_rate,body_roll_rate,body_jerk\n",
    );
    for (name, r) in runs {
        for p in &r.trace {
            let mut cols = vec![p.time];
            cols.extend(p.target.to_degrees());
            cols.extend(p.target_rates.to_degrees());
            cols.push(p.imu_time);
            cols.extend(p.imu_target_rates.to_degrees());
            cols.extend(p.imu_rates.to_degrees());
            cols.extend(p.body_attitude.to_degrees());
            cols.extend(p.body_rates.to_degrees());
            cols.push(deg(p.body_jerk));
            out.push_str(name);
            for c in cols {
                let _ = write!(out, ",{c:.6}");
            }
            out.push('\n');
        }
    }
    out
}
