//! The one-command peer report: `cargo bench -p hexapose-tools --bench peers` times hexapose and
//! the crates a user could pick instead on identical problems, with short criterion settings,
//! then prints a markdown table of the medians and their ratios. About a minute on two cores.
//!
//! - leg IK: `Leg::inverse` against `k`'s `JacobianIkSolver` (position only, to 1e-6 m) on the
//!   paper prototype's leg 2 (set up in `support/k_leg.rs`), at its best reasonable setting (step
//!   multiplier 1.0) and, labelled, at its default step multiplier 0.5;
//! - rest-to-rest planning and sampling: `JerkLimited` against `rsruckig` (1-DoF, and 3-DoF with
//!   phase synchronisation) and `s_curve`, on the problems of `support/profile_peers.rs`, whose
//!   durations are asserted equal first;
//! - the whole-robot sample of a planned Section 5 maneuver (no peer does this; it is reported
//!   against the 500 ns target).

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::Criterion;
use hexapose::{paper_prototype, HexapodPlanner, JerkLimited, PlanRequest};
use nalgebra::Vector3;
use rsruckig::prelude::*;
use s_curve::{s_curve_generator, Derivative};

#[path = "support/k_leg.rs"]
#[allow(dead_code)]
mod k_leg;
#[path = "support/profile_peers.rs"]
mod profile_peers;

use k_leg::*;
use profile_peers::*;

const GROUP: &str = "peers";

fn bench(c: &mut Criterion) {
    assert_durations_agree();
    let mut g = c.benchmark_group(GROUP);

    // Leg IK.
    let robot = paper_prototype::<f64>();
    let leg = robot.legs()[1];
    let q = Vector3::from(rad(TARGETS_DEG[0].1));
    let p = leg.forward(&q);
    assert!((leg.forward(&leg.inverse(&p).unwrap()) - p).norm() < 1e-12);
    let chain = leg2_chain(&leg);
    let constraints = position_only();
    let target = k_target(p.into());
    let start = rad(START_DEG);
    g.bench_function("ik/hexapose", |b| b.iter(|| leg.inverse(black_box(&p))));
    for setting in K_SETTINGS {
        let solver = k_solver(setting, K_MAX_TRY);
        let kq = k_inverse(&chain, &solver, &constraints, start, &target)
            .unwrap_or_else(|e| panic!("{}: k does not converge: {e}", setting.label));
        assert!(
            (leg.forward(&Vector3::from(kq)) - p).norm() < K_TOLERANCE,
            "{}: k misses",
            setting.label
        );
        let n = k_iterations_needed(&chain, setting, start, &target).expect("k converges");
        eprintln!("{} IK table3: converged in {n} iterations", setting.label);
        g.bench_function(format!("ik/{}", setting.id), |b| {
            b.iter(|| k_inverse(&chain, &solver, &constraints, start, black_box(&target)))
        });
    }

    // Rest-to-rest planning.
    g.bench_function("plan_1dof/hexapose", |b| {
        b.iter(|| JerkLimited::new(black_box(D1), black_box(limits())).unwrap())
    });
    let mut otg1 = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
    let (in1, mut traj1) = (ruckig_1dof(), Trajectory::new(None));
    g.bench_function("plan_1dof/rsruckig", |b| {
        b.iter(|| otg1.calculate(black_box(&in1), &mut traj1).unwrap())
    });
    let sc_in = s_curve_input(D1);
    g.bench_function("plan_1dof/s_curve", |b| {
        b.iter(|| s_curve_generator(black_box(&sc_in), Derivative::Position))
    });
    let lim3 = [limits(); 3];
    g.bench_function("plan_3dof/hexapose", |b| {
        b.iter(|| JerkLimited::synchronized(black_box(&D3), black_box(&lim3)).unwrap())
    });
    let mut otg3 = Ruckig::<3, ThrowErrorHandler>::new(None, 0.001);
    let (in3, mut traj3) = (ruckig_3dof(), Trajectory::new(None));
    g.bench_function("plan_3dof/rsruckig", |b| {
        b.iter(|| otg3.calculate(black_box(&in3), &mut traj3).unwrap())
    });

    // One sample: position, velocity and acceleration.
    let jl = JerkLimited::new(D1, limits()).unwrap();
    let t = 1.7;
    g.bench_function("sample/hexapose", |b| {
        b.iter(|| black_box(&jl).sample_real(black_box(t)))
    });
    otg1.calculate(&in1, &mut traj1).unwrap();
    let (mut p1, mut v1, mut a1) = (
        DataArrayOrVec::new(None, 0.0),
        DataArrayOrVec::new(None, 0.0),
        DataArrayOrVec::new(None, 0.0),
    );
    g.bench_function("sample/rsruckig", |b| {
        b.iter(|| {
            black_box(&traj1).at_time(
                black_box(t),
                &mut Some(&mut p1),
                &mut Some(&mut v1),
                &mut Some(&mut a1),
                &mut None,
                &mut None,
            );
            p1[0] + v1[0] + a1[0]
        })
    });

    // The whole-robot sample of a planned maneuver.
    let plan = HexapodPlanner::<f64>::paper()
        .plan(&PlanRequest::paper_section5())
        .unwrap();
    g.bench_function("robot_sample/hexapose", |b| {
        b.iter(|| plan.sample(black_box(1.234)).unwrap().margin)
    });
    g.finish();
}

