//! Regression tests for what `cargo fuzz` found (`fuzz/run.sh`). Each case is the
//! crashing input's values, decoded; the comment says what went wrong before the fix.

use hexapose::hal::Device;
use hexapose::{
    paper_prototype, AnyProfile, Attitude, AttitudeTrajectory, DriverFault, Error, JerkLimited,
    JerkLimits, Joint, Leg, LimitKind, Linear, PaperSCurve, PeriodChoice, PlanRequest,
    PlannerConfig, PosturePlanner, Profile, Quintic, Scaled, Septic,
};
use nalgebra::Vector3;

/// A finite foot velocity of f64::MAX made `joint_rates` return `Ok([.., inf, -inf])`.
#[test]
fn huge_foot_velocity_is_an_error_not_infinite_rates() {
    let robot = hexapose::quadruped::<f64>();
    let leg = &robot.legs()[1];
    let q = Vector3::new(0.11084778229420622, 0.21212401758045063, -1.129370640492829);
    let v = Vector3::new(0.1607537956816969, 0.1842832074464027, f64::MAX);
    assert!(matches!(
        leg.joint_rates(&q, &v),
        Err(Error::NonFinite {
            what: "joint rates",
            ..
        })
    ));
    // An ordinary velocity at the same pose still works.
    let ok = leg
        .joint_rates(&q, &Vector3::new(0.1, 0.2, 0.3))
        .expect("rates");
    assert!(ok.iter().all(|x| x.is_finite()));
}

/// θ2 = θ3 = −f64::MAX: θ2 + θ3 overflowed to −∞ and the forward kinematics returned NaN.
#[test]
fn forward_kinematics_of_huge_finite_angles_is_finite() {
    let robot = paper_prototype::<f64>();
    let q = Vector3::new(3.882098286554056e-265, -f64::MAX, -f64::MAX);
    for leg in robot.legs() {
        assert!(leg.forward(&q).iter().all(|x| x.is_finite()));
        assert!(leg.jacobian(&q).iter().all(|x| x.is_finite()));
        assert!(leg.try_forward(&q).is_ok());
    }
}

/// Links of 3.4e38 m passed validation in f32, and the forward kinematics overflowed.
#[test]
fn absurd_lengths_are_refused() {
    let mut spec = paper_prototype::<f32>().specs()[0];
    spec.links.coxa = 3.4e38;
    spec.links.tibia = 3.4e38;
    assert!(matches!(
        Leg::new(spec),
        Err(Error::InvalidRobot {
            field: "coxa length",
            ..
        })
    ));
    let mut spec = paper_prototype::<f64>().specs()[0];
    spec.mount[1] = -2.0e3;
    assert!(Leg::new(spec).is_err());
    // No legged robot has a heel more than 5 m from its body centre.
    spec.mount[1] = -5.5;
    assert!(Leg::new(spec).is_err());
    spec.mount[1] = -5.0;
    assert!(Leg::new(spec).is_ok());
}

/// A paper S-curve with A = 1.7e-306 (T = 3.3e306 s) stretched to 4.5 s: the rate factor was
/// finite but k³·A was not, and the sample at t = 0 had an infinite jerk.
#[test]
fn scaling_that_overflows_the_jerk_is_refused() {
    let p = PaperSCurve::new(1.7030438914631026e-306, 0.4233615625238422).expect("valid");
    assert!(matches!(
        Scaled::new(p, 4.541695277332723),
        Err(Error::InvalidParameter { .. })
    ));
    // A sensible rescaling of the same kind still works.
    let p = PaperSCurve::new(8.0f64, 0.3).expect("paper");
    let s = Scaled::new(p, 1e-3).expect("fast");
    assert!(s.sample(0.0).jerk.is_finite());
}

/// Periods so short that 1/T, 1/T² or 1/T³ overflow gave NaN or infinite samples.
#[test]
fn periods_whose_powers_overflow_are_refused() {
    assert!(Quintic::new(2.4380845563421274e-289).is_err());
    assert!(Septic::new(2.4380845563421274e-289).is_err());
    assert!(Linear::new(5.43230922487e-312).is_err());
    for p in [
        Quintic::new(1e-90f64).map(|p| p.sample(0.0)),
        Septic::new(1e-90).map(|p| p.sample(0.0)),
    ] {
        let s = p.expect("representable");
        assert!(s.acceleration.is_finite() && s.jerk.is_finite());
    }
}

