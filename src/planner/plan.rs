//! The finished plan: roles, the time law, footholds, the validation report, and
//! allocation-free sampling (Eq. 12, 22, 26 at any instant). Building a plan is in `build.rs`,
//! its validation in `validate.rs`.

use nalgebra::{Matrix3, Vector3};

use crate::attitude::Attitude;
use crate::error::{f64_of, Error, Joint};
use crate::kinematics::Branch;
use crate::mapping::{leg_motion, swing_motion, BodyPose, LegMotion, PoseFrame, Stance};
use crate::planner::certify::LegCertificate;
use crate::planner::certify_margin::MidState;
use crate::planner::foothold::Swing;
use crate::planner::{LegRole, PlanRequest, PlannerConfig};
use crate::profile::{AttitudeSample, AttitudeTrajectory, Profile, Scaled};
use crate::robot::{Robot, MAX_RATE, MIN_RATE};
use crate::scalar::{c, Real};
use crate::stability::{pressure_centre, BodyMotion, Plane, SupportPolygon};

/// The relative slack allowed on a rate or acceleration limit at validation: 1 ppm, which
/// covers the peak search between samples and nothing more. The shortest period is rounded up by
/// the same amount.
pub const LIMIT_SLACK: f64 = 1e-6;

/// Everything about the plan at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned")
)]
pub struct PlanSample<T: Real, const N: usize> {
    /// The time (s), clamped to `[0, period]`.
    pub time: T,
    /// The profile value s(t) ∈ [0, 1].
    pub s: T,
    /// The attitude E(t).
    pub attitude: Attitude<T>,
    /// The Euler rates Ė(t) (rad/s).
    pub attitude_rates: Attitude<T>,
    /// The Euler accelerations Ë(t) (rad/s²).
    pub attitude_accelerations: Attitude<T>,
    /// The body origin c(t) in W (m); the request's `from_position` throughout a change of
    /// attitude only.
    pub position: Vector3<T>,
    /// Its velocity ċ(t) in W (m/s).
    pub velocity: Vector3<T>,
    /// Its acceleration c̈(t) in W (m/s²).
    pub linear_acceleration: Vector3<T>,
    /// Every leg's joint angles and rates.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub legs: [LegMotion<T>; N],
    /// Every foot in W (m): fixed for support legs, on its swing for followers, and where the
    /// held joints put it for legs in the air.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub feet: [Vector3<T>; N],
    /// The centre-of-pressure stability margin (m), inertial term included.
    pub margin: T,
}

/// A follower foot's position, velocity and acceleration in W.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FootState<T: Real> {
    /// Position (m).
    pub position: Vector3<T>,
    /// Velocity (m/s).
    pub velocity: Vector3<T>,
    /// Acceleration (m/s²).
    pub acceleration: Vector3<T>,
}

