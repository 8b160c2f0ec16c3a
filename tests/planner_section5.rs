//! The paper's Section 5 case through the whole planner (docs/model.md, from #profiles to #follower-leg), as a regression test.

use approx::assert_relative_eq;
use hexapose::robot::PAPER_TABLE2_RATE_LIMITS_DEG_S;
use hexapose::{
    Attitude, Error, Ground, HexapodPlanner, Joint, LegRole, LimitKind, PeriodChoice, PlanRequest,
    Plane, PlannerConfig, PosturePlanner,
};
use nalgebra::Vector3;

fn paper_plan() -> hexapose::PosturePlan<f64, 6, hexapose::profile::AnyProfile<f64>> {
    HexapodPlanner::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("the paper's case plans")
}

#[test]
fn roles_period_and_final_angles() {
    let plan = paper_plan();
    assert_eq!(
        *plan.roles(),
        [
            LegRole::Follower,
            LegRole::Support,
            LegRole::Support,
            LegRole::Air,
            LegRole::Air,
            LegRole::Support
        ]
    );
    assert_relative_eq!(plan.period(), 1.988_888_888_888_889, epsilon = 1e-9);
    let end = plan.sample(plan.period()).expect("end sample");
    let want = [
        (1, [-6.155, 23.510, -97.645]),
        (2, [-7.945, -11.258, -88.897]),
        (5, [-24.474, 52.410, -123.519]),
    ];
    for (i, w) in want {
        assert_relative_eq!(
            end.legs[i].joints.map(f64::to_degrees),
            Vector3::from(w),
            epsilon = 1e-3
        );
        // At rest at both ends.
        assert!(end.legs[i].rates.norm() < 1e-9);
    }
    let e = end.attitude.to_degrees();
    assert_relative_eq!(e[0], 5.0, epsilon = 1e-9);
    assert_relative_eq!(e[1], 18.0, epsilon = 1e-9);
    assert_relative_eq!(e[2], 10.0, epsilon = 1e-9);
}

#[test]
fn peak_joint_rates_are_the_model_table() {
    // docs/model.md#profiles: at T = 1.98889 s the model's peaks (°/s); they exceed Table 2's V_e.
    // The table is a regression pin of the model's figures; `the_peak_rates_are_those_of_the_sampled_joints`
    // checks the reported peaks independently.
    let plan = paper_plan();
    let table = [
        (1, [12.6, 4.4, 7.7]),
        (2, [6.5, 15.6, 8.3]),
        (5, [11.4, 38.9, 24.3]),
    ];
    for (i, row) in table {
        for j in 0..3 {
            let got = plan.report().peak_rates[i][j].to_degrees();
            assert!(
                (got - row[j]).abs() < 0.06,
                "leg {} joint {j}: {got}",
                i + 1
            );
        }
    }
    let leg6_hip = plan.report().peak_rates[5][1].to_degrees();
    assert!(leg6_hip > PAPER_TABLE2_RATE_LIMITS_DEG_S[1]);
    // The second figure: what V_e would allow is several times longer than 1.98 s.
    let ve = PAPER_TABLE2_RATE_LIMITS_DEG_S.map(f64::to_radians);
    assert!(plan.shortest_period_with_rate_limits(ve).expect("V_e") > 3.0 * plan.period());
}

