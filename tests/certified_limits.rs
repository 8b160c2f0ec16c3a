//! The proof that a leg stays inside its limits between the sampled instants, held against
//! dense sampling as its oracle: wherever the proof says "inside", sampling at far higher
//! density never finds a point outside, nor a clearance below the proven bound; and it proves
//! ordinary cases without an unreasonable number of intervals.

use hexapose::kinematics::Knee;
use hexapose::nalgebra::Vector3;
use hexapose::planner::certify::certify_support;
use hexapose::planner::roles::judge;
use hexapose::{
    paper_prototype, Attitude, AttitudePath, BodyPose, JointLimits, LegRole, PlanRequest,
    PlannerConfig, PosturePlanner, Robot, Stance,
};
use proptest::prelude::*;

/// The smallest joint-limit clearance of leg `i` with its foot held, sampled at `n + 1` points
/// of the path, on the branch it was measured in; `None` when a sample does not solve.
fn sampled_clearance(
    robot: &Robot<f64, 6>,
    stance: &Stance<f64, 6>,
    path: &AttitudePath<f64>,
    i: usize,
    n: usize,
) -> Option<f64> {
    let leg = &robot.legs()[i];
    let branch = leg.branch(&stance.held[i]);
    let mut lowest = f64::INFINITY;
    for k in 0..=n {
        let s = k as f64 / n as f64;
        let r = path.at(s).matrix().transpose();
        let p = r * (stance.feet[i] - path.position_at(s)) - leg.mount();
        let q = leg.solve_on(&p, &branch).ok()?.joints;
        lowest = lowest.min(leg.limit_clearance(&q));
    }
    Some(lowest)
}

#[test]
fn the_paper_case_is_proven_with_few_intervals_and_its_bound_holds() {
    let plan = PosturePlanner::new(PlannerConfig::paper())
        .plan(&PlanRequest::<f64, 6>::paper_section5())
        .expect("the paper's case plans");
    let report = plan.report();
    let n = 200_000; // 100 times the default validation density
    for (i, cert) in report.certificates.iter().enumerate() {
        match plan.roles()[i] {
            LegRole::Air => assert!(cert.is_none(), "leg {}", i + 1),
            _ => {
                let cert = cert.expect("support and follower legs are proven");
                assert!(
                    cert.intervals <= 256,
                    "leg {}: {} intervals",
                    i + 1,
                    cert.intervals
                );
                assert!(cert.min_clearance > 0.0);
                let leg = &plan.robot().legs()[i];
                let mut lowest = f64::INFINITY;
                for k in 0..=n {
                    let t = plan.period() * k as f64 / n as f64;
                    let q = plan.sample(t).expect("maps").legs[i].joints;
                    lowest = lowest.min(leg.limit_clearance(&q));
                }
                assert!(
                    cert.min_clearance <= lowest,
                    "leg {}: proven {} but sampled {lowest}",
                    i + 1,
                    cert.min_clearance
                );
                // And the bound is not vacuous: it is within 20% of the truth for the support
                // legs here, and 24% for the follower, whose foot-speed bound is cruder
                // (measured: 0.141 against 0.185 rad); both asserted with some headroom.
                let tight = if plan.roles()[i] == LegRole::Support {
                    0.8
                } else {
                    0.6
                };
                assert!(
                    cert.min_clearance > tight * lowest,
                    "leg {}: {} against {lowest}",
                    i + 1,
                    cert.min_clearance
                );
            }
        }
    }
}

