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

use std::collections::VecDeque;

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

use crate::attitude::Attitude;
use crate::error::{DriverFault, Error};
use crate::hal::{AttitudeSensor, ErrorType, ImuReading, JointActuators, JointSensors};
use crate::mapping::{BodyPose, LegMotion};
use crate::planner::PosturePlan;
use crate::profile::Profile;
use crate::robot::Robot;
use crate::stability::Plane;

mod experiment;
mod fit;
mod rng;

pub use experiment::{run, AxisDeviation, Experiment, Run, RunSummary, TracePoint};
pub use fit::{rigid_fit, rigid_twist};
pub use rng::Rng;

/// The joint servos: one model for all 3·N joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoConfig {
    /// Natural frequency of the position loop (Hz); `f64::INFINITY` makes the servo ideal: its
    /// output is at the set-point at once and reports the set-point's feed-forward rate as its
    /// velocity. Default 8 Hz (a small digital hobby servo).
    pub bandwidth_hz: f64,
    /// Damping ratio of the position loop. Default 0.8.
    pub damping: f64,
    /// Largest motor speed (rad/s); `None` takes each joint's
    /// [`max_rate`](crate::JointLimits::max_rate) from the robot. Default `None`.
    pub max_rate: Option<f64>,
    /// Total backlash between motor and output (rad): the output stays put while the motor
    /// crosses a dead band this wide. Every joint starts in the middle of its dead band.
    /// Default 0.2°.
    pub backlash: f64,
    /// Resolution of the position set-point (rad): set-points are rounded to a multiple of it.
    /// Zero for none. Default 0.1° (a PWM servo's microsecond step).
    pub quantisation: f64,
    /// How much of the commanded feed-forward rate the servo uses, from 0 (a plain position
    /// servo) to 1 (one that takes a velocity with its goal, as a Dynamixel's profile velocity).
    /// Default 1.
    pub rate_feedforward: f64,
}

impl Default for ServoConfig {
    fn default() -> Self {
        ServoConfig {
            bandwidth_hz: 8.0,
            damping: 0.8,
            max_rate: None,
            backlash: 0.2f64.to_radians(),
            quantisation: 0.1f64.to_radians(),
            rate_feedforward: 1.0,
        }
    }
}

impl ServoConfig {
    /// Ideal servos: infinite bandwidth, no backlash, no quantisation.
    ///
    /// # Example
    /// ```
    /// let s = hexapose::sim::ServoConfig::ideal();
    /// assert!(s.bandwidth_hz.is_infinite());
    /// assert_eq!((s.backlash, s.quantisation), (0.0, 0.0));
    /// ```
    pub fn ideal() -> Self {
        ServoConfig {
            bandwidth_hz: f64::INFINITY,
            damping: 1.0,
            max_rate: None,
            backlash: 0.0,
            quantisation: 0.0,
            rate_feedforward: 1.0,
        }
    }

    fn is_ideal(&self) -> bool {
        self.bandwidth_hz.is_infinite()
    }
}

/// The body's compliance: a rotational mass-spring-damper between the attitude the legs impose
/// (the rigid fit) and the body's own attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplianceConfig {
    /// Natural frequency (Hz). Default 6 Hz.
    pub frequency_hz: f64,
    /// Damping ratio. Default 0.15 (lightly damped, so it rings visibly).
    pub damping: f64,
}

impl Default for ComplianceConfig {
    fn default() -> Self {
        ComplianceConfig {
            frequency_hz: 6.0,
            damping: 0.15,
        }
    }
}

/// The IMU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuConfig {
    /// Output rate (Hz); `None` gives a fresh, latency-free reading of the current state at
    /// every read. Default 200 Hz (the HI219M outputs up to 1000 Hz).
    pub output_rate_hz: Option<f64>,
    /// Delay from a sample to its delivery (s). The reading's timestamp is the sample's
    /// instant. Default 5 ms.
    pub latency: f64,
    /// Standard deviation of the white noise on each attitude angle (rad). Default 0.02°.
    pub attitude_noise: f64,
    /// Standard deviation of the white noise on each gyro axis (rad/s). Default 0.05°/s.
    pub rate_noise: f64,
    /// Constant bias on (yaw, pitch, roll) (rad). Default (0, 0.05°, −0.05°).
    pub attitude_bias: [f64; 3],
    /// Constant bias on the body-frame gyro axes (rad/s). Default (0.02, −0.02, 0.01)°/s.
    pub rate_bias: [f64; 3],
    /// Seed of the noise. Default 1.
    pub seed: u64,
}

impl Default for ImuConfig {
    fn default() -> Self {
        ImuConfig {
            output_rate_hz: Some(200.0),
            latency: 0.005,
            attitude_noise: 0.02f64.to_radians(),
            rate_noise: 0.05f64.to_radians(),
            attitude_bias: [0.0, 0.05f64.to_radians(), -0.05f64.to_radians()],
            rate_bias: [0.02, -0.02, 0.01].map(f64::to_radians),
            seed: 1,
        }
    }
}

