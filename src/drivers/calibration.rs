//! Servo calibration: how a joint angle becomes a pulse width, for every PWM-style adapter.
//!
//! Each joint's servo has a [`Channel`] (board and index), the pulse width at θ = 0, the slope
//! in microseconds per radian with its sign (the servo's direction relative to the crate's joint
//! sign), and the pulse range it accepts. The map is affine:
//!
//! `pulse = zero_us + us_per_rad · θ`
//!
//! and a target whose pulse falls outside `[min_us, max_us]` is refused
//! ([`Error::CommandOutOfRange`], naming the leg and joint) before anything reaches the bus: it
//! is never clipped. Nothing here allocates or needs `std`; loading a calibration file (features
//! `toml` and `json`) does.

use crate::error::{f64_of, Error, Joint};
use crate::mapping::LegMotion;
use crate::scalar::{c, Real};

/// Where a servo is plugged in: the board (0 for the first) and the channel on it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Channel {
    /// The board, from 0 (the first PCA9685; always 0 on an SSC-32).
    pub board: u8,
    /// The channel on the board, from 0 (0..16 on a PCA9685, 0..32 on an SSC-32).
    pub index: u8,
}

impl Channel {
    /// Channel `index` of board `board`.
    pub const fn new(board: u8, index: u8) -> Self {
        Channel { board, index }
    }
}

/// The calibration of one joint's servo.
///
/// # Example
/// ```
/// use hexapose::approx::assert_relative_eq;
/// use hexapose::drivers::{Channel, ServoJoint};
/// // Measured: 1500 µs centres the joint at 0°, 1950 µs turns it to +40°.
/// let femur = ServoJoint::fit(Channel::new(0, 1), (0.0, 1500.0), (40f64.to_radians(), 1950.0), 600.0, 2400.0);
/// assert_relative_eq!(femur.us_per_rad, 450.0 / 40f64.to_radians());
/// assert_relative_eq!(femur.pulse_us(20f64.to_radians()), 1725.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoJoint<T> {
    /// Where the servo is plugged in.
    pub channel: Channel,
    /// The pulse width at θ = 0 (µs). It may lie outside the servo's range (a knee whose
    /// travel is all below zero).
    pub zero_us: T,
    /// Microseconds per radian, with its sign: negative for a servo mounted so that a longer
    /// pulse turns the joint the crate's negative way.
    pub us_per_rad: T,
    /// The shortest pulse the servo accepts (µs).
    pub min_us: T,
    /// The longest pulse the servo accepts (µs).
    pub max_us: T,
}

impl<T: Real> ServoJoint<T> {
    /// A joint calibrated with its slope in microseconds per **degree**.
    pub fn from_degrees(channel: Channel, zero_us: T, us_per_deg: T, min_us: T, max_us: T) -> Self {
        ServoJoint {
            channel,
            zero_us,
            us_per_rad: us_per_deg * c::<T>(180.0) / T::pi(),
            min_us,
            max_us,
        }
    }

    /// The calibration through two measured points `(angle (rad), pulse (µs))`: the procedure
    /// is to centre the servo, then measure the joint angle at two pulse widths well apart, and
    /// fit the line through them. Two points at the same angle give a non-finite slope, which
    /// [`ServoCalibration::new`] refuses.
    pub fn fit(channel: Channel, a: (T, T), b: (T, T), min_us: T, max_us: T) -> Self {
        let us_per_rad = (b.1 - a.1) / (b.0 - a.0);
        ServoJoint {
            channel,
            zero_us: a.1 - us_per_rad * a.0,
            us_per_rad,
            min_us,
            max_us,
        }
    }

    /// The pulse width (µs) for joint angle `angle` (rad), without the range check.
    pub fn pulse_us(&self, angle: T) -> T {
        self.zero_us + self.us_per_rad * angle
    }

    /// The joint angle (rad) a pulse width (µs) gives: the inverse of [`pulse_us`](Self::pulse_us).
    pub fn angle(&self, pulse_us: T) -> T {
        (pulse_us - self.zero_us) / self.us_per_rad
    }

