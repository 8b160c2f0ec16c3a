//! The `k` chain used as the benchmark peer (benches/support/k_leg.rs) is the same leg as ours:
//! its forward kinematics and Jacobian match ours at pseudo-random in-limit angles, and its
//! iterative IK and our analytic IK reach the benchmark targets (within 1e-6 m and 1e-12 m).

#[path = "../benches/support/k_leg.rs"]
mod k_leg;

use hexapose::paper_prototype;
use k_leg::*;
use nalgebra::Vector3;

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

#[test]
fn k_forward_and_jacobian_match_ours_at_random_angles() {
    let robot = paper_prototype::<f64>();
    let leg = &robot.legs()[1];
    let chain = leg2_chain(leg);
    let lim = leg.limits();
    let mut u = unit_sequence(0x6e2);
    for _ in 0..1000 {
        let mut pick = |j: &hexapose::JointLimits<f64>| j.min + (j.max - j.min) * u.next().unwrap();
        let q = [pick(&lim.coxa), pick(&lim.femur), pick(&lim.tibia)];
        let ours = leg.forward(&Vector3::from(q));
        let theirs = k_forward(&chain, q);
        for i in 0..3 {
            assert!(
                (ours[i] - theirs[i]).abs() < 1e-9,
                "FK differs at {q:?}: ours {ours:?}, k {theirs:?}"
            );
        }
        let jo = leg.jacobian(&Vector3::from(q));
        let jk = k_jacobian(&chain, q);
        for r in 0..3 {
            for c in 0..3 {
                assert!(
                    (jo[(r, c)] - jk[(r, c)]).abs() < 1e-9,
                    "Jacobian differs at {q:?}"
                );
            }
        }
    }
}

#[test]
fn both_solvers_reach_the_benchmark_targets() {
    let robot = paper_prototype::<f64>();
    let leg = &robot.legs()[1];
    let chain = leg2_chain(leg);
    let solver = k_solver(K_MAX_TRY);
    let constraints = position_only();
    let start = rad(START_DEG);
    for (name, q_deg) in TARGETS_DEG {
        let q = Vector3::from(rad(q_deg));
        assert!(leg.check_limits(&q).is_ok(), "{name} is in limits");
        let p = leg.forward(&q);
        let ours = leg.inverse(&p).expect("our IK solves");
        assert!(
            (leg.forward(&ours) - p).norm() < 1e-12,
            "{name}: ours misses"
        );
        let theirs = k_inverse(&chain, &solver, &constraints, start, &k_target(p.into()))
            .expect("k converges");
        assert!(
            (leg.forward(&Vector3::from(theirs)) - p).norm() < K_TOLERANCE,
            "{name}: k misses"
        );
        // The in-limit knee-down solution is unique here, so both find the same joints.
        assert!(
            (Vector3::from(theirs) - ours).norm() < 1e-4,
            "{name}: other branch"
        );
        assert!(k_iterations_needed(&chain, start, &k_target(p.into())).is_some());
    }
}
