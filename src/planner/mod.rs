//! The posture planner: the paper's whole method (Sections 3-5, Algorithm 1), joining the
//! kinematics, the profiles and the stability margin.
//!
//! 1. **Support-leg judgement** ([`roles`], Algorithm 1, [model: support-leg judgement](crate::model#support-leg-judgement)) along the whole path, not only
//!    at E_a. The path `E(s) = E_f + (E_a − E_f)·s` is the same for every profile, so this
//!    depends on `s ∈ [0, 1]` alone.
//! 2. **Follower footholds** ([`foothold`], [model: follower leg](crate::model#follower-leg)) on the ground plane, reachable at E_a, and a
//!    quintic or septic swing with lift.
//! 3. **Period** ([`timing`], [model: profiles](crate::model#profiles)): a given one, the profile's own, or the shortest that keeps
//!    every joint within its rate (and acceleration) limits, from the exact time-scaling rule.
//! 4. **Proof and validation** ([`certify`], [`PosturePlan`]): joint angles, reach, rates and,
//!    where a joint has an acceleration limit, accelerations proven between instants
//!    ([model: certified accelerations](crate::model#certified-accelerations)); the
//!    centre-of-pressure margin ([model: stability margin](crate::model#stability-margin))
//!    with its inertial term proven above the threshold between instants too
//!    ([model: certified margin](crate::model#certified-margin)), the feet pressing on the ground.

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::{f64_of, Error};
use crate::mapping::BodyPose;
use crate::profile::{AnyProfile, Profile};
use crate::robot::{paper_prototype, Robot};
use crate::scalar::{all_finite, c, is_finite, Real};
use crate::stability::{MassProperties, Plane};

mod build;
pub mod certify;
mod certify_accel;
mod certify_margin;
mod extrema;
#[cfg(feature = "serde")]
mod file;
mod foot_ball;
pub mod foothold;
mod halving;
mod plan;
mod profile_bounds;
pub mod roles;
pub mod targets;
pub mod timing;
mod validate;

pub use plan::{
    FootState, PlanSample, PosturePlan, Samples, ValidationReport, LIMIT_SLACK, MAX_SAMPLES,
};

/// What a grounded or airborne leg does during the adjustment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LegRole {
    /// Grounded and able to keep its foot fixed along the whole path (flag "1" of Algorithm 1).
    Support,
    /// Grounded, but it cannot keep its foot fixed: it steps to a new foothold during the
    /// adjustment (flag "0").
    Follower,
    /// Not touching the ground: it holds its joints.
    Air,
}

impl LegRole {
    /// `support`, `follower` or `air`.
    pub const fn name(self) -> &'static str {
        match self {
            LegRole::Support => "support",
            LegRole::Follower => "follower",
            LegRole::Air => "air",
        }
    }
}

/// How the period of the adjustment is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PeriodChoice<T> {
    /// The profile's own duration (the paper's S-curve with A and T_a gives T = 1.98889 s). The
    /// plan is refused if it breaks a limit.
    Natural,
    /// Exactly this period (s), by shape-preserving time scaling. Refused if it breaks a limit.
    Fixed(T),
    /// The shortest period that keeps every support and follower joint within its rate and
    /// acceleration limits ([model: profiles](crate::model#profiles)), lengthened further if the dynamic stability margin needs
    /// it.
    Shortest,
}

/// Where the ground is.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Ground<T: Real> {
    /// The plane through the support feet (least squares for more than three).
    Fitted,
    /// A plane the caller knows (from a map or a terrain sensor). Every grounded foot must lie
    /// on it within [`PlannerConfig::ground_tolerance`], or the request is refused.
    Given(Plane<T>),
}

/// The shape of a follower foot's path between footholds ([model: follower leg](crate::model#follower-leg)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SwingShape {
    /// 10τ³ − 15τ⁴ + 6τ⁵ (Eq. 26 with its powers restored) with a 64τ³(1−τ)³ lift: zero velocity
    /// and acceleration at both ends.
    Quintic,
    /// 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷ with a 256τ⁴(1−τ)⁴ lift: zero jerk at both ends too.
    Septic,
}

/// How much longer than the sampled rule's the shortest period may be (relative), so that its
/// joint rates are proven below their limits everywhere and not only at the samples
/// ([`certify`]): the proof bounds every rate to within this of the rate the limit allows. The
/// acceleration proof bounds every limited joint's acceleration to within this of the largest
/// found, which lengthens the period by about half as much (it goes as the square root).
pub const RATE_PROOF_TOLERANCE: f64 = 1e-3;

