//! `abort()` from random points of every plan: the body comes to rest along the path (s never
//! decreases and never passes 1) with a jerk-limited stop from the current ṡ and s̈ (no jump in
//! ṡ or s̈ at the abort), the jerk stays within the stop's bound, and every command keeps the
//! joint limits. Run on the ideal simulated robot in closed loop.

#![cfg(feature = "sim")]

mod hal_support;

use hal_support::{check_command, plans, METHODS};
use hexapose::control::{ControllerConfig, Phase, PostureController};
use hexapose::sim::{SimConfig, SimRobot};
use hexapose::Profile;
use proptest::prelude::*;

const DT: f64 = 0.002;

fn abort_case(method: usize, at: f64, stop_jerk: f64) -> Result<(), TestCaseError> {
    let plan = &plans()[method];
    let name = METHODS[method];
    let cfg = ControllerConfig {
        stop_jerk,
        ..ControllerConfig::default()
    };
    let mut sim = SimRobot::from_plan(plan, SimConfig::ideal()).unwrap();
    let mut ctl = PostureController::new(*plan, cfg).unwrap();
    let abort_time = at * plan.period();
    let mut k = 0usize;
    let mut t = 0.0;
    let mut prev = *ctl.last_command();
    let mut prev_t = 0.0;
    loop {
        sim.advance_to(t).unwrap();
        let rep = ctl.step(sim.now(), &mut sim).unwrap();
        check_command(plan.robot(), &prev, t - prev_t, &rep.command)
            .map_err(|e| TestCaseError::fail(format!("{name} before abort: {e}")))?;
        prev = rep.command;
        prev_t = t;
        k += 1;
        t = k as f64 * DT;
        if t > abort_time {
            break;
        }
    }
    let before = ctl.path();
    let stop = ctl.abort().unwrap();
    prop_assert_eq!(ctl.abort().unwrap(), stop, "a second abort changes nothing");

    // The stop's jerk bound: the configured one, or, where the plan itself needs more to stop
    // without reversing or passing s = 1, no more than the plan's own peak jerk.
    let k_time = plan.profile().duration() / plan.period();
    let plan_jerk = plan.profile().peak_jerk() * k_time.powi(3);
    let bound = stop_jerk.max(plan_jerk);
    prop_assert!(stop.peak_jerk().is_finite());
    prop_assert!(
        stop.peak_jerk() <= bound * (1.0 + 1e-6),
        "{} stop jerk {} above {}",
        name,
        stop.peak_jerk(),
        bound
    );
    prop_assert!(before.position + stop.distance() <= 1.0 + 1e-12);

    let mut last = before;
    let mut first = true;
    let (from, to) = plan.attitudes();
    let mut steps = 0;
    while ctl.phase() != Phase::Stopped || steps < 10 {
        sim.advance_to(t).unwrap();
        let rep = ctl.step(sim.now(), &mut sim).unwrap();
        let p = rep.path;
        prop_assert!(p.position >= last.position - 1e-12, "{} s went back", name);
        prop_assert!(p.position <= 1.0 + 1e-12);
        prop_assert!(p.velocity >= 0.0);
        let jerk = (p.acceleration - last.acceleration).abs() / DT;
        prop_assert!(
            jerk <= stop.peak_jerk() * (1.0 + 1e-6) + 1e-9,
            "{} jerk {} at t = {}",
            name,
            jerk,
            t
        );
        if first {
            // No jump at the abort: ṡ moves by at most |s̈|·dt plus the jerk's share.
            let amax = before.acceleration.abs() + stop.peak_jerk() * DT;
            prop_assert!((p.velocity - before.velocity).abs() <= amax * DT + 1e-12);
            first = false;
        }
        // On the path: the target is E(s), and the ideal robot is there up to the loop's lag.
        let on_path = from + (to - from) * p.position;
        prop_assert!((rep.target.to_vector() - on_path.to_vector()).abs().max() < 1e-12);
        let lag = (sim.body_attitude().to_vector() - on_path.to_vector())
            .abs()
            .max();
        prop_assert!(lag < 2e-3, "{} body {} rad off the path", name, lag);
        check_command(plan.robot(), &prev, t - prev_t, &rep.command)
            .map_err(|e| TestCaseError::fail(format!("{name} during the stop: {e}")))?;
        prev = rep.command;
        prev_t = t;
        last = p;
        k += 1;
        t = k as f64 * DT;
        if ctl.phase() == Phase::Stopped {
            steps += 1;
        }
        prop_assert!(
            t < abort_time + stop.duration() + 0.1,
            "{} never stopped",
            name
        );
    }
    prop_assert_eq!(last.velocity, 0.0);
    prop_assert_eq!(last.acceleration, 0.0);
    prop_assert!((last.position - (before.position + stop.distance()).min(1.0)).abs() < 1e-9);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn abort_reaches_rest_along_the_path_with_bounded_jerk(
        method in 0usize..4,
        at in 0.0f64..1.1,
        stop_jerk in prop_oneof![Just(8.0f64), 2.0f64..40.0],
    ) {
        abort_case(method, at, stop_jerk)?;
    }
}

#[test]
fn abort_at_cruise_is_the_paper_like_stop() {
    // From the S-curve's cruise (ṡ = A·T_a², s̈ = 0) with jerk A the stop takes 2·T_a.
    abort_case(2, 0.5, 8.0).unwrap();
    let plan = &plans()[2];
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    let mut sim = SimRobot::from_plan(plan, SimConfig::ideal()).unwrap();
    for k in 0..=500 {
        let t = k as f64 * DT;
        sim.advance_to(t).unwrap();
        ctl.step(sim.now(), &mut sim).unwrap();
    }
    let stop = ctl.abort().unwrap();
    assert!((stop.duration() - 0.6).abs() < 1e-9);
    assert!((stop.peak_deceleration() - 2.4).abs() < 1e-9);
}

#[test]
fn abort_near_the_end_ends_at_the_end() {
    // Late in the linear plan ṡ is still 1/T: a stop with jerk 8 would overshoot s = 1.
    abort_case(0, 0.97, 8.0).unwrap();
    abort_case(1, 0.99, 8.0).unwrap();
}

#[test]
fn abort_before_the_start_and_after_the_end_is_at_rest() {
    let plan = &plans()[3];
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    assert_eq!(ctl.abort().unwrap().duration(), 0.0);
    let mut sim = SimRobot::from_plan(plan, SimConfig::ideal()).unwrap();
    let rep = ctl.step(sim.now(), &mut sim).unwrap();
    assert_eq!(rep.phase, Phase::Stopped);
    assert_eq!(rep.path.position, 0.0);
    abort_case(3, 1.05, 8.0).unwrap();
}
