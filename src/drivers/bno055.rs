//! The Bosch BNO055 IMU (feature `bno055`) as an [`AttitudeSensor`], on the `bno055` crate over
//! an `embedded-hal` 1.0 I²C bus.
//!
//! # Frames and mounting
//! In a fusion mode the BNO055 reports the rotation from its own axes to its world frame (z up;
//! in NDOF, y toward magnetic north; in IMU mode, the heading it started with). The crate's body
//! frame is x right, y forward, z up from the body, so with the chip flat on the body, its x to
//! the right and its y forward (the breakout's printed axes; the chip's default P1 placement),
//! the quaternion is the body-to-world rotation as it is, and the gyro rates are body rates. For
//! another mounting, set the chip's own axis remap and signs
//! (`Bno055::set_axis_remap`, `set_axis_sign`) so that its axes read as x right, y forward,
//! z up, before handing it over. The yaw is then the BNO055's heading, counter-clockwise.

use embedded_hal::i2c::I2c;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::DriverError;
use crate::attitude::Attitude;
use crate::hal::{AttitudeSensor, ErrorType, ImuReading, Instant};
use crate::scalar::{c, Real};

pub use bno055::BNO055CalibrationStatus as CalibrationStatus;

/// The calibration levels (0 to 3, as the CALIB_STAT register gives them) below which a reading
/// is refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RequiredCalibration {
    /// The fusion system's level.
    pub sys: u8,
    /// The gyroscope's level.
    pub gyr: u8,
    /// The accelerometer's level.
    pub acc: u8,
    /// The magnetometer's level (0 in IMU mode, which does not use it).
    pub mag: u8,
}

impl Default for RequiredCalibration {
    /// The fusion system and the gyroscope at least at level 1.
    fn default() -> Self {
        RequiredCalibration {
            sys: 1,
            gyr: 1,
            acc: 0,
            mag: 0,
        }
    }
}

/// A BNO055 in a fusion mode (NDOF, IMU, ...) as an [`AttitudeSensor`]: the fused
/// orientation as an [`Attitude`], the gyro rates (rad/s, body frame) and the time of the
/// reading from a clock of your own (`FnMut() -> Instant`, on the controller's clock).
///
/// Each reading first reads the calibration status; below [`RequiredCalibration`] it is
/// [`DriverError::Reply`] with [`ReplyKind::Status`](super::ReplyKind::Status) carrying the
/// CALIB_STAT byte (and `id` 0), never a silent zero, and so is an I²C error ([`DriverError::Bus`]) or a
/// chip not in a fusion mode.
pub struct Bno055Imu<I2C, C> {
    imu: bno055::Bno055<I2C>,
    clock: C,
    required: RequiredCalibration,
}

impl<I2C, C> core::fmt::Debug for Bno055Imu<I2C, C> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Bno055Imu")
            .field("required", &self.required)
            .finish_non_exhaustive()
    }
}

/// The bus error of [`Bno055Imu`].
pub type Bno055Error<E> = DriverError<bno055::Error<E>>;

impl<I2C, E, C> Bno055Imu<I2C, C>
where
    I2C: I2c<Error = E>,
    E: core::fmt::Debug,
    C: FnMut() -> Instant,
{
    /// An initialised BNO055 (`init` done, a fusion mode set) and the clock that stamps its
    /// readings.
    pub fn new(imu: bno055::Bno055<I2C>, clock: C) -> Self {
        Bno055Imu {
            imu,
            clock,
            required: RequiredCalibration::default(),
        }
    }

    /// Sets the calibration levels a reading needs.
    pub fn with_required_calibration(mut self, required: RequiredCalibration) -> Self {
        self.required = required;
        self
    }

    /// The chip's calibration status.
    ///
    /// # Errors
    /// [`DriverError::Bus`] on an I²C error.
    pub fn calibration_status(&mut self) -> Result<CalibrationStatus, Bno055Error<E>> {
        self.imu.get_calibration_status().map_err(DriverError::Bus)
    }

    /// The `bno055` driver, for its other registers.
    pub fn sensor(&mut self) -> &mut bno055::Bno055<I2C> {
        &mut self.imu
    }

    /// Gives back the `bno055` driver.
    pub fn release(self) -> bno055::Bno055<I2C> {
        self.imu
    }
}

impl<I2C, E, C> ErrorType for Bno055Imu<I2C, C>
where
    I2C: I2c<Error = E>,
    E: core::fmt::Debug,
{
    type Error = Bno055Error<E>;
}

impl<I2C, E, C, T> AttitudeSensor<T> for Bno055Imu<I2C, C>
where
    I2C: I2c<Error = E>,
    E: core::fmt::Debug,
    C: FnMut() -> Instant,
    T: Real,
{
    fn read_attitude(&mut self) -> Result<ImuReading<T>, Self::Error> {
        let s = self.calibration_status()?;
        let r = self.required;
        if s.sys < r.sys || s.gyr < r.gyr || s.acc < r.acc || s.mag < r.mag {
            let byte = (s.sys << 6) | (s.gyr << 4) | (s.acc << 2) | s.mag;
            return Err(DriverError::Reply(super::ReplyKind::Status {
                id: 0,
                error: byte,
            }));
        }
        let q = self.imu.quaternion().map_err(DriverError::Bus)?;
        let g = self.imu.gyro_data().map_err(DriverError::Bus)?;
        let time = (self.clock)();
        let q = Quaternion::new(
            c::<T>(f64::from(q.s)),
            c(f64::from(q.v.x)),
            c(f64::from(q.v.y)),
            c(f64::from(q.v.z)),
        );
        if q.norm() < c(0.5) {
            // An all-zero quaternion is what the chip gives before fusion starts.
            return Err(DriverError::Reply(super::ReplyKind::Malformed));
        }
        let deg = c::<T>(core::f64::consts::PI / 180.0);
        Ok(ImuReading {
            attitude: Attitude::from_quaternion(&UnitQuaternion::from_quaternion(q)),
            angular_velocity: Vector3::new(
                c::<T>(f64::from(g.x)),
                c(f64::from(g.y)),
                c(f64::from(g.z)),
            ) * deg,
            time,
        })
    }
}