/// The allowed [`PlannerConfig::path_samples`]. With both sample counts at their largest the
/// paper's Section 5 plan took 20 ms on the development machine (21 ms at the shortest period),
/// against 0.5-0.8 ms at the defaults, so no configuration makes planning take seconds.
pub const PATH_SAMPLES: core::ops::RangeInclusive<usize> = 8..=4096;

/// The allowed [`PlannerConfig::validation_samples`] (see [`PATH_SAMPLES`] for what the largest
/// values cost).
pub const VALIDATION_SAMPLES: core::ops::RangeInclusive<usize> = 8..=100_000;

/// The largest [`PlannerConfig::gravity`] accepted (m/s²): more than on any planet's surface.
const MAX_GRAVITY: f64 = 50.0;

/// The planner's configuration, with named fields. It always names its robot: build it with
/// [`PlannerConfig::new`] or, for the paper's robot, [`PlannerConfig::paper`] (there is no
/// `Default`); the values below called "default" are what both set.
///
/// With the `serde` feature it (de)serialises field by field, the robot as its description
/// (checked as [`Robot`] deserialises); unknown fields are refused. The other values are
/// checked when a planner plans with it, as for a configuration built in code.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct PlannerConfig<T: Real, const N: usize> {
    /// The robot: the single source of geometry and limits.
    pub robot: Robot<T, N>,
    /// The profile that shapes s(t), at its own (natural) duration; [`PlannerConfig::period`]
    /// then keeps that duration or rescales the shape. Default [`AnyProfile::paper`].
    pub profile: AnyProfile<T>,
    /// How the period is chosen.
    pub period: PeriodChoice<T>,
    /// The smallest stability margin allowed at any instant (m). Default 0.01 m.
    ///
    /// Allowed from 0 up to the robot's reach, the largest `|mount| + l1 + l2 + l3` of its
    /// legs: no support polygon of its feet has a larger margin, so a larger threshold would
    /// refuse every plan. A negative threshold would accept a centre of pressure outside the
    /// support polygon, where the robot tips over; both are refused with
    /// [`Error::InvalidParameter`].
    pub stability_threshold: T,
    /// Body and load mass, inertia and CoM offset.
    pub mass: MassProperties<T>,
    /// Gravity's magnitude (m/s²). Default 9.81. Allowed above 0 and up to 50 m/s², more than
    /// on any planet's surface, so that a gravity in cm/s² is refused.
    pub gravity: T,
    /// The ground plane.
    pub ground: Ground<T>,
    /// How far (m) a grounded foot may be from a [`Ground::Given`] plane: a given plane that
    /// misses a grounded foot by more is refused with [`Error::OffGround`], since a follower
    /// would land that far into the real ground or above it. Default 0.01 m; at most the
    /// robot's reach (see [`PlannerConfig::stability_threshold`]).
    pub ground_tolerance: T,
    /// How high a follower foot lifts at mid-swing, along the ground normal (m). Default 0.03 m;
    /// zero drags the foot as the paper does. At most the robot's reach.
    pub swing_height: T,
    /// The follower foot's path shape.
    pub swing_shape: SwingShape,
    /// The height (m) every foot in the air must stay above the ground plane, everywhere on the
    /// path (proven, like the joint limits); a request whose air foot would come down to it is
    /// refused with [`Error::GroundContact`]. Default 0: never at or into the ground. At most
    /// the robot's reach.
    pub air_clearance: T,
    /// Intervals of the path `s ∈ [0, 1]` the support-leg proof starts from, and samples of
    /// normalised time for the period analysis (refined between samples by Brent's
    /// search). Default 64; allowed [`PATH_SAMPLES`], so that no setting makes planning take
    /// long.
    pub path_samples: usize,
    /// Equal intervals of the finished plan that the margin proof starts from (each halved
    /// where the margin's bound does not yet clear the threshold), and whose midpoints' troughs
    /// are refined for [`ValidationReport::min_margin`]. Default 32; allowed
    /// [`VALIDATION_SAMPLES`].
    pub validation_samples: usize,
}

