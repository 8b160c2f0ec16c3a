//! The paper's Table 5 comparison in a rigid-body physics engine: the Section 5 maneuver with
//! each time law on the same period, in closed loop, on the robot of
//! [`PhysicsConfig::hobby_hexapod`] (every parameter an assumption, listed there).
//!
//! ```text
//! cargo run --release -p hexapose-physics --example table5
//! cargo run --release -p hexapose-physics --example table5 -- --open-loop
//! cargo run --release -p hexapose-physics --example table5 -- --csv runs.csv
//! ```
//!
//! Options: `--open-loop` forces the plan's joints without the IMU loop; `--seed N` sets the
//! IMU noise seed (default 1); `--csv PATH` writes every control step of every run.
//!
//! The robot first stands 1 s under gravity holding the start joints; the plan then runs with
//! the `PostureController` at 500 Hz and is watched for 1 s after its end. The deviation is
//! measured as in `hexapose::sim::run`: at each new IMU reading during the plan, the Euler
//! rates from its gyro (m) against the plan's rates at the reading's timestamp (n); the row is
//! the reading with the largest |m − n|, with λ = |m − n|/|n| (the paper's measure) and
//! λ_peak = |m − n|/max|n|.

use std::fmt::Write as _;
use std::process::ExitCode;

use hexapose::control::ControllerConfig;
use hexapose::{AnyProfile, PeriodChoice, PlanRequest, PlannerConfig, PosturePlanner};
use hexapose_physics::{run, Drive, PhysicsConfig, PhysicsRun, RunOptions};

const JOINTS: [&str; 3] = ["coxa", "femur", "tibia"];

