//! hexapose's URDF loader against `k`, which reads the same URDF on its own: for the Kraby
//! hexapod and for variations of it edited here (mount yaws turned, links scaled, a joint axis
//! flipped), read with either base-frame rule, every foot that hexapose places from URDF joint
//! values at 1000 random vectors inside the limits is where `k` places it, within 1e-9 m, after
//! the stated mapping of the URDF base frame to the body frame.

use hexapose::nalgebra::Vector3;
use hexapose::robot::urdf::{BodyOrigin, UrdfAxes, UrdfOptions, UrdfRobot};
use hexapose::Hexapod;

const KRABY: &str = include_str!("../../robots/kraby_hexapod.urdf");

/// A deterministic uniform sequence in [0, 1) (64-bit LCG), so the test needs no RNG crate.
fn unit_sequence(seed: u64) -> impl Iterator<Item = f64> {
    let mut s = seed;
    std::iter::repeat_with(move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    })
}

/// The base-frame point `p` in the body frame: the rule the loader documents.
fn to_body(p: [f64; 3], axes: UrdfAxes, origin: [f64; 3]) -> Vector3<f64> {
    let d = [p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]];
    match axes {
        // Rz(+90°): x forward, y left -> x right, y forward.
        UrdfAxes::RosXForward => Vector3::new(-d[1], d[0], d[2]),
        _ => Vector3::new(d[0], d[1], d[2]),
    }
}

/// The base link's inertial origin, read from the text (the `box` link's first `<origin>`).
fn box_inertial_origin(text: &str) -> [f64; 3] {
    let start = text.find("<link name=\"box\">").expect("box link");
    let rest = &text[start..];
    let inertial = rest.find("<inertial>").expect("inertial");
    let o = &rest[inertial..];
    let xyz = o.find("xyz=\"").expect("xyz") + 5;
    let end = o[xyz..].find('"').expect("quote") + xyz;
    let v: Vec<f64> = o[xyz..end]
        .split_whitespace()
        .map(|x| x.parse().expect("number"))
        .collect();
    [v[0], v[1], v[2]]
}

/// Compares hexapose and k on `text`, read with `axes` and `origin`; returns the largest
/// difference (m).
fn compare(text: &str, axes: UrdfAxes, origin: BodyOrigin, seed: u64) -> f64 {
    let options = UrdfOptions {
        axes,
        origin,
        ..UrdfOptions::ros()
    };
    let ours: UrdfRobot<f64, 6> =
        Hexapod::<f64>::from_urdf_str_with(text, &options).expect("hexapose reads the URDF");
    let path = std::env::temp_dir().join(format!(
        "hexapose-urdf-k-{}-{seed}.urdf",
        std::process::id()
    ));
    std::fs::write(&path, text).expect("write the URDF for k");
    let chain = k::Chain::<f64>::from_urdf_file(&path).expect("k reads the URDF");
    std::fs::remove_file(&path).expect("remove");
    let o = match origin {
        BodyOrigin::BaseInertial => box_inertial_origin(text),
        _ => [0.0; 3],
    };
    let mut u = unit_sequence(seed);
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        let mut joints = [Vector3::zeros(); 6];
        for (i, leg) in ours.robot.legs().iter().enumerate() {
            let lim = leg.limits();
            for (j, l) in [lim.coxa, lim.femur, lim.tibia].iter().enumerate() {
                let q = l.min + (l.max - l.min) * u.next().expect("number");
                joints[i][j] = q;
                chain
                    .find(&ours.legs[i].joints[j])
                    .expect("joint in k")
                    .set_joint_position(q)
                    .expect("inside k's limits");
            }
        }
        chain.update_transforms();
        for (i, leg) in ours.robot.legs().iter().enumerate() {
            let foot = chain
                .find_link(&ours.legs[i].foot)
                .expect("foot in k")
                .world_transform()
                .expect("transform")
                .translation
                .vector;
            let theirs = to_body([foot.x, foot.y, foot.z], axes, o);
            let mine = leg.foot_in_body(&joints[i]);
            let d = (mine - theirs).amax();
            assert!(
                d < 1e-9,
                "leg {} ({:?}) at {:?}: hexapose {mine:?}, k {theirs:?}",
                i + 1,
                ours.legs[i].joints,
                joints[i]
            );
            worst = worst.max(d);
        }
    }
    worst
}