impl<T: Real, const N: usize> PlannerConfig<T, N> {
    /// The default configuration for a robot: the paper's S-curve (A = 8 s⁻³, T_a = 0.3 s) at
    /// its natural period, a 1 cm stability threshold, the ground fitted through the support
    /// feet, a 3 cm quintic swing and [`MassProperties::paper_default`].
    ///
    /// # Example
    /// ```
    /// let config = hexapose::PlannerConfig::new(hexapose::quadruped::<f64>());
    /// assert_eq!(config.stability_threshold, 0.01);
    /// ```
    pub fn new(robot: Robot<T, N>) -> Self {
        PlannerConfig {
            robot,
            profile: AnyProfile::paper(),
            period: PeriodChoice::Natural,
            stability_threshold: c(0.01),
            mass: MassProperties::paper_default(),
            gravity: c(9.81),
            ground: Ground::Fitted,
            ground_tolerance: c(0.01),
            swing_height: c(0.03),
            swing_shape: SwingShape::Quintic,
            air_clearance: T::zero(),
            path_samples: 64,
            validation_samples: 32,
        }
    }

    fn validate(&self) -> Result<(), Error> {
        let bad = |name: &'static str, reason: &'static str, value: T| Error::InvalidParameter {
            name,
            reason,
            value: f64_of(value),
        };
        let threshold = self.stability_threshold;
        if !is_finite(threshold) {
            return Err(bad("stability threshold", "must be finite", threshold));
        }
        if threshold < T::zero() {
            return Err(bad(
                "stability threshold",
                "must not be negative (m): a negative threshold accepts a centre of pressure \
                 outside the support polygon, where the robot tips over; use 0 or more (the \
                 default is 0.01 m)",
                threshold,
            ));
        }
        if threshold > self.robot.reach() {
            return Err(bad(
                "stability threshold",
                "must not exceed the robot's reach (m), the largest |mount| + coxa + femur + \
                 tibia of its legs: no support polygon of its feet has a margin that large, so \
                 every plan would be refused; use a few centimetres (the default is 0.01 m)",
                threshold,
            ));
        }
        if !is_finite(self.gravity) || self.gravity <= T::zero() {
            return Err(bad("gravity", "must be positive and finite", self.gravity));
        }
        if self.gravity > c(MAX_GRAVITY) {
            return Err(bad(
                "gravity",
                "is above 50 m/s², more than on any planet's surface (Jupiter's is 24.8 m/s²): \
                 is it in cm/s²? gravity is in m/s² (9.81 on Earth)",
                self.gravity,
            ));
        }
        let too_far = "must not exceed the robot's reach (m), the largest |mount| + coxa + femur \
                       + tibia of its legs, which no foot can get beyond: is it in millimetres? \
                       lengths are in metres";
        for (name, value) in [
            ("swing height", self.swing_height),
            ("ground tolerance", self.ground_tolerance),
            ("air clearance", self.air_clearance),
        ] {
            if !is_finite(value) || value < T::zero() {
                return Err(bad(name, "must be finite and not negative", value));
            }
            if value > self.robot.reach() {
                return Err(bad(name, too_far, value));
            }
        }
        if !PATH_SAMPLES.contains(&self.path_samples) {
            return Err(Error::InvalidParameter {
                name: "path samples",
                reason: "must be between 8 and 4096",
                value: self.path_samples as f64,
            });
        }
        if !VALIDATION_SAMPLES.contains(&self.validation_samples) {
            return Err(Error::InvalidParameter {
                name: "validation samples",
                reason: "must be between 8 and 100000",
                value: self.validation_samples as f64,
            });
        }
        if let PeriodChoice::Fixed(p) = self.period {
            if !is_finite(p) || p <= T::zero() {
                return Err(bad("period", "must be positive and finite", p));
            }
        }
        self.mass.validate()
    }
}

impl<T: Real> PlannerConfig<T, 6> {
    /// [`PlannerConfig::new`] for [`paper_prototype`], the paper's robot. There is no
    /// `Default`: a configuration always names its robot.
    ///
    /// # Example
    /// ```
    /// let config = hexapose::PlannerConfig::<f64, 6>::paper();
    /// assert_eq!(config.robot, hexapose::paper_prototype());
    /// ```
    pub fn paper() -> Self {
        PlannerConfig::new(paper_prototype())
    }
}

