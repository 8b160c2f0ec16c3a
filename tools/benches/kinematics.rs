//! Kinematics benchmarks: one-leg analytic IK, FK and Jacobian on the paper prototype's leg 2 in
//! `f64` and `f32`; the whole-robot attitude-to-joints-and-rates mapping (`Robot::map_pose`, all
//! 6 legs grounded); and the `k` crate's iterative Jacobian IK on the same leg, to the same
//! targets, as the peer: at its best reasonable setting (step multiplier 1.0, `ik/k_f64/…`) and,
//! labelled, at its default step multiplier 0.5 (`ik/k_default_step_f64/…`).
//!
//! Run: `cargo bench -p hexapose-tools --bench kinematics` (about 45 s). Every result is checked
//! before timing.

#[path = "support/k_leg.rs"]
mod k_leg;

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use hexapose::{paper_prototype, Attitude, BodyPose, BodyRates, LegMotion, Real, Stance};
use k_leg::*;
use nalgebra::Vector3;

/// The targets in `T`: (name, joints, foot position in the heel frame).
fn targets<T: Real>() -> Vec<(&'static str, Vector3<T>, Vector3<T>)> {
    let leg = paper_prototype::<T>().legs()[1];
    TARGETS_DEG
        .iter()
        .map(|&(name, q)| {
            let q = Vector3::from(rad(q)).map(nalgebra::convert::<f64, T>);
            (name, q, leg.forward(&q))
        })
        .collect()
}

/// Our IK, FK and Jacobian on leg 2 in `T`, with `ty` naming the scalar.
fn bench_ours<T: Real>(c: &mut Criterion, ty: &str, ik_tolerance: f64) {
    let leg = paper_prototype::<T>().legs()[1];
    let targets = targets::<T>();
    for (name, _, p) in &targets {
        let q = leg.inverse(p).expect("in-limit target solves");
        let miss = (leg.forward(&q) - p).norm();
        assert!(
            miss < nalgebra::convert(ik_tolerance),
            "{ty} {name}: our IK misses by {miss} m"
        );
    }
    let mut g = c.benchmark_group("ik");
    for (name, _, p) in &targets {
        g.bench_with_input(
            BenchmarkId::new(format!("hexapose_{ty}"), name),
            p,
            |b, p| b.iter(|| leg.inverse(black_box(p))),
        );
    }
    g.finish();
    let mut g = c.benchmark_group("fk");
    for (name, q, _) in &targets {
        g.bench_with_input(
            BenchmarkId::new(format!("hexapose_{ty}"), name),
            q,
            |b, q| b.iter(|| leg.forward(black_box(q))),
        );
    }
    g.finish();
    let mut g = c.benchmark_group("jacobian");
    for (name, q, _) in &targets {
        g.bench_with_input(
            BenchmarkId::new(format!("hexapose_{ty}"), name),
            q,
            |b, q| b.iter(|| leg.jacobian(black_box(q))),
        );
    }
    g.finish();
}

fn one_leg_f64(c: &mut Criterion) {
    bench_ours::<f64>(c, "f64", 1e-12);
}

fn one_leg_f32(c: &mut Criterion) {
    // f32 carries ~1.2e-7 relative precision: a few µm on a 26 cm leg.
    bench_ours::<f32>(c, "f32", 5e-6);
}

