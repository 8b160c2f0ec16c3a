//! Each leg stays on the inverse-kinematics branch it was measured in, along the whole plan:
//! no angle wraps by a turn, no family switch behind the coxa axis, no knee flip, and the first
//! sample is the measured pose, bit for bit. One regression test per way a plan used to jump.

use hexapose::kinematics::{Family, Knee};
use hexapose::nalgebra::Vector3;
use hexapose::{
    paper_prototype, Attitude, Error, JointLimits, LegRole, PeriodChoice, PlanRequest,
    PlannerConfig, PosturePlan, PosturePlanner, Robot,
};

/// The paper's six legs on the ground at a common stance, the body level.
fn standing() -> PlanRequest<f64, 6> {
    PlanRequest::attitude(
        [Vector3::new(0.0, 0.2, -1.6); 6],
        [true; 6],
        Attitude::zero(),
        Attitude::zero(),
    )
}

fn plan(
    robot: Robot<f64, 6>,
    request: &PlanRequest<f64, 6>,
) -> Result<PosturePlan<f64, 6, hexapose::AnyProfile<f64>>, Error> {
    let mut config = PlannerConfig::new(robot);
    config.period = PeriodChoice::Shortest;
    PosturePlanner::new(config).plan(request)
}

/// Samples the plan at 4001 instants and checks what a servo needs: the first sample is the
/// measured pose exactly, and between any two neighbouring samples no joint moves more than its
/// rate limit allows (plus rounding). Returns the samples' joints of leg `i`.
fn check_continuous(
    plan: &PosturePlan<f64, 6, hexapose::AnyProfile<f64>>,
    i: usize,
) -> Vec<Vector3<f64>> {
    let first = plan.sample(0.0).expect("the start maps");
    for (k, m) in first.legs.iter().enumerate() {
        assert_eq!(
            m.joints,
            plan.stance().held[k],
            "leg {}: first sample",
            k + 1
        );
    }
    let n = 4000;
    let dt = plan.period() / n as f64;
    let limits = plan.robot().legs().map(|l| {
        let lim = l.limits();
        [lim.coxa.max_rate, lim.femur.max_rate, lim.tibia.max_rate]
    });
    let mut prev = first;
    let mut out = vec![first.legs[i].joints];
    for k in 1..=n {
        let s = plan
            .sample(dt * k as f64)
            .expect("a validated plan maps everywhere");
        for leg in 0..6 {
            for j in 0..3 {
                let step = (s.legs[leg].joints[j] - prev.legs[leg].joints[j]).abs();
                assert!(
                    step <= limits[leg][j] * dt * (1.0 + 1e-6) + 1e-12,
                    "leg {} joint {j}: step {step} rad in {dt} s at t = {}",
                    leg + 1,
                    s.time
                );
            }
        }
        out.push(s.legs[i].joints);
        prev = s;
    }
    out
}

/// A coxa that turns a full turn each way (±180°, and ±200°), standing at 170°, with a body yaw
/// that turns it past 180°: it used to wrap to −170° between two instants, a −360° step. Past
/// a ±180° range the leg cannot support; within ±200° it does, and turns on to beyond 180°.
#[test]
fn a_coxa_turning_past_half_a_turn_of_its_zero_does_not_wrap() {
    for range in [180.0, 200.0] {
        let mut specs = paper_prototype::<f64>().specs();
        for s in &mut specs {
            s.limits.coxa = JointLimits::from_degrees(hexapose::DegreeLimits {
                min_deg: -range,
                max_deg: range,
                max_rate_deg_s: 300.0,
            });
        }
        let robot = Robot::new(specs).expect("valid");
        let mut req = standing();
        req.joints[1].x = 170f64.to_radians();
        let mut crossed = false;
        for yaw in [-25.0, 25.0] {
            req.to = Attitude::from_degrees([yaw, 0.0, 0.0]);
            match plan(robot, &req) {
                Ok(plan) => {
                    let q = check_continuous(&plan, 1);
                    let peak = q.iter().map(|q| q.x.to_degrees()).fold(f64::MIN, f64::max);
                    assert!(peak <= range + 1e-9, "range {range}, yaw {yaw}: {peak}°");
                    crossed |= plan.roles()[1] == LegRole::Support && peak > 180.0;
                }
                // Only the leg that cannot follow its coxa past its limit may be refused.
                Err(e) => assert!(
                    range == 180.0 && e.leg() == Some(2),
                    "range {range}, yaw {yaw}: {e}"
                ),
            }
        }
        assert_eq!(
            crossed,
            range > 180.0,
            "range {range}: leg 2's coxa supports past 180°"
        );
    }
}

