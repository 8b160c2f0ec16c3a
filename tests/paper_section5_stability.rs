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
