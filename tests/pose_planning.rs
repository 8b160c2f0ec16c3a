#![cfg(feature = "sim")]

//! Plans of the whole body pose: the body origin c(s) = c_f + Δc·s moves on the same path
//! parameter as the attitude E(s). Support feet stay fixed in the world, joint rates are the
//! derivatives of the joint angles, the translation reaches the judgement, the air legs' ground
//! check, the stability margin, the controller and plan files.

use hexapose::control::{ControllerConfig, Phase, PostureController};
use hexapose::profile::AnyProfile;
use hexapose::sim::{SimConfig, SimRobot};
use hexapose::{
    corner_hexapod, paper_prototype, Attitude, BodyPose, Error, Hexapod, LegRole, PeriodChoice,
    PlanRequest, PlannerConfig, PosturePlan, PosturePlanner,
};
use nalgebra::Vector3;
use proptest::prelude::*;

type Plan = PosturePlan<f64, 6, AnyProfile<f64>>;

/// Standing on all six legs, every leg at (0°, 17°, −92°).
fn standing(to: Attitude<f64>, translation: Vector3<f64>) -> PlanRequest<f64, 6> {
    PlanRequest::attitude(
        [Vector3::new(0.0, 0.3, -1.6); 6],
        [true; 6],
        Attitude::zero(),
        to,
    )
    .translated(translation)
}

fn plan(
    robot: Hexapod<f64>,
    profile: AnyProfile<f64>,
    req: &PlanRequest<f64, 6>,
) -> Result<Plan, Error> {
    PosturePlanner::new(PlannerConfig {
        profile,
        period: PeriodChoice::Natural,
        ..PlannerConfig::new(robot)
    })
    .plan(req)
}

fn cm(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z) / 100.0
}

/// The checks every sample of a 6-DoF plan passes, computed here from the request, not from
/// the plan's own path: the body pose at s is (c_f + Δc·s, E_f + ΔE·s); each support leg's
/// joints are the inverse kinematics of its fixed foot taken into its heel frame at that pose,
/// `Rᵀ(F − c) − mount`; every joint rate is the derivative of its angle.
fn check_plan(
    plan: &Plan,
    req: &PlanRequest<f64, 6>,
    instants: usize,
) -> Result<(), TestCaseError> {
    let robot = plan.robot();
    let delta_c = req.to_position - req.from_position;
    let delta_e = req.target().to_vector() - req.from.to_vector();
    let period = plan.period();
    let feet = plan.stance().feet;
    for k in 0..=instants {
        let t = period * k as f64 / instants as f64;
        let x = plan.sample(t).expect("a validated plan maps everywhere");
        let c = req.from_position + delta_c * x.s;
        let e = Attitude::from_vector(&(req.from.to_vector() + delta_e * x.s));
        prop_assert!(
            (x.position - c).abs().max() < 1e-15,
            "position off the path at t = {t}"
        );
        prop_assert!(
            (x.attitude.to_vector() - e.to_vector()).abs().max() < 1e-14,
            "attitude off the path at t = {t}"
        );
        let rt = e.matrix().transpose();
        for (i, leg) in robot.legs().iter().enumerate() {
            if plan.roles()[i] != LegRole::Support {
                continue;
            }
            let heel = rt * (feet[i] - c) - leg.mount();
            let q = leg
                .solve_on(&heel, &plan.branches()[i])
                .expect("in reach")
                .joints;
            prop_assert!(
                (q - x.legs[i].joints).abs().max() < 1e-9,
                "leg {} at t = {t}: {:?} against the fixed foot's {:?}",
                i + 1,
                x.legs[i].joints,
                q
            );
            // The foot the sampled joints put in the world is the fixed one.
            let pose = BodyPose {
                position: x.position,
                attitude: x.attitude,
            };
            let world = robot.feet_in_world(&x.legs.map(|m| m.joints), &pose)[i];
            prop_assert!(
                (world - feet[i]).norm() < 1e-9,
                "leg {} foot moved at t = {t}",
                i + 1
            );
        }
        // Joint rates against central differences of the angles (inside the plan, where the
        // profile is smooth enough for a difference of 1e-6 of the period).
        if k > 0 && k < instants {
            let h = period * 1e-6;
            let (a, b) = (plan.sample(t - h).unwrap(), plan.sample(t + h).unwrap());
            for i in 0..6 {
                if plan.roles()[i] == LegRole::Air {
                    continue;
                }
                let numeric = (b.legs[i].joints - a.legs[i].joints) / (2.0 * h);
                let scale = 1.0 + x.legs[i].rates.abs().max();
                prop_assert!(
                    (numeric - x.legs[i].rates).abs().max() < 1e-4 * scale,
                    "leg {} rates at t = {t}: {:?} against {:?}",
                    i + 1,
                    x.legs[i].rates,
                    numeric
                );
            }
            let velocity = (b.position - a.position) / (2.0 * h);
            prop_assert!((velocity - x.velocity).abs().max() < 1e-6 * (1.0 + x.velocity.norm()));
        }
    }
    Ok(())
}