/// What validation measured on the finished plan.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned")
)]
pub struct ValidationReport<T: Real, const N: usize> {
    /// The static margin at the start, at rest (m): [model: stability margin](crate::model#stability-margin)'s definition of S_cop.
    pub static_margin: T,
    /// The smallest margin over the plan, inertial term included (m), as found: the smallest
    /// at the instants checked, its troughs refined between them.
    pub min_margin: T,
    /// When it occurs (s).
    pub min_margin_time: T,
    /// A proven lower bound of the margin, inertial term included, over the whole plan (m):
    /// at least [`PlannerConfig::stability_threshold`], and at most
    /// [`min_margin`](Self::min_margin) ([model: certified margin](crate::model#certified-margin)).
    pub min_margin_bound: T,
    /// The smallest joint-limit clearance of any support or follower joint (rad), found by the
    /// analysis (sampled, its troughs refined); [`ValidationReport::certificates`] holds the
    /// proven lower bounds.
    pub min_clearance: T,
    /// The leg (1-based) where it occurs.
    pub min_clearance_leg: usize,
    /// The joint where it occurs.
    pub min_clearance_joint: Joint,
    /// When it occurs (s).
    pub min_clearance_time: T,
    /// The peak |θ̇| of each joint (rad/s).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub peak_rates: [[T; 3]; N],
    /// When each peak occurs (s).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub peak_rate_times: [[T; 3]; N],
    /// A proven upper bound of each joint's |θ̇| over the whole plan (rad/s): at most its rate
    /// limit for every support and follower joint, zero for legs in the air
    /// ([`certify`](super::certify)).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub rate_bounds: [[T; 3]; N],
    /// A proven upper bound of each joint's |θ̈| over the whole plan (rad/s²) where the joint
    /// has an acceleration limit: at most that limit ([model: certified
    /// accelerations](crate::model#certified-accelerations)). `+∞` for a joint without one
    /// (nothing is proven there; [`peak_accelerations`](Self::peak_accelerations) gives what
    /// the analysis found); zero for legs in the air, whose joints are held.
    ///
    /// With `serde`, `+∞` is written as none (JSON's `null`) and read back as `+∞`.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array::unbounded"))]
    pub acceleration_bounds: [[T; 3]; N],
    /// Each joint's rate limit (rad/s), for comparison.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub rate_limits: [[T; 3]; N],
    /// The peak |θ̈| of each joint (rad/s²), found by the normalised-time analysis: sampled,
    /// and refined between the samples at every local peak where the joint has an acceleration
    /// limit (the period rule uses it), at the highest sampled one elsewhere. It is `+∞` for
    /// every moving joint when the profile's velocity steps (the linear baseline), which is the
    /// true value; such a plan is refused only where a joint has an acceleration limit.
    ///
    /// With `serde`, a peak that is not finite is written as none (JSON's `null`, which is
    /// how JSON writes an infinity anyway) and read back as `+∞`.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array::unbounded"))]
    pub peak_accelerations: [[T; 3]; N],
    /// The shortest period the rate and acceleration limits allow (s).
    pub shortest_period: T,
    /// At how many instants the stability margin was evaluated: the midpoints of the margin
    /// proof's intervals, the two ends, and the refinement of its troughs.
    pub checked_instants: usize,
    /// For the legs in the air, a proven lower bound of the smallest height of any of their
    /// feet above the ground plane along the whole path (m), and the leg (1-based); `None`
    /// when no leg is in the air.
    pub min_air_height: Option<(T, usize)>,
    /// For each support and follower leg, the proof that it stays reachable, regular and
    /// inside its joint limits everywhere along the plan, not only at the checked instants
    /// ([`certify`](super::certify)): support legs along the path `s`, followers along
    /// normalised time. `None` for legs in the air.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub certificates: [Option<LegCertificate<T>>; N],
}

