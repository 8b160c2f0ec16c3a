//! Closed-loop execution of a [`PosturePlan`]: the paper's Fig. 9.
//!
//! The [`PostureController`] owns no timer and no thread. The caller's loop calls
//! [`PostureController::step`] at the control rate with the [`Instant`] on its own clock and
//! the drivers (anything implementing the [`hal`] traits). Each step:
//!
//! 1. reads the IMU and rejects a NaN, stale, future or backwards reading;
//! 2. computes the attitude error `e = E(t_m) − E_m` between the plan's attitude at the
//!    instant `t_m` the reading describes and the measured attitude `E_m`;
//! 3. updates a bounded PI correction `u = clamp(K_p·e + clamp(K_i·∫e dt))`, each axis bounded;
//! 4. maps the corrected attitude `E(t) + u` to joint targets with the fixed-feet mapping
//!    (support feet fixed, followers on their planned swing, legs in the air holding), falling
//!    back to the plan's own validated sample when the corrected attitude is out of reach or
//!    out of the joint limits;
//! 5. clamps every joint into its angle limits and to what its rate limit allows since the last
//!    command, and the feed-forward rates to the rate limits; a joint with an acceleration
//!    limit is moved second order instead, its commanded velocity changing by at most
//!    `max_acceleration · dt` per step and braking ahead of its angle limits;
//! 6. writes all targets in one synchronised command.
//!
//! Whatever the sensors say, no command leaves the joint limits, moves a joint faster than its
//! rate limit, or (where a joint has one) changes its commanded velocity faster than its
//! acceleration limit. On any error the step writes nothing, so the servos hold the last safe
//! command, and the error is returned: [`Error::Driver`] (naming the [`Device`](hal::Device), with
//! the driver's [`kind`](crate::hal::Error::kind)) for a driver failure, [`Error::NonFinite`] or
//! [`Error::StaleSensor`] for a reading that was rejected.
//!
//! A caller that wants to stop after an error calls [`PostureController::abort`] and keeps
//! stepping: the body comes to rest along the path with a jerk-limited stop from its current
//! path velocity and acceleration. The stop does not need the IMU: while stopping, a failed or
//! rejected reading only freezes the correction (reported in [`StepReport::imu_error`]), so an
//! abort completes even when the IMU is what failed.
//!
//! # Time
//!
//! Instants are counts in integers ([`Instant`]); the controller subtracts them exactly and
//! converts only the differences to `T`: the time since the plan started (what the plan is
//! sampled at), since the last command (what the rate and acceleration limits allow) and since
//! the last reading used (the integral), and a reading's age. So an `f32` controller on a clock
//! that has run for a year steps as precisely as on one that started a second ago.
//!
//! Nothing here allocates.

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::{f64_of, Error, Joint};
use crate::hal::{self, AttitudeSensor, ImuReading, Instant, JointActuators, JointSensors};
use crate::mapping::{leg_motion, swing_motion, BodyPose, BodyRates, LegMotion, PoseFrame};
use crate::planner::{LegRole, PlanRequest, PosturePlan};
use crate::profile::{rest, JerkLimitedStop, Profile, ProfileSample};
use crate::scalar::{c, Real};

mod limits;

/// The controller's configuration, with named fields and a [`Default`].
///
/// Angles are per Euler axis (yaw, pitch, roll), in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ControllerConfig<T> {
    /// K_p, the proportional gain on the attitude error (dimensionless). Default 0.05: the
    /// plan's feed-forward does the work, and a larger gain feeds the IMU's noise to the joints.
    pub proportional_gain: T,
    /// K_i, the integral gain (1/s). Default 1.0: slow offsets (a sagging leg, a biased
    /// stance) are removed in about a second.
    pub integral_gain: T,
    /// The largest correction added to the planned attitude on any axis (rad). Default 3°; at
    /// most π/4 (45°), so that degrees typed as radians are refused.
    pub max_correction: T,
    /// The largest value of the integral term on any axis (rad), against wind-up. Default 2°;
    /// at most π/4 (45°).
    pub max_integral: T,
    /// The oldest IMU reading accepted (s): a step's instant minus the reading's
    /// [`time`](ImuReading::time) above this is stale. Default 0.05 s; at most 1 s, so that
    /// milliseconds typed as seconds are refused.
    pub max_imu_age: T,
    /// The jerk bound of an [`abort`](PostureController::abort) stop, on the path parameter s
    /// (1/s³). Default 8, the paper's A.
    pub stop_jerk: T,
}