impl ImuConfig {
    /// An ideal IMU: the exact current state at every read.
    ///
    /// # Example
    /// ```
    /// let imu = hexapose::sim::ImuConfig::ideal();
    /// assert_eq!(imu.output_rate_hz, None);
    /// assert_eq!((imu.latency, imu.attitude_noise, imu.rate_noise), (0.0, 0.0, 0.0));
    /// ```
    pub fn ideal() -> Self {
        ImuConfig {
            output_rate_hz: None,
            latency: 0.0,
            attitude_noise: 0.0,
            rate_noise: 0.0,
            attitude_bias: [0.0; 3],
            rate_bias: [0.0; 3],
            seed: 1,
        }
    }
}

/// The feet's contact with the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactConfig {
    /// How far a leg must pull its foot up from its contact point (m), along the ground normal
    /// and after the fit, before the foot is released (as long as more than three feet carry the
    /// body). Default 0.02 mm; zero for rigid feet.
    pub release_tolerance: f64,
    /// A foot that comes down within this distance (m) of where it left the ground lands on
    /// that same point (static friction); farther away it lands where it meets the ground
    /// plane. Default 5 mm.
    pub slip_radius: f64,
}

impl Default for ContactConfig {
    fn default() -> Self {
        ContactConfig {
            release_tolerance: 2e-5,
            slip_radius: 0.005,
        }
    }
}

/// Everything the simulation needs besides the robot, with named fields and a [`Default`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// The servos.
    pub servo: ServoConfig,
    /// The body's compliance; `None` for a rigid body that follows the fit exactly.
    pub compliance: Option<ComplianceConfig>,
    /// The IMU.
    pub imu: ImuConfig,
    /// The feet's contacts.
    pub contact: ContactConfig,
    /// The longest integration sub-step (s). Default 0.5 ms.
    pub max_substep: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            servo: ServoConfig::default(),
            compliance: Some(ComplianceConfig::default()),
            imu: ImuConfig::default(),
            contact: ContactConfig::default(),
            max_substep: 5e-4,
        }
    }
}

impl SimConfig {
    /// Ideal servos, a rigid body, rigid contacts and an ideal IMU: the simulated attitude is
    /// exactly the rigid fit of the commanded legs.
    ///
    /// # Example
    /// ```
    /// let cfg = hexapose::sim::SimConfig::ideal();
    /// assert!(cfg.compliance.is_none());
    /// assert_eq!(cfg.imu.attitude_noise, 0.0);
    /// ```
    pub fn ideal() -> Self {
        SimConfig {
            servo: ServoConfig::ideal(),
            compliance: None,
            imu: ImuConfig::ideal(),
            contact: ContactConfig {
                // Rigid feet, but not a knife edge: a picometre absorbs the fit's rounding, so a
                // foot is released only when its leg really pulls it up.
                release_tolerance: 1e-12,
                slip_radius: 0.005,
            },
            max_substep: 5e-4,
        }
    }

    fn validate(&self) -> Result<(), Error> {
        let bad = |name: &'static str, reason: &'static str, value: f64| {
            Err(Error::InvalidParameter {
                name,
                reason,
                value,
            })
        };
        let s = &self.servo;
        if s.bandwidth_hz.is_nan() || s.bandwidth_hz <= 0.0 {
            return bad("servo bandwidth", "must be positive", s.bandwidth_hz);
        }
        if !s.damping.is_finite() || s.damping <= 0.0 {
            return bad("servo damping", "must be positive and finite", s.damping);
        }
        if let Some(r) = s.max_rate {
            if r.is_nan() || r <= 0.0 {
                return bad("servo max rate", "must be positive", r);
            }
        }
        for (name, v) in [
            ("servo backlash", s.backlash),
            ("servo quantisation", s.quantisation),
            ("IMU latency", self.imu.latency),
            ("IMU attitude noise", self.imu.attitude_noise),
            ("IMU rate noise", self.imu.rate_noise),
            ("contact release tolerance", self.contact.release_tolerance),
            ("contact slip radius", self.contact.slip_radius),
        ] {
            if !v.is_finite() || v < 0.0 {
                return bad(name, "must be finite and not negative", v);
            }
        }
        if !(0.0..=1.0).contains(&s.rate_feedforward) {
            return bad(
                "servo rate feed-forward",
                "must be in [0, 1]",
                s.rate_feedforward,
            );
        }
        if let Some(c) = &self.compliance {
            if !c.frequency_hz.is_finite() || c.frequency_hz <= 0.0 {
                return bad(
                    "compliance frequency",
                    "must be positive and finite",
                    c.frequency_hz,
                );
            }
            if !c.damping.is_finite() || c.damping < 0.0 {
                return bad(
                    "compliance damping",
                    "must be finite and not negative",
                    c.damping,
                );
            }
        }
        if let Some(r) = self.imu.output_rate_hz {
            if !r.is_finite() || r <= 0.0 {
                return bad("IMU output rate", "must be positive and finite", r);
            }
        }
        for v in self.imu.attitude_bias.iter().chain(&self.imu.rate_bias) {
            if !v.is_finite() {
                return bad("IMU bias", "must be finite", *v);
            }
        }
        if !self.max_substep.is_finite() || self.max_substep <= 0.0 || self.max_substep > 0.01 {
            return bad("max substep", "must be in (0, 10 ms]", self.max_substep);
        }
        Ok(())
    }
}