/// The reported peak joint rates are the peaks of the joint angles the plan itself samples:
/// central differences of `sample(t).legs[i].joints` on a dense grid (20 000 intervals, 0.1 ms)
/// reach every non-air joint's reported peak to within 1e-5 °/s, and second differences its
/// reported peak acceleration to within 0.03 °/s².
#[test]
fn the_peak_rates_are_those_of_the_sampled_joints() {
    let plan = paper_plan();
    let period = plan.period();
    let n = 20_000;
    let dt = period / n as f64;
    let joints: Vec<_> = (0..=n)
        .map(|k| plan.sample(k as f64 * dt).expect("every instant maps").legs)
        .collect();
    let mut fd = [[0.0f64; 3]; 6];
    let mut fd_acc = [[0.0f64; 3]; 6];
    for k in 1..n {
        for i in 0..6 {
            for j in 0..3 {
                let (a, b, c) = (
                    joints[k - 1][i].joints[j],
                    joints[k][i].joints[j],
                    joints[k + 1][i].joints[j],
                );
                fd[i][j] = fd[i][j].max(((c - a) / (2.0 * dt)).abs());
                fd_acc[i][j] = fd_acc[i][j].max(((c - 2.0 * b + a) / (dt * dt)).abs());
            }
        }
    }
    for i in 0..6 {
        if plan.roles()[i] == LegRole::Air {
            continue;
        }
        for j in 0..3 {
            let acc = plan.report().peak_accelerations[i][j];
            assert!(
                (fd_acc[i][j] - acc).abs().to_degrees() < ACC_TOL_DEG_S2,
                "leg {} joint {j}: finite differences {:.4}°/s², reported {:.4}°/s²",
                i + 1,
                fd_acc[i][j].to_degrees(),
                acc.to_degrees()
            );
            let reported = plan.report().peak_rates[i][j];
            let gap = (fd[i][j] - reported).to_degrees();
            assert!(
                gap.abs() < RATE_TOL_DEG_S,
                "leg {} joint {j}: finite differences {:.5}°/s, reported {:.5}°/s",
                i + 1,
                fd[i][j].to_degrees(),
                reported.to_degrees()
            );
        }
    }
}

/// Measured: the largest gap is 1.8e-6 °/s (leg 1's femur).
const RATE_TOL_DEG_S: f64 = 1e-5;
/// Measured: the largest gap is 0.014 °/s² (leg 6's femur; the second difference's own error
/// at a 0.1 ms step is of that order).
const ACC_TOL_DEG_S2: f64 = 0.03;

/// The report says where and when: the smallest margin is the margin the plan samples at its
/// reported instant, and no denser sample finds a smaller one beyond the refinement's reach;
/// the smallest joint clearance is that of the reported leg and joint at the reported instant,
/// and the smallest of every support and follower joint on the grid; each peak rate is the
/// rate at its reported instant; and every instant of the grid and the profile's knots was
/// checked.
#[test]
fn the_report_says_where_and_when() {
    let plan = paper_plan();
    let r = plan.report();
    let robot = plan.robot();
    let at = |t: f64| plan.sample(t).expect("every instant maps");
    assert!((at(r.min_margin_time).margin - r.min_margin).abs() < 1e-12);
    let leg = &robot.legs()[r.min_clearance_leg - 1];
    let j = r.min_clearance_joint.index();
    let q = at(r.min_clearance_time).legs[r.min_clearance_leg - 1].joints[j];
    let cl = leg.limits().get(r.min_clearance_joint).clearance(q);
    assert!(
        (cl - r.min_clearance).abs() < 1e-12,
        "{cl} against {}",
        r.min_clearance
    );
    for i in 0..6 {
        if plan.roles()[i] == LegRole::Air {
            continue;
        }
        for j in 0..3 {
            let rate = at(r.peak_rate_times[i][j]).legs[i].rates[j].abs();
            assert!(
                (rate - r.peak_rates[i][j]).abs() <= 1e-9 * r.peak_rates[i][j],
                "leg {} joint {j}: {rate} at the peak's instant, peak {}",
                i + 1,
                r.peak_rates[i][j]
            );
        }
    }
    // The dense check, on a grid that is not the validation's (2001 instants).
    let n = 7919;
    let mut min_margin = f64::INFINITY;
    let mut min_clearance = f64::INFINITY;
    for k in 0..=n {
        let s = at(plan.period() * k as f64 / n as f64);
        min_margin = min_margin.min(s.margin);
        for (i, leg) in robot.legs().iter().enumerate() {
            if plan.roles()[i] != LegRole::Air {
                min_clearance = min_clearance.min(leg.limit_clearance(&s.legs[i].joints));
            }
        }
    }
    assert!(
        min_margin >= r.min_margin - 1e-12,
        "{min_margin} below {}",
        r.min_margin
    );
    assert!(
        (min_clearance - r.min_clearance).abs() < CLEARANCE_TOL,
        "dense {min_clearance}, reported {}",
        r.min_clearance
    );
    // The proven bound is below everything sampling finds, above the threshold, and within a
    // millimetre of the smallest margin.
    let config = PlannerConfig::<f64, 6>::paper();
    assert!(
        r.min_margin_bound <= min_margin && r.min_margin_bound >= config.stability_threshold,
        "bound {}, dense {min_margin}",
        r.min_margin_bound
    );
    assert!(
        min_margin - r.min_margin_bound < 1e-3,
        "{}",
        r.min_margin_bound
    );
    // Every starting interval's midpoint and the two ends, and a few dozen more to refine the
    // smallest margin: the proof needed hardly any halving.
    let samples = config.validation_samples;
    assert!(
        r.checked_instants >= samples + 2 && r.checked_instants <= 2 * samples + 64,
        "{} instants",
        r.checked_instants
    );
}

