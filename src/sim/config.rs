//! The simulation's configuration: the servos, the body's compliance, the IMU and the feet's
//! contacts, and [`SimConfig`], which holds them all; and the bounds of what the integrator can
//! step.

use crate::error::Error;

/// The longest [`SimConfig::max_substep`] (s): 10 ms.
pub const MAX_SUBSTEP: f64 = 0.01;

/// The shortest [`SimConfig::max_substep`] (s): 1 µs. The integrator merges events closer than
/// 1 ns (sub-steps that short are rounding), so a sub-step must be well above it to make
/// progress; and a simulated second then already costs a million rigid fits.
pub const MIN_SUBSTEP: f64 = 1e-6;

/// The fastest IMU [`output_rate_hz`](ImuConfig::output_rate_hz) (Hz): 100 kHz, as for an
/// [`Experiment`](super::Experiment)'s control rate. Every IMU sample ends a sub-step and waits
/// in a queue for its latency, so the rate is a floor on the simulation's cost and memory; at
/// the bound samples are 10 µs apart (ten times [`MIN_SUBSTEP`], a hundred times the HI219M's
/// fastest 1 kHz).
pub const MAX_IMU_RATE_HZ: f64 = 1e5;

/// The share of the semi-implicit step's stability limit `2/(ζ + √(ζ² + 1))` on `ω_n·Δt` that
/// a natural frequency may use: one half. At the bound an undamped oscillator takes 6.3
/// sub-steps per period and its frequency is off by 5%; closer to the limit the simulated
/// motion is more the integrator's than the model's.
pub const STABILITY_MARGIN: f64 = 0.5;