/// A 1e306 rad attitude change on an S-curve with A = 3.9e6: E⃛ = ΔE·s⃛ overflowed to −∞.
#[test]
fn attitude_changes_whose_rates_overflow_are_refused() {
    let p = PaperSCurve::new(3899796.178451626, 0.0012898368435457627).expect("valid");
    let far = Attitude::new(1e306, -1e306, 0.0);
    assert!(matches!(
        AttitudeTrajectory::new(Attitude::zero(), far, p),
        Err(Error::InvalidParameter { .. })
    ));
    let near = Attitude::new(0.1, -0.2, 0.3);
    assert!(AttitudeTrajectory::new(Attitude::zero(), near, p).is_ok());
}

/// Tiny limits in f32: v·j and a² underflowed to 0, the wrong closed-form case was taken, and
/// its peak speed broke the limit, so s(t) reached 1.8.
#[test]
fn jerk_limited_with_tiny_f32_limits_stays_in_range() {
    let lim = JerkLimits::new(9.5393905e-26f32, 3.0535831e-24, 2.1454352e-23).expect("limits");
    let p = JerkLimited::new(1.0, lim).expect("profile");
    assert!(p.reached_velocity() <= 9.5393905e-26 * 1.0001);
    let t = p.duration();
    for i in 0..=1000 {
        let s = p.sample(t * i as f32 / 1000.0);
        assert!(
            (-1e-6..=1.0 + 1e-6).contains(&s.position),
            "s({i}/1000 T) = {}",
            s.position
        );
    }
    let s = p.sample(4.1531504e24);
    assert!(s.position <= 1.0 + 1e-6, "{}", s.position);
}

/// An acceleration limit of 5e-324 (subnormal): a·u²/2 rounded to zero and s(t) reached 1.98.
#[test]
fn jerk_limited_with_subnormal_limits_is_refused() {
    let lim = JerkLimits::new(9.962615396353094, 5e-324, 0.16784924086366063).expect("limits");
    assert!(matches!(
        JerkLimited::new(1.0, lim),
        Err(Error::InvalidParameter { .. })
    ));
}

/// The planner in f32 with no motion (E_f = E_a) and a fixed period of 1e-32 s for a 1.6 s
/// profile: k² overflowed and the sampled Euler accelerations were 0·∞ = NaN.
#[test]
fn planner_refuses_a_period_whose_time_scaling_overflows() {
    let mut req = PlanRequest::<f64, 6>::paper_section5();
    req.from = Attitude::zero();
    req.to = Attitude::zero();
    let req = PlanRequest::attitude(
        req.joints.map(|q| q.map(|x| x as f32)),
        req.grounded,
        Attitude::zero(),
        Attitude::zero(),
    );
    let config = PlannerConfig {
        profile: AnyProfile::jerk_limited(4.9921494, 20.0, 50.226067).expect("valid limits"),
        period: PeriodChoice::Fixed(1.0126513e-32),
        ..PlannerConfig::new(paper_prototype::<f32>())
    };
    let err = PosturePlanner::new(config).plan(&req).expect_err("refused");
    assert!(
        matches!(err, Error::InvalidParameter { name: "period", .. }),
        "{err}"
    );
    // The same with a sane period plans, and every sample is finite.
    let config = PlannerConfig {
        period: PeriodChoice::Fixed(1.5),
        ..config
    };
    let plan = PosturePlanner::new(config).plan(&req).expect("plan");
    for i in 0..=10 {
        let s = plan.sample(1.5 * i as f32 / 10.0).expect("sample");
        assert!(s.attitude_accelerations.roll.is_finite());
    }
}

