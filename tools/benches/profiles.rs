//! Build and sample cost of the profiles, against `rsruckig` and `s_curve` on the same
//! rest-to-rest problems.
//!
//! Run with `cargo bench -p hexapose-tools --bench profiles`. Before timing, the bench asserts
//! that the three libraries agree on the durations of the problems.
//!
//! - 1-DoF: 3 units under v = 1, a = 2, j = 5 (both limits reached, with a cruise; 3.9 s).
//! - 3-DoF: (3, −1.5, 0.8) under the same limits on every axis, on one straight line:
//!   ours is [`JerkLimited::synchronized`], rsruckig uses `Synchronization::Phase`. `s_curve`
//!   has no multi-axis mode, so it solves the three axes separately and the longest duration is
//!   compared.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use hexapose::{JerkLimited, PaperSCurve, Profile};
use rsruckig::prelude::*;
use s_curve::{s_curve_generator, Derivative};

#[path = "support/profile_peers.rs"]
mod profile_peers;
use profile_peers::*;

const SAMPLES: usize = 1000;

fn bench(c: &mut Criterion) {
    assert_durations_agree();

    let mut g = c.benchmark_group("profiles");

    // --- hexapose ---
    g.bench_function("hexapose/paper_scurve/build", |b| {
        b.iter(|| PaperSCurve::new(black_box(8.0f64), black_box(0.3)).unwrap())
    });
    let paper = PaperSCurve::new(8.0f64, 0.3).unwrap();
    g.bench_function("hexapose/paper_scurve/sample_1000", |b| {
        let dt = paper.duration() / SAMPLES as f64;
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..SAMPLES {
                acc += black_box(&paper).sample(i as f64 * dt).position;
            }
            acc
        })
    });
    g.bench_function("hexapose/jerk_limited/build_1dof", |b| {
        b.iter(|| JerkLimited::new(black_box(D1), black_box(limits())).unwrap())
    });
    let jl = JerkLimited::new(D1, limits()).unwrap();
    g.bench_function("hexapose/jerk_limited/sample_1000", |b| {
        let dt = jl.duration() / SAMPLES as f64;
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..SAMPLES {
                acc += black_box(&jl).sample_real(i as f64 * dt).position;
            }
            acc
        })
    });
    g.bench_function("hexapose/jerk_limited/build_3dof_synchronized", |b| {
        let lim = [limits(); 3];
        b.iter(|| JerkLimited::synchronized(black_box(&D3), black_box(&lim)).unwrap())
    });

    // --- rsruckig ---
    g.bench_function("rsruckig/calculate_1dof", |b| {
        let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
        let input = ruckig_1dof();
        let mut traj = Trajectory::new(None);
        b.iter(|| {
            otg.calculate(black_box(&input), &mut traj).unwrap();
            traj.get_duration()
        })
    });
    g.bench_function("rsruckig/sample_1000", |b| {
        let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
        let mut traj = Trajectory::new(None);
        otg.calculate(&ruckig_1dof(), &mut traj).unwrap();
        let dt = traj.get_duration() / SAMPLES as f64;
        let mut pos = DataArrayOrVec::new(None, 0.0);
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..SAMPLES {
                black_box(&traj).at_time(
                    i as f64 * dt,
                    &mut Some(&mut pos),
                    &mut None,
                    &mut None,
                    &mut None,
                    &mut None,
                );
                acc += pos[0];
            }
            acc
        })
    });
    g.bench_function("rsruckig/calculate_3dof_phase_sync", |b| {
        let mut otg = Ruckig::<3, ThrowErrorHandler>::new(None, 0.001);
        let input = ruckig_3dof();
        let mut traj = Trajectory::new(None);
        b.iter(|| {
            otg.calculate(black_box(&input), &mut traj).unwrap();
            traj.get_duration()
        })
    });

    // --- s_curve ---
    g.bench_function("s_curve/build_1dof", |b| {
        let input = s_curve_input(D1);
        b.iter(|| s_curve_generator(black_box(&input), Derivative::Position))
    });
    g.bench_function("s_curve/sample_1000", |b| {
        let (params, f) = s_curve_generator(&s_curve_input(D1), Derivative::Position);
        let dt = params.time_intervals.total_duration() / SAMPLES as f64;
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..SAMPLES {
                acc += black_box(&f)(i as f64 * dt);
            }
            acc
        })
    });
    g.bench_function("s_curve/build_3dof_separate_axes", |b| {
        let inputs = D3.map(s_curve_input);
        b.iter(|| {
            inputs
                .iter()
                .map(|i| {
                    s_curve_generator(black_box(i), Derivative::Position)
                        .0
                        .time_intervals
                        .total_duration()
                })
                .fold(0.0, f64::max)
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .measurement_time(Duration::from_secs(1))
        .warm_up_time(Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
