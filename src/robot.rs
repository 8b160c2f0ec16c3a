//! The robot description: legs, their mounts, link lengths and joint limits (paper Table 2, Eq. 7).
//!
//! A [`LegSpec`] is plain data with public fields, the form a user writes or loads from a file.
//! [`Leg::new`] validates it once; every kinematic function then works on the validated [`Leg`].
//! A [`Robot`] holds `N` legs, so a quadruped is `Robot<T, 4>` and a hexapod is
//! [`Hexapod<T>`] = `Robot<T, 6>`.
//!
//! # Robot files
//!
//! With the `json` or `toml` feature, `Robot::load` reads a robot file and `Robot::save`
//! writes one.
//!
//! Lengths (`mount`, `links`) are always metres: a link is 1 mm ([`MIN_LENGTH`]) to 5 m
//! ([`MAX_LENGTH`]) long (a coxa may also be 0), a mount coordinate within 5 m of the body
//! centre, so a file in millimetres is refused with a message that asks whether it is. Angles are radians under their plain names
//! (`mount_yaw`, and per joint `min`, `max`, `max_rate` in rad/s, `max_acceleration` in
//! rad/s²), or degrees under the same name with the unit added: `mount_yaw_deg`, `min_deg`,
//! `max_deg`, `max_rate_deg_s`, `max_acceleration_deg_s2`. Each angle is given once, in either
//! form, and may use a different form than its neighbours; giving both forms, or neither, is a
//! `LoadError::Shape` problem naming the path and both keys. A degree value `x` becomes
//! exactly `x.to_radians()` (in `f64`, then converted to `T`). Saved files use radians, the
//! canonical form, and load back to an equal robot.
//!
//! A leg may also have a `zeros` table relating each joint's value to the model angle
//! ([`JointZero`]): `zeros.femur = { offset_deg = 45, direction = -1 }`. Every joint in it, and
//! both fields of each, may be left out (offset 0, direction 1); a leg without `zeros` has joint
//! values equal to the model angles, and is saved without it.
//!
//! With the `urdf` feature, `Robot::load` also reads a `.urdf` file (module `robot::urdf`).

use nalgebra::Vector3;

use crate::error::{Error, Joint};
use crate::scalar::{c, Real};

#[cfg(any(feature = "json", feature = "toml", feature = "urdf"))]
mod load;
mod presets;
#[cfg(any(feature = "json", feature = "toml", feature = "urdf"))]
// With `urdf` alone only the error type is used: no JSON or TOML text is checked.
#[cfg_attr(not(any(feature = "json", feature = "toml")), allow(dead_code))]
mod shape;
mod spec;
#[cfg(feature = "urdf")]
#[cfg_attr(docsrs, doc(cfg(feature = "urdf")))]
pub mod urdf;
#[cfg(any(feature = "json", feature = "toml", feature = "urdf"))]
#[cfg_attr(
    docsrs,
    doc(cfg(any(feature = "json", feature = "toml", feature = "urdf")))
)]
pub use load::{LoadError, SaveError};
pub use presets::{
    corner_hexapod, paper_prototype, quadruped, PAPER_TABLE2_RATE_LIMITS_DEG_S,
    PRESET_SERVO_RATE_DEG_S,
};
#[cfg(any(feature = "json", feature = "toml", feature = "urdf"))]
#[cfg_attr(
    docsrs,
    doc(cfg(any(feature = "json", feature = "toml", feature = "urdf")))
)]
pub use shape::ShapeProblem;
pub use spec::{
    Problem, ProblemPath, Problems, RobotReport, RobotSpec, CHECKS_PER_LEG, MAX_LENGTH, MIN_LENGTH,
};
pub(crate) use spec::{MAX_RATE, MIN_RATE};

/// Which side of the body a leg is on. It fixes the side sign σ of [model: frames and legs](crate::model#frames-and-legs),
/// so that θ1 > 0 swings the foot forward.
///
/// A leg whose heel is more than 1 mm off the centre line (`|x| > 1 mm`) and which points out
/// to the same side (its mount yaw within 60° of straight out, `|cos ψ| ≥ 0.5`) must have that
/// side: a `Right` leg mounted on the left and pointing left would swing its foot backward for
/// θ1 > 0, and is refused. A leg on the centre line, or pointing more nearly fore or aft, may
/// have either side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Side {
    /// Left of the body (x < 0): σ = -1. The paper's odd legs.
    Left,
    /// Right of the body (x > 0): σ = +1. The paper's even legs.
    Right,
}