/// A planned posture adjustment. Build it with
/// [`PosturePlanner`](crate::PosturePlanner); sample it with [`PosturePlan::sample`].
///
/// # Serialisation
/// With the `serde` feature a plan serialises as what it was planned from, its
/// [`PlannerConfig`] (the robot included) and its [`PlanRequest`], followed by everything
/// planning found: the roles, the swings, the time law with its period, the support polygon
/// and its plane, the report, and so on. Deserialising **plans that request again** with that
/// configuration and the stored profile, and refuses the file unless every stored value agrees
/// with the new plan to rounding (1e-9 relative in `f64`, 1e-5 in `f32`); the error names the
/// first that does not (`report.min_margin`, `roles[3]`), with both values. The plan returned
/// is the new one, so no edited period, role, report or plane is ever used, and nothing loads
/// that the planner would refuse (its refusal is the error). A round trip gives an equal plan.
/// Loading costs one planning run. To keep what to plan rather than a plan, serialise the
/// [`PlannerConfig`] and the [`PlanRequest`] themselves.
///
/// # Example
/// ```
/// use hexapose::{HexapodPlanner, PlanRequest, PosturePlan, AnyProfile};
/// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
/// let json = serde_json::to_string(&plan).unwrap();
/// let back: PosturePlan<f64, 6, AnyProfile<f64>> = serde_json::from_str(&json).unwrap();
/// assert_eq!(back, plan);
///
/// // A period edited from 1.989 s to 0.2 s would drive the joints past their rate limits.
/// let fast = json.replace("\"period\":1.988888888888889", "\"period\":0.2");
/// let err = serde_json::from_str::<PosturePlan<f64, 6, AnyProfile<f64>>>(&fast).unwrap_err();
/// assert!(err.to_string().contains("trajectory.profile.period is 0.2"), "{err}");
/// # Ok::<(), hexapose::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PosturePlan<T: Real, const N: usize, P> {
    /// What the plan was planned with: the robot, the mass, gravity, the threshold, ...
    pub(super) config: PlannerConfig<T, N>,
    /// What was planned: the measured joints, the grounded legs and the two attitudes.
    pub(super) request: PlanRequest<T, N>,
    pub(super) stance: Stance<T, N>,
    pub(super) roles: [LegRole; N],
    pub(super) swings: [Option<Swing<T>>; N],
    /// The body-frame feet of the legs in the air (their joints are held), computed once.
    pub(super) held_feet: [Vector3<T>; N],
    /// The time law: the path E(s) and the profile stretched to the plan's period.
    pub(super) trajectory: AttitudeTrajectory<T, Scaled<T, P>>,
    pub(super) polygon: SupportPolygon<T, N>,
    pub(super) rate_peaks: [[T; 3]; N],
    /// Where each rate peak is, in normalised time.
    pub(super) rate_peak_taus: [[T; 3]; N],
    pub(super) acc_peaks: [[T; 3]; N],
    /// Where the smallest joint-limit clearance is, in normalised time.
    pub(super) min_clearance_tau: T,
    /// Proven upper bounds of each joint's |dq/dτ| (rad per unit of normalised time).
    pub(super) rate_bounds: [[T; 3]; N],
    /// Proven upper bounds of each joint's |d²q/dτ²| where it has an acceleration limit, zero
    /// for legs in the air, +∞ elsewhere (rad per unit of normalised time squared).
    pub(super) acc_bounds: [[T; 3]; N],
    pub(super) report: ValidationReport<T, N>,
    /// The branch each leg was measured in, which support and follower legs continue on.
    pub(super) branches: [Branch<T>; N],
}

/// A leg's foot in its heel frame, its joint motion and its joint accelerations.
type HeelMotion<T> = (Vector3<T>, LegMotion<T>, Vector3<T>);

/// The quantities every leg shares at one instant of a plan.
pub(super) struct Instant<T: Real> {
    t: T,
    tau: T,
    period: T,
    sample: AttitudeSample<T>,
    rotation: Matrix3<T>,
    frame_omega: Vector3<T>,
    omega_dot: Vector3<T>,
    frame: PoseFrame<T>,
}

impl<T: Real, const N: usize, P: Profile<T>> PosturePlan<T, N, P> {
    /// The role of each leg.
    pub fn roles(&self) -> &[LegRole; N] {
        &self.roles
    }

    /// The period T (s).
    pub fn period(&self) -> T {
        self.trajectory.duration()
    }

    /// The start and target attitudes (E_f, E_a).
    pub fn attitudes(&self) -> (Attitude<T>, Attitude<T>) {
        (self.trajectory.start(), self.trajectory.target())
    }

    /// The plan's time law: the path E(s) = E_f + (E_a − E_f)·s driven by the profile stretched
    /// to the plan's period. Everything that runs the plan in time reads it from here.
    pub fn trajectory(&self) -> &AttitudeTrajectory<T, Scaled<T, P>> {
        &self.trajectory
    }

