//! The `k` chain used as the benchmark peer (benches/support/k_leg.rs) is the same leg as ours:
//! its forward kinematics and Jacobian match ours at pseudo-random in-limit angles, and its
//! iterative IK, at both benchmarked settings, and our analytic IK reach the benchmark targets
//! (within 1e-6 m and 1e-12 m) at the same joints. The iteration counts behind the settings are
//! asserted: the full step (1.0) converges in a few iterations, and no other step multiplier
//! tried converges in fewer.

#[path = "../benches/support/k_leg.rs"]
#[allow(dead_code)] // `KSetting::id` names criterion benchmarks, which this test has none of.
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
        let target = k_target(p.into());
        let mut iterations = Vec::new();
        for setting in K_SETTINGS {
            let label = setting.label;
            let solver = k_solver(setting, K_MAX_TRY);
            let theirs = k_inverse(&chain, &solver, &constraints, start, &target)
                .unwrap_or_else(|e| panic!("{label} {name}: k does not converge: {e}"));
            let miss = (leg.forward(&Vector3::from(theirs)) - p).norm();
            assert!(miss <= K_TOLERANCE, "{label} {name}: k misses by {miss} m");
            // The in-limit knee-down solution is unique here, so both find the same joints.
            assert!(
                (Vector3::from(theirs) - ours).norm() < 1e-4,
                "{label} {name}: other branch"
            );
            let n = k_iterations_needed(&chain, setting, start, &target)
                .unwrap_or_else(|| panic!("{label} {name}: k does not converge"));
            eprintln!("{label} {name}: {n} iterations, miss {miss:.2e} m");
            iterations.push(n);
        }
        let (best, default_step) = (iterations[0], iterations[1]);
        // Measured: 3-4 iterations at step 1.0 against 16-17 at the default 0.5.
        assert!(best <= 5, "{name}: k at step 1.0 needs {best} iterations");
        assert!(
            default_step >= 3 * best,
            "{name}: k at the default step needs {default_step} iterations, at 1.0 {best}"
        );
    }
}

/// Step 1.0 is k's best setting here: no other multiplier in 0.6..=1.3 converges to the same
/// tolerance in fewer iterations on any benchmark target.
#[test]
fn no_other_step_multiplier_converges_in_fewer_iterations() {
    let robot = paper_prototype::<f64>();
    let leg = &robot.legs()[1];
    let chain = leg2_chain(leg);
    let start = rad(START_DEG);
    for (name, q_deg) in TARGETS_DEG {
        let target = k_target(leg.forward(&Vector3::from(rad(q_deg))).into());
        let best = k_iterations_needed(&chain, K_BEST, start, &target).expect("k converges");
        for step in [0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3] {
            let setting = KSetting {
                id: "probe",
                label: "probe",
                step,
            };
            if let Some(n) = k_iterations_needed(&chain, setting, start, &target) {
                assert!(
                    n >= best,
                    "{name}: step {step} converges in {n} iterations, step 1.0 in {best}"
                );
            }
        }
    }
}