    /// The checks of one joint; `leg` is 1-based.
    fn validate(&self, leg: usize, joint: Joint) -> Result<(), Error> {
        let bad = |field, reason, value: T| Error::InvalidCalibration {
            leg,
            joint,
            field,
            reason,
            value: f64_of(value),
        };
        for (field, v) in [
            ("zero_us", self.zero_us),
            ("us_per_rad", self.us_per_rad),
            ("min_us", self.min_us),
            ("max_us", self.max_us),
        ] {
            if !v.is_finite() {
                return Err(bad(field, "must be finite", v));
            }
        }
        let (lo, hi) = (c::<T>(MIN_PULSE_US), c::<T>(MAX_PULSE_US));
        if self.min_us < lo {
            return Err(bad(
                "min_us",
                "is below 100 µs: a hobby servo's pulse is about 500 to 2500 µs (is it in ms?)",
                self.min_us,
            ));
        }
        if self.max_us > hi {
            return Err(bad(
                "max_us",
                "is above 3000 µs: a hobby servo's pulse is about 500 to 2500 µs",
                self.max_us,
            ));
        }
        if self.min_us >= self.max_us {
            return Err(bad("min_us", "must be below max_us", self.min_us));
        }
        let slope = self.us_per_rad.abs();
        if slope == T::zero() {
            return Err(bad(
                "us_per_rad",
                "must not be zero: measure the joint at two pulse widths and fit the slope",
                self.us_per_rad,
            ));
        }
        if slope < c(MIN_US_PER_RAD) {
            return Err(bad(
                "us_per_rad",
                "is below 100 µs/rad in magnitude: is it in µs per degree? (use us_per_deg)",
                self.us_per_rad,
            ));
        }
        if slope > c(MAX_US_PER_RAD) {
            return Err(bad(
                "us_per_rad",
                "is above 5000 µs/rad in magnitude: the servo would turn less than 23° over \
                 2000 µs; measure the two angles again",
                self.us_per_rad,
            ));
        }
        if self.zero_us.abs() > c(MAX_ZERO_US) {
            return Err(bad(
                "zero_us",
                "is more than 10000 µs from 0: the pulse at θ = 0 is a few hundred to a few \
                 thousand µs",
                self.zero_us,
            ));
        }
        Ok(())
    }
}

/// The shortest `min_us` accepted (µs).
const MIN_PULSE_US: f64 = 100.0;
/// The longest `max_us` accepted (µs).
const MAX_PULSE_US: f64 = 3000.0;
/// The smallest slope magnitude accepted (µs/rad): 1.75 µs/°.
const MIN_US_PER_RAD: f64 = 100.0;
/// The largest slope magnitude accepted (µs/rad).
const MAX_US_PER_RAD: f64 = 5000.0;
/// The largest `|zero_us|` accepted (µs).
const MAX_ZERO_US: f64 = 10_000.0;

/// The calibration of every joint servo of an `N`-legged robot, checked once when it is made.
///
/// # Example
/// ```
/// use hexapose::drivers::{Channel, ServoCalibration, ServoJoint};
/// use hexapose::{Error, Joint, LegMotion};
///
/// // Leg i's joint j on channel 3·i + j of two boards; every servo 1500 µs at 0, 10 µs/°.
/// let cal = ServoCalibration::<f64, 6>::from_fn(|leg, joint| {
///     let n = (3 * leg + joint.index()) as u8;
///     ServoJoint::from_degrees(Channel::new(n / 9, n % 9), 1500.0, 10.0, 600.0, 2400.0)
/// })?;
/// let mut targets = [LegMotion::default(); 6];
/// targets[1].joints.y = 30f64.to_radians();
/// assert_eq!(cal.pulses_us(&targets)?[1][1], 1800.0);
/// // 100° needs 2500 µs, past the servo's 2400: refused, naming leg 2's femur.
/// targets[1].joints.y = 100f64.to_radians();
/// match cal.pulses_us(&targets) {
///     Err(Error::CommandOutOfRange { leg: 2, joint: Joint::Femur, .. }) => {}
///     other => panic!("{other:?}"),
/// }
/// # Ok::<(), hexapose::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoCalibration<T, const N: usize> {
    joints: [[ServoJoint<T>; 3]; N],
}