/// What to plan: the measured state and the target attitude.
///
/// With the `serde` feature it (de)serialises field by field (unknown fields are refused);
/// its values are checked when it is planned. Storing a [`PlannerConfig`] and a request is
/// how to keep what to plan; a stored [`PosturePlan`] carries both.
///
/// # Example
/// ```
/// use hexapose::{PlanRequest, PlannerConfig};
/// let request = PlanRequest::<f64, 6>::paper_section5();
/// let json = serde_json::to_string(&request).unwrap();
/// assert_eq!(serde_json::from_str::<PlanRequest<f64, 6>>(&json).unwrap(), request);
/// let config = PlannerConfig::<f64, 6>::paper();
/// let json = serde_json::to_string(&config).unwrap();
/// assert_eq!(serde_json::from_str::<PlannerConfig<f64, 6>>(&json).unwrap(), config);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct PlanRequest<T: Real, const N: usize> {
    /// The measured joint values of every leg (rad): the joints' own readings, which are the
    /// model angles for a leg without [`LegZeros`](crate::LegZeros).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub joints: [Vector3<T>; N],
    /// Which legs touch the ground.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub grounded: [bool; N],
    /// The measured attitude E_f.
    pub from: Attitude<T>,
    /// The target attitude E_a. A yaw in (−180°, 180°] is reached the short way round (from
    /// 179° to −179° is a 2° turn, not 358°); a yaw outside that range is taken as given, so
    /// an unwrapped target (181°, or 540° for a turn and a half) asks for exactly that turn.
    /// See [`PlanRequest::target`].
    pub to: Attitude<T>,
    /// The measured position c_f of the body origin (the CoM) in the world frame W (m). The
    /// feet are placed in W from it, so a [`Ground::Given`] plane is in the same frame. Zero
    /// (W's origin at the body) unless the robot knows where it stands.
    #[cfg_attr(
        feature = "serde",
        serde(default = "Vector3::zeros", skip_serializing_if = "is_zero")
    )]
    pub from_position: Vector3<T>,
    /// The target position c_a of the body origin in W (m): `from_position` for a change of
    /// attitude only. The body's position and attitude move on one path parameter s.
    #[cfg_attr(
        feature = "serde",
        serde(default = "Vector3::zeros", skip_serializing_if = "is_zero")
    )]
    pub to_position: Vector3<T>,
}

#[cfg(feature = "serde")]
fn is_zero<T: Real>(v: &Vector3<T>) -> bool {
    v.iter().all(|x| *x == T::zero())
}

/// How far from W's origin a requested body position may be (m): a legged robot's body moves
/// by centimetres while its feet stay put; a larger value is a unit mistake (mm for m).
pub const MAX_POSITION_M: f64 = 100.0;

impl<T: Real, const N: usize> PlanRequest<T, N> {
    /// The attitude the plan ends at: [`to`](Self::to), with a yaw in (−180°, 180°] moved by a
    /// whole turn to within half a turn of the start's yaw (the short way round); any other
    /// yaw, and the pitch and roll, as given.
    ///
    /// # Example
    /// ```
    /// use hexapose::{Attitude, PlanRequest};
    /// let mut req = PlanRequest::<f64, 6>::paper_section5();
    /// req.from = Attitude::from_degrees([179.0, 0.0, 0.0]);
    /// req.to = Attitude::from_degrees([-179.0, 0.0, 0.0]);
    /// hexapose::approx::assert_relative_eq!(req.target().to_degrees()[0], 181.0, epsilon = 1e-9);
    /// req.to = Attitude::from_degrees([-181.0, 0.0, 0.0]); // unwrapped: taken as given
    /// hexapose::approx::assert_relative_eq!(req.target().to_degrees()[0], -181.0, epsilon = 1e-9);
    /// ```
    pub fn target(&self) -> Attitude<T> {
        let pi = T::pi();
        let turn = T::two_pi();
        let mut to = self.to;
        if to.yaw > -pi && to.yaw <= pi {
            let d = to.yaw - self.from.yaw;
            if d > pi {
                to.yaw -= turn * ((d - pi) / turn).ceil();
            } else if d < -pi {
                to.yaw += turn * ((-d - pi) / turn).ceil();
            }
        }
        to
    }

    /// A change of attitude only, from `from` to `to`, the body origin staying at W's origin.
    ///
    /// # Example
    /// ```
    /// use hexapose::{Attitude, PlanRequest};
    /// let paper = PlanRequest::<f64, 6>::paper_section5();
    /// let req = PlanRequest::attitude(paper.joints, paper.grounded, paper.from, paper.to);
    /// assert_eq!(req, paper);
    /// ```
    pub fn attitude(
        joints: [Vector3<T>; N],
        grounded: [bool; N],
        from: Attitude<T>,
        to: Attitude<T>,
    ) -> Self {
        PlanRequest {
            joints,
            grounded,
            from,
            to,
            from_position: Vector3::zeros(),
            to_position: Vector3::zeros(),
        }
    }

