//! Robots from URDF: the Kraby hexapod's legs, their order, names and zeros; a maneuver planned
//! on it from its measured standing pose; and every refusal listed at once with the URDF's
//! joint and link names.
#![cfg(feature = "urdf")]

use hexapose::nalgebra::Vector3;
use hexapose::robot::urdf::{BodyOrigin, UrdfAxes, UrdfError, UrdfOptions};
use hexapose::robot::LoadError;
use hexapose::{Attitude, Hexapod, PlanRequest, PlannerConfig, PosturePlanner, Robot, Side};

const KRABY: &str = include_str!("../robots/kraby_hexapod.urdf");

fn kraby_options() -> UrdfOptions<'static> {
    UrdfOptions {
        axes: UrdfAxes::XRightYForward,
        origin: BodyOrigin::BaseInertial,
        ..UrdfOptions::ros()
    }
}

fn refusals(text: &str) -> Vec<String> {
    match Hexapod::<f64>::from_urdf_str_with(text, &kraby_options()) {
        Err(UrdfError::Refused(p)) => p,
        other => panic!("expected a refusal, got {other:?}"),
    }
}

/// `text` with `from` replaced by `to` exactly once.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from}");
    text.replace(from, to)
}

#[test]
fn kraby_legs_in_the_crate_order_with_their_names() {
    let kraby = Hexapod::<f64>::from_urdf_str_with(KRABY, &kraby_options()).expect("Kraby");
    let coxas: Vec<&str> = kraby.legs.iter().map(|l| l.joints[0].as_str()).collect();
    // Front to back, left to right: the URDF's legs 3, 2, 4, 1, 5, 0.
    assert_eq!(
        coxas,
        [
            "servomotor_9",
            "servomotor_6",
            "servomotor_12",
            "servomotor_3",
            "servomotor_15",
            "servomotor_0"
        ]
    );
    let legs = kraby.robot.legs();
    for (i, leg) in legs.iter().enumerate() {
        let s = leg.spec();
        assert_eq!(s.side, if i % 2 == 0 { Side::Left } else { Side::Right });
        assert!((s.links.coxa - 0.049).abs() < 1e-12, "{:?}", s.links);
        assert!((s.links.femur - 0.0602).abs() < 1e-12);
        assert!((s.links.tibia - 0.088).abs() < 1e-12);
        // The URDF's zero pose has the femur 45° down and the tibia 45° further down.
        assert!((s.zeros.femur.offset - 45f64.to_radians()).abs() < 1e-12);
        assert!((s.zeros.tibia.offset - 45f64.to_radians()).abs() < 1e-12);
        assert_eq!(s.zeros.coxa.direction, s.side.sign::<f64>());
        assert_eq!((s.limits.coxa.min, s.limits.coxa.max), (-0.46, 0.46));
        assert_eq!(s.limits.femur.max_rate, 6.308);
        // At the URDF's zero the tibia hangs straight down below the knee.
        let foot = leg.forward(&Vector3::zeros());
        assert!((foot.z - (-0.0602 * 45f64.to_radians().sin() - 0.088)).abs() < 1e-12);
    }
    assert!(legs[0].mount().y > legs[2].mount().y && legs[2].mount().y > legs[4].mount().y);
    let text = kraby.to_string();
    for leg in &kraby.legs {
        for name in leg.joints.iter().chain([&leg.foot]) {
            assert!(text.contains(&format!("`{name}`")), "{name} in {text}");
        }
    }
}

/// `Robot::load` reads a `.urdf` with ROS's axes: Kraby's legs on its x axis then point
/// forward and back.
#[test]
fn load_reads_urdf_files_with_ros_axes() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/kraby_hexapod.urdf");
    let robot = Hexapod::<f64>::load(path).expect("load");
    assert_eq!(robot, Hexapod::<f64>::from_urdf_str(KRABY).expect("str"));
    let front = robot.legs()[0].spec();
    // The coxa axes sit 11 mm to the side of the leg's servo housing.
    assert!(
        (front.mount[0] + 0.011).abs() < 1e-12 && front.mount[1] > 0.09,
        "{front:?}"
    );
    assert!((front.mount_yaw - 90f64.to_radians()).abs() < 1e-4);
    let err = Hexapod::<f64>::load("kraby_hexapod.xacro").expect_err("not a known format");
    assert!(matches!(err, LoadError::UnknownFormat { .. }), "{err}");
    match Hexapod::<f64>::from_urdf_str("<robot name=\"x\"><link") {
        Err(UrdfError::Parse(m)) => assert!(!m.is_empty()),
        other => panic!("{other:?}"),
    }
}