impl<T: Real> Default for ControllerConfig<T> {
    fn default() -> Self {
        ControllerConfig {
            proportional_gain: c(0.05),
            integral_gain: c(1.0),
            max_correction: c(3f64.to_radians()),
            max_integral: c(2f64.to_radians()),
            max_imu_age: c(0.05),
            stop_jerk: c(8.0),
        }
    }
}

impl<T: Real> ControllerConfig<T> {
    /// The default configuration with both gains zero: the plan is executed open loop, and the
    /// IMU is still read and checked.
    ///
    /// # Example
    /// ```
    /// let cfg = hexapose::control::ControllerConfig::<f64>::open_loop();
    /// assert_eq!((cfg.proportional_gain, cfg.integral_gain), (0.0, 0.0));
    /// ```
    pub fn open_loop() -> Self {
        ControllerConfig {
            proportional_gain: T::zero(),
            integral_gain: T::zero(),
            ..Default::default()
        }
    }

    fn validate(&self) -> Result<(), Error> {
        let fields = [
            ("proportional gain", self.proportional_gain, false),
            ("integral gain", self.integral_gain, false),
            ("max correction", self.max_correction, false),
            ("max integral", self.max_integral, false),
            ("max IMU age", self.max_imu_age, true),
            ("stop jerk", self.stop_jerk, true),
        ];
        for (name, value, positive) in fields {
            let ok = value.is_finite()
                && if positive {
                    value > T::zero()
                } else {
                    value >= T::zero()
                };
            if !ok {
                return Err(Error::InvalidParameter {
                    name,
                    reason: if positive {
                        "must be positive and finite"
                    } else {
                        "must be finite and not negative"
                    },
                    value: f64_of(value),
                });
            }
        }
        // Degrees typed as radians, milliseconds as seconds.
        let angle = "is above π/4 rad (45°), more than any attitude correction: is it in \
                     degrees? angles are in radians";
        let quarter = c::<T>(core::f64::consts::FRAC_PI_4);
        for (name, value, bound, reason) in [
            ("max correction", self.max_correction, quarter, angle),
            ("max integral", self.max_integral, quarter, angle),
            (
                "max IMU age",
                self.max_imu_age,
                T::one(),
                "is above 1 s, older than any reading a control loop can use: is it in \
                 milliseconds? times are in seconds",
            ),
        ] {
            if value > bound {
                return Err(Error::InvalidParameter {
                    name,
                    reason,
                    value: f64_of(value),
                });
            }
        }
        Ok(())
    }
}

/// Where the controller is in its plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    /// No step yet: the plan starts at the first step.
    Ready,
    /// Following the plan.
    Running,
    /// The plan's period is over: holding E_a (the correction still runs).
    Finished,
    /// Aborted: stopping along the path.
    Stopping,
    /// Aborted and at rest.
    Stopped,
}

/// What one [`PostureController::step`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport<T: Real, const N: usize> {
    /// The step's instant on the controller's clock.
    pub time: Instant,
    /// The time since the plan started (s).
    pub plan_time: T,
    /// The phase at this step.
    pub phase: Phase,
    /// The path parameter with its rate, acceleration and jerk (s, ṡ, s̈, s⃛).
    pub path: ProfileSample<T>,
    /// The planned attitude E(s) on the path.
    pub target: Attitude<T>,
    /// The planned Euler rates Ė = (E_a − E_f)·ṡ (rad/s).
    pub target_rates: Attitude<T>,
    /// The IMU reading the correction used, if one was accepted.
    pub measured: Option<ImuReading<T>>,
    /// While stopping: why the IMU reading was not used (the stop went on without it).
    pub imu_error: Option<Error>,
    /// The correction added to the planned attitude (rad).
    pub correction: Attitude<T>,
    /// The command written.
    pub command: [LegMotion<T>; N],
    /// `true` when the corrected attitude could not be mapped and the plan's own sample was
    /// used.
    pub fallback: bool,
    /// `true` when some joint target or rate was clamped to a limit.
    pub limited: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct StopState<T> {
    stop: JerkLimitedStop<T>,
    /// When the stop starts on the controller's clock; `None` until the first step.
    start: Option<Instant>,
    s0: T,
}

