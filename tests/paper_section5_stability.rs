//! The paper's Section 5 static stability margin (docs/model.md#stability-margin): 4.63 cm in the plane of the support
//! feet of legs 2, 3 and 6, which is about 10° from horizontal.

use approx::assert_relative_eq;
use hexapose::stability::{pressure_centre, support_margin, BodyMotion};
use hexapose::{paper_prototype, Attitude, BodyPose, MassProperties, PlanRequest, Plane, Stance};
use nalgebra::Vector3;

fn stance() -> Stance<f64, 6> {
    let req = PlanRequest::<f64, 6>::paper_section5();
    let start = BodyPose::from_attitude(req.from);
    Stance::measure(&paper_prototype(), &req.joints, req.grounded, &start).expect("finite")
}

/// The 4.63 cm below is a regression pin of the model's figure (docs/model.md#stability-margin);
/// `the_static_margin_by_hand` computes the same distance without the library's stability code.
#[test]
fn static_margin_is_4_63_cm_in_the_support_plane() {
    let s = stance();
    let support = [1usize, 2, 5].map(|i| s.feet[i]);
    let plane = Plane::through_points(&support).expect("a triangle");
    let tilt = plane.normal.z.acos().to_degrees();
    assert!((tilt - 10.0).abs() < 1.0, "plane tilt {tilt}");
    let mass = MassProperties::paper_default();
    let rest = BodyMotion::at_rest(Attitude::from_degrees([0.0, 5.0, 0.0]).matrix());
    let p = pressure_centre(&plane, &mass, &rest, 9.81).expect("not degenerate");
    let used = [false, true, true, false, false, true];
    let m = support_margin(&plane, &s.feet, &used, &p).expect("a triangle");
    assert_relative_eq!(m * 100.0, 4.63, epsilon = 0.005);
}

#[test]
fn the_two_figures_that_are_not_the_definition() {
    // docs/model.md#stability-margin: 4.57 cm in the horizontal plane, 5.57 cm in the body's own xy plane.
    let s = stance();
    let used = [false, true, true, false, false, true];
    let horizontal = Plane::horizontal(-0.1);
    let m = support_margin(&horizontal, &s.feet, &used, &Vector3::zeros()).expect("triangle");
    assert_relative_eq!(m * 100.0, 4.57, epsilon = 0.005);
    let r = Attitude::<f64>::from_degrees([0.0, 5.0, 0.0]).matrix();
    let body_plane = Plane::new(r * Vector3::z(), Vector3::zeros()).expect("plane");
    let m = support_margin(&body_plane, &s.feet, &used, &Vector3::zeros()).expect("triangle");
    assert_relative_eq!(m * 100.0, 5.57, epsilon = 0.005);
}

/// The static margin from the three support feet by hand: each foot by forward kinematics
/// (`R(E_f)·(mount + foot in the heel frame)`), the plane through them by a cross product, the
/// CoM (at the body origin) projected onto that plane along gravity, and the distance from that
/// point to the nearest edge of the triangle, all in plain arithmetic. It agrees with
/// `support_margin` at the pressure centre, and with the pinned 4.63 cm.
#[test]
fn the_static_margin_by_hand() {
    let req = PlanRequest::<f64, 6>::paper_section5();
    let robot = paper_prototype::<f64>();
    let r = req.from.matrix();
    let foot = |i: usize| {
        let leg = &robot.legs()[i];
        r * (leg.mount() + leg.forward(&req.joints[i]))
    };
    let (a, b, c) = (foot(1), foot(2), foot(5));
    let sub = |p: Vector3<f64>, q: Vector3<f64>| [p.x - q.x, p.y - q.y, p.z - q.z];
    let cross = |u: [f64; 3], v: [f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let norm = |u: [f64; 3]| dot(u, u).sqrt();
    let n = cross(sub(b, a), sub(c, a));
    // The vertical through the CoM (0, 0, 0) meets the plane n·(x − a) = 0 at (0, 0, z).
    let z = (n[0] * a.x + n[1] * a.y + n[2] * a.z) / n[2];
    let p = Vector3::new(0.0, 0.0, z);
    // Distance to the line through each edge; the point is inside the triangle when it lies on
    // the same side of every edge as the opposite vertex.
    let mut nearest = f64::INFINITY;
    for (e0, e1, opposite) in [(a, b, c), (b, c, a), (c, a, b)] {
        let edge = sub(e1, e0);
        let to_p = cross(edge, sub(p, e0));
        let to_opposite = cross(edge, sub(opposite, e0));
        assert!(dot(to_p, to_opposite) > 0.0, "the CoM projects inside");
        nearest = nearest.min(norm(to_p) / norm(edge));
    }
    let s = stance();
    let plane = Plane::through_points(&[s.feet[1], s.feet[2], s.feet[5]]).expect("a triangle");
    let rest = BodyMotion::at_rest(req.from.matrix());
    let centre = pressure_centre(&plane, &MassProperties::paper_default(), &rest, 9.81).unwrap();
    let used = [false, true, true, false, false, true];
    let m = support_margin(&plane, &s.feet, &used, &centre).expect("a triangle");
    assert!(
        (m - nearest).abs() < 1e-12,
        "library {m}, by hand {nearest}"
    );
    assert!((nearest * 100.0 - 4.63).abs() < 0.005, "{nearest}");
}