proptest! {
    // 128 cases, or a tenth of PROPTEST_CASES (scripts/proptest-volume.sh).
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).map(|n: u32| n / 10).unwrap_or(128).max(32)
    ))]

    #[test]
    fn support_feet_stay_fixed_while_the_whole_pose_changes(
        corner in any::<bool>(),
        method in 0usize..3,
        to in prop::array::uniform3(-6.0f64..6.0),
        shift in prop::array::uniform3(-2.5f64..2.5),
        from_world in prop::array::uniform3(-50.0f64..50.0),
    ) {
        let robot = if corner { corner_hexapod() } else { paper_prototype() };
        let profile = match method {
            0 => AnyProfile::paper(),
            1 => AnyProfile::trapezoidal(2.0).unwrap(),
            _ => AnyProfile::jerk_limited(1.0, 4.0, 20.0).unwrap(),
        };
        let mut req = standing(Attitude::from_degrees(to), Vector3::zeros());
        // Anywhere in the world: only the body's motion relative to its feet matters.
        req.from_position = cm(from_world[0], from_world[1], from_world[2]);
        req = req.translated(cm(shift[0], shift[1], shift[2]));
        match plan(robot, profile, &req) {
            Ok(p) => check_plan(&p, &req, 40)?,
            Err(Error::TooFewSupportLegs { .. } | Error::NoFoothold { .. } | Error::Unstable { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected refusal: {e}"),
        }
    }
}

/// The random search above must reach plans, not only refusals.
#[test]
fn ordinary_pose_changes_plan_and_pass_the_checks() {
    let cases = [
        (Attitude::zero(), cm(0.0, 0.0, 2.0)),
        (Attitude::zero(), cm(0.0, 0.0, -2.0)),
        (Attitude::zero(), cm(1.5, -1.0, 0.0)),
        (Attitude::from_degrees([3.0, -4.0, 2.0]), cm(-1.0, 1.0, 1.5)),
    ];
    for (to, shift) in cases {
        let req = standing(to, shift);
        let p = plan(paper_prototype(), AnyProfile::paper(), &req)
            .unwrap_or_else(|e| panic!("{shift:?}: {e}"));
        assert_eq!(p.roles(), &[LegRole::Support; 6], "{shift:?}");
        check_plan(&p, &req, 200).unwrap();
        let end = p.sample(p.period()).unwrap();
        assert_eq!(end.position, req.to_position);
        assert_eq!(end.velocity, Vector3::zeros());
    }
}

/// Lowering and raising the body by a few centimetres on the paper robot standing on all six
/// legs: the support legs' joints follow the fixed feet (checked against their inverse
/// kinematics at the translated pose), and the lower the body, the more each knee bends.
#[test]
fn the_body_lowered_and_raised_on_the_paper_robot() {
    let mut knees = Vec::new();
    for dz in [-2.0, -1.0, 1.0, 2.0] {
        let req = standing(Attitude::zero(), cm(0.0, 0.0, dz));
        let p = plan(paper_prototype(), AnyProfile::paper(), &req)
            .unwrap_or_else(|e| panic!("dz = {dz} cm: {e}"));
        assert_eq!(p.roles(), &[LegRole::Support; 6]);
        check_plan(&p, &req, 100).unwrap();
        knees.push(p.sample(p.period()).unwrap().legs[1].joints.z);
    }
    // Leg 2's knee θ3 (negative): more bent, more negative, the lower the body.
    assert!(knees.windows(2).all(|w| w[0] < w[1]), "{knees:?}");
}

/// Found while building this: the Section 5 maneuver with the body lowered by 1 cm brings the
/// raised leg 4 down to the ground at s ≈ 0.84. It is refused, naming the leg.
#[test]
fn lowering_the_body_onto_a_raised_foot_is_refused() {
    let req = PlanRequest::<f64, 6>::paper_section5().translated(cm(0.0, 0.0, -1.0));
    match PosturePlanner::new(PlannerConfig::paper()).plan(&req) {
        Err(Error::GroundContact { leg, at_s, .. }) => {
            assert_eq!(leg, 4);
            assert!(at_s > 0.5 && at_s < 1.0, "{at_s}");
        }
        other => panic!("expected leg 4's ground contact, got {other:?}"),
    }
    // Without the translation the same attitude change keeps it in the air.
    assert!(PosturePlanner::new(PlannerConfig::paper())
        .plan(&PlanRequest::<f64, 6>::paper_section5())
        .is_ok());
}

/// The same body motion anywhere in the world: a world offset moves the feet and the body
/// together, so the joints, roles and period are the same to rounding.
#[test]
fn a_world_offset_changes_nothing_but_the_positions() {
    let req = PlanRequest::<f64, 6>::paper_section5().translated(cm(0.5, -0.5, 1.0));
    let offset = Vector3::new(3.0, -2.0, 0.7);
    let mut moved = req;
    moved.from_position += offset;
    moved.to_position += offset;
    let planner = PosturePlanner::new(PlannerConfig::paper());
    let (a, b) = (planner.plan(&req).unwrap(), planner.plan(&moved).unwrap());
    assert_eq!(a.roles(), b.roles());
    assert!((a.period() - b.period()).abs() < 1e-9);
    for k in 0..=50 {
        let t = a.period() * k as f64 / 50.0;
        let (x, y) = (a.sample(t).unwrap(), b.sample(t).unwrap());
        assert!((y.position - x.position - offset).norm() < 1e-12);
        for i in 0..6 {
            assert!(
                (x.legs[i].joints - y.legs[i].joints).abs().max() < 1e-9,
                "leg {}",
                i + 1
            );
        }
        assert!((x.margin - y.margin).abs() < 1e-9);
    }
}

/// The translation is judged: a body moved so far forward that the rear legs cannot reach
/// their feet makes them followers (or the plan is refused), where the same attitude alone
/// keeps all six.
#[test]
fn the_judgement_sees_the_translation() {
    let robot = paper_prototype();
    let alone = plan(
        robot,
        AnyProfile::paper(),
        &standing(Attitude::zero(), Vector3::zeros()),
    )
    .unwrap();
    assert_eq!(alone.roles(), &[LegRole::Support; 6]);
    let far = standing(Attitude::zero(), cm(0.0, 0.0, 8.0));
    match plan(robot, AnyProfile::paper(), &far) {
        Ok(p) => assert!(p.roles().contains(&LegRole::Follower), "{:?}", p.roles()),
        Err(Error::TooFewSupportLegs { blocked, .. }) => {
            assert!(blocked.iter().count() + blocked.more() >= 4, "{blocked:?}");
            // Found along the way up, not only at its end.
            assert!(blocked.iter().all(|b| b.at_s < 1.0), "{blocked:?}");
        }
        Err(e) => panic!("unexpected refusal {e}"),
    }
}

/// The margin follows the moving centre of mass: on level ground at rest the centre of pressure
/// is the CoM's projection, so moving the body sideways by 2 cm changes the margin at the end by
/// up to 2 cm, and moving toward the polygon's edge lowers it.
#[test]
fn the_margin_moves_with_the_body() {
    let robot = paper_prototype();
    let p = plan(
        robot,
        AnyProfile::paper(),
        &standing(Attitude::zero(), cm(0.0, 2.0, 0.0)),
    )
    .unwrap();
    let start = p.report().static_margin;
    let end = p.sample(p.period()).unwrap().margin;
    assert!(end < start - 0.005, "start {start} end {end}");
    assert!(start - end <= 0.02 + 1e-12, "start {start} end {end}");
    assert!(p.report().min_margin <= end + 1e-12);
}

/// The shortest period counts the translation's joint rates: a pure translation plans a
/// positive shortest period, and twice the translation needs a longer one (the rate limits'
/// shortest period; the plan's own may be longer, see the next test).
#[test]
fn the_shortest_period_counts_the_translation() {
    let shortest = |dz: f64| {
        PosturePlanner::new(PlannerConfig {
            profile: AnyProfile::paper(),
            period: PeriodChoice::Shortest,
            ..PlannerConfig::new(paper_prototype())
        })
        .plan(&standing(Attitude::zero(), cm(0.0, 0.0, dz)))
        .unwrap()
    };
    let (one, two) = (shortest(1.0), shortest(2.0));
    let (t1, t2) = (one.report().shortest_period, two.report().shortest_period);
    assert!(t1 > 0.0);
    assert!(t2 > t1 * 1.5, "{t1} {t2}");
    assert!(one.period() >= t1 && two.period() >= t2);
    // The proven rate bounds hold the sampled peaks.
    for p in [&one, &two] {
        for i in 0..6 {
            for j in 0..3 {
                let r = p.report();
                assert!(r.peak_rates[i][j] <= r.rate_bounds[i][j] * (1.0 + 1e-9));
                assert!(r.rate_bounds[i][j] <= r.rate_limits[i][j] * (1.0 + 1e-6));
            }
        }
    }
}

/// The controller runs a translation: on the ideal simulator in open loop, the fitted body
/// origin ends where the plan does, to 1e-9 m.
#[test]
fn the_controller_carries_the_translation_to_the_robot() {
    let req = standing(Attitude::from_degrees([2.0, 3.0, -2.0]), cm(1.0, -1.0, 1.5));
    let p = plan(paper_prototype(), AnyProfile::paper(), &req).unwrap();
    let mut sim = SimRobot::from_plan(&p, SimConfig::ideal()).unwrap();
    let mut ctl = PostureController::new(p, ControllerConfig::open_loop()).unwrap();
    let rate = 200.0;
    let steps = ((p.period() + 0.05) * rate).ceil() as usize;
    for k in 0..=steps {
        sim.advance_to(k as f64 / rate).unwrap();
        ctl.step(sim.now(), &mut sim).unwrap();
    }
    assert_eq!(ctl.phase(), Phase::Finished);
    let fitted = sim.fitted_position();
    assert!((fitted - req.to_position).norm() < 1e-9, "{fitted:?}");
}

/// Plan files carry the positions, and a request without them reads as an attitude-only one.
#[test]
fn plan_files_carry_the_positions() {
    let req = PlanRequest::<f64, 6>::paper_section5().translated(cm(0.0, 0.5, 1.0));
    let p = PosturePlanner::new(PlannerConfig::paper())
        .plan(&req)
        .unwrap();
    let json = serde_json::to_string(&p).unwrap();
    let back: Plan = serde_json::from_str(&json).unwrap();
    assert_eq!(back, p);
    assert_eq!(back.request().to_position, req.to_position);
    // An attitude-only request writes no positions, and one without them reads as zero.
    let plain = serde_json::to_string(&PlanRequest::<f64, 6>::paper_section5()).unwrap();
    assert!(!plain.contains("position"), "{plain}");
    let read: PlanRequest<f64, 6> = serde_json::from_str(&plain).unwrap();
    assert_eq!(read.to_position, Vector3::zeros());
}

#[test]
fn positions_out_of_range_are_refused_in_metres() {
    let planner = PosturePlanner::new(PlannerConfig::paper());
    let mut req = PlanRequest::<f64, 6>::paper_section5();
    req.to_position.z = f64::NAN;
    assert!(matches!(
        planner.plan(&req),
        Err(Error::NonFinite {
            what: "target position",
            ..
        })
    ));
    req.to_position.z = 150.0;
    let err = planner.plan(&req).unwrap_err();
    assert!(
        matches!(
            err,
            Error::OutOfRange {
                name: "target z",
                unit: "m",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("millimetres"), "{err}");
}

/// f32 plans move the body too, and agree with f64 to f32's rounding.
#[test]
fn f32_plans_carry_the_translation() {
    let shift = Vector3::new(0.005, -0.004, 0.01);
    let r64 = PlanRequest::<f64, 6>::paper_section5().translated(shift);
    let r32 = PlanRequest::<f32, 6>::paper_section5().translated(shift.map(|x| x as f32));
    let p64 = PosturePlanner::new(PlannerConfig::paper())
        .plan(&r64)
        .unwrap();
    let p32 = PosturePlanner::new(PlannerConfig::<f32, 6>::paper())
        .plan(&r32)
        .unwrap();
    assert_eq!(p64.roles(), p32.roles());
    for k in 0..=20 {
        let t = p64.period() * k as f64 / 20.0;
        let (a, b) = (p64.sample(t).unwrap(), p32.sample(t as f32).unwrap());
        assert!((a.position - b.position.map(f64::from)).norm() < 1e-6);
        for i in 0..6 {
            let d = a.legs[i].joints - b.legs[i].joints.map(f64::from);
            assert!(d.abs().max() < 2e-3, "leg {} at t = {t}: {d:?}", i + 1);
        }
    }
}

/// Found when the margin became proven: the rate limits let a 1 cm lift take 38 ms, but then
/// the body decelerates at several g near the top, so the feet would be pulled off the ground.
/// Sampling the margin passed it (a vertical force's pressure centre stays under the CoM
/// whatever its sign). Now a period that fast is refused, and the shortest period is lengthened
/// until the feet press on the ground throughout.
#[test]
fn a_lift_faster_than_gravity_is_refused_and_the_shortest_period_lengthened() {
    let config = |period| PlannerConfig {
        profile: AnyProfile::paper(),
        period,
        ..PlannerConfig::new(paper_prototype())
    };
    let lift = standing(Attitude::zero(), cm(0.0, 0.0, 1.0));
    let fast = PosturePlanner::new(config(PeriodChoice::Fixed(0.04))).plan(&lift);
    match fast {
        Err(Error::LiftOff { time, normal_force }) => {
            assert!(time > 0.02 && time < 0.04, "{time}");
            assert!(normal_force <= 0.0, "{normal_force}");
        }
        other => panic!("a 40 ms lift planned: {other:?}"),
    }
    let plan = PosturePlanner::new(config(PeriodChoice::Shortest))
        .plan(&lift)
        .expect("the shortest lift");
    let rates_allow = plan.report().shortest_period;
    assert!(
        plan.period() > 2.0 * rates_allow,
        "{} {rates_allow}",
        plan.period()
    );
    // No turn, so the CoM accelerates with the body origin: never downwards at g or more.
    let n = 2000;
    let lowest = (0..=n)
        .map(|k| plan.sample(plan.period() * k as f64 / n as f64).unwrap())
        .map(|s| s.linear_acceleration.z)
        .fold(f64::INFINITY, f64::min);
    assert!(lowest > -9.81 && lowest < -5.0, "{lowest}");
    let r = plan.report();
    assert!(r.min_margin_bound >= 0.01 && r.min_margin_bound <= r.min_margin);
}
