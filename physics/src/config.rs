//! Every physical parameter of the rigid-body model, with named fields. Nothing here is measured
//! on the paper's prototype: the paper gives no masses, servo gains or friction, so each preset
//! value is an assumption, stated where it is defined.

use hexapose::sim::ImuConfig;
use hexapose::{Error, MassProperties};

/// The mass of each link of a leg (kg). Each link is modelled as a solid rod of its length and
/// of [`PhysicsConfig::link_radius`], with its centre of mass at its middle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkMasses {
    /// The coxa link (heel joint to hip joint), with the hip servo it carries (kg).
    pub coxa: f64,
    /// The femur link (hip joint to knee joint), with the knee servo (kg).
    pub femur: f64,
    /// The tibia link (knee joint to foot) (kg).
    pub tibia: f64,
}

/// The joint servos, one model for all joints: a position loop `τ = k·(q_t − q) + d·(q̇_t − q̇)`
/// clamped to `±max_torque`, solved implicitly by the engine's joint motor (force-based, so `k`
/// and `d` are in physical units). The set-point `q_t` slews toward the commanded angle at no
/// more than the speed limit; `q̇_t` is the command's feed-forward rate, clamped to the limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoModel {
    /// Position gain k (N·m/rad).
    pub stiffness: f64,
    /// Velocity gain d (N·m·s/rad).
    pub damping: f64,
    /// Torque limit (N·m), the servo's stall torque.
    pub max_torque: f64,
    /// Speed limit of the set-point (rad/s); `None` takes each joint's
    /// [`max_rate`](hexapose::JointLimits::max_rate) from the robot description.
    pub max_rate: Option<f64>,
}

/// The physics model of a robot: masses, servos, contacts, the IMU and the engine's step.
///
/// There is no `Default`: [`PhysicsConfig::hobby_hexapod`] is one documented set of
/// assumptions, and a user with a real robot fills in its own numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysicsConfig {
    /// The engine's fixed step (s).
    pub timestep: f64,
    /// The engine's solver iterations per step (its substeps).
    pub solver_iterations: usize,
    /// Gravity's magnitude (m/s²), along −z of the world frame.
    pub gravity: f64,
    /// The body (with its load): mass, inertia about its CoM and the CoM's offset from the
    /// body origin, as the planner's [`MassProperties`].
    pub body: MassProperties<f64>,
    /// The body's collision box (x, y, z extents, m), centred on the body origin; it has no
    /// mass of its own (the mass is [`PhysicsConfig::body`]) and only meets the ground when
    /// the robot falls.
    pub body_size: [f64; 3],
    /// Every leg's link masses.
    pub links: LinkMasses,
    /// The radius of the rods that give the links their inertia (m).
    pub link_radius: f64,
    /// The servos.
    pub servo: ServoModel,
    /// The foot spheres' radius (m), centred on the kinematic foot point.
    pub foot_radius: f64,
    /// Coulomb friction coefficient between a foot and the ground (the engine combines the two
    /// colliders' coefficients by their average; both get this value).
    pub friction: f64,
    /// The IMU, with the kinematic simulator's parameters: output rate, latency, bias and
    /// seeded Gaussian noise.
    pub imu: ImuConfig,
}

