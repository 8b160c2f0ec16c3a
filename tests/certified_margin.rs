//! The margin proof held against dense sampling, through the public API: on random maneuvers
//! (both hexapods, every profile, natural, fixed and shortest periods, turns with a translation,
//! an off-centre CoM), every accepted plan's margin, sampled at 2000 instants, is never below
//! the proven bound, which is never below the threshold; and the support feet press on the
//! ground at every instant (the normal force computed here from the sampled motion, by hand).

use hexapose::nalgebra::Vector3;
use hexapose::profile::AnyProfile;
use hexapose::{
    corner_hexapod, paper_prototype, Attitude, Error, MassProperties, PeriodChoice, PlanRequest,
    PlannerConfig, PosturePlanner,
};
use proptest::prelude::*;

fn profile(kind: u8) -> AnyProfile<f64> {
    match kind % 6 {
        0 => AnyProfile::paper(),
        1 => AnyProfile::jerk_limited(0.9, 2.5, 20.0).unwrap(),
        2 => AnyProfile::trapezoidal(1.5).unwrap(),
        3 => AnyProfile::linear(1.5).unwrap(),
        4 => AnyProfile::quintic(1.2).unwrap(),
        _ => AnyProfile::septic(1.8).unwrap(),
    }
}

fn period(kind: u8, fixed: f64) -> PeriodChoice<f64> {
    match kind % 3 {
        0 => PeriodChoice::Natural,
        1 => PeriodChoice::Fixed(fixed),
        _ => PeriodChoice::Shortest,
    }
}

/// Plans and checks densely; `Ok(true)` when a plan was accepted.
fn check(config: PlannerConfig<f64, 6>, req: PlanRequest<f64, 6>) -> Result<bool, TestCaseError> {
    let plan = match PosturePlanner::new(config).plan(&req) {
        Ok(p) => p,
        Err(
            Error::TooFewSupportLegs { .. }
            | Error::Unstable { .. }
            | Error::LiftOff { .. }
            | Error::NoFoothold { .. }
            | Error::JointLimit { .. },
        ) => return Ok(false),
        Err(e) => return Err(TestCaseError::fail(format!("unexpected refusal {e}"))),
    };
    let r = plan.report();
    prop_assert!(
        r.min_margin_bound >= config.stability_threshold,
        "bound {} below the threshold",
        r.min_margin_bound
    );
    prop_assert!(r.min_margin_bound <= r.min_margin);
    let normal = plan.ground().normal;
    let offset = config.mass.com_offset;
    let n = 2000;
    for k in 0..=n {
        let t = plan.period() * k as f64 / n as f64;
        let s = plan
            .sample(t)
            .map_err(|e| TestCaseError::fail(format!("t = {t}: {e}")))?;
        prop_assert!(
            s.margin >= r.min_margin_bound - 1e-12,
            "margin {} at t = {t} below the proven bound {}",
            s.margin,
            r.min_margin_bound
        );
        // The CoM's acceleration from the body's: a = c̈ + ω̇ × b + ω × (ω × b), b = R·c_off.
        let e = s.attitude;
        let w = e.angular_velocity(&s.attitude_rates);
        let wd = e.angular_acceleration(&s.attitude_rates, &s.attitude_accelerations);
        let b = e.matrix() * offset;
        let a = s.linear_acceleration + wd.cross(&b) + w.cross(&w.cross(&b));
        let force = (Vector3::new(0.0, 0.0, -config.gravity) - a) * config.mass.mass;
        prop_assert!(
            -normal.dot(&force) > 0.0,
            "the feet do not press on the ground at t = {t}: {}",
            -normal.dot(&force)
        );
    }
    Ok(true)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).map(|n: u32| n / 20).unwrap_or(24).max(8)
    ))]

    #[test]
    fn accepted_plans_keep_the_proven_margin_and_the_feet_pressed(
        corner in any::<bool>(),
        to in proptest::array::uniform3(-12.0f64..12.0),
        shift in proptest::array::uniform3(-0.03f64..0.03),
        offset in proptest::array::uniform3(-0.02f64..0.02),
        profile_kind in 0u8..6,
        period_kind in 0u8..3,
        fixed in 0.05f64..2.5,
    ) {
        let robot = if corner { corner_hexapod() } else { paper_prototype() };
        let config = PlannerConfig {
            profile: profile(profile_kind),
            period: period(period_kind, fixed),
            mass: MassProperties {
                com_offset: Vector3::from(offset),
                ..MassProperties::paper_default()
            },
            ..PlannerConfig::new(robot)
        };
        let req = PlanRequest::attitude(
            [Vector3::new(0.0, 0.3, -1.6); 6],
            [true; 6],
            Attitude::zero(),
            Attitude::from_degrees(to),
        )
        .translated(Vector3::from(shift));
        check(config, req)?;
    }
}

/// The paper's case at its three periods is accepted, and the proof needs few evaluations.
#[test]
fn the_paper_case_is_proven_at_every_period() {
    for period in [
        PeriodChoice::Natural,
        PeriodChoice::Fixed(1.0),
        PeriodChoice::Shortest,
    ] {
        let config = PlannerConfig {
            period,
            ..PlannerConfig::paper()
        };
        let req = PlanRequest::<f64, 6>::paper_section5();
        assert!(check(config, req).unwrap(), "{period:?}");
        let plan = PosturePlanner::new(config).plan(&req).unwrap();
        assert!(plan.report().checked_instants < 2 * config.validation_samples + 64);
    }
}

/// The proof halves only where it must: with the threshold 10 µm below the
/// Section 5 plan's smallest margin, the intervals near that minimum are halved until their
/// bound reaches the threshold (more evaluations than at the default threshold), and a threshold
/// above the smallest margin is refused where the margin dips.
#[test]
fn a_threshold_near_the_smallest_margin_is_proven_by_halving_there() {
    let req = PlanRequest::<f64, 6>::paper_section5();
    let plan = |threshold: f64| {
        PosturePlanner::new(PlannerConfig {
            stability_threshold: threshold,
            ..PlannerConfig::paper()
        })
        .plan(&req)
    };
    let easy = plan(0.01).unwrap();
    let lowest = easy.report().min_margin;
    let tight = plan(lowest - 1e-5).unwrap();
    let r = tight.report();
    assert!(
        r.min_margin_bound >= lowest - 1e-5,
        "{}",
        r.min_margin_bound
    );
    assert!(
        r.checked_instants > easy.report().checked_instants,
        "{} against {}",
        r.checked_instants,
        easy.report().checked_instants
    );
    match plan(lowest + 1e-5) {
        Err(Error::Unstable { time, margin, .. }) => {
            assert!((time - easy.report().min_margin_time).abs() < 0.1, "{time}");
            assert!(margin < lowest + 1e-5, "{margin}");
        }
        other => panic!("a threshold above the smallest margin: {other:?}"),
    }
}
