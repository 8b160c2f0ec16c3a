//! The follower's foothold against a brute-force search: `footholds` claims the point of the
//! ground plane, near the leg's mid-range foot, that lies deepest inside the joint limits (the
//! score: the smallest joint clearance over that joint's half-range). It searches a 31 × 31 grid
//! and then an 11 × 11 grid around the best cell; here a dense 201 × 201 grid over the same
//! square of the plane, scoring every point the same way (on the same inverse-kinematics branch,
//! here that of the leg's mid-range pose), finds the best of the same admissible set, and the
//! grid search has to come within a stated distance of it.

use hexapose::kinematics::Branch;
use hexapose::planner::foothold::footholds;
use hexapose::{corner_hexapod, paper_prototype, quadruped, Attitude, BodyPose, Leg, Plane};
use nalgebra::{Matrix3, Vector3};

/// The leg's mid-range pose: the middle of every joint range.
fn mid(leg: &Leg<f64>) -> Vector3<f64> {
    let lim = leg.limits();
    Vector3::new(
        (lim.coxa.min + lim.coxa.max) / 2.0,
        (lim.femur.min + lim.femur.max) / 2.0,
        (lim.tibia.min + lim.tibia.max) / 2.0,
    )
}

/// The branch the feet are scored on: that of the mid-range pose.
fn branch(leg: &Leg<f64>) -> Branch<f64> {
    leg.branch(&mid(leg))
}

/// The score of world point `x` for `leg` with the body at rotation `r`, or `None` outside the
/// admissible set (no inverse kinematics on the branch inside the limits).
fn score(leg: &Leg<f64>, r: &Matrix3<f64>, x: &Vector3<f64>) -> Option<f64> {
    let q = leg
        .solve_on(&(r.transpose() * x - leg.mount()), &branch(leg))
        .ok()?
        .joints;
    let lim = leg.limits();
    let joints = [lim.coxa, lim.femur, lim.tibia];
    Some(
        (0..3)
            .map(|j| joints[j].clearance(q[j]) / ((joints[j].max - joints[j].min) / 2.0))
            .fold(f64::INFINITY, f64::min),
    )
}

/// The best score on an `n + 1` × `n + 1` grid over the square that `footholds` searches: the
/// leg's full reach either side of its mid-range foot projected vertically onto the plane.
fn brute_force(leg: &Leg<f64>, plane: &Plane<f64>, at: &Attitude<f64>, n: i32) -> Option<f64> {
    let r = at.matrix();
    let centre = plane.project_vertically(&(r * leg.foot_in_body(&mid(leg))));
    let l = leg.links();
    let reach = l.coxa + l.femur + l.tibia;
    let nrm = plane.normal;
    let u = (Vector3::x() - nrm * nrm.x).normalize();
    let v = nrm.cross(&u);
    let step = 2.0 * reach / n as f64;
    let mut best: Option<f64> = None;
    for a in -n / 2..=n / 2 {
        for b in -n / 2..=n / 2 {
            let x = centre + u * (step * a as f64) + v * (step * b as f64);
            if let Some(s) = score(leg, &r, &x) {
                best = Some(best.map_or(s, |m| m.max(s)));
            }
        }
    }
    best
}

/// For every leg of three robots, on a level and a tilted ground, at the Section 5 target
/// attitude and at level: the gap between the dense search's best score and the foothold's.
fn gaps() -> Vec<(String, f64)> {
    let target = Attitude::from_degrees([5.0, 18.0, 10.0]);
    let level = Attitude::from_degrees([0.0, 0.0, 0.0]);
    let tilted = |z: f64| {
        Plane::new(
            Vector3::new(0.1, -0.15, 1.0).normalize(),
            Vector3::new(0.0, 0.0, z),
        )
        .unwrap()
    };
    let mut out = Vec::new();
    let mut case = |name: &str, legs: &[Leg<f64>], z: f64| {
        for (plane_name, plane) in [("level", Plane::horizontal(z)), ("tilted", tilted(z))] {
            for (at_name, at) in [("target", target), ("level", level)] {
                for (i, leg) in legs.iter().enumerate() {
                    let Ok((cands, count)) = footholds(
                        leg,
                        i + 1,
                        &plane,
                        &BodyPose::from_attitude(at),
                        &branch(leg),
                    ) else {
                        continue;
                    };
                    assert!(count > 0);
                    let (x, s) = cands[0];
                    // The claimed point is on the plane and its score is what it says.
                    assert!(plane.height_of(&x).abs() < 1e-12);
                    let again = score(leg, &at.matrix(), &x).expect("admissible");
                    assert!((again - s).abs() < 1e-12, "{again} against {s}");
                    let dense = brute_force(leg, &plane, &at, 200).expect("admissible points");
                    out.push((
                        format!("{name} leg {} {plane_name} ground, {at_name}", i + 1),
                        dense - s,
                    ));
                }
            }
        }
    };
    case("paper", paper_prototype::<f64>().legs(), -0.11);
    case("corner", corner_hexapod::<f64>().legs(), -0.12);
    case("quadruped", quadruped::<f64>().legs(), -0.11);
    out
}

/// Measured over the 64 cases: the dense search is at most 0.0123 better (paper leg 6 on the
/// tilted ground at the target attitude; score units: 1 is a foot at the centre of every joint
/// range, 0 on a limit), and in 16 cases the grid search's refinement beats it. The bound
/// leaves modest headroom.
#[test]
fn the_foothold_is_close_to_the_best_of_a_dense_search() {
    let gaps = gaps();
    assert!(
        gaps.len() >= 40,
        "only {} cases planned a foothold",
        gaps.len()
    );
    let (worst, gap) = gaps
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("cases");
    assert!(*gap < BOUND, "{worst}: the dense search is {gap} better");
}

const BOUND: f64 = 0.02;