    /// The path parameter s(t) and the attitude E(t), each with its time derivatives, at `t` (s)
    /// since the start: E_f at rest before 0 (and for a NaN `t`), E_a at rest from T on.
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let mid = plan.path_at(0.5 * plan.period());
    /// hexapose::approx::assert_relative_eq!(mid.path.position, 0.5, epsilon = 1e-12);
    /// assert_eq!(mid.attitude, plan.sample(0.5 * plan.period())?.attitude);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn path_at(&self, t: T) -> AttitudeSample<T> {
        self.trajectory.sample(t)
    }

    /// The new foothold of each follower leg in W (m); `None` for the other legs.
    pub fn footholds(&self) -> [Option<Vector3<T>>; N] {
        self.swings.map(|s| s.map(|s| s.to))
    }

    /// The swing of each follower leg; `None` for the other legs.
    pub fn swings(&self) -> &[Option<Swing<T>>; N] {
        &self.swings
    }

    /// The inverse-kinematics branch each leg was measured in ([`Branch`]): support and
    /// follower legs stay on it along the whole plan, so no joint command jumps between
    /// solutions.
    pub fn branches(&self) -> &[Branch<T>; N] {
        &self.branches
    }

    /// The fixed feet and held joints the plan started from.
    pub fn stance(&self) -> &Stance<T, N> {
        &self.stance
    }

    /// The support polygon (support feet on the ground plane).
    pub fn support_polygon(&self) -> &SupportPolygon<T, N> {
        &self.polygon
    }

    /// The ground plane.
    pub fn ground(&self) -> &Plane<T> {
        self.polygon.plane()
    }

    /// The profile that shapes s(t), at its natural duration (the plan runs it stretched to
    /// [`period`](Self::period); see [`trajectory`](Self::trajectory)).
    pub fn profile(&self) -> &P {
        self.trajectory.profile().inner()
    }

    /// The robot.
    pub fn robot(&self) -> &Robot<T, N> {
        &self.config.robot
    }

    /// The configuration the plan was planned with (its robot, mass, gravity, threshold, ...).
    /// Its [`profile`](PlannerConfig::profile) is the configured one; the profile this plan
    /// runs is [`PosturePlan::profile`] (they differ for
    /// [`plan_with_profile`](crate::PosturePlanner::plan_with_profile)).
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest, PlannerConfig};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// assert_eq!(plan.config(), &PlannerConfig::paper());
    /// assert_eq!(&plan.config().robot, plan.robot());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn config(&self) -> &PlannerConfig<T, N> {
        &self.config
    }

    /// What was planned: the measured joints, the grounded legs, the start and target
    /// attitudes. Planning it again with [`PosturePlan::config`] and [`PosturePlan::profile`]
    /// gives this plan.
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest, PosturePlanner};
    /// let request = PlanRequest::paper_section5();
    /// let plan = HexapodPlanner::<f64>::paper().plan(&request)?;
    /// assert_eq!(plan.request(), &request);
    /// let again = PosturePlanner::new(*plan.config())
    ///     .plan_with_profile(plan.request(), *plan.profile())?;
    /// assert_eq!(again, plan);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn request(&self) -> &PlanRequest<T, N> {
        &self.request
    }

    /// What validation measured.
    pub fn report(&self) -> &ValidationReport<T, N> {
        &self.report
    }

    /// The shortest period this plan's shape would allow if every leg's joints had the rate
    /// limits `limits` (rad/s, for θ1, θ2, θ3) and no acceleration limit: `max_ij P_ij / V_j`
    /// ([model: profiles](crate::model#profiles)). Use it to ask what Table 2's V_e would have allowed.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] naming the joint for a limit outside 0.001..100 rad/s, the rate
    /// limits a [`Robot`] accepts (NaN, zero, negative, or one in °/s).
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// use hexapose::robot::PAPER_TABLE2_RATE_LIMITS_DEG_S;
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let ve = PAPER_TABLE2_RATE_LIMITS_DEG_S.map(f64::to_radians);
    /// // V_e is far slower than the servos: the maneuver would need several seconds.
    /// assert!(plan.shortest_period_with_rate_limits(ve)? > plan.period());
    /// // The servos' 300°/s typed as rad/s is refused.
    /// assert!(plan.shortest_period_with_rate_limits([300.0; 3]).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn shortest_period_with_rate_limits(&self, limits: [T; 3]) -> Result<T, Error> {
        for (joint, &v) in Joint::ALL.iter().zip(&limits) {
            if !(v >= c(MIN_RATE) && v <= c(MAX_RATE)) {
                return Err(Error::OutOfRange {
                    name: match joint {
                        Joint::Coxa => "coxa rate limit",
                        Joint::Femur => "femur rate limit",
                        Joint::Tibia => "tibia rate limit",
                    },
                    value: f64_of(v),
                    min: MIN_RATE,
                    max: MAX_RATE,
                    unit: "rad/s",
                    hint: "the rate limits a robot's joints accept; rates are in rad/s (convert \
                           °/s with to_radians)",
                });
            }
        }
        let mut t = T::zero();
        for (i, role) in self.roles.iter().enumerate() {
            if *role == LegRole::Air {
                continue;
            }
            for j in 0..3 {
                t = t.max(self.rate_peaks[i][j] / limits[j]);
            }
        }
        Ok(t)
    }

    /// The plan at time `t` (s), clamped to `[0, T]`: the attitude with its rates and
    /// accelerations, all joint angles and rates, the feet and the margin. Allocation-free.
    ///
    /// # Errors
    /// Only for a `t` that is NaN ([`Error::NonFinite`]); the plan was validated at
    /// construction, so every instant of it maps.
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let end = plan.sample(plan.period())?;
    /// hexapose::approx::assert_relative_eq!(end.attitude.to_degrees()[1], 18.0, epsilon = 1e-9);
    /// assert!(end.margin > 0.04);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn sample(&self, t: T) -> Result<PlanSample<T, N>, Error> {
        if !t.is_finite() {
            return Err(Error::NonFinite {
                what: "sample time",
                leg: None,
            });
        }
        self.eval(&self.trajectory, t)
    }

    /// Samples at `rate` Hz from t = 0 to t = T inclusive (the last sample is at exactly T).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a rate that is not positive and finite (it would yield
    /// only the final pose, and a streaming loop would jump to the end), or one that gives more
    /// than [`MAX_SAMPLES`] samples over the plan's period.
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let n = plan.samples(100.0)?.count();
    /// assert_eq!(n, 200); // 0, 0.01, ..., 1.98, then T = 1.98889
    /// assert!(plan.samples(0.0).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn samples(&self, rate: T) -> Result<Samples<'_, T, N, P>, Error> {
        let rate_hz = f64_of(rate);
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(Error::InvalidParameter {
                name: "sample rate",
                reason: "must be positive and finite (Hz)",
                value: rate_hz,
            });
        }
        let count = f64_of((self.period() * rate).floor());
        if count.is_nan() || count >= MAX_SAMPLES as f64 {
            return Err(Error::InvalidParameter {
                name: "sample rate",
                reason: "gives more than 10^9 samples over the plan's period (Hz): lower it",
                value: rate_hz,
            });
        }
        Ok(Samples {
            plan: self,
            rate: rate_hz,
            k: 0,
            steps: count as usize,
            last_done: false,
        })
    }

    /// A follower's foot position, velocity and acceleration at `t` (s), or `None` for a leg
    /// that is not a follower (or a NaN `t`).
    pub fn follower_foot(&self, leg: usize, t: T) -> Option<FootState<T>> {
        let swing = self.swings.get(leg)?.as_ref()?;
        if !t.is_finite() {
            return None;
        }
        let period = self.period();
        let tau = (t / period).clamp(T::zero(), T::one());
        let (p, v, a) = swing.at(tau);
        Some(FootState {
            position: p,
            velocity: v / period,
            acceleration: a / (period * period),
        })
    }

    /// The plan at time `t` along `trajectory`: the plan's own, or the same path at another
    /// period (the analysis runs it at period 1, in normalised time).
    pub(super) fn eval(
        &self,
        trajectory: &AttitudeTrajectory<T, Scaled<T, P>>,
        t: T,
    ) -> Result<PlanSample<T, N>, Error> {
        let at = self.instant(trajectory, t);
        let mut legs = [LegMotion::default(); N];
        let mut feet = self.stance.feet;
        for (i, (out, foot)) in legs.iter_mut().zip(feet.iter_mut()).enumerate() {
            (*out, *foot) = self.leg_at(&at, i)?;
        }
        let motion = BodyMotion {
            rotation: at.rotation,
            position: at.sample.position,
            omega: at.frame_omega,
            omega_dot: at.omega_dot,
            acceleration: at.sample.linear_acceleration,
        };
        let p = pressure_centre(
            self.polygon.plane(),
            &self.config.mass,
            &motion,
            self.config.gravity,
        )?;
        Ok(PlanSample {
            time: at.t,
            s: at.sample.path.position,
            attitude: at.sample.attitude,
            attitude_rates: at.sample.rate,
            attitude_accelerations: at.sample.acceleration,
            position: at.sample.position,
            velocity: at.sample.velocity,
            linear_acceleration: at.sample.linear_acceleration,
            legs,
            feet,
            margin: self.polygon.margin(&p),
        })
    }

    /// The stability margin at time `t` along `trajectory` (inertial term included), without
    /// mapping any leg: the margin depends on the body's motion and the support polygon only.
    pub(super) fn margin_at(
        &self,
        trajectory: &AttitudeTrajectory<T, Scaled<T, P>>,
        t: T,
    ) -> Result<T, Error> {
        self.margin_state(trajectory, t).map(|(m, _)| m)
    }

    /// [`margin_at`](Self::margin_at) with the body's state there, for the margin proof.
    pub(super) fn margin_state(
        &self,
        trajectory: &AttitudeTrajectory<T, Scaled<T, P>>,
        t: T,
    ) -> Result<(T, MidState<T>), Error> {
        let state = MidState::at(
            trajectory,
            self.polygon.plane(),
            &self.config.mass,
            self.config.gravity,
            t,
        )?;
        Ok((self.polygon.margin(&state.parts.point), state))
    }

    /// Leg `i`'s joints and rates at time `t` along `trajectory`, without the rest of the robot
    /// (the analysis refines one joint at a time).
    pub(super) fn eval_leg(
        &self,
        trajectory: &AttitudeTrajectory<T, Scaled<T, P>>,
        t: T,
        i: usize,
    ) -> Result<LegMotion<T>, Error> {
        self.leg_at(&self.instant(trajectory, t), i).map(|(m, _)| m)
    }

    /// What every leg shares at time `t`: the attitude, its rotation and angular motion.
    pub(super) fn instant(
        &self,
        trajectory: &AttitudeTrajectory<T, Scaled<T, P>>,
        t: T,
    ) -> Instant<T> {
        let period = trajectory.duration();
        let t = t.clamp(T::zero(), period);
        let sample = trajectory.sample(t);
        let (rotation, omega, omega_dot) =
            sample.attitude.motion(&sample.rate, &sample.acceleration);
        let frame = PoseFrame::from_rotation(&rotation, &sample.position, &omega, &sample.velocity);
        Instant {
            t,
            tau: t / period,
            period,
            sample,
            rotation,
            frame_omega: omega,
            omega_dot,
            frame,
        }
    }

    /// Support or follower leg `i`'s motion and joint accelerations at an instant, for the
    /// analysis: with `r = P − c` the foot relative to the body origin in W, the foot's
    /// acceleration in the heel frame is `Rᵀ·(r̈ − ω̇ × r − 2·ω × ṙ + ω × (ω × r))`, and the
    /// joints' follows in closed form ([`Leg::accelerations_at`](crate::Leg::accelerations_at)).
    pub(super) fn leg_with_acceleration(
        &self,
        at: &Instant<T>,
        i: usize,
    ) -> Result<(LegMotion<T>, Vector3<T>), Error> {
        self.heel_motion(at, i).map(|(_, m, acc)| (m, acc))
    }

    /// Leg `i`'s foot in its heel frame, its joint motion and its joint accelerations at
    /// normalised time `tau` along `unit` (the plan's path at period 1), for the acceleration
    /// proof: `[p, dq/dτ, d²q/dτ²]`.
    pub(super) fn heel_acceleration(
        &self,
        unit: &AttitudeTrajectory<T, Scaled<T, P>>,
        tau: T,
        i: usize,
    ) -> Result<[Vector3<T>; 3], Error> {
        let (p, m, acc) = self.heel_motion(&self.instant(unit, tau), i)?;
        Ok([p, m.rates, acc])
    }

    /// [`leg_with_acceleration`](Self::leg_with_acceleration) with the heel-frame foot first.
    fn heel_motion(&self, at: &Instant<T>, i: usize) -> Result<HeelMotion<T>, Error> {
        let leg = &self.config.robot.legs()[i];
        let (foot, velocity, acceleration) = match (self.roles[i], &self.swings[i]) {
            (LegRole::Follower, Some(sw)) => {
                let (p, v, a) = sw.at(at.tau);
                (p, v / at.period, a / (at.period * at.period))
            }
            _ => (self.stance.feet[i], Vector3::zeros(), Vector3::zeros()),
        };
        let w = &at.frame_omega;
        let rt = at.rotation.transpose();
        let r = foot - at.sample.position;
        let r_dot = velocity - at.sample.velocity;
        let r_ddot = acceleration - at.sample.linear_acceleration;
        let p = rt * r - leg.mount();
        let v = rt * (r_dot - w.cross(&r));
        let a = rt
            * (r_ddot - at.omega_dot.cross(&r) - w.cross(&r_dot) * c::<T>(2.0)
                + w.cross(&w.cross(&r)));
        let time = f64_of(at.t);
        let named = |e: Error| e.with_leg(i + 1).at_time(time);
        let sol = leg.solve_on(&p, &self.branches[i]).map_err(named)?;
        let rates = leg.rates_at(&sol, &v).map_err(named)?;
        let acc = leg.accelerations_at(&sol, &rates, &a).map_err(named)?;
        Ok((
            p,
            LegMotion {
                joints: sol.joints,
                rates,
            },
            acc,
        ))
    }

    /// Leg `i`'s foot in its heel frame and its joint rates at normalised time `tau` along
    /// `unit` (the plan's path at period 1), for the rate proof.
    pub(super) fn heel_point(
        &self,
        unit: &AttitudeTrajectory<T, Scaled<T, P>>,
        tau: T,
        i: usize,
    ) -> Result<(Vector3<T>, Vector3<T>), Error> {
        let at = self.instant(unit, tau);
        let (motion, foot) = self.leg_at(&at, i)?;
        let p = at.rotation.transpose() * (foot - at.sample.position)
            - self.config.robot.legs()[i].mount();
        Ok((p, motion.rates))
    }

    /// Leg `i`'s motion and its foot in W at an instant. Support and follower legs are solved
    /// on the branch they were measured in; at `t = 0` their joints are the measured ones, bit for
    /// bit (the solution there equals them to rounding).
    #[inline]
    fn leg_at(&self, at: &Instant<T>, i: usize) -> Result<(LegMotion<T>, Vector3<T>), Error> {
        let leg = &self.config.robot.legs()[i];
        let branch = Some(&self.branches[i]);
        let time = f64_of(at.t);
        let (mut motion, foot) = match self.roles[i] {
            LegRole::Support => (
                leg_motion(leg, &at.frame, &self.stance.feet[i], branch)
                    .map_err(|e| e.with_leg(i + 1).at_time(time))?,
                self.stance.feet[i],
            ),
            LegRole::Follower => {
                let (p, v) = match &self.swings[i] {
                    Some(sw) => {
                        let (p, v, _) = sw.at(at.tau);
                        (p, v / at.period)
                    }
                    None => (self.stance.feet[i], Vector3::zeros()),
                };
                (
                    swing_motion(leg, &at.frame, &p, &v, branch)
                        .map_err(|e| e.with_leg(i + 1).at_time(time))?,
                    p,
                )
            }
            LegRole::Air => {
                return Ok((
                    LegMotion {
                        joints: self.stance.held[i],
                        rates: Vector3::zeros(),
                    },
                    at.rotation * self.held_feet[i] + at.sample.position,
                ))
            }
        };
        if at.t <= T::zero() {
            motion.joints = self.stance.held[i];
        }
        Ok((motion, foot))
    }

    /// The static margin (at rest) at pose `pose`.
    pub(super) fn static_margin(&self, pose: &BodyPose<T>) -> Result<T, Error> {
        let motion = BodyMotion {
            position: pose.position,
            ..BodyMotion::at_rest(pose.attitude.matrix())
        };
        let p = pressure_centre(
            self.polygon.plane(),
            &self.config.mass,
            &motion,
            self.config.gravity,
        )?;
        Ok(self.polygon.margin(&p))
    }

    /// The normalised-time instants to analyse, in increasing order: a uniform grid of
    /// `samples + 1` instants with the profile's interior knots merged in (where a profile
    /// changes phase, a rate can have a corner).
    pub(super) fn analysis_instants(&self, samples: usize, mut f: impl FnMut(T)) {
        let n: T = c(samples as f64);
        let knots = self.trajectory.profile().knots();
        let period = self.period();
        let mut knots = knots.as_slice().iter().map(|&k| k / period).peekable();
        let mut last: Option<T> = None;
        let mut emit = |tau: T, f: &mut dyn FnMut(T)| {
            if last.is_none_or(|l| tau > l) {
                last = Some(tau);
                f(tau);
            }
        };
        for k in 0..=samples {
            let tau = c::<T>(k as f64) / n;
            while let Some(kt) = knots.next_if(|&kt| kt < tau) {
                if kt > T::zero() {
                    emit(kt, &mut f);
                }
            }
            emit(tau, &mut f);
        }
    }
}