impl Side {
    /// The side sign σ: -1 on the left, +1 on the right.
    pub fn sign<T: Real>(self) -> T {
        match self {
            Side::Left => -T::one(),
            Side::Right => T::one(),
        }
    }
}

/// Lengths of a leg's three links (m).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
// Unknown fields are refused: a misspelt optional field must not be silently ignored.
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LinkLengths<T> {
    /// l1: heel (coxa) joint to hip (femur) joint.
    pub coxa: T,
    /// l2: hip joint to knee joint.
    pub femur: T,
    /// l3: knee joint to foot.
    pub tibia: T,
}

/// Limits of one joint.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
// Unknown fields are refused: a misspelt optional field must not be silently ignored.
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct JointLimits<T> {
    /// Lowest angle (rad), within a full turn of zero (`[-2π, 2π]`).
    pub min: T,
    /// Highest angle (rad), within a full turn of zero (`[-2π, 2π]`).
    pub max: T,
    /// Largest rate magnitude (rad/s), from 0.001 to 100 rad/s: a rate in °/s is refused.
    pub max_rate: T,
    /// Largest acceleration magnitude (rad/s²), when the servo has one worth enforcing: the
    /// planner's shortest period respects it, and the controller shapes every command to it.
    /// From 0.001 to 1e5 rad/s².
    #[cfg_attr(feature = "serde", serde(default = "no_limit"))]
    pub max_acceleration: Option<T>,
}

#[cfg(feature = "serde")]
fn no_limit<T>() -> Option<T> {
    None
}

/// A joint's limits in degrees, for [`JointLimits::from_degrees`]: the fields are named so that a
/// call reads as what it means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DegreeLimits {
    /// Lowest angle (°).
    pub min_deg: f64,
    /// Highest angle (°).
    pub max_deg: f64,
    /// Largest rate magnitude (°/s).
    pub max_rate_deg_s: f64,
}

impl<T: Real> JointLimits<T> {
    /// Limits from degrees, each field named so that the bounds and the rate cannot be swapped
    /// unnoticed; no acceleration limit (set [`JointLimits::max_acceleration`] afterwards).
    ///
    /// # Example
    /// ```
    /// use hexapose::{DegreeLimits, JointLimits};
    /// let l = JointLimits::<f64>::from_degrees(DegreeLimits {
    ///     min_deg: -30.0,
    ///     max_deg: 30.0,
    ///     max_rate_deg_s: 300.0,
    /// });
    /// hexapose::approx::assert_relative_eq!(l.max, 30f64.to_radians());
    /// assert!(l.max_acceleration.is_none());
    /// ```
    pub fn from_degrees(limits: DegreeLimits) -> Self {
        JointLimits {
            min: c(limits.min_deg.to_radians()),
            max: c(limits.max_deg.to_radians()),
            max_rate: c(limits.max_rate_deg_s.to_radians()),
            max_acceleration: None,
        }
    }

    /// `true` when `q` lies in `[min, max]`.
    pub fn contains(&self, q: T) -> bool {
        q >= self.min && q <= self.max
    }

    /// The distance from `q` to the nearer bound: positive inside, negative outside.
    pub fn clearance(&self, q: T) -> T {
        (q - self.min).min(self.max - q)
    }

    /// The bound nearest to an out-of-range `q` (or nearest bound in general).
    pub fn nearest_bound(&self, q: T) -> T {
        if (q - self.min).abs() <= (self.max - q).abs() {
            self.min
        } else {
            self.max
        }
    }
}

/// The limits of a leg's three joints.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
// Unknown fields are refused: a misspelt optional field must not be silently ignored.
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LegLimits<T> {
    /// θ1, the heel joint.
    pub coxa: JointLimits<T>,
    /// θ2, the hip joint.
    pub femur: JointLimits<T>,
    /// θ3, the knee joint.
    pub tibia: JointLimits<T>,
}

impl<T> LegLimits<T> {
    /// The limits of one joint.
    pub fn get(&self, joint: Joint) -> &JointLimits<T> {
        match joint {
            Joint::Coxa => &self.coxa,
            Joint::Femur => &self.femur,
            Joint::Tibia => &self.tibia,
        }
    }
}

