//! The paper prototype's leg 2 as a `k` chain, and `k`'s iterative IK set up as the peer of
//! `Leg::inverse`. Shared by `benches/kinematics.rs`, `benches/peers.rs` and `tests/k_peer.rs`
//! (`#[path]` module).
//!
//! The peer runs at its best reasonable setting for the same precision: step multiplier 1.0 (a
//! full Newton step; on this non-redundant 3-DoF chain `k` solves J·Δq = e by LU, so a full step
//! converges quadratically), to 1e-6 m. `k`'s default step multiplier 0.5 is kept as a second,
//! labelled peer: it only halves the error at each step and needs several times the iterations.
//!
//! `k` 0.32 uses its own nalgebra (0.30); values cross over as plain `[f64; 3]` arrays.

use hexapose::Leg;
use k::{InverseKinematicsSolver, JointType, NodeBuilder, Translation3};

/// Representative in-limit configurations (θ1, θ2, θ3) of leg 2 (deg); their feet are the IK
/// targets: Table 3's measured leg 2, a long forward reach, and a tucked foot behind the heel line.
pub(crate) const TARGETS_DEG: [(&str, [f64; 3]); 3] = [
    ("table3", [10.0, 20.0, -108.0]),
    ("reach", [25.0, -10.0, -70.0]),
    ("tucked", [-20.0, 35.0, -130.0]),
];

/// The configuration every `k` solve starts from (deg): a neutral standing leg.
pub(crate) const START_DEG: [f64; 3] = [0.0, 15.0, -95.0];

/// Degrees to radians, per component.
pub(crate) fn rad(q: [f64; 3]) -> [f64; 3] {
    q.map(f64::to_radians)
}

/// `k`'s position-only convergence tolerance (m).
pub(crate) const K_TOLERANCE: f64 = 1e-6;

/// Cap on `k`'s iterations: its default (10) cannot reach 1e-6 m with its default step
/// multiplier 0.5 (the error only halves per step), so it is raised; a converged solve stops
/// early, so the cap does not change the timing of either setting.
pub(crate) const K_MAX_TRY: usize = 100;

/// One setting of `k`'s `JacobianIkSolver` that is benchmarked.
#[derive(Clone, Copy, Debug)]
pub(crate) struct KSetting {
    /// Short id, used in criterion's benchmark ids.
    pub(crate) id: &'static str,
    /// How reports name it.
    pub(crate) label: &'static str,
    /// `jacobian_multiplier`: the fraction of the Newton step taken per iteration.
    pub(crate) step: f64,
}

/// The main peer: `k` at its best reasonable setting, a full step (multiplier 1.0).
pub(crate) const K_BEST: KSetting = KSetting {
    id: "k",
    label: "k, step 1.0",
    step: 1.0,
};

/// `k` at its default step multiplier 0.5, kept beside the main peer and labelled as such.
pub(crate) const K_DEFAULT_STEP: KSetting = KSetting {
    id: "k_default_step",
    label: "k, default step 0.5",
    step: 0.5,
};

/// Both benchmarked settings, the main peer first.
pub(crate) const K_SETTINGS: [KSetting; 2] = [K_BEST, K_DEFAULT_STEP];

