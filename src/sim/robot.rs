//! The simulated robot: its state and clock, and the hal traits it implements.

use std::collections::VecDeque;

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

use super::config::SimConfig;
use super::imu::Imu;
use super::rng::Rng;
use super::servo::{apply_backlash, Servo};
use crate::attitude::Attitude;
use crate::error::{DriverFault, Error};
use crate::hal::{
    AttitudeSensor, Device, ErrorType, ImuReading, Instant, JointActuators, JointSensors,
};
use crate::mapping::{BodyPose, LegMotion};
use crate::planner::PosturePlan;
use crate::profile::Profile;
use crate::robot::Robot;
use crate::stability::Plane;

/// The simulated robot; see the [module docs](crate::sim).
///
/// Its clock starts at 0 s ([`Instant::EPOCH`]) and moves only with [`SimRobot::advance_to`];
/// the IMU's timestamps are on that clock, so the caller steps the controller at
/// [`SimRobot::now`]. Every hal method
/// fails with [`DriverFault`] only when a fault was injected ([`SimRobot::inject_fault`]) or,
/// for a write, when a target is not finite ([`DriverFault::Device`]).
#[derive(Clone, Debug)]
pub struct SimRobot<const N: usize> {
    pub(super) robot: Robot<f64, N>,
    pub(super) config: SimConfig,
    pub(super) time: f64,
    pub(super) servos: [[Servo; 3]; N],
    pub(super) command: [LegMotion<f64>; N],
    pub(super) contacts: [Option<Vector3<f64>>; N],
    pub(super) released_at: [Option<Vector3<f64>>; N],
    pub(super) ground: Plane<f64>,
    pub(super) fit_rotation: Rotation3<f64>,
    pub(super) fit_position: Vector3<f64>,
    pub(super) fit_omega: Vector3<f64>,
    pub(super) body: UnitQuaternion<f64>,
    pub(super) body_omega: Vector3<f64>,
    pub(super) body_omega_dot: Vector3<f64>,
    pub(super) imu: Imu,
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
    /// [`Error::InvalidParameter`] for an invalid configuration, [`Error::OutOfRange`] for a
    /// setting the integrator cannot step (see [what it can step](SimConfig#what-the-integrator-can-step)),
    /// [`Error::NonFinite`] for a non-finite angle or attitude, [`Error::TooFewSupportLegs`] for fewer than three grounded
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
            return Err(Error::TooFewSupportLegs {
                count,
                required: 3,
                blocked: crate::error::BlockedLegs::NONE,
            });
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
                    time: Instant::EPOCH,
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
        // The IMU has been running: its latest output describes the robot standing at the start,
        // as it stood until the clock started.
        sim.imu.current = sim.imu_sample();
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

    /// Makes the next `count` calls to `device` fail with `fault`: its hal method
    /// ([`JointActuators::write_joints`], [`JointSensors::read_joints`] or
    /// [`AttitudeSensor::read_attitude`]) returns the fault and does nothing else.
    pub fn inject_fault(&mut self, device: Device, fault: DriverFault, count: u32) {
        self.faults[fault_slot(device)] = (Some(fault), count);
    }

    fn take_fault(&mut self, device: Device) -> Result<(), DriverFault> {
        let f = &mut self.faults[fault_slot(device)];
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

    /// The simulation clock as an [`Instant`] (the epoch is 0 s): the instant to step the
    /// controller at, on the clock of the IMU's timestamps.
    ///
    /// # Example
    /// ```
    /// use hexapose::sim::{SimConfig, SimRobot};
    /// use hexapose::{HexapodPlanner, Instant, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let mut sim = SimRobot::from_plan(&plan, SimConfig::default())?;
    /// sim.advance_to(0.25)?;
    /// assert_eq!(sim.now(), Instant::from_millis(250));
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn now(&self) -> Instant {
        Instant::saturating_from_secs_f64(self.time)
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
                self.queue_imu_samples(rate);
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
        if dt < EVENT_RESOLUTION {
            return;
        }
        self.step_servos(dt);
        self.step_body(dt);
    }
}

/// Events (IMU samples, the end of an `advance_to`) closer than this (s) are one: a shorter
/// sub-step is rounding and is skipped.
pub(super) const EVENT_RESOLUTION: f64 = 1e-9;

/// Where `device`'s injected fault is kept in [`SimRobot`]'s `faults`.
fn fault_slot(device: Device) -> usize {
    match device {
        Device::JointActuators => 0,
        Device::JointSensors => 1,
        Device::AttitudeSensor => 2,
    }
}

impl<const N: usize> ErrorType for SimRobot<N> {
    type Error = DriverFault;
}

impl<const N: usize> JointActuators<f64, N> for SimRobot<N> {
    fn write_joints(&mut self, targets: &[LegMotion<f64>; N]) -> Result<(), DriverFault> {
        self.take_fault(Device::JointActuators)?;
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
        self.take_fault(Device::JointSensors)?;
        Ok(self.joint_angles())
    }
}

impl<const N: usize> AttitudeSensor<f64> for SimRobot<N> {
    fn read_attitude(&mut self) -> Result<ImuReading<f64>, DriverFault> {
        self.take_fault(Device::AttitudeSensor)?;
        Ok(self.imu_read())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::PlanRequest;
    use crate::robot::paper_prototype;
    use crate::sim::testing::section5;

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
        sim.inject_fault(Device::AttitudeSensor, DriverFault::Timeout, 2);
        assert!(sim.read_attitude().is_err());
        assert!(sim.read_attitude().is_err());
        assert!(sim.read_attitude().is_ok());
    }
}
