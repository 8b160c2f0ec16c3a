//! The controller's clock: instants in integers, so an `f32` controller steps as precisely after
//! a day of uptime, or across the wrap of a 32-bit millisecond counter, as at boot; and no
//! interval, however long, turns into a NaN for a driver.

use std::time::Duration;

use hexapose::control::{ControllerConfig, Phase, PostureController};
use hexapose::hal::{
    AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators, WrappingTicks,
};
use hexapose::{
    DriverFault, Error, LegMotion, PeriodChoice, PlanRequest, PlannerConfig, PosturePlan,
    PosturePlanner, Profile, Real, Robot,
};

/// A perfect robot: its IMU reads the plan's attitude at the instant it is read, stamped with
/// that instant; every command written is kept.
struct Perfect<'a, T: Real, P> {
    plan: &'a PosturePlan<T, 6, P>,
    start: Instant,
    now: Instant,
    writes: Vec<[LegMotion<T>; 6]>,
}

impl<T: Real, P> ErrorType for Perfect<'_, T, P> {
    type Error = DriverFault;
}

impl<T: Real, P> JointActuators<T, 6> for Perfect<'_, T, P> {
    fn write_joints(&mut self, targets: &[LegMotion<T>; 6]) -> Result<(), DriverFault> {
        self.writes.push(*targets);
        Ok(())
    }
}

impl<T: Real, P: Profile<T>> AttitudeSensor<T> for Perfect<'_, T, P> {
    fn read_attitude(&mut self) -> Result<ImuReading<T>, DriverFault> {
        let plan_time: T = nalgebra::convert(self.now.secs_since(self.start));
        let s = self
            .plan
            .sample(plan_time)
            .map_err(|_| DriverFault::Other)?;
        Ok(ImuReading {
            attitude: s.attitude,
            angular_velocity: nalgebra::Vector3::zeros(),
            time: self.now,
        })
    }
}

/// The Section 5 maneuver on the paper's robot in `T`, every joint limited to 4 rad/s² when
/// `accelerations`.
fn plan<T: Real>(accelerations: bool) -> PosturePlan<T, 6, impl Profile<T> + Copy> {
    let mut specs = hexapose::paper_prototype::<T>().specs();
    if accelerations {
        for s in &mut specs {
            for l in [&mut s.limits.coxa, &mut s.limits.femur, &mut s.limits.tibia] {
                l.max_acceleration = Some(nalgebra::convert(4.0));
            }
        }
    }
    PosturePlanner::new(PlannerConfig {
        period: PeriodChoice::Shortest,
        ..PlannerConfig::new(Robot::new(specs).unwrap())
    })
    .plan(&PlanRequest::paper_section5())
    .unwrap()
}

/// Steps an `f32` controller at the instants `clock(k)`, k = 0, 1, …, one every 2 ms (500 Hz)
/// for 2.1 s, past the plan's end; returns every command and checks that every step is
/// accepted and on the plan.
fn run_f32(mut clock: impl FnMut(u64) -> Instant) -> Vec<[LegMotion<f32>; 6]> {
    let plan = plan::<f32>(true);
    let mut ctl = PostureController::new(plan, ControllerConfig::default()).unwrap();
    let start = clock(0);
    let mut hw = Perfect {
        plan: &plan,
        start,
        now: start,
        writes: Vec::new(),
    };
    let steps = 1050;
    assert_eq!(ctl.start_time(), None, "no plan time before the first step");
    for k in 0..steps {
        let now = if k == 0 { start } else { clock(k) };
        hw.now = now;
        let rep = ctl
            .step(now, &mut hw)
            .unwrap_or_else(|e| panic!("step {k} refused: {e}"));
        // The first step's instant is the plan's start, whatever the later steps.
        assert_eq!(ctl.start_time(), Some(start), "step {k}");
        // The plan time is the exact 2 ms grid, and the target the plan's attitude there.
        let grid = k as f64 * 0.002;
        assert_eq!(f64::from(rep.plan_time), grid as f32 as f64, "step {k}");
        let want = plan.path_at(rep.plan_time);
        assert_eq!(rep.target, want.attitude, "step {k}");
        // A perfect IMU: no correction, and (the plan respecting its own limits) the command
        // is the plan's own joints to f32 rounding.
        assert!(rep.correction.to_vector().amax() < 1e-5, "step {k}");
        let sample = plan.sample(rep.plan_time).unwrap();
        for i in 0..6 {
            let d = (rep.command[i].joints - sample.legs[i].joints).amax();
            assert!(d < 1e-4, "step {k} leg {}: {d} rad off the plan", i + 1);
        }
    }
    assert_eq!(ctl.phase(), Phase::Finished);
    assert_eq!(hw.writes.len(), steps as usize);
    hw.writes
}

