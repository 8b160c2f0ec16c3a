//! The closed loop as behaviour: with a biased IMU on the simulated robot, the bounded PI
//! correction takes most of the measured attitude error away, it never leaves its configured
//! bounds however large the bias, and the IMU's faults are refused each with its own error.

#![cfg(feature = "sim")]

mod hal_support;

use hal_support::{at, smooth, Scripted};
use hexapose::control::{ControllerConfig, Phase, PostureController};
use hexapose::hal::ImuReading;
use hexapose::sim::{ImuConfig, SimConfig, SimRobot};
use hexapose::{Attitude, Error};
use nalgebra::Vector3;

const DT: f64 = 0.002;

/// What a closed-loop run on the ideal simulator with a biased IMU measured.
struct BiasedRun {
    /// The largest |E(t_m) − E_m| on any axis over the last 0.2 s of the run (rad).
    final_error: f64,
    /// The correction at the last step.
    final_correction: Vector3<f64>,
    /// The largest |correction| on any axis at any step (rad).
    peak_correction: f64,
}

/// Runs the Section 5 S-curve plan to its end and `settle` seconds beyond on the ideal robot,
/// whose IMU reads the true attitude plus `bias` (yaw, pitch, roll; rad).
fn biased_run(bias: [f64; 3], config: ControllerConfig<f64>, settle: f64) -> BiasedRun {
    let plan = smooth();
    let sim_config = SimConfig {
        imu: ImuConfig {
            attitude_bias: bias,
            ..ImuConfig::ideal()
        },
        ..SimConfig::ideal()
    };
    let mut sim = SimRobot::from_plan(plan, sim_config).unwrap();
    let mut ctl = PostureController::new(*plan, config).unwrap();
    let end = plan.period() + settle;
    let steps = (end / DT).ceil() as usize;
    let (from, to) = plan.attitudes();
    let mut out = BiasedRun {
        final_error: 0.0,
        final_correction: Vector3::zeros(),
        peak_correction: 0.0,
    };
    for k in 0..=steps {
        let t = k as f64 * DT;
        sim.advance_to(t).unwrap();
        let rep = ctl.step(sim.now(), &mut sim).unwrap();
        let m = rep
            .measured
            .expect("the ideal IMU always has a fresh reading");
        let c = rep.correction.to_vector();
        out.peak_correction = out.peak_correction.max(c.amax());
        if t > end - 0.2 {
            // The attitude the plan wants at the reading's instant, against the reading.
            let s = plan.path_at(m.time.as_secs_f64()).path.position;
            let expected = from + (to - from) * s;
            let e = (expected.to_vector() - m.attitude.to_vector()).amax();
            out.final_error = out.final_error.max(e);
        }
        out.final_correction = c;
    }
    assert_eq!(ctl.phase(), Phase::Finished);
    out
}

/// For the controller a constant IMU bias looks like a body that sits off its planned attitude
/// (a sagging stance would read the same): open loop the reading stays off by the bias, and
/// the integral of the PI correction brings the reading back onto the plan.
#[test]
fn the_correction_removes_most_of_a_constant_attitude_error() {
    let bias = [0.0, 1f64.to_radians(), -1.5f64.to_radians()];
    let settle = 4.0;
    let open = biased_run(bias, ControllerConfig::open_loop(), settle);
    let closed = biased_run(bias, ControllerConfig::default(), settle);
    // Open loop the error is the bias, all the way.
    assert!(
        (open.final_error - 1.5f64.to_radians()).abs() < 1e-9,
        "open loop {}",
        open.final_error
    );
    assert_eq!(open.peak_correction, 0.0);
    // Closed loop: measured on this run, 0.4% of the open-loop error is left 4 s after the end
    // with the default gains; 30% leaves room for tuning, none for a correction that does
    // nothing.
    let fraction = closed.final_error / open.final_error;
    assert!(
        fraction < 0.3,
        "closed-loop error is {fraction} of open loop"
    );
    // It did so by correcting against the bias on the biased axes.
    for k in 1..3 {
        assert!(
            closed.final_correction[k] * bias[k] < 0.0
                && closed.final_correction[k].abs() > 0.5 * bias[k].abs(),
            "axis {k}: correction {} for bias {}",
            closed.final_correction[k],
            bias[k]
        );
    }
    assert!(closed.peak_correction <= ControllerConfig::<f64>::default().max_correction);
}

