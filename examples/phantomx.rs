//! A PhantomX-style hexapod pitches and rolls: corner legs mounted at ±45°, middle legs
//! straight out, unlike the paper's parallel legs.
//!
//! ```text
//! cargo run --example phantomx                         # pitch 10°, roll -8° on the S-curve
//! cargo run --example phantomx -- --to 5,12,6 --shortest
//! cargo run --example phantomx -- --to 0,-24,-3        # nose down 24°: leg 1 must step
//! ```
//!
//! Pitching the nose down 24° takes the front-left foot out of its joint limits, so Algorithm 1
//! makes leg 1 a follower: it lifts and steps to a new foothold during the adjustment while the
//! other five carry the body.
//!
//! The robot is [`hexapose::corner_hexapod`]: legs 1 front-left, 2 front-right, 3 middle-left,
//! 4 middle-right, 5 rear-left, 6 rear-right. Options: `--to a,b,g` (deg), `--shortest`,
//! `--rate HZ`.

mod common;

fn main() -> std::process::ExitCode {
    common::main(&common::Demo {
        name: "PhantomX-style hexapod (corner legs at ±45°)",
        robot: hexapose::corner_hexapod(),
        // Coxa straight out, femur 15° up, knee at -105°: feet 11.4 cm below the heels.
        stance_deg: [0.0, 15.0, -105.0],
        to_deg: [0.0, 10.0, -8.0],
    })
}
