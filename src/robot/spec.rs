//! Whole-robot descriptions as plain data, and validation that reports every problem at once.
//!
//! [`Robot::new`] and [`Leg::new`] stop at the first invalid field. A description written by hand
//! in a file usually has several mistakes, so [`RobotSpec::validate_all`] lists all of them, each
//! with a path into the file such as `legs[3].limits.tibia`, in a [`RobotReport`].
//!
//! Paths use the **0-based index into the `legs` list** of the file (`legs[3]` is the fourth entry,
//! the paper's leg 4), as JSON-path tools and `jq` count; [`Problem::leg_number`] gives the
//! paper's 1-based leg number that [`Error`] messages use. The part after `legs[i].` is the
//! field's name in the file: `mount[0]`, `mount_yaw`, `links.femur`, `limits.tibia`,
//! `limits.tibia.min`, `limits.tibia.max_rate`, `limits.tibia.max_acceleration`, and so on; an
//! angle given in degrees (`limits.tibia.min_deg`) is reported under its radian name, with its
//! value in radians.
//!
//! Nothing here allocates: a [`RobotReport`] keeps a copy of the description and walks the checks
//! again when it is read, so it works the same on a microcontroller. With the `serde` feature a
//! [`RobotSpec`] deserialises from any serde format without validating, so that
//! [`RobotSpec::validate_all`] can see every value; the `json` and `toml` features add
//! [`Robot::from_json_str`] and [`Robot::from_toml_str`], which first list every problem with
//! the file's shape (missing, unknown or mistyped fields, also with paths), then every invalid
//! value, then build the robot.
//!
//! [`Robot::from_json_str`]: crate::Robot::from_json_str
//! [`Robot::from_toml_str`]: crate::Robot::from_toml_str

use core::fmt;

use super::{Leg, LegSpec, Robot, Side};
use crate::error::{f64_of, Error, Joint};
use crate::scalar::{c, is_finite, Real};

#[cfg(feature = "serde")]
pub(crate) mod file_form;

/// How many checks [`RobotSpec::validate_all`] makes on each leg, so the largest number of
/// problems one leg can have: 3 mount coordinates, the mount yaw, the side, 3 link lengths and,
/// for each of the 3 joints, min, max, the range, the rate limit and the acceleration limit; and
/// for each of the 3 joints, the zero offset and the direction.
pub const CHECKS_PER_LEG: usize = 29;

/// The shortest link accepted (m): 1 mm, shorter than any real leg's link. The coxa may also be
/// exactly 0 (the femur on the heel axis). A femur of 5e-324 m is refused.
pub const MIN_LENGTH: f64 = 1e-3;

/// The longest link and the farthest mount coordinate from the body centre accepted (m): 5 m,
/// beyond any legged robot. Lengths are metres, so a length in millimetres (a femur of 70 for
/// 7 cm) is refused, with a message that asks whether it is. It also keeps every kinematic
/// product far from `f32`'s range (links of 3.4e38 m once overflowed the forward kinematics).
pub const MAX_LENGTH: f64 = 5.0;

/// How far off the centre line (m) a heel must be before its side is checked against the
/// direction it is mounted in.
const CENTRE_LINE: f64 = 1e-3;

/// A leg points out to a side when its mount yaw is within 60° of straight out to it
/// (`|cos ψ| ≥ 0.5`); a leg pointing more nearly fore or aft may have either side.
const SIDEWAYS_COS: f64 = 0.5;

const MOUNT_TOO_FAR: &str = "is farther than 5 m from the body centre, which no leg's heel is: \
     is it in millimetres? lengths are in metres";
const LINK_TOO_LONG: &str =
    "is longer than 5 m, which no leg's link is: is it in millimetres? lengths are in metres";
const LINK_TOO_SHORT: &str = "is shorter than 1 mm, which no leg's link is; lengths are in metres";
const COXA_TOO_SHORT: &str = "is shorter than 1 mm but not 0, which no leg's link is (0 puts the \
     femur on the heel axis); lengths are in metres";
const RIGHT_ON_THE_LEFT: &str = "is `right`, but the heel is left of the centre line (x < 0) \
     and the leg points left (the value is its mount yaw, rad), so θ1 > 0 would swing the foot \
     backward: set `side` to `left` (or correct `mount` and `mount_yaw`)";