/// How one joint's value relates to the model angle θ of [model: joints](crate::model#joints):
/// **q = direction·θ + offset**.
///
/// A servo horn mounted a few degrees off, a URDF whose joint zero is not the crate's zero pose,
/// or an axis that turns the other way are all described here, so that measured joints,
/// commands, limits, plans and error messages are in the joint's own values while the
/// kinematics stay in the model's angles. `offset` is in radians, within `[-2π, 2π]`;
/// `direction` is exactly `1` or `-1`. [`JointZero::identity`] (offset 0, direction +1) makes
/// the joint value the model angle, bit for bit.
///
/// # Example
/// ```
/// use hexapose::JointZero;
/// // A femur servo that reads 0.3 rad when the femur is level and turns the other way.
/// let z = JointZero { offset: 0.3, direction: -1.0 };
/// assert_eq!(z.to_joint(0.1), 0.3 - 0.1);
/// assert_eq!(z.to_model(z.to_joint(0.1)), 0.1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct JointZero<T> {
    /// The joint's value (rad) where the model angle is zero; 0 when absent.
    #[cfg_attr(feature = "serde", serde(default = "serde_zero"))]
    pub offset: T,
    /// `1` when the joint turns as the model angle does, `-1` when it turns the other way;
    /// `1` when absent.
    #[cfg_attr(feature = "serde", serde(default = "serde_one"))]
    pub direction: T,
}

#[cfg(feature = "serde")]
fn serde_zero<T: Real>() -> T {
    T::zero()
}

#[cfg(feature = "serde")]
fn serde_one<T: Real>() -> T {
    T::one()
}

impl<T: Real> JointZero<T> {
    /// Offset 0, direction +1: the joint value is the model angle.
    pub fn identity() -> Self {
        JointZero {
            offset: T::zero(),
            direction: T::one(),
        }
    }

    /// `true` for offset 0 and direction +1.
    pub fn is_identity(&self) -> bool {
        self.offset == T::zero() && self.direction == T::one()
    }

    /// The joint value of model angle `theta`: `direction·theta + offset`, and `theta` itself,
    /// bit for bit, for the identity.
    #[inline(always)]
    pub fn to_joint(&self, theta: T) -> T {
        if self.offset == T::zero() {
            self.direction * theta
        } else {
            self.direction * theta + self.offset
        }
    }

    /// The model angle of joint value `q`: `direction·(q − offset)`, and `q` itself, bit for
    /// bit, for the identity.
    #[inline(always)]
    pub fn to_model(&self, q: T) -> T {
        if self.offset == T::zero() {
            self.direction * q
        } else {
            self.direction * (q - self.offset)
        }
    }
}

/// The [`JointZero`]s of a leg's three joints.
///
/// With the `serde` feature each joint may be left out (it is then the identity), and so may
/// each field of a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct LegZeros<T> {
    /// θ1, the heel joint.
    #[cfg_attr(feature = "serde", serde(default = "JointZero::identity"))]
    pub coxa: JointZero<T>,
    /// θ2, the hip joint.
    #[cfg_attr(feature = "serde", serde(default = "JointZero::identity"))]
    pub femur: JointZero<T>,
    /// θ3, the knee joint.
    #[cfg_attr(feature = "serde", serde(default = "JointZero::identity"))]
    pub tibia: JointZero<T>,
}

impl<T: Real> LegZeros<T> {
    /// Every joint's value is its model angle (offset 0, direction +1): what a description
    /// without `zeros` means.
    pub fn identity() -> Self {
        LegZeros {
            coxa: JointZero::identity(),
            femur: JointZero::identity(),
            tibia: JointZero::identity(),
        }
    }

    /// `true` when all three joints are the identity.
    pub fn is_identity(&self) -> bool {
        self.coxa.is_identity() && self.femur.is_identity() && self.tibia.is_identity()
    }

    /// The zero of one joint.
    pub fn get(&self, joint: Joint) -> &JointZero<T> {
        match joint {
            Joint::Coxa => &self.coxa,
            Joint::Femur => &self.femur,
            Joint::Tibia => &self.tibia,
        }
    }

    /// Joint values from model angles.
    #[inline(always)]
    pub fn to_joints(&self, theta: &Vector3<T>) -> Vector3<T> {
        Vector3::new(
            self.coxa.to_joint(theta.x),
            self.femur.to_joint(theta.y),
            self.tibia.to_joint(theta.z),
        )
    }

    /// Model angles from joint values.
    #[inline(always)]
    pub fn to_model(&self, q: &Vector3<T>) -> Vector3<T> {
        Vector3::new(
            self.coxa.to_model(q.x),
            self.femur.to_model(q.y),
            self.tibia.to_model(q.z),
        )
    }