/// Measured: the dense grid finds the same smallest clearance (a gap of 0); 1 µrad of headroom.
const CLEARANCE_TOL: f64 = 1e-6;

#[test]
fn stability_margin_is_4_63_cm_and_holds_within_1_mm() {
    let plan = paper_plan();
    let r = plan.report();
    assert_relative_eq!(r.static_margin * 100.0, 4.63, epsilon = 0.005);
    assert!(r.min_margin <= r.static_margin + 1e-12);
    assert!(r.static_margin - r.min_margin < 1e-3, "{r:?}");
}

#[test]
fn follower_foothold_is_on_the_ground_reachable_and_in_limits() {
    let plan = paper_plan();
    let foothold = plan.footholds()[0].expect("leg 1 is a follower");
    assert!(plan.ground().height_of(&foothold).abs() < 1e-12);
    let robot = plan.robot();
    let (_, to) = plan.attitudes();
    let q = robot.legs()[0]
        .inverse(&(to.matrix().transpose() * foothold - robot.legs()[0].mount()))
        .expect("reachable at E_a");
    assert!(robot.legs()[0].limit_clearance(&q) > 0.0);
    // The whole swing stays inside the limits, checked at 10 kHz.
    let n = (plan.period() * 10_000.0) as usize;
    for k in 0..=n {
        let t = plan.period() * k as f64 / n as f64;
        let s = plan.sample(t).expect("every instant maps");
        assert!(robot.legs()[0].limit_clearance(&s.legs[0].joints) >= 0.0);
    }
    // It starts on the measured foot and lands on the foothold, at rest at both ends.
    let f0 = plan.follower_foot(0, 0.0).expect("follower");
    let f1 = plan.follower_foot(0, plan.period()).expect("follower");
    assert_relative_eq!(f0.position, plan.stance().feet[0], epsilon = 1e-15);
    assert_relative_eq!(f1.position, foothold, epsilon = 1e-15);
    assert_eq!(f0.velocity, Vector3::zeros());
    assert_eq!(f1.acceleration, Vector3::zeros());
}

#[test]
fn the_shortest_period_is_tight() {
    let config = PlannerConfig::<f64, 6> {
        period: PeriodChoice::Shortest,
        ..PlannerConfig::paper()
    };
    let req = PlanRequest::paper_section5();
    let plan = PosturePlanner::new(config).plan(&req).expect("plans");
    let t_min = plan.period();
    assert_relative_eq!(t_min, plan.report().shortest_period, epsilon = 1e-12);
    // Some joint runs at its limit, within the tolerance the rate proof is allowed; every
    // joint's rate is proven under its limit.
    let r = plan.report();
    let worst = (0..6)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| r.peak_rates[i][j] / r.rate_limits[i][j])
        .fold(0.0, f64::max);
    let tolerance = hexapose::planner::RATE_PROOF_TOLERANCE;
    assert!(
        worst > 1.0 - 1.1 * tolerance && worst <= 1.0 + 1e-6,
        "{worst}"
    );
    for i in 0..6 {
        for j in 0..3 {
            assert!(
                r.rate_bounds[i][j] >= r.peak_rates[i][j],
                "leg {} joint {j}",
                i + 1
            );
            assert!(
                r.rate_bounds[i][j] <= r.rate_limits[i][j] * (1.0 + 1e-12),
                "leg {} joint {j}",
                i + 1
            );
        }
    }
    // 1% shorter breaks a rate limit, and the refusal says where and when.
    let tight = PlannerConfig {
        period: PeriodChoice::Fixed(0.99 * t_min),
        ..PlannerConfig::paper()
    };
    match PosturePlanner::new(tight).plan(&req) {
        Err(Error::JointLimit {
            leg: Some(_),
            kind: LimitKind::Rate,
            value,
            bound,
            time: Some(t),
            ..
        }) => {
            assert!(value > bound);
            assert!((0.0..=0.99 * t_min).contains(&t));
        }
        other => panic!("expected a rate refusal, got {other:?}"),
    }
}

