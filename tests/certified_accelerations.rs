//! The acceleration proof held against dense sampling as its oracle: wherever a joint has an
//! acceleration limit, the report's proven bound is at most that limit and never below the
//! joint's acceleration found by differencing the sampled rates at far higher density than
//! the planner's own; at the shortest period the binding bound meets its limit; joints without
//! a limit have nothing proven (`+∞`), and held legs none to prove (zero).

use hexapose::{
    paper_prototype, AnyProfile, LegRole, PeriodChoice, PlanRequest, PlannerConfig, PosturePlan,
    PosturePlanner, Real, Robot, Trapezoidal,
};

/// The paper's prototype with every joint (or only leg 1's tibia) limited to `limit` rad/s².
fn robot<T: Real>(limit: f64, only_one: bool) -> Robot<T, 6> {
    let mut specs = paper_prototype::<T>().specs();
    for (i, s) in specs.iter_mut().enumerate() {
        for (j, l) in [&mut s.limits.coxa, &mut s.limits.femur, &mut s.limits.tibia]
            .into_iter()
            .enumerate()
        {
            if !only_one || (i, j) == (0, 2) {
                l.max_acceleration = Some(nalgebra::convert(limit));
            }
        }
    }
    Robot::new(specs).expect("valid")
}

fn profiles() -> [AnyProfile<f64>; 5] {
    [
        AnyProfile::paper(),
        AnyProfile::jerk_limited(0.9, 2.5, 20.0).unwrap(),
        // Knots at 0.29 T and 0.71 T, inside the proof's starting intervals.
        AnyProfile::from(Trapezoidal::new(2.0, 0.29).unwrap()),
        AnyProfile::quintic(2.0).unwrap(),
        AnyProfile::septic(2.0).unwrap(),
    ]
}

/// The largest `|θ̈|` of each joint, by central differences of the sampled rates at `n + 1`
/// instants (a step of 1e-6 of the period).
fn differenced(plan: &PosturePlan<f64, 6, AnyProfile<f64>>, n: usize) -> [[f64; 3]; 6] {
    let period = plan.period();
    let d = period * 1e-6;
    let mut peaks = [[0.0f64; 3]; 6];
    for k in 0..=n {
        let t = (period * k as f64 / n as f64).clamp(d, period - d);
        let (a, b) = (plan.sample(t - d).unwrap(), plan.sample(t + d).unwrap());
        for i in 0..6 {
            let acc = (b.legs[i].rates - a.legs[i].rates) / (2.0 * d);
            for j in 0..3 {
                peaks[i][j] = peaks[i][j].max(acc[j].abs());
            }
        }
    }
    peaks
}

fn plan(
    limit: f64,
    only_one: bool,
    profile: AnyProfile<f64>,
    period: PeriodChoice<f64>,
) -> PosturePlan<f64, 6, AnyProfile<f64>> {
    PosturePlanner::new(PlannerConfig {
        profile,
        period,
        ..PlannerConfig::new(robot(limit, only_one))
    })
    .plan(&PlanRequest::paper_section5())
    .unwrap_or_else(|e| panic!("{profile:?} at {period:?}: {e}"))
}

/// At each profile's own period, with room under the limits: every moving joint's bound is
/// proven, at most its limit, and at least the accelerations found at 20 001 instants (over
/// 600 times the validation's density).
#[test]
fn the_proven_acceleration_bounds_hold_against_dense_sampling() {
    for profile in profiles() {
        let plan = plan(20.0, false, profile, PeriodChoice::Natural);
        let report = plan.report();
        let found = differenced(&plan, 20_000);
        for i in 0..6 {
            for j in 0..3 {
                let bound = report.acceleration_bounds[i][j];
                if plan.roles()[i] == LegRole::Air {
                    assert_eq!(bound, 0.0);
                    continue;
                }
                assert!(
                    bound <= 20.0 * (1.0 + 1e-6),
                    "{profile:?} leg {} {j}: {bound}",
                    i + 1
                );
                assert!(
                    found[i][j] <= bound * (1.0 + 1e-6),
                    "{profile:?} leg {} joint {j}: found {} above the bound {bound}",
                    i + 1,
                    found[i][j]
                );
                // The analysis' peak is a lower bound too.
                assert!(report.peak_accelerations[i][j] <= bound * (1.0 + 1e-9));
            }
        }
    }
}

