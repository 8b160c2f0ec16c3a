//! The engine's robot is the library's robot: for other leg layouts (45° corner mounts, four
//! legs) and joints away from zero, every foot sphere starts at the library's forward
//! kinematics, and the engine's joint angles are the library's.

use hexapose::hal::JointSensors;
use hexapose::nalgebra::Vector3;
use hexapose::{corner_hexapod, quadruped, Attitude, Plane, Robot};
use hexapose_physics::{PhysicsConfig, PhysicsRobot};

fn check<const N: usize>(robot: &Robot<f64, N>) {
    let attitude = Attitude::from_degrees([20.0, -7.0, 12.0]);
    let joints: [Vector3<f64>; N] = core::array::from_fn(|i| {
        let k = i as f64;
        Vector3::new(0.1 * k - 0.2, 0.3 - 0.05 * k, -1.2 - 0.1 * k)
    });
    let mut physics = PhysicsRobot::new(
        robot,
        &joints,
        attitude,
        &Plane::horizontal(-1.0),
        &[],
        PhysicsConfig::hobby_hexapod(),
    )
    .unwrap();
    let r = attitude.matrix();
    for (i, leg) in robot.legs().iter().enumerate() {
        let expected = r * leg.foot_in_body(&joints[i]);
        let got = physics.foot_position(i);
        assert!(
            (got - expected).norm() < 1e-12,
            "leg {}: {got} {expected}",
            i + 1
        );
    }
    let read = physics.read_joints().unwrap();
    for i in 0..N {
        assert!((read[i] - joints[i]).norm() < 1e-9, "leg {}", i + 1);
    }
}

#[test]
fn corner_hexapod_and_quadruped_match_the_library_kinematics() {
    check(&corner_hexapod::<f64>());
    check(&quadruped::<f64>());
}
