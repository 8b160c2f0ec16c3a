//! The stability margin inside the plan, as behaviour: the margin the plan samples is the
//! centre-of-pressure margin of the body in motion (its angular velocity and angular
//! acceleration included), not the static one, and a shortest-period plan that the rate limits
//! would make too fast to stay stable is slowed down until it is stable.

use hexapose::stability::{pressure_centre, BodyMotion};
use hexapose::{Error, MassProperties, PeriodChoice, PlanRequest, PlannerConfig, PosturePlanner};
use nalgebra::Vector3;

/// The paper's default body with five times its inertia: the inertial shift of the pressure
/// centre is I·ω̇/(m·g), so this makes it five times as large.
fn heavy() -> MassProperties<f64> {
    let mut mass = MassProperties::paper_default();
    mass.inertia *= 5.0;
    mass
}

/// The Section 5 maneuver at the shortest period the preset's 300°/s servos allow (0.398 s).
fn fast_config() -> PlannerConfig<f64, 6> {
    PlannerConfig {
        period: PeriodChoice::Shortest,
        mass: heavy(),
        ..PlannerConfig::paper()
    }
}

#[test]
fn the_sampled_margin_includes_the_inertial_term() {
    let config = fast_config();
    let plan = PosturePlanner::new(config)
        .plan(&PlanRequest::paper_section5())
        .expect("stable at the default threshold");
    assert!(
        plan.period() < 0.5,
        "a fast maneuver: T = {}",
        plan.period()
    );
    let polygon = plan.support_polygon();
    let ground = plan.ground();
    let mut largest_shift: f64 = 0.0;
    let n = 200;
    for k in 0..=n {
        let t = plan.period() * k as f64 / n as f64;
        let s = plan.sample(t).unwrap();
        let e = s.attitude;
        let moving = BodyMotion {
            rotation: e.matrix(),
            position: Vector3::zeros(),
            omega: e.angular_velocity(&s.attitude_rates),
            omega_dot: e.angular_acceleration(&s.attitude_rates, &s.attitude_accelerations),
            acceleration: Vector3::zeros(),
        };
        let dynamic =
            polygon.margin(&pressure_centre(ground, &config.mass, &moving, 9.81).unwrap());
        let at_rest = BodyMotion::at_rest(e.matrix());
        let fixed = polygon.margin(&pressure_centre(ground, &config.mass, &at_rest, 9.81).unwrap());
        assert!(
            (s.margin - dynamic).abs() < 1e-12,
            "t = {t}: sampled {} vs {dynamic} in motion (static {fixed})",
            s.margin
        );
        largest_shift = largest_shift.max((dynamic - fixed).abs());
    }
    // Measured: the inertial term moves the margin by up to 34.6 mm on this maneuver.
    assert!(
        largest_shift > 0.02,
        "the inertial term is only {largest_shift} m"
    );
    assert!(
        plan.report().min_margin < plan.report().static_margin - 0.02,
        "{:?}",
        plan.report()
    );
}

/// With a threshold of 40 mm, below the static margin everywhere on the path (46.3 mm) but
/// above the dynamic one at the rate-limited shortest period (11.7 mm), the shortest period is
/// lengthened by 25% steps until the plan is stable, and by no more steps than that.
#[test]
fn a_shortest_period_that_is_dynamically_unstable_is_lengthened_until_stable() {
    let threshold = 0.04;
    let config = PlannerConfig {
        stability_threshold: threshold,
        ..fast_config()
    };
    let req = PlanRequest::paper_section5();
    let plan = PosturePlanner::new(config)
        .plan(&req)
        .expect("the shortest period is lengthened, not refused");
    let shortest = plan.report().shortest_period;
    assert!(plan.report().min_margin >= threshold, "{:?}", plan.report());
    assert!(plan.report().static_margin > threshold);
    let steps = (plan.period() / shortest).ln() / 1.25f64.ln();
    assert!(
        steps.round() >= 1.0 && (steps - steps.round()).abs() < 1e-9,
        "T = {} is shortest {} times 1.25^{steps}",
        plan.period(),
        shortest
    );
    // The rate-limited shortest period itself, and one step short of the chosen one, are
    // unstable.
    for period in [shortest, plan.period() / 1.25] {
        let fixed = PlannerConfig {
            period: PeriodChoice::Fixed(period),
            ..config
        };
        match PosturePlanner::new(fixed).plan(&req) {
            Err(Error::Unstable {
                margin,
                threshold: th,
                ..
            }) => {
                assert!(margin < threshold);
                assert_eq!(th, threshold);
            }
            other => panic!("T = {period}: {other:?}"),
        }
    }
}
