//! PCA9685 PWM boards driving hobby servos (feature `pca9685`), on the `pwm-pca9685` crate over
//! any `embedded-hal` 1.0 I²C bus.

use embedded_hal::delay::DelayNs;
use embedded_hal::i2c::I2c;
use pwm_pca9685::{ChannelOnOffControl, Pca9685};

use super::{DriverError, ServoCalibration};
use crate::error::{f64_of, Error, Joint};
use crate::hal::{ErrorType, JointActuators};
use crate::mapping::LegMotion;
use crate::scalar::{c, Real};

/// The PWM frame of a PCA9685: its oscillator and the servo frame rate.
///
/// The prescale is `round(oscillator_hz / (4096 · frame_hz)) − 1` (the datasheet's formula):
/// 121 for the internal 25 MHz oscillator at 50 Hz. Boards whose oscillator runs off its
/// nominal frequency (many clones run at 26 to 27 MHz: measure the frame with an oscilloscope,
/// or a pulse of known width) get their measured `oscillator_hz`, or a `prescale` given outright.
///
/// # Example
/// ```
/// use hexapose::drivers::PwmConfig;
/// let nominal = PwmConfig::default();
/// assert_eq!(nominal.prescale(), Ok(121));
/// assert!((nominal.us_per_tick().unwrap() - 4.88).abs() < 1e-9);
/// let clone = PwmConfig { oscillator_hz: 26_600_000, ..PwmConfig::default() };
/// assert_eq!(clone.prescale(), Ok(129));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PwmConfig {
    /// The oscillator's frequency (Hz); 25 MHz for the internal one.
    pub oscillator_hz: u32,
    /// The servo frame rate (Hz); 50 for hobby servos.
    pub frame_hz: u32,
    /// The prescale to use instead of the one computed from the two above.
    pub prescale: Option<u8>,
}

impl Default for PwmConfig {
    /// 25 MHz, 50 Hz, the prescale computed (121).
    fn default() -> Self {
        PwmConfig {
            oscillator_hz: 25_000_000,
            frame_hz: 50,
            prescale: None,
        }
    }
}

impl PwmConfig {
    /// The PRE_SCALE register value.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a zero frame rate or oscillator, or a prescale outside
    /// the chip's 3..=255 (frame rates of about 24 to 1526 Hz at 25 MHz).
    pub fn prescale(&self) -> Result<u8, Error> {
        if let Some(p) = self.prescale {
            return if p >= 3 {
                Ok(p)
            } else {
                Err(Error::InvalidParameter {
                    name: "PCA9685 prescale",
                    reason: "must be 3 to 255",
                    value: f64::from(p),
                })
            };
        }
        if self.frame_hz == 0 || self.oscillator_hz == 0 {
            return Err(Error::InvalidParameter {
                name: "PCA9685 frame_hz and oscillator_hz",
                reason: "must be positive",
                value: 0.0,
            });
        }
        let div = 4096 * u64::from(self.frame_hz);
        let p = (u64::from(self.oscillator_hz) + div / 2) / div;
        match u8::try_from(p.saturating_sub(1)) {
            Ok(p) if p >= 3 => Ok(p),
            _ => Err(Error::InvalidParameter {
                name: "PCA9685 frame_hz",
                reason: "gives a prescale outside 3 to 255 (about 24 to 1526 Hz at 25 MHz)",
                value: f64::from(self.frame_hz),
            }),
        }
    }

    /// One count of the 12-bit PWM counter (µs): `(prescale + 1) / oscillator_hz`.
    ///
    /// # Errors
    /// As [`prescale`](Self::prescale), and for a zero oscillator.
    pub fn us_per_tick(&self) -> Result<f64, Error> {
        let p = self.prescale()?;
        if self.oscillator_hz == 0 {
            return Err(Error::InvalidParameter {
                name: "PCA9685 oscillator_hz",
                reason: "must be positive",
                value: 0.0,
            });
        }
        Ok((f64::from(p) + 1.0) * 1e6 / f64::from(self.oscillator_hz))
    }
}