/// One of the simulated drivers, for [`SimRobot::inject_fault`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SimDevice {
    /// [`JointActuators::write_joints`].
    Actuators,
    /// [`JointSensors::read_joints`].
    JointSensors,
    /// [`AttitudeSensor::read_attitude`].
    Imu,
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Servo {
    motor: f64,
    motor_rate: f64,
    output: f64,
    output_rate: f64,
}

#[derive(Clone, Debug)]
struct Imu {
    rng: Rng,
    queue: VecDeque<(f64, ImuReading<f64>)>,
    current: ImuReading<f64>,
    next_index: u64,
}

/// The simulated robot; see the [module docs](self).
///
/// Its clock starts at 0 s and moves only with [`SimRobot::advance_to`]; the IMU's timestamps
/// are on that clock, so the caller passes the same times to the controller. Every hal method
/// fails with [`DriverFault`] only when a fault was injected ([`SimRobot::inject_fault`]) or,
/// for a write, when a target is not finite ([`DriverFault::Device`]).
#[derive(Clone, Debug)]
pub struct SimRobot<const N: usize> {
    robot: Robot<f64, N>,
    config: SimConfig,
    time: f64,
    servos: [[Servo; 3]; N],
    command: [LegMotion<f64>; N],
    contacts: [Option<Vector3<f64>>; N],
    released_at: [Option<Vector3<f64>>; N],
    ground: Plane<f64>,
    fit_rotation: Rotation3<f64>,
    fit_position: Vector3<f64>,
    fit_omega: Vector3<f64>,
    body: UnitQuaternion<f64>,
    body_omega: Vector3<f64>,
    body_omega_dot: Vector3<f64>,
    imu: Imu,
    faults: [(Option<DriverFault>, u32); 3],
    writes: usize,
}

