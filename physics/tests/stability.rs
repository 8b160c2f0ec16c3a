//! The stability margin against the contact forces: a maneuver the planner refuses as
//! unstable, forced open loop, tips the physics robot; one the planner accepts with a small
//! positive margin does not.
//!
//! The load: the body's CoM moved off-centre toward the edge between feet 2 and 3 of the
//! Section 5 support triangle (legs 2, 3, 6). The planner is told the robot's real mass
//! distribution, legs included ([`PhysicsRobot::whole_mass_properties`]). Lifting the follower
//! (leg 1) leaves the robot on that triangle.

use hexapose::nalgebra::Vector3;
use hexapose::{Error, PlanRequest, PlannerConfig, PosturePlanner};
use hexapose_physics::{run, Drive, PhysicsConfig, PhysicsRobot, RunOptions, RunSummary};

/// The direction in the body frame (x right, y forward) of the outward normal of the edge
/// between feet 2 and 3.
fn toward_edge() -> Vector3<f64> {
    Vector3::new(-0.38, 0.92, 0.0).normalize()
}

/// The robot with the body's CoM `offset` metres toward the edge; the planner told the
/// robot's whole mass properties; the plan (or the planner's refusal); and the open-loop run
/// of the joint trajectory that the maneuver has (the same for any mass: the kinematics do
/// not depend on it).
fn case(offset: f64) -> (Result<f64, Error>, RunSummary) {
    let request = PlanRequest::<f64, 6>::paper_section5();
    let nominal = PosturePlanner::new(PlannerConfig::paper())
        .plan(&request)
        .unwrap();
    let mut config = PhysicsConfig::hobby_hexapod();
    config.body.com_offset = toward_edge() * offset;
    let robot = PhysicsRobot::from_plan(&nominal, config).unwrap();
    let planner = PlannerConfig {
        mass: robot.whole_mass_properties(),
        ..PlannerConfig::paper()
    };
    let verdict = PosturePlanner::new(planner)
        .plan(&request)
        .map(|p| p.report().min_margin);
    let options = RunOptions {
        watch_time: 0.3,
        ..RunOptions::table5()
    };
    let summary = run(&nominal, config, &options, Drive::OpenLoop)
        .unwrap()
        .summary;
    (verdict, summary)
}

#[test]
fn a_refused_maneuver_forced_open_loop_tips_and_a_small_margin_one_stands() {
    // 10 cm of body offset: the whole CoM about 6 cm off centre, beyond the edge.
    let (refused, tipping) = case(0.10);
    eprintln!(
        "10 cm: planner {refused:?}; tipped {}, tilt {:.1}°, smallest measured margin {:.1} mm",
        tipping.tipped,
        tipping.max_tilt_error.to_degrees(),
        tipping.min_measured_margin * 1e3
    );
    match refused {
        Err(Error::Unstable { margin, .. }) => assert!(margin < 0.0, "{margin}"),
        other => panic!("the planner should refuse it as unstable: {other:?}"),
    }
    assert!(tipping.tipped, "{tipping:?}");
    assert!(tipping.max_tilt_error > 10f64.to_radians(), "{tipping:?}");
    assert!(tipping.min_measured_margin < 0.0, "{tipping:?}");

    // 7 cm: accepted with a margin between 0.5 and 2 cm; the robot stays on its feet.
    let (accepted, standing) = case(0.07);
    eprintln!(
        "7 cm: planner {accepted:?}; tipped {}, tilt {:.1}°, smallest measured margin {:.1} mm",
        standing.tipped,
        standing.max_tilt_error.to_degrees(),
        standing.min_measured_margin * 1e3
    );
    let margin = accepted.expect("the planner accepts it");
    assert!(margin > 0.005 && margin < 0.02, "{margin}");
    assert!(!standing.tipped, "{standing:?}");
    assert!(standing.max_tilt_error < 2f64.to_radians(), "{standing:?}");
    assert!(standing.min_measured_margin > 0.0, "{standing:?}");
    for t in standing.unloaded_time.iter().flatten() {
        assert_eq!(*t, 0.0, "a support foot lost its load: {standing:?}");
    }
}
