//! The crate's one error type.
//!
//! Every fallible function returns [`Error`]. Each variant says *what* went wrong and *where*
//! (which leg, which joint, which parameter, which instant), with the offending value and the
//! bound it broke. Values are stored as `f64` whatever the scalar type of the computation, so the
//! error type is the same for `f32` and `f64` code.

use core::fmt;

use crate::hal::Device;

mod why;

pub use why::{Blocked, BlockedLegs, Cause, LegSet};

/// One joint of a three-joint leg.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Joint {
    /// θ1, the heel (coxa) joint: yaw of the leg about the body's z axis.
    Coxa,
    /// θ2, the hip (femur) joint: lifts the femur.
    Femur,
    /// θ3, the knee (tibia) joint: `θ3 ≤ 0` on the knee-down branch.
    Tibia,
}

impl Joint {
    /// All three joints, in the order θ1, θ2, θ3.
    pub const ALL: [Joint; 3] = [Joint::Coxa, Joint::Femur, Joint::Tibia];

    /// The joint's index in a joint vector: 0, 1 or 2.
    pub const fn index(self) -> usize {
        match self {
            Joint::Coxa => 0,
            Joint::Femur => 1,
            Joint::Tibia => 2,
        }
    }

    /// The joint with index 0, 1 or 2; `None` for any other index.
    pub const fn from_index(index: usize) -> Option<Joint> {
        match index {
            0 => Some(Joint::Coxa),
            1 => Some(Joint::Femur),
            2 => Some(Joint::Tibia),
            _ => None,
        }
    }

    /// The lower-case name used in messages and file paths: `coxa`, `femur`, `tibia`.
    pub const fn name(self) -> &'static str {
        match self {
            Joint::Coxa => "coxa",
            Joint::Femur => "femur",
            Joint::Tibia => "tibia",
        }
    }
}

impl fmt::Display for Joint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Which kind of joint limit was broken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LimitKind {
    /// The joint angle (rad).
    Angle,
    /// The joint rate (rad/s).
    Rate,
    /// The joint acceleration (rad/s²).
    Acceleration,
}

impl LimitKind {
    /// The unit its values are printed in: `°`, `°/s` or `°/s²` (they are stored in radians).
    pub const fn unit(self) -> &'static str {
        match self {
            LimitKind::Angle => "°",
            LimitKind::Rate => "°/s",
            LimitKind::Acceleration => "°/s²",
        }
    }
}

impl fmt::Display for LimitKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LimitKind::Angle => "angle",
            LimitKind::Rate => "rate",
            LimitKind::Acceleration => "acceleration",
        })
    }
}

/// The kind of a hardware driver failure, as reported by a `hal` driver implementation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum DriverFault {
    /// The bus or link did not answer or answered garbage.
    Communication,
    /// The device answered but refused or could not perform the request.
    Device,
    /// The device took too long.
    Timeout,
    /// Anything else.
    Other,
    /// The driver refused the command before anything reached the bus (a joint target outside
    /// the servo's calibrated range, say); the driver's own error names the leg and joint.
    Refused,
}

impl fmt::Display for DriverFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DriverFault::Communication => "communication failure",
            DriverFault::Device => "device failure",
            DriverFault::Timeout => "timeout",
            DriverFault::Other => "driver failure",
            DriverFault::Refused => {
                "command refused before it reached the bus (outside a servo's calibrated range)"
            }
        })
    }
}