/// The linear baseline in f32 with a period of 3.9e-34 s and no motion: the report's peak
/// accelerations were 0/(T²) = 0/0 = NaN. With motion, they are +∞ (documented: s' steps).
#[test]
fn planner_report_has_no_nan_accelerations() {
    let base = PlanRequest::<f64, 6>::paper_section5();
    let req = PlanRequest::attitude(
        base.joints.map(|q| q.map(|x| x as f32)),
        base.grounded,
        Attitude::zero(),
        Attitude::zero(),
    );
    let planned = AnyProfile::linear(3.8501545e-34f32).and_then(|profile| {
        let config = PlannerConfig {
            profile,
            ..PlannerConfig::new(paper_prototype::<f32>())
        };
        PosturePlanner::new(config).plan(&req)
    });
    match planned {
        Ok(plan) => {
            for row in plan.report().peak_accelerations {
                assert!(row.iter().all(|a| !a.is_nan()), "{row:?}");
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
    let config = PlannerConfig {
        profile: AnyProfile::linear(2.0).expect("valid period"),
        period: PeriodChoice::Shortest,
        ..PlannerConfig::paper()
    };
    let plan = PosturePlanner::new(config)
        .plan(&PlanRequest::paper_section5())
        .expect("linear plan");
    for (i, row) in plan.report().peak_accelerations.iter().enumerate() {
        for &a in row.iter() {
            let a: f64 = a;
            assert!(!a.is_nan());
            if plan.roles()[i] != hexapose::LegRole::Air && a != 0.0 {
                assert_eq!(a, f64::INFINITY);
            }
        }
    }
}

/// Every error variant prints something, whatever its values (NaN and infinities included).
#[test]
fn every_error_variant_prints_with_extreme_values() {
    let x = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -0.0,
        f64::MAX,
        5e-324,
    ];
    for &v in &x {
        let errors = [
            Error::NonFinite {
                what: "x",
                leg: None,
            },
            Error::OutOfReach {
                leg: Some(1),
                distance: v,
                min: v,
                max: v,
            },
            Error::JointLimit {
                leg: Some(usize::MAX),
                joint: Joint::Tibia,
                kind: LimitKind::Acceleration,
                value: v,
                bound: v,
                time: Some(v),
            },
            Error::Singular {
                leg: None,
                value: v,
                reason: "straight knee",
            },
            Error::InvalidRobot {
                leg: Some(0),
                field: "f",
                reason: "r",
                value: v,
            },
            Error::InvalidParameter {
                name: "n",
                reason: "r",
                value: v,
            },
            Error::Degenerate { what: "w" },
            Error::TooFewSupportLegs {
                count: 0,
                required: 3,
                blocked: hexapose::BlockedLegs::NONE,
            },
            Error::Unstable {
                time: v,
                margin: v,
                threshold: v,
                support: hexapose::LegSet::EMPTY,
            },
            Error::NoFoothold { leg: 0 },
            Error::StaleSensor { age: v, max_age: v },
            Error::Driver {
                device: Device::AttitudeSensor,
                fault: DriverFault::Timeout,
            },
        ];
        for e in errors {
            assert!(!e.to_string().trim().is_empty(), "{e:?}");
        }
    }
}

/// Found by the CI fuzz run after the IK lost its normalising square root: links of 1.36e-19 m
/// in f32 made k1² + k2² underflow, and the solution's Jacobian came out infinite. Links
/// shorter than 1 mm, which no leg has, are now refused, and so are such joint limits.
#[test]
fn tiny_f32_links_are_refused() {
    use hexapose::{Error, JointLimits, Leg, LegLimits, LegSpec, LinkLengths, Side};
    let l = 1.356_315_6e-19_f32;
    let wide = JointLimits {
        min: -3.27451,
        max: -0.274_509_82,
        max_rate: 2.901_960_8,
        max_acceleration: Some(14.509_804),
    };
    let spec = LegSpec {
        mount: [0.3, 0.3, 0.0],
        mount_yaw: l,
        side: Side::Left,
        links: LinkLengths {
            coxa: l,
            femur: l,
            tibia: l,
        },
        limits: LegLimits {
            coxa: JointLimits {
                min: l,
                max: l,
                max_rate: 1.355_716e-19,
                max_acceleration: None,
            },
            femur: wide,
            tibia: wide,
        },
        zeros: hexapose::LegZeros::identity(),
    };
    let report = hexapose::RobotSpec::new([spec]).validate_all();
    let paths: Vec<String> = report.problems().map(|p| p.path().to_string()).collect();
    assert!(
        ["links.coxa", "links.femur", "links.tibia"]
            .iter()
            .all(|f| paths.contains(&format!("legs[0].{f}"))),
        "{paths:?}"
    );
    assert!(matches!(
        Leg::new(spec),
        Err(Error::InvalidRobot { field, .. }) if field.ends_with("length") || field == "side"
    ));
}

/// Found by the CI fuzz run: f32 jerk-limited limits 45 decades apart (v = 2.8e-11,
/// j = 3.5e34) lost the ramp time's digits, so the profile overshot to s = 1.77. Such limits are
/// now refused; a profile that is returned stays in [0, 1].
#[test]
fn jerk_limited_limits_decades_apart_are_refused() {
    use hexapose::{JerkLimited, JerkLimits, Profile};
    let lim = JerkLimits {
        velocity: 2.750_316_6e-11_f32,
        acceleration: 1.904_940_3e34,
        jerk: 3.487_880_7e34,
    };
    assert!(matches!(
        JerkLimited::new(1.0f32, lim),
        Err(Error::InvalidParameter { name: "limits", .. })
    ));
    // Limits a few decades apart are kept, and the profile stays in [0, 1].
    let lim = JerkLimits {
        velocity: 2.750_316_6e-3_f32,
        acceleration: 1.904_940_3e1,
        jerk: 3.487_880_7e3,
    };
    let p = JerkLimited::new(1.0f32, lim).expect("limits within f32's digits");
    let n = 2000;
    for k in 0..=n {
        let s = p.sample(p.duration() * k as f32 / n as f32).position;
        assert!((-1e-6..=1.0 + 1e-6).contains(&s), "s = {s}");
    }
    assert!((p.sample(p.duration()).position - 1.0).abs() < 1e-4);
}

/// The input classes of the `plan_json` and `robot_roundtrip` targets, as ordinary tests: text
/// that is not a plan, a plan cut short, a plan whose values were forged (a support polygon's
/// `len` past its vertices panicked in `margin` before), and robots read through every
/// serde_json entry point.
#[cfg(feature = "serde")]
mod serde_inputs {
    use hexapose::{
        corner_hexapod, paper_prototype, quadruped, AnyProfile, HexapodPlanner, PlanRequest,
        PosturePlan, Robot,
    };
    use serde_json::{json, Value};

    type Plan = PosturePlan<f64, 6, AnyProfile<f64>>;

    fn paper_json() -> String {
        let plan = HexapodPlanner::<f64>::paper()
            .plan(&PlanRequest::paper_section5())
            .expect("plans");
        serde_json::to_string(&plan).expect("serialises")
    }

    /// What the target checks of a plan that loads: finite samples, joints in their limits,
    /// and a round trip to an equal plan.
    fn plan_oracle(plan: &Plan) {
        for k in 0..=16 {
            let s = plan
                .sample(plan.period() * k as f64 / 16.0)
                .expect("samples");
            assert!(s.margin.is_finite());
            for (i, leg) in plan.robot().legs().iter().enumerate() {
                leg.check_limits(&s.legs[i].joints).expect("in its limits");
                assert!(s.legs[i].rates.iter().all(|r| r.is_finite()));
            }
        }
        let back: Plan =
            serde_json::from_str(&serde_json::to_string(plan).expect("json")).expect("back");
        assert_eq!(&back, plan);
    }

    #[test]
    fn text_that_is_no_plan_is_an_error() {
        for text in ["", "{", "null", "[]", "{}", "\u{feff}{}", "{\"config\": 3}"] {
            assert!(serde_json::from_str::<Plan>(text).is_err(), "{text:?}");
        }
        // The seed cut short anywhere is refused, never a panic.
        let json = paper_json();
        for cut in (0..json.len()).step_by(97) {
            assert!(
                serde_json::from_str::<Plan>(&json[..cut]).is_err(),
                "cut at {cut}"
            );
        }
        let plan: Plan = serde_json::from_str(&json).expect("the seed loads");
        plan_oracle(&plan);
    }

    /// Forged values of every kind are refused, and none of them panics: before, a polygon
    /// `len` of 7 in a six-legged plan loaded and `sample` indexed past the vertices.
    #[test]
    fn forged_plans_are_errors_not_panics() {
        let value: Value = serde_json::from_str(&paper_json()).expect("json");
        let edits: [(&str, Value); 8] = [
            ("/polygon/len", json!(7)),
            ("/polygon/len", json!(0)),
            ("/trajectory/profile/period", json!(0.2)),
            ("/trajectory/profile/period", json!(1e300)),
            ("/roles/0", json!("air")),
            ("/config/validation_samples", json!(3)),
            ("/request/joints/0/0", json!(1e9)),
            ("/branches/0/family", json!("behind")),
        ];
        for (at, new) in edits {
            let mut v = value.clone();
            *v.pointer_mut(at).expect(at) = new;
            let r = std::panic::catch_unwind(|| serde_json::from_value::<Plan>(v));
            match r {
                Ok(Err(e)) => assert!(!e.to_string().is_empty()),
                Ok(Ok(_)) => panic!("{at}: a forged plan loaded"),
                Err(_) => panic!("{at}: loading panicked"),
            }
        }
    }

    /// A robot that loads from a str loads alike from a reader and from a `Value`, and its
    /// serialisation loads back equal; a refused one is refused by each.
    #[test]
    fn robots_load_alike_through_every_entry_point() {
        fn check<const N: usize>(text: &str) -> Option<Robot<f64, N>> {
            let from_str = serde_json::from_str::<Robot<f64, N>>(text);
            let from_reader = serde_json::from_reader::<_, Robot<f64, N>>(text.as_bytes());
            let value: Value = serde_json::from_str(text).expect("JSON");
            let from_value = serde_json::from_value::<Robot<f64, N>>(value);
            match from_str {
                Ok(robot) => {
                    assert_eq!(from_reader.expect("reader"), robot);
                    assert_eq!(from_value.expect("value"), robot);
                    let json = serde_json::to_string(&robot).expect("json");
                    let back: Robot<f64, N> =
                        serde_json::from_reader(json.as_bytes()).expect("back");
                    assert_eq!(back, robot);
                    let toml_text = toml::to_string(&robot).expect("toml");
                    assert_eq!(
                        toml::from_str::<Robot<f64, N>>(&toml_text).expect("toml"),
                        robot
                    );
                    Some(robot)
                }
                Err(_) => {
                    assert!(from_reader.is_err(), "{text}");
                    // A `Value` keeps the last of duplicate keys: it loads exactly when the
                    // text it writes does.
                    let value: Value = serde_json::from_str(text).expect("JSON");
                    let from_text = serde_json::from_str::<Robot<f64, N>>(&value.to_string());
                    assert_eq!(from_value.ok(), from_text.ok());
                    None
                }
            }
        }
        let corner = serde_json::to_string(&corner_hexapod::<f64>()).expect("json");
        assert_eq!(check::<6>(&corner), Some(corner_hexapod()));
        let escaped = serde_json::to_string(&paper_prototype::<f64>())
            .expect("json")
            .replace("\"mount\"", "\"mou\\u006et\"");
        assert_eq!(check::<6>(&escaped), Some(paper_prototype()));
        let quad = serde_json::to_string_pretty(&quadruped::<f64>()).expect("json");
        assert_eq!(check::<4>(&quad), Some(quadruped()));
        assert_eq!(check::<6>(&quad), None);
        let broken = corner.replacen("\"femur\":", "\"femur\":-", 1);
        assert_eq!(check::<6>(&broken), None);
        // Found by the robot_roundtrip target (an oracle that was too strict): a joint given
        // twice, the first time without its `max`, is refused from the text, while a `Value`
        // of the text keeps only the second, complete one.
        let twice = corner.replacen(
            "\"tibia\":{",
            "\"tibia\":{\"min\":-1.0,\"max_rate\":1.0},\"tibia\":{",
            1,
        );
        assert_ne!(twice, corner);
        assert_eq!(check::<6>(&twice), None);
        let value: Value = serde_json::from_str(&twice).expect("JSON");
        assert_eq!(
            serde_json::from_value::<Robot<f64, 6>>(value).ok(),
            Some(corner_hexapod())
        );
    }
}
