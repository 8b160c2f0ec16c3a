//! Laws every returned plan obeys, over random robots (3 to 8 legs in a ring, coxa ranges up to
//! ±200°, knee-down and knee-up tibias), random stances and maneuvers, every profile, and
//! natural, fixed (up to very long) and shortest periods, with and without a body translation. Each `Ok` plan is sampled densely and
//! must give: the measured joints as its first sample, exactly; no joint moving between two
//! samples by more than its rate limit allows (plus rounding); a sample at every instant; every
//! joint inside its limits; the margin above its threshold; where the joints have acceleration
//! limits (about half the cases), no rate changing between two samples faster than the proven
//! acceleration bound allows, and that bound within the limit.

use hexapose::nalgebra::Vector3;
use hexapose::robot::{LegLimits, LegSpec, LinkLengths, Side};
use hexapose::{
    AnyProfile, Attitude, JointLimits, LegRole, PeriodChoice, PlanRequest, PlannerConfig,
    PosturePlanner, Robot,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// One random case, before its leg count is fixed.
#[derive(Clone, Debug)]
struct Case {
    links: (f64, f64, f64),
    coxa_deg: f64,
    knee_up: bool,
    femur_deg: f64,
    coxa_frac: f64,
    air_leg: Option<usize>,
    to: [f64; 3],
    /// The body's translation (cm), zero in about half the cases.
    shift: [f64; 3],
    profile: usize,
    period: usize,
    fixed: f64,
}

fn case() -> impl Strategy<Value = Case> {
    (
        (0.02f64..0.07, 0.06f64..0.12, 0.1f64..0.18),
        (30.0f64..200.0, any::<bool>(), 0.05f64..0.35, -0.4f64..0.4),
        (
            proptest::option::of(0usize..8),
            proptest::array::uniform3(-12.0f64..12.0),
            prop_oneof![Just([0.0; 3]), proptest::array::uniform3(-3.0f64..3.0)],
        ),
        (
            0usize..6,
            0usize..3,
            prop_oneof![0.5f64..5.0, 50.0f64..20_000.0],
        ),
    )
        .prop_map(
            |(
                links,
                (coxa_deg, knee_up, femur, coxa_frac),
                (air_leg, to, shift),
                (profile, period, fixed),
            )| Case {
                links,
                coxa_deg,
                knee_up,
                femur_deg: femur.to_degrees(),
                coxa_frac,
                air_leg,
                to,
                shift,
                profile,
                period,
                fixed,
            },
        )
}

/// A ring robot of `N` legs from the case, standing with every foot at the same height.
fn robot_and_request<const N: usize>(c: &Case) -> Option<(Robot<f64, N>, PlanRequest<f64, N>)> {
    let tibia = if c.knee_up {
        JointLimits::from_degrees(hexapose::DegreeLimits {
            min_deg: 0.0,
            max_deg: 170.0,
            max_rate_deg_s: 300.0,
        })
    } else {
        JointLimits::from_degrees(hexapose::DegreeLimits {
            min_deg: -170.0,
            max_deg: 0.0,
            max_rate_deg_s: 300.0,
        })
    };
    let specs: [LegSpec<f64>; N] = core::array::from_fn(|k| {
        let a = core::f64::consts::TAU * (k as f64 + 0.5) / N as f64;
        LegSpec {
            mount: [0.08 * a.cos(), 0.08 * a.sin(), 0.0],
            mount_yaw: a,
            // θ1 > 0 swings every foot forward: the legs pointing left are left legs.
            side: if a.cos() < 0.0 {
                Side::Left
            } else {
                Side::Right
            },
            links: LinkLengths {
                coxa: c.links.0,
                femur: c.links.1,
                tibia: c.links.2,
            },
            limits: LegLimits {
                coxa: JointLimits::from_degrees(hexapose::DegreeLimits {
                    min_deg: -c.coxa_deg,
                    max_deg: c.coxa_deg,
                    max_rate_deg_s: 300.0,
                }),
                femur: JointLimits::from_degrees(hexapose::DegreeLimits {
                    min_deg: -80.0,
                    max_deg: 80.0,
                    max_rate_deg_s: 300.0,
                }),
                tibia,
            },
            zeros: hexapose::LegZeros::identity(),
        }
    });
    let mut specs = specs;
    if let Some(limit) = acceleration_limit(c) {
        for spec in &mut specs {
            let l = &mut spec.limits;
            for joint in [&mut l.coxa, &mut l.femur, &mut l.tibia] {
                joint.max_acceleration = Some(limit);
            }
        }
    }
    let robot = Robot::new(specs).ok()?;
    // Femur up by the case's angle, the knee bent so that the foot is 0.7·l3 below the hip.
    let leg = &robot.legs()[0];
    let z = -0.7 * c.links.2;
    let femur = c.femur_deg.to_radians();
    let sign = if c.knee_up { 1.0 } else { -1.0 };
    // With the knee bent the other way the femur points down instead.
    let femur = if c.knee_up { -1.0 - femur } else { femur };
    let height = |k: f64| leg.forward(&Vector3::new(0.0, femur, sign * k)).z - z;
    // Bracket the knee angle on the part of its range where the height is monotonic.
    let top = if c.knee_up {
        2.9
    } else {
        femur + core::f64::consts::FRAC_PI_2
    };
    let (mut lo, mut hi) = (0.02f64, top);
    if height(lo).signum() == height(hi).signum() {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if height(mid).signum() == height(lo).signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let q = Vector3::new(
        c.coxa_frac * c.coxa_deg.to_radians(),
        femur,
        sign * 0.5 * (lo + hi),
    );
    let mut grounded = [true; N];
    // The same coxa turn about the ring on every leg: counter-clockwise seen from above, which
    // is θ1 > 0 on the right legs and θ1 < 0 on the left ones.
    let mut joints: [Vector3<f64>; N] = core::array::from_fn(|k| {
        let sigma = robot.legs()[k].side_sign();
        Vector3::new(sigma * q.x, q.y, q.z)
    });
    if let Some(a) = c.air_leg.filter(|&a| a < N && N > 3) {
        // Lifted: the femur raised by 0.5 rad, so the foot is clear of the ground.
        grounded[a] = false;
        joints[a].y += 0.5;
    }
    let request = PlanRequest::attitude(
        joints,
        grounded,
        Attitude::zero(),
        Attitude::from_degrees(c.to),
    )
    .translated(Vector3::from(c.shift) / 100.0);
    Some((robot, request))
}

/// About half the cases limit every joint's acceleration, to 2-42 rad/s², drawn from the
/// case's coxa fraction so that the other cases stay as they were.
fn acceleration_limit(c: &Case) -> Option<f64> {
    (c.coxa_frac < 0.2).then(|| 2.0 + 40.0 * (c.coxa_frac - 0.05) / 0.15)
}

fn config<const N: usize>(robot: Robot<f64, N>, c: &Case) -> PlannerConfig<f64, N> {
    let mut config = PlannerConfig::new(robot);
    config.profile = match c.profile {
        0 => AnyProfile::paper(),
        1 => AnyProfile::jerk_limited(1.0, 4.0, 20.0).expect("valid"),
        2 => AnyProfile::trapezoidal(2.0).expect("valid"),
        3 => AnyProfile::linear(2.0).expect("valid"),
        4 => AnyProfile::quintic(2.0).expect("valid"),
        _ => AnyProfile::septic(2.0).expect("valid"),
    };
    config.period = match c.period {
        0 => PeriodChoice::Natural,
        1 => PeriodChoice::Fixed(c.fixed),
        _ => PeriodChoice::Shortest,
    };
    config.stability_threshold = 0.005;
    config
}

/// Plans the case with `N` legs and checks every law on an `Ok` plan. Returns whether it
/// planned, and whether the plan had a follower.
fn check<const N: usize>(c: &Case) -> Result<(bool, bool), TestCaseError> {
    let Some((robot, req)) = robot_and_request::<N>(c) else {
        return Ok((false, false));
    };
    let Ok(plan) = PosturePlanner::new(config(robot, c)).plan(&req) else {
        return Ok((false, false));
    };
    let first = plan
        .sample(0.0)
        .map_err(|e| TestCaseError::fail(format!("start: {e}")))?;
    for i in 0..N {
        prop_assert_eq!(
            first.legs[i].joints,
            req.joints[i],
            "leg {}: first sample",
            i + 1
        );
    }
    let n = 3000;
    let mut accelerations_proven = false;
    let dt = plan.period() / n as f64;
    let mut prev = first;
    for k in 1..=n {
        let t = if k == n { plan.period() } else { dt * k as f64 };
        let s = plan
            .sample(t)
            .map_err(|e| TestCaseError::fail(format!("t = {t} of {}: {e}", plan.period())))?;
        prop_assert!(
            s.margin >= plan.report().static_margin.min(0.005) - 1e-9 || s.margin >= 0.005 - 1e-9,
            "margin {} at t = {t}",
            s.margin
        );
        for (i, leg) in plan.robot().legs().iter().enumerate() {
            let lim = leg.limits();
            for joint in hexapose::Joint::ALL {
                let j = joint.index();
                let l = lim.get(joint);
                let q = s.legs[i].joints[j];
                prop_assert!(
                    l.contains(q),
                    "leg {} {joint}: {q} outside [{}, {}] at t = {t}",
                    i + 1,
                    l.min,
                    l.max
                );
                // The proven rate bound holds at every sample, and is within the limit.
                let bound = plan.report().rate_bounds[i][j];
                let rate = s.legs[i].rates[j].abs();
                prop_assert!(
                    rate <= bound * (1.0 + 1e-9) + 1e-12,
                    "leg {} {joint}: rate {rate} over its proven bound {bound} at t = {t}",
                    i + 1
                );
                prop_assert!(
                    bound <= l.max_rate * (1.0 + 1e-6),
                    "leg {} {joint}: bound {bound} over the limit",
                    i + 1
                );
                // The proven acceleration bound holds between every two samples (by the mean
                // value theorem on the rate, which is continuous), and is within the limit.
                if let Some(limit) = l.max_acceleration {
                    let bound = plan.report().acceleration_bounds[i][j];
                    let change = (s.legs[i].rates[j] - prev.legs[i].rates[j]).abs();
                    let allowed = bound * (t - prev.time) * (1.0 + 1e-9) + 1e-12;
                    prop_assert!(
                        change <= allowed,
                        "leg {} {joint}: rate change {change} > {allowed} at t = {t}",
                        i + 1
                    );
                    prop_assert!(
                        bound <= limit * (1.0 + 1e-6),
                        "leg {} {joint}: acceleration bound {bound} over the limit {limit}",
                        i + 1
                    );
                    if plan.roles()[i] != LegRole::Air {
                        accelerations_proven = true;
                    }
                }
                let step = (q - prev.legs[i].joints[j]).abs();
                let allowed = l.max_rate * (t - prev.time) * (1.0 + 1e-6) + 1e-9;
                prop_assert!(
                    step <= allowed,
                    "leg {} {joint}: step {step} > {allowed} at t = {t}",
                    i + 1
                );
            }
        }
        prev = s;
    }
    if acceleration_limit(c).is_some() {
        prop_assert!(
            accelerations_proven,
            "no moving leg had its accelerations proven"
        );
    }
    Ok((true, plan.roles().contains(&LegRole::Follower)))
}

fn check_all(c: &Case) -> Result<(bool, bool), TestCaseError> {
    let mut any = (false, false);
    for r in [
        check::<3>(c)?,
        check::<4>(c)?,
        check::<5>(c)?,
        check::<6>(c)?,
        check::<8>(c)?,
    ] {
        any = (any.0 | r.0, any.1 | r.1);
    }
    Ok(any)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).map(|n: u32| n / 20).unwrap_or(24).max(8)
    ))]

    #[test]
    fn every_returned_plan_is_continuous_inside_its_limits_and_maps_everywhere(c in case()) {
        check_all(&c)?;
    }
}

/// The law above is only as good as the plans that reach it: a fixed draw must plan often,
/// with followers, knee-up legs and coxa ranges past ±180° among them.
#[test]
fn the_random_cases_plan_often_enough() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut planned, mut followers, mut knee_up, mut wide, mut shifted) = (0, 0, 0, 0, 0);
    let mut limited = 0;
    let draws = 60;
    for _ in 0..draws {
        let c = case().new_tree(&mut runner).expect("draw").current();
        let (ok, follower) = check_all(&c).expect("the laws hold");
        planned += usize::from(ok);
        followers += usize::from(follower);
        knee_up += usize::from(ok && c.knee_up);
        wide += usize::from(ok && c.coxa_deg > 180.0);
        shifted += usize::from(ok && c.shift != [0.0; 3]);
        limited += usize::from(ok && acceleration_limit(&c).is_some());
    }
    assert!(
        planned >= draws / 4
            && followers >= 2
            && knee_up >= 2
            && wide >= 1
            && shifted >= 2
            && limited >= 2,
        "{planned} of {draws} planned: {followers} with a follower, {knee_up} knee-up, {wide} past ±180°, {shifted} translated, {limited} with acceleration limits"
    );
}