/// `k`'s iterative IK from `START_DEG` to each target at both settings (the main peer, step 1.0,
/// and the labelled default step 0.5), and its FK and Jacobian at Table 3's.
fn peer_k(c: &mut Criterion) {
    let robot = paper_prototype::<f64>();
    let leg = &robot.legs()[1];
    let chain = leg2_chain(leg);
    let constraints = position_only();
    let start = rad(START_DEG);
    let targets = targets::<f64>();

    // Same leg: k's FK agrees with ours at pseudo-random in-limit angles.
    let lim = leg.limits();
    for i in 0..200u32 {
        let f = |j: &hexapose::JointLimits<f64>, k: u32| {
            let u = ((i * 37 + k * 11) % 200) as f64 / 199.0;
            j.min + (j.max - j.min) * u
        };
        let q = [f(&lim.coxa, 0), f(&lim.femur, 1), f(&lim.tibia, 2)];
        let (ours, theirs) = (leg.forward(&Vector3::from(q)), k_forward(&chain, q));
        assert!(
            (ours - Vector3::from(theirs)).norm() < 1e-9,
            "k FK differs at {q:?}"
        );
    }

    let mut g = c.benchmark_group("ik");
    for setting in K_SETTINGS {
        let solver = k_solver(setting, K_MAX_TRY);
        for (name, q_ours, p) in &targets {
            let target = k_target((*p).into());
            let q = k_inverse(&chain, &solver, &constraints, start, &target)
                .unwrap_or_else(|e| panic!("{} {name}: k does not converge: {e}", setting.label));
            let miss = (leg.forward(&Vector3::from(q)) - p).norm();
            assert!(
                miss < K_TOLERANCE,
                "{} {name}: k misses by {miss} m",
                setting.label
            );
            assert!(
                (Vector3::from(q) - q_ours).norm() < 1e-4,
                "{} {name}: k found another solution",
                setting.label
            );
            let n = k_iterations_needed(&chain, setting, start, &target).expect("k converges");
            eprintln!(
                "{} IK {name}: converged in {n} iterations, miss {miss:.2e} m",
                setting.label
            );
            g.bench_with_input(
                BenchmarkId::new(format!("{}_f64", setting.id), name),
                &target,
                |b, target| {
                    b.iter(|| k_inverse(&chain, &solver, &constraints, start, black_box(target)))
                },
            );
        }
    }
    g.finish();

    let q: [f64; 3] = targets[0].1.into();
    c.bench_function("fk/k_f64/table3", |b| {
        b.iter(|| k_forward(&chain, black_box(q)))
    });
    c.bench_function("jacobian/k_f64/table3", |b| {
        b.iter(|| k_jacobian(&chain, black_box(q)))
    });
}

/// The whole-robot sample: all 6 legs grounded, feet fixed where Table 3's measured angles put
/// them at E_f = [0, 5, 0]°; the body at E = [2, 10, 4]° moving at [3, 8, 6]°/s.
fn whole_robot<T: Real>(c: &mut Criterion, ty: &str) {
    let robot = paper_prototype::<T>();
    // Table 3's measured angles (legs 4 and 5 in their documented air pose).
    let measured = hexapose::PlanRequest::<T, 6>::paper_section5().joints;
    let start = BodyPose::from_attitude(Attitude::from_degrees([0.0, 5.0, 0.0]));
    let stance = Stance::measure(&robot, &measured, [true; 6], &start).expect("finite");
    let pose = BodyPose::from_attitude(Attitude::from_degrees([2.0, 10.0, 4.0]));
    let rates = BodyRates::from_attitude_rates(Attitude::from_degrees([3.0, 8.0, 6.0]));
    let mut out = [LegMotion::default(); 6];
    robot
        .map_pose(&stance, &pose, &rates, &mut out)
        .expect("all six legs reach");
    c.bench_function(&format!("map_pose/{ty}/6_grounded"), |b| {
        b.iter(|| {
            let r = robot.map_pose(
                black_box(&stance),
                black_box(&pose),
                black_box(&rates),
                &mut out,
            );
            black_box(&out);
            r
        })
    });
}

fn whole_robot_f64(c: &mut Criterion) {
    whole_robot::<f64>(c, "f64");
}

fn whole_robot_f32(c: &mut Criterion) {
    whole_robot::<f32>(c, "f32");
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .measurement_time(Duration::from_secs(1))
        .warm_up_time(Duration::from_millis(300))
}

criterion_group! {
    name = benches;
    config = config();
    targets = one_leg_f64, one_leg_f32, peer_k, whole_robot_f64, whole_robot_f32
}
criterion_main!(benches);
