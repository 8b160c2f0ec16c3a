//! The crate's one error type.
//!
//! Every fallible function returns [`Error`]. Each variant says *what* went wrong and *where*
//! (which leg, which joint, which parameter, which instant), with the offending value and the
//! bound it broke. Values are stored as `f64` whatever the scalar type of the computation, so the
//! error type is the same for `f32` and `f64` code.

use core::fmt;

use crate::hal::Device;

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
}

impl fmt::Display for DriverFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DriverFault::Communication => "communication failure",
            DriverFault::Device => "device failure",
            DriverFault::Timeout => "timeout",
            DriverFault::Other => "driver failure",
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
    },
    /// The centre of pressure comes closer to the support polygon's edge than the threshold.
    Unstable {
        /// When it happens (s).
        time: f64,
        /// The signed stability margin there (m); negative when outside the polygon.
        margin: f64,
        /// The required threshold (m).
        threshold: f64,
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
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        struct LegTag(Option<usize>);
        impl fmt::Display for LegTag {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                match self.0 {
                    Some(leg) => write!(f, "leg {leg}: "),
                    None => Ok(()),
                }
            }
        }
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
                "{}target out of reach: femur-to-foot distance {distance:.6} m is outside [{min:.6}, {max:.6}] m",
                LegTag(leg)
            ),
            Error::JointLimit {
                leg,
                joint,
                kind,
                value,
                bound,
                time,
            } => {
                write!(
                    f,
                    "{}{joint} {kind} {value:.6} breaks its limit {bound:.6}",
                    LegTag(leg)
                )?;
                match time {
                    Some(t) => write!(f, " at t = {t:.6} s"),
                    None => Ok(()),
                }
            }
            Error::Singular { leg, value, reason } => {
                write!(f, "{}singular leg Jacobian ({reason}, {value:.3e})", LegTag(leg))
            }
            Error::HalfTurn {
                leg,
                joint,
                measured,
                reached,
            } => write!(
                f,
                "{}{joint} would turn half a turn or more from its measured {measured:.6} rad \
                 (it reaches {reached:.6} rad); a plan follows each leg's branch only within \
                 half a turn: split the adjustment into smaller ones",
                LegTag(leg)
            ),
            Error::InvalidRobot {
                leg,
                field,
                reason,
                value,
            } => write!(
                f,
                "{}invalid robot description: {field} {reason} (got {value})",
                LegTag(leg)
            ),
            Error::InvalidParameter {
                name,
                reason,
                value,
            } => write!(f, "invalid parameter {name}: {reason} (got {value})"),
            Error::Degenerate { what } => write!(f, "degenerate geometry: {what}"),
            Error::TooFewSupportLegs { count, required } => write!(
                f,
                "only {count} support legs, but a stable stance needs at least {required}"
            ),
            Error::Unstable {
                time,
                margin,
                threshold,
            } => write!(
                f,
                "stability margin {margin:.6} m at t = {time:.6} s is below the threshold {threshold:.6} m"
            ),
            Error::GroundContact {
                leg,
                height,
                clearance,
                at_s,
            } => write!(
                f,
                "leg {leg}: its foot is in the air, but the body's turn brings it to {height:.6} m \
                 above the ground at s = {at_s:.4} of the path, not above the {clearance:.6} m \
                 clearance: lift the leg higher, or count it as grounded"
            ),
            Error::OffGround {
                leg,
                distance,
                tolerance,
            } => write!(
                f,
                "leg {leg}: the grounded foot is {distance:.6} m from the given ground plane \
                 (tolerance {tolerance:.6} m): the plane and the measured feet disagree; measure \
                 the plane again, or let the planner fit it through the feet"
            ),
            Error::NoFoothold { leg } => write!(
                f,
                "leg {leg}: no reachable in-limit foothold on the ground plane for this follower leg"
            ),
            Error::StaleSensor { age, max_age } => write!(
                f,
                "stale sensor reading: age {age:.6} s (allowed 0 to {max_age:.6} s)"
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
        }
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
            | Error::GroundContact { leg, .. }
            | Error::OffGround { leg, .. } => Some(leg),
            _ => None,
        }
    }
}

/// A number for a message: up to six decimals without trailing zeros between 0.001 and 1e9,
/// exponent form outside (`1e300`, not three hundred digits).
struct Short(f64);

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
            "leg 6: tibia rate 1.200000 breaks its limit 0.900000 at t = 0.500000 s",
            "leg 2: singular leg Jacobian (straight knee",
        ];
        for (e, t) in cases.iter().zip(texts) {
            let s = std::format!("{e}");
            assert!(s.starts_with(t), "{s:?} should start with {t:?}");
        }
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