/// Everything that can go wrong in `hexapose`.
///
/// Legs are numbered from 1, as in the paper (leg 1 front-left, leg 2 front-right, ...); a `leg`
/// field of `None` means the error is not tied to one leg. Angles are in radians, lengths in
/// metres and times in seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// An input was NaN or infinite.
    NonFinite {
        /// What the value was (for example `"target attitude"`).
        what: &'static str,
        /// The leg it belongs to, if any.
        leg: Option<usize>,
    },
    /// A foot target lies outside the leg's workspace (`|D| > 1` in the inverse kinematics).
    OutOfReach {
        /// The leg (1-based), if known.
        leg: Option<usize>,
        /// The distance from the femur joint to the target (m).
        distance: f64,
        /// The shortest distance the femur and tibia can span (m).
        min: f64,
        /// The longest distance the femur and tibia can span (m).
        max: f64,
    },
    /// A joint angle, rate or acceleration is outside its limit.
    JointLimit {
        /// The leg (1-based), if known.
        leg: Option<usize>,
        /// The joint.
        joint: Joint,
        /// Angle, rate or acceleration.
        kind: LimitKind,
        /// The offending value.
        value: f64,
        /// The bound it broke (the nearer one for an angle; the magnitude limit otherwise).
        bound: f64,
        /// The time in the plan at which it happens, when there is one.
        time: Option<f64>,
    },
    /// The leg Jacobian is singular: the knee is straight (`θ3 = 0`) or the foot is on the coxa
    /// axis (`r = 0`), so the joint rates for a foot velocity are not defined.
    Singular {
        /// The leg (1-based), if known.
        leg: Option<usize>,
        /// The singular quantity: `sin θ3` for the knee, `r` (m) for the coxa axis.
        value: f64,
        /// What is singular: `"straight knee"` or `"foot on the coxa axis"`.
        reason: &'static str,
    },
    /// A joint would turn half a turn or more from the angle it was measured at. A plan keeps
    /// every leg on the inverse-kinematics branch it stands in, with each angle within half a
    /// turn of its measured value, so that no command ever jumps by a turn; a motion that needs
    /// more is refused. Split it into smaller adjustments.
    HalfTurn {
        /// The leg (1-based), if known.
        leg: Option<usize>,
        /// The joint.
        joint: Joint,
        /// The angle it was measured at (rad).
        measured: f64,
        /// The last angle of the plan before the wrap (rad).
        reached: f64,
    },
    /// A robot description field is invalid.
    InvalidRobot {
        /// The leg (1-based), if the field belongs to a leg.
        leg: Option<usize>,
        /// The field, for example `"femur length"` or `"tibia limits"`.
        field: &'static str,
        /// Why it is invalid.
        reason: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A motion-profile or planner parameter is invalid (NaN, non-positive, out of range).
    InvalidParameter {
        /// The parameter, for example `"jerk A"`.
        name: &'static str,
        /// Why it is invalid.
        reason: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The geometry is degenerate: collinear support feet, a zero-length normal, and so on.
    Degenerate {
        /// What is degenerate.
        what: &'static str,
    },
    /// Fewer legs can support the body than a stable stance needs.
    TooFewSupportLegs {
        /// How many support legs there are.
        count: usize,
        /// How many are needed.
        required: usize,
        /// Why grounded legs could not support, where the planner judged them (empty where the
        /// count has no judgement behind it, such as too few points for a plane).
        blocked: BlockedLegs,
    },
    /// The centre of pressure comes closer to the support polygon's edge than the threshold.
    /// At `time` 0 the measured stance itself is not stable enough.
    Unstable {
        /// When it happens (s).
        time: f64,
        /// The signed stability margin there (m); negative when outside the polygon.
        margin: f64,
        /// The required threshold (m).
        threshold: f64,
        /// The legs whose feet span the support polygon.
        support: LegSet,
    },
    /// The body would accelerate away from the ground faster than gravity holds it there: the
    /// support feet's normal force falls to zero (they would lift off, and no margin means
    /// anything), or cannot be proven to stay above zero, near `time`.
    LiftOff {
        /// When it happens (s).
        time: f64,
        /// The force the support feet press on the ground with there (N; positive while they
        /// press), along the plane's normal.
        normal_force: f64,
    },
    /// A foot in the air would come down to the ground (or within the configured clearance of
    /// it) somewhere on the path: the leg holds its joints, and the body's turn carries the foot.
    GroundContact {
        /// The leg (1-based).
        leg: usize,
        /// The foot's height above the ground plane there (m).
        height: f64,
        /// The clearance required (m).
        clearance: f64,
        /// Where on the path, s ∈ [0, 1].
        at_s: f64,
    },
    /// A grounded foot is not on the ground plane the caller gave: the plane and the measured
    /// feet disagree by more than the configured tolerance.
    OffGround {
        /// The leg (1-based).
        leg: usize,
        /// The foot's signed distance from the plane, along its normal (m).
        distance: f64,
        /// The tolerance allowed (m).
        tolerance: f64,
    },
    /// No reachable, in-limit foothold exists on the ground plane for a follower leg.
    NoFoothold {
        /// The follower leg (1-based).
        leg: usize,
    },
    /// The body cannot be shifted so that a leg can be lifted with the margin asked for.
    NoStableShift {
        /// The leg to lift (1-based).
        leg: usize,
        /// The best static margin without that leg that the shift reaches (m).
        margin: f64,
        /// The margin asked for (m).
        required: f64,
        /// `true` when the joint limits (or reach) of the grounded legs stop the shift short
        /// of the other feet's best point; `false` when even that point gives too little.
        limited: bool,
    },
    /// A sensor reading is older than allowed, or its timestamp went backwards.
    StaleSensor {
        /// The reading's age (s); negative when the timestamp went backwards.
        age: f64,
        /// The largest age allowed (s).
        max_age: f64,
    },
    /// A hardware driver failed.
    Driver {
        /// Which hal device failed.
        device: Device,
        /// The driver's own classification of the failure.
        fault: DriverFault,
    },
    /// A setting lies outside the range that what uses it can handle (a simulator setting the
    /// integrator cannot step, for example).
    OutOfRange {
        /// The setting, for example `"compliance frequency"`.
        name: &'static str,
        /// The value given, in `unit`.
        value: f64,
        /// The lower end of the range, in `unit`.
        min: f64,
        /// The upper end of the range, in `unit`.
        max: f64,
        /// The unit of the value and the range, for example `"Hz"`.
        unit: &'static str,
        /// Where the range comes from and what to do.
        hint: &'static str,
    },
    /// A servo calibration value is invalid (see [`drivers`](crate::drivers)).
    InvalidCalibration {
        /// The leg (1-based).
        leg: usize,
        /// The joint.
        joint: Joint,
        /// The field, for example `"us_per_rad"`.
        field: &'static str,
        /// Why it is invalid, with what to do.
        reason: &'static str,
        /// The offending value, in the field's unit.
        value: f64,
    },
    /// A joint target would need a servo command outside the range the servo's calibration
    /// accepts; the driver refused it before anything reached the bus (it is never clipped).
    CommandOutOfRange {
        /// The leg (1-based).
        leg: usize,
        /// The joint.
        joint: Joint,
        /// The joint target (rad).
        angle: f64,
        /// The command it needs, in `unit`.
        command: f64,
        /// The lowest command the servo accepts, in `unit`.
        min: f64,
        /// The highest command the servo accepts, in `unit`.
        max: f64,
        /// The command's unit: `"µs"` for a pulse width, `"ticks"` for a Dynamixel position.
        unit: &'static str,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::NonFinite { what, leg } => {
                write!(f, "{}{what} is not finite (NaN or infinite)", LegTag(leg))
            }
            Error::OutOfReach {
                leg,
                distance,
                min,
                max,
            } => write!(
                f,
                "{}target out of reach: the femur-to-foot distance {} is outside the leg's span \
                 [{}, {}]",
                LegTag(leg),
                Metres(distance),
                Metres(min),
                Metres(max)
            ),
            Error::JointLimit {
                leg,
                joint,
                kind,
                value,
                bound,
                time,
            } => {
                let (v, b) = (Degrees(value, kind.unit()), Degrees(bound, kind.unit()));
                match kind {
                    LimitKind::Angle => {
                        write!(f, "{}{joint} {v} is past its limit {b}", LegTag(leg))?
                    }
                    _ => write!(f, "{}{joint} {kind} {v} is past its limit {b}", LegTag(leg))?,
                }
                if let Some(t) = time {
                    write!(f, " at t = {}", Seconds(t))?;
                }
                match (kind, time) {
                    (LimitKind::Angle, Some(0.0)) => f.write_str(
                        ": the leg is measured outside its limits; check the servo's zero \
                         offset and direction, or the limits",
                    ),
                    (LimitKind::Angle, _) => {
                        f.write_str(": plan a smaller change, or another set of grounded legs")
                    }
                    _ => f.write_str(": lengthen the period, or plan at the shortest period"),
                }
            }
            Error::Singular { leg, value, reason } => write!(
                f,
                "{}singular leg Jacobian ({reason}, {}): the joint rates of a foot velocity \
                 are not defined there",
                LegTag(leg),
                Compact(value, 3)
            ),
            Error::HalfTurn {
                leg,
                joint,
                measured,
                reached,
            } => write!(
                f,
                "{}{joint} would turn half a turn or more from its measured {} (it reaches {}); \
                 a plan follows each leg's branch only within half a turn: split the \
                 adjustment into smaller ones",
                LegTag(leg),
                Degrees(measured, "°"),
                Degrees(reached, "°")
            ),
            Error::InvalidRobot {
                leg,
                field,
                reason,
                value,
            } => write!(
                f,
                "{}invalid robot description: {field} {reason} (got {})",
                LegTag(leg),
                Short(value)
            ),
            Error::InvalidParameter {
                name,
                reason,
                value,
            } => write!(
                f,
                "invalid parameter {name}: {reason} (got {})",
                Short(value)
            ),
            Error::Degenerate { what } => write!(f, "degenerate geometry: {what}"),
            Error::TooFewSupportLegs {
                count,
                required,
                blocked,
            } => {
                let legs = if count == 1 { "leg" } else { "legs" };
                write!(
                    f,
                    "only {count} support {legs}, but a stable stance needs at least {required}"
                )?;
                if blocked.is_empty() {
                    return f.write_str(": ground more legs");
                }
                f.write_str(". ")?;
                for (k, b) in blocked.iter().enumerate() {
                    if k > 0 {
                        f.write_str("; ")?;
                    }
                    write!(f, "{b}")?;
                }
                if blocked.more() > 0 {
                    write!(f, "; and {} more", blocked.more())?;
                }
                f.write_str(". Plan a smaller change (or in steps), or ground other legs")
            }
            Error::Unstable {
                time,
                margin,
                threshold,
                support,
            } => {
                if time == 0.0 {
                    write!(
                        f,
                        "the measured stance is not stable enough: its stability margin is {}, \
                         below the threshold {}",
                        Metres(margin),
                        Metres(threshold)
                    )?;
                } else {
                    write!(
                        f,
                        "stability margin {} at t = {} is below the threshold {}",
                        Metres(margin),
                        Seconds(time),
                        Metres(threshold)
                    )?;
                }
                if !support.is_empty() {
                    write!(f, " (support polygon of legs {support})")?;
                }
                if time == 0.0 {
                    f.write_str(": ground more legs, or spread the feet")
                } else {
                    f.write_str(": lengthen the period, or plan a smaller change")
                }
            }
            Error::LiftOff { time, normal_force } => write!(
                f,
                "at t = {} the body accelerates away from the ground almost as fast as gravity \
                 or faster: the feet press on it with {} N there, and that force is not proven \
                 to stay above zero, so they could lift off: lengthen the period, or plan a \
                 smaller change",
                Seconds(time),
                Short(normal_force)
            ),
            Error::GroundContact {
                leg,
                height,
                clearance,
                at_s,
            } => write!(
                f,
                "leg {leg}: its foot is in the air, but the body's motion brings it to {} above \
                 the ground at s = {at_s:.4} of the path, not above the {} clearance: lift the \
                 leg higher, or count it as grounded",
                Metres(height),
                Metres(clearance)
            ),
            Error::OffGround {
                leg,
                distance,
                tolerance,
            } => write!(
                f,
                "leg {leg}: the grounded foot is {} from the given ground plane (tolerance {}): \
                 the plane and the measured feet disagree; measure the plane again, or let the \
                 planner fit it through the feet",
                Metres(distance),
                Metres(tolerance)
            ),
            Error::NoStableShift {
                leg,
                margin,
                required,
                limited,
            } => write!(
                f,
                "leg {leg}: cannot be lifted with a {} margin: {}, the margin without it is at \
                 most {}; ground another leg, or ask for less margin",
                Metres(required),
                if limited {
                    "the other legs' joint limits stop the body's shift"
                } else {
                    "the other feet's support polygon is too small: even at its deepest point"
                },
                Metres(margin)
            ),
            Error::NoFoothold { leg } => write!(
                f,
                "leg {leg}: no reachable in-limit foothold on the ground plane for this \
                 follower leg: ground it, or plan a smaller change"
            ),
            Error::StaleSensor { age, max_age } => write!(
                f,
                "stale sensor reading: age {} (allowed 0 to {})",
                Seconds(age),
                Seconds(max_age)
            ),
            Error::Driver { device, fault } => write!(f, "{device} driver: {fault}"),
            Error::OutOfRange {
                name,
                value,
                min,
                max,
                unit,
                hint,
            } => write!(
                f,
                "invalid parameter {name}: {} {unit} is outside the range {} to {} {unit}; {hint}",
                Short(value),
                Short(min),
                Short(max)
            ),
            Error::InvalidCalibration {
                leg,
                joint,
                field,
                reason,
                value,
            } => write!(
                f,
                "leg {leg}: {joint} calibration {field}: {reason} (got {})",
                Short(value)
            ),
            Error::CommandOutOfRange {
                leg,
                joint,
                angle,
                command,
                min,
                max,
                unit,
            } => write!(
                f,
                "leg {leg}: {joint} target {} needs {} {unit}, outside the servo's calibrated \
                 range {} to {} {unit}: nothing was sent; keep the joint limits inside the \
                 servo's range, or check the calibration",
                Degrees(angle, "°"),
                Compact(command, 1),
                Short(min),
                Short(max)
            ),
        }
    }
}

