//! Hardware abstraction: the thin traits through which the
//! [`PostureController`](crate::control::PostureController) talks to a robot (the closed loop of
//! the paper's Fig. 9).
//!
//! They follow the conventions of `embedded-hal` 1.0:
//!
//! - every driver names its error type once, through [`ErrorType`]; the error implements
//!   [`Error`], which is `Debug` plus a [`kind`](Error::kind) that classifies it as a
//!   [`DriverFault`], so generic code can react without knowing the driver;
//! - every method takes `&mut self` and is fallible;
//! - every trait is implemented for `&mut D` whenever it is for `D`, so a caller can lend a
//!   driver without giving it away;
//! - nothing here allocates, needs `std`, or names a bus or a chip: a PCA9685 all-channel write,
//!   a Dynamixel sync write or the simulated robot of the `sim` module (feature `sim`) are all just
//!   implementations.
//!
//! The traits are [`JointActuators`] (one synchronised write of every leg's joint targets),
//! [`JointSensors`] (the measured joint angles, for servos that report them) and
//! [`AttitudeSensor`] (the IMU: attitude, angular velocity and a timestamp).
//!
//! Time is an [`Instant`]: a count since an epoch in integers, as embedded clocks keep it, never
//! an absolute float (a wrapping 32-bit counter goes through [`WrappingTicks`]).
//!
//! # Example: a toy driver
//! ```
//! use hexapose::hal::{self, AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators, JointSensors};
//! use hexapose::{Attitude, DriverFault, LegMotion};
//! use hexapose::nalgebra::Vector3;
//!
//! /// A pretend servo board and IMU that remember what they were told.
//! struct Toy {
//!     angles: [Vector3<f64>; 6],
//!     /// When the toy's IMU last sampled.
//!     sampled: Instant,
//!     unplugged: bool,
//! }
//!
//! /// The toy's own error type; `kind()` classifies it for the controller.
//! #[derive(Debug)]
//! enum ToyError {
//!     Unplugged,
//! }
//!
//! impl hal::Error for ToyError {
//!     fn kind(&self) -> DriverFault {
//!         match self {
//!             ToyError::Unplugged => DriverFault::Communication,
//!         }
//!     }
//! }
//!
//! impl ErrorType for Toy {
//!     type Error = ToyError;
//! }
//!
//! impl JointActuators<f64, 6> for Toy {
//!     fn write_joints(&mut self, targets: &[LegMotion<f64>; 6]) -> Result<(), ToyError> {
//!         if self.unplugged {
//!             return Err(ToyError::Unplugged);
//!         }
//!         // A real driver would send one sync-write frame here.
//!         for (a, t) in self.angles.iter_mut().zip(targets) {
//!             *a = t.joints;
//!         }
//!         Ok(())
//!     }
//! }
//!
//! impl JointSensors<f64, 6> for Toy {
//!     fn read_joints(&mut self) -> Result<[Vector3<f64>; 6], ToyError> {
//!         Ok(self.angles)
//!     }
//! }
//!
//! impl AttitudeSensor<f64> for Toy {
//!     fn read_attitude(&mut self) -> Result<ImuReading<f64>, ToyError> {
//!         Ok(ImuReading {
//!             attitude: Attitude::zero(),
//!             angular_velocity: Vector3::zeros(),
//!             time: self.sampled,
//!         })
//!     }
//! }
//!
//! // Generic code sees only the traits, and a `&mut Toy` works wherever a `Toy` does.
//! fn centre_all<A: JointActuators<f64, 6>>(mut a: A) -> Result<(), DriverFault> {
//!     a.write_joints(&[LegMotion::default(); 6]).map_err(|e| hal::Error::kind(&e))
//! }
//!
//! let mut toy = Toy {
//!     angles: [Vector3::new(0.1, 0.2, -1.5); 6],
//!     sampled: Instant::EPOCH,
//!     unplugged: false,
//! };
//! centre_all(&mut toy).unwrap();
//! assert_eq!(toy.read_joints().unwrap()[3], Vector3::zeros());
//! toy.unplugged = true;
//! assert_eq!(centre_all(&mut toy), Err(DriverFault::Communication));
//! ```

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::DriverFault;
use crate::mapping::LegMotion;
use crate::scalar::{all_finite, Real};

mod time;
pub use time::{Instant, WrappingTicks};

/// A driver error: `Debug`, plus a [`kind`](Error::kind) that classifies it.
///
/// As in `embedded-hal`, the driver keeps its own error type (with whatever detail it likes)
/// and generic code reads only the kind.
pub trait Error: core::fmt::Debug {
    /// What kind of failure this is.
    fn kind(&self) -> DriverFault;
}

impl Error for core::convert::Infallible {
    fn kind(&self) -> DriverFault {
        match *self {}
    }
}