#[test]
fn a_fixed_profile_faster_than_the_servos_is_refused() {
    let mut robot = hexapose::paper_prototype::<f64>();
    let mut specs = robot.specs();
    for s in &mut specs {
        s.limits.femur.max_rate = 10f64.to_radians();
    }
    robot = hexapose::Robot::new(specs).expect("valid");
    let config = PlannerConfig::new(robot);
    match PosturePlanner::new(config).plan(&PlanRequest::paper_section5()) {
        Err(Error::JointLimit {
            joint: Joint::Femur,
            kind: LimitKind::Rate,
            ..
        }) => {}
        other => panic!("expected a femur rate refusal, got {other:?}"),
    }
}

#[test]
fn refusals_are_typed() {
    let req = PlanRequest::<f64, 6>::paper_section5();
    let planner = HexapodPlanner::paper();
    // Fewer than three support legs.
    let mut r = req;
    r.grounded = [true, true, true, false, false, false];
    assert!(matches!(
        planner.plan(&r),
        Err(Error::TooFewSupportLegs {
            count: 2,
            required: 3,
            ..
        })
    ));
    // A target no leg can follow.
    let mut r = req;
    r.to = Attitude::from_degrees([0.0, 80.0, 0.0]);
    assert!(matches!(
        planner.plan(&r),
        Err(Error::TooFewSupportLegs { .. })
    ));
    // The margin below the threshold.
    let strict = PlannerConfig {
        stability_threshold: 0.05,
        ..PlannerConfig::paper()
    };
    assert!(matches!(
        PosturePlanner::new(strict).plan(&req),
        Err(Error::Unstable { threshold, .. }) if threshold == 0.05
    ));
    // No reachable foothold: the given ground is far below the robot (accepted only with a
    // tolerance that lets the plane miss the grounded feet by that much, 0.31 m, within the
    // robot's reach of 0.36 m).
    let deep = PlannerConfig {
        ground: Ground::Given(Plane::horizontal(-0.4)),
        ground_tolerance: 0.35,
        ..PlannerConfig::paper()
    };
    assert!(matches!(
        PosturePlanner::new(deep).plan(&req),
        Err(Error::NoFoothold { leg: 1 })
    ));
    // A given ground 5 cm below the grounded feet, or 20 cm above them, disagrees with them:
    // refused, naming the first grounded leg and how far its foot is from the plane.
    let feet = hexapose::Stance::measure(
        &hexapose::paper_prototype(),
        &req.joints,
        req.grounded,
        &hexapose::BodyPose::from_attitude(req.from),
    )
    .expect("finite")
    .feet;
    for offset in [-0.05, 0.20] {
        let z = feet[0].z + offset;
        let given = PlannerConfig {
            ground: Ground::Given(Plane::horizontal(z)),
            ..PlannerConfig::paper()
        };
        match PosturePlanner::new(given).plan(&req) {
            Err(Error::OffGround {
                leg: 1,
                distance,
                tolerance,
            }) => {
                assert!((distance + offset).abs() < 1e-12, "{distance} for {offset}");
                assert_eq!(tolerance, 0.01);
            }
            other => panic!("offset {offset}: {other:?}"),
        }
    }
    // Non-finite input.
    let mut r = req;
    r.joints[2].y = f64::NAN;
    assert!(matches!(
        planner.plan(&r),
        Err(Error::NonFinite { leg: Some(3), .. })
    ));
    let mut r = req;
    r.to.roll = f64::INFINITY;
    assert!(matches!(planner.plan(&r), Err(Error::NonFinite { .. })));
    // A leg in the air holding an out-of-limit pose.
    let mut r = req;
    r.joints[3].z = 0.5;
    assert!(matches!(
        planner.plan(&r),
        Err(Error::JointLimit {
            leg: Some(4),
            joint: Joint::Tibia,
            ..
        })
    ));
    // Invalid configuration values.
    for bad in [
        PlannerConfig {
            gravity: 0.0,
            ..PlannerConfig::paper()
        },
        PlannerConfig {
            swing_height: f64::NAN,
            ..PlannerConfig::paper()
        },
        PlannerConfig {
            period: PeriodChoice::Fixed(-1.0),
            ..PlannerConfig::paper()
        },
        PlannerConfig {
            path_samples: 2,
            ..PlannerConfig::paper()
        },
        // Past the documented ranges, which bound how long planning can take.
        PlannerConfig {
            path_samples: 4097,
            ..PlannerConfig::paper()
        },
        PlannerConfig {
            validation_samples: 100_001,
            ..PlannerConfig::paper()
        },
    ] {
        assert!(matches!(
            PosturePlanner::new(bad).plan(&req),
            Err(Error::InvalidParameter { .. })
        ));
    }
}

