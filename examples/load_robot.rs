//! Checks a robot description file and prints every problem in it, with its path.
//!
//! ```text
//! cargo run --example load_robot --features json,toml -- robots/paper_prototype.toml
//! ```

use std::process::ExitCode;

use hexapose::Hexapod;

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("error: usage: load_robot FILE.toml|FILE.json");
        return ExitCode::FAILURE;
    };
    match Hexapod::<f64>::load(&path) {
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
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {path}: {e}");
            ExitCode::FAILURE
        }
    }
}