impl<const N: usize> SimRobot<N> {
    /// A robot standing at rest with the body origin at the world origin: joint angles
    /// `joints`, the feet of the `grounded` legs on the ground where those angles put them at
    /// `attitude`. The ground plane is the one through the grounded feet (least squares for
    /// more than three); [`SimRobot::with_ground`] sets another.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an invalid configuration, [`Error::NonFinite`] for a
    /// non-finite angle or attitude, [`Error::TooFewSupportLegs`] for fewer than three grounded
    /// legs and [`Error::Degenerate`] for grounded feet on one line.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::sim::{SimConfig, SimRobot};
    /// use hexapose::{paper_prototype, Attitude};
    /// let q = hexapose::nalgebra::Vector3::new(0.0, 0.2, -1.6);
    /// let start = Attitude::new(0.0, 0.05, 0.0);
    /// let sim = SimRobot::new(paper_prototype(), SimConfig::default(), [q; 6], [true; 6], start)?;
    /// // Standing still, the body is where the legs put it.
    /// assert_relative_eq!(sim.body_attitude().pitch, 0.05, epsilon = 1e-12);
    /// assert_eq!(sim.contacts(), [true; 6]);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(
        robot: Robot<f64, N>,
        config: SimConfig,
        joints: [Vector3<f64>; N],
        grounded: [bool; N],
        attitude: Attitude<f64>,
    ) -> Result<Self, Error> {
        config.validate()?;
        attitude.check_finite("start attitude")?;
        for (i, q) in joints.iter().enumerate() {
            if !q.iter().all(|x| x.is_finite()) {
                return Err(Error::NonFinite {
                    what: "start joint angles",
                    leg: Some(i + 1),
                });
            }
        }
        let count = grounded.iter().filter(|&&g| g).count();
        if count < 3 {
            return Err(Error::TooFewSupportLegs { count, required: 3 });
        }
        let feet = robot.feet_in_world(&joints, &BodyPose::from_attitude(attitude));
        let mut contacts = [None; N];
        let mut pts = [Vector3::zeros(); N];
        let mut n = 0;
        for i in 0..N {
            if grounded[i] {
                contacts[i] = Some(feet[i]);
                pts[n] = feet[i];
                n += 1;
            }
        }
        let ground = Plane::through_points(&pts[..n])?;
        let servos = joints.map(|q| {
            [0, 1, 2].map(|j| Servo {
                motor: q[j],
                output: q[j],
                ..Servo::default()
            })
        });
        let rotation = attitude.rotation();
        let imu_cfg = config.imu;
        let mut sim = SimRobot {
            robot,
            config,
            time: 0.0,
            servos,
            command: joints.map(|q| LegMotion {
                joints: q,
                rates: Vector3::zeros(),
            }),
            contacts,
            released_at: [None; N],
            ground,
            fit_rotation: rotation,
            fit_position: Vector3::zeros(),
            fit_omega: Vector3::zeros(),
            body: UnitQuaternion::from_rotation_matrix(&rotation),
            body_omega: Vector3::zeros(),
            body_omega_dot: Vector3::zeros(),
            imu: Imu {
                rng: Rng::new(imu_cfg.seed),
                queue: VecDeque::new(),
                current: ImuReading {
                    attitude,
                    angular_velocity: Vector3::zeros(),
                    time: 0.0,
                },
                next_index: 0,
            },
            faults: [(None, 0); 3],
            writes: 0,
        };
        if !sim.update_fit() {
            return Err(Error::Degenerate {
                what: "grounded feet are collinear",
            });
        }
        sim.body = UnitQuaternion::from_rotation_matrix(&sim.fit_rotation);
        // The IMU has been running: its latest output describes the start, one latency ago.
        let mut first = sim.imu_sample();
        first.time = -imu_cfg.latency;
        sim.imu.current = first;
        Ok(sim)
    }

    /// The robot at the start of `plan`: its measured joint angles, grounded legs, start
    /// attitude E_f and ground plane.
    ///
    /// # Errors
    /// Those of [`SimRobot::new`].
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::sim::{SimConfig, SimRobot};
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let sim = SimRobot::from_plan(&plan, SimConfig::default())?;
    /// assert_relative_eq!(sim.body_attitude().to_vector(), plan.attitudes().0.to_vector(), epsilon = 1e-12);
    /// assert_eq!(sim.contacts(), plan.stance().grounded);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn from_plan<P: Profile<f64>>(
        plan: &PosturePlan<f64, N, P>,
        config: SimConfig,
    ) -> Result<Self, Error> {
        let stance = plan.stance();
        Ok(Self::new(
            *plan.robot(),
            config,
            stance.held,
            stance.grounded,
            plan.attitudes().0,
        )?
        .with_ground(*plan.ground()))
    }

    /// The same robot on another ground plane (only touch-downs use it).
    pub fn with_ground(mut self, ground: Plane<f64>) -> Self {
        self.ground = ground;
        self
    }

    /// Makes the next `count` calls to `device` fail with `fault`.
    pub fn inject_fault(&mut self, device: SimDevice, fault: DriverFault, count: u32) {
        self.faults[device as usize] = (Some(fault), count);
    }

    fn take_fault(&mut self, device: SimDevice) -> Result<(), DriverFault> {
        let f = &mut self.faults[device as usize];
        match f.0 {
            Some(fault) if f.1 > 0 => {
                f.1 -= 1;
                Err(fault)
            }
            _ => Ok(()),
        }
    }

    /// The simulation clock (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The robot.
    pub fn robot(&self) -> &Robot<f64, N> {
        &self.robot
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The ground plane.
    pub fn ground(&self) -> &Plane<f64> {
        &self.ground
    }

    /// The body's true attitude (what a perfect IMU would read).
    pub fn body_attitude(&self) -> Attitude<f64> {
        Attitude::from_rotation(&self.body.to_rotation_matrix())
    }

    /// The body's true angular velocity in the world frame (rad/s).
    pub fn body_angular_velocity(&self) -> Vector3<f64> {
        self.body_omega
    }

    /// The body's true angular acceleration in the world frame (rad/s²).
    pub fn body_angular_acceleration(&self) -> Vector3<f64> {
        self.body_omega_dot
    }

    /// The body's true Euler rates (rad/s); `None` at gimbal lock.
    pub fn body_attitude_rates(&self) -> Option<Attitude<f64>> {
        let e = self.body_attitude();
        let rates = e.euler_rate_matrix().try_inverse()? * self.body_omega;
        Some(Attitude::from_vector(&rates))
    }

    /// The attitude the legs impose: the rigid fit of the grounded feet.
    pub fn fitted_attitude(&self) -> Attitude<f64> {
        Attitude::from_rotation(&self.fit_rotation)
    }

    /// The body origin of the rigid fit in W (m).
    pub fn fitted_position(&self) -> Vector3<f64> {
        self.fit_position
    }

    /// The joints' output angles (rad), as [`JointSensors::read_joints`] reports them.
    pub fn joint_angles(&self) -> [Vector3<f64>; N] {
        self.servos
            .map(|s| Vector3::new(s[0].output, s[1].output, s[2].output))
    }

    /// Which feet are on the ground now.
    pub fn contacts(&self) -> [bool; N] {
        self.contacts.map(|c| c.is_some())
    }

    /// The last command received (set-points after quantisation).
    pub fn command(&self) -> &[LegMotion<f64>; N] {
        &self.command
    }

    /// How many commands were received.
    pub fn commands_received(&self) -> usize {
        self.writes
    }

    /// Runs the simulation forward to time `t` (s).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a `t` that is NaN, infinite or before the clock.
    pub fn advance_to(&mut self, t: f64) -> Result<(), Error> {
        if !t.is_finite() || t < self.time {
            return Err(Error::InvalidParameter {
                name: "simulation time",
                reason: "must be finite and not go back",
                value: t,
            });
        }
        let rate = self.config.imu.output_rate_hz;
        loop {
            if let Some(rate) = rate {
                while self.imu.next_index as f64 / rate <= self.time + 1e-9 {
                    let mut r = self.imu_sample();
                    r.time = self.imu.next_index as f64 / rate;
                    let ready = r.time + self.config.imu.latency;
                    self.imu.queue.push_back((ready, r));
                    self.imu.next_index += 1;
                }
            }
            if self.time >= t {
                break;
            }
            let mut end = (self.time + self.config.max_substep).min(t);
            if let Some(rate) = rate {
                end = end.min(self.imu.next_index as f64 / rate);
            }
            self.integrate(end - self.time);
            self.time = end;
        }
        Ok(())
    }

    /// One sub-step of `dt` seconds.
    fn integrate(&mut self, dt: f64) {
        // Event times that coincide up to rounding would make sub-steps of 1e-18 s.
        if dt < 1e-9 {
            return;
        }
        let servo = self.config.servo;
        if !servo.is_ideal() {
            let wn = core::f64::consts::TAU * servo.bandwidth_hz;
            for i in 0..N {
                let limits = *self.robot.legs()[i].limits();
                for j in 0..3 {
                    let max_rate = servo
                        .max_rate
                        .unwrap_or(limits.get(crate::Joint::ALL[j]).max_rate);
                    let target = self.command[i].joints[j];
                    let ff = self.command[i].rates[j] * servo.rate_feedforward;
                    let s = &mut self.servos[i][j];
                    let acc = wn * wn * (target - s.motor)
                        + 2.0 * servo.damping * wn * (ff - s.motor_rate);
                    s.motor_rate = (s.motor_rate + acc * dt).clamp(-max_rate, max_rate);
                    s.motor += s.motor_rate * dt;
                    apply_backlash(s, servo.backlash);
                }
            }
        }
        let omega_before = self.fit_omega;
        self.update_fit();
        match self.config.compliance {
            None => {
                self.body = UnitQuaternion::from_rotation_matrix(&self.fit_rotation);
                self.body_omega_dot = (self.fit_omega - omega_before) / dt;
                self.body_omega = self.fit_omega;
            }
            Some(c) => {
                let wn = core::f64::consts::TAU * c.frequency_hz;
                let fit = UnitQuaternion::from_rotation_matrix(&self.fit_rotation);
                let err = (fit * self.body.inverse()).scaled_axis();
                let acc =
                    err * (wn * wn) + (self.fit_omega - self.body_omega) * (2.0 * c.damping * wn);
                self.body_omega += acc * dt;
                self.body = UnitQuaternion::from_scaled_axis(self.body_omega * dt) * self.body;
                self.body.renormalize_fast();
                self.body_omega_dot = acc;
            }
        }
    }

    /// Recomputes the contacts and the rigid fit from the joint outputs; `false` when fewer than
    /// three non-collinear feet carry the body (the fit then keeps its last pose, at rest).
    fn update_fit(&mut self) -> bool {
        let mut feet = [Vector3::zeros(); N];
        let mut feet_rate = [Vector3::zeros(); N];
        for (i, leg) in self.robot.legs().iter().enumerate() {
            let s = &self.servos[i];
            let q = Vector3::new(s[0].output, s[1].output, s[2].output);
            let qd = Vector3::new(s[0].output_rate, s[1].output_rate, s[2].output_rate);
            feet[i] = leg.foot_in_body(&q);
            feet_rate[i] = leg.jacobian(&q) * qd;
        }
        if !self.fit(&feet, &feet_rate) {
            return false;
        }
        // Release feet that their legs pull up, while more than three carry the body.
        let tol = self.config.contact.release_tolerance;
        loop {
            let count = self.contacts.iter().filter(|c| c.is_some()).count();
            if count <= 3 {
                break;
            }
            let mut worst: Option<(usize, f64)> = None;
            for (i, c) in self.contacts.iter().enumerate() {
                if let Some(w) = c {
                    let p = self.fit_position + self.fit_rotation * feet[i];
                    let pull = (p - w).dot(&self.ground.normal);
                    if pull > tol && worst.is_none_or(|(_, b)| pull > b) {
                        worst = Some((i, pull));
                    }
                }
            }
            let Some((i, _)) = worst else { break };
            self.released_at[i] = self.contacts[i].take();
            if !self.fit(&feet, &feet_rate) {
                return false;
            }
        }
        // Touch down feet that come down on the ground.
        let mut touched = false;
        for i in 0..N {
            if self.contacts[i].is_some() {
                continue;
            }
            let r = self.fit_rotation * feet[i];
            let p = self.fit_position + r;
            let v = self.fit_omega.cross(&r) + self.fit_rotation * feet_rate[i];
            let n = self.ground.normal;
            let (height, point) = match self.released_at[i] {
                Some(w) if (p - w).norm() <= self.config.contact.slip_radius => {
                    ((p - w).dot(&n), w)
                }
                _ => (self.ground.height_of(&p), p),
            };
            if height <= 0.0 && v.dot(&n) <= 0.0 {
                self.contacts[i] = Some(point);
                self.released_at[i] = None;
                touched = true;
            }
        }
        if touched {
            return self.fit(&feet, &feet_rate);
        }
        true
    }

    /// The rigid fit and twist of the current contacts.
    fn fit(&mut self, feet: &[Vector3<f64>; N], feet_rate: &[Vector3<f64>; N]) -> bool {
        let mut b = [Vector3::zeros(); N];
        let mut bd = [Vector3::zeros(); N];
        let mut w = [Vector3::zeros(); N];
        let mut n = 0;
        for i in 0..N {
            if let Some(p) = self.contacts[i] {
                b[n] = feet[i];
                bd[n] = feet_rate[i];
                w[n] = p;
                n += 1;
            }
        }
        let Some((r, c)) = rigid_fit(&b[..n], &w[..n]) else {
            self.fit_omega = Vector3::zeros();
            return false;
        };
        self.fit_rotation = r;
        self.fit_position = c;
        self.fit_omega = rigid_twist(&r, &b[..n], &bd[..n]).map_or(Vector3::zeros(), |t| t.0);
        true
    }

    /// A noisy reading of the body's current state, stamped now.
    fn imu_sample(&mut self) -> ImuReading<f64> {
        let cfg = self.config.imu;
        let e = self.body_attitude().to_vector();
        let gyro = self.body.inverse() * self.body_omega;
        let rng = &mut self.imu.rng;
        let mut att = [0.0; 3];
        let mut g = [0.0; 3];
        for k in 0..3 {
            att[k] = e[k] + cfg.attitude_bias[k] + cfg.attitude_noise * rng.normal();
            g[k] = gyro[k] + cfg.rate_bias[k] + cfg.rate_noise * rng.normal();
        }
        ImuReading {
            attitude: Attitude::new(att[0], att[1], att[2]),
            angular_velocity: Vector3::from(g),
            time: self.time,
        }
    }
}

