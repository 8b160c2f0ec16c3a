//! Checks a robot description file and prints every problem in it, with its path; with
//! `--save OUT` it also writes the robot to `OUT` (`.toml` or `.json`, angles in radians).
//!
//! With the `urdf` feature it also reads a `.urdf` and prints the legs it found: each joint's
//! URDF name, the mounts, link lengths, zero offsets, directions and limits. `--xright` takes
//! the URDF's base axes as the crate's (x right, y forward) instead of ROS's (x forward, y
//! left), and `--inertial` puts the body origin at the base link's inertial origin.
//!
//! ```text
//! cargo run --example load_robot --features json,toml -- robots/paper_prototype.toml
//! cargo run --example load_robot --features json,toml -- robots/paper_prototype_deg.toml --save paper.json
//! cargo run --example load_robot --features json,toml,urdf -- robots/kraby_hexapod.urdf --xright --inertial
//! ```

use std::process::ExitCode;

use hexapose::Hexapod;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    #[cfg(feature = "urdf")]
    if args.first().is_some_and(|p| p.ends_with(".urdf")) {
        return urdf(&args);
    }
    let (path, save) = match args.as_slice() {
        [path] => (path, None),
        [path, flag, out] if flag == "--save" => (path, Some(out)),
        _ => {
            eprintln!("error: usage: load_robot FILE.toml|FILE.json [--save OUT.toml|OUT.json]");
            return ExitCode::FAILURE;
        }
    };
    match Hexapod::<f64>::load(path) {
        Ok(robot) => {
            println!("{path}: a valid robot with {} legs", robot.leg_count());
            for (i, leg) in robot.legs().iter().enumerate() {
                let l = leg.links();
                println!(
                    "  leg {}: mount {:?} m, yaw {:.1}°, links {:.3}/{:.3}/{:.3} m",
                    i + 1,
                    leg.spec().mount,
                    leg.spec().mount_yaw.to_degrees(),
                    l.coxa,
                    l.femur,
                    l.tibia
                );
            }
            if let Some(out) = save {
                if let Err(e) = robot.save(out) {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
                println!("saved to {out}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {path}: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Reads a URDF with the options from the flags and prints the legs found, or every problem.
#[cfg(feature = "urdf")]
fn urdf(args: &[String]) -> ExitCode {
    use hexapose::robot::urdf::{BodyOrigin, UrdfAxes, UrdfOptions};
    let path = &args[0];
    let mut options = UrdfOptions::ros();
    for flag in &args[1..] {
        match flag.as_str() {
            "--xright" => options.axes = UrdfAxes::XRightYForward,
            "--inertial" => options.origin = BodyOrigin::BaseInertial,
            other => {
                eprintln!("error: unknown flag {other}: usage: load_robot FILE.urdf [--xright] [--inertial]");
                return ExitCode::FAILURE;
            }
        }
    }
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read {path}: {e}");
            return ExitCode::FAILURE;
        }
    };
    match Hexapod::<f64>::from_urdf_str_with(&text, &options) {
        Ok(robot) => {
            println!(
                "{path}: a valid robot with {} legs ({options:?})",
                robot.robot.leg_count()
            );
            print!("{robot}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {path}: {e}");
            ExitCode::FAILURE
        }
    }
}