    /// Joint rates (or accelerations) from model rates: each multiplied by its direction
    /// (the offset does not move).
    #[inline(always)]
    pub fn rates_to_joints(&self, theta_dot: &Vector3<T>) -> Vector3<T> {
        Vector3::new(
            self.coxa.direction * theta_dot.x,
            self.femur.direction * theta_dot.y,
            self.tibia.direction * theta_dot.z,
        )
    }
}

/// The plain description of one leg, as a user writes it. Validate it with [`Leg::new`].
///
/// With the `serde` feature, `zeros` may be left out (the identity); human-readable formats
/// (JSON, TOML) leave it out when it is the identity, so a robot without zeros saves as it
/// did before they existed, and formats that write structs as plain sequences always write it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
// Unknown fields are refused: a misspelt optional field must not be silently ignored.
#[cfg_attr(
    feature = "serde",
    serde(
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct LegSpec<T> {
    /// The heel (coxa) joint's position in the body frame B (m): `B_P_Gi` of Eq. 7.
    pub mount: [T; 3],
    /// The direction the leg points at θ1 = 0, counter-clockwise from +x (rad): ψ of [model: frames and legs](crate::model#frames-and-legs).
    /// The paper's left legs have ψ = π and its right legs ψ = 0.
    pub mount_yaw: T,
    /// The side of the body, which fixes the sign of θ1 (θ1 > 0 swings the foot forward). It
    /// must agree with `mount` and `mount_yaw` for a leg that is clearly on one side (see
    /// [`Side`]).
    pub side: Side,
    /// The link lengths.
    pub links: LinkLengths<T>,
    /// The joint limits, in joint values (see `zeros`).
    pub limits: LegLimits<T>,
    /// How each joint's value relates to the model angle ([`JointZero`]). Absent in a file, it
    /// is [`LegZeros::identity`]: joint values are model angles.
    #[cfg_attr(feature = "serde", serde(default = "LegZeros::identity"))]
    pub zeros: LegZeros<T>,
}

#[cfg(feature = "serde")]
impl<T: Real + serde::Serialize> serde::Serialize for LegSpec<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let skip = s.is_human_readable() && self.zeros.is_identity();
        let mut st = s.serialize_struct("LegSpec", if skip { 5 } else { 6 })?;
        st.serialize_field("mount", &self.mount)?;
        st.serialize_field("mount_yaw", &self.mount_yaw)?;
        st.serialize_field("side", &self.side)?;
        st.serialize_field("links", &self.links)?;
        st.serialize_field("limits", &self.limits)?;
        if skip {
            st.skip_field("zeros")?;
        } else {
            st.serialize_field("zeros", &self.zeros)?;
        }
        st.end()
    }
}

/// One validated leg. Build it with [`Leg::new`]; its kinematics live in
/// [`kinematics`](crate::kinematics).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "LegSpec<T>",
        into = "LegSpec<T>",
        bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned"
    )
)]
pub struct Leg<T: Real> {
    pub(crate) spec: LegSpec<T>,
    pub(crate) mount: Vector3<T>,
    pub(crate) sigma: T,
    pub(crate) cos_yaw: T,
    pub(crate) sin_yaw: T,
    /// l2² + l3², for the knee cosine D.
    pub(crate) ik_sum_sq: T,
    /// 1 / (2·l2·l3), for the knee cosine D.
    pub(crate) ik_inv_2l2l3: T,
}

impl<T: Real> From<Leg<T>> for LegSpec<T> {
    fn from(leg: Leg<T>) -> Self {
        leg.spec
    }
}

impl<T: Real> TryFrom<LegSpec<T>> for Leg<T> {
    type Error = Error;
    fn try_from(spec: LegSpec<T>) -> Result<Self, Error> {
        Leg::new(spec)
    }
}