/// A driver that has nothing more to say than the kind of its failure can use [`DriverFault`]
/// itself as its error type.
impl Error for DriverFault {
    fn kind(&self) -> DriverFault {
        *self
    }
}

/// The error type of a driver, shared by every hal trait it implements.
pub trait ErrorType {
    /// The driver's error.
    type Error: Error;
}

impl<D: ErrorType + ?Sized> ErrorType for &mut D {
    type Error = D::Error;
}

/// Which hal device failed: the `device` of [`Error::Driver`](crate::Error::Driver), one
/// variant for each hal trait.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Device {
    /// The joint servos, written through [`JointActuators::write_joints`].
    JointActuators,
    /// The joint angle sensors, read through [`JointSensors::read_joints`].
    JointSensors,
    /// The IMU, read through [`AttitudeSensor::read_attitude`].
    AttitudeSensor,
}

impl Device {
    /// The lower-case name used in messages: `joint actuators`, `joint sensors`,
    /// `attitude sensor`.
    pub const fn name(self) -> &'static str {
        match self {
            Device::JointActuators => "joint actuators",
            Device::JointSensors => "joint sensors",
            Device::AttitudeSensor => "attitude sensor",
        }
    }
}

impl core::fmt::Display for Device {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The joint servos of all `N` legs, written in one synchronised command.
///
/// Each leg's target is a [`LegMotion`]: the joint angles (rad) to go to and the joint rates
/// (rad/s) the controller expects there, as a feed-forward for servos that take one (a driver
/// for plain position servos ignores the rates). The order of the legs is the robot's.
///
/// An implementation should send all the targets as one frame (a PCA9685 all-channel write, a
/// Dynamixel sync write), so that every joint changes at the same instant. It should not clamp
/// or reinterpret the targets: the controller already keeps them inside the joint limits.
pub trait JointActuators<T: Real, const N: usize>: ErrorType {
    /// Sends every leg's joint targets in one synchronised command.
    ///
    /// # Errors
    /// The driver's own error when the command could not be delivered.
    fn write_joints(&mut self, targets: &[LegMotion<T>; N]) -> Result<(), Self::Error>;
}

impl<D: JointActuators<T, N> + ?Sized, T: Real, const N: usize> JointActuators<T, N> for &mut D {
    fn write_joints(&mut self, targets: &[LegMotion<T>; N]) -> Result<(), Self::Error> {
        D::write_joints(self, targets)
    }
}

/// The measured joint angles of all `N` legs, for servos that report them.
pub trait JointSensors<T: Real, const N: usize>: ErrorType {
    /// Reads every leg's joint angles (θ1, θ2, θ3) (rad), in the robot's leg order.
    ///
    /// # Errors
    /// The driver's own error when the angles could not be read.
    fn read_joints(&mut self) -> Result<[Vector3<T>; N], Self::Error>;
}

impl<D: JointSensors<T, N> + ?Sized, T: Real, const N: usize> JointSensors<T, N> for &mut D {
    fn read_joints(&mut self) -> Result<[Vector3<T>; N], Self::Error> {
        D::read_joints(self)
    }
}

/// One reading of an attitude sensor (an IMU such as the paper's HI219M).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuReading<T> {
    /// The body's attitude E = [α, β, γ] in the crate's convention (R = Rz(α)·Rx(β)·Ry(γ)).
    pub attitude: Attitude<T>,
    /// The body's angular velocity in the **body** frame (rad/s), as a gyroscope measures it.
    pub angular_velocity: Vector3<T>,
    /// The instant the reading describes, on the controller's clock: the clock whose instants
    /// the caller passes to [`PostureController::step`](crate::control::PostureController::step).
    /// That is when the sensor sampled, not when the driver read the packet: a driver that
    /// knows its sensor's latency subtracts it here.
    pub time: Instant,
}

impl<T: Real> ImuReading<T> {
    /// `true` when the attitude and the angular velocity are finite (an [`Instant`] always is).
    pub fn is_finite(&self) -> bool {
        self.attitude.is_finite() && all_finite(&self.angular_velocity)
    }

    /// The angular velocity in the world frame: `ω = R·ω_B` (rad/s).
    pub fn world_angular_velocity(&self) -> Vector3<T> {
        self.attitude.matrix() * self.angular_velocity
    }

    /// The Euler rates (α̇, β̇, γ̇) (rad/s) that this angular velocity means at this attitude,
    /// inverting [`Attitude::angular_velocity`]; `None` at gimbal lock (pitch ±90°) or for a
    /// non-finite reading.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{hal::{ImuReading, Instant}, Attitude};
    /// let e = Attitude::new(0.1, 0.3, -0.2);
    /// let rates = Attitude::new(0.05, -0.4, 0.2);
    /// let reading = ImuReading {
    ///     attitude: e,
    ///     angular_velocity: e.matrix().transpose() * e.angular_velocity(&rates),
    ///     time: Instant::EPOCH,
    /// };
    /// let back = reading.attitude_rates().unwrap();
    /// assert_relative_eq!(back.to_vector(), rates.to_vector(), epsilon = 1e-12);
    /// ```
    pub fn attitude_rates(&self) -> Option<Attitude<T>> {
        if !self.is_finite() {
            return None;
        }
        let m = self.attitude.euler_rate_matrix();
        if m.determinant().abs() <= T::default_epsilon().sqrt() {
            return None;
        }
        let rates = m.try_inverse()? * self.world_angular_velocity();
        Some(Attitude::from_vector(&rates))
    }
}

