//! The sampling paths allocate nothing: [`Robot::map_pose`], [`Robot::joints_at`],
//! [`Leg::inverse`], [`Leg::jacobian`] and [`Leg::joint_rates`] are called many times under a
//! counting global allocator, in `f64` and `f32`, and the count must not move. So are planning,
//! sampling a plan at 1 kHz, and `PostureController::step` and `abort()` over a whole plan.
//!
//! The allocator counts only on a thread that has armed it (a thread-local flag), so the test
//! harness's own allocations on other threads (output capture, result reporting) are not counted.
//! A lock keeps the tests of this file from measuring at the same time, and a sanity test checks
//! that an allocation made while armed is seen.

// `GlobalAlloc` needs an `unsafe impl`; the library itself keeps `#![forbid(unsafe_code)]`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use hexapose::control::{ControllerConfig, Phase, PostureController};
use hexapose::hal::{AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators};
use hexapose::{
    paper_prototype, Attitude, BodyPose, BodyRates, DriverFault, HexapodPlanner, LegMotion,
    PlanRequest, PosturePlan, Profile, Real, Stance,
};
use nalgebra::Vector3;

/// `System`, counting every allocation (alloc, alloc_zeroed, realloc) made on an armed thread.
struct Counting;

/// Allocations made on armed threads since the start of the process.
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Whether allocations on this thread are counted. `const`-initialised with no destructor,
    /// so reading it never allocates and works during thread teardown.
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

/// Serialises the measured sections of the tests in this file.
static MEASURING: Mutex<()> = Mutex::new(());

fn note_allocation() {
    if ARMED.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

// SAFETY: every method forwards to `System` with the caller's arguments unchanged; counting
// touches only an atomic and a const thread-local, neither of which allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note_allocation();
        // SAFETY: the caller upholds `GlobalAlloc::alloc`'s contract, which `System` shares.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note_allocation();
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note_allocation();
        // SAFETY: `ptr` and `layout` come from this allocator, that is from `System`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` and `layout` come from this allocator, that is from `System`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` on the current thread with counting armed; returns its result and the number of
/// allocations it made.
fn allocations_in<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let _guard = MEASURING.lock().unwrap_or_else(|e| e.into_inner());
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    ARMED.with(|a| a.set(true));
    let out = f();
    ARMED.with(|a| a.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    (out, after - before)
}

const CALLS: usize = 20_000;

/// A small attitude and its rates that vary with `k`, inside the legs' reach.
fn pose_at<T: Real>(k: usize) -> (BodyPose<T>, BodyRates<T>) {
    let t = (k % 1000) as f64 / 1000.0;
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    let pose = BodyPose {
        position: Vector3::new(c(0.0), c(0.005 * t), c(-0.004 * t)),
        attitude: Attitude::new(c(0.08 * t), c(0.10 * t - 0.03), c(-0.06 * t)),
    };
    let rates = BodyRates {
        velocity: Vector3::new(c(0.0), c(0.01), c(-0.008)),
        attitude_rates: Attitude::new(c(0.16), c(0.2), c(-0.12)),
    };
    (pose, rates)
}

/// Joint angles inside the paper's limits, away from the straight knee, varying with `k`.
fn joints_at_k<T: Real>(k: usize) -> Vector3<T> {
    let t = (k % 997) as f64 / 997.0;
    Vector3::new(-0.4 + 0.8 * t, -0.3 + 0.9 * t, -2.2 + 1.4 * t).map(nalgebra::convert::<f64, T>)
}

/// Whole-robot calls; returns how many succeeded.
fn robot_calls<T: Real>() -> usize {
    let robot = paper_prototype::<T>();
    let q = Vector3::new(0.0, 0.2, -1.6).map(nalgebra::convert::<f64, T>);
    let stance = Stance::measure(&robot, &[q; 6], [true; 6], &BodyPose::default())
        .expect("finite standing pose");
    let mut out = [LegMotion::<T>::default(); 6];
    let (ok, allocations) = allocations_in(|| {
        let mut ok = 0;
        for k in 0..CALLS {
            let (pose, rates) = pose_at::<T>(k);
            let (pose, rates) = (black_box(pose), black_box(rates));
            ok += usize::from(robot.map_pose(&stance, &pose, &rates, &mut out).is_ok());
            black_box(&out);
            ok += usize::from(black_box(robot.joints_at(&stance, &pose)).is_ok());
        }
        ok
    });
    assert_eq!(allocations, 0, "the whole-robot mapping allocated");
    ok
}

/// One-leg calls on every leg; returns how many succeeded.
fn leg_calls<T: Real>() -> usize {
    let robot = paper_prototype::<T>();
    let v = Vector3::new(0.01, -0.02, 0.015).map(nalgebra::convert::<f64, T>);
    let (ok, allocations) = allocations_in(|| {
        let mut ok = 0;
        for k in 0..CALLS {
            for leg in robot.legs() {
                let q = black_box(joints_at_k::<T>(k));
                let p = black_box(leg.forward(&q));
                ok += usize::from(black_box(leg.inverse(&p)).is_ok());
                black_box(leg.jacobian(&q));
                ok += usize::from(black_box(leg.joint_rates(&q, &v)).is_ok());
            }
        }
        ok
    });
    assert_eq!(allocations, 0, "the one-leg kinematics allocated");
    ok
}

#[test]
fn the_counter_sees_an_allocation() {
    let (_, allocations) = allocations_in(|| black_box(Vec::<u8>::with_capacity(16)));
    assert_eq!(allocations, 1);
}

#[test]
fn whole_robot_mapping_allocates_nothing_f64() {
    assert_eq!(robot_calls::<f64>(), 2 * CALLS);
}

#[test]
fn whole_robot_mapping_allocates_nothing_f32() {
    assert_eq!(robot_calls::<f32>(), 2 * CALLS);
}

#[test]
fn leg_kinematics_allocates_nothing_f64() {
    assert_eq!(leg_calls::<f64>(), 6 * 2 * CALLS);
}

#[test]
fn leg_kinematics_allocates_nothing_f32() {
    assert_eq!(leg_calls::<f32>(), 6 * 2 * CALLS);
}

/// Planning (judgement, footholds, the period analysis, validation) and sampling the plan at
/// 1 kHz: no allocation either.
fn planning_and_sampling<T: Real>() -> (usize, usize) {
    let planner = hexapose::HexapodPlanner::<T>::paper();
    let req = hexapose::PlanRequest::<T, 6>::paper_section5();
    let (plan, plan_allocs) = allocations_in(|| planner.plan(&req).expect("plans"));
    let ((), sample_allocs) = allocations_in(|| {
        let rate: T = nalgebra::convert(1000.0);
        for s in plan.samples(rate).expect("a positive rate") {
            black_box(s.expect("valid"));
        }
    });
    (plan_allocs, sample_allocs)
}

#[test]
fn planning_and_sampling_allocate_nothing_f64() {
    assert_eq!(planning_and_sampling::<f64>(), (0, 0));
}

#[test]
fn planning_and_sampling_allocate_nothing_f32() {
    assert_eq!(planning_and_sampling::<f32>(), (0, 0));
}

// --- The controller: a whole plan of steps, an error step, abort() and the stop.

/// A driver that keeps only the last command and reports the plan's attitude with an offset.
struct Fixed<'a, T: Real, P> {
    plan: &'a PosturePlan<T, 6, P>,
    now: Instant,
    fail_imu: bool,
    last: [LegMotion<T>; 6],
}

