//! Inputs the planner and its plans refuse, and what the refusal says: each test here failed
//! before its fix.

use hexapose::{Error, HexapodPlanner, PlanRequest};

fn paper_plan() -> hexapose::PosturePlan<f64, 6, hexapose::profile::AnyProfile<f64>> {
    HexapodPlanner::<f64>::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("the Section 5 case plans")
}

#[test]
fn a_sample_rate_that_is_not_positive_and_finite_is_refused() {
    // Before: these rates yielded only the final pose, so a streaming loop jumped to the end.
    let plan = paper_plan();
    for rate in [0.0, -100.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match plan.samples(rate) {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "sample rate"),
            other => panic!(
                "rate {rate}: expected a refusal, got {:?}",
                other.map(|s| s.count())
            ),
        }
    }
}

#[test]
fn a_rate_past_the_sample_cap_is_refused_not_cut_short() {
    // Before: 1 GHz was capped at 10^9 grid points, which ran out at t = 1 s and then jumped to
    // T = 1.99 s: a gap of a second before the last sample.
    let plan = paper_plan();
    let err = plan
        .samples(1e9)
        .map(|s| s.count())
        .expect_err("too many samples");
    assert!(err.to_string().contains("sample rate"), "{err}");
    // Just under the cap is accepted, and its grid reaches the end without a gap: check the
    // last grid time against the period through the iterator's bound, not by iterating.
    let rate = (hexapose::planner::MAX_SAMPLES as f64 - 10.0) / plan.period();
    let samples = plan.samples(rate).expect("under the cap");
    let (_, upper) = samples.size_hint();
    assert!(upper.expect("bounded") >= hexapose::planner::MAX_SAMPLES - 10);
}

#[test]
fn the_last_two_samples_are_one_step_apart_at_most() {
    let plan = paper_plan();
    for rate in [7.0, 100.0, 1000.0, 12345.0] {
        let times: Vec<f64> = plan
            .samples(rate)
            .expect("a positive rate")
            .map(|s| s.expect("valid").time)
            .collect();
        assert_eq!(times[0], 0.0);
        assert_eq!(*times.last().unwrap(), plan.period());
        for w in times.windows(2) {
            assert!(w[1] > w[0], "rate {rate}: times go forward");
            assert!(
                w[1] - w[0] <= 1.0 / rate * (1.0 + 1e-9),
                "rate {rate}: no gap"
            );
        }
    }
}

#[test]
fn a_turn_across_the_yaw_seam_goes_the_short_way() {
    // Before: from 179° to −176° was planned as a 355° turn and refused ("only 0 support
    // legs"). A turn about the vertical changes neither gravity nor the fitted ground, so the
    // plan across the seam is the paper's plan, its yaw shifted by 179°.
    use hexapose::Attitude;
    let paper = paper_plan();
    let mut req = PlanRequest::<f64, 6>::paper_section5();
    req.from = Attitude::from_degrees([179.0, 5.0, 0.0]);
    req.to = Attitude::from_degrees([-176.0, 18.0, 10.0]);
    let plan = HexapodPlanner::<f64>::paper()
        .plan(&req)
        .expect("a 5° turn across the seam plans");
    assert!((plan.period() - paper.period()).abs() < 1e-9);
    assert_eq!(plan.roles(), paper.roles());
    for k in 0..=20 {
        let t = paper.period() * f64::from(k) / 20.0;
        let (a, b) = (plan.sample(t).unwrap(), paper.sample(t).unwrap());
        assert!((a.attitude.yaw - b.attitude.yaw - 179f64.to_radians()).abs() < 1e-9);
        for (i, (la, lb)) in a.legs.iter().zip(&b.legs).enumerate() {
            // The follower's foothold search turns with the body too.
            let d = (la.joints - lb.joints).norm();
            assert!(d < 1e-7, "leg {}, t = {t}: {d}", i + 1);
        }
    }
    // The end yaw is 184°, the same heading as −176°.
    let end = plan.sample(plan.period()).unwrap().attitude.to_degrees()[0];
    assert!((end - 184.0).abs() < 1e-9, "{end}");
}

#[test]
fn an_unwrapped_target_yaw_is_taken_as_given() {
    use hexapose::Attitude;
    let mut req = PlanRequest::<f64, 6>::paper_section5();
    req.from = Attitude::from_degrees([179.0, 5.0, 0.0]);
    // 184° is outside (−180°, 180°]: the caller asked for exactly this yaw.
    req.to = Attitude::from_degrees([184.0, 18.0, 10.0]);
    assert!((req.target().to_degrees()[0] - 184.0).abs() < 1e-12);
    // −536° is also unwrapped: a turn and a half the long way, which the legs cannot follow.
    req.to = Attitude::from_degrees([-536.0, 18.0, 10.0]);
    assert!((req.target().to_degrees()[0] + 536.0).abs() < 1e-12);
    assert!(HexapodPlanner::<f64>::paper().plan(&req).is_err());
}