const LEFT_ON_THE_RIGHT: &str = "is `left`, but the heel is right of the centre line (x > 0) \
     and the leg points right (the value is its mount yaw, rad), so θ1 > 0 would swing the foot \
     backward: set `side` to `right` (or correct `mount` and `mount_yaw`)";

/// The slowest and fastest joint rate limits accepted (rad/s): 0.001 rad/s (0.06°/s) and
/// 100 rad/s (about 955 rpm), beyond what any leg joint turns, so a rate in °/s is refused.
pub(crate) const MIN_RATE: f64 = 1e-3;
pub(crate) const MAX_RATE: f64 = 100.0;
/// The lowest and highest joint acceleration limits accepted (rad/s²).
const MIN_ACCELERATION: f64 = 1e-3;
const MAX_ACCELERATION: f64 = 1e5;

const MIN_BEYOND_A_TURN: &str = "min is more than a full turn (2π rad) from zero: is it in \
     degrees? angles are in radians; write `min_deg` for degrees";
const MAX_BEYOND_A_TURN: &str = "max is more than a full turn (2π rad) from zero: is it in \
     degrees? angles are in radians; write `max_deg` for degrees";
const RATE_TOO_SLOW: &str = "rate limit is below 0.001 rad/s (0.06°/s), slower than any joint \
     moves; rates are in rad/s";
const RATE_TOO_FAST: &str = "rate limit is above 100 rad/s, faster than any leg joint turns: is \
     it in °/s? rates are in rad/s; write `max_rate_deg_s` for degrees";
const ACCELERATION_TOO_LOW: &str = "acceleration limit is below 0.001 rad/s², which no joint is \
     limited to; accelerations are in rad/s²";
const ACCELERATION_TOO_HIGH: &str = "acceleration limit is above 1e5 rad/s², more than any leg \
     joint reaches: is it in °/s²? accelerations are in rad/s²; write `max_acceleration_deg_s2` \
     for degrees";

/// `true` for a joint limit end that is finite and within a full turn of zero.
fn in_a_turn<T: Real>(x: T) -> bool {
    is_finite(x) && x.abs() <= T::two_pi()
}

/// One check's finding: where, the older [`Error::InvalidRobot`] field name, why, and the value.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Finding {
    path: &'static str,
    field: &'static str,
    reason: &'static str,
    value: f64,
}

const MOUNT_PATHS: [&str; 3] = ["mount[0]", "mount[1]", "mount[2]"];
const MOUNT_FIELDS: [&str; 3] = ["mount x", "mount y", "mount z"];
const LINK_PATHS: [&str; 3] = ["links.coxa", "links.femur", "links.tibia"];
const LINK_FIELDS: [&str; 3] = ["coxa length", "femur length", "tibia length"];
const LIMIT_FIELDS: [&str; 3] = ["coxa limits", "femur limits", "tibia limits"];
const LIMIT_PATHS: [&str; 3] = ["limits.coxa", "limits.femur", "limits.tibia"];
const MIN_PATHS: [&str; 3] = ["limits.coxa.min", "limits.femur.min", "limits.tibia.min"];
const MAX_PATHS: [&str; 3] = ["limits.coxa.max", "limits.femur.max", "limits.tibia.max"];
const RATE_PATHS: [&str; 3] = [
    "limits.coxa.max_rate",
    "limits.femur.max_rate",
    "limits.tibia.max_rate",
];
const OFFSET_PATHS: [&str; 3] = [
    "zeros.coxa.offset",
    "zeros.femur.offset",
    "zeros.tibia.offset",
];
const DIRECTION_PATHS: [&str; 3] = [
    "zeros.coxa.direction",
    "zeros.femur.direction",
    "zeros.tibia.direction",
];
const OFFSET_FIELDS: [&str; 3] = ["coxa zero offset", "femur zero offset", "tibia zero offset"];
const DIRECTION_FIELDS: [&str; 3] = ["coxa direction", "femur direction", "tibia direction"];
const OFFSET_NOT_FINITE: &str = "zero offset must be finite (rad)";
const OFFSET_BEYOND_A_TURN: &str = "zero offset is more than a full turn (2π rad) from zero: is \
     it in degrees? angles are in radians; write `offset_deg` for degrees";
