//! The controller under adversarial IMU readings: NaN and infinite fields, huge jumps, stale,
//! future and backwards timestamps, failed reads, irregular step times and aggressive gains.
//! Whatever it reads, every command it writes stays inside the joint angle limits, under the
//! rate limits (feed-forward rates included), and within what the rate limits allow since the
//! last command; a step that returns an error writes nothing. On a robot whose joints have
//! acceleration limits, the commanded velocity also changes no faster than they allow.

mod hal_support;

use hal_support::{
    accel_limited_plan, at, check_acceleration, check_command, plans, Plan, Scripted,
};
use hexapose::control::{ControllerConfig, PostureController};
use hexapose::hal::{Device, ImuReading, Instant};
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
    /// One field of the attitude or the angular velocity NaN or infinite.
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
        // Any angle within two turns: beyond them a reading is refused (OutOfRange).
        1 => prop::array::uniform3(-12.5f64..12.5).prop_map(Reading::Jump),
        1 => prop::array::uniform3(-1e6f64..1e6).prop_map(Reading::Jump),
        1 => (0usize..6, prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)])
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

/// A run of steps: each step's reading, and the time to the next step (mostly a 500 Hz loop,
/// sometimes far shorter or longer).
fn script() -> impl Strategy<Value = Vec<(Reading, f64)>> {
    let step = prop_oneof![
        6 => Just(0.002f64),
        1 => 1e-7f64..1e-3,
        1 => 0.01f64..0.5,
    ];
    prop::collection::vec((reading(), step), 20..160)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn commands_keep_the_limits_whatever_the_imu_says(
        method in 0usize..4,
        cfg in config(),
        script in script(),
        abort_at in prop::option::of(0usize..160),
    ) {
        run(&plans()[method], cfg, &script, abort_at)?;
    }

    #[test]
    fn commands_keep_acceleration_limits_whatever_the_imu_says(
        cfg in config(),
        script in script(),
        abort_at in prop::option::of(0usize..160),
    ) {
        run(accel_limited_plan(), cfg, &script, abort_at)?;
    }
}

/// How long the test's clock has run when the script starts (s): stamps up to 10 s before a
/// step's instant stay after the epoch.
const CLOCK_AT_START: f64 = 20.0;

/// Runs `script` (a reading and the time to the next step, per step) through a controller for
/// `plan`, checking every command it writes.
fn run(
    plan: &Plan,
    cfg: ControllerConfig<f64>,
    script: &[(Reading, f64)],
    abort_at: Option<usize>,
) -> Result<(), TestCaseError> {
    let robot = *plan.robot();
    let mut ctl = PostureController::new(*plan, cfg).unwrap();
    let mut hw = Scripted::new();
    let mut prev = *ctl.last_command();
    let mut prev_now: Option<Instant> = None;
    let mut v_prev = [[0.0; 3]; 6];
    let mut dt_prev = 0.0;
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
            time: at(CLOCK_AT_START + stamp),
        };
        hw.next = match r {
            Reading::Offset(o, age) => {
                Ok(good(expected + Attitude::new(o[0], o[1], o[2]), t - age))
            }
            Reading::Jump(j) => Ok(good(Attitude::new(j[0], j[1], j[2]), t)),
            Reading::NonFinite(i, x) => {
                let mut g = good(expected, t);
                match i {
                    0 => g.attitude.yaw = *x,
                    1 => g.attitude.pitch = *x,
                    2 => g.attitude.roll = *x,
                    _ => g.angular_velocity[i - 3] = *x,
                }
                Ok(g)
            }
            Reading::Stamp(d) => Ok(good(expected, t + d)),
            Reading::Backwards => Ok(good(expected, last_stamp - 0.01)),
            Reading::Fails => Err(DriverFault::Timeout),
        };
        let now = at(CLOCK_AT_START + t);
        if let Ok(g) = &hw.next {
            if g.time <= now {
                last_stamp = last_stamp.max(g.time.secs_since(at(CLOCK_AT_START)));
            }
        }
        let before = hw.writes.len();
        match ctl.step(now, &mut hw) {
            Ok(rep) => {
                prop_assert_eq!(hw.writes.len(), before + 1);
                let cmd = hw.writes.last().unwrap();
                prop_assert_eq!(cmd, &rep.command);
                // The interval the controller saw: between the instants, not the float times.
                let dt_cmd = prev_now.map_or(0.0, |p| now.secs_since(p));
                if let Err(why) = check_command(&robot, &prev, dt_cmd, cmd) {
                    return Err(TestCaseError::fail(format!("step {k} at t = {t}: {why}")));
                }
                v_prev = check_acceleration(&robot, &prev, (&v_prev, dt_prev), dt_cmd, cmd)
                    .map_err(|why| TestCaseError::fail(format!("step {k} at t = {t}: {why}")))?;
                if dt_cmd > 0.0 {
                    dt_prev = dt_cmd;
                }
                prev = *cmd;
                prev_now = Some(now);
            }
            Err(e) => {
                prop_assert_eq!(hw.writes.len(), before, "an error wrote a command");
                prop_assert_eq!(ctl.last_command(), &prev);
                prop_assert!(
                    matches!(
                        e,
                        Error::NonFinite { .. }
                            | Error::OutOfRange { .. }
                            | Error::StaleSensor { .. }
                            | Error::Driver {
                                device: Device::AttitudeSensor,
                                ..
                            }
                    ),
                    "unexpected error {:?}",
                    e
                );
            }
        }
        t += dt;
    }
    Ok(())
}