/// Executes a [`PosturePlan`] in closed loop (Fig. 9); see the [module docs](self).
///
/// Generic over the plan's profile `P`, so it runs any plan the planner makes.
///
/// # Example
/// ```
/// use hexapose::control::{ControllerConfig, Phase, PostureController};
/// use hexapose::hal::{AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators};
/// use hexapose::{DriverFault, HexapodPlanner, LegMotion, PlanRequest};
///
/// /// A perfect robot: the body goes exactly where the plan says (IMU at the plan's attitude).
/// struct Perfect<'a, P: hexapose::Profile<f64>> {
///     plan: &'a hexapose::PosturePlan<f64, 6, P>,
///     /// When the plan started and the current instant, on the robot's clock.
///     start: Instant,
///     now: Instant,
///     written: usize,
/// }
/// impl<P: hexapose::Profile<f64>> ErrorType for Perfect<'_, P> { type Error = DriverFault; }
/// impl<P: hexapose::Profile<f64>> JointActuators<f64, 6> for Perfect<'_, P> {
///     fn write_joints(&mut self, _: &[LegMotion<f64>; 6]) -> Result<(), DriverFault> {
///         self.written += 1;
///         Ok(())
///     }
/// }
/// impl<P: hexapose::Profile<f64>> AttitudeSensor<f64> for Perfect<'_, P> {
///     fn read_attitude(&mut self) -> Result<ImuReading<f64>, DriverFault> {
///         let plan_time = self.now.secs_since(self.start);
///         let s = self.plan.sample(plan_time).map_err(|_| DriverFault::Other)?;
///         Ok(ImuReading { attitude: s.attitude, angular_velocity: Default::default(), time: self.now })
///     }
/// }
///
/// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
/// let mut ctl = PostureController::new(plan, ControllerConfig::default())?;
/// // A 500 Hz loop on a microsecond clock, started an hour after boot.
/// let start = Instant::from_secs(3_600);
/// let mut hw = Perfect { plan: &plan, start, now: start, written: 0 };
/// for k in 0..=1000 {
///     hw.now = Instant::from_micros(3_600_000_000 + k * 2_000);
///     ctl.step(hw.now, &mut hw)?;
/// }
/// assert_eq!(ctl.phase(), Phase::Finished);
/// assert_eq!(hw.written, 1001);
/// // At the end the command is the plan's final pose.
/// let end = plan.sample(plan.period())?;
/// hexapose::approx::assert_relative_eq!(ctl.last_command()[2].joints, end.legs[2].joints, epsilon = 1e-9);
/// # Ok::<(), hexapose::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct PostureController<T: Real, const N: usize, P> {
    plan: PosturePlan<T, N, P>,
    config: ControllerConfig<T>,
    start: Option<Instant>,
    last_step: Option<Instant>,
    phase: Phase,
    path: ProfileSample<T>,
    last_command: [LegMotion<T>; N],
    last_command_time: Option<Instant>,
    integral: Vector3<T>,
    correction: Vector3<T>,
    last_pi_time: Option<Instant>,
    last_imu_time: Option<Instant>,
    stop: Option<StopState<T>>,
}