/// `leg N: ` before a message, or nothing.
struct LegTag(Option<usize>);

impl fmt::Display for LegTag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(leg) => write!(f, "leg {leg}: "),
            None => Ok(()),
        }
    }
}

/// A number with `decimals` decimals, or in scientific notation when that would print a long
/// run of digits (beyond a million, or below 10⁻⁴), so no message holds a 300-digit number.
struct Compact(f64, usize);

impl fmt::Display for Compact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (x, d) = (self.0, self.1);
        let a = x.abs();
        if x.is_finite() && x != 0.0 && !(1e-4..1e6).contains(&a) {
            write!(f, "{x:.3e}")
        } else {
            write!(f, "{x:.d$}")
        }
    }
}

/// A value in radians (or rad/s, rad/s²) printed in degrees with `unit` (`°`, `°/s`, `°/s²`).
struct Degrees(f64, &'static str);

impl fmt::Display for Degrees {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", Compact(self.0.to_degrees(), 2), self.1)
    }
}

/// A length (m), to a tenth of a millimetre.
struct Metres(f64);

impl fmt::Display for Metres {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} m", Compact(self.0, 4))
    }
}

/// A time (s), to a millisecond.
struct Seconds(f64);

impl fmt::Display for Seconds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} s", Compact(self.0, 3))
    }
}

