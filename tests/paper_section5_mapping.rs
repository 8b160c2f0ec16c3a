//! The paper's Section 5 case through the pose-joint mapping (docs/model.md#fixed-feet-mapping
//! and #support-leg-judgement): Table 3's measured angles at E_f = [0, 5, 0]°, mapped with the
//! feet fixed to E_a = [5, 18, 10]°.

use approx::assert_relative_eq;
use hexapose::{paper_prototype, Attitude, BodyPose, Error, PlanRequest, Stance};
use nalgebra::Vector3;

/// Table 3's measured angles; legs 4 and 5 (in the air) hold the documented air pose.
fn table3() -> [Vector3<f64>; 6] {
    PlanRequest::paper_section5().joints
}

const GROUNDED: [bool; 6] = [true, true, true, false, false, true];

#[test]
fn support_legs_reach_the_model_angles_at_the_target() {
    let robot = paper_prototype::<f64>();
    let start = BodyPose::from_attitude(Attitude::from_degrees([0.0, 5.0, 0.0]));
    let target = BodyPose::from_attitude(Attitude::from_degrees([5.0, 18.0, 10.0]));
    let stance = Stance::measure(&robot, &table3(), GROUNDED, &start).expect("finite input");
    let want = [
        (1, [-6.155, 23.510, -97.645]),
        (2, [-7.945, -11.258, -88.897]),
        (5, [-24.474, 52.410, -123.519]),
    ];
    for (i, w) in want {
        let q = robot
            .leg_joints_at(i, &stance.feet[i], &target)
            .expect("support leg reaches");
        assert_relative_eq!(q.map(f64::to_degrees), Vector3::from(w), epsilon = 1e-3);
    }
}

#[test]
fn leg1_is_out_of_reach_at_the_target() {
    let robot = paper_prototype::<f64>();
    let start = BodyPose::from_attitude(Attitude::from_degrees([0.0, 5.0, 0.0]));
    let target = BodyPose::from_attitude(Attitude::from_degrees([5.0, 18.0, 10.0]));
    let stance = Stance::measure(&robot, &table3(), GROUNDED, &start).expect("finite input");
    match robot.leg_joints_at(0, &stance.feet[0], &target) {
        Err(Error::OutOfReach {
            leg: Some(1),
            distance,
            max,
            ..
        }) => {
            // docs/model.md#support-leg-judgement: d = 20.7 cm > l2 + l3 = 20 cm.
            assert_relative_eq!(distance, 0.207, epsilon = 5e-4);
            assert_relative_eq!(max, 0.20, epsilon = 1e-12);
        }
        other => panic!("leg 1 should be out of reach, got {other:?}"),
    }
    // The whole-robot call reports the same leg.
    assert!(matches!(
        robot.joints_at(&stance, &target),
        Err(Error::OutOfReach { leg: Some(1), .. })
    ));
}

#[test]
fn body_frame_feet_match_table3_except_leg1_z() {
    // docs/model.md#fixed-feet-mapping: Table 3's "calculated" positions are the body-frame positions B_P_i (E = 0), to
    // about 0.15 cm, except leg 1's z (-10.72 printed, -11.78 computed: a copy of leg 2's).
    let robot = paper_prototype::<f64>();
    let q = table3();
    let table = [
        (0, [-20.5, 16.43, -10.72]),
        (1, [14.7, 12.35, -10.72]),
        (2, [-14.4, 0.0, -11.8]),
        (5, [14.7, -12.35, -12.88]),
    ];
    for (i, t) in table {
        let p = robot.legs()[i].foot_in_body(&q[i]) * 100.0;
        for k in 0..3 {
            if i == 0 && k == 2 {
                assert_relative_eq!(p[k], -11.78, epsilon = 0.01);
                continue;
            }
            assert!(
                (p[k] - t[k]).abs() < 0.2,
                "leg {} axis {k}: {} vs {}",
                i + 1,
                p[k],
                t[k]
            );
        }
    }
    // R(E_f)·B_P_i differs from the table by up to about 1.2 cm: the table is not the world frame.
    let start = BodyPose::from_attitude(Attitude::from_degrees([0.0, 5.0, 0.0]));
    let world = robot.feet_in_world(&q, &start);
    let worst = table
        .iter()
        .map(|&(i, t)| (world[i] * 100.0 - Vector3::from(t)).amax())
        .fold(0.0, f64::max);
    assert!(worst > 0.5 && worst < 1.5, "{worst}");
}

/// An independent check of the pinned target angles, with forward kinematics only (no IK, no
/// mapping): each support leg's foot in the world, R(E)·(B_P_G + FK(θ)), is the same at E_f with
/// Table 3's angles and at E_a with the angles the other test pins. The pins are printed to
/// 1e-3°, which moves a foot by a few micrometres; a wrong pin of 0.1° moves it by about 0.3 mm.
#[test]
fn the_pinned_target_angles_keep_each_foot_where_it_was() {
    let robot = paper_prototype::<f64>();
    let e_f = Attitude::from_degrees([0.0, 5.0, 0.0]).matrix();
    let e_a = Attitude::from_degrees([5.0, 18.0, 10.0]).matrix();
    let measured = table3();
    let pinned = [
        (1, [-6.155, 23.510, -97.645]),
        (2, [-7.945, -11.258, -88.897]),
        (5, [-24.474, 52.410, -123.519]),
    ];
    for (i, q) in pinned {
        let leg = &robot.legs()[i];
        let before = e_f * leg.foot_in_body(&measured[i]);
        let after = e_a * leg.foot_in_body(&Vector3::from(q).map(f64::to_radians));
        let moved = (after - before).norm();
        assert!(moved < 1e-5, "leg {}: the foot moves {moved} m", i + 1);
    }
}
