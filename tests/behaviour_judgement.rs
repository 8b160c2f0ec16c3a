//! Algorithm 1 along the whole path, as behaviour: a leg whose joints are inside their limits
//! with its foot held at both ends of the path, but not somewhere between them, cannot support
//! the body and is a follower, both for `planner::roles::judge` and for the planner.

use hexapose::nalgebra::Vector3;
use hexapose::planner::roles::judge;
use hexapose::{
    paper_prototype, Attitude, AttitudePath, BodyPose, LegRole, PlanRequest, PlannerConfig,
    PosturePlanner, Robot, Stance,
};

/// The case, found by a search over stances and sweeps: all six legs down, leg 1 standing at
/// (−5°, 25°, −91.67°), the others at (0°, 11.46°, −91.67°), and the body turning from level to
/// yaw 25°, pitch 10°. Along that path leg 1's femur rises to a peak of 25.1285° at s ≈ 0.09 and
/// falls back, and its knee bends to −102.4162° at s ≈ 0.89 and comes back. Leg 1's femur may go
/// up to 25.1185° only (just under the peak) and its knee down to −102.4662° (just past the
/// bend). The other legs' heel joints turn ±45° (the paper's ±30° is too little for this
/// yaw); every other limit is the paper's.
///
/// So leg 1 is inside its limits at both ends and breaks its femur limit near s = 0.09 only.
/// Its knee's near miss at s ≈ 0.89 makes the clearance lowest there among the points a
/// search between the two ends looks at first, so a judgement that looks only at the ends
/// (even refining between them) misses the femur's peak.
fn case() -> (Robot<f64, 6>, PlanRequest<f64, 6>) {
    let mut specs = paper_prototype::<f64>().specs();
    specs[0].limits.femur.max = 25.1185f64.to_radians();
    specs[0].limits.tibia.min = (-102.4662f64).to_radians();
    for spec in &mut specs[1..] {
        spec.limits.coxa.min = (-45f64).to_radians();
        spec.limits.coxa.max = 45f64.to_radians();
    }
    let robot = Robot::new(specs).expect("valid limits");
    let mut joints = [Vector3::new(0.0, 0.2, -1.6); 6];
    joints[0] = Vector3::new((-5f64).to_radians(), 25f64.to_radians(), -1.6);
    let request = PlanRequest::attitude(
        joints,
        [true; 6],
        Attitude::zero(),
        Attitude::from_degrees([25.0, 10.0, 0.0]),
    );
    (robot, request)
}

/// Leg 1's joints with its foot held, at path parameter `s`, if it can reach and stay inside its
/// limits.
fn leg1_at(robot: &Robot<f64, 6>, req: &PlanRequest<f64, 6>, s: f64) -> Option<Vector3<f64>> {
    let stance = Stance::measure(
        robot,
        &req.joints,
        req.grounded,
        &BodyPose::from_attitude(req.from),
    )
    .ok()?;
    let pose = BodyPose::from_attitude(req.from + (req.to - req.from) * s);
    let q = robot.leg_joints_at(0, &stance.feet[0], &pose).ok()?;
    robot.legs()[0].check_limits(&q).ok()
}

#[test]
fn the_case_is_feasible_at_both_ends_and_not_between() {
    let (robot, req) = case();
    assert!(leg1_at(&robot, &req, 0.0).is_some(), "feasible at E_f");
    assert!(leg1_at(&robot, &req, 1.0).is_some(), "feasible at E_a");
    assert!(
        leg1_at(&robot, &req, 0.09).is_none(),
        "infeasible at s = 0.09"
    );
    // The knee's near miss is legal.
    assert!(leg1_at(&robot, &req, 0.89).is_some());
    // With the paper's limits leg 1 could support the whole way.
    let paper = paper_prototype::<f64>();
    for k in 0..=100 {
        assert!(
            leg1_at(&paper, &req, k as f64 / 100.0).is_some(),
            "s = {k}/100"
        );
    }
}

#[test]
fn a_leg_that_breaks_a_limit_only_mid_path_is_judged_a_follower() {
    let (robot, req) = case();
    let stance = Stance::measure(
        &robot,
        &req.joints,
        req.grounded,
        &BodyPose::from_attitude(req.from),
    )
    .unwrap();
    let path = AttitudePath::new(req.from, req.to).unwrap();
    let judged = judge(&robot, &stance, &path, 256);
    assert_eq!(judged[0].role, LegRole::Follower, "{:?}", judged[0]);
    assert!(judged[0].reason.is_some());
    assert!(
        (0.05..0.15).contains(&judged[0].at_s),
        "it fails near s = 0.09, not at s = {}",
        judged[0].at_s
    );
    for (i, j) in judged.iter().enumerate().skip(1) {
        assert_eq!(j.role, LegRole::Support, "leg {}: {j:?}", i + 1);
    }
}

#[test]
fn the_planner_makes_that_leg_a_follower() {
    let (robot, req) = case();
    let config = PlannerConfig {
        // The femur limit leaves leg 1 no room to lift its foot: it drags it, as the paper does.
        swing_height: 0.0,
        ..PlannerConfig::new(robot)
    };
    let plan = PosturePlanner::new(config)
        .plan(&req)
        .expect("five support legs carry the body");
    assert_eq!(plan.roles()[0], LegRole::Follower);
    assert!(plan.roles()[1..].iter().all(|&r| r == LegRole::Support));
}

/// A limit broken only between the samples is still found, and reported: judged on five samples
/// (s = 0, 0.25, …, 1, every one inside the limits), leg 1 is a follower whose reason is its
/// femur limit, named as leg 1's, near s = 0.09.
#[test]
fn a_limit_broken_between_the_samples_is_the_followers_reason() {
    let (robot, req) = case();
    let stance = Stance::measure(
        &robot,
        &req.joints,
        req.grounded,
        &BodyPose::from_attitude(req.from),
    )
    .unwrap();
    for k in 0..=4 {
        assert!(
            leg1_at(&robot, &req, k as f64 / 4.0).is_some(),
            "sample {k}"
        );
    }
    let path = AttitudePath::new(req.from, req.to).unwrap();
    let judged = judge(&robot, &stance, &path, 4);
    assert_eq!(judged[0].role, LegRole::Follower, "{:?}", judged[0]);
    assert!(
        (0.05..0.15).contains(&judged[0].at_s),
        "it fails near s = 0.09, not at s = {}",
        judged[0].at_s
    );
    assert!(
        matches!(
            judged[0].reason,
            Some(hexapose::Error::JointLimit {
                leg: Some(1),
                joint: hexapose::Joint::Femur,
                ..
            })
        ),
        "{:?}",
        judged[0].reason
    );
}