const DIRECTION_NOT_A_SIGN: &str = "direction must be exactly 1 (the joint turns as the model \
     angle does) or -1 (the other way)";
const ACC_PATHS: [&str; 3] = [
    "limits.coxa.max_acceleration",
    "limits.femur.max_acceleration",
    "limits.tibia.max_acceleration",
];

/// The side a leg's heel and mount yaw clearly put it on: its heel more than [`CENTRE_LINE`]
/// off the centre line and the leg pointing out to the same side ([`SIDEWAYS_COS`]); `None`
/// for a leg on the centre line, pointing fore or aft, or mounted on one side and pointing to
/// the other.
fn mounted_side<T: Real>(spec: &LegSpec<T>) -> Option<Side> {
    let x = spec.mount[0];
    let out = spec.mount_yaw.cos();
    if !is_finite(x) || !is_finite(out) {
        None
    } else if x < -c::<T>(CENTRE_LINE) && out <= -c::<T>(SIDEWAYS_COS) {
        Some(Side::Left)
    } else if x > c::<T>(CENTRE_LINE) && out >= c::<T>(SIDEWAYS_COS) {
        Some(Side::Right)
    } else {
        None
    }
}

/// Check number `k` (0-based, below [`CHECKS_PER_LEG`]) of a leg description; `None` when it
/// passes. This is the one definition of a valid leg: [`Leg::new`] reports the first finding,
/// [`RobotSpec::validate_all`] all of them. The checks follow the order of the fields in a
/// file: mount, mount yaw, side, links, limits, zeros.
fn check<T: Real>(spec: &LegSpec<T>, k: usize) -> Option<Finding> {
    let found = |path, field, reason, value: T| {
        Some(Finding {
            path,
            field,
            reason,
            value: f64_of(value),
        })
    };
    match k {
        0..=2 => {
            let m = spec.mount[k];
            if !is_finite(m) {
                found(MOUNT_PATHS[k], MOUNT_FIELDS[k], "is not finite", m)
            } else if m.abs() > c(MAX_LENGTH) {
                found(MOUNT_PATHS[k], MOUNT_FIELDS[k], MOUNT_TOO_FAR, m)
            } else {
                None
            }
        }
        3 => {
            let y = spec.mount_yaw;
            if is_finite(y) && y.abs() <= T::two_pi() {
                None
            } else {
                found(
                    "mount_yaw",
                    "mount yaw",
                    "must be finite and within [-2π, 2π]",
                    y,
                )
            }
        }
        4 => match (mounted_side(spec), spec.side) {
            (Some(Side::Left), Side::Right) => {
                found("side", "side", RIGHT_ON_THE_LEFT, spec.mount_yaw)
            }
            (Some(Side::Right), Side::Left) => {
                found("side", "side", LEFT_ON_THE_RIGHT, spec.mount_yaw)
            }
            _ => None,
        },
        5..=7 => {
            let i = k - 5;
            let l = [spec.links.coxa, spec.links.femur, spec.links.tibia][i];
            if !is_finite(l) {
                found(LINK_PATHS[i], LINK_FIELDS[i], "is not finite", l)
            } else if l > c(MAX_LENGTH) {
                found(LINK_PATHS[i], LINK_FIELDS[i], LINK_TOO_LONG, l)
            } else if i == 0 && l < T::zero() {
                found(LINK_PATHS[i], LINK_FIELDS[i], "must not be negative", l)
            } else if i == 0 && l > T::zero() && l < c(MIN_LENGTH) {
                // A zero coxa length is a real design (the femur on the heel axis).
                found(LINK_PATHS[i], LINK_FIELDS[i], COXA_TOO_SHORT, l)
            } else if i > 0 && l <= T::zero() {
                // Femur and tibia must be positive for the knee triangle to exist.
                found(LINK_PATHS[i], LINK_FIELDS[i], "must be positive", l)
            } else if i > 0 && l < c(MIN_LENGTH) {
                found(LINK_PATHS[i], LINK_FIELDS[i], LINK_TOO_SHORT, l)
            } else {
                None
            }
        }
        8..=22 => {
            let j = (k - 8) / 5;
            let joint = Joint::from_index(j)?;
            let lim = spec.limits.get(joint);
            match (k - 8) % 5 {
                0 if !is_finite(lim.min) => {
                    found(MIN_PATHS[j], LIMIT_FIELDS[j], "min must be finite", lim.min)
                }
                0 if lim.min.abs() > T::two_pi() => {
                    found(MIN_PATHS[j], LIMIT_FIELDS[j], MIN_BEYOND_A_TURN, lim.min)
                }
                1 if !is_finite(lim.max) => {
                    found(MAX_PATHS[j], LIMIT_FIELDS[j], "max must be finite", lim.max)
                }
                1 if lim.max.abs() > T::two_pi() => {
                    found(MAX_PATHS[j], LIMIT_FIELDS[j], MAX_BEYOND_A_TURN, lim.max)
                }
                // Judged when both ends are valid, so within a turn of zero: they span at most
                // two turns.
                2 if in_a_turn(lim.min) && in_a_turn(lim.max) && lim.min > lim.max => found(
                    LIMIT_PATHS[j],
                    LIMIT_FIELDS[j],
                    "min must not exceed max",
                    lim.min,
                ),
                3 if !(is_finite(lim.max_rate) && lim.max_rate > T::zero()) => found(
                    RATE_PATHS[j],
                    LIMIT_FIELDS[j],
                    "rate limit must be positive and finite",
                    lim.max_rate,
                ),
                3 if lim.max_rate < c(MIN_RATE) => {
                    found(RATE_PATHS[j], LIMIT_FIELDS[j], RATE_TOO_SLOW, lim.max_rate)
                }
                3 if lim.max_rate > c(MAX_RATE) => {
                    found(RATE_PATHS[j], LIMIT_FIELDS[j], RATE_TOO_FAST, lim.max_rate)
                }
                4 => match lim.max_acceleration {
                    Some(a) if !(is_finite(a) && a > T::zero()) => found(
                        ACC_PATHS[j],
                        LIMIT_FIELDS[j],
                        "acceleration limit must be positive and finite",
                        a,
                    ),
                    Some(a) if a < c(MIN_ACCELERATION) => {
                        found(ACC_PATHS[j], LIMIT_FIELDS[j], ACCELERATION_TOO_LOW, a)
                    }
                    Some(a) if a > c(MAX_ACCELERATION) => {
                        found(ACC_PATHS[j], LIMIT_FIELDS[j], ACCELERATION_TOO_HIGH, a)
                    }
                    _ => None,
                },
                _ => None,
            }
        }
        23..=28 => {
            let j = (k - 23) / 2;
            let joint = Joint::from_index(j)?;
            let zero = spec.zeros.get(joint);
            if (k - 23).is_multiple_of(2) {
                let o = zero.offset;
                if !is_finite(o) {
                    found(OFFSET_PATHS[j], OFFSET_FIELDS[j], OFFSET_NOT_FINITE, o)
                } else if o.abs() > T::two_pi() {
                    found(OFFSET_PATHS[j], OFFSET_FIELDS[j], OFFSET_BEYOND_A_TURN, o)
                } else {
                    None
                }
            } else {
                let d = zero.direction;
                if d == T::one() || d == -T::one() {
                    None
                } else {
                    found(
                        DIRECTION_PATHS[j],
                        DIRECTION_FIELDS[j],
                        DIRECTION_NOT_A_SIGN,
                        d,
                    )
                }
            }
        }
        _ => None,
    }
}