/// A coxa measured at 190° (a range of ±200°): the inverse kinematics' own answer is −170°,
/// which the first command used to be.
#[test]
fn a_coxa_measured_beyond_half_a_turn_starts_where_it_is() {
    let mut specs = paper_prototype::<f64>().specs();
    for s in &mut specs {
        s.limits.coxa = JointLimits::from_degrees(hexapose::DegreeLimits {
            min_deg: -200.0,
            max_deg: 200.0,
            max_rate_deg_s: 300.0,
        });
    }
    let robot = Robot::new(specs).expect("valid");
    let mut req = standing();
    req.joints[1].x = 190f64.to_radians();
    req.to = Attitude::from_degrees([5.0, 4.0, -3.0]);
    let plan = plan(robot, &req).expect("plannable");
    let q = check_continuous(&plan, 1);
    assert!(
        q.iter().all(|q| q.x > 170f64.to_radians()),
        "leg 2's coxa stays near 190°"
    );
}

/// A leg whose knee bends the other way (tibia range 0°..150°): the solver used to return only
/// knee-down solutions, so the leg could not start where it stood.
#[test]
fn a_knee_up_leg_is_planned_knee_up() {
    let mut specs = paper_prototype::<f64>().specs();
    specs[2].limits.tibia = JointLimits::from_degrees(hexapose::DegreeLimits {
        min_deg: 0.0,
        max_deg: 150.0,
        max_rate_deg_s: 300.0,
    });
    specs[2].limits.femur = JointLimits::from_degrees(hexapose::DegreeLimits {
        min_deg: -120.0,
        max_deg: 30.0,
        max_rate_deg_s: 300.0,
    });
    let robot = Robot::new(specs).expect("valid");
    let mut req = standing();
    // Femur down, knee bent back up: the foot under the hip, at the others' height.
    let leg = &robot.legs()[2];
    let others = leg.forward(&req.joints[0]).z;
    let mut q3 = Vector3::new(0.0, -1.2, 0.0);
    // Find the knee angle that puts this foot at the others' height.
    let (mut lo, mut hi) = (0.05f64, 2.5f64);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        q3.z = mid;
        if leg.forward(&q3).z < others {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    req.joints[2] = q3;
    assert_eq!(leg.branch(&q3).knee(), Knee::Up);
    req.to = Attitude::from_degrees([4.0, 3.0, 2.0]);
    let plan = plan(robot, &req).expect("plannable");
    assert_eq!(plan.roles()[2], LegRole::Support);
    let q = check_continuous(&plan, 2);
    assert!(q.iter().all(|q| q.z > 0.0), "leg 3's knee stays up");
}

/// A foot behind its coxa axis, on a leg whose coxa turns ±150°: at the start only the
/// "behind" family is inside the limits, and as the body turns the "ahead" family's coxa angle
/// (half a turn away) enters them. The solver used to switch families there: the coxa jumped by
/// 180° and the femur and knee by degrees.
#[test]
fn a_foot_behind_its_coxa_axis_stays_behind() {
    let mut specs = paper_prototype::<f64>().specs();
    specs[3].limits.coxa = JointLimits::from_degrees(hexapose::DegreeLimits {
        min_deg: -150.0,
        max_deg: 150.0,
        max_rate_deg_s: 300.0,
    });
    specs[3].limits.femur = JointLimits::from_degrees(hexapose::DegreeLimits {
        min_deg: -110.0,
        max_deg: 90.0,
        max_rate_deg_s: 300.0,
    });
    specs[3].limits.tibia = JointLimits::from_degrees(hexapose::DegreeLimits {
        min_deg: -160.0,
        max_deg: 0.0,
        max_rate_deg_s: 300.0,
    });
    let robot = Robot::new(specs).expect("valid");
    let mut req = standing();
    let leg = &robot.legs()[3];
    // Femur pointing down and back, knee bent: the foot 8 cm behind the coxa axis.
    let q = Vector3::new(-25f64.to_radians(), -100f64.to_radians(), -1.2);
    assert_eq!(leg.branch(&q).family(), Family::Behind);
    // The other feet at this one's height: the same ground.
    let z = leg.forward(&q).z;
    req.joints[3] = q;
    for (i, j) in req.joints.iter_mut().enumerate() {
        if i == 3 {
            continue;
        }
        let l = &robot.legs()[i];
        let (mut lo, mut hi) = (-2.6f64, -0.3f64);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if l.forward(&Vector3::new(0.0, 0.2, mid)).z < z {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        *j = Vector3::new(0.0, 0.2, 0.5 * (lo + hi));
    }
    let mut switched_before = false;
    for yaw in [-20.0, 20.0] {
        req.to = Attitude::from_degrees([yaw, 0.0, 0.0]);
        let plan = plan(robot, &req).expect("plannable");
        assert_eq!(plan.roles()[3], LegRole::Support, "yaw {yaw}");
        let qs = check_continuous(&plan, 3);
        for q in &qs {
            assert_eq!(leg.branch(q).family(), Family::Behind);
            // The first-in-limits solver would have changed family here.
            let p = leg.forward(q);
            if let Ok(other) = leg.solve(&p) {
                switched_before |= leg.branch(&other.joints).family() == Family::Ahead;
            }
        }
    }
    assert!(
        switched_before,
        "the case must be one where the stateless solver switches"
    );
}

/// A grounded leg measured outside its limits is refused, naming the leg and the joint, instead
/// of being planned from a solution it does not stand in.
#[test]
fn a_grounded_leg_measured_outside_its_limits_is_refused() {
    let robot = paper_prototype::<f64>();
    let mut req = standing();
    req.joints[4].x = 40f64.to_radians();
    match plan(robot, &req) {
        Err(Error::JointLimit {
            leg: Some(5),
            joint: hexapose::Joint::Coxa,
            time: Some(t),
            ..
        }) => assert_eq!(t, 0.0),
        other => panic!("{other:?}"),
    }
}

/// A coxa allowed to turn almost a full turn each way, asked to follow a 200° yaw: the branch
/// can follow it only within half a turn of where it was measured, so the leg cannot support,
/// and the reason names the leg, the joint and the angles.
#[test]
fn a_joint_that_would_turn_half_a_turn_is_not_a_support_leg() {
    use hexapose::planner::roles::judge;
    use hexapose::{AttitudePath, BodyPose, Stance};
    let mut specs = paper_prototype::<f64>().specs();
    for s in &mut specs {
        s.limits.coxa = JointLimits::from_degrees(hexapose::DegreeLimits {
            min_deg: -350.0,
            max_deg: 350.0,
            max_rate_deg_s: 300.0,
        });
        // Every heel on the yaw axis, so a yaw turns the coxas and moves no foot.
        s.mount = [0.0, 0.0, 0.0];
    }
    let robot = Robot::new(specs).expect("valid");
    let req = standing();
    let stance =
        Stance::measure(&robot, &req.joints, req.grounded, &BodyPose::default()).expect("finite");
    let path = AttitudePath::new(Attitude::zero(), Attitude::from_degrees([200.0, 0.0, 0.0]))
        .expect("finite");
    let j = judge(&robot, &stance, &path, 256);
    for (i, leg) in j.iter().enumerate() {
        assert_eq!(leg.role, LegRole::Follower, "leg {}", i + 1);
        match leg.reason {
            Some(Error::HalfTurn {
                leg: Some(l),
                joint: hexapose::Joint::Coxa,
                measured,
                reached,
            }) => {
                assert_eq!(l, i + 1);
                assert_eq!(measured, 0.0);
                assert!(
                    reached.abs() > 2.9 && reached.abs() <= core::f64::consts::PI,
                    "{reached}"
                );
            }
            other => panic!("leg {}: {other:?}", i + 1),
        }
    }
}
