//! The Lynxmotion SSC-32 (and SSC-32U) servo controller (feature `ssc32`): one group move per
//! control step over an `embedded-io` 0.6 [`Write`].

use core::fmt::Write as _;

use embedded_io::Write;

use super::{DriverError, ServoCalibration};
use crate::error::{f64_of, Error, Joint};
use crate::hal::{ErrorType, JointActuators};
use crate::mapping::LegMotion;
use crate::scalar::Real;

/// The longest command: 32 channels of `#31P2500` and `T65535\r`.
const MAX_COMMAND: usize = 32 * 8 + 7;

/// The servos of an `N`-legged robot on an SSC-32: [`JointActuators`] through a
/// [`ServoCalibration`] (every joint on board 0, channels 0..32).
///
/// Each step sends one group move, `#<ch>P<µs>` for every joint in leg order and then
/// `T<ms>\r`: the controller starts all the servos together and brings them to their targets in
/// `T` milliseconds. With `T` equal to the control period (20 ms at 50 Hz) the servos move
/// smoothly from command to command instead of jumping and waiting. Every target is checked
/// before anything is written.
///
/// # Example
/// ```
/// use hexapose::drivers::{Channel, ServoCalibration, ServoJoint, Ssc32};
/// use hexapose::hal::JointActuators;
/// use hexapose::LegMotion;
///
/// let cal = ServoCalibration::<f64, 1>::from_fn(|_, j| {
///     ServoJoint::from_degrees(Channel::new(0, 4 + j.index() as u8), 1500.0, 10.0, 600.0, 2400.0)
/// })?;
/// let mut ssc = Ssc32::new(Vec::new(), cal, 20)?; // a Vec<u8> is an embedded-io writer
/// let mut target = LegMotion::default();
/// target.joints.x = 12.5f64.to_radians();
/// ssc.write_joints(&[target]).map_err(|e| e.to_string())?;
/// assert_eq!(ssc.port(), b"#4P1625#5P1500#6P1500T20\r");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Ssc32<W, T, const N: usize> {
    port: W,
    calibration: ServoCalibration<T, N>,
    move_ms: u16,
}

impl<W: Write, T: Real, const N: usize> Ssc32<W, T, N> {
    /// An SSC-32 on `port` whose group moves take `move_ms` milliseconds: the control period.
    ///
    /// # Errors
    /// [`Error::InvalidCalibration`] for a joint not on board 0, channels 0..32, or a pulse
    /// range beyond the SSC-32's 500 to 2500 µs; [`Error::InvalidParameter`] for a move time
    /// of 0 ms.
    pub fn new(port: W, calibration: ServoCalibration<T, N>, move_ms: u16) -> Result<Self, Error> {
        calibration.check_channels(1, 32)?;
        for (i, leg) in calibration.joints().iter().enumerate() {
            for (j, joint) in leg.iter().enumerate() {
                let (min, max) = (f64_of(joint.min_us), f64_of(joint.max_us));
                if min < 500.0 || max > 2500.0 {
                    return Err(Error::InvalidCalibration {
                        leg: i + 1,
                        joint: Joint::ALL[j],
                        field: if min < 500.0 { "min_us" } else { "max_us" },
                        reason: "is outside the SSC-32's 500 to 2500 µs",
                        value: if min < 500.0 { min } else { max },
                    });
                }
            }
        }
        let mut ssc = Ssc32 {
            port,
            calibration,
            move_ms: 1,
        };
        ssc.set_move_time(move_ms)?;
        Ok(ssc)
    }

    /// Sets the time each group move takes (ms): the control period.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for 0 ms.
    pub fn set_move_time(&mut self, move_ms: u16) -> Result<(), Error> {
        if move_ms == 0 {
            return Err(Error::InvalidParameter {
                name: "SSC-32 move time",
                reason: "must be at least 1 ms (the control period)",
                value: 0.0,
            });
        }
        self.move_ms = move_ms;
        Ok(())
    }

    /// The time each group move takes (ms).
    pub fn move_time(&self) -> u16 {
        self.move_ms
    }

    /// The calibration in use.
    pub fn calibration(&self) -> &ServoCalibration<T, N> {
        &self.calibration
    }

    /// The port.
    pub fn port(&self) -> &W {
        &self.port
    }

    /// Gives back the port.
    pub fn release(self) -> W {
        self.port
    }
}

/// A `core::fmt::Write` into a fixed buffer.
struct Buffer {
    bytes: [u8; MAX_COMMAND],
    len: usize,
}

impl core::fmt::Write for Buffer {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let end = self.len + s.len();
        let dst = self.bytes.get_mut(self.len..end).ok_or(core::fmt::Error)?;
        dst.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

impl<W: Write, T, const N: usize> ErrorType for Ssc32<W, T, N> {
    type Error = DriverError<W::Error>;
}

impl<W: Write, T: Real, const N: usize> JointActuators<T, N> for Ssc32<W, T, N> {
    fn write_joints(&mut self, targets: &[LegMotion<T>; N]) -> Result<(), Self::Error> {
        let pulses = self.calibration.pulses_us(targets)?;
        let mut buf = Buffer {
            bytes: [0; MAX_COMMAND],
            len: 0,
        };
        let overflow = || {
            DriverError::Refused(Error::Degenerate {
                what: "SSC-32 command longer than 32 channels",
            })
        };
        for (leg, p) in self.calibration.joints().iter().zip(&pulses) {
            for (joint, us) in leg.iter().zip(p) {
                // The range check keeps the pulse within 500..2500 µs.
                let us = f64_of(us.round()) as u32;
                write!(buf, "#{}P{us}", joint.channel.index).map_err(|_| overflow())?;
            }
        }
        write!(buf, "T{}\r", self.move_ms).map_err(|_| overflow())?;
        self.port
            .write_all(&buf.bytes[..buf.len])
            .map_err(DriverError::Bus)?;
        self.port.flush().map_err(DriverError::Bus)
    }
}