/// At the shortest period with limits tight enough to set it: the bounds are proven at most
/// the limits, the dense accelerations stay under them, and the binding joint's bound meets its
/// limit (within the proof's tolerance), so the period is not longer than the proof needs.
#[test]
fn at_the_shortest_period_the_binding_bound_meets_its_limit() {
    for profile in profiles() {
        let limit = 0.5;
        let plan = plan(limit, false, profile, PeriodChoice::Shortest);
        let report = plan.report();
        let found = differenced(&plan, 20_000);
        let mut binding = 0.0f64;
        for i in 0..6 {
            if plan.roles()[i] == LegRole::Air {
                continue;
            }
            for j in 0..3 {
                let bound = report.acceleration_bounds[i][j];
                assert!(bound <= limit * (1.0 + 1e-6), "{profile:?}: {bound}");
                assert!(found[i][j] <= bound * (1.0 + 1e-6), "{profile:?}");
                binding = binding
                    .max(bound / limit)
                    .max(report.rate_bounds[i][j] / report.rate_limits[i][j]);
            }
        }
        assert!(binding > 1.0 - 3e-3, "{profile:?}: {binding}");
        assert!(
            (report.shortest_period - plan.period()).abs() <= 1e-12 * plan.period(),
            "{profile:?}"
        );
    }
}

/// With one joint limited, only that joint's bound is proven; the rest stay `+∞`. A limit
/// below the accelerations the plan needs at a fixed period is refused, naming that joint.
#[test]
fn only_limited_joints_are_proven_and_a_tight_fixed_period_is_refused() {
    let plan = plan(20.0, true, AnyProfile::paper(), PeriodChoice::Natural);
    let bounds = plan.report().acceleration_bounds;
    for (i, row) in bounds.iter().enumerate() {
        for (j, &b) in row.iter().enumerate() {
            if (i, j) == (0, 2) {
                assert!(b.is_finite() && b <= 20.0, "{b}");
            } else if plan.roles()[i] == LegRole::Air {
                assert_eq!(b, 0.0, "leg {} joint {j}", i + 1);
            } else {
                assert_eq!(b, f64::INFINITY, "leg {} joint {j}", i + 1);
            }
        }
    }
    let tibia = differenced(&plan, 4000)[0][2];
    let err = PosturePlanner::new(PlannerConfig {
        period: PeriodChoice::Fixed(plan.period()),
        ..PlannerConfig::new(robot(tibia * 0.9, true))
    })
    .plan(&PlanRequest::paper_section5())
    .unwrap_err();
    match err {
        hexapose::Error::JointLimit {
            leg: Some(1),
            joint: hexapose::Joint::Tibia,
            kind: hexapose::LimitKind::Acceleration,
            ..
        } => {}
        other => panic!("{other:?}"),
    }
}

/// f32 plans are proven too, with f32's rounding margins: the bounds hold against f32 samples.
#[test]
fn f32_acceleration_bounds_hold() {
    let plan = PosturePlanner::new(PlannerConfig {
        profile: AnyProfile::<f32>::paper(),
        period: PeriodChoice::Shortest,
        ..PlannerConfig::new(robot::<f32>(0.5, false))
    })
    .plan(&PlanRequest::paper_section5())
    .expect("f32 plans");
    let report = plan.report();
    let period = plan.period();
    let d = period * 1e-3;
    let n = 4000;
    for k in 0..=n {
        let t = (period * k as f32 / n as f32).clamp(d, period - d);
        let (a, b) = (plan.sample(t - d).unwrap(), plan.sample(t + d).unwrap());
        for i in 0..6 {
            if plan.roles()[i] == LegRole::Air {
                continue;
            }
            let acc = (b.legs[i].rates - a.legs[i].rates) / (2.0 * d);
            for j in 0..3 {
                let bound = report.acceleration_bounds[i][j];
                assert!(bound <= 0.5 * (1.0 + 1e-5), "{bound}");
                // A central difference over 2e-3 of the period is off by about 1e-6 of the
                // rate's third derivative, and f32 rounding adds ~1e-7/d.
                assert!(
                    acc[j].abs() <= bound * 1.01 + 1e-3,
                    "leg {} {j}: {} {bound}",
                    i + 1,
                    acc[j]
                );
            }
        }
    }
}