impl<T: Real, const N: usize, P: Profile<T>> PostureController<T, N, P> {
    /// A controller for `plan`. The plan starts at the first [`step`](Self::step); until then
    /// the last command is taken to be the plan's start pose, which is where the robot must be.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a gain or bound that is NaN, infinite or negative, or a
    /// maximum IMU age or stop jerk that is not positive.
    ///
    /// # Example
    /// ```
    /// use hexapose::control::{ControllerConfig, Phase, PostureController};
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let ctl = PostureController::new(plan, ControllerConfig::default())?;
    /// assert_eq!(ctl.phase(), Phase::Ready);
    /// let start = plan.sample(0.0)?;
    /// hexapose::approx::assert_relative_eq!(ctl.last_command()[1].joints, start.legs[1].joints);
    /// let bad = ControllerConfig { integral_gain: f64::NAN, ..Default::default() };
    /// assert!(PostureController::new(plan, bad).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(plan: PosturePlan<T, N, P>, config: ControllerConfig<T>) -> Result<Self, Error> {
        config.validate()?;
        let start = plan.sample(T::zero())?;
        let mut last_command = start.legs;
        for (i, m) in last_command.iter_mut().enumerate() {
            let lim = plan.robot().legs()[i].limits();
            for joint in Joint::ALL {
                let l = lim.get(joint);
                let j = joint.index();
                m.joints[j] = m.joints[j].clamp(l.min, l.max);
                m.rates[j] = T::zero();
            }
        }
        Ok(PostureController {
            plan,
            config,
            start: None,
            last_step: None,
            phase: Phase::Ready,
            path: rest(T::zero()),
            last_command,
            last_command_time: None,
            integral: Vector3::zeros(),
            correction: Vector3::zeros(),
            last_pi_time: None,
            last_imu_time: None,
            stop: None,
        })
    }

    /// The plan being executed.
    pub fn plan(&self) -> &PosturePlan<T, N, P> {
        &self.plan
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig<T> {
        &self.config
    }

    /// The phase at the last step ([`Phase::Ready`] before the first).
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The path state (s, ṡ, s̈, s⃛) at the last step.
    pub fn path(&self) -> ProfileSample<T> {
        self.path
    }

    /// The last command written successfully (before the first step: the plan's start pose,
    /// at rest). This is what the servos hold after an error.
    pub fn last_command(&self) -> &[LegMotion<T>; N] {
        &self.last_command
    }

    /// When the last command was written (controller clock); `None` before the first.
    pub fn last_command_time(&self) -> Option<Instant> {
        self.last_command_time
    }

    /// The current attitude correction (rad).
    pub fn correction(&self) -> Attitude<T> {
        Attitude::from_vector(&self.correction)
    }

    /// The stop of an [`abort`](Self::abort), once there is one.
    pub fn stop(&self) -> Option<&JerkLimitedStop<T>> {
        self.stop.as_ref().map(|s| &s.stop)
    }

    /// When the plan started on the controller's clock (the first step's instant).
    pub fn start_time(&self) -> Option<Instant> {
        self.start
    }

    /// One control step at the instant `now` on the controller's clock; see the
    /// [module docs](self) for what it does. The first step starts the plan.
    ///
    /// `hw` provides the actuators and the IMU; separate drivers can be joined with
    /// [`hal::Rig`].
    ///
    /// # Errors
    /// Nothing is written on an error, so the last safe command holds:
    /// - [`Error::InvalidParameter`] for a `now` that is not later than the last step's;
    /// - [`Error::NonFinite`] for a `now` so far from the plan's start that the time between
    ///   them has no value in `T`;
    /// - [`Error::Driver`] naming the attitude sensor when the IMU read fails (not while stopping);
    /// - [`Error::NonFinite`] for a reading with a NaN or infinite field,
    ///   [`Error::OutOfRange`] for one with an angle more than two turns (720°) from zero, and
    ///   [`Error::StaleSensor`] for a reading older than [`ControllerConfig::max_imu_age`], from
    ///   the future, or older than the last accepted one (not while stopping);
    /// - [`Error::Driver`] naming the joint actuators when the write fails.
    pub fn step<H>(&mut self, now: Instant, hw: &mut H) -> Result<StepReport<T, N>, Error>
    where
        H: JointActuators<T, N> + AttitudeSensor<T> + ?Sized,
    {
        if let Some(last) = self.last_step {
            if now <= last {
                return Err(Error::InvalidParameter {
                    name: "time since the last step",
                    reason: "must be positive: each step's instant must be later than the last \
                             one's",
                    value: now.secs_since(last),
                });
            }
        }
        // Every interval the step works with (since the last command, the last reading used,
        // the stop's start) lies within the time since the plan started: if that has a finite
        // value in `T`, so do they. (An infinite interval, as two finite float times could be,
        // would turn into NaN in the limiter.)
        let start = self.start.unwrap_or(now);
        let plan_time: T = seconds(now, start);
        if !plan_time.is_finite() {
            return Err(Error::NonFinite {
                what: "time since the plan started",
                leg: None,
            });
        }
        self.start = Some(start);
        if let Some(stop) = &mut self.stop {
            stop.start.get_or_insert(now);
        }
        self.last_step = Some(now);
        let path = self.path_at(now);
        let phase = self.phase_at(now);
        let stopping = matches!(phase, Phase::Stopping | Phase::Stopped);

        // 1. Read and check the IMU.
        let reading = match hw.read_attitude() {
            Ok(r) => self.check_reading(&r, now).map(|()| r),
            Err(e) => Err(Error::Driver {
                device: hal::Device::AttitudeSensor,
                fault: hal::Error::kind(&e),
            }),
        };
        let (measured, imu_error) = match reading {
            Ok(r) => (Some(r), None),
            Err(e) if stopping => (None, Some(e)),
            Err(e) => {
                self.phase = phase;
                self.path = path;
                return Err(e);
            }
        };

        // 2-3. The bounded PI correction.
        if let Some(r) = &measured {
            self.update_correction(r, now);
            self.last_imu_time = Some(r.time);
        }

        // 4. Map the corrected attitude with the feet fixed.
        let on_path = self.plan.trajectory().path().sample(path);
        let (target, target_rates) = (on_path.attitude, on_path.rate);
        let corrected = target + Attitude::from_vector(&self.correction);
        let (follower_time, follower_scale) = self.follower_timing(now, &path, plan_time);
        let mut fallback = false;
        let mut command = match self.map(
            &target,
            &corrected,
            &target_rates,
            (&on_path.position, &on_path.velocity),
            follower_time,
            follower_scale,
        ) {
            Ok(cmd) => cmd,
            Err(_) => {
                fallback = true;
                let sample = self.plan.sample(follower_time)?;
                let mut legs = sample.legs;
                for m in legs.iter_mut() {
                    m.rates *= follower_scale;
                }
                legs
            }
        };

        // 5. Angle and rate limits.
        let limited = self.limit(&mut command, now);

        // 6. Write.
        self.phase = phase;
        self.path = path;
        hw.write_joints(&command).map_err(|e| Error::Driver {
            device: hal::Device::JointActuators,
            fault: hal::Error::kind(&e),
        })?;
        self.last_command = command;
        self.last_command_time = Some(now);
        Ok(StepReport {
            time: now,
            plan_time,
            phase,
            path,
            target,
            target_rates,
            measured,
            imu_error,
            correction: Attitude::from_vector(&self.correction),
            command,
            fallback,
            limited,
        })
    }

    /// Aborts the plan: from the path velocity ṡ and acceleration s̈ of the last step, the
    /// body is brought to rest **along the path** (s stays on the line E(s)) by a
    /// [`JerkLimitedStop`] with jerk [`ControllerConfig::stop_jerk`], run by the following
    /// [`step`](Self::step)s. A stop that would pass the end of the path is shortened (with a
    /// larger jerk) to end exactly at s = 1. Followers keep the pose their swing has at the same
    /// point of the path, so a follower stopped mid-swing stays in the air.
    ///
    /// Aborting before the first step, after the end, or a second time changes nothing but the
    /// phase; the stop is returned.
    ///
    /// # Errors
    /// None in practice: the path state is always finite. The `Result` carries
    /// [`JerkLimitedStop::new`]'s.
    ///
    /// # Example
    /// ```
    /// use hexapose::control::{ControllerConfig, PostureController};
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let mut ctl = PostureController::new(plan, ControllerConfig::default())?;
    /// // Before the first step the body is at rest: the stop is empty.
    /// assert_eq!(ctl.abort()?.duration(), 0.0);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn abort(&mut self) -> Result<JerkLimitedStop<T>, Error> {
        if let Some(s) = &self.stop {
            return Ok(s.stop);
        }
        let p = self.path;
        let room = (T::one() - p.position).max(T::zero());
        let stop =
            JerkLimitedStop::within(p.velocity, p.acceleration, self.config.stop_jerk, room)?;
        self.stop = Some(StopState {
            stop,
            start: self.last_step,
            s0: p.position,
        });
        if self.last_step.is_some() {
            self.phase = if stop.duration() > T::zero() {
                Phase::Stopping
            } else {
                Phase::Stopped
            };
        }
        Ok(stop)
    }

    /// The plan's path state at plan time `tau` (s), from the plan's time law.
    fn plan_path(&self, tau: T) -> ProfileSample<T> {
        self.plan.path_at(tau).path
    }

    /// The path state at the instant `t` (at or before the plan's start: its start).
    fn path_at(&self, t: Instant) -> ProfileSample<T> {
        let Some(start) = self.start else {
            return rest(T::zero());
        };
        if let Some(StopState {
            stop,
            start: Some(t0),
            s0,
        }) = &self.stop
        {
            if t >= *t0 {
                let mut p = stop.sample(seconds(t, *t0));
                p.position = (*s0 + p.position).min(T::one());
                return p;
            }
        }
        self.plan_path(seconds(t, start))
    }

    fn phase_at(&self, t: Instant) -> Phase {
        let Some(start) = self.start else {
            return Phase::Ready;
        };
        if let Some(s) = &self.stop {
            let t0 = s.start.unwrap_or(t);
            return if seconds::<T>(t, t0) >= s.stop.duration() {
                Phase::Stopped
            } else {
                Phase::Stopping
            };
        }
        if seconds::<T>(t, start) >= self.plan.period() {
            Phase::Finished
        } else {
            Phase::Running
        }
    }

    /// The plan time at which the plan's own s reaches `s` (bisection; s(t) never decreases).
    fn plan_time_at(&self, s: T) -> T {
        let (mut lo, mut hi) = (T::zero(), self.plan.period());
        if s >= T::one() {
            return hi;
        }
        let two = c::<T>(2.0);
        for _ in 0..64 {
            let mid = (lo + hi) / two;
            if self.plan_path(mid).position < s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }

    /// The plan time whose follower swing pose goes with the current path point, and the factor
    /// that turns the plan's rates there into the current ones; `plan_time` is the time since
    /// the plan started.
    fn follower_timing(&self, t: Instant, path: &ProfileSample<T>, plan_time: T) -> (T, T) {
        let stopping = self
            .stop
            .as_ref()
            .is_some_and(|s| s.start.is_some_and(|t0| t >= t0));
        if !stopping {
            return (plan_time.clamp(T::zero(), self.plan.period()), T::one());
        }
        let tau = self.plan_time_at(path.position);
        let planned = self.plan_path(tau).velocity;
        let scale = if planned > c(1e-9) {
            path.velocity / planned
        } else {
            T::zero()
        };
        (tau, scale)
    }

    fn check_reading(&self, r: &ImuReading<T>, now: Instant) -> Result<(), Error> {
        if !r.is_finite() {
            return Err(Error::NonFinite {
                what: "IMU reading",
                leg: None,
            });
        }
        // Finite but no attitude: an angle beyond two turns (1e300 rad made the wrapped error
        // meaningless and the correction NaN), or one in degrees.
        r.attitude
            .check_within_two_turns(["IMU yaw", "IMU pitch", "IMU roll"])?;
        // Judged in f64 from the exact integer difference: no rounding of `T` moves a reading
        // across the bound.
        let max_age = f64_of(self.config.max_imu_age);
        let age = now.secs_since(r.time);
        if age > max_age || r.time > now {
            return Err(Error::StaleSensor { age, max_age });
        }
        if let Some(last) = self.last_imu_time {
            if r.time < last {
                return Err(Error::StaleSensor {
                    age: r.time.secs_since(last),
                    max_age,
                });
            }
        }
        Ok(())
    }

    fn update_correction(&mut self, r: &ImuReading<T>, now: Instant) {
        let (from, to) = self.plan.attitudes();
        let expected = from + (to - from) * self.path_at(r.time).position;
        let e = (expected - r.attitude).to_vector().map(wrap_angle);
        // After an outage, integrate over at most one reading's worth of time.
        let dt = self.last_pi_time.map_or(T::zero(), |t0| {
            seconds::<T>(now, t0).min(self.config.max_imu_age)
        });
        self.last_pi_time = Some(now);
        let cfg = &self.config;
        let ib = cfg.max_integral;
        let cb = cfg.max_correction;
        self.integral = (self.integral + e * (cfg.integral_gain * dt)).map(|x| x.clamp(-ib, ib));
        self.correction = (e * cfg.proportional_gain + self.integral).map(|x| x.clamp(-cb, cb));
    }

    /// Maps the corrected attitude `attitude` with the feet fixed, the body origin where the
    /// plan has it (`origin`: its position and velocity; the correction is on the attitude
    /// only, as the IMU measures only that); `planned` is the plan's own attitude at this point
    /// of the path (where the legs in the air keep their feet).
    fn map(
        &self,
        planned: &Attitude<T>,
        attitude: &Attitude<T>,
        rates: &Attitude<T>,
        origin: (&Vector3<T>, &Vector3<T>),
        follower_time: T,
        follower_scale: T,
    ) -> Result<[LegMotion<T>; N], Error> {
        let robot = self.plan.robot();
        let stance = self.plan.stance();
        let pose = BodyPose {
            position: *origin.0,
            attitude: *attitude,
        };
        let body_rates = BodyRates {
            velocity: *origin.1,
            attitude_rates: *rates,
        };
        let frame = PoseFrame::new(&pose, &body_rates);
        let mut out = [LegMotion::default(); N];
        for (i, o) in out.iter_mut().enumerate() {
            let leg = &robot.legs()[i];
            let branch = Some(&self.plan.branches()[i]);
            *o = match self.plan.roles()[i] {
                LegRole::Support => leg_motion(leg, &frame, &stance.feet[i], branch),
                LegRole::Follower => match self.plan.follower_foot(i, follower_time) {
                    Some(f) => swing_motion(
                        leg,
                        &frame,
                        &f.position,
                        &(f.velocity * follower_scale),
                        branch,
                    ),
                    None => leg_motion(leg, &frame, &stance.feet[i], branch),
                },
                LegRole::Air => Ok(self.air_leg(i, planned, attitude, origin.0, &frame)),
            }
            .map_err(|e| e.with_leg(i + 1))?;
            // At the measured pose, with the follower not yet lifted, the joints are the
            // measured ones, bit for bit, as the plan's first sample is.
            let at_start = *attitude == self.plan.trajectory().start()
                && *origin.0 == self.plan.trajectory().path().start_position()
                && (self.plan.roles()[i] == LegRole::Support
                    || (self.plan.roles()[i] == LegRole::Follower && follower_time <= T::zero()));
            if at_start {
                o.joints = stance.held[i];
            }
        }
        Ok(out)
    }

    /// A leg in the air: the plan holds its joints, which puts its foot at
    /// `R(E_planned)·foot_in_body(held) + c` in the world. Under a correction its foot stays there,
    /// so a correction never tilts an air foot down onto the ground (a held foot moves with the
    /// body, and a few degrees at a 0.2 m lever are centimetres). Without a correction, or where
    /// that point has no solution on the held pose's branch, the leg keeps its held joints.
    fn air_leg(
        &self,
        i: usize,
        planned: &Attitude<T>,
        corrected: &Attitude<T>,
        origin: &Vector3<T>,
        frame: &PoseFrame<T>,
    ) -> LegMotion<T> {
        let held = self.plan.stance().held[i];
        let hold = LegMotion {
            joints: held,
            rates: Vector3::zeros(),
        };
        if planned == corrected {
            return hold;
        }
        let leg = &self.plan.robot().legs()[i];
        let foot = planned.matrix() * leg.foot_in_body(&held) + origin;
        // On the held pose's own branch: a correction moves the foot by millimetres, and the
        // joints by about as much, never to another solution.
        match leg_motion(leg, frame, &foot, Some(&self.plan.branches()[i])) {
            Ok(m) => LegMotion {
                joints: m.joints,
                rates: Vector3::zeros(),
            },
            Err(_) => hold,
        }
    }

    /// Holds every joint to its angle, rate and (when it has one) acceleration limit, from the
    /// last command (see `control/limits.rs`); returns whether anything was clamped.
    fn limit(&self, command: &mut [LegMotion<T>; N], now: Instant) -> bool {
        let dt = self
            .last_command_time
            .map_or(T::zero(), |t0| seconds::<T>(now, t0).max(T::zero()));
        let mut limited = false;
        for (i, (cmd, last)) in command.iter_mut().zip(&self.last_command).enumerate() {
            let lim = self.plan.robot().legs()[i].limits();
            for joint in Joint::ALL {
                let j = joint.index();
                let r = limits::limit_joint(
                    lim.get(joint),
                    (last.joints[j], last.rates[j]),
                    (cmd.joints[j], cmd.rates[j]),
                    dt,
                );
                limited |= r.clamped;
                cmd.joints[j] = r.angle;
                cmd.rates[j] = r.rate;
            }
        }
        limited
    }
}