/// The first problem of a leg description as an [`Error::InvalidRobot`], for [`Leg::new`].
pub(super) fn first_error<T: Real>(spec: &LegSpec<T>, leg: Option<usize>) -> Result<(), Error> {
    match (0..CHECKS_PER_LEG).find_map(|k| check(spec, k)) {
        None => Ok(()),
        Some(f) => Err(Error::InvalidRobot {
            leg,
            field: f.field,
            reason: f.reason,
            value: f.value,
        }),
    }
}

/// Where a [`Problem`] is: the index into the description's `legs` list and the field's path
/// inside that leg. It prints as `legs[3].limits.tibia`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ProblemPath {
    /// The 0-based index into `legs` (the paper's leg `leg + 1`).
    pub leg: usize,
    /// The field inside the leg, as written in the file: `links.femur`, `limits.tibia.min`, ...
    pub field: &'static str,
}

impl fmt::Display for ProblemPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "legs[{}].{}", self.leg, self.field)
    }
}

/// One invalid value in a robot description. It prints as
/// `legs[3].limits.tibia: min must not exceed max (got 0.5)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Problem {
    leg: usize,
    finding: Finding,
}

impl Problem {
    /// Where the value is.
    pub fn path(&self) -> ProblemPath {
        ProblemPath {
            leg: self.leg,
            field: self.finding.path,
        }
    }

