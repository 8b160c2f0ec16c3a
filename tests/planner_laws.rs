//! Dense checks of planned maneuvers: on random reachable maneuvers, every sample at
//! 10× the output rate keeps every joint inside its limits and under its rate limit, and the
//! stability margin above the threshold.

use hexapose::{
    corner_hexapod, paper_prototype, Attitude, Error, Hexapod, LegRole, PeriodChoice, PlanRequest,
    PlannerConfig, PosturePlanner, SwingShape,
};
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::strategy::ValueTree;

const OUTPUT_RATE_HZ: f64 = 100.0;

fn check_dense(
    robot: Hexapod<f64>,
    req: PlanRequest<f64, 6>,
    period: PeriodChoice<f64>,
) -> Result<(), TestCaseError> {
    check_dense_with(
        PlannerConfig {
            period,
            ..PlannerConfig::new(robot)
        },
        req,
    )
    .map(|_| ())
}

/// Plans and checks densely; returns how many followers the plan had (None when refused).
fn check_dense_with(
    config: PlannerConfig<f64, 6>,
    req: PlanRequest<f64, 6>,
) -> Result<Option<usize>, TestCaseError> {
    let robot = config.robot;
    let plan = match PosturePlanner::new(config).plan(&req) {
        Ok(p) => p,
        // A refusal is a legitimate answer for a random maneuver; it must be a typed one.
        Err(
            Error::TooFewSupportLegs { .. } | Error::Unstable { .. } | Error::NoFoothold { .. },
        ) => return Ok(None),
        // A foot in the air brought down to the ground: only when it really is.
        Err(Error::GroundContact {
            height, clearance, ..
        }) => {
            prop_assert!(
                height <= clearance,
                "refused at {height} m above the ground"
            );
            return Ok(None);
        }
        // A given period may be too short, but only if it is shorter than the shortest one.
        Err(e @ Error::JointLimit { .. }) if matches!(config.period, PeriodChoice::Fixed(_)) => {
            let PeriodChoice::Fixed(p) = config.period else {
                unreachable!()
            };
            let shortest = PosturePlanner::new(PlannerConfig {
                period: PeriodChoice::Shortest,
                ..config
            })
            .plan(&req)
            .map_err(|e2| TestCaseError::fail(format!("{e}; and Shortest refused: {e2}")))?;
            prop_assert!(
                p < shortest.period(),
                "{p} s was refused ({e}) but the shortest period is {}",
                shortest.period()
            );
            return Ok(None);
        }
        Err(e) => return Err(TestCaseError::fail(format!("unexpected refusal {e}"))),
    };
    let n = (plan.period() * OUTPUT_RATE_HZ * 10.0).ceil() as usize;
    for k in 0..=n {
        let t = plan.period() * k as f64 / n as f64;
        let s = plan
            .sample(t)
            .map_err(|e| TestCaseError::fail(format!("t = {t}: {e}")))?;
        prop_assert!(
            s.margin >= config.stability_threshold,
            "margin {} at {t}",
            s.margin
        );
        for (i, leg) in robot.legs().iter().enumerate() {
            let m = s.legs[i];
            prop_assert!(
                leg.limit_clearance(&m.joints) >= 0.0,
                "leg {} out of limits at {t}",
                i + 1
            );
            if plan.roles()[i] == LegRole::Air {
                continue;
            }
            let lim = leg.limits();
            for (j, v) in [lim.coxa.max_rate, lim.femur.max_rate, lim.tibia.max_rate]
                .iter()
                .enumerate()
            {
                prop_assert!(
                    m.rates[j].abs() <= v * (1.0 + 1e-6),
                    "leg {} joint {j}: rate {} over {v} at {t}",
                    i + 1,
                    m.rates[j]
                );
            }
        }
    }
    Ok(Some(
        plan.roles()
            .iter()
            .filter(|r| **r == LegRole::Follower)
            .count(),
    ))
}

fn stance_request(
    q: Vector3<f64>,
    from: [f64; 3],
    to: [f64; 3],
    grounded: [bool; 6],
) -> PlanRequest<f64, 6> {
    PlanRequest::attitude(
        [q; 6],
        grounded,
        Attitude::from_degrees(from),
        Attitude::from_degrees(to),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).map(|n: u32| n / 20).unwrap_or(24).max(8)
    ))]

    #[test]
    fn paper_robot_random_maneuvers_stay_within_limits(
        from in proptest::array::uniform3(-6.0f64..6.0),
        to in proptest::array::uniform3(-15.0f64..15.0),
        femur in 0.2f64..0.5,
        knee in -1.9f64..-1.4,
        drop_leg in 0usize..7,
    ) {
        let mut grounded = [true; 6];
        if drop_leg < 6 { grounded[drop_leg] = false; }
        let mut req = stance_request(Vector3::new(0.0, femur, knee), from, to, grounded);
        // The leg in the air is lifted clear of the ground (its femur raised by 0.4 rad).
        if drop_leg < 6 { req.joints[drop_leg].y += 0.4; }
        check_dense(paper_prototype(), req, PeriodChoice::Shortest)?;
    }

    #[test]
    fn corner_robot_random_maneuvers_stay_within_limits(
        to in proptest::array::uniform3(-12.0f64..12.0),
        period in 0.8f64..3.0,
    ) {
        let req = stance_request(Vector3::new(0.0, 0.3, -1.6), [0.0; 3], to, [true; 6]);
        check_dense(corner_hexapod(), req, PeriodChoice::Shortest)?;
        check_dense(corner_hexapod(), req, PeriodChoice::Fixed(period))?;
    }
}