/// The servos of an `N`-legged robot on `B` PCA9685 boards: [`JointActuators`] through a
/// [`ServoCalibration`].
///
/// Each step writes every channel of every board, one auto-increment transaction of 65 bytes
/// per board (LED0_ON_L to LED15_OFF_H); the chip changes its outputs at the transaction's
/// STOP, so a board's servos all move in the same PWM frame. Channels no joint uses are held
/// full off. Every target is checked against the calibration first; a refused one sends
/// nothing to any board.
///
/// Boards on one bus: each needs its own handle on the bus (on Linux, open the `I2cdev` once per
/// board; on a microcontroller, share the bus with `embedded-hal-bus`).
///
/// # Example
/// ```
/// use embedded_hal_mock::eh1::{delay::NoopDelay, i2c::{Mock, Transaction}};
/// use hexapose::drivers::{Channel, Pca9685Servos, PwmConfig, ServoCalibration, ServoJoint};
/// use hexapose::hal::JointActuators;
/// use hexapose::LegMotion;
///
/// // One leg on channels 0-2 of a board at 0x40: 1500 µs at 0, 600 µs/rad.
/// let cal = ServoCalibration::<f64, 1>::from_fn(|_, j| ServoJoint {
///     channel: Channel::new(0, j.index() as u8),
///     zero_us: 1500.0,
///     us_per_rad: 600.0,
///     min_us: 600.0,
///     max_us: 2400.0,
/// })?;
/// let mut burst = vec![0x06];
/// for ch in 0..16 {
///     // 1500 µs is 307 counts of 4.88 µs; unused channels full off (bit 4 of LEDn_OFF_H).
///     burst.extend(if ch < 3 { [0, 0, 0x33, 0x01] } else { [0, 0, 0, 0x10] });
/// }
/// let i2c = Mock::new(&[
///     Transaction::write(0x40, vec![0x00, 0x11]), // MODE1: SLEEP (and ALLCALL)
///     Transaction::write(0x40, vec![0xFE, 121]),  // PRE_SCALE for 50 Hz
///     Transaction::write(0x40, vec![0x00, 0x01]), // MODE1: awake
///     Transaction::write_read(0x40, vec![0x00], vec![0x01]), // RESTART not set
///     Transaction::write(0x40, vec![0x00, 0x21]), // MODE1: auto-increment
///     Transaction::write(0x40, burst),
/// ]);
/// let mut servos = Pca9685Servos::new([(i2c, 0x40)], cal, PwmConfig::default(), &mut NoopDelay)
///     .map_err(|e| e.to_string())?;
/// servos.write_joints(&[LegMotion::default()]).map_err(|e| e.to_string())?;
/// for mut bus in servos.release() {
///     bus.done();
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Pca9685Servos<I2C, T, const N: usize, const B: usize> {
    boards: [Pca9685<I2C>; B],
    calibration: ServoCalibration<T, N>,
    us_per_tick: T,
}

/// The bus error of [`Pca9685Servos`].
pub type Pca9685Error<E> = DriverError<pwm_pca9685::Error<E>>;

