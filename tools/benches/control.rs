//! The closed loop's cost: one `PostureController::step` (read and check the IMU, the bounded PI
//! correction, the fixed-feet mapping of the corrected attitude, angle/rate/acceleration
//! limiting, one synchronised write) through a driver that does nothing, over the whole Section 5
//! plan at 500 Hz.
//!
//! Run with `cargo bench -p hexapose-tools --bench control`; throughput is reported in control
//! steps per second.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hexapose::control::{ControllerConfig, PostureController};
use hexapose::hal::{AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators};
use hexapose::{DriverFault, HexapodPlanner, LegMotion, PlanRequest, Real};

/// An IMU that always reads `attitude` (slightly off the plan, so the correction works) at the
/// step's own time, and servos that accept anything.
struct Null<T: Real> {
    reading: ImuReading<T>,
    written: usize,
}

impl<T: Real> ErrorType for Null<T> {
    type Error = DriverFault;
}

impl<T: Real> JointActuators<T, 6> for Null<T> {
    fn write_joints(&mut self, targets: &[LegMotion<T>; 6]) -> Result<(), DriverFault> {
        black_box(targets);
        self.written += 1;
        Ok(())
    }
}

impl<T: Real> AttitudeSensor<T> for Null<T> {
    fn read_attitude(&mut self) -> Result<ImuReading<T>, DriverFault> {
        Ok(self.reading)
    }
}

macro_rules! run_plan {
    ($t:ty, $g:expr, $name:literal) => {{
        let plan = HexapodPlanner::<$t>::paper()
            .plan(&PlanRequest::<$t, 6>::paper_section5())
            .unwrap();
        let rate: $t = 500.0;
        let steps = (plan.period() * rate) as usize;
        let mut attitude = plan.sample(0.5).unwrap().attitude;
        attitude.pitch += 0.01;
        $g.throughput(Throughput::Elements(steps as u64 + 1));
        $g.bench_function($name, |b| {
            b.iter(|| {
                let mut ctl = PostureController::new(plan, ControllerConfig::default()).unwrap();
                let mut hw = Null {
                    reading: ImuReading {
                        attitude,
                        angular_velocity: Default::default(),
                        time: Instant::EPOCH,
                    },
                    written: 0,
                };
                for k in 0..=steps {
                    // A 500 Hz loop on a microsecond clock.
                    let now = Instant::from_micros(k as u64 * 2_000);
                    hw.reading.time = now;
                    ctl.step(black_box(now), &mut hw).unwrap();
                }
                hw.written
            })
        });
    }};
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("control");
    run_plan!(f64, g, "step_500hz_whole_plan/f64");
    run_plan!(f32, g, "step_500hz_whole_plan/f32");
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