/// Where criterion wrote its reports: `CARGO_TARGET_DIR/criterion`, else the `criterion` folder
/// of the target folder that holds this bench binary (`<target>/release/deps/peers-…`). Cargo
/// runs a bench in its package's folder (tools/), so a relative `target` would miss the
/// workspace's target folder at the repository root.
fn criterion_home() -> PathBuf {
    if let Some(dir) = std::env::var_os("CARGO_TARGET_DIR") {
        return PathBuf::from(dir).join("criterion");
    }
    std::env::current_exe()
        .ok()
        .and_then(|exe| {
            exe.ancestors()
                .map(|dir| dir.join("criterion"))
                .find(|dir| dir.is_dir())
        })
        .unwrap_or_else(|| PathBuf::from("target").join("criterion"))
}

/// Criterion's median for `peers/<id>` in ns, read back from its `estimates.json`.
fn median_ns(id: &str) -> Option<f64> {
    let path = criterion_home()
        .join(GROUP)
        .join(id.replace('/', "_"))
        .join("new")
        .join("estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["median"]["point_estimate"].as_f64()
}

fn report() {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    println!("\n## hexapose against its peers\n");
    println!("Machine: {cpu}, {} logical cores. Criterion medians; ratios = peer / hexapose (higher is better for hexapose).\n",
        std::thread::available_parallelism().map_or(0, |n| n.get()));
    println!("| task | hexapose | peer | peer time | ratio | target |");
    println!("|---|---:|---|---:|---:|---|");
    let rows = [
        (
            "one-leg IK (f64)",
            "ik/hexapose",
            "k (JacobianIkSolver, step 1.0: its best setting)",
            "ik/k",
            "≥ 300×",
        ),
        (
            "one-leg IK (f64)",
            "ik/hexapose",
            "k (JacobianIkSolver, default step 0.5)",
            "ik/k_default_step",
            "—",
        ),
        (
            "1-DoF rest-to-rest plan",
            "plan_1dof/hexapose",
            "rsruckig",
            "plan_1dof/rsruckig",
            "≥ 3×",
        ),
        (
            "1-DoF rest-to-rest plan",
            "plan_1dof/hexapose",
            "s_curve",
            "plan_1dof/s_curve",
            "—",
        ),
        (
            "3-DoF phase-synchronised plan",
            "plan_3dof/hexapose",
            "rsruckig",
            "plan_3dof/rsruckig",
            "≥ 10×",
        ),
        (
            "one sample (p, v, a)",
            "sample/hexapose",
            "rsruckig at_time",
            "sample/rsruckig",
            "≥ 1×",
        ),
    ];
    for (task, ours, peer, theirs, target) in rows {
        match (median_ns(ours), median_ns(theirs)) {
            (Some(o), Some(t)) => println!(
                "| {task} | {o:.1} ns | {peer} | {t:.1} ns | {:.1}× | {target} |",
                t / o
            ),
            _ => println!("| {task} | n/a | {peer} | n/a | n/a | {target} |"),
        }
    }
    if let Some(o) = median_ns("robot_sample/hexapose") {
        println!("| whole-robot sample of the Section 5 plan (18 angles + rates, attitude, margin) | {o:.1} ns | — | — | — | ≤ 500 ns |");
    }
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_millis(800))
        .warm_up_time(Duration::from_millis(300))
        .configure_from_args();
    bench(&mut c);
    c.final_summary();
    // Only a benchmark run (`cargo bench` passes `--bench`) writes fresh estimates; in
    // criterion's test mode (`cargo test --benches`) the table would show an earlier run's.
    if std::env::args().any(|a| a == "--bench") {
        report();
    }
}
