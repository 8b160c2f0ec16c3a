//! Legs in the air hold their joints while the body turns, so their feet move with the body:
//! every such foot must stay above the ground along the whole path (by the configured
//! clearance), proven like the joint limits, or the request is refused naming the leg.

use hexapose::nalgebra::Vector3;
use hexapose::{paper_prototype, Attitude, Error, PlanRequest, PlannerConfig, PosturePlanner};

fn standing() -> PlanRequest<f64, 6> {
    PlanRequest::attitude(
        [Vector3::new(0.0, 0.2, -1.6); 6],
        [true; 6],
        Attitude::zero(),
        Attitude::from_degrees([2.0, 3.0, 2.0]),
    )
}

/// A leg flagged as in the air whose foot stands where the grounded feet do (on the ground)
/// used to be accepted; it is refused at the start of the path.
#[test]
fn an_air_leg_standing_on_the_ground_is_refused() {
    let mut req = standing();
    req.grounded[3] = false;
    match PosturePlanner::new(PlannerConfig::paper()).plan(&req) {
        Err(Error::GroundContact {
            leg: 4,
            height,
            at_s,
            ..
        }) => {
            // On the ground at the start, so within a millimetre of it where the proof looks.
            assert!(height.abs() < 1e-3, "{height}");
            assert!(at_s < 0.05, "{at_s}");
        }
        other => panic!("{other:?}"),
    }
}

/// A lifted leg on the side the body rolls down towards: clear at the start, its foot comes
/// down onto the ground part-way along the path.
#[test]
fn an_air_leg_the_body_lowers_onto_the_ground_is_refused() {
    let robot = paper_prototype::<f64>();
    let mut req = standing();
    req.grounded[1] = false;
    // Lifted 1 cm: the femur raised until the foot is 1 cm above the others.
    let ground = robot.legs()[1].forward(&req.joints[1]).z;
    let mut q = req.joints[1];
    while robot.legs()[1].forward(&q).z < ground + 0.01 {
        q.y += 1e-4;
    }
    req.joints[1] = q;
    let config = PlannerConfig::paper();
    // Which way lowers leg 2 (front right)? Try both rolls and pitches; one must.
    let mut refused = None;
    for to in [
        [0.0, -8.0, 8.0],
        [0.0, 8.0, 8.0],
        [0.0, -8.0, -8.0],
        [0.0, 8.0, -8.0],
    ] {
        req.to = Attitude::from_degrees(to);
        if let Err(Error::GroundContact {
            leg, at_s, height, ..
        }) = PosturePlanner::new(config).plan(&req)
        {
            refused = Some((leg, at_s, height));
        }
    }
    let (leg, at_s, height) = refused.expect("one of the turns lowers the lifted foot");
    assert_eq!(leg, 2);
    assert!(at_s > 0.0 && at_s < 1.0, "{at_s}");
    assert!(height <= 0.0, "{height}");
}

/// The paper's case holds legs 4 and 5 in the air: the report gives a proven lower bound of
/// their feet's height, and a clearance above it refuses the plan.
#[test]
fn the_paper_case_reports_how_high_its_air_feet_stay() {
    let req = PlanRequest::<f64, 6>::paper_section5();
    let plan = PosturePlanner::new(PlannerConfig::paper())
        .plan(&req)
        .expect("plans");
    let (low, leg) = plan.report().min_air_height.expect("two legs in the air");
    assert!(leg == 4 || leg == 5);
    assert!(low > 0.0);
    // Sampling agrees: the lowest air foot, sampled densely, is no lower than the bound.
    let ground = plan.ground();
    let n = 20_000;
    let lowest = (0..=n)
        .map(|k| {
            plan.sample(plan.period() * k as f64 / n as f64)
                .expect("maps")
        })
        .flat_map(|s| [s.feet[3], s.feet[4]])
        .map(|f| ground.height_of(&f))
        .fold(f64::INFINITY, f64::min);
    assert!(
        low <= lowest + 1e-12,
        "bound {low} over the sampled {lowest}"
    );
    let strict = PlannerConfig {
        air_clearance: lowest + 0.001,
        ..PlannerConfig::paper()
    };
    assert!(matches!(
        PosturePlanner::new(strict).plan(&req),
        Err(Error::GroundContact { .. })
    ));
}