impl<T: Real, const N: usize> ServoCalibration<T, N> {
    /// Checks and keeps the calibration of every joint, `joints[leg][joint]` in the robot's leg
    /// order.
    ///
    /// # Errors
    /// [`Error::InvalidCalibration`] naming the leg, joint and field for: a non-finite value; a
    /// pulse range that is empty or beyond 100 to 3000 µs; a slope of zero or of a magnitude
    /// outside 100 to 5000 µs/rad (µs per degree typed as µs per radian lands below); a
    /// `zero_us` beyond ±10000 µs; a channel already used by an earlier joint.
    pub fn new(joints: [[ServoJoint<T>; 3]; N]) -> Result<Self, Error> {
        for (i, leg) in joints.iter().enumerate() {
            for (j, joint) in leg.iter().enumerate() {
                let name = Joint::ALL[j];
                joint.validate(i + 1, name)?;
                let earlier = joints[..i]
                    .iter()
                    .flatten()
                    .chain(&leg[..j])
                    .any(|other| other.channel == joint.channel);
                if earlier {
                    return Err(Error::InvalidCalibration {
                        leg: i + 1,
                        joint: name,
                        field: "channel",
                        reason: "is already used by another joint on the same board",
                        value: f64::from(joint.channel.index),
                    });
                }
            }
        }
        Ok(ServoCalibration { joints })
    }

