//! The robot built from the paper's Section 5 stance settles under gravity and stands still
//! before any maneuver; the hal traits read and drive it.

use hexapose::hal::{AttitudeSensor, JointActuators, JointSensors};
use hexapose::nalgebra::Vector3;
use hexapose::{HexapodPlanner, LegMotion, PlanRequest, PosturePlan};
use hexapose_physics::{settle, PhysicsConfig, PhysicsRobot};

fn section5() -> PosturePlan<f64, 6, hexapose::AnyProfile<f64>> {
    HexapodPlanner::<f64>::paper()
        .plan(&PlanRequest::paper_section5())
        .unwrap()
}

#[test]
fn the_section5_stance_settles_and_stands_still() {
    let plan = section5();
    let mut robot = PhysicsRobot::from_plan(&plan, PhysicsConfig::hobby_hexapod()).unwrap();
    // Built where the plan starts: every foot centre at the plan's foot.
    let start = plan.sample(0.0).unwrap();
    for i in 0..6 {
        assert!((robot.foot_position(i) - start.feet[i]).norm() < 1e-9);
    }
    let report = settle(&mut robot, 1.0);
    // Bounds over the last 0.5 s: body drift under 1 mm, turn under 0.2°, foot slip under
    // 1 mm; the sag under gravity (servo compliance) under 5 mm.
    assert!(report.body_drift < 1e-3, "{report:?}");
    assert!(report.body_turn < 0.2f64.to_radians(), "{report:?}");
    assert!(report.foot_slip < 1e-3, "{report:?}");
    assert!(report.sag.norm() < 5e-3, "{report:?}");
    // The four grounded feet carry the robot; legs 4 and 5 stay in the air.
    assert_eq!(report.loaded, vec![true, true, true, false, false, true]);
    let weight = robot.whole_mass_properties().mass * robot.config().gravity;
    let normal: f64 = robot.contacts().iter().map(|c| c.normal_force).sum();
    // On the 10° support plane the normal forces carry weight·cos(tilt).
    let cos_tilt = robot.ground().normal.z;
    assert!(
        (normal / (weight * cos_tilt) - 1.0).abs() < 0.02,
        "{normal} {weight}"
    );
    // At rest the measured CoP is the whole robot's CoM projected along gravity, up to leg 1's
    // friction force acting on its footing 14 mm below the others.
    let d = (robot.centre_of_pressure().unwrap() - robot.static_pressure_centre()).norm();
    assert!(d < 3e-3, "{d}");
}

#[test]
fn without_friction_the_feet_slide() {
    // The slip measure bites: on a frictionless 10° plane the robot slides downhill.
    let plan = section5();
    let mut config = PhysicsConfig::hobby_hexapod();
    config.friction = 0.0;
    let mut robot = PhysicsRobot::from_plan(&plan, config).unwrap();
    let report = settle(&mut robot, 0.4);
    assert!(report.foot_slip > 5e-3, "{report:?}");
    assert!(report.body_drift > 5e-3, "{report:?}");
}

#[test]
fn the_hal_traits_read_and_drive_the_robot() {
    let plan = section5();
    let mut robot = PhysicsRobot::from_plan(&plan, PhysicsConfig::hobby_hexapod()).unwrap();
    let start = plan.sample(0.0).unwrap();
    let joints = robot.read_joints().unwrap();
    for i in 0..6 {
        assert!(
            (joints[i] - start.legs[i].joints).norm() < 1e-9,
            "leg {}",
            i + 1
        );
    }
    // The IMU: the start attitude, stamped at the start, before its first delivery.
    let r = robot.read_attitude().unwrap();
    let bias = Vector3::from(robot.config().imu.attitude_bias);
    assert!((r.attitude.to_vector() - start.attitude.to_vector() - bias).norm() < 2e-3);

    // Command leg 4's coxa (in the air) 20° forward: the servo's set-point slews at the speed
    // limit, so after 20 ms the joint has moved at most that far, and after 0.5 s it is there.
    let mut targets: [LegMotion<f64>; 6] = start.legs.map(|m| LegMotion {
        joints: m.joints,
        rates: Vector3::zeros(),
    });
    targets[3].joints.x += 20f64.to_radians();
    robot.write_joints(&targets).unwrap();
    robot.advance_to(0.02);
    let rate = plan.robot().legs()[3].limits().coxa.max_rate;
    let moved = robot.read_joints().unwrap()[3].x - start.legs[3].joints.x;
    assert!(moved > 0.0 && moved <= rate * 0.02 + 1e-3, "{moved}");
    robot.advance_to(0.5);
    let q = robot.read_joints().unwrap()[3].x;
    assert!((q - targets[3].joints.x).abs() < 0.5f64.to_radians(), "{q}");
    // The reading lags by the IMU's latency and sits on its output grid.
    let r = robot.read_attitude().unwrap();
    let age = robot.time() - r.time.as_secs_f64();
    let latency = robot.config().imu.latency;
    let period = 1.0 / robot.config().imu.output_rate_hz.unwrap();
    assert!(
        age >= latency - 1e-9 && age < latency + period + 1e-9,
        "{age}"
    );
}
