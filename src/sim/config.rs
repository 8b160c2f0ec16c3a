//! The simulation's configuration: the servos, the body's compliance, the IMU and the feet's
//! contacts, and [`SimConfig`], which holds them all.

use crate::error::Error;

/// The joint servos: one model for all 3·N joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoConfig {
    /// Natural frequency of the position loop (Hz); `f64::INFINITY` makes the servo ideal: its
    /// output is at the set-point at once and reports the set-point's feed-forward rate as its
    /// velocity. Default 8 Hz (a small digital hobby servo).
    pub bandwidth_hz: f64,
    /// Damping ratio of the position loop. Default 0.8.
    pub damping: f64,
    /// Largest motor speed (rad/s); `None` takes each joint's
    /// [`max_rate`](crate::JointLimits::max_rate) from the robot. Default `None`.
    pub max_rate: Option<f64>,
    /// Total backlash between motor and output (rad): the output stays put while the motor
    /// crosses a dead band this wide. Every joint starts in the middle of its dead band.
    /// Default 0.2°.
    pub backlash: f64,
    /// Resolution of the position set-point (rad): set-points are rounded to a multiple of it.
    /// Zero for none. Default 0.1° (a PWM servo's microsecond step).
    pub quantisation: f64,
    /// How much of the commanded feed-forward rate the servo uses, from 0 (a plain position
    /// servo) to 1 (one that takes a velocity with its goal, as a Dynamixel's profile velocity).
    /// Default 1.
    pub rate_feedforward: f64,
}

impl Default for ServoConfig {
    fn default() -> Self {
        ServoConfig {
            bandwidth_hz: 8.0,
            damping: 0.8,
            max_rate: None,
            backlash: 0.2f64.to_radians(),
            quantisation: 0.1f64.to_radians(),
            rate_feedforward: 1.0,
        }
    }
}

impl ServoConfig {
    /// Ideal servos: infinite bandwidth, no backlash, no quantisation.
    ///
    /// # Example
    /// ```
    /// let s = hexapose::sim::ServoConfig::ideal();
    /// assert!(s.bandwidth_hz.is_infinite());
    /// assert_eq!((s.backlash, s.quantisation), (0.0, 0.0));
    /// ```
    pub fn ideal() -> Self {
        ServoConfig {
            bandwidth_hz: f64::INFINITY,
            damping: 1.0,
            max_rate: None,
            backlash: 0.0,
            quantisation: 0.0,
            rate_feedforward: 1.0,
        }
    }

    pub(super) fn is_ideal(&self) -> bool {
        self.bandwidth_hz.is_infinite()
    }
}

/// The body's compliance: a rotational mass-spring-damper between the attitude the legs impose
/// (the rigid fit) and the body's own attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplianceConfig {
    /// Natural frequency (Hz). Default 6 Hz.
    pub frequency_hz: f64,
    /// Damping ratio. Default 0.15 (lightly damped, so it rings visibly).
    pub damping: f64,
}

impl Default for ComplianceConfig {
    fn default() -> Self {
        ComplianceConfig {
            frequency_hz: 6.0,
            damping: 0.15,
        }
    }
}

/// The IMU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuConfig {
    /// Output rate (Hz); `None` gives a fresh, latency-free reading of the current state at
    /// every read. Default 200 Hz (the HI219M outputs up to 1000 Hz).
    pub output_rate_hz: Option<f64>,
    /// Delay from a sample to its delivery (s). The reading's timestamp is the sample's
    /// instant. Default 5 ms.
    pub latency: f64,
    /// Standard deviation of the white noise on each attitude angle (rad). Default 0.02°.
    pub attitude_noise: f64,
    /// Standard deviation of the white noise on each gyro axis (rad/s). Default 0.05°/s.
    pub rate_noise: f64,
    /// Constant bias on (yaw, pitch, roll) (rad). Default (0, 0.05°, −0.05°).
    pub attitude_bias: [f64; 3],
    /// Constant bias on the body-frame gyro axes (rad/s). Default (0.02, −0.02, 0.01)°/s.
    pub rate_bias: [f64; 3],
    /// Seed of the noise. Default 1.
    pub seed: u64,
}

impl Default for ImuConfig {
    fn default() -> Self {
        ImuConfig {
            output_rate_hz: Some(200.0),
            latency: 0.005,
            attitude_noise: 0.02f64.to_radians(),
            rate_noise: 0.05f64.to_radians(),
            attitude_bias: [0.0, 0.05f64.to_radians(), -0.05f64.to_radians()],
            rate_bias: [0.02, -0.02, 0.01].map(f64::to_radians),
            seed: 1,
        }
    }
}

impl ImuConfig {
    /// An ideal IMU: the exact current state at every read.
    ///
    /// # Example
    /// ```
    /// let imu = hexapose::sim::ImuConfig::ideal();
    /// assert_eq!(imu.output_rate_hz, None);
    /// assert_eq!((imu.latency, imu.attitude_noise, imu.rate_noise), (0.0, 0.0, 0.0));
    /// ```
    pub fn ideal() -> Self {
        ImuConfig {
            output_rate_hz: None,
            latency: 0.0,
            attitude_noise: 0.0,
            rate_noise: 0.0,
            attitude_bias: [0.0; 3],
            rate_bias: [0.0; 3],
            seed: 1,
        }
    }
}

