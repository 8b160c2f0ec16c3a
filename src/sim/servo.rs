//! The joint servos: a second-order position loop with a rate limit and a rate feed-forward,
//! and the backlash between each motor and its joint's output.

use super::robot::SimRobot;

/// One joint's servo: its motor and, through the backlash, the joint's output.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Servo {
    pub(super) motor: f64,
    pub(super) motor_rate: f64,
    pub(super) output: f64,
    pub(super) output_rate: f64,
}

impl<const N: usize> SimRobot<N> {
    /// Moves every servo on by `dt` seconds (ideal servos move with the write instead).
    pub(super) fn step_servos(&mut self, dt: f64) {
        let servo = self.config.servo;
        if !servo.is_ideal() {
            let wn = core::f64::consts::TAU * servo.bandwidth_hz;
            for i in 0..N {
                let limits = *self.robot.legs()[i].limits();
                for j in 0..3 {
                    let max_rate = servo
                        .max_rate
                        .unwrap_or(limits.get(crate::Joint::ALL[j]).max_rate);
                    let target = self.command[i].joints[j];
                    let ff = self.command[i].rates[j] * servo.rate_feedforward;
                    let s = &mut self.servos[i][j];
                    let acc = wn * wn * (target - s.motor)
                        + 2.0 * servo.damping * wn * (ff - s.motor_rate);
                    s.motor_rate = (s.motor_rate + acc * dt).clamp(-max_rate, max_rate);
                    s.motor += s.motor_rate * dt;
                    apply_backlash(s, servo.backlash);
                }
            }
        }
    }
}

/// The joint's output after the motor moved: it follows the motor through a dead band
/// `backlash` wide.
pub(super) fn apply_backlash(s: &mut Servo, backlash: f64) {
    if backlash <= 0.0 {
        s.output = s.motor;
        s.output_rate = s.motor_rate;
        return;
    }
    let half = backlash / 2.0;
    // A hair of slack, so that rounding does not disengage a gear that is pushing.
    let engaged = half - 1e-12;
    let gap = s.motor - s.output;
    if gap >= engaged {
        s.output = s.output.max(s.motor - half);
        s.output_rate = s.motor_rate.max(0.0);
    } else if gap <= -engaged {
        s.output = s.output.min(s.motor + half);
        s.output_rate = s.motor_rate.min(0.0);
    } else {
        s.output_rate = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use crate::hal::{JointActuators, JointSensors};
    use crate::sim::testing::{quiet, section5};
    use crate::sim::SimConfig;

    /// Leg 4 (in the air) with its femur commanded `delta` rad away; returns its femur angle
    /// every 10 ms for `secs` seconds.
    fn femur_response(config: SimConfig, delta: f64, secs: f64) -> (f64, Vec<f64>) {
        let mut sim = section5(config);
        let mut cmd = sim.command().to_owned();
        let start = cmd[3].joints.y;
        cmd[3].joints.y += delta;
        sim.write_joints(&cmd).unwrap();
        let mut out = Vec::new();
        let n = (secs / 0.01).round() as usize;
        for k in 1..=n {
            sim.advance_to(k as f64 * 0.01).unwrap();
            out.push(sim.read_joints().unwrap()[3].y - start);
        }
        (start, out)
    }

    #[test]
    fn servo_tracks_a_step_as_a_damped_second_order_system() {
        let mut cfg = quiet();
        cfg.servo.backlash = 0.0;
        cfg.servo.quantisation = 0.0;
        let step = 5f64.to_radians();
        let (_, q) = femur_response(cfg, step, 1.0);
        // ζ = 0.8: an overshoot of exp(−πζ/√(1−ζ²)) ≈ 1.5 %, settled well within a second.
        let peak = q.iter().cloned().fold(f64::MIN, f64::max);
        assert!(peak > step && peak < step * 1.03, "{peak}");
        assert!((q[q.len() - 1] - step).abs() < 1e-4 * step);
        // ω_n = 2π·8 Hz: about halfway after 40 ms, most of the way after 100 ms.
        assert!(q[3] > 0.3 * step && q[3] < 0.75 * step, "{}", q[3] / step);
        assert!(q[9] > 0.85 * step);
    }

    #[test]
    fn servo_rate_limit_backlash_and_quantisation() {
        let mut cfg = quiet();
        cfg.servo.backlash = 0.0;
        cfg.servo.quantisation = 0.0;
        cfg.servo.max_rate = Some(10f64.to_radians());
        let (_, q) = femur_response(cfg, 5f64.to_radians(), 1.0);
        // 10°/s: no more than 2.5° after 0.25 s, and there after 0.6 s.
        assert!(
            q[24] <= 2.5f64.to_radians() + 1e-9,
            "{}",
            q[24].to_degrees()
        );
        assert!(q[24] > 2.0f64.to_radians());
        assert!((q[99] - 5f64.to_radians()).abs() < 1e-3);

        let mut cfg = quiet();
        cfg.servo.backlash = 1f64.to_radians();
        cfg.servo.quantisation = 0.0;
        // Inside the dead band the output does not move; beyond it, it stops half a band short.
        let (_, q) = femur_response(cfg, 0.4f64.to_radians(), 0.5);
        assert!(q.iter().all(|x| x.abs() < 1e-12));
        let (_, q) = femur_response(cfg, 2f64.to_radians(), 1.0);
        // Beyond the dead band the output stops half a band short, plus the motor's small
        // overshoot, which the output keeps when the motor comes back inside the band.
        let end = q[99].to_degrees();
        assert!((1.5..1.56).contains(&end), "{end}");

        let mut sim = section5(quiet());
        let mut cmd = *sim.command();
        cmd[3].joints.y = 0.1234f64.to_radians();
        sim.write_joints(&cmd).unwrap();
        let got = sim.command()[3].joints.y.to_degrees();
        assert!((got - 0.1).abs() < 1e-9, "{got}");
    }
}
