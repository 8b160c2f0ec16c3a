//! The paper's Section 5 maneuver on 18 Dynamixel X-series servos (Protocol 2.0, IDs 1 to 18)
//! on one serial bus, through a `PostureController` at 50 Hz, starting from the servos'
//! measured positions.
//!
//! Run (on the robot):
//!
//! ```text
//! stty -F /dev/ttyUSB0 1000000 raw -echo min 0 time 1
//! cargo run --example dynamixel_serial --features dynamixel -- /dev/ttyUSB0 [--no-read] [--profile-velocity]
//! ```
//!
//! The port is opened as a plain file: set its baud rate (the servos', 1 Mbps here; 57600 is
//! the factory default) and raw mode with the `stty` line above first. `min 0 time 1` makes a
//! read that gets nothing return after 0.1 s, so a servo that does not answer is an error
//! ("the reply was cut short"), not a hang. Use a half-duplex adapter that does not echo what it
//! sends (U2D2, or a TTL adapter with direction control).
//!
//! - Leg `i`'s (1-based) coxa, femur and tibia are IDs `3i − 2`, `3i − 1` and `3i`, each with its
//!   horn at its mark (position 2048) at θ = 0 and turning the crate's positive way: change
//!   [`joint`] for your robot (`forward: false` for a mirrored servo).
//! - The servos must be in position mode (Operating Mode 3, an EEPROM setting: set it once with
//!   the ROBOTIS tools). Torque Enable is volatile, so the program turns it on (a broadcast
//!   Write of 1 to address 64) before it reads or moves anything.
//! - The start pose is read from the servos (a Sync Read of Present Position) and the plan
//!   starts from it, with the paper's legs 4 and 5 in the air and its start and target
//!   attitudes. `--no-read` plans from the paper's start pose instead (the robot must stand in
//!   it; a port that only writes, such as a file, then works too).
//! - `--profile-velocity`: each step also writes every servo's Profile Velocity from its
//!   feed-forward rate.
//! - **There is no IMU here: the run is open loop, with no feedback.** The controller needs an
//!   attitude sensor and gets a stand-in that reports the plan's own attitude, with
//!   `ControllerConfig::open_loop()`; see the `raspberry_pi_pca9685` example for a BNO055.
//!
//! On an error (a port that cannot be opened, a servo that does not answer, a bad reply) the
//! error is printed, a running plan is stopped along its path, and the program exits non-zero.

mod hardware;

use std::fs::{File, OpenOptions};
use std::process::ExitCode;

use hexapose::control::{ControllerConfig, PostureController};
use hexapose::drivers::embedded_io;
use hexapose::drivers::{dynamixel_packet, Dynamixel, DynamixelJoint, Model};
use hexapose::hal::{JointSensors, Rig};
use hexapose::{HexapodPlanner, Joint, PlanRequest};

use hardware::{PlannedAttitude, StepClock};

const USAGE: &str = "usage: dynamixel_serial PORT [--no-read] [--profile-velocity]";

/// A serial port opened as a file, as an `embedded-io` port.
#[derive(Debug)]
struct Port(File);

impl embedded_io::ErrorType for Port {
    type Error = std::io::Error;
}

impl embedded_io::Read for Port {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, std::io::Error> {
        std::io::Read::read(&mut self.0, buf)
    }
}

impl embedded_io::Write for Port {
    fn write(&mut self, buf: &[u8]) -> Result<usize, std::io::Error> {
        std::io::Write::write(&mut self.0, buf)
    }

    fn flush(&mut self) -> Result<(), std::io::Error> {
        std::io::Write::flush(&mut self.0)
    }
}

/// REPLACE: how leg `leg`'s (0-based) joint is wired: its ID and its horn.
fn joint(leg: usize, joint: Joint) -> DynamixelJoint {
    let id = u8::try_from(3 * leg + joint.index() + 1).unwrap_or(u8::MAX);
    DynamixelJoint::centred(id, Model::X)
}

struct Args {
    port: String,
    read: bool,
    profile_velocity: bool,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let mut port = None;
    let (mut read, mut profile_velocity) = (true, false);
    for a in args {
        match a.as_str() {
            "--no-read" => read = false,
            "--profile-velocity" => profile_velocity = true,
            other if other.starts_with("--") => {
                return Err(format!("unknown option {other:?}; {USAGE}"))
            }
            path if port.is_none() => port = Some(path.to_string()),
            extra => return Err(format!("unexpected argument {extra:?}; {USAGE}")),
        }
    }
    Ok(Args {
        port: port.ok_or_else(|| USAGE.to_string())?,
        read,
        profile_velocity,
    })
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args = parse(&args)?;
    let file = OpenOptions::new()
        .read(true)
        .write(true)
        .open(&args.port)
        .map_err(|e| format!("cannot open {}: {e}", args.port))?;
    let mut port = Port(file);
    // Torque Enable (address 64, one byte) = 1 on every servo: a broadcast Write, no reply.
    let mut packet = [0u8; 16];
    let n = dynamixel_packet(&mut packet, 0xFE, 0x03, &[64, 0, 1])
        .ok_or("the torque packet does not fit its buffer")?;
    embedded_io::Write::write_all(&mut port, &packet[..n])
        .and_then(|()| embedded_io::Write::flush(&mut port))
        .map_err(|e| format!("{}: torque enable: {e}", args.port))?;

    let joints = core::array::from_fn(|i| Joint::ALL.map(|j| joint(i, j)));
    let mut servos = Dynamixel::<_, f64, 6>::new(port, Model::X, joints)
        .map_err(|e| e.to_string())?
        .with_profile_velocity(args.profile_velocity);
    let mut request = PlanRequest::paper_section5();
    if args.read {
        request.joints = servos
            .read_joints()
            .map_err(|e| format!("{}: reading the present positions: {e}", args.port))?;
        println!("measured start pose (deg, coxa/femur/tibia):");
        for (i, q) in request.joints.iter().enumerate() {
            let d = q.map(f64::to_degrees);
            println!("  leg {}: {:7.1} {:7.1} {:7.1}", i + 1, d[0], d[1], d[2]);
        }
    }
    let plan = HexapodPlanner::<f64>::paper()
        .plan(&request)
        .map_err(|e| format!("planning from the start pose: {e}"))?;
    let mut controller =
        PostureController::new(plan, ControllerConfig::open_loop()).map_err(|e| e.to_string())?;
    println!("OPEN LOOP, NO FEEDBACK: no IMU; the attitude \"reading\" is the plan's own");
    let clock = StepClock::new();
    let mut rig = Rig {
        actuators: servos,
        imu: PlannedAttitude::new(plan, clock.clone()),
        joints: (),
    };
    hardware::run(&mut controller, &mut rig, &clock)
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
