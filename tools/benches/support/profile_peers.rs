//! The rest-to-rest problems that `benches/profiles.rs` and `benches/peers.rs` hand to
//! hexapose, `rsruckig` and `s_curve`, and the check that all three agree on their durations.
//! Included with `#[path]`.

use hexapose::{JerkLimited, JerkLimits, Profile};
use rsruckig::prelude::*;
use s_curve::{
    s_curve_generator, Derivative, SCurveConstraints, SCurveInput, SCurveStartConditions,
};

pub(crate) const D1: f64 = 3.0;
pub(crate) const D3: [f64; 3] = [3.0, -1.5, 0.8];
pub(crate) const V: f64 = 1.0;
pub(crate) const A: f64 = 2.0;
pub(crate) const J: f64 = 5.0;

pub(crate) fn limits() -> JerkLimits<f64> {
    JerkLimits {
        velocity: V,
        acceleration: A,
        jerk: J,
    }
}

pub(crate) fn ruckig_1dof() -> InputParameter<1> {
    let mut input = InputParameter::new(None);
    input.target_position[0] = D1;
    input.max_velocity[0] = V;
    input.max_acceleration[0] = A;
    input.max_jerk[0] = J;
    input
}

pub(crate) fn ruckig_3dof() -> InputParameter<3> {
    let mut input = InputParameter::new(None);
    input.synchronization = Synchronization::Phase;
    for (k, &d) in D3.iter().enumerate() {
        input.target_position[k] = d;
        input.max_velocity[k] = V;
        input.max_acceleration[k] = A;
        input.max_jerk[k] = J;
    }
    input
}

pub(crate) fn s_curve_input(d: f64) -> SCurveInput {
    SCurveInput {
        constraints: SCurveConstraints {
            max_jerk: J,
            max_acceleration: A,
            max_velocity: V,
        },
        start_conditions: SCurveStartConditions {
            q0: 0.0,
            q1: d,
            v0: 0.0,
            v1: 0.0,
        },
    }
}

/// The three libraries agree on the durations (to 1e-9 relative) before anything is timed.
pub(crate) fn assert_durations_agree() {
    let ours1 = JerkLimited::new(D1, limits()).unwrap().duration();
    let ours3 = JerkLimited::synchronized(&D3, &[limits(); 3])
        .unwrap()
        .duration();
    let mut traj1 = Trajectory::new(None);
    Ruckig::<1, ThrowErrorHandler>::new(None, 0.001)
        .calculate(&ruckig_1dof(), &mut traj1)
        .unwrap();
    let mut traj3 = Trajectory::new(None);
    Ruckig::<3, ThrowErrorHandler>::new(None, 0.001)
        .calculate(&ruckig_3dof(), &mut traj3)
        .unwrap();
    let sc1 = s_curve_generator(&s_curve_input(D1), Derivative::Position)
        .0
        .time_intervals
        .total_duration();
    let sc3 = D3
        .iter()
        .map(|&d| {
            s_curve_generator(&s_curve_input(d), Derivative::Position)
                .0
                .time_intervals
                .total_duration()
        })
        .fold(0.0, f64::max);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b;
    for (name, ours, other) in [
        ("rsruckig 1-DoF", ours1, traj1.get_duration()),
        ("s_curve 1-DoF", ours1, sc1),
        ("rsruckig 3-DoF phase sync", ours3, traj3.get_duration()),
        ("s_curve 3-DoF (max over axes)", ours3, sc3),
    ] {
        assert!(close(ours, other), "{name}: ours {ours} vs {other}");
    }
    assert!(close(ours1, 3.9), "ours {ours1}");
}
