//! # hexapose
//!
//! Smooth body-attitude changes for multi-legged robots, after *Research on the Stationarity of
//! Hexapod Robot Posture Adjustment*: keep the support feet fixed, move the body along a
//! jerk-limited attitude profile, and turn that into joint angles and rates for every support leg.
//!
//! The crate is `no_std` (enable `libm` instead of `std`), allocation-free in its planning and
//! sampling paths, and generic over the scalar (`f32` or `f64`, anything
//! `hexapose::nalgebra::RealField + Copy`).
//!
//! ## Conventions
//!
//! - **Units:** SI throughout: metres, radians, seconds. Helpers such as
//!   [`Attitude::from_degrees`] convert from the paper's degrees.
//! - **World frame W:** origin at the centre of mass, z up (against gravity), y forward
//!   (horizontal), x to the right.
//! - **Body frame B:** origin at the centre of mass, z normal to the body, y forward, x right.
//! - **Heel frame G_i:** origin at leg i's heel (coxa) joint, axes parallel to B. Single-leg
//!   kinematics ([`Leg::forward`], [`Leg::inverse`], [`Leg::jacobian`]) work in this frame.
//! - **Legs:** numbered from 1 in messages and errors, as in the paper: 1 front-left,
//!   2 front-right, 3 middle-left, 4 middle-right, 5 rear-left, 6 rear-right. Arrays and
//!   indices in the API are 0-based (`robot.legs()[0]` is leg 1).
//! - **Side sign:** σ = -1 for a leg on the left (x < 0), +1 on the right ([`Side`]).
//! - **Joints:** θ1 coxa (heel), θ2 femur (hip), θ3 tibia (knee). θ1 > 0 swings the foot forward
//!   on both sides; θ2 > 0 lifts the femur; θ3 ≤ 0 is the knee-down branch.
//! - **Mount yaw ψ:** the direction a leg points at θ1 = 0, counter-clockwise from +x. The
//!   paper's left legs have ψ = π, its right legs ψ = 0.
//! - **Attitude:** E = [α, β, γ] = [`Attitude`] `{ yaw, pitch, roll }`, with yaw about z, pitch
//!   about x and roll about y, composed as **R = Rz(α)·Rx(β)·Ry(γ)** (body to world). Positive
//!   pitch raises the front; positive roll lowers the right side.
//! - **Angular velocity:** ω is world-frame, ω = α̇·ẑ + β̇·Rz(α)·x̂ + γ̇·Rz(α)·Rx(β)·ŷ
//!   ([`Attitude::angular_velocity`]); Euler rates are never used as an angular velocity.
//!
//! ## Map of the crate
//!
//! | module | holds | paper |
//! |---|---|---|
//! | [`robot`]: [`Robot`], [`Leg`], [`LegSpec`], presets | robot description, validation, robot files | Table 2, Eq. 7 |
//! | [`kinematics`] (methods on [`Leg`]) | FK, exact IK (both families), Jacobian, joint rates | Eq. 1-4 |
//! | [`Attitude`] | R = Rz·Rx·Ry, ω and ω̇ from Euler rates | Eq. 5, 18-19 |
//! | [`mapping`]: [`Stance`], [`Robot::map_pose`] | whole-body pose → joints and rates, feet fixed | Eq. 6-9, 17-22 |
//! | [`profile`] | s(t): paper S-curve, jerk-limited, baselines, polynomials, time scaling, the path E(s) | Eq. 10, 12-16, 25-26 |
//! | [`stability`] | support plane and polygon, centre-of-pressure margin | §3.2, §4.1 (Eq. 11 replaced) |
//! | [`planner`] | Algorithm 1 along the path, footholds, exact period, [`PosturePlan`] | §4-5, Eq. 23-26 |
//! | [`control`], [`hal`] | the closed loop and the driver traits it runs through | Fig. 9 |
//! | [`drivers`] | servo calibration; PCA9685, SSC-32, Dynamixel adapters (features) | |
//! | [`model`] | the model behind all of it: frames, equations, errata, what is not reproduced | |
//!
//! Data flows one way: robot → kinematics → mapping → profiles → planner → control → hal; the
//! profiles know no robot, and nothing points back up.
//!
//! ## The public surface
//!
//! The crate root re-exports the **main flow**, the types a user names to go from a robot to a
//! running plan: the robot description and presets, [`Attitude`] and the body pose, the planner
//! with its configuration, request and plan, the profiles with the path and trajectory they
//! drive, the controller with its configuration, phase and step report and the [`Instant`] it
//! steps at, and the error types.
//! Everything else (driver traits, sample and helper types, free functions, constants) lives in
//! its module and is reached through it: `hexapose::hal::JointActuators`,
//! `hexapose::profile::shortest_period`, `hexapose::robot::PAPER_TABLE2_RATE_LIMITS_DEG_S`.
//! [`nalgebra`] (0.35) and [`approx`] (0.5) are re-exported, so `hexapose` is the only
//! dependency the examples need.
//!
//! ## Where the paper's printed equations are not used
//!
//! The [`model`] derives each of them; in short: Eq. 2 (IK) is replaced by the
//! exact inverse of Eq. 1 with both solution families; Eq. 4's row 1 is multiplied by σ; Eq. 5's
//! printed matrix is the Z-Y-X one and is replaced by the stated composition; Eq. 11 (a mass
//! times an angular acceleration) is replaced by the angular-momentum term of the pressure
//! centre; Eq. 19's Euler-rate skew matrix is replaced by the true angular velocity.
//!
//! ## Example
//! ```
//! use hexapose::approx::assert_relative_eq;
//! use hexapose::{paper_prototype, Attitude, BodyPose, Stance};
//! use hexapose::nalgebra::Vector3;
//!
//! let robot = paper_prototype::<f64>();
//! // Table 3's measured angles of leg 2, at the start attitude E_f = [0, 5, 0]°.
//! let q2 = Vector3::new(10f64, 20.0, -108.0).map(f64::to_radians);
//! let start = BodyPose::from_attitude(Attitude::from_degrees([0.0, 5.0, 0.0]));
//! let mut joints = [q2; 6];
//! let stance = Stance::measure(&robot, &joints, [false, true, false, false, false, false], &start)?;
//! // With the foot fixed, the joint angles at the target attitude E_a = [5, 18, 10]°:
//! let target = BodyPose::from_attitude(Attitude::from_degrees([5.0, 18.0, 10.0]));
//! joints = robot.joints_at(&stance, &target)?;
//! assert_relative_eq!(
//!     joints[1].map(f64::to_degrees),
//!     Vector3::new(-6.155, 23.510, -97.645),
//!     epsilon = 1e-3
//! );
//! # Ok::<(), hexapose::Error>(())
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
// docs.rs builds with `--cfg docsrs` on nightly and marks feature-gated items; stable ignores it.
#![cfg_attr(docsrs, feature(doc_cfg))]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("hexapose needs float math: enable the `std` feature (default) or `libm`");