/// The feet's contact with the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactConfig {
    /// How far a leg must pull its foot up from its contact point (m), along the ground normal
    /// and after the fit, before the foot is released (as long as more than three feet carry the
    /// body). Default 0.02 mm; zero for rigid feet.
    pub release_tolerance: f64,
    /// A foot that comes down within this distance (m) of where it left the ground lands on
    /// that same point (static friction); farther away it lands where it meets the ground
    /// plane. Default 5 mm.
    pub slip_radius: f64,
}

impl Default for ContactConfig {
    fn default() -> Self {
        ContactConfig {
            release_tolerance: 2e-5,
            slip_radius: 0.005,
        }
    }
}

/// Everything the simulation needs besides the robot, with named fields and a [`Default`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// The servos.
    pub servo: ServoConfig,
    /// The body's compliance; `None` for a rigid body that follows the fit exactly.
    pub compliance: Option<ComplianceConfig>,
    /// The IMU.
    pub imu: ImuConfig,
    /// The feet's contacts.
    pub contact: ContactConfig,
    /// The longest integration sub-step (s). Default 0.5 ms.
    pub max_substep: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            servo: ServoConfig::default(),
            compliance: Some(ComplianceConfig::default()),
            imu: ImuConfig::default(),
            contact: ContactConfig::default(),
            max_substep: 5e-4,
        }
    }
}

impl SimConfig {
    /// Ideal servos, a rigid body, rigid contacts and an ideal IMU: the simulated attitude is
    /// exactly the rigid fit of the commanded legs.
    ///
    /// # Example
    /// ```
    /// let cfg = hexapose::sim::SimConfig::ideal();
    /// assert!(cfg.compliance.is_none());
    /// assert_eq!(cfg.imu.attitude_noise, 0.0);
    /// ```
    pub fn ideal() -> Self {
        SimConfig {
            servo: ServoConfig::ideal(),
            compliance: None,
            imu: ImuConfig::ideal(),
            contact: ContactConfig {
                // Rigid feet, but not a knife edge: a picometre absorbs the fit's rounding, so a
                // foot is released only when its leg really pulls it up.
                release_tolerance: 1e-12,
                slip_radius: 0.005,
            },
            max_substep: 5e-4,
        }
    }

    pub(super) fn validate(&self) -> Result<(), Error> {
        let bad = |name: &'static str, reason: &'static str, value: f64| {
            Err(Error::InvalidParameter {
                name,
                reason,
                value,
            })
        };
        let s = &self.servo;
        if s.bandwidth_hz.is_nan() || s.bandwidth_hz <= 0.0 {
            return bad("servo bandwidth", "must be positive", s.bandwidth_hz);
        }
        if !s.damping.is_finite() || s.damping <= 0.0 {
            return bad("servo damping", "must be positive and finite", s.damping);
        }
        if let Some(r) = s.max_rate {
            if r.is_nan() || r <= 0.0 {
                return bad("servo max rate", "must be positive", r);
            }
        }
        for (name, v) in [
            ("servo backlash", s.backlash),
            ("servo quantisation", s.quantisation),
            ("IMU latency", self.imu.latency),
            ("IMU attitude noise", self.imu.attitude_noise),
            ("IMU rate noise", self.imu.rate_noise),
            ("contact release tolerance", self.contact.release_tolerance),
            ("contact slip radius", self.contact.slip_radius),
        ] {
            if !v.is_finite() || v < 0.0 {
                return bad(name, "must be finite and not negative", v);
            }
        }
        if !(0.0..=1.0).contains(&s.rate_feedforward) {
            return bad(
                "servo rate feed-forward",
                "must be in [0, 1]",
                s.rate_feedforward,
            );
        }
        if let Some(c) = &self.compliance {
            if !c.frequency_hz.is_finite() || c.frequency_hz <= 0.0 {
                return bad(
                    "compliance frequency",
                    "must be positive and finite",
                    c.frequency_hz,
                );
            }
            if !c.damping.is_finite() || c.damping < 0.0 {
                return bad(
                    "compliance damping",
                    "must be finite and not negative",
                    c.damping,
                );
            }
        }
        if let Some(r) = self.imu.output_rate_hz {
            if !r.is_finite() || r <= 0.0 {
                return bad("IMU output rate", "must be positive and finite", r);
            }
        }
        for v in self.imu.attitude_bias.iter().chain(&self.imu.rate_bias) {
            if !v.is_finite() {
                return bad("IMU bias", "must be finite", *v);
            }
        }
        if !self.max_substep.is_finite() || self.max_substep <= 0.0 || self.max_substep > 0.01 {
            return bad("max substep", "must be in (0, 10 ms]", self.max_substep);
        }
        Ok(())
    }
}
