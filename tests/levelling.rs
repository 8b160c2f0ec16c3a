//! Targets from what the robot measures: levelling the body on a slope, laying it parallel to
//! the ground, and shifting it so that a leg can lift.

use hexapose::nalgebra::Vector3;
use hexapose::stability::{pressure_centre, BodyMotion, SupportPolygon};
use hexapose::{
    corner_hexapod, paper_prototype, Attitude, BodyPose, Error, Hexapod, LegRole, PlanRequest,
    Plane, PlannerConfig, PosturePlanner, Stance,
};

/// A small deterministic generator (xorshift), so the search is the same on every run.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// The robot standing on a slope with its body parallel to it: every leg at the standing pose,
/// the body tilted as the slope is (the IMU reads that tilt), the feet on the slope.
fn on_slope(yaw_deg: f64, pitch_deg: f64, roll_deg: f64) -> PlanRequest<f64, 6> {
    let tilt = Attitude::from_degrees([yaw_deg, pitch_deg, roll_deg]);
    PlanRequest::attitude([Vector3::new(0.0, 0.3, -1.6); 6], [true; 6], tilt, tilt)
}

fn feet_fixed(
    robot: &Hexapod<f64>,
    plan: &hexapose::PosturePlan<f64, 6, hexapose::AnyProfile<f64>>,
) {
    let feet = plan.stance().feet;
    for k in 0..=40 {
        let t = plan.period() * k as f64 / 40.0;
        let x = plan.sample(t).unwrap();
        let pose = BodyPose {
            position: x.position,
            attitude: x.attitude,
        };
        let world = robot.feet_in_world(&x.legs.map(|m| m.joints), &pose);
        for i in 0..6 {
            if plan.roles()[i] == LegRole::Support {
                assert!(
                    (world[i] - feet[i]).norm() < 1e-9,
                    "leg {} moved at t = {t}",
                    i + 1
                );
            }
        }
    }
}

#[test]
fn levelling_on_random_slopes_ends_horizontal_at_the_height_asked() {
    let mut rng = Rng(0x5eed_1e7e1);
    let mut planned = 0;
    let trials = 40;
    for _ in 0..trials {
        let robot = if rng.uniform(0.0, 1.0) < 0.5 {
            paper_prototype()
        } else {
            corner_hexapod()
        };
        let slope = rng.uniform(0.0, 15.0);
        let dir = rng.uniform(0.0, std::f64::consts::TAU);
        let req = on_slope(
            rng.uniform(-180.0, 180.0),
            slope * dir.cos(),
            slope * dir.sin(),
        );
        let height = rng.uniform(0.08, 0.11);
        let target = req.level(&robot, height).unwrap();
        assert_eq!((target.to.pitch, target.to.roll), (0.0, 0.0));
        assert_eq!(target.to.yaw, req.from.yaw);
        let plan = match PosturePlanner::new(PlannerConfig::new(robot)).plan(&target) {
            Ok(p) => p,
            // A steep slope can take a leg past its limits on the way: a typed refusal.
            Err(
                Error::TooFewSupportLegs { .. } | Error::NoFoothold { .. } | Error::Unstable { .. },
            ) => continue,
            Err(e) => panic!("slope {slope:.1}°: {e}"),
        };
        planned += 1;
        let end = plan.sample(plan.period()).unwrap();
        let up = end.attitude.matrix() * Vector3::z();
        assert!(
            (up - Vector3::z()).norm() < 1e-9,
            "body not horizontal: {up:?}"
        );
        // Height along gravity above the plane through the support feet at the start.
        let stance = Stance::measure(&robot, &req.joints, req.grounded, &req.start_pose()).unwrap();
        let ground = Plane::through_points(&stance.feet).unwrap();
        let below = ground.project_vertically(&end.position);
        assert!((end.position - below - Vector3::z() * height).norm() < 1e-9);
        // Straight above where it stood.
        assert!((end.position.xy() - req.from_position.xy()).norm() < 1e-12);
        feet_fixed(&robot, &plan);
    }
    assert!(
        planned >= trials / 2,
        "only {planned} of {trials} slopes levelled"
    );
}

#[test]
fn the_body_lies_parallel_to_the_ground_at_the_height_asked() {
    let robot = paper_prototype();
    // The body level on a 6° slope: the feet are on the slope, the body is not parallel to it.
    let slope = Attitude::from_degrees([20.0, 6.0, -3.0]);
    let stand = on_slope(20.0, 6.0, -3.0);
    let stance =
        Stance::measure(&robot, &stand.joints, stand.grounded, &stand.start_pose()).unwrap();
    let level = Attitude::from_degrees([20.0, 0.0, 0.0]);
    let joints: Vec<Vector3<f64>> = (0..6)
        .map(|i| {
            let leg = &robot.legs()[i];
            let heel = level.matrix().transpose() * stance.feet[i] - leg.mount();
            leg.solve_on(&heel, &leg.branch(&stand.joints[i]))
                .unwrap()
                .joints
        })
        .collect();
    let req = PlanRequest::attitude(joints.try_into().unwrap(), [true; 6], level, level)
        .parallel_to_ground(&robot, 0.1)
        .unwrap();
    // The body's z axis is the slope's normal, the yaw is kept.
    let normal = slope.matrix() * Vector3::z();
    assert!((req.to.matrix() * Vector3::z() - normal).norm() < 1e-9);
    assert_eq!(req.to.yaw, level.yaw);
    let plan = PosturePlanner::new(PlannerConfig::new(robot))
        .plan(&req)
        .unwrap();
    let end = plan.sample(plan.period()).unwrap();
    let ground = Plane::through_points(&stance.feet).unwrap();
    assert!((ground.height_of(&end.position) - 0.1).abs() < 1e-9);
    feet_fixed(&robot, &plan);
}