fn both_rules(text: &str, seed: u64) {
    let a = compare(text, UrdfAxes::RosXForward, BodyOrigin::BaseLink, seed);
    let b = compare(
        text,
        UrdfAxes::XRightYForward,
        BodyOrigin::BaseInertial,
        seed + 1,
    );
    println!("largest difference {a:e} m (ROS axes), {b:e} m (x right, inertial origin)");
}

/// Every `rpy="r p y"` of the joints named `fixed_box_servomotor_*` with `dyaw` added to y.
fn turn_mounts(text: &str, dyaw: f64) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(k) = rest.find("<joint name=\"fixed_box_servomotor_") {
        let at = rest[k..].find("rpy=\"").expect("rpy") + k + 5;
        let end = rest[at..].find('"').expect("quote") + at;
        let v: Vec<f64> = rest[at..end]
            .split_whitespace()
            .map(|x| x.parse().expect("number"))
            .collect();
        out.push_str(&rest[..at]);
        out.push_str(&format!("{} {} {}", v[0], v[1], v[2] + dyaw));
        rest = &rest[end..];
    }
    out.push_str(rest);
    assert_ne!(out, text);
    out
}

/// Every joint origin's `xyz` below the body (all joints but `fixed_box_*`) times `k`.
fn scale_links(text: &str, k: f64) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(j) = rest.find("<joint name=\"") {
        let name_end = rest[j + 13..].find('"').expect("quote") + j + 13;
        let name = &rest[j + 13..name_end];
        let at = rest[j..].find("xyz=\"").expect("xyz") + j + 5;
        let end = rest[at..].find('"').expect("quote") + at;
        out.push_str(&rest[..at]);
        if name.starts_with("fixed_box_") {
            out.push_str(&rest[at..end]);
        } else {
            let v: Vec<f64> = rest[at..end]
                .split_whitespace()
                .map(|x| x.parse().expect("number"))
                .collect();
            out.push_str(&format!("{} {} {}", v[0] * k, v[1] * k, v[2] * k));
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    assert_ne!(out, text);
    out
}

/// The axis of joint `name` reversed.
fn flip_axis(text: &str, name: &str) -> String {
    let j = text
        .find(&format!("<joint name=\"{name}\" type=\"revolute\">"))
        .expect("joint");
    let at = text[j..].find("<axis xyz=\"0 0 1\"").expect("axis") + j;
    let mut out = String::from(&text[..at]);
    out.push_str("<axis xyz=\"0 0 -1\"");
    out.push_str(&text[at + "<axis xyz=\"0 0 1\"".len()..]);
    out
}

#[test]
fn kraby_feet_agree_with_k() {
    both_rules(KRABY, 0x17);
}

#[test]
fn turned_mounts_agree_with_k() {
    both_rules(&turn_mounts(KRABY, 0.3), 0x27);
}

#[test]
fn scaled_links_agree_with_k() {
    both_rules(&scale_links(KRABY, 1.7), 0x37);
}

#[test]
fn flipped_axes_agree_with_k() {
    // A femur of one leg and a coxa and a tibia of others turn the other way.
    let text = flip_axis(
        &flip_axis(&flip_axis(KRABY, "servomotor_4"), "servomotor_9"),
        "servomotor_14",
    );
    let robot = Hexapod::<f64>::from_urdf_str_with(&text, &UrdfOptions::ros()).expect("read");
    let original = Hexapod::<f64>::from_urdf_str_with(KRABY, &UrdfOptions::ros()).expect("read");
    // The flips change the directions, so the test exercises them.
    let dirs = |r: &UrdfRobot<f64, 6>| {
        r.robot
            .legs()
            .iter()
            .flat_map(|l| {
                let z = l.spec().zeros;
                [z.coxa.direction, z.femur.direction, z.tibia.direction]
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(
        dirs(&robot)
            .iter()
            .zip(dirs(&original))
            .filter(|(a, b)| **a != *b)
            .count(),
        3
    );
    both_rules(&text, 0x47);
}
