//! The paper's robot stands on a 10° slope in the simulator, its body parallel to the slope.
//! It measures itself (joint sensors and the simulated IMU, with its noise and bias), computes
//! the levelled target (`PlanRequest::level`: pitch and roll to zero, yaw kept, the body 9 cm
//! above the feet's plane along gravity), plans it, and runs the plan in closed loop at 200 Hz.
//!
//! Run: `cargo run --release --example level_on_slope` (`--slope DEG`, `--height CM`,
//! `--heading DEG` for the slope's downhill direction in the body's frame).

use std::process::ExitCode;

use hexapose::control::{measure_request, ControllerConfig, Phase, PostureController};
use hexapose::hal::AttitudeSensor;
use hexapose::sim::{SimConfig, SimRobot};
use hexapose::{paper_prototype, Attitude, PlannerConfig, PosturePlanner};
use nalgebra::Vector3;

struct Args {
    slope_deg: f64,
    heading_deg: f64,
    height_cm: f64,
}

fn parse() -> Result<Args, String> {
    let mut args = Args {
        slope_deg: 10.0,
        heading_deg: 30.0,
        height_cm: 9.0,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut number = |name: &str| -> Result<f64, String> {
            let v = it.next().ok_or_else(|| format!("{name} needs a value"))?;
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("{name}: {v:?} is not a number"))
        };
        match flag.as_str() {
            "--slope" => args.slope_deg = number("--slope")?,
            "--heading" => args.heading_deg = number("--heading")?,
            "--height" => args.height_cm = number("--height")?,
            other => {
                return Err(format!(
                    "unknown argument {other:?} (--slope DEG, --heading DEG, --height CM)"
                ))
            }
        }
    }
    Ok(args)
}

fn degrees(e: Attitude<f64>) -> String {
    let d = e.to_degrees();
    format!("yaw {:6.2}°, pitch {:6.2}°, roll {:6.2}°", d[0], d[1], d[2])
}

fn run() -> Result<String, String> {
    let args = parse()?;
    let robot = paper_prototype::<f64>();
    // The body parallel to the slope: tilted by the slope about the axis across it.
    let h = args.heading_deg.to_radians();
    let tilt = Attitude::from_degrees([0.0, args.slope_deg * h.cos(), args.slope_deg * h.sin()]);
    let standing = [Vector3::new(0.0, 0.3, -1.6); 6];
    let mut sim = SimRobot::new(robot, SimConfig::default(), standing, [true; 6], tilt)
        .map_err(|e| e.to_string())?;
    let err = |e: hexapose::Error| e.to_string();

    // What the robot measures, and the target computed from it.
    let measured = measure_request(&mut sim, [true; 6], Attitude::zero()).map_err(err)?;
    let target = measured
        .level(&robot, args.height_cm / 100.0)
        .map_err(err)?;
    let plan = PosturePlanner::new(PlannerConfig::new(robot))
        .plan(&target)
        .map_err(|e| format!("cannot plan the levelling: {e}"))?;

    let ground = *sim.ground();
    let height = |p: &Vector3<f64>| p.z - ground.project_vertically(p).z;
    let mut out = String::new();
    out += &format!(
        "paper robot on a {:.1}° slope (ground normal tilted {:.2}° from vertical)\n",
        args.slope_deg,
        ground.normal.z.acos().to_degrees()
    );
    out += &format!(
        "before: body {}, {:.2} cm above the ground along gravity\n",
        degrees(sim.body_attitude()),
        height(&sim.fitted_position()) * 100.0
    );
    out += &format!(
        "target: body {}, {:.2} cm; plan {:.3} s, roles {:?}\n",
        degrees(target.to),
        args.height_cm,
        plan.period(),
        plan.roles().map(|r| r.name())
    );

    let rate = 200.0;
    let mut ctl = PostureController::new(plan, ControllerConfig::default()).map_err(err)?;
    let steps = ((plan.period() + 1.0) * rate).ceil() as usize;
    let mut worst_margin = f64::INFINITY;
    for k in 0..=steps {
        sim.advance_to(k as f64 / rate).map_err(err)?;
        let report = ctl.step(sim.now(), &mut sim).map_err(err)?;
        if report.plan_time < plan.period() {
            worst_margin = worst_margin.min(plan.sample(report.plan_time).map_err(err)?.margin);
        }
    }
    if ctl.phase() != Phase::Finished {
        return Err(format!("the controller did not finish: {:?}", ctl.phase()));
    }
    let imu = sim
        .read_attitude()
        .map_err(|_| "the IMU failed".to_string())?;
    out += &format!(
        "after:  body {}, {:.2} cm above the ground along gravity\n",
        degrees(sim.body_attitude()),
        height(&sim.fitted_position()) * 100.0
    );
    out += &format!(
        "        IMU reads {} (closed loop, 1 s after the end); planned margin ≥ {:.2} cm\n",
        degrees(imu.attitude),
        worst_margin * 100.0
    );
    Ok(out)
}

fn main() -> ExitCode {
    match run() {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