    /// Why it is invalid, for example `"min must not exceed max"`.
    pub fn reason(&self) -> &'static str {
        self.finding.reason
    }

    /// The offending value (as `f64`; NaN and infinities are kept).
    pub fn value(&self) -> f64 {
        self.finding.value
    }

    /// The 0-based index into `legs`.
    pub fn leg_index(&self) -> usize {
        self.leg
    }

    /// The paper's 1-based leg number, as [`Error`] messages use it.
    pub fn leg_number(&self) -> usize {
        self.leg + 1
    }

    /// The same problem as the [`Error::InvalidRobot`] that [`Robot::new`] would return for it
    /// (1-based leg, the older field names such as `"tibia limits"`).
    pub fn to_error(&self) -> Error {
        Error::InvalidRobot {
            leg: Some(self.leg + 1),
            field: self.finding.field,
            reason: self.finding.reason,
            value: self.finding.value,
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // As `Error` prints a value: `5e-324` and `1e300` in exponent form, not hundreds of
        // digits.
        write!(
            f,
            "{}: {} (got {})",
            self.path(),
            self.finding.reason,
            crate::error::Short(self.finding.value)
        )
    }
}

/// A robot description as plain data: the form a file holds. Validate it with
/// [`RobotSpec::validate_all`] (every problem) or turn it into a [`Robot`] with
/// [`RobotSpec::into_robot`].
///
/// With the `serde` feature it (de)serialises as `{ "legs": [ ... ] }`, exactly `N` legs, each a
/// [`LegSpec`]; unknown fields are refused, so a misspelt optional field such as
/// `max_acceleration` is not silently ignored. Deserialising does **not** validate the values.
///
/// Lengths are metres. When deserialising, any angle may be given in degrees instead of
/// radians, under its name with the unit added: `mount_yaw_deg`, and per joint `min_deg`,
/// `max_deg`, `max_rate_deg_s` (°/s) and `max_acceleration_deg_s2` (°/s²). Each angle must be
/// given exactly once, in one form or the other. A degree value `x` is read as `f64` and becomes
/// `x.to_radians()`, converted to `T`. This works in any serde format and without `std`;
/// serialising always writes radians. Values in a [`RobotReport`] are in radians, whichever form
/// the file used.
///
/// # Example
/// ```
/// use hexapose::{paper_prototype, RobotSpec};
/// let mut spec = RobotSpec::from(paper_prototype::<f64>());
/// spec.legs[3].limits.tibia.min = 0.5; // above its max of 0
/// spec.legs[3].links.femur = -0.07;
/// spec.legs[5].limits.coxa.max_rate = f64::NAN;
/// let report = spec.validate_all();
/// assert_eq!(report.len(), 3);
/// let paths: Vec<String> = report.problems().map(|p| p.path().to_string()).collect();
/// assert_eq!(
///     paths,
///     ["legs[3].links.femur", "legs[3].limits.tibia", "legs[5].limits.coxa.max_rate"]
/// );
/// assert!(spec.into_robot().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct RobotSpec<T, const N: usize> {
    /// The legs, in the paper's order: `legs[0]` is leg 1 (front-left).
    #[cfg_attr(
        feature = "serde",
        serde(
            serialize_with = "crate::serde_array::serialize",
            deserialize_with = "file_form::legs"
        )
    )]
    pub legs: [LegSpec<T>; N],
}

impl<T: Real, const N: usize> RobotSpec<T, N> {
    /// A description from `N` leg descriptions.
    pub fn new(legs: [LegSpec<T>; N]) -> Self {
        RobotSpec { legs }
    }