impl core::error::Error for Error {}

impl Error {
    /// The same error with its leg set to `leg` (1-based) where the variant has a leg field
    /// that is still empty.
    pub(crate) fn with_leg(self, leg: usize) -> Error {
        let mut e = self;
        match &mut e {
            Error::NonFinite { leg: l, .. }
            | Error::OutOfReach { leg: l, .. }
            | Error::JointLimit { leg: l, .. }
            | Error::Singular { leg: l, .. }
            | Error::HalfTurn { leg: l, .. }
            | Error::InvalidRobot { leg: l, .. }
                if l.is_none() =>
            {
                *l = Some(leg);
            }
            _ => {}
        }
        e
    }

    /// The same error with its time set to `t` (s) where the variant has an empty time field.
    #[allow(dead_code)] // used by the planner
    pub(crate) fn at_time(self, t: f64) -> Error {
        let mut e = self;
        if let Error::JointLimit { time, .. } = &mut e {
            if time.is_none() {
                *time = Some(t);
            }
        }
        e
    }

    /// The leg (1-based) the error names, if any.
    pub fn leg(&self) -> Option<usize> {
        match *self {
            Error::NonFinite { leg, .. }
            | Error::OutOfReach { leg, .. }
            | Error::JointLimit { leg, .. }
            | Error::Singular { leg, .. }
            | Error::HalfTurn { leg, .. }
            | Error::InvalidRobot { leg, .. } => leg,
            Error::NoFoothold { leg }
            | Error::NoStableShift { leg, .. }
            | Error::GroundContact { leg, .. }
            | Error::OffGround { leg, .. }
            | Error::InvalidCalibration { leg, .. }
            | Error::CommandOutOfRange { leg, .. } => Some(leg),
            _ => None,
        }
    }
}

