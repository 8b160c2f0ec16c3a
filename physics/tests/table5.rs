//! The Section 5 maneuver in closed loop in the engine, linear against the paper's S-curve on
//! the same period: what the physics shows robustly, not a printed number.

use hexapose::control::ControllerConfig;
use hexapose::{AnyProfile, PlanRequest, PlannerConfig, PosturePlanner};
use hexapose_physics::{run, Drive, PhysicsConfig, RunOptions, RunSummary};

fn closed_loop(profile: AnyProfile<f64>) -> RunSummary {
    let config = PlannerConfig {
        profile,
        ..PlannerConfig::paper()
    };
    let plan = PosturePlanner::new(config)
        .plan(&PlanRequest::paper_section5())
        .unwrap();
    let options = RunOptions {
        watch_time: 0.5,
        ..RunOptions::table5()
    };
    run(
        &plan,
        PhysicsConfig::hobby_hexapod(),
        &options,
        Drive::ClosedLoop(ControllerConfig::default()),
    )
    .unwrap()
    .summary
}

#[test]
fn the_s_curve_disturbs_the_body_less_than_the_linear_method_and_the_cop_model_holds() {
    let smooth = closed_loop(AnyProfile::paper());
    let linear = closed_loop(AnyProfile::linear(smooth.period).unwrap());
    for a in 0..3 {
        // The paper's measure, as a share of the axis's peak rate, over the whole plan and
        // over the phase on the three support feet alone.
        assert!(
            smooth.deviations[a].of_peak < linear.deviations[a].of_peak,
            "axis {a}: {:?} against {:?}",
            smooth.deviations[a],
            linear.deviations[a]
        );
        assert!(
            smooth.deviations_support_only[a].of_peak < linear.deviations_support_only[a].of_peak,
            "axis {a}"
        );
    }
    // The linear method stops with a jump in rate: the body keeps moving after the end.
    assert!(
        smooth.residual_rate < linear.residual_rate / 2.0,
        "{} {}",
        smooth.residual_rate,
        linear.residual_rate
    );
    for s in [&smooth, &linear] {
        assert!(!s.tipped, "{s:?}");
        // The measured CoP within 1 cm of the planner's while the support feet alone carry the
        // robot (about 5 mm is measured: the legs' masses, which the planner neglects, and the
        // servos' sag).
        assert!(s.max_cop_difference_support_only < 0.01, "{s:?}");
        let (start, end) = s.support_only_phase.expect("a support-only phase");
        assert!(end - start > 1.0, "{start} {end}");
        // Support feet slip under 2 mm (about 1 mm is measured).
        for slip in s.slip.iter().flatten() {
            assert!(*slip < 2e-3, "{s:?}");
        }
        // The servos stay inside their torque limit.
        assert!(s.peak_torque.0 < PhysicsConfig::hobby_hexapod().servo.max_torque);
    }
}
