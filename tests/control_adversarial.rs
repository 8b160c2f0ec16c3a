//! The controller under adversarial IMU readings: NaN and infinite fields, huge jumps, stale,
//! future and backwards timestamps, failed reads, irregular step times and aggressive gains.
//! Whatever it reads, every command it writes stays inside the joint angle limits, under the
//! rate limits (feed-forward rates included), and within what the rate limits allow since the
//! last command; a step that returns an error writes nothing.

mod hal_support;

use hal_support::{check_command, plans, Scripted};
use hexapose::control::{ControllerConfig, PostureController};
use hexapose::hal::ImuReading;
use hexapose::{Attitude, DriverFault, Error};
use nalgebra::Vector3;
use proptest::prelude::*;

/// What the IMU says at one step.
#[derive(Clone, Debug)]
enum Reading {
    /// The plan's attitude plus an offset (rad), stamped `age` seconds ago.
    Offset([f64; 3], f64),
    /// An attitude far off (up to ±1e6 rad).
    Jump([f64; 3]),
    /// One field NaN or infinite.
    NonFinite(usize, f64),
    /// A timestamp `dt` seconds from the step's time (positive: the future; very negative:
    /// stale).
    Stamp(f64),
    /// A timestamp before the previous reading's.
    Backwards,
    /// The read fails.
    Fails,
}

fn reading() -> impl Strategy<Value = Reading> {
    let angle = -0.3f64..0.3;
    prop_oneof![
        4 => ([angle.clone(), angle.clone(), angle], 0.0f64..0.02)
            .prop_map(|(a, age)| Reading::Offset(a, age)),
        1 => prop::array::uniform3(-1e6f64..1e6).prop_map(Reading::Jump),
        1 => (0usize..7, prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)])
            .prop_map(|(i, x)| Reading::NonFinite(i, x)),
        1 => prop_oneof![-10.0f64..-0.06, 0.001f64..10.0].prop_map(Reading::Stamp),
        1 => Just(Reading::Backwards),
        1 => Just(Reading::Fails),
    ]
}