    /// A change of the whole body pose, from `from` (the measured attitude and position) to
    /// `to`.
    ///
    /// # Example
    /// ```
    /// use hexapose::nalgebra::Vector3;
    /// use hexapose::{BodyPose, HexapodPlanner, PlanRequest};
    /// let paper = PlanRequest::<f64, 6>::paper_section5();
    /// // The paper's attitude change with the body raised by 1 cm.
    /// let to = BodyPose { position: Vector3::new(0.0, 0.0, 0.01), attitude: paper.to };
    /// let req = PlanRequest::pose(paper.joints, paper.grounded, BodyPose::from_attitude(paper.from), to);
    /// let plan = HexapodPlanner::paper().plan(&req)?;
    /// hexapose::approx::assert_relative_eq!(plan.sample(plan.period())?.position.z, 0.01);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn pose(
        joints: [Vector3<T>; N],
        grounded: [bool; N],
        from: BodyPose<T>,
        to: BodyPose<T>,
    ) -> Self {
        PlanRequest {
            joints,
            grounded,
            from: from.attitude,
            to: to.attitude,
            from_position: from.position,
            to_position: to.position,
        }
    }

    /// The same request with the body moved by `translation` (m, in W) on the way: the target
    /// position becomes `from_position + translation`.
    ///
    /// # Example
    /// ```
    /// use hexapose::nalgebra::Vector3;
    /// use hexapose::PlanRequest;
    /// let up = PlanRequest::<f64, 6>::paper_section5().translated(Vector3::new(0.0, 0.0, 0.02));
    /// assert_eq!(up.to_position, Vector3::new(0.0, 0.0, 0.02));
    /// ```
    pub fn translated(mut self, translation: Vector3<T>) -> Self {
        self.to_position = self.from_position + translation;
        self
    }

    /// The measured body pose (c_f, E_f).
    pub fn start_pose(&self) -> BodyPose<T> {
        BodyPose {
            position: self.from_position,
            attitude: self.from,
        }
    }

    /// The pose the plan ends at: c_a and [`target`](Self::target).
    pub fn target_pose(&self) -> BodyPose<T> {
        BodyPose {
            position: self.to_position,
            attitude: self.target(),
        }
    }

    fn validate(&self) -> Result<(), Error> {
        self.from
            .check_finite("start attitude")?
            .check_within_two_turns(["start yaw", "start pitch", "start roll"])?;
        self.to
            .check_finite("target attitude")?
            .check_within_two_turns(["target yaw", "target pitch", "target roll"])?;
        for (position, what, names) in [
            (
                &self.from_position,
                "start position",
                ["start x", "start y", "start z"],
            ),
            (
                &self.to_position,
                "target position",
                ["target x", "target y", "target z"],
            ),
        ] {
            for (name, x) in names.into_iter().zip(position.iter()) {
                let x = f64_of(*x);
                if !x.is_finite() {
                    return Err(Error::NonFinite { what, leg: None });
                }
                if x.abs() > MAX_POSITION_M {
                    return Err(Error::OutOfRange {
                        name,
                        value: x,
                        min: -MAX_POSITION_M,
                        max: MAX_POSITION_M,
                        unit: "m",
                        hint: "body positions are in metres in the world frame (is it in \
                               millimetres?)",
                    });
                }
            }
        }
        for (i, q) in self.joints.iter().enumerate() {
            if !all_finite(q) {
                return Err(Error::NonFinite {
                    what: "measured joint angles",
                    leg: Some(i + 1),
                });
            }
        }
        Ok(())
    }
}

impl<T: Real> PlanRequest<T, 6> {
    /// The paper's Section 5 case: Table 3's angles for legs 1, 2, 3 and 6 on the ground, legs 4
    /// and 5 in the air at (0°, 30°, −90°), from E_f = [0, 5, 0]° to E_a = [5, 18, 10]°.
    ///
    /// # Example
    /// ```
    /// let req = hexapose::PlanRequest::<f64, 6>::paper_section5();
    /// assert_eq!(req.grounded, [true, true, true, false, false, true]);
    /// ```
    pub fn paper_section5() -> Self {
        let deg = |v: [f64; 3]| {
            Vector3::new(
                c(v[0].to_radians()),
                c(v[1].to_radians()),
                c(v[2].to_radians()),
            )
        };
        PlanRequest {
            joints: [
                deg([19.4, -5.0, -54.2]),
                deg([10.0, 20.0, -108.0]),
                deg([0.0, 10.0, -100.0]),
                deg(PAPER_AIR_POSE_DEG),
                deg(PAPER_AIR_POSE_DEG),
                deg([-10.0, 2.0, -92.0]),
            ],
            grounded: [true, true, true, false, false, true],
            from: Attitude::from_degrees([0.0, 5.0, 0.0]),
            to: Attitude::from_degrees([5.0, 18.0, 10.0]),
            from_position: Vector3::zeros(),
            to_position: Vector3::zeros(),
        }
    }
}