#[test]
fn sampling_is_clamped_and_nan_is_refused() {
    let plan = paper_plan();
    let before = plan.sample(-1.0).expect("clamped");
    let start = plan.sample(0.0).expect("start");
    assert_eq!(before, start);
    assert!(plan.sample(f64::NAN).is_err());
    // The iterator runs from 0 to T inclusive.
    let times: Vec<f64> = plan
        .samples(10.0)
        .expect("a positive rate")
        .map(|s| s.expect("valid").time)
        .collect();
    assert_eq!(times.first(), Some(&0.0));
    assert_eq!(times.last(), Some(&plan.period()));
    assert_eq!(times.len(), 21);
}

#[cfg(feature = "serde")]
#[test]
fn the_plan_serialises() {
    let plan = paper_plan();
    let json = serde_json::to_string(&plan).expect("serialise");
    let back: hexapose::PosturePlan<f64, 6, hexapose::profile::AnyProfile<f64>> =
        serde_json::from_str(&json).expect("deserialise");
    assert_eq!(back.period(), plan.period());
    assert_eq!(back.sample(1.0).expect("s"), plan.sample(1.0).expect("s"));
}

#[test]
fn f32_plans_the_same_maneuver() {
    let plan = HexapodPlanner::<f32>::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("plans in f32");
    let plan64 = paper_plan();
    assert_eq!(plan.roles(), plan64.roles());
    assert!((plan.period() as f64 - plan64.period()).abs() < 1e-5);
    assert!((plan.report().static_margin as f64 - plan64.report().static_margin).abs() < 1e-5);
    let (a, b) = (
        plan.sample(plan.period()).expect("s"),
        plan64.sample(plan64.period()).expect("s"),
    );
    for i in [1, 2, 5] {
        let d = (a.legs[i].joints.map(f64::from) - b.legs[i].joints).amax();
        assert!(d < 1e-4, "leg {}: {d}", i + 1);
    }
}

#[test]
fn an_offset_load_moves_the_margin_with_the_attitude() {
    // docs/model.md#stability-margin: with the CoM off the rotation centre, c moves with the attitude and the static
    // margin changes along the path.
    let mut mass = hexapose::MassProperties::paper_default();
    mass.com_offset = Vector3::new(0.0, 0.0, 0.04); // a load 4 cm above the rotation centre
    let config = PlannerConfig::<f64, 6> {
        mass,
        ..PlannerConfig::paper()
    };
    let plan = PosturePlanner::new(config)
        .plan(&PlanRequest::paper_section5())
        .expect("plans");
    let centred = paper_plan();
    let (start, end) = (
        plan.sample(0.0).expect("s"),
        plan.sample(plan.period()).expect("s"),
    );
    let (c0, c1) = (
        centred.sample(0.0).expect("s"),
        centred.sample(centred.period()).expect("s"),
    );
    // Centred: the same static margin at both ends. Offset: it differs between the attitudes.
    assert!((c0.margin - c1.margin).abs() < 1e-9);
    assert!(
        (start.margin - end.margin).abs() > 1e-3,
        "{} {}",
        start.margin,
        end.margin
    );
    assert!((start.margin - c0.margin).abs() > 1e-4);
}