impl<I2C, E, T, const N: usize, const B: usize> Pca9685Servos<I2C, T, N, B>
where
    I2C: I2c<Error = E>,
    E: core::fmt::Debug,
    T: Real,
{
    /// Sets up `B` boards, each given as its bus and 7-bit address (0x40 to 0x7F; 0x40 with no
    /// address jumper), for the servos of `calibration`, whose `board` numbers index `boards`.
    ///
    /// Each board is put to sleep (MODE1 SLEEP), its PRE_SCALE set, woken, and after the 500 µs
    /// the oscillator needs, restarted where its RESTART bit says PWM was running before.
    ///
    /// # Errors
    /// [`DriverError::Refused`] with an [`Error::InvalidCalibration`] for a joint on a board or
    /// channel that is not there (channels 0..16) or whose longest pulse does not fit in the
    /// PWM frame, or an [`Error::InvalidParameter`] for a bad [`PwmConfig`], before anything is
    /// sent; [`DriverError::Bus`] when a board does not answer or the address is invalid.
    pub fn new(
        boards: [(I2C, u8); B],
        calibration: ServoCalibration<T, N>,
        config: PwmConfig,
        delay: &mut impl DelayNs,
    ) -> Result<Self, Pca9685Error<E>> {
        let prescale = config.prescale()?;
        let us_per_tick = config.us_per_tick()?;
        calibration.check_channels(B, 16)?;
        for (i, leg) in calibration.joints().iter().enumerate() {
            for (j, joint) in leg.iter().enumerate() {
                if f64_of(joint.max_us) / us_per_tick > 4095.0 {
                    return Err(DriverError::Refused(Error::InvalidCalibration {
                        leg: i + 1,
                        joint: Joint::ALL[j],
                        field: "max_us",
                        reason: "is longer than the PCA9685's PWM frame: lower frame_hz",
                        value: f64_of(joint.max_us),
                    }));
                }
            }
        }
        let mut made: [Option<Pca9685<I2C>>; B] = [const { None }; B];
        for (slot, (bus, address)) in made.iter_mut().zip(boards) {
            let mut pca = Pca9685::new(bus, address).map_err(DriverError::Bus)?;
            pca.disable().map_err(DriverError::Bus)?;
            pca.set_prescale(prescale).map_err(DriverError::Bus)?;
            pca.enable().map_err(DriverError::Bus)?;
            delay.delay_us(500);
            pca.restart(delay).map_err(DriverError::Bus)?;
            *slot = Some(pca);
        }
        #[allow(clippy::expect_used)] // the loop above fills every slot or returns
        let boards = made.map(|b| b.expect("every board is set up"));
        Ok(Pca9685Servos {
            boards,
            calibration,
            us_per_tick: c(us_per_tick),
        })
    }

    /// The calibration in use.
    pub fn calibration(&self) -> &ServoCalibration<T, N> {
        &self.calibration
    }

    /// One count of the PWM counter (µs).
    pub fn us_per_tick(&self) -> T {
        self.us_per_tick
    }

    /// The PWM counts (the LEDn_OFF value, with LEDn_ON at 0) for a pulse width (µs), to the
    /// nearest count.
    pub fn ticks(&self, pulse_us: T) -> u16 {
        let t = f64_of((pulse_us / self.us_per_tick).round());
        // The calibration keeps every accepted pulse inside the frame (checked in `new`).
        t.clamp(0.0, 4095.0) as u16
    }

    /// Puts every board to sleep (MODE1 SLEEP): the outputs stop, and the servos go limp.
    ///
    /// # Errors
    /// [`DriverError::Bus`] when a board does not answer.
    pub fn sleep(&mut self) -> Result<(), Pca9685Error<E>> {
        for b in &mut self.boards {
            b.disable().map_err(DriverError::Bus)?;
        }
        Ok(())
    }

    /// Gives back the buses.
    pub fn release(self) -> [I2C; B] {
        self.boards.map(Pca9685::destroy)
    }
}

impl<I2C, E, T, const N: usize, const B: usize> ErrorType for Pca9685Servos<I2C, T, N, B>
where
    E: core::fmt::Debug,
    I2C: I2c<Error = E>,
{
    type Error = Pca9685Error<E>;
}

impl<I2C, E, T, const N: usize, const B: usize> JointActuators<T, N> for Pca9685Servos<I2C, T, N, B>
where
    I2C: I2c<Error = E>,
    E: core::fmt::Debug,
    T: Real,
{
    fn write_joints(&mut self, targets: &[LegMotion<T>; N]) -> Result<(), Self::Error> {
        let pulses = self.calibration.pulses_us(targets)?;
        let off = ChannelOnOffControl {
            full_off: true,
            ..ChannelOnOffControl::default()
        };
        let mut frames = [[off; 16]; B];
        for (i, leg) in self.calibration.joints().iter().enumerate() {
            for (j, joint) in leg.iter().enumerate() {
                let ch = joint.channel;
                frames[usize::from(ch.board)][usize::from(ch.index)] = ChannelOnOffControl {
                    on: 0,
                    off: self.ticks(pulses[i][j]),
                    full_on: false,
                    full_off: false,
                };
            }
        }
        for (board, frame) in self.boards.iter_mut().zip(&frames) {
            board.set_all_channels(frame).map_err(DriverError::Bus)?;
        }
        Ok(())
    }
}
