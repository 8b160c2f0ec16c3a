//! The controller allocates nothing: a whole plan of `PostureController::step`s, an error step,
//! an `abort()` and the stop, in `f64` and `f32`, under a counting global allocator (the same
//! technique as `tests/no_alloc.rs`: only an armed thread is counted).

// `GlobalAlloc` needs an `unsafe impl`; the library itself keeps `#![forbid(unsafe_code)]`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use hexapose::control::{ControllerConfig, Phase, PostureController};
use hexapose::hal::{AttitudeSensor, ErrorType, ImuReading, JointActuators};
use hexapose::{
    Attitude, DriverFault, HexapodPlanner, LegMotion, PlanRequest, PosturePlan, Profile, Real,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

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

fn allocations_in<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let _guard = MEASURING.lock().unwrap_or_else(|e| e.into_inner());
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    ARMED.with(|a| a.set(true));
    let out = f();
    ARMED.with(|a| a.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    (out, after - before)
}

/// A driver that keeps only the last command and reports the plan's attitude with an offset.
struct Fixed<'a, T: Real, P> {
    plan: &'a PosturePlan<T, 6, P>,
    now: T,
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
        let s = self.plan.sample(self.now).map_err(|_| DriverFault::Other)?;
        let off: T = nalgebra::convert(0.01);
        Ok(ImuReading {
            attitude: s.attitude + Attitude::new(T::zero(), off, -off),
            angular_velocity: nalgebra::Vector3::zeros(),
            time: self.now,
        })
    }
}

fn run<T: Real>() {
    let plan = HexapodPlanner::<T>::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("the Section 5 plan");
    let mut ctl = PostureController::new(plan, ControllerConfig::default()).expect("config");
    let mut hw = Fixed {
        plan: &plan,
        now: T::zero(),
        fail_imu: false,
        last: [LegMotion::default(); 6],
    };
    let dt: T = nalgebra::convert(0.002);
    let (steps, allocations) = allocations_in(|| {
        let mut ok = 0;
        for k in 0..1200 {
            hw.now = dt * nalgebra::convert::<f64, T>(k as f64);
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
fn the_counter_sees_an_allocation() {
    let (_, allocations) = allocations_in(|| black_box(Vec::<u8>::with_capacity(16)));
    assert_eq!(allocations, 1);
}

#[test]
fn controller_allocates_nothing_f64() {
    run::<f64>();
}

#[test]
fn controller_allocates_nothing_f32() {
    run::<f32>();
}