/// Leg 2 of the paper prototype (right side, mount yaw 0) as a `k` serial chain in its heel frame:
/// coxa about +z at the heel, femur and tibia about -y (θ2 > 0 lifts the femur towards +z),
/// links along +x, and a fixed foot at the tibia's end. Joint limits are the leg's.
///
/// Panics for a leg whose mount yaw is not 0 or that is not on the right side.
pub(crate) fn leg2_chain(leg: &Leg<f64>) -> k::SerialChain<f64> {
    assert_eq!(
        leg.spec().mount_yaw,
        0.0,
        "only a leg with mount yaw 0 is modelled"
    );
    assert_eq!(leg.side_sign(), 1.0, "only a right-side leg is modelled");
    let l = leg.links();
    let lim = leg.limits();
    let range = |j: &hexapose::JointLimits<f64>| Some(k::joint::Range::new(j.min, j.max));
    let coxa = NodeBuilder::new()
        .name("coxa")
        .joint_type(JointType::Rotational {
            axis: k::Vector3::z_axis(),
        })
        .limits(range(&lim.coxa))
        .into_node();
    let femur = NodeBuilder::new()
        .name("femur")
        .translation(Translation3::new(l.coxa, 0.0, 0.0))
        .joint_type(JointType::Rotational {
            axis: -k::Vector3::y_axis(),
        })
        .limits(range(&lim.femur))
        .into_node();
    let tibia = NodeBuilder::new()
        .name("tibia")
        .translation(Translation3::new(l.femur, 0.0, 0.0))
        .joint_type(JointType::Rotational {
            axis: -k::Vector3::y_axis(),
        })
        .limits(range(&lim.tibia))
        .into_node();
    let foot = NodeBuilder::new()
        .name("foot")
        .translation(Translation3::new(l.tibia, 0.0, 0.0))
        .into_node();
    femur.set_parent(&coxa);
    tibia.set_parent(&femur);
    foot.set_parent(&tibia);
    k::SerialChain::from_end(&foot)
}

/// `k`'s forward kinematics: the foot position for joint angles `q`.
pub(crate) fn k_forward(chain: &k::SerialChain<f64>, q: [f64; 3]) -> [f64; 3] {
    chain.set_joint_positions_unchecked(&q);
    let t = chain.end_transform().translation.vector;
    [t.x, t.y, t.z]
}

/// `k`'s Jacobian (6×3: linear rows, then angular rows) at `q`.
pub(crate) fn k_jacobian(chain: &k::SerialChain<f64>, q: [f64; 3]) -> k::nalgebra::DMatrix<f64> {
    chain.set_joint_positions_unchecked(&q);
    k::jacobian(chain)
}

/// `k::JacobianIkSolver` for `setting`: the 1e-6 m tolerance, the setting's step multiplier,
/// `max_try` iterations at most, and `k`'s default angle tolerance (unused: only the position is
/// constrained).
pub(crate) fn k_solver(setting: KSetting, max_try: usize) -> k::JacobianIkSolver<f64> {
    let angle = k::JacobianIkSolver::<f64>::default().allowable_target_angle;
    k::JacobianIkSolver::new(K_TOLERANCE, angle, setting.step, max_try)
}

/// Position-only constraints: the 3-DoF leg cannot also hold an orientation.
pub(crate) fn position_only() -> k::Constraints {
    k::Constraints {
        rotation_x: false,
        rotation_y: false,
        rotation_z: false,
        ..Default::default()
    }
}

/// The target pose for a foot position (identity rotation; only the position is constrained).
pub(crate) fn k_target(p: [f64; 3]) -> k::Isometry3<f64> {
    k::Isometry3::translation(p[0], p[1], p[2])
}

/// Solves `k`'s IK from `start` to the foot position `target`; the joint angles it reached.
pub(crate) fn k_inverse(
    chain: &k::SerialChain<f64>,
    solver: &k::JacobianIkSolver<f64>,
    constraints: &k::Constraints,
    start: [f64; 3],
    target: &k::Isometry3<f64>,
) -> Result<[f64; 3], k::Error> {
    chain.set_joint_positions_unchecked(&start);
    solver.solve_with_constraints(chain, target, constraints)?;
    let q = chain.joint_positions();
    Ok([q[0], q[1], q[2]])
}

/// The fewest iterations with which `k` at `setting` converges from `start` to `target`, up to
/// `K_MAX_TRY`: the solve succeeds with that cap and fails with one fewer.
pub(crate) fn k_iterations_needed(
    chain: &k::SerialChain<f64>,
    setting: KSetting,
    start: [f64; 3],
    target: &k::Isometry3<f64>,
) -> Option<usize> {
    let constraints = position_only();
    (1..=K_MAX_TRY)
        .find(|&n| k_inverse(chain, &k_solver(setting, n), &constraints, start, target).is_ok())
}
