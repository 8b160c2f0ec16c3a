//! The body: which feet are on the ground (unilateral contacts that release and touch down),
//! the pose the grounded feet impose (their rigid fit), and the body's compliance about it.

use nalgebra::{UnitQuaternion, Vector3};

use super::fit::{rigid_fit, rigid_twist};
use super::robot::SimRobot;

impl<const N: usize> SimRobot<N> {
    /// Moves the body on by `dt` seconds: the contacts and the fit of the joint outputs, then
    /// the compliance about the fit (or none).
    pub(super) fn step_body(&mut self, dt: f64) {
        let omega_before = self.fit_omega;
        self.update_fit();
        match self.config.compliance {
            None => {
                self.body = UnitQuaternion::from_rotation_matrix(&self.fit_rotation);
                self.body_omega_dot = (self.fit_omega - omega_before) / dt;
                self.body_omega = self.fit_omega;
            }
            Some(c) => {
                let wn = core::f64::consts::TAU * c.frequency_hz;
                let fit = UnitQuaternion::from_rotation_matrix(&self.fit_rotation);
                let err = (fit * self.body.inverse()).scaled_axis();
                let acc =
                    err * (wn * wn) + (self.fit_omega - self.body_omega) * (2.0 * c.damping * wn);
                self.body_omega += acc * dt;
                self.body = UnitQuaternion::from_scaled_axis(self.body_omega * dt) * self.body;
                self.body.renormalize_fast();
                self.body_omega_dot = acc;
            }
        }
    }

    /// Recomputes the contacts and the rigid fit from the joint outputs; `false` when fewer than
    /// three non-collinear feet carry the body (the fit then keeps its last pose, at rest).
    pub(super) fn update_fit(&mut self) -> bool {
        let mut feet = [Vector3::zeros(); N];
        let mut feet_rate = [Vector3::zeros(); N];
        for (i, leg) in self.robot.legs().iter().enumerate() {
            let s = &self.servos[i];
            let q = Vector3::new(s[0].output, s[1].output, s[2].output);
            let qd = Vector3::new(s[0].output_rate, s[1].output_rate, s[2].output_rate);
            feet[i] = leg.foot_in_body(&q);
            feet_rate[i] = leg.jacobian(&q) * qd;
        }
        if !self.fit(&feet, &feet_rate) {
            return false;
        }
        // Release feet that their legs pull up, while more than three carry the body.
        let tol = self.config.contact.release_tolerance;
        loop {
            let count = self.contacts.iter().filter(|c| c.is_some()).count();
            if count <= 3 {
                break;
            }
            let mut worst: Option<(usize, f64)> = None;
            for (i, c) in self.contacts.iter().enumerate() {
                if let Some(w) = c {
                    let p = self.fit_position + self.fit_rotation * feet[i];
                    let pull = (p - w).dot(&self.ground.normal);
                    if pull > tol && worst.is_none_or(|(_, b)| pull > b) {
                        worst = Some((i, pull));
                    }
                }
            }
            let Some((i, _)) = worst else { break };
            self.released_at[i] = self.contacts[i].take();
            if !self.fit(&feet, &feet_rate) {
                return false;
            }
        }
        // Touch down feet that come down on the ground.
        let mut touched = false;
        for i in 0..N {
            if self.contacts[i].is_some() {
                continue;
            }
            let r = self.fit_rotation * feet[i];
            let p = self.fit_position + r;
            let v = self.fit_omega.cross(&r) + self.fit_rotation * feet_rate[i];
            let n = self.ground.normal;
            let (height, point) = match self.released_at[i] {
                Some(w) if (p - w).norm() <= self.config.contact.slip_radius => {
                    ((p - w).dot(&n), w)
                }
                _ => (self.ground.height_of(&p), p),
            };
            if height <= 0.0 && v.dot(&n) <= 0.0 {
                self.contacts[i] = Some(point);
                self.released_at[i] = None;
                touched = true;
            }
        }
        if touched {
            return self.fit(&feet, &feet_rate);
        }
        true
    }

    /// The rigid fit and twist of the current contacts.
    fn fit(&mut self, feet: &[Vector3<f64>; N], feet_rate: &[Vector3<f64>; N]) -> bool {
        let mut b = [Vector3::zeros(); N];
        let mut bd = [Vector3::zeros(); N];
        let mut w = [Vector3::zeros(); N];
        let mut n = 0;
        for i in 0..N {
            if let Some(p) = self.contacts[i] {
                b[n] = feet[i];
                bd[n] = feet_rate[i];
                w[n] = p;
                n += 1;
            }
        }
        let Some((r, c)) = rigid_fit(&b[..n], &w[..n]) else {
            self.fit_omega = Vector3::zeros();
            return false;
        };
        self.fit_rotation = r;
        self.fit_position = c;
        self.fit_omega = rigid_twist(&r, &b[..n], &bd[..n]).map_or(Vector3::zeros(), |t| t.0);
        true
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use crate::attitude::Attitude;
    use crate::hal::JointActuators;
    use crate::mapping::{BodyPose, LegMotion};
    use crate::planner::PlanRequest;
    use crate::robot::paper_prototype;
    use crate::sim::testing::section5;
    use crate::sim::{ComplianceConfig, ContactConfig, ImuConfig, ServoConfig, SimConfig};
    use crate::Stance;

    #[test]
    fn compliance_rings_after_a_jump_of_the_fitted_attitude() {
        let cfg = SimConfig {
            servo: ServoConfig::ideal(),
            imu: ImuConfig::ideal(),
            contact: ContactConfig {
                release_tolerance: 0.0,
                ..ContactConfig::default()
            },
            compliance: Some(ComplianceConfig {
                frequency_hz: 6.0,
                damping: 0.1,
            }),
            ..SimConfig::default()
        };
        let req = PlanRequest::<f64, 6>::paper_section5();
        let robot = paper_prototype::<f64>();
        let mut sim = section5(cfg);
        let start = BodyPose::from_attitude(req.from);
        let stance = Stance::measure(&robot, &req.joints, req.grounded, &start).unwrap();
        let step = 1f64.to_radians();
        let target = BodyPose::from_attitude(req.from + Attitude::new(0.0, step, 0.0));
        let joints = robot.joints_at(&stance, &target).unwrap();
        sim.write_joints(&joints.map(|q| LegMotion {
            joints: q,
            rates: Vector3::zeros(),
        }))
        .unwrap();
        assert!((sim.fitted_attitude().pitch - target.attitude.pitch).abs() < 1e-12);
        let mut pitch = Vec::new();
        for k in 1..=600 {
            sim.advance_to(k as f64 * 0.001).unwrap();
            pitch.push(sim.body_attitude().pitch - req.from.pitch);
        }
        // ζ = 0.1: the first peak overshoots by exp(−πζ/√(1−ζ²)) ≈ 73 %, half a period (83 ms)
        // after the jump.
        let (imax, peak) = pitch
            .iter()
            .enumerate()
            .take(150)
            .fold((0, f64::MIN), |b, (i, &x)| if x > b.1 { (i, x) } else { b });
        let overshoot = peak / step - 1.0;
        assert!((overshoot - 0.73).abs() < 0.05, "{overshoot}");
        assert!((imax as f64 + 1.0 - 83.0).abs() < 5.0, "{imax}");
        // It decays as exp(−ζ·ω_n·t): by 0.5-0.6 s to about 15 % of the first overshoot.
        let tail = pitch[500..]
            .iter()
            .map(|x| (x - step).abs())
            .fold(0.0, f64::max);
        let ratio = tail / (peak - step);
        assert!(ratio > 0.08 && ratio < 0.25, "{ratio}");
    }
}