impl<T: Real> Leg<T> {
    /// Validates a leg description.
    ///
    /// Rejects non-finite values, mount coordinates beyond [`MAX_LENGTH`] (5 m) from the body
    /// centre, link lengths beyond it or below [`MIN_LENGTH`] (1 mm; a coxa may be 0), a side
    /// that disagrees with where the leg is mounted and points (see [`Side`]), limit ends more
    /// than a turn from zero or `min > max`, rate limits outside 0.001 to 100 rad/s,
    /// acceleration limits outside 0.001 to 1e5 rad/s², and a mount yaw outside `[-2π, 2π]`,
    /// each with [`Error::InvalidRobot`] naming the field.
    ///
    /// # Example
    /// ```
    /// use hexapose::{Leg, LegSpec, LegLimits, JointLimits, LinkLengths, Side};
    /// let spec = LegSpec {
    ///     mount: [0.02, 0.10, 0.0],
    ///     mount_yaw: 0.0,
    ///     side: Side::Right,
    ///     links: LinkLengths { coxa: 0.06, femur: 0.07, tibia: 0.13 },
    ///     limits: LegLimits {
    ///         coxa: JointLimits::from_degrees(hexapose::DegreeLimits { min_deg: -30.0, max_deg: 30.0, max_rate_deg_s: 300.0 }),
    ///         femur: JointLimits::from_degrees(hexapose::DegreeLimits { min_deg: -90.0, max_deg: 90.0, max_rate_deg_s: 300.0 }),
    ///         tibia: JointLimits::from_degrees(hexapose::DegreeLimits { min_deg: -150.0, max_deg: 0.0, max_rate_deg_s: 300.0 }),
    ///     },
    ///     zeros: hexapose::LegZeros::identity(),
    /// };
    /// let leg = Leg::new(spec)?;
    /// assert_eq!(leg.spec().links.femur, 0.07);
    ///
    /// let mut bad = spec;
    /// bad.links.tibia = -0.1;
    /// assert!(Leg::new(bad).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(spec: LegSpec<T>) -> Result<Self, Error> {
        Self::validate(&spec, None)?;
        Ok(Self::from_valid(spec))
    }

    pub(crate) fn from_valid(spec: LegSpec<T>) -> Self {
        Leg {
            spec,
            mount: Vector3::new(spec.mount[0], spec.mount[1], spec.mount[2]),
            sigma: spec.side.sign(),
            cos_yaw: spec.mount_yaw.cos(),
            sin_yaw: spec.mount_yaw.sin(),
            ik_sum_sq: spec.links.femur * spec.links.femur + spec.links.tibia * spec.links.tibia,
            ik_inv_2l2l3: T::one() / (c::<T>(2.0) * spec.links.femur * spec.links.tibia),
        }
    }

    /// The first problem of `spec` as an [`Error::InvalidRobot`] naming `leg` (1-based). The
    /// rules live in `spec.rs`, shared with [`RobotSpec::validate_all`].
    pub(crate) fn validate(spec: &LegSpec<T>, leg: Option<usize>) -> Result<(), Error> {
        spec::first_error(spec, leg)
    }

    /// The description this leg was built from.
    pub fn spec(&self) -> &LegSpec<T> {
        &self.spec
    }

    /// The heel joint's position in the body frame, `B_P_Gi` (Eq. 7).
    pub fn mount(&self) -> &Vector3<T> {
        &self.mount
    }

    /// The side sign σ ([model: frames and legs](crate::model#frames-and-legs)): -1 on the left, +1 on the right.
    pub fn side_sign(&self) -> T {
        self.sigma
    }

    /// The link lengths.
    pub fn links(&self) -> &LinkLengths<T> {
        &self.spec.links
    }

    /// The joint limits.
    pub fn limits(&self) -> &LegLimits<T> {
        &self.spec.limits
    }
}

/// A robot with `N` three-joint legs. Legs are stored in order; leg `i` (0-based) is the paper's
/// leg `i + 1`, and errors name legs 1-based.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Robot<T: Real, const N: usize> {
    legs: [Leg<T>; N],
}

/// A six-legged robot.
pub type Hexapod<T> = Robot<T, 6>;