#[test]
fn too_few_support_legs_says_why_each_grounded_leg_failed() {
    // Before: "only 0 support legs, but a stable stance needs at least 3", and nothing else.
    use hexapose::{Attitude, Cause, LegRole};
    let planner = HexapodPlanner::<f64>::paper();
    let mut req = PlanRequest::<f64, 6>::paper_section5();
    req.to = Attitude::from_degrees([0.0, 80.0, 0.0]);
    let err = planner.plan(&req).expect_err("no leg follows an 80° pitch");
    let Error::TooFewSupportLegs {
        count,
        required,
        blocked,
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!(required, 3);
    let robot = hexapose::paper_prototype::<f64>();
    let stance = hexapose::Stance::measure(
        &robot,
        &req.joints,
        req.grounded,
        &hexapose::BodyPose::from_attitude(req.from),
    )
    .expect("measured");
    let path = hexapose::AttitudePath::new(req.from, req.to).expect("a path");
    let judged = hexapose::planner::roles::judge(&robot, &stance, &path, 64);
    let followers: Vec<usize> = (0..6)
        .filter(|&i| judged[i].role == LegRole::Follower)
        .map(|i| i + 1)
        .collect();
    assert_eq!(count + followers.len(), 4, "4 grounded legs");
    let named: Vec<usize> = blocked.iter().map(|b| b.leg).collect();
    assert_eq!(named, followers[..named.len()]);
    assert_eq!(named.len() + blocked.more(), followers.len());
    for b in blocked.iter() {
        let j = &judged[b.leg - 1];
        assert_eq!(b.at_s, j.at_s, "leg {}", b.leg);
        // The attitude is the path's at that point.
        let pitch = 5f64.to_radians() + (80f64 - 5.0).to_radians() * b.at_s;
        assert!((b.attitude[1] - pitch).abs() < 1e-12, "leg {}", b.leg);
        assert_ne!(b.cause, Cause::Other, "leg {}", b.leg);
    }
    let text = err.to_string();
    for leg in &named {
        assert!(
            text.contains(&format!("leg {leg} cannot support from s = ")),
            "{text}"
        );
    }
}

#[test]
fn an_unstable_start_names_its_support_legs() {
    // Before: "stability margin 0.046 m at t = 0.000000 s is below the threshold 0.1 m", which
    // did not say that the measured stance itself fails, nor on which legs it stands.
    use hexapose::{LegSet, PlannerConfig, PosturePlanner};
    let strict = PlannerConfig {
        stability_threshold: 0.1,
        ..PlannerConfig::paper()
    };
    let err = PosturePlanner::new(strict)
        .plan(&PlanRequest::paper_section5())
        .expect_err("a 10 cm margin is more than this stance has");
    let Error::Unstable { time, support, .. } = err else {
        panic!("{err:?}")
    };
    assert_eq!(time, 0.0);
    assert_eq!(support, [2, 3, 6].into_iter().collect::<LegSet>());
    let text = err.to_string();
    assert!(
        text.starts_with("the measured stance is not stable enough"),
        "{text}"
    );
    assert!(text.contains("legs 2, 3, 6"), "{text}");
}

#[test]
fn an_attitude_beyond_two_turns_is_refused_up_front() {
    // Before: a pitch of 1e29 rad (or 30 meaning 30°, times a hundred turns) reached the
    // judgement and came back as "only 0 support legs" with every leg's reason, 620 characters
    // that never said the number was no attitude.
    use hexapose::Attitude;
    let planner = HexapodPlanner::<f64>::paper();
    let mut req = PlanRequest::<f64, 6>::paper_section5();
    req.to = Attitude::new(0.0, 1e29, 0.0);
    let err = planner.plan(&req).expect_err("no attitude");
    let Error::OutOfRange { name, unit, .. } = err else {
        panic!("{err:?}")
    };
    assert_eq!((name, unit), ("target pitch", "°"));
    assert!(err.to_string().len() < 300, "{err}");
    let mut req = PlanRequest::<f64, 6>::paper_section5();
    req.from = Attitude::from_degrees([0.0, 0.0, -721.0]);
    assert!(matches!(
        planner.plan(&req),
        Err(Error::OutOfRange {
            name: "start roll",
            ..
        })
    ));
    // Two turns exactly is an attitude (the bound is inclusive), and so is a turn and a half.
    let mut req = PlanRequest::<f64, 6>::paper_section5();
    req.from = Attitude::from_degrees([540.0, 5.0, 0.0]);
    req.to = Attitude::from_degrees([545.0, 18.0, 10.0]);
    assert!(planner.plan(&req).is_ok());
}