/// The joint servos: one model for all 3·N joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoConfig {
    /// Natural frequency of the position loop (Hz); `f64::INFINITY` makes the servo ideal: its
    /// output is at the set-point at once and reports the set-point's feed-forward rate as its
    /// velocity. Default 8 Hz (a small digital hobby servo). A finite bandwidth may be at most
    /// [`SimConfig::max_natural_frequency_hz`] of the servo's damping.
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
    /// Natural frequency (Hz), at most [`SimConfig::max_natural_frequency_hz`] of the
    /// damping. Default 6 Hz.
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
    /// Output rate (Hz), at most [`MAX_IMU_RATE_HZ`]; `None` gives a fresh, latency-free reading
    /// of the current state at every read. Default 200 Hz (the HI219M outputs up to 1000 Hz).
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
///
/// # What the integrator can step
///
/// [`SimRobot::advance_to`](super::SimRobot::advance_to) runs in sub-steps of at most
/// [`SimConfig::max_substep`], ending one at every IMU sample. The servos' position loops and the
/// body's compliance are second-order systems `ẍ = −ω_n²·x − 2ζω_n·ẋ`, stepped semi-implicitly
/// (the velocity first, then the position with the new velocity). With `h = ω_n·Δt` that step
/// is stable only for `h < 2/(ζ + √(ζ² + 1))` (2 undamped, 1.72 at ζ = 0.15, 0.83 at ζ = 1),
/// and far off long before: so a natural frequency is accepted up to
/// [`SimConfig::max_natural_frequency_hz`], [`STABILITY_MARGIN`] of that limit at
/// `Δt = max_substep` (274 Hz for the default compliance, 0.5 ms and ζ = 0.15). A stiffer body
/// needs a shorter `max_substep`, or no compliance at all (a rigid body); faster servos need a
/// shorter `max_substep` or ideal servos. (The default 8 Hz servos, ζ = 0.8, allow sub-steps up
/// to 9.56 ms.)
///
/// | setting | allowed |
/// |---|---|
/// | [`SimConfig::max_substep`] | [`MIN_SUBSTEP`] to [`MAX_SUBSTEP`] (1 µs to 10 ms) |
/// | [`ImuConfig::output_rate_hz`] | up to [`MAX_IMU_RATE_HZ`] (100 kHz) |
/// | [`ComplianceConfig::frequency_hz`] | up to `max_natural_frequency_hz(damping)` |
/// | [`ServoConfig::bandwidth_hz`] (finite) | up to `max_natural_frequency_hz(damping)` |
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
    /// The longest integration sub-step (s), [`MIN_SUBSTEP`] to [`MAX_SUBSTEP`]. Default 0.5 ms.
    /// The stiffest servo and compliance the integrator steps scale with its inverse
    /// ([`SimConfig::max_natural_frequency_hz`]).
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

    /// The highest natural frequency (Hz) of a servo or of the compliance, with damping ratio
    /// `damping`, that the integrator steps at this [`max_substep`](SimConfig::max_substep):
    /// [`STABILITY_MARGIN`] × `2/(ζ + √(ζ² + 1))` / (2π · `max_substep`); see
    /// [what the integrator can step](SimConfig#what-the-integrator-can-step).
    ///
    /// # Example
    /// ```
    /// use hexapose::sim::{ComplianceConfig, SimConfig};
    /// let cfg = SimConfig::default(); // 0.5 ms sub-steps
    /// let limit = cfg.max_natural_frequency_hz(0.15);
    /// assert!((limit - 274.12).abs() < 0.01);
    /// // Ten times shorter sub-steps step a ten times stiffer body.
    /// let fine = SimConfig { max_substep: 5e-5, ..cfg };
    /// assert!((fine.max_natural_frequency_hz(0.15) / limit - 10.0).abs() < 1e-9);
    /// ```
    pub fn max_natural_frequency_hz(&self, damping: f64) -> f64 {
        let limit = 2.0 / (damping + (damping * damping + 1.0).sqrt());
        STABILITY_MARGIN * limit / (core::f64::consts::TAU * self.max_substep)
    }

    pub(super) fn validate(&self) -> Result<(), Error> {
        let bad = |name: &'static str, reason: &'static str, value: f64| {
            Err(Error::InvalidParameter {
                name,
                reason,
                value,
            })
        };
        // First: the other bounds scale with it.
        if !(MIN_SUBSTEP..=MAX_SUBSTEP).contains(&self.max_substep) {
            return Err(Error::OutOfRange {
                name: "max substep",
                value: self.max_substep,
                min: MIN_SUBSTEP,
                max: MAX_SUBSTEP,
                unit: "s",
                hint: "shorter sub-steps make no progress against the integrator's 1 ns \
                       resolution, longer ones miss the servos' and the body's motion",
            });
        }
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
            let max = self.max_natural_frequency_hz(c.damping);
            if c.frequency_hz > max {
                return Err(Error::OutOfRange {
                    name: "compliance frequency",
                    value: c.frequency_hz,
                    min: 0.0,
                    max,
                    unit: "Hz",
                    hint: "above it the body's integrator, at max_substep and this damping, is \
                           unstable or far off: shorten max_substep, or make the body rigid \
                           (compliance None)",
                });
            }
        }
        if !s.is_ideal() {
            let max = self.max_natural_frequency_hz(s.damping);
            if s.bandwidth_hz > max {
                return Err(Error::OutOfRange {
                    name: "servo bandwidth",
                    value: s.bandwidth_hz,
                    min: 0.0,
                    max,
                    unit: "Hz",
                    hint: "above it the servos' integrator, at max_substep and this damping, \
                           is unstable or far off: shorten max_substep, or make the servos \
                           ideal (infinite bandwidth)",
                });
            }
        }
        if let Some(r) = self.imu.output_rate_hz {
            if !r.is_finite() || r <= 0.0 {
                return bad("IMU output rate", "must be positive and finite", r);
            }
            if r > MAX_IMU_RATE_HZ {
                return Err(Error::OutOfRange {
                    name: "IMU output rate",
                    value: r,
                    min: 0.0,
                    max: MAX_IMU_RATE_HZ,
                    unit: "Hz",
                    hint: "every IMU sample ends an integration sub-step and is queued for its \
                           latency: lower the rate, or read a fresh sample at every read \
                           (output rate None)",
                });
            }
        }
        for v in self.imu.attitude_bias.iter().chain(&self.imu.rate_bias) {
            if !v.is_finite() {
                return bad("IMU bias", "must be finite", *v);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;
    use crate::attitude::Attitude;
    use crate::hal::{AttitudeSensor, Instant, JointActuators};
    use crate::mapping::{BodyPose, LegMotion};
    use crate::planner::PlanRequest;
    use crate::robot::paper_prototype;
    use crate::sim::testing::quiet;
    use crate::sim::SimRobot;
    use crate::Stance;

    /// The Section 5 stance with `cfg`, or why it is refused.
    fn build(cfg: SimConfig) -> Result<SimRobot<6>, Error> {
        let req = PlanRequest::<f64, 6>::paper_section5();
        SimRobot::new(paper_prototype(), cfg, req.joints, req.grounded, req.from)
    }

    /// Checks that `cfg` is refused as `name` outside `0` to `max` in `unit`, with the value
    /// and the range in the message.
    fn refused(cfg: SimConfig, name: &str, value: f64, max: f64, unit: &str) {
        let e = build(cfg).expect_err("refused");
        let Error::OutOfRange {
            name: n,
            value: v,
            min,
            max: m,
            unit: u,
            ..
        } = e
        else {
            panic!("{e:?}");
        };
        assert_eq!((n, v, min, m, u), (name, value, 0.0, max, unit));
        let text = std::format!("{e}");
        assert!(text.contains(unit) && text.contains(name), "{text}");
    }

    /// An IMU of 1e300 Hz queued samples without end: `advance_to` never returned. It is
    /// refused; the fastest allowed one runs, stamping its readings on its 10 µs grid.
    #[test]
    fn an_imu_faster_than_the_integrator_can_step_is_refused() {
        let mut cfg = quiet();
        cfg.imu.output_rate_hz = Some(1e300);
        refused(cfg, "IMU output rate", 1e300, MAX_IMU_RATE_HZ, "Hz");
        assert!(std::format!("{}", build(cfg).unwrap_err()).contains("1e300 Hz"));
        cfg.imu.output_rate_hz = Some(MAX_IMU_RATE_HZ.next_up());
        assert!(build(cfg).is_err());

        cfg.imu.output_rate_hz = Some(MAX_IMU_RATE_HZ);
        let mut sim = build(cfg).unwrap();
        // From the first delivered sample on (the latency is 5 ms).
        for k in 6..=20 {
            sim.advance_to(k as f64 * 0.001).unwrap();
            let r = sim.read_attitude().unwrap();
            let age = sim.now().secs_since(r.time);
            assert!((age - cfg.imu.latency).abs() < 1.1e-5, "age {age}");
            assert_eq!(r.time.duration_since_epoch().as_nanos() % 10_000, 0);
        }
    }

    /// Moves the fitted attitude 1° in pitch at once (ideal servos) and returns the body's
    /// pitch relative to the start, every millisecond for 1 s.
    fn pitch_step(cfg: SimConfig) -> std::vec::Vec<f64> {
        let req = PlanRequest::<f64, 6>::paper_section5();
        let robot = paper_prototype::<f64>();
        let mut sim = build(SimConfig {
            servo: ServoConfig::ideal(),
            imu: ImuConfig::ideal(),
            contact: ContactConfig {
                release_tolerance: 0.0,
                ..ContactConfig::default()
            },
            ..cfg
        })
        .unwrap();
        let start = BodyPose::from_attitude(req.from);
        let stance = Stance::measure(&robot, &req.joints, req.grounded, &start).unwrap();
        let target = BodyPose::from_attitude(req.from + Attitude::new(0.0, 1f64.to_radians(), 0.0));
        let joints = robot.joints_at(&stance, &target).unwrap();
        sim.write_joints(&joints.map(|q| LegMotion {
            joints: q,
            rates: Vector3::zeros(),
        }))
        .unwrap();
        (1..=1000)
            .map(|k| {
                sim.advance_to(k as f64 * 0.001).unwrap();
                sim.body_attitude().pitch - req.from.pitch
            })
            .collect()
    }

    /// A 5 kHz compliance at 0.5 ms sub-steps turned the body's attitude NaN within a second.
    /// It is refused; at the bound the body rings and settles for every damping, and with
    /// sub-steps short enough 5 kHz is accepted and steps as a stiff body should.
    #[test]
    fn a_compliance_stiffer_than_the_integrator_can_step_is_refused() {
        let stiff = |frequency_hz, damping, max_substep| SimConfig {
            compliance: Some(ComplianceConfig {
                frequency_hz,
                damping,
            }),
            max_substep,
            ..quiet()
        };
        let limit = SimConfig::default().max_natural_frequency_hz(0.15);
        assert!((limit - 274.12).abs() < 0.01, "{limit}");
        refused(
            stiff(5000.0, 0.15, 5e-4),
            "compliance frequency",
            5000.0,
            limit,
            "Hz",
        );
        assert!(build(stiff(limit.next_up(), 0.15, 5e-4)).is_err());

        let step = 1f64.to_radians();
        for damping in [0.0, 0.15, 1.0, 4.0] {
            let max = SimConfig::default().max_natural_frequency_hz(damping);
            let pitch = pitch_step(stiff(max, damping, 5e-4));
            let worst = pitch.iter().map(|p| (p - step).abs()).fold(0.0, f64::max);
            // Bounded: never farther from the target than the step itself (an undamped ring
            // swings by the step both ways).
            assert!(worst <= step * (1.0 + 1e-6), "ζ = {damping}: {worst}");
            if damping > 0.0 {
                let tail = pitch[900..]
                    .iter()
                    .map(|p| (p - step).abs())
                    .fold(0.0, f64::max);
                assert!(tail < 1e-3 * step, "ζ = {damping}: still {tail} off");
            }
        }
        // 5 kHz with the sub-step the bound asks for: finite and settled within 10 ms.
        let substep = 5e-4 * limit / 5000.0;
        let pitch = pitch_step(stiff(5000.0, 0.15, substep));
        assert!(pitch.iter().all(|p| p.is_finite()));
        assert!(pitch[10..].iter().all(|p| (p - step).abs() < 1e-3 * step));
    }

    /// A finite servo bandwidth has the same bound: at 5 kHz and 0.5 ms sub-steps a servo
    /// rang at the sub-step rate. Refused; at the bound, a servo steps to its set-point.
    #[test]
    fn a_servo_faster_than_the_integrator_can_step_is_refused() {
        let fast = |bandwidth_hz| SimConfig {
            servo: ServoConfig {
                bandwidth_hz,
                backlash: 0.0,
                quantisation: 0.0,
                ..ServoConfig::default()
            },
            ..quiet()
        };
        let limit = SimConfig::default().max_natural_frequency_hz(0.8);
        refused(fast(5000.0), "servo bandwidth", 5000.0, limit, "Hz");
        assert!(build(fast(f64::INFINITY)).is_ok(), "an ideal servo");
        // The default servos up to 9.56 ms sub-steps, as documented.
        let substep = |max_substep| SimConfig {
            max_substep,
            ..quiet()
        };
        assert!(build(substep(0.00956)).is_ok());
        assert!(build(substep(0.00957)).is_err());
        let mut sim = build(fast(limit)).unwrap();
        let mut cmd = *sim.command();
        let q0 = cmd[0].joints.x;
        cmd[0].joints.x += 0.05;
        sim.write_joints(&cmd).unwrap();
        for k in 1..=100 {
            sim.advance_to(k as f64 * 0.002).unwrap();
        }
        let q = sim.joint_angles()[0].x;
        assert!((q - q0 - 0.05).abs() < 1e-9, "{}", q - q0);
    }

    /// A sub-step of 1e-300 s made no progress: `advance_to` never returned.
    #[test]
    fn a_substep_the_integrator_cannot_progress_with_is_refused() {
        for (bad, max) in [(1e-300, MAX_SUBSTEP), (MIN_SUBSTEP / 2.0, MAX_SUBSTEP)] {
            let cfg = SimConfig {
                max_substep: bad,
                ..quiet()
            };
            let e = build(cfg).unwrap_err();
            assert!(
                matches!(e, Error::OutOfRange { name: "max substep", min: MIN_SUBSTEP, max: m, .. } if m == max),
                "{e:?}"
            );
        }
        for ok in [MIN_SUBSTEP, MAX_SUBSTEP] {
            // Ideal servos and a rigid body: 10 ms sub-steps are too long for the default 8 Hz
            // servos (at most 7.6 Hz there).
            let mut sim = build(SimConfig {
                max_substep: ok,
                ..SimConfig::ideal()
            })
            .unwrap();
            sim.advance_to(0.01).unwrap();
            assert_eq!(sim.now(), Instant::from_millis(10));
        }
        assert!(build(SimConfig {
            max_substep: MAX_SUBSTEP.next_up(),
            ..SimConfig::ideal()
        })
        .is_err());
    }
}