/// The plan's time law is the one every user of the plan reads: its samples, its trajectory and
/// the controller's path all agree.
#[test]
fn the_plan_owns_one_time_law() {
    use hexapose::control::{ControllerConfig, PostureController};
    let plan = paper_plan();
    let law = plan.trajectory();
    assert_eq!(law.duration(), plan.period());
    assert_eq!((law.start(), law.target()), plan.attitudes());
    assert_eq!(law.profile().inner(), plan.profile());
    for i in 0..=40 {
        let t = plan.period() * i as f64 / 40.0;
        let s = plan.sample(t).unwrap();
        let p = plan.path_at(t);
        assert_eq!(s.s, p.path.position);
        assert_eq!(s.attitude, p.attitude);
        assert_eq!(s.attitude_rates, p.rate);
        assert_eq!(s.attitude_accelerations, p.acceleration);
    }
    // The controller's path is the plan's, on its own clock (here starting at 10 s), with a
    // perfect IMU that reads the planned attitude.
    struct Perfect {
        attitude: Attitude<f64>,
        time: hexapose::Instant,
    }
    impl hexapose::hal::ErrorType for Perfect {
        type Error = hexapose::DriverFault;
    }
    impl hexapose::hal::JointActuators<f64, 6> for Perfect {
        fn write_joints(
            &mut self,
            _: &[hexapose::LegMotion<f64>; 6],
        ) -> Result<(), hexapose::DriverFault> {
            Ok(())
        }
    }
    impl hexapose::hal::AttitudeSensor<f64> for Perfect {
        fn read_attitude(
            &mut self,
        ) -> Result<hexapose::hal::ImuReading<f64>, hexapose::DriverFault> {
            Ok(hexapose::hal::ImuReading {
                attitude: self.attitude,
                angular_velocity: Vector3::zeros(),
                time: self.time,
            })
        }
    }
    let mut ctl = PostureController::new(plan, ControllerConfig::default()).unwrap();
    let start = hexapose::Instant::from_secs(10);
    for i in 0..50 {
        let since = std::time::Duration::from_millis(50 * i);
        let now = start.checked_add(since).unwrap();
        let want = plan.path_at(since.as_secs_f64());
        let mut hw = Perfect {
            attitude: want.attitude,
            time: now,
        };
        let rep = ctl.step(now, &mut hw).unwrap();
        assert_eq!(rep.plan_time, since.as_secs_f64());
        assert_eq!(rep.path, want.path);
        assert_eq!(rep.target, want.attitude);
        assert_eq!(rep.target_rates, want.rate);
    }
}

/// Rate limits no joint has are refused by `shortest_period_with_rate_limits`, each with its
/// joint, value, unit and range: a NaN limit was skipped (`max` ignores NaN) and the answer
/// came from the other two joints, a negative one was skipped the same way, a zero one gave an
/// infinite period, and 300 (°/s typed as rad/s) a period 57 times too short.
#[test]
fn rate_limits_no_joint_has_are_refused_by_the_shortest_period_question() {
    let plan = HexapodPlanner::<f64>::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("the Section 5 maneuver plans");
    let ve = PAPER_TABLE2_RATE_LIMITS_DEG_S.map(f64::to_radians);
    let good = plan
        .shortest_period_with_rate_limits(ve)
        .expect("Table 2's V_e");
    for (j, name) in ["coxa rate limit", "femur rate limit", "tibia rate limit"]
        .into_iter()
        .enumerate()
    {
        for bad in [f64::NAN, f64::INFINITY, 0.0, -0.2, 5e-324, 300.0] {
            let mut limits = ve;
            limits[j] = bad;
            match plan.shortest_period_with_rate_limits(limits) {
                Err(e @ Error::OutOfRange { name: n, unit, .. }) => {
                    assert_eq!((n, unit), (name, "rad/s"), "{e}");
                    let text = e.to_string();
                    assert!(text.contains("0.001 to 100 rad/s"), "{text}");
                    assert!(text.len() < 300, "{text}");
                }
                other => panic!("{name} = {bad}: {other:?} (V_e gives {good})"),
            }
        }
    }
}