/// A number for a message: up to six decimals without trailing zeros between 0.001 and 1e9,
/// exponent form outside (`1e300`, not three hundred digits).
pub(crate) struct Short(pub(crate) f64);

impl fmt::Display for Short {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || !(1e-3..1e9).contains(&x.abs()) {
            return if x == 0.0 || !x.is_finite() {
                write!(f, "{x}")
            } else {
                write!(f, "{x:e}")
            };
        }
        let mut buf = [0u8; 32];
        let mut w = Buf {
            buf: &mut buf,
            len: 0,
        };
        fmt::write(&mut w, format_args!("{x:.6}"))?;
        let text = core::str::from_utf8(&w.buf[..w.len]).map_err(|_| fmt::Error)?;
        f.write_str(text.trim_end_matches('0').trim_end_matches('.'))
    }
}

/// A fixed buffer to format into without allocating.
struct Buf<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl fmt::Write for Buf<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        let dst = self.buf.get_mut(self.len..end).ok_or(fmt::Error)?;
        dst.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// Converts a scalar to `f64` for error reporting (NaN if it has no `f64` value).
pub(crate) fn f64_of<T: nalgebra::RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variant_prints_its_where_and_what() {
        let cases = [
            Error::NonFinite {
                what: "target attitude",
                leg: Some(3),
            },
            Error::OutOfReach {
                leg: Some(1),
                distance: 0.207,
                min: 0.06,
                max: 0.2,
            },
            Error::JointLimit {
                leg: Some(6),
                joint: Joint::Tibia,
                kind: LimitKind::Rate,
                value: 1.2,
                bound: 0.9,
                time: Some(0.5),
            },
            Error::Singular {
                leg: Some(2),
                value: 0.0,
                reason: "straight knee",
            },
        ];
        let texts = [
            "leg 3: target attitude is not finite",
            "leg 1: target out of reach",
            "leg 6: tibia rate 68.75°/s is past its limit 51.57°/s at t = 0.500 s",
            "leg 2: singular leg Jacobian (straight knee",
        ];
        for (e, t) in cases.iter().zip(texts) {
            let s = std::format!("{e}");
            assert!(s.starts_with(t), "{s:?} should start with {t:?}");
        }
    }

    #[test]
    fn angles_print_in_degrees_and_rates_with_units() {
        let angle = Error::JointLimit {
            leg: Some(2),
            joint: Joint::Femur,
            kind: LimitKind::Angle,
            value: 1.747_581,
            bound: 1.745_329,
            time: Some(0.598),
        };
        assert!(std::format!("{angle}")
            .starts_with("leg 2: femur 100.13° is past its limit 100.00° at t = 0.598 s: "));
        let accel = Error::JointLimit {
            leg: None,
            joint: Joint::Coxa,
            kind: LimitKind::Acceleration,
            value: 10.0,
            bound: 5.0,
            time: None,
        };
        assert!(std::format!("{accel}")
            .starts_with("coxa acceleration 572.96°/s² is past its limit 286.48°/s²"));
        // At t = 0 the measured pose is outside the limits: the message says so.
        let measured = Error::JointLimit {
            leg: Some(2),
            joint: Joint::Femur,
            kind: LimitKind::Angle,
            value: 1.747_581,
            bound: 1.745_329,
            time: Some(0.0),
        };
        assert!(std::format!("{measured}").contains("measured outside its limits"));
    }

    #[test]
    fn huge_and_tiny_values_print_compactly() {
        let e = Error::InvalidParameter {
            name: "gravity",
            reason: "must be positive",
            value: -1e300,
        };
        assert_eq!(
            std::format!("{e}"),
            "invalid parameter gravity: must be positive (got -1e300)"
        );
        let e = Error::InvalidRobot {
            leg: Some(1),
            field: "femur length",
            reason: "too short",
            value: 5e-324,
        };
        assert!(std::format!("{e}").ends_with("(got 5e-324)"), "{e}");
        let e = Error::InvalidParameter {
            name: "n",
            reason: "r",
            value: 0.25,
        };
        assert!(std::format!("{e}").ends_with("(got 0.25)"));
    }

    #[test]
    fn too_few_support_legs_names_each_blocked_leg() {
        let mut blocked = BlockedLegs::NONE;
        blocked.push(Blocked {
            leg: 2,
            at_s: 0.871,
            attitude: [0.0, 0.2, 0.1],
            cause: Cause::OutOfReach {
                distance: 0.207,
                min: 0.06,
                max: 0.2,
            },
        });
        blocked.push(Blocked {
            leg: 5,
            at_s: 0.598,
            attitude: [0.0, 0.1, 0.0],
            cause: Cause::JointLimit {
                joint: Joint::Femur,
                value: 1.747_581,
                bound: 1.745_329,
            },
        });
        let e = Error::TooFewSupportLegs {
            count: 1,
            required: 3,
            blocked,
        };
        let text = std::format!("{e}");
        assert!(text.starts_with("only 1 support leg, but a stable stance needs at least 3. "));
        assert!(text.contains("leg 2 cannot support from s = 0.871 (yaw 0.00°, pitch 11.46°, roll 5.73°): out of reach (femur to foot 0.2070 m, span [0.0600 m, 0.2000 m])"), "{text}");
        assert!(
            text.contains("leg 5 cannot support from s = 0.598"),
            "{text}"
        );
        assert!(text.contains("femur at 100.13°, limit 100.00°"), "{text}");
    }

    #[test]
    fn an_unstable_start_says_it_is_the_measured_stance() {
        let support: LegSet = [1, 2, 6].into_iter().collect();
        let start = Error::Unstable {
            time: 0.0,
            margin: 0.004,
            threshold: 0.01,
            support,
        };
        let text = std::format!("{start}");
        assert!(
            text.starts_with("the measured stance is not stable enough"),
            "{text}"
        );
        assert!(
            text.contains("0.0040 m") && text.contains("legs 1, 2, 6"),
            "{text}"
        );
        let later = Error::Unstable {
            time: 0.5,
            margin: 0.004,
            threshold: 0.01,
            support,
        };
        assert!(std::format!("{later}").starts_with("stability margin 0.0040 m at t = 0.500 s"));
    }

    #[test]
    fn a_driver_error_names_the_device_and_the_fault() {
        let cases = [
            (
                Device::JointActuators,
                DriverFault::Communication,
                "joint actuators driver: communication failure",
            ),
            (
                Device::JointSensors,
                DriverFault::Timeout,
                "joint sensors driver: timeout",
            ),
            (
                Device::AttitudeSensor,
                DriverFault::Device,
                "attitude sensor driver: device failure",
            ),
        ];
        for (device, fault, text) in cases {
            assert_eq!(std::format!("{}", Error::Driver { device, fault }), text);
        }
    }

    #[test]
    fn joint_index_round_trips() {
        for j in Joint::ALL {
            assert_eq!(Joint::from_index(j.index()), Some(j));
        }
        assert_eq!(Joint::from_index(3), None);
    }

    #[test]
    fn an_out_of_range_setting_prints_its_value_unit_and_range() {
        let e = Error::OutOfRange {
            name: "IMU output rate",
            value: 1e300,
            min: 0.0,
            max: 100_000.0,
            unit: "Hz",
            hint: "lower it",
        };
        assert_eq!(
            std::format!("{e}"),
            "invalid parameter IMU output rate: 1e300 Hz is outside the range 0 to 100000 Hz; \
             lower it"
        );
        let e = Error::OutOfRange {
            name: "max substep",
            value: 1e-300,
            min: 1e-6,
            max: 0.01,
            unit: "s",
            hint: "h",
        };
        assert!(std::format!("{e}").contains("1e-300 s is outside the range 1e-6 to 0.01 s"));
        let e = Error::OutOfRange {
            name: "compliance frequency",
            value: 5000.0,
            min: 0.0,
            max: 274.041_826_5,
            unit: "Hz",
            hint: "h",
        };
        assert!(std::format!("{e}").contains("5000 Hz is outside the range 0 to 274.041827 Hz"));
    }
}