fn main() -> ExitCode {
    match table() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn table() -> Result<(), String> {
    let mut drive = Drive::ClosedLoop(ControllerConfig::default());
    let mut config = PhysicsConfig::hobby_hexapod();
    let mut csv_path = None;
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--open-loop" => drive = Drive::OpenLoop,
            "--seed" => {
                config.imu.seed = it
                    .next()
                    .and_then(|v| v.parse().ok())
                    .ok_or("--seed needs a whole number")?
            }
            "--csv" => csv_path = Some(it.next().ok_or("--csv needs a path")?),
            "-h" | "--help" => {
                return Err("usage: table5 [--open-loop] [--seed N] [--csv PATH]".into())
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    let options = RunOptions::table5();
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
        ("S-curve", Ok(AnyProfile::paper()), PeriodChoice::Natural),
        (
            "jerk-limited",
            AnyProfile::jerk_limited(1.0, 4.0, 20.0),
            PeriodChoice::Fixed(period),
        ),
    ];
    println!(
        "Section 5 maneuver E_f = [0, 5, 0]° -> E_a = [5, 18, 10]°, T = {period:.5} s, in rapier3d \
         (f64), step {} ms, {}.",
        config.timestep * 1e3,
        match drive {
            Drive::ClosedLoop(_) => format!("closed loop at {} Hz", options.control_rate_hz),
            Drive::OpenLoop => "open loop".to_string(),
        }
    );
    println!(
        "Robot: PhysicsConfig::hobby_hexapod (assumed: body {} kg, links {}/{}/{} g, servos \
         k = {} N·m/rad, d = {} N·m·s/rad, {} N·m, friction {}, foot radius {} mm).",
        config.body.mass,
        config.links.coxa * 1e3,
        config.links.femur * 1e3,
        config.links.tibia * 1e3,
        config.servo.stiffness,
        config.servo.damping,
        config.servo.max_torque,
        config.friction,
        config.foot_radius * 1e3
    );
    println!(
        "Settled {} s under gravity first; watched {} s after the end.\n",
        options.settle_time, options.watch_time
    );
    let mut runs: Vec<(&str, PhysicsRun<6>)> = Vec::new();
    for (name, profile, period_choice) in methods {
        let cfg = PlannerConfig {
            profile: profile.map_err(|e| format!("{name}: {e}"))?,
            period: period_choice,
            ..PlannerConfig::paper()
        };
        let plan = PosturePlanner::new(cfg)
            .plan(&request)
            .map_err(|e| format!("{name}: {e}"))?;
        let r = run(&plan, config, &options, drive).map_err(|e| format!("{name}: {e}"))?;
        runs.push((name, r));
    }
    for (title, support_only) in [
        ("Largest deviation over the whole plan [0, T]:", false),
        (
            "Largest deviation while only the support feet carry load (the follower in the air):",
            true,
        ),
    ] {
        println!("{title}");
        println!(
            "{:<13} {:<6} {:>7} {:>10} {:>10} {:>9} {:>9}",
            "method", "axis", "t (s)", "n (°/s)", "m (°/s)", "λ (%)", "λ_peak %"
        );
        for (name, r) in &runs {
            let devs = if support_only {
                &r.summary.deviations_support_only
            } else {
                &r.summary.deviations
            };
            for (axis, d) in ["yaw", "pitch", "roll"].iter().zip(devs) {
                println!(
                    "{:<13} {:<6} {:>7.3} {:>10.3} {:>10.3} {:>9.1} {:>9.1}",
                    name,
                    axis,
                    d.time,
                    deg(d.target),
                    deg(d.measured),
                    100.0 * d.of_target,
                    100.0 * d.of_peak
                );
            }
        }
        println!();
    }
    println!(
        "For reference only (the paper's prototype, whose servos, compliance and IMU it does not \
         give; nothing here is tuned to it):\n  Table 5 λ: uniform 62.5, 8.1, 30.5 %; smooth 5.5, \
         3.2, 2.7 %."
    );

    println!(
        "\n{:<13} {:>13} {:>12} {:>22} {:>20} {:>24}",
        "method",
        "after: |ω| °/s",
        "after: swing °",
        "peak torque N·m",
        "slip mm (2, 3, 6)",
        "foot centre mm (2, 3, 6)"
    );
    for (name, r) in &runs {
        let s = &r.summary;
        let (tau, leg, joint) = s.peak_torque;
        let mm = |v: &[Option<f64>]| {
            v.iter()
                .flatten()
                .map(|x| format!("{:.2}", x * 1e3))
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!(
            "{:<13} {:>13.3} {:>14.4} {:>13.3} (leg {} {}) {:>20} {:>24}",
            name,
            deg(s.residual_rate),
            deg(s.residual_swing),
            tau,
            leg + 1,
            JOINTS[joint],
            mm(&s.slip),
            mm(&s.foot_shift)
        );
    }

    println!("\nCentre of pressure from the contact forces against the planner's (mm):");
    println!(
        "{:<13} {:>10} {:>8} {:>27} {:>17} {:>12} {:>12} {:>7}",
        "method",
        "max |Δp|",
        "rms",
        "max, support only (when)",
        "vs whole-robot",
        "min margin",
        "planned",
        "fell"
    );
    for (name, r) in &runs {
        let s = &r.summary;
        let phase = s
            .support_only_phase
            .map_or(String::from("-"), |(a, b)| format!("{a:.2}-{b:.2} s"));
        println!(
            "{:<13} {:>10.2} {:>8.2} {:>9.2} ({:>15}) {:>17.2} {:>12.2} {:>12.2} {:>7}",
            name,
            s.max_cop_difference * 1e3,
            s.rms_cop_difference * 1e3,
            s.max_cop_difference_support_only * 1e3,
            phase,
            s.max_cop_vs_static * 1e3,
            s.min_measured_margin * 1e3,
            s.min_predicted_margin * 1e3,
            if s.tipped { "yes" } else { "no" }
        );
    }
    let settle = &runs[0].1.summary.settle;
    println!(
        "\nStanding before the plan (last {} s of settling): body drift {:.3} mm, turn {:.4}°, \
         foot slip {:.3} mm (foot centre {:.3} mm); sag under gravity {:.2} mm.",
        settle.window,
        settle.body_drift * 1e3,
        deg(settle.body_turn),
        settle.foot_slip * 1e3,
        settle.foot_shift * 1e3,
        settle.sag.norm() * 1e3
    );
    println!(
        "The planner neglects the legs' masses; 'vs whole-robot' compares the measured CoP with \
         the whole robot's CoM projected vertically (the static CoP of the real mass), while only \
         the support feet carry load."
    );
    if let Some(path) = csv_path {
        std::fs::write(&path, csv(&runs)).map_err(|e| format!("{path}: {e}"))?;
        println!("\nwrote {path}");
    }
    Ok(())
}

fn csv(runs: &[(&str, PhysicsRun<6>)]) -> String {
    let mut out = String::from(
        "method,t,imu_t,imu_target_yaw_rate,imu_target_pitch_rate,imu_target_roll_rate,\
         imu_yaw_rate,imu_pitch_rate,imu_roll_rate,body_yaw,body_pitch,body_roll,\
         measured_cop_x,measured_cop_y,measured_cop_z,predicted_cop_x,predicted_cop_y,\
         predicted_cop_z,predicted_margin,measured_margin,f1,f2,f3,f4,f5,f6\n",
    );
    for (name, r) in runs {
        for p in &r.trace {
            let mut cols = vec![p.time, p.imu_time];
            cols.extend(p.imu_target_rates.to_degrees());
            cols.extend(p.imu_rates.to_degrees());
            cols.extend(p.body_attitude.to_degrees());
            let m = p.measured_cop.unwrap_or_else(|| [f64::NAN; 3].into());
            cols.extend(m.iter());
            cols.extend(p.predicted_cop.iter());
            cols.push(p.predicted_margin);
            cols.push(p.measured_margin.unwrap_or(f64::NAN));
            cols.extend(p.normal_forces);
            out.push_str(name);
            for c in cols {
                let _ = write!(out, ",{c:.6}");
            }
            out.push('\n');
        }
    }
    out
}