/// A bias far beyond what the correction may add: the correction saturates at
/// `max_correction` and never passes it.
#[test]
fn the_correction_never_exceeds_its_bound() {
    let config = ControllerConfig {
        proportional_gain: 0.5,
        integral_gain: 5.0,
        max_correction: 2f64.to_radians(),
        max_integral: 1f64.to_radians(),
        ..ControllerConfig::default()
    };
    let huge = [0.0, 25f64.to_radians(), -25f64.to_radians()];
    let run = biased_run(huge, config, 0.5);
    // K_p·e alone is 12.5°: without the bound the correction would follow it.
    assert!(
        run.peak_correction <= config.max_correction * (1.0 + 1e-12),
        "peak correction {}° above the {}° bound",
        run.peak_correction.to_degrees(),
        config.max_correction.to_degrees()
    );
    assert!(
        run.peak_correction >= config.max_correction * (1.0 - 1e-9),
        "the bound is reached"
    );
}

/// With no proportional gain, the correction is the integral alone, which is held to
/// `max_integral` (below `max_correction`) against wind-up.
#[test]
fn the_integral_never_exceeds_its_bound() {
    let config = ControllerConfig {
        proportional_gain: 0.0,
        integral_gain: 5.0,
        max_correction: 3f64.to_radians(),
        max_integral: 1f64.to_radians(),
        ..ControllerConfig::default()
    };
    let huge = [0.0, 25f64.to_radians(), -25f64.to_radians()];
    let run = biased_run(huge, config, 0.5);
    assert!(
        run.peak_correction <= config.max_integral * (1.0 + 1e-12),
        "peak correction {}° above the {}° integral bound",
        run.peak_correction.to_degrees(),
        config.max_integral.to_degrees()
    );
    assert!(run.peak_correction >= config.max_integral * (1.0 - 1e-9));
}

/// A reading at `attitude` stamped `time` seconds after the epoch.
fn reading(attitude: Attitude<f64>, time: f64) -> ImuReading<f64> {
    ImuReading {
        attitude,
        angular_velocity: Vector3::zeros(),
        time: at(time),
    }
}

/// A controller that has taken one good step at t = 0.1 s with a reading stamped 0.098 s, and
/// the driver it used.
fn running() -> (
    PostureController<f64, 6, hexapose::AnyProfile<f64>>,
    Scripted,
) {
    let plan = smooth();
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    let mut hw = Scripted::new();
    let e0 = plan.attitudes().0;
    hw.next = Ok(reading(e0, 0.0));
    ctl.step(at(0.0), &mut hw).unwrap();
    hw.next = Ok(reading(e0, 0.098));
    ctl.step(at(0.1), &mut hw).unwrap();
    assert_eq!(hw.writes.len(), 2);
    (ctl, hw)
}

/// Steps at 0.102 s with `r` and checks that exactly `want` is returned and nothing written.
fn refused(r: ImuReading<f64>, want: Error) {
    let (mut ctl, mut hw) = running();
    let held = *ctl.last_command();
    hw.next = Ok(r);
    assert_eq!(ctl.step(at(0.102), &mut hw), Err(want), "for {r:?}");
    assert_eq!(hw.writes.len(), 2, "nothing is written");
    assert_eq!(ctl.last_command(), &held);
    // A good reading afterwards is accepted again.
    hw.next = Ok(reading(smooth().attitudes().0, 0.1035));
    ctl.step(at(0.104), &mut hw).unwrap();
    assert_eq!(hw.writes.len(), 3);
}

#[test]
fn a_stale_reading_is_refused_as_stale() {
    let e0 = smooth().attitudes().0;
    // 0.102 − 0.05 = 0.052: a reading 50.5 ms old is just too old for the 50 ms default. The
    // age is the exact difference of the instants.
    let r = reading(e0, 0.0515);
    let (age, max_age) = (0.0505, 0.05);
    refused(r, Error::StaleSensor { age, max_age });
}

#[test]
fn a_reading_from_the_future_is_refused_as_stale() {
    let e0 = smooth().attitudes().0;
    let r = reading(e0, 0.103);
    refused(
        r,
        Error::StaleSensor {
            age: -0.001,
            max_age: 0.05,
        },
    );
}

#[test]
fn a_reading_older_than_the_last_accepted_one_is_refused_as_stale() {
    let e0 = smooth().attitudes().0;
    // Fresh enough by its age (4 ms), but before the 0.098 s reading already used.
    let r = reading(e0, 0.097);
    refused(
        r,
        Error::StaleSensor {
            age: -0.001,
            max_age: 0.05,
        },
    );
}