    /// Checks every field of every leg and reports all the problems (an empty report when the
    /// description is valid). The rules are those of [`Leg::new`]: finite values, mount
    /// coordinates within [`MAX_LENGTH`] (5 m) of the body centre, link lengths from
    /// [`MIN_LENGTH`] (1 mm; a coxa may also be 0) to [`MAX_LENGTH`], a side that agrees with
    /// where the leg is mounted and points ([`Side`](super::Side)), limit ends within a turn of
    /// zero (`[-2π, 2π]`) with `min ≤ max`, rate limits from 0.001 to 100 rad/s, acceleration
    /// limits from 0.001 to 1e5 rad/s², a mount yaw within `[-2π, 2π]`.
    pub fn validate_all(&self) -> RobotReport<T, N> {
        let count = self
            .legs
            .iter()
            .map(|s| {
                (0..CHECKS_PER_LEG)
                    .filter(|&k| check(s, k).is_some())
                    .count()
            })
            .sum();
        RobotReport {
            legs: self.legs,
            count,
        }
    }

    /// The validated robot, or the report of every problem.
    ///
    /// # Errors
    /// The [`RobotReport`] when any value is invalid.
    pub fn into_robot(self) -> Result<Robot<T, N>, RobotReport<T, N>> {
        let report = self.validate_all();
        if report.is_empty() {
            Ok(Robot {
                legs: self.legs.map(Leg::from_valid),
            })
        } else {
            Err(report)
        }
    }
}

impl<T: Real, const N: usize> From<Robot<T, N>> for RobotSpec<T, N> {
    fn from(robot: Robot<T, N>) -> Self {
        RobotSpec {
            legs: robot.specs(),
        }
    }
}

impl<T: Real, const N: usize> TryFrom<RobotSpec<T, N>> for Robot<T, N> {
    type Error = RobotReport<T, N>;
    fn try_from(spec: RobotSpec<T, N>) -> Result<Self, RobotReport<T, N>> {
        spec.into_robot()
    }
}

/// Every problem of a robot description, from [`RobotSpec::validate_all`].
///
/// It holds a copy of the description (no allocation) and lists the problems leg by leg, in the
/// order of the fields. It prints as a count followed by one problem per line, and it is an
/// [`Error`](core::error::Error), so `?` works with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotReport<T, const N: usize> {
    legs: [LegSpec<T>; N],
    count: usize,
}

impl<T: Real, const N: usize> RobotReport<T, N> {
    /// `true` when the description is valid.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// How many problems there are.
    pub fn len(&self) -> usize {
        self.count
    }

    /// The problems, leg by leg and field by field.
    pub fn problems(&self) -> Problems<'_, T, N> {
        Problems {
            legs: &self.legs,
            leg: 0,
            k: 0,
        }
    }

    /// The first problem, the one [`Robot::new`] reports.
    pub fn first(&self) -> Option<Problem> {
        self.problems().next()
    }
}

impl<T: Real, const N: usize> fmt::Display for RobotReport<T, N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.count {
            0 => return f.write_str("the robot description is valid"),
            1 => f.write_str("1 problem in the robot description:")?,
            n => write!(f, "{n} problems in the robot description:")?,
        }
        for p in self.problems() {
            write!(f, "\n  {p}")?;
        }
        Ok(())
    }
}

impl<T: Real, const N: usize> core::error::Error for RobotReport<T, N> {}

/// An iterator over the problems of a [`RobotReport`]; see [`RobotReport::problems`].
#[derive(Clone, Debug)]
pub struct Problems<'a, T, const N: usize> {
    legs: &'a [LegSpec<T>; N],
    leg: usize,
    k: usize,
}