impl PhysicsConfig {
    /// A small hobby hexapod, every value an assumption (none is the paper's):
    ///
    /// | parameter | value | why |
    /// |---|---|---|
    /// | step | 0.25 ms, 30 solver iterations | measured: the standing robot creeps under 0.1 mm/s; at 1 ms and 4 iterations the impulse joints yield and the feet walk away, at 0.5 ms or 20 iterations it creeps about 1 mm/s |
    /// | body | [`MassProperties::paper_default`]: 2 kg, box 12 × 26 × 6 cm | what the planner assumes |
    /// | links | coxa 40 g, femur 50 g, tibia 30 g, rods of 1 cm radius | a servo is about 40–55 g |
    /// | servo | k = 40 N·m/rad, d = 0.4 N·m·s/rad, 1.5 N·m | a 15 kg·cm digital hobby servo that reaches full torque 2° off its set-point |
    /// | speed limit | the robot's joint `max_rate` (300°/s in the presets) | |
    /// | foot | sphere of 8 mm radius, friction 0.8 | rubber foot on wood |
    /// | IMU | [`ImuConfig::default`]: 200 Hz, 5 ms latency, small bias and noise | the kinematic simulator's |
    ///
    /// # Example
    /// ```
    /// let c = hexapose_physics::PhysicsConfig::hobby_hexapod();
    /// assert!(c.validate().is_ok());
    /// assert_eq!(c.servo.max_torque, 1.5);
    /// ```
    pub fn hobby_hexapod() -> Self {
        PhysicsConfig {
            timestep: 2.5e-4,
            solver_iterations: 30,
            gravity: 9.81,
            body: MassProperties::paper_default(),
            body_size: [0.12, 0.26, 0.06],
            links: LinkMasses {
                coxa: 0.04,
                femur: 0.05,
                tibia: 0.03,
            },
            link_radius: 0.01,
            servo: ServoModel {
                stiffness: 40.0,
                damping: 0.4,
                max_torque: 1.5,
                max_rate: None,
            },
            foot_radius: 0.008,
            friction: 0.8,
            imu: ImuConfig::default(),
        }
    }

    /// Checks every value: positive finite step, gravity, sizes, masses and servo gains (the
    /// damping and a speed limit may not be negative), at least one solver iteration, a
    /// non-negative friction, and valid body mass properties.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), Error> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidParameter {
                    name,
                    reason: "must be positive and finite",
                    value: v,
                })
            }
        };
        let non_negative = |name: &'static str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidParameter {
                    name,
                    reason: "must be finite and not negative",
                    value: v,
                })
            }
        };
        positive("physics timestep (s)", self.timestep)?;
        if self.timestep > 0.01 {
            return Err(Error::InvalidParameter {
                name: "physics timestep (s)",
                reason: "must be at most 10 ms for the servo loops to be resolved",
                value: self.timestep,
            });
        }
        if self.solver_iterations == 0 {
            return Err(Error::InvalidParameter {
                name: "solver iterations",
                reason: "must be at least 1",
                value: 0.0,
            });
        }
        positive("gravity (m/s^2)", self.gravity)?;
        self.body.validate()?;
        for v in self.body_size {
            positive("body size (m)", v)?;
        }
        positive("coxa mass (kg)", self.links.coxa)?;
        positive("femur mass (kg)", self.links.femur)?;
        positive("tibia mass (kg)", self.links.tibia)?;
        positive("link radius (m)", self.link_radius)?;
        positive("servo stiffness (N m/rad)", self.servo.stiffness)?;
        non_negative("servo damping (N m s/rad)", self.servo.damping)?;
        positive("servo torque limit (N m)", self.servo.max_torque)?;
        if let Some(r) = self.servo.max_rate {
            positive("servo speed limit (rad/s)", r)?;
        }
        positive("foot radius (m)", self.foot_radius)?;
        non_negative("friction coefficient", self.friction)?;
        if let Some(hz) = self.imu.output_rate_hz {
            positive("IMU output rate (Hz)", hz)?;
        }
        non_negative("IMU latency (s)", self.imu.latency)?;
        non_negative("IMU attitude noise (rad)", self.imu.attitude_noise)?;
        non_negative("IMU rate noise (rad/s)", self.imu.rate_noise)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_preset_is_valid_and_bad_values_are_named() {
        assert!(PhysicsConfig::hobby_hexapod().validate().is_ok());
        let mut c = PhysicsConfig::hobby_hexapod();
        c.servo.stiffness = -1.0;
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("servo stiffness"), "{e}");
        let mut c = PhysicsConfig::hobby_hexapod();
        c.timestep = 0.05;
        assert!(c.validate().is_err());
        let mut c = PhysicsConfig::hobby_hexapod();
        c.solver_iterations = 0;
        assert!(c.validate().is_err());
        let mut c = PhysicsConfig::hobby_hexapod();
        c.friction = f64::NAN;
        assert!(c.validate().is_err());
    }
}
