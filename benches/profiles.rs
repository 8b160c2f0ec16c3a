//! Build and sample cost of the profiles, against `rsruckig` and `s_curve` on the same
//! rest-to-rest problems.
//!
//! Run with `cargo bench --bench profiles`. Before timing, the bench asserts that the three
//! libraries agree on the durations of the problems.
//!
//! - 1-DoF: 3 units under v = 1, a = 2, j = 5 (both limits reached, with a cruise; 3.9 s).
//! - 3-DoF: (3, −1.5, 0.8) under the same limits on every axis, on one straight line:
//!   ours is [`JerkLimited::synchronized`], rsruckig uses `Synchronization::Phase`. `s_curve`
//!   has no multi-axis mode, so it solves the three axes separately and the longest duration is
//!   compared.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use hexapose::{JerkLimited, JerkLimits, PaperSCurve, Profile};
use rsruckig::prelude::*;
use s_curve::{
    s_curve_generator, Derivative, SCurveConstraints, SCurveInput, SCurveStartConditions,
};

const D1: f64 = 3.0;
const D3: [f64; 3] = [3.0, -1.5, 0.8];
const V: f64 = 1.0;
const A: f64 = 2.0;
const J: f64 = 5.0;
const SAMPLES: usize = 1000;

fn limits() -> JerkLimits<f64> {
    JerkLimits {
        velocity: V,
        acceleration: A,
        jerk: J,
    }
}

fn ruckig_1dof() -> InputParameter<1> {
    let mut input = InputParameter::new(None);
    input.target_position[0] = D1;
    input.max_velocity[0] = V;
    input.max_acceleration[0] = A;
    input.max_jerk[0] = J;
    input
}

fn ruckig_3dof() -> InputParameter<3> {
    let mut input = InputParameter::new(None);
    input.synchronization = Synchronization::Phase;
    for (k, &d) in D3.iter().enumerate() {
        input.target_position[k] = d;
        input.max_velocity[k] = V;
        input.max_acceleration[k] = A;
        input.max_jerk[k] = J;
    }
    input
}

fn s_curve_input(d: f64) -> SCurveInput {
    SCurveInput {
        constraints: SCurveConstraints {
            max_jerk: J,
            max_acceleration: A,
            max_velocity: V,
        },
        start_conditions: SCurveStartConditions {
            q0: 0.0,
            q1: d,
            v0: 0.0,
            v1: 0.0,
        },
    }
}

/// The three libraries agree on the durations (to 1e-9 relative) before anything is timed.
fn assert_durations_agree() {
    let ours1 = JerkLimited::new(D1, limits()).unwrap().duration();
    let ours3 = JerkLimited::synchronized(&D3, &[limits(); 3])
        .unwrap()
        .duration();
    let mut traj1 = Trajectory::new(None);
    Ruckig::<1, ThrowErrorHandler>::new(None, 0.001)
        .calculate(&ruckig_1dof(), &mut traj1)
        .unwrap();
    let mut traj3 = Trajectory::new(None);
    Ruckig::<3, ThrowErrorHandler>::new(None, 0.001)
        .calculate(&ruckig_3dof(), &mut traj3)
        .unwrap();
    let sc1 = s_curve_generator(&s_curve_input(D1), Derivative::Position)
        .0
        .time_intervals
        .total_duration();
    let sc3 = D3
        .iter()
        .map(|&d| {
            s_curve_generator(&s_curve_input(d), Derivative::Position)
                .0
                .time_intervals
                .total_duration()
        })
        .fold(0.0, f64::max);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b;
    for (name, ours, other) in [
        ("rsruckig 1-DoF", ours1, traj1.get_duration()),
        ("s_curve 1-DoF", ours1, sc1),
        ("rsruckig 3-DoF phase sync", ours3, traj3.get_duration()),
        ("s_curve 3-DoF (max over axes)", ours3, sc3),
    ] {
        assert!(close(ours, other), "{name}: ours {ours} vs {other}");
    }
    assert!(close(ours1, 3.9), "ours {ours1}");
}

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
