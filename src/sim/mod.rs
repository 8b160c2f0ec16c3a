//! A simulated hexapod that implements every [`hal`](crate::hal) trait (feature `sim`).
//!
//! It is a test bench for the controller and for comparing time laws, not a physics engine.
//! Every step of [`SimRobot::advance_to`] runs, at a fixed sub-step:
//!
//! 1. **Servos** ([`ServoConfig`]): each joint's motor tracks its quantised set-point as a
//!    second-order system with a bandwidth and a damping ratio, with the set-point's
//!    feed-forward rate in its damping term, and a rate limit; the joint's output follows the
//!    motor through a backlash dead band.
//! 2. **Feet and body fit:** the grounded feet stay where they touched down. The body pose that
//!    the legs impose is the least-squares rigid fit ([`rigid_fit`], Kabsch via nalgebra's SVD)
//!    of the feet's body-frame positions (forward kinematics of the joint outputs) onto their
//!    world positions, so the simulated attitude comes from the legs, not from the plan. Its
//!    angular velocity is the matching least-squares twist ([`rigid_twist`]) of the feet's
//!    velocities. Contacts are unilateral ([`ContactConfig`]): a foot that its leg pulls up is
//!    released (while more than three carry the body), and a foot that comes down on the ground
//!    plane touches down.
//! 3. **Compliance** ([`ComplianceConfig`]): the body's attitude follows the fitted one through a
//!    rotational mass-spring-damper, so a jump in acceleration makes it ring, as the paper's
//!    robot shook.
//! 4. **IMU** ([`ImuConfig`]): the body's attitude and body-frame angular velocity, sampled at an
//!    output rate, delivered after a latency, with constant bias and Gaussian noise from a seeded
//!    [`Rng`].
//!
//! What it is not: there are no forces, masses or gravity in it (the legs are kinematic, the
//! feet never slip unless a foot leaves the ground and lands elsewhere), the compliance is one
//! isotropic mode, and the numbers in the defaults are plausible hobby-robot values, not
//! measurements of the paper's prototype.
//!
//! # Example
//! ```
//! use hexapose::approx::assert_relative_eq;
//! use hexapose::hal::{AttitudeSensor, JointActuators};
//! use hexapose::sim::{SimConfig, SimRobot};
//! use hexapose::{HexapodPlanner, PlanRequest};
//!
//! let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
//! let mut sim = SimRobot::from_plan(&plan, SimConfig::ideal())?;
//! // Ideal servos go to the plan's joint angles; the fit of the feet gives back its attitude.
//! let mid = plan.sample(1.0)?;
//! sim.advance_to(1.0)?;
//! sim.write_joints(&mid.legs).unwrap();
//! let imu = sim.read_attitude().unwrap();
//! assert_relative_eq!(imu.attitude.to_vector(), mid.attitude.to_vector(), epsilon = 1e-9);
//! # Ok::<(), hexapose::Error>(())
//! ```

mod body;
mod config;
mod experiment;
mod fit;
mod imu;
mod rng;
mod robot;
mod servo;
#[cfg(test)]
mod testing;

pub use config::{
    ComplianceConfig, ContactConfig, ImuConfig, ServoConfig, SimConfig, MAX_IMU_RATE_HZ,
    MAX_SUBSTEP, MIN_SUBSTEP, STABILITY_MARGIN,
};
pub use experiment::{run, AxisDeviation, Experiment, Run, RunSummary, TracePoint};
pub use fit::{rigid_fit, rigid_twist};
pub use rng::Rng;
pub use robot::SimRobot;