/// An attitude sensor (IMU).
pub trait AttitudeSensor<T: Real>: ErrorType {
    /// The latest reading. A sensor slower than the control loop may return the same reading
    /// again (with the same timestamp); the controller judges its age.
    ///
    /// # Errors
    /// The driver's own error when nothing could be read.
    fn read_attitude(&mut self) -> Result<ImuReading<T>, Self::Error>;
}

impl<D: AttitudeSensor<T> + ?Sized, T: Real> AttitudeSensor<T> for &mut D {
    fn read_attitude(&mut self) -> Result<ImuReading<T>, Self::Error> {
        D::read_attitude(self)
    }
}

/// Separate drivers used as one: `actuators` for [`JointActuators`], `imu` for
/// [`AttitudeSensor`], and `joints` for [`JointSensors`], so that separate drivers (a servo
/// board and an IMU on another bus) can be handed to the controller together. Their errors are
/// kept apart in [`RigError`].
///
/// # Example
/// ```
/// use hexapose::hal::{AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators, Rig};
/// use hexapose::{Attitude, DriverFault, LegMotion};
///
/// struct Servos;
/// impl ErrorType for Servos { type Error = DriverFault; }
/// impl JointActuators<f64, 6> for Servos {
///     fn write_joints(&mut self, _: &[LegMotion<f64>; 6]) -> Result<(), DriverFault> { Ok(()) }
/// }
/// struct Imu;
/// impl ErrorType for Imu { type Error = core::convert::Infallible; }
/// impl AttitudeSensor<f64> for Imu {
///     fn read_attitude(&mut self) -> Result<ImuReading<f64>, Self::Error> {
///         Ok(ImuReading { attitude: Attitude::zero(), angular_velocity: Default::default(), time: Instant::EPOCH })
///     }
/// }
///
/// let mut rig = Rig { actuators: Servos, imu: Imu, joints: () };
/// rig.write_joints(&[LegMotion::default(); 6]).unwrap();
/// assert_eq!(rig.read_attitude().unwrap().time, Instant::EPOCH);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rig<A, I, J = ()> {
    /// The joint actuators.
    pub actuators: A,
    /// The attitude sensor.
    pub imu: I,
    /// The joint sensors, or `()` when there are none.
    pub joints: J,
}

/// The error of a [`Rig`]: which of its drivers failed, with that driver's error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RigError<A, I, J> {
    /// The joint actuators failed.
    Actuators(A),
    /// The attitude sensor failed.
    Imu(I),
    /// The joint sensors failed.
    Joints(J),
}

impl<A: Error, I: Error, J: Error> Error for RigError<A, I, J> {
    fn kind(&self) -> DriverFault {
        match self {
            RigError::Actuators(e) => e.kind(),
            RigError::Imu(e) => e.kind(),
            RigError::Joints(e) => e.kind(),
        }
    }
}

/// `()` stands for a driver that is not there; it never fails.
impl ErrorType for () {
    type Error = core::convert::Infallible;
}

impl<A: ErrorType, I: ErrorType, J: ErrorType> ErrorType for Rig<A, I, J> {
    type Error = RigError<A::Error, I::Error, J::Error>;
}

impl<T: Real, const N: usize, A, I, J> JointActuators<T, N> for Rig<A, I, J>
where
    A: JointActuators<T, N>,
    I: ErrorType,
    J: ErrorType,
{
    fn write_joints(&mut self, targets: &[LegMotion<T>; N]) -> Result<(), Self::Error> {
        self.actuators
            .write_joints(targets)
            .map_err(RigError::Actuators)
    }
}

impl<T: Real, A, I, J> AttitudeSensor<T> for Rig<A, I, J>
where
    A: ErrorType,
    I: AttitudeSensor<T>,
    J: ErrorType,
{
    fn read_attitude(&mut self) -> Result<ImuReading<T>, Self::Error> {
        self.imu.read_attitude().map_err(RigError::Imu)
    }
}

impl<T: Real, const N: usize, A, I, J> JointSensors<T, N> for Rig<A, I, J>
where
    A: ErrorType,
    I: ErrorType,
    J: JointSensors<T, N>,
{
    fn read_joints(&mut self) -> Result<[Vector3<T>; N], Self::Error> {
        self.joints.read_joints().map_err(RigError::Joints)
    }
}