/// The most samples [`PosturePlan::samples`] yields over one plan (10⁹): a rate that would give
/// more is refused rather than cut short with a gap before the end.
pub const MAX_SAMPLES: usize = 1_000_000_000;

/// An iterator over a plan's samples at a fixed rate; see [`PosturePlan::samples`].
#[derive(Debug)]
pub struct Samples<'a, T: Real, const N: usize, P> {
    plan: &'a PosturePlan<T, N, P>,
    /// The rate (Hz), in `f64` so that the grid `k / rate` stays exact in `f32` plans too.
    rate: f64,
    k: usize,
    steps: usize,
    last_done: bool,
}

impl<T: Real, const N: usize, P: Profile<T>> Iterator for Samples<'_, T, N, P> {
    type Item = Result<PlanSample<T, N>, Error>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.last_done {
            return None;
        }
        if self.k <= self.steps {
            let t = c::<T>(self.k as f64 / self.rate);
            self.k += 1;
            // Skip a grid point that lands within rounding of T: the final sample is T itself.
            let period = self.plan.period();
            let eps = period * c::<T>(1e-12);
            if t < period - eps {
                return Some(self.plan.sample(t));
            }
        }
        self.last_done = true;
        Some(self.plan.sample(self.plan.period()))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        if self.last_done {
            return (0, Some(0));
        }
        // At most the grid points left and the final sample; at least the final sample.
        (1, Some(self.steps.saturating_sub(self.k) + 2))
    }
}