#[cfg(any(feature = "std", test))]
extern crate std;

mod attitude;
pub mod control;
pub mod drivers;
mod error;
pub mod hal;
pub mod kinematics;
pub mod mapping;
pub mod model;
pub mod planner;
pub mod profile;
pub mod robot;
mod scalar;
#[cfg(feature = "serde")]
mod serde_agree;
#[cfg(feature = "serde")]
mod serde_array;
#[cfg(feature = "sim")]
#[cfg_attr(docsrs, doc(cfg(feature = "sim")))]
pub mod sim;
pub mod stability;

/// The approximate-comparison crate (`assert_relative_eq!`) of the version nalgebra implements,
/// so the examples here compile with `hexapose` as the only dependency.
pub use approx;
/// The linear-algebra crate of this crate's API (`Vector3`, `Matrix3`, `Rotation3`, ...), so
/// that `hexapose` is the only dependency a user needs: `use hexapose::nalgebra::Vector3`.
pub use nalgebra;

// The main flow, in the order data flows: robot → attitude and pose → planner and plan →
// profiles → controller; and the error. Everything else is reached through its module.
pub use robot::{
    corner_hexapod, paper_prototype, quadruped, DegreeLimits, Hexapod, JointLimits, JointZero, Leg,
    LegLimits, LegSpec, LegZeros, LinkLengths, Robot, RobotSpec, Side,
};

pub use attitude::{Attitude, MAX_ATTITUDE_DEG};
pub use mapping::{BodyPose, BodyRates, LegMotion, Stance};

pub use planner::{
    Ground, HexapodPlanner, LegRole, PeriodChoice, PlanRequest, PlanSample, PlannerConfig,
    PosturePlan, PosturePlanner, SwingShape, ValidationReport,
};
pub use stability::{MassProperties, Plane};

pub use profile::{
    AnyProfile, AttitudePath, AttitudeTrajectory, JerkLimited, JerkLimits, Linear, PaperSCurve,
    Profile, Quintic, Scaled, Septic, Trapezoidal,
};

pub use control::{ControllerConfig, Phase, PostureController, StepReport};
pub use hal::Instant;

pub use error::{Blocked, BlockedLegs, Cause, DriverFault, Error, Joint, LegSet, LimitKind};
pub use scalar::Real;

#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