/// The pose (degrees) that [`PlanRequest::paper_section5`] gives legs 4 and 5, which the paper
/// leaves in the air without saying how: femur raised 30°, knee at −90°.
pub const PAPER_AIR_POSE_DEG: [f64; 3] = [0.0, 30.0, -90.0];

/// The posture planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PosturePlanner<T: Real, const N: usize> {
    config: PlannerConfig<T, N>,
}

/// The paper's hexapod planner.
pub type HexapodPlanner<T> = PosturePlanner<T, 6>;

impl<T: Real, const N: usize> PosturePlanner<T, N> {
    /// A planner with a configuration; the configuration is checked when planning.
    ///
    /// # Example
    /// ```
    /// use hexapose::{PlanRequest, PlannerConfig, PosturePlanner, LegRole};
    /// let planner = PosturePlanner::new(PlannerConfig::paper());
    /// let plan = planner.plan(&PlanRequest::<f64, 6>::paper_section5())?;
    /// assert_eq!(plan.roles()[0], LegRole::Follower);
    /// hexapose::approx::assert_relative_eq!(plan.period(), 1.98889, epsilon = 1e-5);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(config: PlannerConfig<T, N>) -> Self {
        PosturePlanner { config }
    }

    /// The configuration.
    pub fn config(&self) -> &PlannerConfig<T, N> {
        &self.config
    }

    /// Plans with the configured [`PlannerConfig::profile`].
    ///
    /// # Errors
    /// Invalid configuration or input ([`Error::InvalidParameter`], [`Error::NonFinite`]), and
    /// every refusal of [`PosturePlanner::plan_with_profile`].
    pub fn plan(
        &self,
        request: &PlanRequest<T, N>,
    ) -> Result<PosturePlan<T, N, AnyProfile<T>>, Error> {
        self.plan_with_profile(request, self.config.profile)
    }

    /// Plans with any profile: `profile` gives the shape of `s(t)`, and its own duration is the
    /// natural period.
    ///
    /// # Errors
    /// - [`Error::TooFewSupportLegs`] when fewer than three grounded legs can support the body
    ///   along the whole path (this includes a target that no leg can reach);
    /// - [`Error::NoFoothold`] when a follower has no reachable in-limit foothold or swing;
    /// - [`Error::JointLimit`] (rate or acceleration) when a natural or fixed period is too
    ///   short, naming the leg, the joint, the time and the value;
    /// - [`Error::Unstable`] when the margin falls below the threshold at some instant, or
    ///   cannot be proven above it;
    /// - [`Error::LiftOff`] when the body would accelerate away from the ground as fast as
    ///   gravity (a natural or fixed period too short for the maneuver);
    /// - [`Error::JointLimit`] (angle) when a leg in the air holds an out-of-limit pose.
    pub fn plan_with_profile<P: Profile<T> + Clone>(
        &self,
        request: &PlanRequest<T, N>,
        profile: P,
    ) -> Result<PosturePlan<T, N, P>, Error> {
        self.config.validate()?;
        request.validate()?;
        let natural = profile.duration();
        if !is_finite(natural) || natural <= T::zero() {
            return Err(Error::InvalidParameter {
                name: "profile duration",
                reason: "must be positive and finite",
                value: f64_of(natural),
            });
        }
        build::build(&self.config, request, profile)
    }
}

impl<T: Real> HexapodPlanner<T> {
    /// A planner for the paper's prototype with the default configuration.
    pub fn paper() -> Self {
        PosturePlanner::new(PlannerConfig::paper())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gravity guard is a bound: 50 m/s² is accepted, a hair above is refused.
    #[test]
    fn gravity_up_to_its_bound_is_accepted() {
        let at = PlannerConfig::<f64, 6> {
            gravity: 50.0,
            ..PlannerConfig::paper()
        };
        assert!(at.validate().is_ok());
        let above = PlannerConfig::<f64, 6> {
            gravity: 50.0 * (1.0 + 1e-15),
            ..PlannerConfig::paper()
        };
        assert!(above.validate().is_err());
    }
}
