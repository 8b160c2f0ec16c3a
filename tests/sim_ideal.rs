//! With ideal servos, a rigid body and an ideal IMU, the simulated robot's attitude (the
//! Kabsch fit of its stance feet) equals the plan's attitude within 1e-9 rad: the fit and the
//! fixed-feet mapping agree. Checked for every method, both for the plan's joints written
//! directly and for the controller's commands in open loop, and for the attitude rates from the
//! gyro.

#![cfg(feature = "sim")]

mod hal_support;

use hal_support::{accel_limited_plan, plans, smooth, JOINT_ACCELERATION, METHODS};
use hexapose::control::{ControllerConfig, Phase, PostureController};
use hexapose::hal::{AttitudeSensor, JointActuators, JointSensors};
use hexapose::sim::{SimConfig, SimRobot};
use hexapose::LegRole;

const RATE: f64 = 500.0;

#[test]
fn ideal_sim_reproduces_every_plan_when_its_joints_are_written() {
    for (name, plan) in METHODS.iter().zip(plans()) {
        let mut sim = SimRobot::from_plan(plan, SimConfig::ideal()).unwrap();
        let mut worst = (0.0f64, 0.0f64);
        let steps = (plan.period() * RATE).ceil() as usize;
        for k in 0..=steps {
            let t = (k as f64 / RATE).min(plan.period());
            sim.advance_to(t).unwrap();
            let s = plan.sample(t).unwrap();
            sim.write_joints(&s.legs).unwrap();
            let imu = sim.read_attitude().unwrap();
            assert_eq!(imu.time, sim.now());
            let e = (imu.attitude.to_vector() - s.attitude.to_vector())
                .abs()
                .max();
            let rates = imu.attitude_rates().unwrap().to_vector();
            let r = (rates - s.attitude_rates.to_vector()).abs().max();
            worst = (worst.0.max(e), worst.1.max(r));
            // Only the support legs carry the body once the follower has lifted.
            if k > 0 && k < steps {
                for (i, role) in plan.roles().iter().enumerate() {
                    assert_eq!(
                        sim.contacts()[i],
                        *role == LegRole::Support,
                        "{name} t = {t}"
                    );
                }
            }
        }
        assert!(worst.0 < 1e-9, "{name}: attitude off by {:e} rad", worst.0);
        assert!(worst.1 < 1e-9, "{name}: rates off by {:e} rad/s", worst.1);
        // The joint sensors read back exactly what was written.
        let end = plan.sample(plan.period()).unwrap();
        let q = sim.read_joints().unwrap();
        for i in 0..6 {
            assert!((q[i] - end.legs[i].joints).abs().max() < 1e-15);
        }
    }
}

#[test]
fn open_loop_controller_on_the_ideal_sim_follows_the_plan() {
    for (name, plan) in METHODS.iter().zip(plans()) {
        let mut sim = SimRobot::from_plan(plan, SimConfig::ideal()).unwrap();
        let mut ctl = PostureController::new(*plan, ControllerConfig::open_loop()).unwrap();
        let steps = ((plan.period() + 0.1) * RATE).ceil() as usize;
        let mut worst = 0.0f64;
        for k in 0..=steps {
            let t = k as f64 / RATE;
            sim.advance_to(t).unwrap();
            let rep = ctl.step(sim.now(), &mut sim).unwrap();
            assert!(!rep.fallback, "{name}: fallback at {t}");
            let e = (sim.body_attitude().to_vector() - rep.target.to_vector())
                .abs()
                .max();
            worst = worst.max(e);
        }
        assert_eq!(ctl.phase(), Phase::Finished);
        assert!(worst < 1e-9, "{name}: attitude off by {worst:e} rad");
    }
}

#[test]
fn closed_loop_on_the_ideal_sim_stays_within_a_step_of_the_plan() {
    let plan = smooth();
    let mut sim = SimRobot::from_plan(plan, SimConfig::ideal()).unwrap();
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    let steps = ((plan.period() + 0.5) * RATE).ceil() as usize;
    let mut worst = 0.0f64;
    let mut last = None;
    for k in 0..=steps {
        let t = k as f64 / RATE;
        sim.advance_to(t).unwrap();
        let rep = ctl.step(sim.now(), &mut sim).unwrap();
        let e = (sim.body_attitude().to_vector() - rep.target.to_vector())
            .abs()
            .max();
        worst = worst.max(e);
        last = Some(e);
    }
    // The ideal body is exactly where the command puts it, E(t) + correction; the correction
    // answers the one control step of delay the loop sees (Ė·dt ≈ 3e-4 rad at cruise), and
    // decays once the body is at rest.
    let last = last.unwrap();
    assert!(worst < 1e-3, "{worst}");
    assert!(last < worst / 2.0, "{last} vs {worst}");
}

/// On a robot whose joints have acceleration limits, the shaping does no harm: a plan whose
/// period was chosen for those limits is followed exactly, without a clamp, and no joint's
/// commanded velocity changes faster than its limit. (That the shaping acts when the target
/// jumps is shown by `tests/control_adversarial.rs` and the unit tests of `control/limits.rs`.)
#[test]
fn acceleration_limited_commands_still_follow_a_plan_made_for_them() {
    let plan = accel_limited_plan();
    let mut sim = SimRobot::from_plan(plan, SimConfig::ideal()).unwrap();
    let mut ctl = PostureController::new(*plan, ControllerConfig::open_loop()).unwrap();
    let steps = ((plan.period() + 0.1) * RATE).ceil() as usize;
    let (mut worst, mut clamped) = (0.0f64, 0usize);
    let (mut prev, mut v_prev) = (*ctl.last_command(), [[0.0; 3]; 6]);
    let mut peak_acc = 0.0f64;
    for k in 0..=steps {
        let t = k as f64 / RATE;
        sim.advance_to(t).unwrap();
        let rep = ctl.step(sim.now(), &mut sim).unwrap();
        clamped += usize::from(rep.limited);
        let e = (sim.body_attitude().to_vector() - rep.target.to_vector())
            .abs()
            .max();
        worst = worst.max(e);
        if k > 0 {
            for i in 0..6 {
                for j in 0..3 {
                    let v = (rep.command[i].joints[j] - prev[i].joints[j]) * RATE;
                    peak_acc = peak_acc.max((v - v_prev[i][j]).abs() * RATE);
                    v_prev[i][j] = v;
                }
            }
        }
        prev = rep.command;
    }
    assert_eq!(ctl.phase(), Phase::Finished);
    assert!(
        peak_acc <= JOINT_ACCELERATION * (1.0 + 1e-9),
        "commanded acceleration {peak_acc} over {JOINT_ACCELERATION}"
    );
    // The plan uses its limit (the shortest period is set by it) …
    assert!(peak_acc > 0.9 * JOINT_ACCELERATION, "{peak_acc}");
    // … and is followed all the same, exactly: the shaping never had to clamp.
    assert_eq!(clamped, 0);
    assert!(
        worst < 1e-9,
        "attitude off by {worst:e} rad ({clamped} steps clamped)"
    );
}