/// Leg 1 of the judgement test's case breaks its femur limit near s = 0.09 only. Judged on the
/// fewest samples (s = 0, ½, 1, every one inside the limits), the sampled search alone calls
/// it a support leg; the proof between the samples finds the femur.
#[test]
fn a_limit_broken_between_the_fewest_samples_is_found_by_the_proof() {
    let mut specs = paper_prototype::<f64>().specs();
    specs[0].limits.femur.max = 25.1185f64.to_radians();
    specs[0].limits.tibia.min = (-102.4662f64).to_radians();
    for spec in &mut specs[1..] {
        spec.limits.coxa = JointLimits::from_degrees(hexapose::DegreeLimits {
            min_deg: -45.0,
            max_deg: 45.0,
            max_rate_deg_s: 300.0,
        });
    }
    let robot = Robot::new(specs).expect("valid limits");
    let mut joints = [Vector3::new(0.0, 0.2, -1.6); 6];
    joints[0] = Vector3::new((-5f64).to_radians(), 25f64.to_radians(), -1.6);
    let stance = Stance::measure(&robot, &joints, [true; 6], &BodyPose::default()).expect("finite");
    let path = AttitudePath::new(Attitude::zero(), Attitude::from_degrees([25.0, 10.0, 0.0]))
        .expect("finite");
    let coarse = sampled_clearance(&robot, &stance, &path, 0, 2).expect("solves");
    assert!(coarse > 0.0, "the three samples are all inside the limits");
    let j = judge(&robot, &stance, &path, 2);
    assert_eq!(j[0].role, LegRole::Follower);
    match j[0].reason {
        Some(hexapose::Error::JointLimit {
            leg: Some(1),
            joint: hexapose::Joint::Femur,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    assert!(
        (j[0].at_s - 0.09).abs() < 0.05,
        "found at s = {}",
        j[0].at_s
    );
    // The proof alone names the same leg (numbered from 1) and joint.
    match certify_support(&robot, &stance, &path, 0) {
        Err(hexapose::Error::JointLimit {
            leg: Some(1),
            joint: hexapose::Joint::Femur,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        certify_support(&robot, &stance, &path, 6),
        Err(hexapose::Error::InvalidParameter {
            name: "leg index",
            ..
        })
    ));
    for i in 1..6 {
        assert!(
            certify_support(&robot, &stance, &path, i).is_ok(),
            "leg {}",
            i + 1
        );
    }
}

/// A random leg: link lengths, limits (coxa up to ±200°, knee-down or knee-up tibia), a
/// measured pose inside the limits, and a path of up to ±25° on each axis.
#[allow(clippy::type_complexity)]
fn random_case() -> impl Strategy<
    Value = (
        Robot<f64, 6>,
        [Vector3<f64>; 6],
        Attitude<f64>,
        Attitude<f64>,
    ),
> {
    (
        (0.001f64..0.1, 0.04f64..0.15, 0.06f64..0.2),
        (20.0f64..200.0, 30.0f64..110.0, any::<bool>()),
        (-1.0f64..1.0, -1.0f64..1.0, 0.1f64..0.9),
        proptest::array::uniform3(-10.0f64..10.0),
        proptest::array::uniform3(-25.0f64..25.0),
    )
        .prop_map(|(links, (coxa, femur, knee_up), (u1, u2, u3), from, to)| {
            let mut specs = paper_prototype::<f64>().specs();
            for s in &mut specs {
                s.links.coxa = links.0;
                s.links.femur = links.1;
                s.links.tibia = links.2;
                s.limits.coxa = JointLimits::from_degrees(hexapose::DegreeLimits {
                    min_deg: -coxa,
                    max_deg: coxa,
                    max_rate_deg_s: 300.0,
                });
                s.limits.femur = JointLimits::from_degrees(hexapose::DegreeLimits {
                    min_deg: -femur,
                    max_deg: femur,
                    max_rate_deg_s: 300.0,
                });
                s.limits.tibia = if knee_up {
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
            }
            let robot = Robot::new(specs).expect("valid");
            let knee = if knee_up { u3 * 170.0 } else { -u3 * 170.0 };
            let q = Vector3::new(u1 * coxa, u2 * femur, knee).map(f64::to_radians);
            let from = Attitude::from_degrees(from);
            (robot, [q; 6], from, from + Attitude::from_degrees(to))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).map(|n: u32| n / 10).unwrap_or(64).max(16)
    ))]

    /// Soundness: a proven leg, sampled at 4001 points of the path, always solves on its branch
    /// and never comes closer to a limit than the proven bound.
    #[test]
    fn a_proven_leg_never_breaks_a_limit_between_samples(case in random_case(), leg in 0usize..6) {
        let (robot, joints, from, to) = case;
        let stance = Stance::measure(&robot, &joints, [true; 6], &BodyPose::from_attitude(from)).expect("finite");
        let path = AttitudePath::new(from, to).expect("finite");
        if let Ok(cert) = certify_support(&robot, &stance, &path, leg) {
            let lowest = sampled_clearance(&robot, &stance, &path, leg, 4000);
            prop_assert!(lowest.is_some(), "proven, but a sample does not solve");
            let lowest = lowest.unwrap_or(f64::NAN);
            prop_assert!(cert.min_clearance <= lowest + 1e-12, "proven {} but sampled {lowest}", cert.min_clearance);
            prop_assert!(cert.min_clearance >= 0.0);
            if robot.legs()[leg].limits().tibia.min >= 0.0 {
                let q = stance.held[leg];
                prop_assert_eq!(robot.legs()[leg].branch(&q).knee(), Knee::Up);
            }
        }
    }

    /// Completeness where it matters: a leg that sampling finds well inside its limits (5° of
    /// clearance everywhere) and well away from the singularities is proven, and with a
    /// reasonable number of intervals.
    #[test]
    fn a_leg_well_inside_its_limits_is_proven(case in random_case(), leg in 0usize..6) {
        let (robot, joints, from, to) = case;
        let stance = Stance::measure(&robot, &joints, [true; 6], &BodyPose::from_attitude(from)).expect("finite");
        let path = AttitudePath::new(from, to).expect("finite");
        let l = &robot.legs()[leg];
        let well_inside = sampled_clearance(&robot, &stance, &path, leg, 4000)
            .is_some_and(|c| c > 5f64.to_radians());
        // Away from the singularities: the knee bent by 10° or more, the foot 1 cm or more off the
        // coxa axis, everywhere sampled.
        let regular = (0..=400).all(|k| {
            let s = k as f64 / 400.0;
            let p = path.at(s).matrix().transpose() * stance.feet[leg] - l.mount();
            l.solve_on(&p, &l.branch(&stance.held[leg])).is_ok_and(|sol| {
                sol.joints.z.sin().abs() > 10f64.to_radians().sin() && sol.reach().abs() > 0.01
            })
        });
        if well_inside && regular {
            let cert = certify_support(&robot, &stance, &path, leg);
            prop_assert!(cert.is_ok(), "{cert:?}");
            let intervals = cert.map(|c| c.intervals).unwrap_or(0);
            prop_assert!(intervals <= 20_000, "{intervals} intervals");
        }
    }
}

/// The two laws above are only as good as the cases that reach their assertions: a fixed draw
/// of the same strategy must contain proven legs, well-inside legs, and refused ones.
#[test]
fn the_random_cases_reach_both_outcomes() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut proven, mut refused, mut knee_up) = (0, 0, 0);
    for k in 0..300 {
        let (robot, joints, from, to) =
            random_case().new_tree(&mut runner).expect("draw").current();
        let stance = Stance::measure(&robot, &joints, [true; 6], &BodyPose::from_attitude(from))
            .expect("finite");
        let path = AttitudePath::new(from, to).expect("finite");
        match certify_support(&robot, &stance, &path, k % 6) {
            Ok(_) => {
                proven += 1;
                knee_up += usize::from(robot.legs()[0].limits().tibia.min >= 0.0);
            }
            Err(_) => refused += 1,
        }
    }
    assert!(
        proven >= 60 && refused >= 30 && knee_up >= 20,
        "{proven} proven ({knee_up} knee-up), {refused} refused"
    );
}

/// In f32 the proofs carry f32's rounding margins (4096 ε per angle, about 5·10⁻⁴ rad), and the
/// paper's plan is still proven, at its natural and at its shortest period.
#[test]
fn the_paper_case_is_proven_in_f32() {
    for period in [
        hexapose::PeriodChoice::Natural,
        hexapose::PeriodChoice::Shortest,
    ] {
        let config = PlannerConfig::<f32, 6> {
            period,
            ..PlannerConfig::paper()
        };
        let plan = PosturePlanner::new(config)
            .plan(&PlanRequest::<f32, 6>::paper_section5())
            .expect("the paper's case plans in f32");
        let r = plan.report();
        for i in 0..6 {
            if plan.roles()[i] == LegRole::Air {
                continue;
            }
            let cert = r.certificates[i].expect("proven");
            assert!(cert.min_clearance > 0.0);
            for j in 0..3 {
                assert!(r.rate_bounds[i][j] >= r.peak_rates[i][j]);
                assert!(r.rate_bounds[i][j] <= r.rate_limits[i][j] * (1.0 + 1e-5));
            }
        }
    }
}

/// A support leg whose coxa angle stays constant (the body slides 2 cm straight towards the
/// foot, so the foot moves radially in the heel frame) while its coxa stands `clearance` rad
/// below the coxa limit; leg 2 of the paper's robot, its other limits wide.
fn coxa_at_a_constant_clearance(
    clearance: f64,
) -> (Robot<f64, 6>, Stance<f64, 6>, AttitudePath<f64>) {
    let joints = PlanRequest::<f64, 6>::paper_section5().joints;
    let mut specs = paper_prototype::<f64>().specs();
    let q = joints[1];
    specs[1].limits.coxa.max = q.x + clearance;
    specs[1].limits.coxa.min = q.x - 0.5;
    let robot = Robot::new(specs).expect("valid limits");
    let p = robot.legs()[1].forward(&q);
    let towards = Vector3::new(p.x, p.y, 0.0).normalize() * 0.02;
    let start = BodyPose::default();
    let stance = Stance::measure(&robot, &joints, [true; 6], &start).expect("finite");
    let target = BodyPose {
        position: towards,
        ..start
    };
    (
        robot,
        stance,
        AttitudePath::between(start, target).expect("finite"),
    )
}

/// The proof halves where a joint runs close to its limit, and no further than it must: with
/// the coxa 1 mrad from its limit all along, its intervals are equal (nothing varies but the
/// distance from the coxa axis, by 2 cm), as many as the Lipschitz bound needs and no more,
/// and the smallest clearance is the coxa's, within that bound of the true 1 mrad.
#[test]
fn a_joint_close_to_its_limit_is_proven_on_as_many_intervals_as_its_bound_needs() {
    let clearance = 1e-3;
    let (robot, stance, path) = coxa_at_a_constant_clearance(clearance);
    let cert = certify_support(&robot, &stance, &path, 1).expect("proven");
    assert_eq!(cert.joint, hexapose::Joint::Coxa);
    assert!(cert.min_clearance > 0.0 && cert.min_clearance < clearance);
    // The coxa's angle moves at most V/ρ per unit of s (V = 2 cm, ρ the foot's distance from
    // the coxa axis), so an interval of half-width h is proven once h·V/(ρ − h·V) < clearance.
    let leg = &robot.legs()[1];
    let p = leg.forward(&stance.held[1]);
    let rho_min = (p.x * p.x + p.y * p.y).sqrt() - 0.02;
    let h_max = clearance * rho_min / (0.02 * (1.0 + clearance));
    let mut needed = 32;
    while 0.5 / needed as f64 >= h_max {
        needed *= 2;
    }
    assert!(
        cert.intervals >= needed / 2 && cert.intervals <= needed,
        "{} intervals, the bound needs {needed}",
        cert.intervals
    );
    assert!(
        clearance - cert.min_clearance <= 2.0 * h_max * 0.02 / rho_min,
        "{} below the true {clearance}",
        cert.min_clearance
    );
}

/// A joint within a hair of its limit all along (4e-7 rad) would need about a quarter of a
/// million intervals, eight times the proof's budget of 32 768 beyond its starting ones: it
/// stops there and refuses the leg on that joint, quickly, rather than halving on.
#[test]
fn a_joint_within_a_hair_of_its_limit_is_refused_at_the_proofs_budget() {
    let (robot, stance, path) = coxa_at_a_constant_clearance(4e-7);
    match certify_support(&robot, &stance, &path, 1) {
        Err(hexapose::Error::JointLimit {
            leg: Some(2),
            joint: hexapose::Joint::Coxa,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
}

/// Joint limits in degrees at 300 °/s.
fn deg_limits(min_deg: f64, max_deg: f64) -> JointLimits<f64> {
    JointLimits::from_degrees(hexapose::DegreeLimits {
        min_deg,
        max_deg,
        max_rate_deg_s: 300.0,
    })
}

/// Leg `i` is proven, and its proven clearance is positive and no more than sampling finds.
fn assert_proven_below_the_sampled_clearance(
    robot: &Robot<f64, 6>,
    stance: &Stance<f64, 6>,
    path: &AttitudePath<f64>,
    i: usize,
) {
    let cert = certify_support(robot, stance, path, i).expect("proven");
    let lowest = sampled_clearance(robot, stance, path, i, 4000).expect("solves");
    assert!(cert.min_clearance > 0.0 && cert.min_clearance <= lowest);
}

/// A leg standing behind its coxa axis (the femur folded back past the vertical, so the reach
/// r = l1 + l2·cos θ2 + l3·cos(θ2 + θ3) is negative) is proven like any other: its femur-to-foot
/// distance is |r − l1|, not |ρ − l1|, which here would put the foot inside the span the
/// femur and tibia cannot fold to.
#[test]
fn a_leg_standing_behind_its_coxa_axis_is_proven() {
    let mut joints = PlanRequest::<f64, 6>::paper_section5().joints;
    let mut specs = paper_prototype::<f64>().specs();
    specs[1].limits.coxa = deg_limits(-200.0, 200.0);
    specs[1].limits.femur = deg_limits(-150.0, 90.0);
    specs[1].limits.tibia = deg_limits(-170.0, 0.0);
    let robot = Robot::new(specs).expect("valid limits");
    joints[1] = Vector3::new(0.0, (-120f64).to_radians(), (-120f64).to_radians());
    let leg = &robot.legs()[1];
    assert_eq!(
        leg.branch(&joints[1]).family(),
        hexapose::kinematics::Family::Behind
    );
    let from = Attitude::zero();
    let stance = Stance::measure(&robot, &joints, [true; 6], &BodyPose::from_attitude(from))
        .expect("finite");
    let path = AttitudePath::new(from, Attitude::from_degrees([6.0, 3.0, -2.0])).expect("finite");
    assert_proven_below_the_sampled_clearance(&robot, &stance, &path, 1);
}

/// A leg all but straight (the knee bent 5°, its foot 0.2 mm inside the reach of the femur and
/// tibia) and inside its limits is proven while the body slides 5 mm towards it and turns 2°,
/// on intervals fine enough to keep the foot's ball inside the reach: the distance the proof
/// measures is the femur joint's to the foot, √((r − l1)² + z²), which a foot this close to the
/// edge leaves no room to get wrong.
#[test]
fn an_all_but_straight_leg_is_proven() {
    let mut joints = PlanRequest::<f64, 6>::paper_section5().joints;
    let mut specs = paper_prototype::<f64>().specs();
    specs[1].limits.femur = deg_limits(-90.0, 90.0);
    specs[1].limits.tibia = deg_limits(-170.0, 0.0);
    let robot = Robot::new(specs).expect("valid limits");
    joints[1] = Vector3::new(0.0, (-60f64).to_radians(), (-5f64).to_radians());
    let p = robot.legs()[1].forward(&joints[1]);
    let start = BodyPose::default();
    let stance = Stance::measure(&robot, &joints, [true; 6], &start).expect("finite");
    let target = BodyPose {
        position: Vector3::new(p.x, p.y, 0.0).normalize() * 0.005,
        attitude: Attitude::from_degrees([2.0, 0.0, 0.0]),
    };
    let path = AttitudePath::between(start, target).expect("finite");
    assert_proven_below_the_sampled_clearance(&robot, &stance, &path, 1);
}

/// At the shortest period the rate proof closes in on the joints that set it: the period is
/// within twice `RATE_PROOF_TOLERANCE` of the time-scaling rule `max peak/limit` of the
/// sampled peaks, and every joint's proven bound stays under its own limit, also when the
/// joints' rate limits differ widely (a joint with a low limit must not be held to the goal of
/// one with a high limit).
#[test]
fn the_shortest_period_is_set_by_the_bottleneck_joints_own_limit() {
    use hexapose::{PeriodChoice, PlanRequest, PlannerConfig, PosturePlanner, Robot};
    let rtol = hexapose::planner::RATE_PROOF_TOLERANCE;
    let mut specs = paper_prototype::<f64>().specs();
    for (i, spec) in specs.iter_mut().enumerate() {
        // Limits from 0.2 to 6 rad/s, different on every joint.
        spec.limits.coxa.max_rate = 0.2 + 0.5 * i as f64;
        spec.limits.femur.max_rate = 6.0 - 0.7 * i as f64;
        spec.limits.tibia.max_rate = 1.0 + 0.3 * i as f64;
    }
    let robots = [
        paper_prototype::<f64>(),
        Robot::new(specs).expect("valid limits"),
    ];
    for robot in robots {
        let plan = PosturePlanner::new(PlannerConfig {
            period: PeriodChoice::Shortest,
            ..PlannerConfig::new(robot)
        })
        .plan(&PlanRequest::<f64, 6>::paper_section5())
        .expect("the shortest Section 5 plan");
        let r = plan.report();
        let mut rule = 0.0f64;
        for i in 0..6 {
            for j in 0..3 {
                // The peak in normalised time over the limit: the period that limit allows.
                rule = rule.max(r.peak_rates[i][j] * plan.period() / r.rate_limits[i][j]);
                assert!(
                    r.rate_bounds[i][j] <= r.rate_limits[i][j] * (1.0 + 1e-6),
                    "leg {} joint {j}: bound {} over the limit {}",
                    i + 1,
                    r.rate_bounds[i][j],
                    r.rate_limits[i][j]
                );
            }
        }
        assert!(
            plan.period() >= rule && plan.period() <= rule * (1.0 + 2.0 * rtol),
            "period {} against the rule's {rule}",
            plan.period()
        );
    }
}
