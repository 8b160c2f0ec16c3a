//! hexapose's method checked in a rigid-body physics engine (rapier3d, f64).
//!
//! The crate's own simulator (`hexapose::sim`) is kinematic: no mass, no gravity, feet that
//! never slip. Here the robot of a [`hexapose::Robot`] description is built from rigid bodies:
//! a body with the planner's [`MassProperties`](hexapose::MassProperties), three links per leg
//! with masses and inertias ([`LinkMasses`]), revolute joints driven by position motors that
//! model servos ([`ServoModel`]: stiffness, damping, torque limit, speed limit), foot spheres
//! with Coulomb friction on footings under the plan's feet, and gravity. [`PhysicsRobot`] implements the
//! `hexapose::hal` traits (with the kinematic simulator's IMU model: rate, latency, bias,
//! noise), so [`hexapose::PostureController`] drives it unchanged.
//!
//! [`run`] executes a plan in closed loop (or forces its commands open loop) after letting the
//! robot settle under gravity, and measures what the paper's Table 5 measures (the largest
//! deviation of the IMU's attitude rates from the plan's), the motion left after the end, the
//! joint torques, each support foot's slip, and the centre of pressure from the contact forces
//! against the planner's prediction.
//!
//! Every physical parameter is an assumption, stated in [`PhysicsConfig::hobby_hexapod`]; none
//! is tuned to a printed number.
#![forbid(unsafe_code)]

mod config;
mod experiment;
mod imu;
mod robot;

pub use config::{LinkMasses, PhysicsConfig, ServoModel};
pub use experiment::{
    predicted_pressure_centre, run, settle, AxisDeviation, Drive, PhysicsRun, RunOptions,
    RunSummary, SettleReport, Step,
};
pub use robot::{FootContact, PhysicsFault, PhysicsRobot, FLOOR_DROP, PAD_SIZE};