    /// As [`new`](Self::new), with each joint from `f(leg, joint)` (`leg` 0-based).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn from_fn(mut f: impl FnMut(usize, Joint) -> ServoJoint<T>) -> Result<Self, Error> {
        Self::new(core::array::from_fn(|i| Joint::ALL.map(|j| f(i, j))))
    }

    /// Every joint's calibration, `[leg][joint]`.
    pub fn joints(&self) -> &[[ServoJoint<T>; 3]; N] {
        &self.joints
    }

    /// The calibration of leg `leg`'s (0-based) joint `joint`.
    ///
    /// # Panics
    /// If `leg >= N`.
    pub fn joint(&self, leg: usize, joint: Joint) -> &ServoJoint<T> {
        &self.joints[leg][joint.index()]
    }

    /// The pulse width (µs) for leg `leg`'s (0-based) joint at `angle` (rad), checked against
    /// the servo's range.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite angle, [`Error::CommandOutOfRange`] for one
    /// whose pulse is outside `[min_us, max_us]`; both name the leg (1-based) and the joint.
    ///
    /// # Panics
    /// If `leg >= N`.
    pub fn pulse_us(&self, leg: usize, joint: Joint, angle: T) -> Result<T, Error> {
        let cal = self.joint(leg, joint);
        if !angle.is_finite() {
            return Err(Error::NonFinite {
                what: "joint target",
                leg: Some(leg + 1),
            });
        }
        let pulse = cal.pulse_us(angle);
        if pulse < cal.min_us || pulse > cal.max_us {
            return Err(Error::CommandOutOfRange {
                leg: leg + 1,
                joint,
                angle: f64_of(angle),
                command: f64_of(pulse),
                min: f64_of(cal.min_us),
                max: f64_of(cal.max_us),
                unit: "µs",
            });
        }
        Ok(pulse)
    }

    /// Every joint's pulse width (µs), `[leg][joint]`, all checked before any is returned, so a
    /// driver that calls this first sends nothing when one target is refused.
    ///
    /// # Errors
    /// As [`pulse_us`](Self::pulse_us), for the first refused joint in leg order.
    pub fn pulses_us(&self, targets: &[LegMotion<T>; N]) -> Result<[[T; 3]; N], Error> {
        let mut out = [[T::zero(); 3]; N];
        for (i, target) in targets.iter().enumerate() {
            for joint in Joint::ALL {
                out[i][joint.index()] = self.pulse_us(i, joint, target.joints[joint.index()])?;
            }
        }
        Ok(out)
    }

    /// The joint angle (rad) that pulse width `pulse_us` gives leg `leg`'s (0-based) joint.
    ///
    /// # Panics
    /// If `leg >= N`.
    pub fn angle(&self, leg: usize, joint: Joint, pulse_us: T) -> T {
        self.joint(leg, joint).angle(pulse_us)
    }

    /// Checks every joint's channel against an adapter's: at most `boards` boards of
    /// `channels` channels each. The adapters here call it when they are made; an adapter of
    /// your own can too.
    ///
    /// # Errors
    /// [`Error::InvalidCalibration`] naming the first joint whose `board` or `index` is past
    /// the adapter's.
    pub fn check_channels(&self, boards: usize, channels: usize) -> Result<(), Error> {
        for (i, leg) in self.joints.iter().enumerate() {
            for (j, joint) in leg.iter().enumerate() {
                let bad = |field, reason, value: u8| Error::InvalidCalibration {
                    leg: i + 1,
                    joint: Joint::ALL[j],
                    field,
                    reason,
                    value: f64::from(value),
                };
                if usize::from(joint.channel.board) >= boards {
                    return Err(bad(
                        "board",
                        "is past the adapter's last board (boards count from 0)",
                        joint.channel.board,
                    ));
                }
                if usize::from(joint.channel.index) >= channels {
                    return Err(bad(
                        "channel",
                        "is past the board's last channel (channels count from 0)",
                        joint.channel.index,
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(any(feature = "json", feature = "toml"))]
mod file;
#[cfg(any(feature = "json", feature = "toml"))]
pub use file::CalibrationLoadError;

#[cfg(test)]
mod tests {
    use super::*;

    fn joint(index: u8) -> ServoJoint<f64> {
        ServoJoint::from_degrees(Channel::new(0, index), 1500.0, 10.0, 600.0, 2400.0)
    }

    fn cal_with(leg: usize, j: usize, f: impl Fn(&mut ServoJoint<f64>)) -> Result<(), Error> {
        let mut joints =
            core::array::from_fn(|i| core::array::from_fn(|k| joint((3 * i + k) as u8)));
        f(&mut joints[leg][j]);
        ServoCalibration::<f64, 2>::new(joints).map(|_| ())
    }

    fn field(e: Result<(), Error>) -> (usize, Joint, &'static str) {
        match e {
            Err(Error::InvalidCalibration {
                leg, joint, field, ..
            }) => (leg, joint, field),
            other => panic!("expected InvalidCalibration, got {other:?}"),
        }
    }

    #[test]
    fn a_good_calibration_is_kept() {
        assert!(cal_with(0, 0, |_| {}).is_ok());
    }

    #[test]
    fn bad_values_are_refused_naming_leg_joint_and_field() {
        assert_eq!(
            field(cal_with(1, 2, |j| j.us_per_rad = f64::NAN)),
            (2, Joint::Tibia, "us_per_rad")
        );
        assert_eq!(
            field(cal_with(0, 1, |j| j.us_per_rad = 0.0)),
            (1, Joint::Femur, "us_per_rad")
        );
        // µs per degree typed as µs per radian.
        assert_eq!(
            field(cal_with(0, 1, |j| j.us_per_rad = -11.1)),
            (1, Joint::Femur, "us_per_rad")
        );
        assert_eq!(
            field(cal_with(0, 1, |j| j.us_per_rad = 6000.0)),
            (1, Joint::Femur, "us_per_rad")
        );
        // Milliseconds typed as microseconds.
        assert_eq!(
            field(cal_with(0, 0, |j| j.min_us = 0.6)),
            (1, Joint::Coxa, "min_us")
        );
        assert_eq!(
            field(cal_with(0, 0, |j| j.max_us = 3001.0)),
            (1, Joint::Coxa, "max_us")
        );
        assert_eq!(
            field(cal_with(0, 0, |j| j.min_us = 2400.0)),
            (1, Joint::Coxa, "min_us")
        );
        assert_eq!(
            field(cal_with(1, 0, |j| j.zero_us = 15_000.0)),
            (2, Joint::Coxa, "zero_us")
        );
        assert_eq!(
            field(cal_with(1, 1, |j| j.channel = Channel::new(0, 1))),
            (2, Joint::Femur, "channel")
        );
        // The same index on another board is another channel.
        assert!(cal_with(1, 1, |j| j.channel = Channel::new(1, 1)).is_ok());
    }

    #[test]
    fn the_bounds_themselves_are_accepted() {
        assert!(cal_with(0, 0, |j| j.min_us = 100.0).is_ok());
        assert!(cal_with(0, 0, |j| j.max_us = 3000.0).is_ok());
        assert!(cal_with(0, 0, |j| j.us_per_rad = -100.0).is_ok());
        assert!(cal_with(0, 0, |j| j.us_per_rad = 5000.0).is_ok());
        assert!(cal_with(0, 0, |j| j.zero_us = -10_000.0).is_ok());
    }

    #[test]
    fn out_of_range_and_nan_targets_are_refused_not_clipped() {
        let cal = ServoCalibration::<f64, 1>::new([[joint(0), joint(1), joint(2)]]).unwrap();
        // 90° is exactly 2400 µs: accepted; a hair more is refused.
        assert_eq!(
            cal.pulse_us(0, Joint::Tibia, 90f64.to_radians()).unwrap(),
            2400.0
        );
        let e = cal
            .pulse_us(0, Joint::Tibia, 90.01f64.to_radians())
            .unwrap_err();
        assert!(matches!(
            e,
            Error::CommandOutOfRange {
                leg: 1,
                joint: Joint::Tibia,
                min: 600.0,
                max: 2400.0,
                ..
            }
        ));
        let text = std::format!("{e}");
        assert!(
            text.starts_with("leg 1: tibia target 90.01° needs 2400.1 µs"),
            "{text}"
        );
        assert!(cal
            .pulse_us(0, Joint::Coxa, -90.01f64.to_radians())
            .is_err());
        assert!(matches!(
            cal.pulse_us(0, Joint::Femur, f64::NAN),
            Err(Error::NonFinite { leg: Some(1), .. })
        ));
    }

    #[test]
    fn fit_through_two_points_and_back() {
        let j: ServoJoint<f64> = ServoJoint::fit(
            Channel::default(),
            (0.2, 1600.0),
            (-0.3, 1300.0),
            500.0,
            2500.0,
        );
        assert!((j.us_per_rad - 600.0).abs() < 1e-9);
        assert!((j.zero_us - 1480.0).abs() < 1e-9);
        assert!((j.angle(j.pulse_us(0.7)) - 0.7).abs() < 1e-12);
        // A mirrored servo: the longer pulse at the smaller angle.
        let m: ServoJoint<f64> = ServoJoint::fit(
            Channel::default(),
            (0.0, 1500.0),
            (0.5, 1200.0),
            500.0,
            2500.0,
        );
        assert!((m.us_per_rad + 600.0).abs() < 1e-9);
    }

    #[test]
    fn adapters_check_their_channel_count() {
        let cal = ServoCalibration::<f64, 1>::new([[joint(0), joint(1), joint(16)]]).unwrap();
        assert!(cal.check_channels(1, 32).is_ok());
        assert!(matches!(
            cal.check_channels(1, 16),
            Err(Error::InvalidCalibration {
                leg: 1,
                joint: Joint::Tibia,
                field: "channel",
                ..
            })
        ));
        let cal2 = ServoCalibration::<f64, 1>::new([[
            joint(0),
            joint(1),
            ServoJoint {
                channel: Channel::new(2, 0),
                ..joint(2)
            },
        ]])
        .unwrap();
        assert!(matches!(
            cal2.check_channels(2, 16),
            Err(Error::InvalidCalibration { field: "board", .. })
        ));
    }
}