impl<T: Real, const N: usize> Robot<T, N> {
    /// Validates `N` leg descriptions into a robot. Errors name the leg (1-based).
    ///
    /// # Example
    /// ```
    /// let paper = hexapose::paper_prototype::<f64>();
    /// let rebuilt = hexapose::Robot::new(paper.specs())?;
    /// assert_eq!(rebuilt, paper);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(specs: [LegSpec<T>; N]) -> Result<Self, Error> {
        for (i, s) in specs.iter().enumerate() {
            Leg::validate(s, Some(i + 1))?;
        }
        Ok(Robot {
            legs: specs.map(Leg::from_valid),
        })
    }

    /// A robot from legs that are already validated.
    ///
    /// # Example
    /// ```
    /// let paper = hexapose::paper_prototype::<f64>();
    /// let same = hexapose::Robot::from_legs(*paper.legs());
    /// assert_eq!(same, paper);
    /// ```
    pub fn from_legs(legs: [Leg<T>; N]) -> Self {
        Robot { legs }
    }

    /// The legs.
    pub fn legs(&self) -> &[Leg<T>; N] {
        &self.legs
    }

    /// Leg `i` (0-based), or `None` past the last leg.
    pub fn leg(&self, i: usize) -> Option<&Leg<T>> {
        self.legs.get(i)
    }

    /// The plain descriptions of the legs.
    pub fn specs(&self) -> [LegSpec<T>; N] {
        self.legs.map(|l| l.spec)
    }

    /// The number of legs, `N`.
    pub const fn leg_count(&self) -> usize {
        N
    }

    /// The robot's reach (m): the largest distance from the body origin at which any of its
    /// feet can be, `|mount| + l1 + l2 + l3` of the farthest-reaching leg.
    pub(crate) fn reach(&self) -> T {
        self.legs.iter().fold(T::zero(), |r, leg| {
            let l = &leg.spec.links;
            r.max(leg.mount.norm() + l.coxa + l.femur + l.tibia)
        })
    }
}

/// A [`Robot`] serialises as its [`RobotSpec`] and deserialises through it: the plain form
/// `{ "legs": [ ... ] }` (any angle in radians or degrees, keys borrowed from the input or owned,
/// as `serde_json::from_reader` and `from_value` give them), then every value checked by
/// [`RobotSpec::into_robot`], whose report of every problem is the error.
#[cfg(feature = "serde")]
mod serde_impl {
    use super::*;
    use serde::{de, Deserialize, Deserializer, Serialize, Serializer};

    impl<T: Real + Serialize, const N: usize> Serialize for Robot<T, N> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            RobotSpec::from(*self).serialize(s)
        }
    }

    impl<'de, T: Real + Deserialize<'de>, const N: usize> Deserialize<'de> for Robot<T, N> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            // Every invalid value at once, with its path, not only the first.
            RobotSpec::<T, N>::deserialize(d)?
                .into_robot()
                .map_err(de::Error::custom)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_leg_and_field() {
        let mut specs = paper_prototype::<f64>().specs();
        specs[3].limits.tibia.min = 0.5;
        specs[3].limits.tibia.max = -0.5;
        match Robot::new(specs) {
            Err(Error::InvalidRobot {
                leg: Some(4),
                field: "tibia limits",
                ..
            }) => {}
            other => panic!("unexpected {other:?}"),
        }
        let mut specs = paper_prototype::<f64>().specs();
        specs[0].links.femur = f64::NAN;
        assert!(matches!(
            Robot::new(specs),
            Err(Error::InvalidRobot {
                leg: Some(1),
                field: "femur length",
                ..
            })
        ));
        let mut specs = paper_prototype::<f64>().specs();
        specs[5].limits.coxa.max_rate = 0.0;
        assert!(matches!(
            Robot::new(specs),
            Err(Error::InvalidRobot { leg: Some(6), .. })
        ));
        let mut specs = paper_prototype::<f64>().specs();
        specs[2].mount[1] = f64::INFINITY;
        assert!(Robot::new(specs).is_err());
        let mut specs = paper_prototype::<f64>().specs();
        specs[2].limits.femur.max_acceleration = Some(-1.0);
        assert!(Robot::new(specs).is_err());
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_round_trip_and_validation() {
        let paper = paper_prototype::<f64>();
        let json = serde_json::to_string(&paper).expect("serialise");
        let back: Hexapod<f64> = serde_json::from_str(&json).expect("deserialise");
        assert_eq!(back, paper);
        // Wrong leg count.
        assert!(serde_json::from_str::<Robot<f64, 4>>(&json).is_err());
        // Invalid value is rejected by the validating constructor.
        let bad = json.replacen("\"femur\":0.07", "\"femur\":-0.07", 1);
        assert_ne!(bad, json);
        let err = serde_json::from_str::<Hexapod<f64>>(&bad)
            .expect_err("negative femur must be refused")
            .to_string();
        assert!(
            err.contains("legs[0].links.femur: must be positive"),
            "{err}"
        );
        // One leg on its own.
        let leg_json = serde_json::to_string(&paper.legs()[0]).expect("leg");
        let leg: Leg<f64> = serde_json::from_str(&leg_json).expect("leg back");
        assert_eq!(leg, paper.legs()[0]);
    }
}