#[test]
fn a_height_out_of_range_is_refused_in_metres() {
    let robot = paper_prototype();
    for h in [0.0, -0.1, 2.0, f64::NAN] {
        let err = on_slope(0.0, 3.0, 0.0).level(&robot, h).unwrap_err();
        assert!(
            matches!(
                err,
                Error::OutOfRange {
                    name: "body height",
                    unit: "m",
                    ..
                }
            ),
            "{h}: {err:?}"
        );
    }
}

/// The static margin without `leg` (0-based) with the body at rest at `pose`.
fn margin_without(
    config: &PlannerConfig<f64, 6>,
    req: &PlanRequest<f64, 6>,
    leg: usize,
    pose: &BodyPose<f64>,
) -> f64 {
    let stance =
        Stance::measure(&config.robot, &req.joints, req.grounded, &req.start_pose()).unwrap();
    let ground = Plane::through_points(&stance.feet).unwrap();
    let mut others = req.grounded;
    others[leg] = false;
    let polygon = SupportPolygon::new(&ground, &stance.feet, &others).unwrap();
    let motion = BodyMotion {
        position: pose.position,
        ..BodyMotion::at_rest(pose.attitude.matrix())
    };
    polygon.margin(&pressure_centre(&ground, &config.mass, &motion, config.gravity).unwrap())
}

/// The other feet's deepest point's margin, the most any shift can give.
fn deepest_without(config: &PlannerConfig<f64, 6>, req: &PlanRequest<f64, 6>, leg: usize) -> f64 {
    let stance =
        Stance::measure(&config.robot, &req.joints, req.grounded, &req.start_pose()).unwrap();
    let ground = Plane::through_points(&stance.feet).unwrap();
    let mut others = req.grounded;
    others[leg] = false;
    SupportPolygon::new(&ground, &stance.feet, &others)
        .unwrap()
        .deepest_point()
        .1
}

#[test]
fn the_shift_before_a_lift_raises_the_margin_without_that_leg() {
    let config = PlannerConfig::new(paper_prototype());
    let standing = on_slope(0.0, 0.0, 0.0);
    let mut shifted = 0;
    for leg in 0..6 {
        let before = margin_without(&config, &standing, leg, &standing.start_pose());
        let best = deepest_without(&config, &standing, leg);
        // Half way from where the margin is to the best the other feet allow.
        let want = before + 0.5 * (best - before);
        if best - before < 1e-3 {
            // Already at the other feet's deepest point (a middle leg): no shift to make.
            let req = standing
                .shift_for_lift(&config, leg, before - 1e-6)
                .unwrap();
            assert!(req.to_position.norm() < 1e-3, "leg {}", leg + 1);
            continue;
        }
        shifted += 1;
        let req = standing.shift_for_lift(&config, leg, want).unwrap();
        let plan = PosturePlanner::new(config).plan(&req).unwrap();
        let end = plan.sample(plan.period()).unwrap();
        let pose = BodyPose {
            position: end.position,
            attitude: end.attitude,
        };
        let after = margin_without(&config, &standing, leg, &pose);
        assert!(after >= want, "leg {}: {after} m after the shift", leg + 1);
        // The shift is in the ground plane and the attitude is kept.
        assert!(end.position.z.abs() < 1e-12);
        assert_eq!(end.attitude, standing.from);
    }
    // The four corner legs need a shift.
    assert_eq!(shifted, 4);
}

#[test]
fn an_impossible_lift_is_refused_with_its_reason() {
    let config = PlannerConfig::new(paper_prototype());
    let standing = on_slope(0.0, 0.0, 0.0);
    match standing.shift_for_lift(&config, 0, 0.5) {
        Err(Error::NoStableShift {
            leg: 1,
            margin,
            required,
            limited: false,
        }) => {
            assert!(margin < required);
            let text = Error::NoStableShift {
                leg: 1,
                margin,
                required,
                limited: false,
            }
            .to_string();
            assert!(
                text.contains("leg 1") && text.contains("too small"),
                "{text}"
            );
        }
        other => panic!("expected NoStableShift, got {other:?}"),
    }
    // Leg 1's best point lies past where the other legs' joints can carry the body.
    let best = deepest_without(&config, &standing, 0);
    match standing.shift_for_lift(&config, 0, best - 1e-4) {
        Err(Error::NoStableShift {
            limited: true,
            margin,
            ..
        }) => {
            assert!(margin > 0.0 && margin < best - 1e-4)
        }
        other => panic!("expected a shift stopped by the joint limits, got {other:?}"),
    }
    // A leg in the air cannot be lifted, an index past the last leg is refused.
    let mut air = standing;
    air.grounded[2] = false;
    assert!(matches!(
        air.shift_for_lift(&config, 2, 0.01),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        standing.shift_for_lift(&config, 6, 0.01),
        Err(Error::InvalidParameter { .. })
    ));
}