/// An ordinary attitude change planned on Kraby from its measured standing pose (every URDF
/// joint at zero, all six feet down): the plan's joints are URDF joint values, start at the
/// measured ones and stay inside the URDF's limits.
#[test]
fn plans_an_attitude_change_on_kraby() {
    let robot = Hexapod::<f64>::from_urdf_str_with(KRABY, &kraby_options())
        .expect("Kraby")
        .robot;
    let request = PlanRequest::attitude(
        [Vector3::zeros(); 6],
        [true; 6],
        Attitude::zero(),
        Attitude::from_degrees([5.0, 6.0, -4.0]),
    );
    let plan = PosturePlanner::new(PlannerConfig::new(robot))
        .plan(&request)
        .expect("a plan on Kraby");
    let first = plan.sample(0.0).expect("start");
    assert!(first.legs.iter().all(|m| m.joints == Vector3::zeros()));
    let last = plan.sample(plan.period()).expect("end");
    assert!(
        last.legs.iter().any(|m| m.joints.amax() > 0.02),
        "the joints move"
    );
    for k in 0..=100 {
        let s = plan
            .sample(plan.period() * k as f64 / 100.0)
            .expect("sample");
        for (m, leg) in s.legs.iter().zip(robot.legs()) {
            let l = leg.limits();
            for (q, lim) in m.joints.iter().zip([l.coxa, l.femur, l.tibia]) {
                assert!(lim.contains(*q), "{q} outside {lim:?}");
            }
        }
    }
}

#[test]
fn every_problem_is_listed_with_urdf_names() {
    let text = edit(
        KRABY,
        "<joint name=\"servomotor_0\" type=\"revolute\">\n    <origin xyz=\"0 0.011 0\" rpy=\"0 0 0\" />\n    <parent link=\"servomotor_0\" />\n    <child link=\"joint_0\" />\n    <axis xyz=\"0 0 1\" />",
        "<joint name=\"servomotor_0\" type=\"revolute\">\n    <origin xyz=\"0 0.011 0\" rpy=\"0 0 0\" />\n    <parent link=\"servomotor_0\" />\n    <child link=\"joint_0\" />\n    <axis xyz=\"1 0 0\" />",
    );
    let text = edit(
        &text,
        "<joint name=\"servomotor_4\" type=\"revolute\">",
        "<joint name=\"servomotor_4\" type=\"continuous\">",
    );
    let text = edit(
        &text,
        "<joint name=\"servomotor_8\" type=\"revolute\">",
        "<joint name=\"servomotor_8\" type=\"prismatic\">",
    );
    let foot = text
        .find("<joint name=\"fixed_foot_3_endcap_3\"")
        .expect("foot joint");
    let text = format!(
        "{}{}",
        &text[..foot],
        text[foot..].replacen("xyz=\"0 0.088 0\"", "xyz=\"0 0.088 0.01\"", 1)
    );
    let p = refusals(&text);
    assert_eq!(p.len(), 4, "{p:#?}");
    let has = |name: &str, what: &str| p.iter().any(|l| l.contains(name) && l.contains(what));
    assert!(has("`servomotor_0`", "is not vertical"), "{p:#?}");
    assert!(has("`servomotor_4`", "is continuous"), "{p:#?}");
    assert!(has("`servomotor_8`", "Prismatic"), "{p:#?}");
    assert!(has("`endcap_3`", "off the femur-tibia plane"), "{p:#?}");
    let err = Hexapod::<f64>::from_urdf_str_with(&text, &kraby_options()).expect_err("refused");
    assert!(
        err.to_string()
            .starts_with("4 problems with the URDF's legs:"),
        "{err}"
    );
}

#[test]
fn tibia_axis_not_parallel_to_the_femur_is_refused() {
    let j = KRABY
        .find("<joint name=\"servomotor_11\" type=\"revolute\">")
        .expect("joint");
    let text = format!(
        "{}{}",
        &KRABY[..j],
        KRABY[j..].replacen("<axis xyz=\"0 0 1\" />", "<axis xyz=\"0 1 1\" />", 1)
    );
    let p = refusals(&text);
    assert_eq!(p.len(), 1, "{p:#?}");
    assert!(
        p[0].contains("`servomotor_11`")
            && p[0].contains("not parallel to the femur joint `servomotor_10`"),
        "{}",
        p[0]
    );
}

#[test]
fn a_missing_link_is_named() {
    let start = KRABY.find("<link name=\"endcap_5\">").expect("link");
    let end = KRABY[start..].find("</link>").expect("end") + start + "</link>".len();
    let text = format!("{}{}", &KRABY[..start], &KRABY[end..]);
    let p = refusals(&text);
    assert!(
        p.iter().any(|l| l.contains("`fixed_foot_5_endcap_5`")
            && l.contains("`endcap_5`, which the URDF does not have")),
        "{p:#?}"
    );
}

#[test]
fn wrong_leg_count_and_invalid_limits_are_named() {
    match Robot::<f64, 4>::from_urdf_str(KRABY) {
        Err(UrdfError::Refused(p)) => {
            assert_eq!(p.len(), 1);
            assert!(
                p[0].starts_with("found 6 legs of three revolute joints (servomotor_"),
                "{}",
                p[0]
            );
            assert!(p[0].ends_with("but the robot has 4"), "{}", p[0]);
        }
        other => panic!("{other:?}"),
    }
    let j = KRABY
        .find("<joint name=\"servomotor_7\" type=\"revolute\">")
        .expect("joint");
    let text = format!(
        "{}{}",
        &KRABY[..j],
        KRABY[j..].replacen(
            "velocity=\"6.308\" lower=\"-1.57\" upper=\"1.57\"",
            "velocity=\"0\" lower=\"1.57\" upper=\"-1.57\"",
            1
        )
    );
    let p = refusals(&text);
    assert_eq!(p.len(), 2, "{p:#?}");
    assert!(
        p.iter()
            .all(|l| l.starts_with("joint `servomotor_7` (leg 2): legs[1].limits.femur")),
        "{p:#?}"
    );
}
