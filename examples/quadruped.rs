//! A four-legged robot pitches and rolls: the same planner, a layout unlike the paper's.
//!
//! ```text
//! cargo run --example quadruped                        # pitch 8°, roll 6° on the S-curve
//! cargo run --example quadruped -- --to 0,-6,5 --shortest
//! ```
//!
//! The robot is [`hexapose::quadruped`]: legs 1 front-left, 2 front-right, 3 rear-left,
//! 4 rear-right, on corner mounts at ±45° and ±135°. Options: `--to a,b,g` (deg),
//! `--shortest`, `--rate HZ`.

mod common;

fn main() -> std::process::ExitCode {
    common::main(&common::Demo {
        name: "quadruped (corner legs at ±45°)",
        robot: hexapose::quadruped(),
        // Coxa straight out, femur 20° up, knee at -100°: feet 9.1 cm below the heels.
        stance_deg: [0.0, 20.0, -100.0],
        to_deg: [0.0, 8.0, 6.0],
    })
}