/// A plan request from the robot's sensors: the measured joint angles and the IMU's attitude
/// as E_f, with the legs that touch the ground and the target attitude E_a.
///
/// # Errors
/// [`Error::Driver`] (naming the [`Device`](hal::Device)) for a failed read, [`Error::NonFinite`]
/// for a non-finite joint angle (naming the leg) or attitude.
///
/// # Example
/// ```
/// use hexapose::control::measure_request;
/// use hexapose::hal::{AttitudeSensor, ErrorType, ImuReading, JointSensors};
/// use hexapose::{Attitude, DriverFault};
/// use hexapose::nalgebra::Vector3;
///
/// struct Standing;
/// impl ErrorType for Standing { type Error = DriverFault; }
/// impl JointSensors<f64, 6> for Standing {
///     fn read_joints(&mut self) -> Result<[Vector3<f64>; 6], DriverFault> {
///         Ok([Vector3::new(0.0, 0.2, -1.6); 6])
///     }
/// }
/// impl AttitudeSensor<f64> for Standing {
///     fn read_attitude(&mut self) -> Result<ImuReading<f64>, DriverFault> {
///         Ok(ImuReading {
///             attitude: Attitude::new(0.0, 0.05, 0.0),
///             angular_velocity: Vector3::zeros(),
///             time: hexapose::Instant::EPOCH,
///         })
///     }
/// }
/// let req = measure_request(&mut Standing, [true; 6], Attitude::new(0.0, 0.1, 0.0))?;
/// assert_eq!(req.from.pitch, 0.05);
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn measure_request<T: Real, const N: usize, H>(
    hw: &mut H,
    grounded: [bool; N],
    to: Attitude<T>,
) -> Result<PlanRequest<T, N>, Error>
where
    H: JointSensors<T, N> + AttitudeSensor<T> + ?Sized,
{
    let joints = hw.read_joints().map_err(|e| Error::Driver {
        device: hal::Device::JointSensors,
        fault: hal::Error::kind(&e),
    })?;
    for (i, q) in joints.iter().enumerate() {
        if !q.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                what: "measured joint angles",
                leg: Some(i + 1),
            });
        }
    }
    let reading = hw.read_attitude().map_err(|e| Error::Driver {
        device: hal::Device::AttitudeSensor,
        fault: hal::Error::kind(&e),
    })?;
    let from = reading.attitude.check_finite("measured attitude")?;
    Ok(PlanRequest::attitude(
        joints,
        grounded,
        from,
        to.check_finite("target attitude")?,
    ))
}

