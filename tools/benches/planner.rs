//! The whole method on the paper's Section 5 case: planning (the proven judgement along the
//! path, follower footholds, the period analysis and the rate proof, the margin at 512 instants),
//! at its natural and its shortest period; the same on a fixed set of 32 varied maneuvers
//! (`support/maneuvers.rs`); planning on ring robots of 6 and 96 legs (the cost should grow
//! linearly with the legs); and sampling the plan at 1 kHz with all 18 joint angles and rates,
//! the attitude and the margin; and the Section 5 plan with the body raised 1 cm, planned and
//! sampled, beside the attitude-only one.
//!
//! Run with `cargo bench -p hexapose-tools --bench planner`. Sampling throughput is reported in
//! samples per second.

#[path = "support/maneuvers.rs"]
mod maneuvers;

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hexapose::{HexapodPlanner, PeriodChoice, PlanRequest, PlannerConfig, PosturePlanner};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("planner");
    let req64 = PlanRequest::<f64, 6>::paper_section5();
    let req32 = PlanRequest::<f32, 6>::paper_section5();
    let p64 = HexapodPlanner::<f64>::paper();
    let p32 = HexapodPlanner::<f32>::paper();
    g.bench_function("plan_section5/f64", |b| {
        b.iter(|| p64.plan(black_box(&req64)).unwrap().period())
    });
    g.bench_function("plan_section5/f32", |b| {
        b.iter(|| p32.plan(black_box(&req32)).unwrap().period())
    });
    // The same maneuver with the body raised 1 cm on the way: what planning the body's position
    // costs beside the attitude-only plan.
    let raised = req64.translated(nalgebra::Vector3::new(0.0, 0.0, 0.01));
    g.bench_function("plan_section5_raised/f64", |b| {
        b.iter(|| p64.plan(black_box(&raised)).unwrap().period())
    });
    let shortest = PosturePlanner::new(PlannerConfig {
        period: PeriodChoice::Shortest,
        ..PlannerConfig::paper()
    });
    g.bench_function("plan_section5_shortest/f64", |b| {
        b.iter(|| shortest.plan(black_box(&req64)).unwrap().period())
    });
    for (name, config, req) in maneuvers::maneuvers() {
        let planner = PosturePlanner::new(config);
        planner.plan(&req).unwrap_or_else(|e| panic!("{name}: {e}"));
        g.bench_function(format!("maneuver/{name}"), |b| {
            b.iter(|| planner.plan(black_box(&req)).unwrap().period())
        });
    }
    let (robot6, req6) = maneuvers::ring::<6>();
    let ring6 = PosturePlanner::new(PlannerConfig::new(robot6));
    g.bench_function("ring/6", |b| {
        b.iter(|| ring6.plan(black_box(&req6)).unwrap().period())
    });
    let (robot96, req96) = maneuvers::ring::<96>();
    let ring96 = PosturePlanner::new(PlannerConfig::new(robot96));
    g.bench_function("ring/96", |b| {
        b.iter(|| ring96.plan(black_box(&req96)).unwrap().period())
    });

    let plan64 = p64.plan(&req64).unwrap();
    let plan32 = p32.plan(&req32).unwrap();
    let n64 = plan64.samples(1000.0).unwrap().count();
    let n32 = plan32.samples(1000.0f32).unwrap().count();
    g.throughput(Throughput::Elements(n64 as u64));
    g.bench_function("sample_1khz/f64", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for s in black_box(&plan64).samples(1000.0).unwrap() {
                let s = s.unwrap();
                acc += s.margin + s.legs[5].rates.z;
            }
            acc
        })
    });
    let plan_raised = p64.plan(&raised).unwrap();
    g.bench_function("sample_1khz_raised/f64", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for s in black_box(&plan_raised).samples(1000.0).unwrap() {
                let s = s.unwrap();
                acc += s.margin + s.legs[5].rates.z;
            }
            acc
        })
    });
    g.throughput(Throughput::Elements(n32 as u64));
    g.bench_function("sample_1khz/f32", |b| {
        b.iter(|| {
            let mut acc = 0.0f32;
            for s in black_box(&plan32).samples(1000.0).unwrap() {
                let s = s.unwrap();
                acc += s.margin + s.legs[5].rates.z;
            }
            acc
        })
    });
    g.throughput(Throughput::Elements(1));
    g.bench_function("sample_one/f64", |b| {
        b.iter(|| plan64.sample(black_box(1.234)).unwrap().margin)
    });
    g.bench_function("sample_one/f32", |b| {
        b.iter(|| plan32.sample(black_box(1.234f32)).unwrap().margin)
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