/// An `f32` clock since boot has 7.8 ms steps after a day, so a 500 Hz controller fed one refused
/// 743 of 1000 steps as not later than the last. On instants it accepts every step, and writes
/// bit for bit what a controller started at boot writes.
#[test]
fn an_f32_controller_after_a_day_of_uptime_steps_as_at_boot() {
    let at_boot = run_f32(|k| Instant::from_millis(2 * k));
    let day = Instant::from_secs(86_400);
    let after_a_day = run_f32(|k| {
        day.checked_add(Duration::from_millis(2 * k))
            .expect("in range")
    });
    assert_eq!(after_a_day, at_boot);
}

/// A millisecond SysTick in a `u32` wraps after 49.7 days; extended by `WrappingTicks` its counts
/// are instants that run on through the wrap (here 1 s into the plan).
#[test]
fn an_f32_controller_steps_through_the_wrap_of_a_millisecond_counter() {
    let at_boot = run_f32(|k| Instant::from_millis(2 * k));
    let mut ticks = WrappingTicks::new(1_000).unwrap();
    let first = u32::MAX - 999;
    let through_the_wrap = run_f32(|k| ticks.instant(first.wrapping_add(2 * k as u32)));
    assert_eq!(through_the_wrap, at_boot);
}

/// Two finite float times can be an infinite interval apart (−f64::MAX then f64::MAX): with
/// acceleration-limited joints the limiter turned that interval into NaN for every servo. Such
/// times are no instants: they are refused where they would become one.
#[test]
fn float_times_an_infinite_interval_apart_are_no_instants() {
    for t in [-f64::MAX, f64::MAX] {
        assert!(
            matches!(
                Instant::from_secs_f64(t),
                Err(Error::InvalidParameter { .. })
            ),
            "{t}"
        );
    }
}

/// The longest interval instants can span, from the epoch to `Instant::MAX` (5.8e11 years),
/// between two steps of acceleration-limited joints: in `f32` its square overflows, yet every
/// value written is finite and inside the joint limits.
#[test]
fn the_longest_step_writes_only_finite_values() {
    fn longest<T: Real>() {
        let plan = plan::<T>(true);
        let mut ctl = PostureController::new(plan, ControllerConfig::default()).unwrap();
        let mut hw = Perfect {
            plan: &plan,
            start: Instant::EPOCH,
            now: Instant::EPOCH,
            writes: Vec::new(),
        };
        ctl.step(Instant::EPOCH, &mut hw).unwrap();
        hw.now = Instant::MAX;
        let rep = ctl.step(Instant::MAX, &mut hw).unwrap();
        assert_eq!(rep.phase, Phase::Finished);
        assert_eq!(hw.writes.len(), 2);
        let robot = plan.robot();
        for cmd in &hw.writes {
            for (i, m) in cmd.iter().enumerate() {
                let lim = robot.legs()[i].limits();
                for (j, joint) in hexapose::Joint::ALL.iter().enumerate() {
                    let l = lim.get(*joint);
                    let (q, r) = (m.joints[j], m.rates[j]);
                    assert!(q.is_finite() && r.is_finite(), "leg {} {joint}", i + 1);
                    assert!(q >= l.min && q <= l.max && r.abs() <= l.max_rate);
                }
            }
        }
    }
    longest::<f64>();
    longest::<f32>();
}