/// `later − earlier` in seconds in `T` (negative when `earlier` is later): the difference is
/// taken in integers, and only it is rounded, once, to `T`.
fn seconds<T: Real>(later: Instant, earlier: Instant) -> T {
    c(later.secs_since(earlier))
}

/// Wraps an angle difference to (−π, π].
fn wrap_angle<T: Real>(x: T) -> T {
    let pi = T::pi();
    let two_pi = T::two_pi();
    if x > -pi && x <= pi {
        return x;
    }
    let mut y = x % two_pi;
    if y > pi {
        y -= two_pi;
    } else if y <= -pi {
        y += two_pi;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_angles() {
        use core::f64::consts::PI;
        assert_eq!(wrap_angle(0.5), 0.5);
        assert!((wrap_angle(2.0 * PI + 0.1) - 0.1).abs() < 1e-12);
        assert!((wrap_angle(-PI - 0.1) - (PI - 0.1)).abs() < 1e-12);
        assert_eq!(wrap_angle(PI), PI);
        // The range is half-open: −π is the same angle as π, and comes back as π, also when
        // it is reached by wrapping whole turns off (3π, 5π, −3π).
        assert_eq!(wrap_angle(-PI), PI);
        for x in [3.0 * PI, 5.0 * PI, -3.0 * PI] {
            assert_eq!(wrap_angle(x), PI, "{x}");
        }
    }

    /// The unit guards are bounds, not exclusions: a correction or integral of exactly π/4 rad
    /// and an IMU age of exactly 1 s are accepted; a hair above is refused.
    #[test]
    fn the_unit_guards_include_their_bounds() {
        use core::f64::consts::FRAC_PI_4;
        let at = ControllerConfig::<f64> {
            max_correction: FRAC_PI_4,
            max_integral: FRAC_PI_4,
            max_imu_age: 1.0,
            ..Default::default()
        };
        assert!(at.validate().is_ok());
        for above in [
            ControllerConfig {
                max_correction: FRAC_PI_4 * (1.0 + 1e-15),
                ..at
            },
            ControllerConfig {
                max_integral: FRAC_PI_4 * (1.0 + 1e-15),
                ..at
            },
            ControllerConfig {
                max_imu_age: 1.0 + 1e-15,
                ..at
            },
        ] {
            assert!(above.validate().is_err(), "{above:?}");
        }
    }

    #[test]
    fn config_is_checked() {
        assert!(ControllerConfig::<f64>::default().validate().is_ok());
        for cfg in [
            ControllerConfig {
                proportional_gain: -1.0,
                ..Default::default()
            },
            ControllerConfig {
                max_imu_age: 0.0,
                ..Default::default()
            },
            ControllerConfig {
                stop_jerk: f64::INFINITY,
                ..Default::default()
            },
        ] {
            assert!(matches!(
                cfg.validate(),
                Err(Error::InvalidParameter { .. })
            ));
        }
    }
}
