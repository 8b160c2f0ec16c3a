//! Drivers for real servos and IMUs behind the [`hal`](crate::hal) traits, each behind its own
//! feature, and the servo calibration they share.
//!
//! | feature | adapter | implements | over |
//! |---|---|---|---|
//! | (always) | [`ServoCalibration`] | angle → pulse width, range check | |
//! | `pca9685` | `Pca9685Servos` | `JointActuators` | the `pwm-pca9685` crate on an `embedded-hal` 1.0 I²C bus, one or more boards |
//! | `ssc32` | `Ssc32` | `JointActuators` | the SSC-32 group move on an `embedded-io` 0.6 `Write` |
//! | `bno055` | `Bno055Imu` | `AttitudeSensor` | the `bno055` crate on an `embedded-hal` 1.0 I²C bus |
//! | `dynamixel` | `Dynamixel` | `JointActuators`, `JointSensors` | Protocol 2.0 Sync Write / Sync Read on `embedded-io` 0.6 |
//!
//! Every adapter is `no_std` and allocation-free (build with
//! `--no-default-features --features libm,<driver>`). Each checks every joint target before it
//! sends anything: a target whose command is outside the calibrated range comes back as
//! [`DriverError::Refused`] holding an [`Error::CommandOutOfRange`]
//! that names the leg and joint, and the bus sees nothing. The controller reports it as
//! [`DriverFault::Refused`].
//!
//! # Calibrating PWM servos
//! For each servo: command its centre pulse (1500 µs) and note the joint angle; command two
//! pulse widths well apart (say 1100 and 1900 µs), measure the joint angle at each with a
//! protractor or the robot's own geometry, and fit the line ([`ServoJoint::fit`]). The sign of
//! the slope is the servo's direction. Then find the pulse range the servo turns over without
//! binding, and keep it as `min_us` and `max_us`. A calibration file (features `toml`, `json`)
//! holds the result beside the robot file.
//!
//! # Calibration files
//! TOML or JSON (features `toml`, `json`; `ServoCalibration::load`): one `[[legs]]` entry per
//! leg in the robot's leg order, each with its three joints; `board` defaults to 0, and the
//! slope is `us_per_rad` or `us_per_deg` (exactly one):
//!
//! ```toml
//! [[legs]]  # leg 1
//! coxa  = { board = 0, channel = 0, zero_us = 1500, us_per_deg = 10.5, min_us = 600, max_us = 2400 }
//! femur = { board = 0, channel = 1, zero_us = 1480, us_per_deg = -10.4, min_us = 600, max_us = 2400 }
//! tibia = { board = 0, channel = 2, zero_us = 2450, us_per_rad = 600.0, min_us = 600, max_us = 2400 }
//! ```

use core::fmt;

use crate::error::{DriverFault, Error};

mod calibration;

#[cfg(feature = "bno055")]
mod bno055;
#[cfg(feature = "dynamixel")]
mod dynamixel;
#[cfg(feature = "pca9685")]
mod pca9685;
#[cfg(feature = "ssc32")]
mod ssc32;

#[cfg(any(feature = "json", feature = "toml"))]
pub use calibration::CalibrationLoadError;
pub use calibration::{Channel, ServoCalibration, ServoJoint};

#[cfg(feature = "bno055")]
pub use self::bno055::{Bno055Error, Bno055Imu, CalibrationStatus, RequiredCalibration};
/// The BNO055 driver crate the adapter is built on, for its setup (`init`, `set_mode`).
#[cfg(feature = "bno055")]
pub use ::bno055 as bno055_crate;
#[cfg(feature = "dynamixel")]
pub use dynamixel::{crc16, dynamixel_packet, Dynamixel, DynamixelJoint, Model};
/// The `embedded-hal` 1.0 traits the I²C adapters are generic over.
#[cfg(any(feature = "pca9685", feature = "bno055"))]
pub use embedded_hal;
/// The `embedded-io` 0.6 traits the serial adapters are generic over.
#[cfg(any(feature = "ssc32", feature = "dynamixel"))]
pub use embedded_io;
#[cfg(feature = "pca9685")]
pub use pca9685::{Pca9685Error, Pca9685Servos, PwmConfig};
/// The PCA9685 driver crate the adapter is built on, for its `Address` and error types.
#[cfg(feature = "pca9685")]
pub use pwm_pca9685;
#[cfg(feature = "ssc32")]
pub use ssc32::Ssc32;

/// The error of every adapter here: the bus's own error, or a refusal, or what the device said.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
// The refusal carries the crate's whole `Error` (no heap to box it in); a driver error is
// returned once per failed step, so its size costs nothing that matters.
#[allow(clippy::large_enum_variant)]
pub enum DriverError<E> {
    /// The bus failed (I²C, serial): the bus's own error.
    Bus(E),
    /// A command was refused before anything reached the bus ([`Error::CommandOutOfRange`],
    /// [`Error::NonFinite`]), naming the leg and joint.
    Refused(Error),
    /// The device's reply is not what the protocol says (Dynamixel: a bad CRC, another ID, a
    /// truncated packet) or it reported an error.
    Reply(ReplyKind),
}

/// What was wrong with a device's reply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ReplyKind {
    /// The reply's checksum does not match its bytes.
    Checksum,
    /// The reply is not shaped as the protocol says (header, length, instruction).
    Malformed,
    /// The reply comes from another device than the one asked.
    WrongId {
        /// The device asked.
        expected: u8,
        /// The device that answered.
        got: u8,
    },
    /// The bus ended before the reply did.
    Truncated,
    /// The device answered with its error field set (Dynamixel: the status packet's error
    /// byte; bit 7 is a hardware alert).
    Status {
        /// The device.
        id: u8,
        /// The error byte.
        error: u8,
    },
}

impl<E: fmt::Debug> crate::hal::Error for DriverError<E> {
    fn kind(&self) -> DriverFault {
        match self {
            DriverError::Bus(_) => DriverFault::Communication,
            DriverError::Refused(_) => DriverFault::Refused,
            DriverError::Reply(ReplyKind::Status { .. }) => DriverFault::Device,
            DriverError::Reply(ReplyKind::Truncated) => DriverFault::Timeout,
            DriverError::Reply(_) => DriverFault::Communication,
        }
    }
}

impl<E: fmt::Debug> fmt::Display for DriverError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DriverError::Bus(e) => write!(f, "bus error: {e:?}"),
            DriverError::Refused(e) => write!(f, "refused: {e}"),
            DriverError::Reply(ReplyKind::Checksum) => f.write_str("reply with a bad checksum"),
            DriverError::Reply(ReplyKind::Malformed) => f.write_str("malformed reply"),
            DriverError::Reply(ReplyKind::WrongId { expected, got }) => {
                write!(f, "reply from ID {got}, expected ID {expected}")
            }
            DriverError::Reply(ReplyKind::Truncated) => f.write_str("the reply was cut short"),
            DriverError::Reply(ReplyKind::Status { id, error }) => {
                write!(f, "ID {id} reported error 0x{error:02X}")?;
                if error & 0x80 != 0 {
                    f.write_str(" (hardware alert: read its Hardware Error Status)")?;
                }
                Ok(())
            }
        }
    }
}

impl<E: fmt::Debug> core::error::Error for DriverError<E> {}

impl<E> From<Error> for DriverError<E> {
    fn from(e: Error) -> Self {
        DriverError::Refused(e)
    }
}