impl<T: Real, P> ErrorType for Fixed<'_, T, P> {
    type Error = DriverFault;
}

impl<T: Real, P> JointActuators<T, 6> for Fixed<'_, T, P> {
    fn write_joints(&mut self, targets: &[LegMotion<T>; 6]) -> Result<(), DriverFault> {
        self.last = *targets;
        Ok(())
    }
}

impl<T: Real, P: Profile<T>> AttitudeSensor<T> for Fixed<'_, T, P> {
    fn read_attitude(&mut self) -> Result<ImuReading<T>, DriverFault> {
        if self.fail_imu {
            return Err(DriverFault::Timeout);
        }
        let plan_time: T = nalgebra::convert(self.now.as_secs_f64());
        let s = self
            .plan
            .sample(plan_time)
            .map_err(|_| DriverFault::Other)?;
        let off: T = nalgebra::convert(0.01);
        Ok(ImuReading {
            attitude: s.attitude + Attitude::new(T::zero(), off, -off),
            angular_velocity: nalgebra::Vector3::zeros(),
            time: self.now,
        })
    }
}

fn controller_run<T: Real>() {
    let plan = HexapodPlanner::<T>::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("the Section 5 plan");
    let mut ctl = PostureController::new(plan, ControllerConfig::default()).expect("config");
    let mut hw = Fixed {
        plan: &plan,
        now: Instant::EPOCH,
        fail_imu: false,
        last: [LegMotion::default(); 6],
    };
    let (steps, allocations) = allocations_in(|| {
        let mut ok = 0;
        for k in 0..1200 {
            hw.now = Instant::from_millis(2 * k);
            hw.fail_imu = k == 300;
            if k == 700 {
                black_box(ctl.abort()).expect("abort");
            }
            ok += usize::from(black_box(ctl.step(hw.now, &mut hw)).is_ok());
        }
        ok
    });
    assert_eq!(allocations, 0, "the controller allocated");
    assert_eq!(steps, 1199);
    assert_eq!(ctl.phase(), Phase::Stopped);
    black_box(hw.last);
}

#[test]
fn controller_allocates_nothing_f64() {
    controller_run::<f64>();
}

#[test]
fn controller_allocates_nothing_f32() {
    controller_run::<f32>();
}