fn apply_backlash(s: &mut Servo, backlash: f64) {
    if backlash <= 0.0 {
        s.output = s.motor;
        s.output_rate = s.motor_rate;
        return;
    }
    let half = backlash / 2.0;
    // A hair of slack, so that rounding does not disengage a gear that is pushing.
    let engaged = half - 1e-12;
    let gap = s.motor - s.output;
    if gap >= engaged {
        s.output = s.output.max(s.motor - half);
        s.output_rate = s.motor_rate.max(0.0);
    } else if gap <= -engaged {
        s.output = s.output.min(s.motor + half);
        s.output_rate = s.motor_rate.min(0.0);
    } else {
        s.output_rate = 0.0;
    }
}

impl<const N: usize> ErrorType for SimRobot<N> {
    type Error = DriverFault;
}

impl<const N: usize> JointActuators<f64, N> for SimRobot<N> {
    fn write_joints(&mut self, targets: &[LegMotion<f64>; N]) -> Result<(), DriverFault> {
        self.take_fault(SimDevice::Actuators)?;
        let finite = targets
            .iter()
            .all(|m| m.joints.iter().chain(m.rates.iter()).all(|x| x.is_finite()));
        if !finite {
            return Err(DriverFault::Device);
        }
        let q = self.config.servo.quantisation;
        self.command = targets.map(|m| LegMotion {
            joints: if q > 0.0 {
                m.joints.map(|x| (x / q).round() * q)
            } else {
                m.joints
            },
            rates: m.rates,
        });
        self.writes += 1;
        if self.config.servo.is_ideal() {
            let backlash = self.config.servo.backlash;
            let k = self.config.servo.rate_feedforward;
            for i in 0..N {
                for j in 0..3 {
                    let s = &mut self.servos[i][j];
                    s.motor = self.command[i].joints[j];
                    s.motor_rate = self.command[i].rates[j] * k;
                    if backlash > 0.0 {
                        apply_backlash(s, backlash);
                    } else {
                        s.output = s.motor;
                        s.output_rate = s.motor_rate;
                    }
                }
            }
            self.update_fit();
            if self.config.compliance.is_none() {
                self.body = UnitQuaternion::from_rotation_matrix(&self.fit_rotation);
                self.body_omega = self.fit_omega;
            }
        }
        Ok(())
    }
}