#[test]
fn a_non_finite_reading_is_refused_as_non_finite() {
    let e0 = smooth().attitudes().0;
    let want = Error::NonFinite {
        what: "IMU reading",
        leg: None,
    };
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut a = e0.to_vector();
        a[1] = bad;
        refused(reading(Attitude::from_vector(&a), 0.1), want);
        let mut r = reading(e0, 0.1);
        r.angular_velocity[2] = bad;
        refused(r, want);
    }
}

/// Regression: a correction used to tilt the legs in the air with the body (their joints were
/// held), which on this plan lowered leg 4's foot, 3 mm above the ground at the planned attitude,
/// onto it; the simulated body then rested on leg 4 instead of leg 2 and followed only half of
/// the correction, so the integral wound up past the bias. With the air feet kept where the plan
/// puts them, the body follows the correction and the integral settles on the bias.
#[test]
fn the_integral_settles_on_a_constant_bias() {
    let bias = [0.0, 1f64.to_radians(), -1.5f64.to_radians()];
    let run = biased_run(bias, ControllerConfig::default(), 4.0);
    for k in 1..3 {
        let c = run.final_correction[k];
        assert!(
            (c + bias[k]).abs() < 0.03 * bias[k].abs(),
            "axis {k}: correction {:.4}° against a bias of {:.4}°",
            c.to_degrees(),
            bias[k].to_degrees()
        );
    }
}

/// The freshness bounds are inclusive where the configuration says so: a reading exactly
/// `max_imu_age` old is still fresh (only an age *above* it is stale), a reading stamped at the
/// step's own instant is not from the future, and the same reading delivered twice (an IMU
/// polled faster than it updates) is not older than itself. The times are dyadic, so every
/// age here is exact.
#[test]
fn the_freshness_bounds_are_inclusive() {
    let plan = smooth();
    let config = ControllerConfig {
        max_imu_age: 0.0625,
        ..ControllerConfig::default()
    };
    let mut ctl = PostureController::new(*plan, config).unwrap();
    let mut hw = Scripted::new();
    let e0 = plan.attitudes().0;
    // Age 0: stamped at the step's instant.
    hw.next = Ok(reading(e0, 0.0));
    ctl.step(at(0.0), &mut hw).unwrap();
    // The same reading again, 1/64 s later.
    ctl.step(at(0.015625), &mut hw).unwrap();
    // Exactly max_imu_age old: 0.125 − 0.0625.
    hw.next = Ok(reading(e0, 0.0625));
    ctl.step(at(0.125), &mut hw).unwrap();
    assert_eq!(hw.writes.len(), 3, "every reading was accepted");
}

/// The integral term integrates the error over the time between the steps that used a reading,
/// and after an outage over at most `max_imu_age`: with the proportional gain zero, a constant
/// 0.01 rad pitch error (each reading 0.01 rad above the plan's attitude at its instant) gives
/// an integral of −0.01 rad × (the summed intervals) × the integral gain.
#[test]
fn the_integral_accumulates_the_error_over_the_time_between_readings() {
    let plan = smooth();
    let config = ControllerConfig {
        proportional_gain: 0.0,
        ..ControllerConfig::default()
    };
    let gain = config.integral_gain;
    let mut ctl = PostureController::new(*plan, config).unwrap();
    let mut hw = Scripted::new();
    let (from, to) = plan.attitudes();
    let off = 0.01;
    let biased = |t: f64| {
        let e = from + (to - from) * plan.path_at(t).path.position;
        Attitude::new(e.yaw, e.pitch + off, e.roll)
    };
    // Three steps 2 ms apart, then one after a 0.3 s outage (capped at max_imu_age = 0.05 s).
    let mut elapsed = 0.0;
    let mut last = None;
    for (t, expected_elapsed) in [(0.0, 0.0), (0.002, 0.002), (0.004, 0.004), (0.304, 0.054)] {
        hw.next = Ok(reading(biased(t), t));
        let rep = ctl.step(at(t), &mut hw).unwrap();
        if let Some(t0) = last {
            elapsed += f64::min(t - t0, 0.05);
        }
        last = Some(t);
        assert!((elapsed - expected_elapsed).abs() < 1e-12);
        let want = -off * gain * elapsed;
        let got = rep.correction.pitch;
        assert!(
            (got - want).abs() <= 1e-3 * off * gain * elapsed + 1e-12,
            "at t = {t}: integral {got:e}, want {want:e}"
        );
    }
}