impl<T: Real, const N: usize> Iterator for Problems<'_, T, N> {
    type Item = Problem;

    fn next(&mut self) -> Option<Problem> {
        while let Some(spec) = self.legs.get(self.leg) {
            while self.k < CHECKS_PER_LEG {
                let k = self.k;
                self.k += 1;
                if let Some(finding) = check(spec, k) {
                    return Some(Problem {
                        leg: self.leg,
                        finding,
                    });
                }
            }
            self.leg += 1;
            self.k = 0;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{corner_hexapod, paper_prototype, quadruped};
    use std::string::ToString;
    use std::vec::Vec;

    #[test]
    fn zeros_are_validated_with_paths() {
        let mut spec = RobotSpec::from(paper_prototype::<f64>());
        spec.legs[1].zeros.coxa.offset = f64::NAN;
        spec.legs[1].zeros.femur.offset = 7.0;
        spec.legs[4].zeros.tibia.direction = 0.5;
        spec.legs[5].zeros.coxa.direction = -1.0;
        spec.legs[5].zeros.coxa.offset = -6.0;
        let report = spec.validate_all();
        let got: Vec<_> = report.problems().map(|p| p.to_string()).collect();
        assert_eq!(got.len(), 3, "{got:?}");
        assert!(got[0].starts_with("legs[1].zeros.coxa.offset: zero offset must be finite"));
        assert!(
            got[1].starts_with("legs[1].zeros.femur.offset: zero offset is more than a full turn")
        );
        assert!(got[2].starts_with("legs[4].zeros.tibia.direction: direction must be exactly 1"));
        assert!(got[2].ends_with("(got 0.5)"), "{}", got[2]);
        let err = Leg::new(spec.legs[4]).expect_err("direction 0.5");
        assert!(err.to_string().contains("tibia direction"), "{err}");
    }

    #[test]
    fn presets_have_no_problems() {
        assert!(RobotSpec::from(paper_prototype::<f64>())
            .validate_all()
            .is_empty());
        assert!(RobotSpec::from(corner_hexapod::<f32>())
            .validate_all()
            .is_empty());
        assert!(RobotSpec::from(quadruped::<f64>())
            .validate_all()
            .is_empty());
    }

    #[test]
    fn every_check_can_fire_at_once() {
        let mut spec = RobotSpec::from(paper_prototype::<f64>());
        let leg = &mut spec.legs[2];
        leg.mount = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        leg.mount_yaw = 7.0;
        leg.links.coxa = -0.01;
        leg.links.femur = 0.0;
        leg.links.tibia = f64::NAN;
        leg.limits.coxa.min = f64::NAN;
        leg.limits.coxa.max = f64::INFINITY;
        leg.limits.coxa.max_rate = 0.0;
        leg.limits.coxa.max_acceleration = Some(-1.0);
        leg.limits.femur.min = 2.0;
        leg.limits.femur.max_rate = f64::INFINITY;
        leg.limits.femur.max_acceleration = Some(f64::NAN);
        leg.limits.tibia.min = -20.0;
        leg.limits.tibia.max_rate = -3.0;
        leg.limits.tibia.max_acceleration = Some(0.0);
        leg.zeros.coxa.offset = f64::NAN;
        leg.zeros.coxa.direction = 0.0;
        leg.zeros.femur.offset = -7.0;
        leg.zeros.femur.direction = f64::NAN;
        leg.zeros.tibia.offset = f64::INFINITY;
        leg.zeros.tibia.direction = -2.0;
        let report = spec.validate_all();
        // Of the 29 checks, the side passes (it is not judged with a mount that is not
        // finite), the femur's ends and the tibia's max pass, and neither the coxa's range nor
        // the tibia's is judged with an end that is invalid: 23 findings.
        assert_eq!(report.len(), CHECKS_PER_LEG - 6);
        let lines: Vec<_> = report.problems().map(|p| p.to_string()).collect();
        assert_eq!(lines.len(), report.len());
        assert!(lines.iter().all(|l| l.starts_with("legs[2].")), "{lines:?}");
        assert!(lines.contains(&"legs[2].limits.femur: min must not exceed max (got 2)".into()));
        assert!(lines.contains(
            &"legs[2].limits.tibia.min: min is more than a full turn (2π rad) from zero: is it in \
              degrees? angles are in radians; write `min_deg` for degrees (got -20)"
                .into()
        ));
        assert!(report.to_string().starts_with("23 problems"));
    }

    #[test]
    fn first_problem_is_what_robot_new_reports() {
        let mut specs = paper_prototype::<f64>().specs();
        specs[4].limits.tibia.max = -3.0;
        specs[4].links.femur = -1.0;
        specs[1].mount_yaw = 9.0;
        let report = RobotSpec::new(specs).validate_all();
        assert_eq!(report.len(), 3);
        let first = report.first().expect("a problem");
        assert_eq!(first.leg_number(), 2);
        assert_eq!(first.path().to_string(), "legs[1].mount_yaw");
        assert_eq!(Robot::new(specs), Err(first.to_error()));
    }
}