/// Found by CI at volume: leg 1's femur rate has two humps (τ ≈ 0.30 and 0.70) whose peaks
/// differ by 2.5·10⁻⁵, and the grid's highest sample sat on the lower one. Refining only that
/// hump made the shortest period 2.5·10⁻⁵ too short, and validation refused the plan. Every
/// local peak is now refined.
#[test]
fn a_two_humped_rate_still_sets_the_shortest_period() {
    let to = [
        -3.284_195_161_401_697,
        11.598_720_261_181_68,
        1.880_753_371_814_915,
    ];
    let req = stance_request(Vector3::new(0.0, 0.3, -1.6), [0.0; 3], to, [true; 6]);
    let plan = PosturePlanner::new(PlannerConfig {
        period: PeriodChoice::Shortest,
        ..PlannerConfig::new(corner_hexapod())
    })
    .plan(&req)
    .expect("the shortest period plans");
    // The two humps, measured on a fine grid of the plan at its own period.
    let n = 20_000;
    let limit = corner_hexapod::<f64>().legs()[0].limits().femur.max_rate;
    let (mut early, mut late) = (0.0f64, 0.0f64);
    for k in 0..=n {
        let tau = k as f64 / n as f64;
        let r = plan.sample(tau * plan.period()).expect("sample").legs[0].rates[1].abs();
        if tau < 0.5 {
            early = early.max(r);
        } else {
            late = late.max(r);
        }
    }
    assert!(late > early * (1.0 + 1e-5), "early {early}, late {late}");
    // The later, higher hump sets the period: it meets the limit to within the tolerance the
    // rate proof is allowed (the period is at most that much longer than the sampled rule's).
    assert!(late <= limit * (1.0 + 1e-6), "{late} > {limit}");
    let tolerance = hexapose::planner::RATE_PROOF_TOLERANCE;
    assert!(
        late >= limit * (1.0 - 1.1 * tolerance),
        "{late} well under {limit}: not the shortest"
    );
    check_dense(corner_hexapod(), req, PeriodChoice::Shortest).expect("dense check");
}

/// Random maneuvers around the paper's Section 5 case, where leg 1 must step: the follower's
/// swing is checked as densely as the support legs.
#[test]
fn maneuvers_with_a_follower_stay_within_limits() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = (
        proptest::array::uniform3(-3.0f64..3.0),
        0.0f64..0.05,
        proptest::bool::ANY,
        proptest::bool::ANY,
    );
    let mut followers = 0;
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .map(|n: usize| n / 20)
        .unwrap_or(24)
        .max(8);
    for _ in 0..cases {
        let (dto, lift, septic, shortest) =
            strategy.new_tree(&mut runner).expect("strategy").current();
        let mut req = PlanRequest::paper_section5();
        req.to = req.to + Attitude::from_degrees(dto);
        let config = PlannerConfig {
            swing_height: lift,
            swing_shape: if septic {
                SwingShape::Septic
            } else {
                SwingShape::Quintic
            },
            period: if shortest {
                PeriodChoice::Shortest
            } else {
                PeriodChoice::Natural
            },
            ..PlannerConfig::paper()
        };
        if let Some(n) = check_dense_with(config, req).expect("dense check") {
            followers += n;
        }
    }
    assert!(
        followers >= cases / 2,
        "followers were barely exercised: {followers} in {cases} plans"
    );
}

#[test]
fn acceleration_limits_set_the_period_when_they_bind() {
    let mut specs = paper_prototype::<f64>().specs();
    for s in &mut specs {
        for l in [&mut s.limits.coxa, &mut s.limits.femur, &mut s.limits.tibia] {
            l.max_acceleration = Some(0.5);
        }
    }
    let robot = hexapose::Robot::new(specs).expect("valid");
    let config = PlannerConfig {
        period: PeriodChoice::Shortest,
        ..PlannerConfig::new(robot)
    };
    let plan = PosturePlanner::new(config)
        .plan(&PlanRequest::paper_section5())
        .expect("plans");
    // Measure the joint accelerations by differencing the sampled rates at 10 kHz.
    let h = 1e-4;
    let mut worst: f64 = 0.0;
    let mut t = h;
    while t < plan.period() - h {
        let (a, b) = (
            plan.sample(t - h).expect("s"),
            plan.sample(t + h).expect("s"),
        );
        for i in [0usize, 1, 2, 5] {
            let acc = (b.legs[i].rates - a.legs[i].rates) / (2.0 * h);
            worst = worst.max(acc.amax() / 0.5);
        }
        t += h;
    }
    assert!(worst <= 1.0 + 1e-3, "acceleration ratio {worst}");
    assert!(worst > 0.95, "the acceleration limit should bind: {worst}");
}