/// A leg in the air holds the joints it was measured at: exactly, open loop, and within a few
/// hundredths of a radian under a correction (which only keeps its foot where the plan puts it).
#[test]
fn a_leg_in_the_air_holds_its_measured_joints() {
    let plan = smooth();
    let held = plan.stance().held;
    let air: Vec<usize> = (0..6)
        .filter(|&i| plan.roles()[i] == hexapose::LegRole::Air)
        .collect();
    assert_eq!(air, [3, 4], "the Section 5 stance lifts legs 4 and 5");
    let (from, to) = plan.attitudes();
    for (config, bias, tolerance) in [
        (ControllerConfig::open_loop(), 0.0, 0.0),
        (ControllerConfig::default(), 1f64.to_radians(), 0.05),
    ] {
        let mut ctl = PostureController::new(*plan, config).unwrap();
        let mut hw = Scripted::new();
        for k in 0..=20 {
            let t = k as f64 * 0.05;
            let e = from + (to - from) * plan.path_at(t).path.position;
            hw.next = Ok(reading(Attitude::new(e.yaw, e.pitch + bias, e.roll), t));
            let rep = ctl.step(at(t), &mut hw).unwrap();
            for &i in &air {
                let q = rep.command[i].joints;
                assert!(
                    (q - held[i]).amax() <= tolerance,
                    "leg {} at t = {t}: {q:?} against the held {:?}",
                    i + 1,
                    held[i]
                );
                assert_eq!(rep.command[i].rates, Vector3::zeros());
            }
        }
    }
}

/// A leg in the air stays in the solution family it was measured in, even where the inverse
/// kinematics would pick the other one first. Leg 4 is measured at (12°, −90°, −150°): femur
/// straight down, knee folded so far that the foot is behind the coxa axis. With its coxa free
/// over ±180° and its knee to −170°, the same foot also has a solution with the coxa turned a
/// half-turn (the family the solver tries first), inside the limits. Under a correction the
/// controller keeps the foot where the plan puts it with the joints near the held ones; it must
/// not swing the leg over to the other family.
#[test]
fn a_leg_in_the_air_stays_in_its_measured_family() {
    use hexapose::{JointLimits, PeriodChoice, PlanRequest, PlannerConfig, PosturePlanner};
    let mut specs = hexapose::paper_prototype::<f64>().specs();
    specs[3].limits.coxa = JointLimits::from_degrees(hexapose::DegreeLimits {
        min_deg: -180.0,
        max_deg: 180.0,
        max_rate_deg_s: 300.0,
    });
    specs[3].limits.tibia = JointLimits::from_degrees(hexapose::DegreeLimits {
        min_deg: -170.0,
        max_deg: 0.0,
        max_rate_deg_s: 300.0,
    });
    let robot = hexapose::Robot::new(specs).unwrap();
    let held = Vector3::new(12f64, -90.0, -150.0).map(f64::to_radians);
    let leg = &robot.legs()[3];
    // The precondition: the solver's first answer for this foot is the other family.
    let first = leg.inverse(&leg.forward(&held)).unwrap();
    assert!(
        (first - held).amax() > 3.0,
        "the solver picks the held family itself: {first:?}"
    );
    let mut request = PlanRequest::<f64, 6>::paper_section5();
    request.joints[3] = held;
    let plan = PosturePlanner::new(PlannerConfig {
        period: PeriodChoice::Natural,
        ..PlannerConfig::new(robot)
    })
    .plan(&request)
    .unwrap();
    assert_eq!(plan.roles()[3], hexapose::LegRole::Air);
    let (from, to) = plan.attitudes();
    let mut ctl = PostureController::new(plan, ControllerConfig::default()).unwrap();
    let mut hw = Scripted::new();
    let bias = 1f64.to_radians();
    for k in 0..=20 {
        let t = k as f64 * 0.05 * plan.period();
        let e = from + (to - from) * plan.path_at(t).path.position;
        hw.next = Ok(reading(Attitude::new(e.yaw, e.pitch + bias, e.roll), t));
        let rep = ctl.step(at(t), &mut hw).unwrap();
        let q = rep.command[3].joints;
        assert!(
            (q - held).amax() <= 0.05,
            "at t = {t}: leg 4 at {q:?}, held at {held:?}"
        );
    }
}