impl<const N: usize> JointSensors<f64, N> for SimRobot<N> {
    fn read_joints(&mut self) -> Result<[Vector3<f64>; N], DriverFault> {
        self.take_fault(SimDevice::JointSensors)?;
        Ok(self.joint_angles())
    }
}

impl<const N: usize> AttitudeSensor<f64> for SimRobot<N> {
    fn read_attitude(&mut self) -> Result<ImuReading<f64>, DriverFault> {
        self.take_fault(SimDevice::Imu)?;
        if self.config.imu.output_rate_hz.is_none() {
            let r = self.imu_sample();
            self.imu.current = r;
            return Ok(r);
        }
        while let Some(&(ready, r)) = self.imu.queue.front() {
            if ready > self.time + 1e-9 {
                break;
            }
            self.imu.current = r;
            self.imu.queue.pop_front();
        }
        Ok(self.imu.current)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::PlanRequest;
    use crate::robot::paper_prototype;
    use crate::Stance;

    /// The Section 5 stance (legs 1, 2, 3, 6 grounded; 4 and 5 in the air) at E_f.
    fn section5(config: SimConfig) -> SimRobot<6> {
        let req = PlanRequest::<f64, 6>::paper_section5();
        SimRobot::new(
            paper_prototype(),
            config,
            req.joints,
            req.grounded,
            req.from,
        )
        .unwrap()
    }

    fn quiet() -> SimConfig {
        SimConfig {
            imu: ImuConfig {
                attitude_noise: 0.0,
                rate_noise: 0.0,
                attitude_bias: [0.0; 3],
                rate_bias: [0.0; 3],
                ..ImuConfig::default()
            },
            ..SimConfig::default()
        }
    }

    /// Leg 4 (in the air) with its femur commanded `delta` rad away; returns its femur angle
    /// every 10 ms for `secs` seconds.
    fn femur_response(config: SimConfig, delta: f64, secs: f64) -> (f64, Vec<f64>) {
        let mut sim = section5(config);
        let mut cmd = sim.command().to_owned();
        let start = cmd[3].joints.y;
        cmd[3].joints.y += delta;
        sim.write_joints(&cmd).unwrap();
        let mut out = Vec::new();
        let n = (secs / 0.01).round() as usize;
        for k in 1..=n {
            sim.advance_to(k as f64 * 0.01).unwrap();
            out.push(sim.read_joints().unwrap()[3].y - start);
        }
        (start, out)
    }

    #[test]
    fn servo_tracks_a_step_as_a_damped_second_order_system() {
        let mut cfg = quiet();
        cfg.servo.backlash = 0.0;
        cfg.servo.quantisation = 0.0;
        let step = 5f64.to_radians();
        let (_, q) = femur_response(cfg, step, 1.0);
        // ζ = 0.8: an overshoot of exp(−πζ/√(1−ζ²)) ≈ 1.5 %, settled well within a second.
        let peak = q.iter().cloned().fold(f64::MIN, f64::max);
        assert!(peak > step && peak < step * 1.03, "{peak}");
        assert!((q[q.len() - 1] - step).abs() < 1e-4 * step);
        // ω_n = 2π·8 Hz: about halfway after 40 ms, most of the way after 100 ms.
        assert!(q[3] > 0.3 * step && q[3] < 0.75 * step, "{}", q[3] / step);
        assert!(q[9] > 0.85 * step);
    }

    #[test]
    fn servo_rate_limit_backlash_and_quantisation() {
        let mut cfg = quiet();
        cfg.servo.backlash = 0.0;
        cfg.servo.quantisation = 0.0;
        cfg.servo.max_rate = Some(10f64.to_radians());
        let (_, q) = femur_response(cfg, 5f64.to_radians(), 1.0);
        // 10°/s: no more than 2.5° after 0.25 s, and there after 0.6 s.
        assert!(
            q[24] <= 2.5f64.to_radians() + 1e-9,
            "{}",
            q[24].to_degrees()
        );
        assert!(q[24] > 2.0f64.to_radians());
        assert!((q[99] - 5f64.to_radians()).abs() < 1e-3);

        let mut cfg = quiet();
        cfg.servo.backlash = 1f64.to_radians();
        cfg.servo.quantisation = 0.0;
        // Inside the dead band the output does not move; beyond it, it stops half a band short.
        let (_, q) = femur_response(cfg, 0.4f64.to_radians(), 0.5);
        assert!(q.iter().all(|x| x.abs() < 1e-12));
        let (_, q) = femur_response(cfg, 2f64.to_radians(), 1.0);
        // Beyond the dead band the output stops half a band short, plus the motor's small
        // overshoot, which the output keeps when the motor comes back inside the band.
        let end = q[99].to_degrees();
        assert!((1.5..1.56).contains(&end), "{end}");

        let mut sim = section5(quiet());
        let mut cmd = *sim.command();
        cmd[3].joints.y = 0.1234f64.to_radians();
        sim.write_joints(&cmd).unwrap();
        let got = sim.command()[3].joints.y.to_degrees();
        assert!((got - 0.1).abs() < 1e-9, "{got}");
    }

    #[test]
    fn compliance_rings_after_a_jump_of_the_fitted_attitude() {
        let cfg = SimConfig {
            servo: ServoConfig::ideal(),
            imu: ImuConfig::ideal(),
            contact: ContactConfig {
                release_tolerance: 0.0,
                ..ContactConfig::default()
            },
            compliance: Some(ComplianceConfig {
                frequency_hz: 6.0,
                damping: 0.1,
            }),
            ..SimConfig::default()
        };
        let req = PlanRequest::<f64, 6>::paper_section5();
        let robot = paper_prototype::<f64>();
        let mut sim = section5(cfg);
        let start = BodyPose::from_attitude(req.from);
        let stance = Stance::measure(&robot, &req.joints, req.grounded, &start).unwrap();
        let step = 1f64.to_radians();
        let target = BodyPose::from_attitude(req.from + Attitude::new(0.0, step, 0.0));
        let joints = robot.joints_at(&stance, &target).unwrap();
        sim.write_joints(&joints.map(|q| LegMotion {
            joints: q,
            rates: Vector3::zeros(),
        }))
        .unwrap();
        assert!((sim.fitted_attitude().pitch - target.attitude.pitch).abs() < 1e-12);
        let mut pitch = Vec::new();
        for k in 1..=600 {
            sim.advance_to(k as f64 * 0.001).unwrap();
            pitch.push(sim.body_attitude().pitch - req.from.pitch);
        }
        // ζ = 0.1: the first peak overshoots by exp(−πζ/√(1−ζ²)) ≈ 73 %, half a period (83 ms)
        // after the jump.
        let (imax, peak) = pitch
            .iter()
            .enumerate()
            .take(150)
            .fold((0, f64::MIN), |b, (i, &x)| if x > b.1 { (i, x) } else { b });
        let overshoot = peak / step - 1.0;
        assert!((overshoot - 0.73).abs() < 0.05, "{overshoot}");
        assert!((imax as f64 + 1.0 - 83.0).abs() < 5.0, "{imax}");
        // It decays as exp(−ζ·ω_n·t): by 0.5-0.6 s to about 15 % of the first overshoot.
        let tail = pitch[500..]
            .iter()
            .map(|x| (x - step).abs())
            .fold(0.0, f64::max);
        let ratio = tail / (peak - step);
        assert!(ratio > 0.08 && ratio < 0.25, "{ratio}");
    }

    #[test]
    fn imu_output_rate_latency_bias_and_noise() {
        let mut cfg = quiet();
        cfg.imu.attitude_bias = [0.001, -0.002, 0.003];
        let mut sim = section5(cfg);
        let truth = sim.body_attitude().to_vector();
        let mut last = f64::NEG_INFINITY;
        for k in 1..=100 {
            let t = k as f64 * 0.002;
            sim.advance_to(t).unwrap();
            let r = sim.read_attitude().unwrap();
            // Stamped on the 200 Hz grid, at least 5 ms old and at most 10 ms.
            let grid = r.time * 200.0;
            assert!((grid - grid.round()).abs() < 1e-9);
            assert!(t - r.time >= 0.005 - 1e-9 && t - r.time <= 0.010 + 1e-9);
            assert!(r.time >= last);
            last = r.time;
            let bias = r.attitude.to_vector() - truth;
            assert!((bias - Vector3::new(0.001, -0.002, 0.003)).abs().max() < 1e-12);
        }

        let mut cfg = quiet();
        cfg.imu.attitude_noise = 0.1f64.to_radians();
        cfg.imu.rate_noise = 0.2f64.to_radians();
        let mut sim = section5(cfg);
        let (mut a, mut g) = (Vec::new(), Vec::new());
        for k in 1..=4000 {
            sim.advance_to(k as f64 * 0.005).unwrap();
            let r = sim.read_attitude().unwrap();
            a.push(r.attitude.pitch - truth.y);
            g.push(r.angular_velocity.z);
        }
        let sd = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        assert!((sd(&a) / 0.1f64.to_radians() - 1.0).abs() < 0.1);
        assert!((sd(&g) / 0.2f64.to_radians() - 1.0).abs() < 0.1);
    }

    #[test]
    fn the_seed_reproduces_the_noise() {
        let read = |seed| {
            let mut cfg = SimConfig::default();
            cfg.imu.seed = seed;
            let mut sim = section5(cfg);
            sim.advance_to(0.05).unwrap();
            sim.read_attitude().unwrap()
        };
        assert_eq!(read(7), read(7));
        assert_ne!(read(7), read(8));
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let req = PlanRequest::<f64, 6>::paper_section5();
        let robot = paper_prototype::<f64>();
        let mut bad = SimConfig::default();
        bad.servo.damping = f64::NAN;
        assert!(matches!(
            SimRobot::new(robot, bad, req.joints, req.grounded, req.from),
            Err(Error::InvalidParameter { .. })
        ));
        let mut bad = SimConfig::default();
        bad.imu.output_rate_hz = Some(0.0);
        assert!(SimRobot::new(robot, bad, req.joints, req.grounded, req.from).is_err());
        let two = [true, true, false, false, false, false];
        assert!(matches!(
            SimRobot::new(robot, SimConfig::default(), req.joints, two, req.from),
            Err(Error::TooFewSupportLegs { count: 2, .. })
        ));
        let mut sim = section5(SimConfig::default());
        sim.advance_to(0.1).unwrap();
        assert!(sim.advance_to(0.05).is_err());
        assert!(sim.advance_to(f64::NAN).is_err());
        let mut cmd = *sim.command();
        cmd[2].rates.x = f64::NAN;
        assert_eq!(sim.write_joints(&cmd), Err(DriverFault::Device));
        sim.inject_fault(SimDevice::Imu, DriverFault::Timeout, 2);
        assert!(sim.read_attitude().is_err());
        assert!(sim.read_attitude().is_err());
        assert!(sim.read_attitude().is_ok());
    }
}