fn config() -> impl Strategy<Value = ControllerConfig<f64>> {
    (
        0.0f64..20.0,
        0.0f64..200.0,
        0.0f64..0.5,
        0.0f64..0.5,
        0.001f64..0.1,
    )
        .prop_map(|(kp, ki, corr, int, age)| ControllerConfig {
            proportional_gain: kp,
            integral_gain: ki,
            max_correction: corr,
            max_integral: int,
            max_imu_age: age,
            ..ControllerConfig::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn commands_keep_the_limits_whatever_the_imu_says(
        method in 0usize..4,
        cfg in config(),
        script in prop::collection::vec((reading(), prop_oneof![
            6 => Just(0.002f64),
            1 => 1e-7f64..1e-3,
            1 => 0.01f64..0.5,
        ]), 20..160),
        abort_at in prop::option::of(0usize..160),
    ) {
        let plan = &plans()[method];
        let robot = *plan.robot();
        let mut ctl = PostureController::new(*plan, cfg).unwrap();
        let mut hw = Scripted::new();
        let mut prev = *ctl.last_command();
        let mut prev_t: Option<f64> = None;
        let mut t = 0.0;
        let mut last_stamp = 0.0f64;
        for (k, (r, dt)) in script.iter().enumerate() {
            if abort_at == Some(k) {
                ctl.abort().unwrap();
            }
            let expected = plan.sample(t).unwrap().attitude;
            let good = |e: Attitude<f64>, stamp: f64| ImuReading {
                attitude: e,
                angular_velocity: Vector3::new(0.01, -0.02, 0.0),
                time: stamp,
            };
            hw.next = match r {
                Reading::Offset(o, age) => Ok(good(expected + Attitude::new(o[0], o[1], o[2]), t - age)),
                Reading::Jump(j) => Ok(good(Attitude::new(j[0], j[1], j[2]), t)),
                Reading::NonFinite(i, x) => {
                    let mut g = good(expected, t);
                    match i {
                        0 => g.attitude.yaw = *x,
                        1 => g.attitude.pitch = *x,
                        2 => g.attitude.roll = *x,
                        3..=5 => g.angular_velocity[i - 3] = *x,
                        _ => g.time = *x,
                    }
                    Ok(g)
                }
                Reading::Stamp(d) => Ok(good(expected, t + d)),
                Reading::Backwards => Ok(good(expected, last_stamp - 0.01)),
                Reading::Fails => Err(DriverFault::Timeout),
            };
            if let Ok(g) = &hw.next {
                if g.time.is_finite() && g.time <= t {
                    last_stamp = last_stamp.max(g.time);
                }
            }
            let before = hw.writes.len();
            match ctl.step(t, &mut hw) {
                Ok(rep) => {
                    prop_assert_eq!(hw.writes.len(), before + 1);
                    let cmd = hw.writes.last().unwrap();
                    prop_assert_eq!(cmd, &rep.command);
                    let dt_cmd = prev_t.map_or(0.0, |p| t - p);
                    if let Err(why) = check_command(&robot, &prev, dt_cmd, cmd) {
                        return Err(TestCaseError::fail(format!("step {k} at t = {t}: {why}")));
                    }
                    prev = *cmd;
                    prev_t = Some(t);
                }
                Err(e) => {
                    prop_assert_eq!(hw.writes.len(), before, "an error wrote a command");
                    prop_assert_eq!(ctl.last_command(), &prev);
                    prop_assert!(
                        matches!(
                            e,
                            Error::NonFinite { .. } | Error::StaleSensor { .. } | Error::Driver { device: "imu", .. }
                        ),
                        "unexpected error {:?}",
                        e
                    );
                }
            }
            t += dt;
        }
    }
}

#[test]
fn a_stale_or_nan_reading_is_rejected_with_a_typed_error() {
    let plan = &plans()[2];
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    let mut hw = Scripted::new();
    let at = |e: Attitude<f64>, time| ImuReading {
        attitude: e,
        angular_velocity: Vector3::zeros(),
        time,
    };
    let start = plan.attitudes().0;
    hw.next = Ok(at(start, 0.0));
    ctl.step(0.0, &mut hw).unwrap();
    hw.next = Ok(at(start, 0.002 - 0.2));
    assert!(matches!(
        ctl.step(0.002, &mut hw),
        Err(Error::StaleSensor { age, max_age }) if (age - 0.2).abs() < 1e-12 && max_age == 0.05
    ));
    hw.next = Ok(at(Attitude::new(0.0, f64::NAN, 0.0), 0.004));
    assert!(matches!(
        ctl.step(0.004, &mut hw),
        Err(Error::NonFinite {
            what: "IMU reading",
            ..
        })
    ));
    // From the future, and backwards relative to the last accepted reading.
    hw.next = Ok(at(start, 0.1));
    assert!(matches!(
        ctl.step(0.006, &mut hw),
        Err(Error::StaleSensor { age, .. }) if age < 0.0
    ));
    hw.next = Ok(at(start, -0.001));
    assert!(matches!(
        ctl.step(0.008, &mut hw),
        Err(Error::StaleSensor { age, .. }) if age < 0.0
    ));
    // Time must move forward.
    hw.next = Ok(at(start, 0.008));
    assert!(matches!(
        ctl.step(0.008, &mut hw),
        Err(Error::InvalidParameter {
            name: "step time",
            ..
        })
    ));
    assert!(ctl.step(f64::NAN, &mut hw).is_err());
    assert_eq!(hw.writes.len(), 1);
    hw.next = Ok(at(start, 0.01));
    ctl.step(0.01, &mut hw).unwrap();
    assert_eq!(hw.writes.len(), 2);
}

#[test]
fn a_wild_but_fresh_reading_is_bounded_and_limited() {
    let plan = &plans()[2];
    // A flapping reading drives a large correction back and forth: too fast for the servos
    // with a 3° bound (clamped to the rate limits), out of reach with a 30° bound (the plan's
    // own sample is used instead).
    for (bound, want_fallback) in [(0.05, false), (0.5, true)] {
        let cfg = ControllerConfig {
            proportional_gain: 20.0,
            max_correction: bound,
            ..ControllerConfig::default()
        };
        let mut ctl = PostureController::new(*plan, cfg).unwrap();
        let mut hw = Scripted::new();
        let mut prev = *ctl.last_command();
        let (mut fallbacks, mut limited) = (0, 0);
        for k in 0..200 {
            let t = k as f64 * 0.002;
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let e = plan.sample(t).unwrap().attitude + Attitude::new(0.0, 0.3 * sign, -0.2 * sign);
            hw.next = Ok(ImuReading {
                attitude: e,
                angular_velocity: Vector3::zeros(),
                time: t,
            });
            let rep = ctl.step(t, &mut hw).unwrap();
            assert!(rep.correction.to_vector().abs().max() <= bound);
            let dt = if k == 0 { 0.0 } else { 0.002 };
            check_command(plan.robot(), &prev, dt, &rep.command).unwrap();
            fallbacks += usize::from(rep.fallback);
            limited += usize::from(rep.limited);
            prev = rep.command;
        }
        if want_fallback {
            assert!(fallbacks > 100, "{fallbacks}");
        } else {
            assert!(limited > 100, "{limited}");
        }
    }
}
