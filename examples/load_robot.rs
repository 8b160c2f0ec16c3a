//! Checks a robot description file and prints every problem in it, with its path; with
//! `--save OUT` it also writes the robot to `OUT` (`.toml` or `.json`, angles in radians).
//!
//! ```text
//! cargo run --example load_robot --features json,toml -- robots/paper_prototype.toml
//! cargo run --example load_robot --features json,toml -- robots/paper_prototype_deg.toml --save paper.json
//! ```

use std::process::ExitCode;

use hexapose::Hexapod;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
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
