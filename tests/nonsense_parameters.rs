//! Parameters no real robot has are refused, each with the field, the value and what to do:
//! link lengths and mounts beyond what a legged robot has (lengths in millimetres read as
//! metres, a femur of 5e-324 m), a side that disagrees with where the leg is mounted and points.

use hexapose::robot::MAX_LENGTH;

/// The shortest link accepted (m), `hexapose::robot::MIN_LENGTH`.
const MIN_LENGTH: f64 = 1e-3;
use hexapose::{
    corner_hexapod, paper_prototype, quadruped, Error, Hexapod, LegSpec, Robot, RobotSpec, Side,
};

/// The problems of a description, one line each, as a file's report prints them.
fn report_lines<const N: usize>(specs: [LegSpec<f64>; N]) -> Vec<String> {
    RobotSpec::new(specs)
        .validate_all()
        .problems()
        .map(|p| p.to_string())
        .collect()
}

/// The first problem of a description, as `Robot::new` reports it.
fn first_error<const N: usize>(specs: [LegSpec<f64>; N]) -> (Option<usize>, &'static str, String) {
    match Robot::new(specs) {
        Err(e @ Error::InvalidRobot { leg, field, .. }) => (leg, field, e.to_string()),
        other => panic!("expected an invalid robot, got {other:?}"),
    }
}

#[test]
fn a_subnormal_femur_is_refused() {
    let mut specs = paper_prototype::<f64>().specs();
    specs[1].links.femur = 5e-324;
    let (leg, field, text) = first_error(specs);
    assert_eq!((leg, field), (Some(2), "femur length"));
    assert!(text.contains("1 mm"), "{text}");
    assert_eq!(
        report_lines(specs),
        [
            "legs[1].links.femur: is shorter than 1 mm, which no leg's link is; lengths are in \
          metres (got 5e-324)"
        ]
    );
}

#[test]
fn links_in_millimetres_are_refused_with_the_unit_named() {
    let mut specs = paper_prototype::<f64>().specs();
    for s in &mut specs {
        s.links.coxa = 60.0;
        s.links.femur = 70.0;
        s.links.tibia = 130.0;
    }
    let (leg, field, text) = first_error(specs);
    assert_eq!((leg, field), (Some(1), "coxa length"));
    assert!(
        text.contains("millimetres") && text.contains("(got 60)"),
        "{text}"
    );
    let lines = report_lines(specs);
    // Every link of every leg, each with its path.
    assert_eq!(lines.len(), 18, "{lines:?}");
    assert_eq!(
        lines[2],
        "legs[0].links.tibia: is longer than 5 m, which no leg's link is: is it in millimetres? \
         lengths are in metres (got 130)"
    );
    for (i, leg) in lines.chunks(3).enumerate() {
        for (line, link) in leg.iter().zip(["coxa", "femur", "tibia"]) {
            assert!(
                line.starts_with(&format!("legs[{i}].links.{link}: is longer than 5 m")),
                "{line}"
            );
        }
    }
}

#[test]
fn a_mount_150_m_from_the_body_centre_is_refused() {
    for k in 0..3 {
        let mut specs = corner_hexapod::<f64>().specs();
        specs[3].mount[k] = if k == 0 { 150.0 } else { -150.0 };
        let (leg, field, text) = first_error(specs);
        assert_eq!(
            (leg, field),
            (Some(4), ["mount x", "mount y", "mount z"][k])
        );
        assert!(text.contains("millimetres"), "{text}");
        assert_eq!(
            report_lines(specs),
            [format!(
                "legs[3].mount[{k}]: is farther than 5 m from the body centre, which no leg's \
                 heel is: is it in millimetres? lengths are in metres (got {})",
                specs[3].mount[k]
            )]
        );
    }
}

#[test]
fn a_coxa_is_zero_or_at_least_a_millimetre() {
    let mut specs = quadruped::<f64>().specs();
    specs[0].links.coxa = 0.0;
    assert!(
        Robot::new(specs).is_ok(),
        "a femur on the heel axis is a real design"
    );
    specs[0].links.coxa = 1e-6;
    assert_eq!(
        report_lines(specs),
        [
            "legs[0].links.coxa: is shorter than 1 mm but not 0, which no leg's link is (0 puts \
          the femur on the heel axis); lengths are in metres (got 1e-6)"
        ]
    );
}

#[test]
fn lengths_at_the_documented_bounds_pass_and_just_beyond_them_fail() {
    assert_eq!(MAX_LENGTH, 5.0);
    assert_eq!(hexapose::robot::MIN_LENGTH, MIN_LENGTH);
    let mut specs = paper_prototype::<f64>().specs();
    specs[0].links.femur = MIN_LENGTH;
    specs[0].links.tibia = MAX_LENGTH;
    specs[0].mount = [-MAX_LENGTH, MAX_LENGTH, -MAX_LENGTH];
    specs[1].links.coxa = MIN_LENGTH;
    assert!(Robot::new(specs).is_ok());
    let mut f32_specs = paper_prototype::<f32>().specs();
    f32_specs[0].links.femur = MIN_LENGTH as f32;
    f32_specs[0].links.tibia = MAX_LENGTH as f32;
    assert!(Robot::new(f32_specs).is_ok(), "the bounds hold in f32 too");
    specs[0].links.femur = MIN_LENGTH * (1.0 - 1e-12);
    specs[0].links.tibia = MAX_LENGTH * (1.0 + 1e-12);
    specs[0].mount[1] = MAX_LENGTH * (1.0 + 1e-12);
    let lines = report_lines(specs);
    let paths: Vec<&str> = lines.iter().map(|l| l.split(':').next().unwrap()).collect();
    assert_eq!(
        paths,
        [
            "legs[0].mount[1]",
            "legs[0].links.femur",
            "legs[0].links.tibia"
        ]
    );
}

/// The paper's robot with every leg marked `right`: its left legs point left (ψ = π), so
/// θ1 > 0 would swing their feet backward, against the crate's convention.
#[test]
fn right_legs_on_the_left_of_the_paper_robot_are_refused() {
    let mut specs = paper_prototype::<f64>().specs();
    for s in &mut specs {
        s.side = Side::Right;
    }
    let (leg, field, text) = first_error(specs);
    assert_eq!((leg, field), (Some(1), "side"));
    assert!(text.contains("set `side` to `left`"), "{text}");
    let lines = report_lines(specs);
    let paths: Vec<&str> = lines.iter().map(|l| l.split(':').next().unwrap()).collect();
    assert_eq!(paths, ["legs[0].side", "legs[2].side", "legs[4].side"]);
    assert!(
        lines[0].starts_with(
            "legs[0].side: is `right`, but the heel is left of the centre line (x < 0) and the \
             leg points left (the value is its mount yaw, rad)"
        ),
        "{}",
        lines[0]
    );
}

#[test]
fn every_side_swapped_is_refused_on_the_corner_robots() {
    let swap = |s: Side| match s {
        Side::Left => Side::Right,
        Side::Right => Side::Left,
    };
    let mut hexapod = corner_hexapod::<f64>().specs();
    for s in &mut hexapod {
        s.side = swap(s.side);
    }
    let lines = report_lines(hexapod);
    assert_eq!(lines.len(), 6, "{lines:?}");
    assert!(
        lines[1].starts_with("legs[1].side: is `left`, but"),
        "{lines:?}"
    );
    assert!(lines[1].contains("set `side` to `right`"), "{lines:?}");
    let mut quad = quadruped::<f64>().specs();
    for s in &mut quad {
        s.side = swap(s.side);
    }
    assert_eq!(report_lines(quad).len(), 4);
}

/// A leg on the centre line, or one that points fore or aft, has no side to disagree with:
/// either side is accepted.
#[test]
fn centre_line_and_fore_aft_legs_take_either_side() {
    let base = paper_prototype::<f64>().specs();
    let quarter = core::f64::consts::FRAC_PI_2;
    for side in [Side::Left, Side::Right] {
        // A front leg on the centre line pointing forward, and a tail leg pointing back.
        let mut specs = base;
        specs[0].mount = [0.0, 0.12, 0.0];
        specs[0].mount_yaw = quarter;
        specs[5].mount = [0.0, -0.12, 0.0];
        specs[5].mount_yaw = -quarter;
        // A heel on the centre line whose leg points left, and a left heel whose leg points
        // forward (61° from straight out).
        specs[2].mount = [5e-4, 0.0, 0.0];
        specs[2].mount_yaw = core::f64::consts::PI;
        specs[4].mount_yaw = quarter + 29f64.to_radians();
        for k in [0, 2, 4, 5] {
            specs[k].side = side;
        }
        assert_eq!(report_lines(specs), Vec::<String>::new(), "{side:?}");
    }
}

#[test]
fn the_presets_and_the_shipped_robot_files_still_load() {
    assert!(Robot::new(paper_prototype::<f64>().specs()).is_ok());
    assert!(Robot::new(paper_prototype::<f32>().specs()).is_ok());
    assert!(Robot::new(corner_hexapod::<f64>().specs()).is_ok());
    assert!(Robot::new(corner_hexapod::<f32>().specs()).is_ok());
    assert!(Robot::new(quadruped::<f64>().specs()).is_ok());
    assert!(Robot::new(quadruped::<f32>().specs()).is_ok());
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut files = 0;
    for entry in std::fs::read_dir(dir).expect("robots/") {
        let path = entry.expect("entry").path();
        // Servo calibrations live beside the robot files; they are no robot descriptions.
        if path.to_string_lossy().ends_with(".calibration.toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("read");
        let spec: RobotSpec<f64, 6> = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => toml::from_str(&text).expect("toml"),
            Some("json") => serde_json::from_str(&text).expect("json"),
            _ => continue,
        };
        let report = spec.validate_all();
        assert!(report.is_empty(), "{}: {report}", path.display());
        let _: Hexapod<f64> = spec.into_robot().expect("valid");
        files += 1;
    }
    assert_eq!(files, 3);
}

mod stability_threshold {
    use hexapose::{Error, PlanRequest, PlannerConfig, PosturePlanner};

    fn plan_with(threshold: f64) -> Result<(), Error> {
        let config = PlannerConfig {
            stability_threshold: threshold,
            ..PlannerConfig::paper()
        };
        PosturePlanner::new(config)
            .plan(&PlanRequest::paper_section5())
            .map(|_| ())
    }

    /// The paper robot's reach: its heels at |(±0.02, ±0.1, 0)| m, plus 6 + 7 + 13 cm of links.
    fn paper_reach() -> f64 {
        (0.02f64.hypot(0.10)) + 0.06 + 0.07 + 0.13
    }

    #[test]
    fn a_negative_threshold_is_refused() {
        for threshold in [-10.0, -1e-9] {
            match plan_with(threshold) {
                Err(Error::InvalidParameter {
                    name: "stability threshold",
                    reason,
                    value,
                }) => {
                    assert_eq!(value, threshold);
                    assert!(reason.contains("outside the support polygon"), "{reason}");
                }
                other => panic!("{threshold}: {other:?}"),
            }
        }
        plan_with(0.0).expect("a zero threshold is allowed");
    }

    #[test]
    fn a_threshold_beyond_the_robots_reach_is_refused() {
        for threshold in [10.0, paper_reach() * (1.0 + 1e-9)] {
            match plan_with(threshold) {
                Err(Error::InvalidParameter {
                    name: "stability threshold",
                    reason,
                    ..
                }) => assert!(reason.contains("reach"), "{reason}"),
                other => panic!("{threshold}: {other:?}"),
            }
        }
        // At the reach itself the threshold is accepted, and the plan is unstable.
        assert!(matches!(
            plan_with(paper_reach() * (1.0 - 1e-9)),
            Err(Error::Unstable { .. })
        ));
    }

    #[test]
    fn the_quadrupeds_reach_bounds_its_threshold() {
        let robot = hexapose::quadruped::<f64>();
        let mut config = PlannerConfig::new(robot);
        config.stability_threshold = 0.5;
        let request = PlanRequest::attitude(
            [hexapose::nalgebra::Vector3::new(0.0, 0.3, -1.6); 4],
            [true; 4],
            hexapose::Attitude::zero(),
            hexapose::Attitude::from_degrees([0.0, 2.0, 0.0]),
        );
        let err = PosturePlanner::new(config)
            .plan(&request)
            .expect_err("0.5 m");
        assert!(
            matches!(
                err,
                Error::InvalidParameter {
                    name: "stability threshold",
                    ..
                }
            ),
            "{err:?}"
        );
        assert!(err.to_string().contains("(got 0.5)"), "{err}");
    }
}

mod inertia {
    use hexapose::nalgebra::{Matrix3, Rotation3, Vector3};
    use hexapose::{Error, MassProperties, PlanRequest, PlannerConfig, PosturePlanner};

    fn refusal(m: MassProperties<f64>) -> (&'static str, &'static str, f64) {
        match m.validate() {
            Err(Error::InvalidParameter {
                name,
                reason,
                value,
            }) => (name, reason, value),
            other => panic!("{m:?}: {other:?}"),
        }
    }

    /// A tensor with its principal moments `moments` along axes turned by `rotation`.
    fn tensor(moments: [f64; 3], rotation: Rotation3<f64>) -> Matrix3<f64> {
        let r = rotation.matrix();
        let t = r * Matrix3::from_diagonal(&Vector3::from(moments)) * r.transpose();
        // Exactly symmetric, as a tensor written out by hand is.
        (t + t.transpose()) / 2.0
    }

    fn turned() -> Rotation3<f64> {
        Rotation3::from_euler_angles(0.4, -0.7, 1.1)
    }

    #[test]
    fn a_tensor_that_is_not_positive_semi_definite_is_refused() {
        // Every diagonal entry positive, but a principal moment of −1 kg·m².
        let m = MassProperties {
            inertia: Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0),
            ..MassProperties::paper_default()
        };
        let (name, reason, value) = refusal(m);
        assert_eq!(name, "inertia");
        assert!(reason.contains("positive semi-definite"), "{reason}");
        assert!(reason.contains("kg·m²"), "{reason}");
        approx::assert_relative_eq!(value, -1.0, epsilon = 1e-12);
        // The same fault on turned axes, and a small negative moment.
        let m = MassProperties {
            inertia: tensor([0.02, 0.03, -1e-4], turned()),
            ..MassProperties::paper_default()
        };
        assert!(m.inertia.diagonal().iter().all(|&d| d > 0.0));
        assert_eq!(refusal(m).0, "inertia");
    }

    #[test]
    fn principal_moments_that_break_the_triangle_inequality_are_refused() {
        // I1 + I2 = 0.02 < I3 = 0.05: no mass distribution has it.
        for rotation in [Rotation3::identity(), turned()] {
            let m = MassProperties {
                inertia: tensor([0.01, 0.01, 0.05], rotation),
                ..MassProperties::paper_default()
            };
            let (name, reason, value) = refusal(m);
            assert_eq!(name, "inertia");
            assert!(reason.contains("I1 + I2 ≥ I3"), "{reason}");
            approx::assert_relative_eq!(value, -0.03, epsilon = 1e-12);
        }
    }

    /// Real bodies pass: boxes (a flat plate is the triangle inequality's equality), a rod, a
    /// point mass, turned axes, in f64 and f32.
    #[test]
    fn physical_tensors_pass() {
        let good = [
            MassProperties::<f64>::paper_default(),
            MassProperties::uniform_box(2.0, [0.12, 0.26, 0.0]),
            MassProperties::uniform_box(0.5, [0.0, 0.0, 0.3]),
            MassProperties::uniform_box(1.0, [0.0, 0.0, 0.0]),
            MassProperties {
                inertia: tensor([0.011, 0.003, 0.014], turned()),
                ..MassProperties::paper_default()
            },
            MassProperties {
                inertia: tensor([0.01, 0.02, 0.03], turned()),
                ..MassProperties::paper_default()
            },
        ];
        for m in good {
            assert_eq!(m.validate(), Ok(()), "{m:?}");
        }
        assert_eq!(MassProperties::<f32>::paper_default().validate(), Ok(()));
        assert_eq!(
            MassProperties::<f32>::uniform_box(2.0, [0.12, 0.26, 0.0]).validate(),
            Ok(())
        );
        assert_eq!(
            MassProperties::<f32>::uniform_box(7.0, [0.3, 0.3, 0.0]).validate(),
            Ok(())
        );
    }

    /// An inertia in g·cm² (10⁷ times kg·m²) with the mass in kg puts the radius of gyration
    /// hundreds of metres out.
    #[test]
    fn an_inertia_too_large_for_the_mass_is_refused() {
        let paper = MassProperties::<f64>::paper_default();
        let m = MassProperties {
            inertia: paper.inertia * 1e7,
            ..paper
        };
        let (name, reason, value) = refusal(m);
        assert_eq!(name, "inertia");
        assert!(reason.contains("radius of gyration"), "{reason}");
        approx::assert_relative_eq!(value, (paper.inertia[(2, 2)] * 1e7 / 2.0).sqrt());
        // Or a mass far too small for the body.
        let m = MassProperties {
            mass: 1e-6,
            ..paper
        };
        assert_eq!(refusal(m).0, "inertia");
    }

    #[test]
    fn a_com_offset_150_m_out_is_refused() {
        for k in 0..3 {
            let mut m = MassProperties::<f64>::paper_default();
            m.com_offset[k] = 150.0;
            let (name, reason, value) = refusal(m);
            assert_eq!((name, value), ("CoM offset", 150.0));
            assert!(reason.contains("millimetres"), "{reason}");
        }
    }

    #[test]
    fn the_planner_refuses_them() {
        let mut config = PlannerConfig::paper();
        config.mass.inertia = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        let err = PosturePlanner::new(config)
            .plan(&PlanRequest::paper_section5())
            .expect_err("not positive semi-definite");
        let text = err.to_string();
        assert!(text.contains("inertia") && text.contains("kg·m²"), "{text}");
    }
}

/// Joint limits in degrees read as radians: angles, rates and accelerations no joint has.
mod joint_limits {
    use super::{first_error, report_lines};
    use hexapose::paper_prototype;

    #[test]
    fn rate_limits_in_degrees_per_second_are_refused() {
        let mut specs = paper_prototype::<f64>().specs();
        specs[2].limits.femur.max_rate = 300.0;
        let (leg, field, text) = first_error(specs);
        assert_eq!((leg, field), (Some(3), "femur limits"));
        assert!(text.contains("max_rate_deg_s"), "{text}");
        assert_eq!(
            report_lines(specs),
            ["legs[2].limits.femur.max_rate: rate limit is above 100 rad/s, faster than any leg \
              joint turns: is it in °/s? rates are in rad/s; write `max_rate_deg_s` for degrees \
              (got 300)"]
        );
        specs[2].limits.femur.max_rate = 100.0;
        assert!(hexapose::Robot::new(specs).is_ok());
    }

    #[test]
    fn a_rate_or_acceleration_limit_no_joint_is_that_slow_is_refused() {
        let mut specs = paper_prototype::<f64>().specs();
        specs[0].limits.coxa.max_rate = 1.355_716e-19;
        specs[0].limits.tibia.max_acceleration = Some(5e-324);
        assert_eq!(
            report_lines(specs),
            [
                "legs[0].limits.coxa.max_rate: rate limit is below 0.001 rad/s (0.06°/s), slower \
                 than any joint moves; rates are in rad/s (got 1.355716e-19)",
                "legs[0].limits.tibia.max_acceleration: acceleration limit is below 0.001 \
                 rad/s², which no joint is limited to; accelerations are in rad/s² (got 5e-324)",
            ]
        );
        specs[0].limits.coxa.max_rate = 1e-3;
        specs[0].limits.tibia.max_acceleration = Some(1e-3);
        assert!(hexapose::Robot::new(specs).is_ok());
    }

    #[test]
    fn an_acceleration_limit_beyond_any_joint_is_refused() {
        let mut specs = paper_prototype::<f64>().specs();
        specs[5].limits.tibia.max_acceleration = Some(2e5);
        assert_eq!(
            report_lines(specs),
            [
                "legs[5].limits.tibia.max_acceleration: acceleration limit is above 1e5 rad/s², \
              more than any leg joint reaches: is it in °/s²? accelerations are in rad/s²; write \
              `max_acceleration_deg_s2` for degrees (got 200000)"
            ]
        );
        specs[5].limits.tibia.max_acceleration = Some(1e5);
        assert!(hexapose::Robot::new(specs).is_ok());
    }

    /// Table 2's θ1 ∈ [−30°, 30°] typed as radians: the ends are more than a turn from zero.
    #[test]
    fn angle_limits_in_degrees_are_refused() {
        let mut specs = paper_prototype::<f64>().specs();
        specs[1].limits.coxa.min = -30.0;
        specs[1].limits.coxa.max = 30.0;
        specs[1].limits.tibia.min = 0.0;
        specs[1].limits.tibia.max = 10.0;
        let (leg, field, text) = first_error(specs);
        assert_eq!((leg, field), (Some(2), "coxa limits"));
        assert!(text.contains("min_deg"), "{text}");
        assert_eq!(
            report_lines(specs),
            [
                "legs[1].limits.coxa.min: min is more than a full turn (2π rad) from zero: is it \
                 in degrees? angles are in radians; write `min_deg` for degrees (got -30)",
                "legs[1].limits.coxa.max: max is more than a full turn (2π rad) from zero: is it \
                 in degrees? angles are in radians; write `max_deg` for degrees (got 30)",
                "legs[1].limits.tibia.max: max is more than a full turn (2π rad) from zero: is it \
                 in degrees? angles are in radians; write `max_deg` for degrees (got 10)",
            ]
        );
        // A full turn either way, two turns in all, is allowed.
        let tau = std::f64::consts::TAU;
        specs[1].limits.coxa.min = -tau;
        specs[1].limits.coxa.max = tau;
        specs[1].limits.tibia.max = 0.0;
        assert!(hexapose::Robot::new(specs).is_ok());
    }
}

/// Planner settings in the wrong unit: gravity in cm/s², heights and tolerances in millimetres.
mod planner_settings {
    use hexapose::{Error, PlanRequest, PlannerConfig, PosturePlanner};

    fn refusal(config: PlannerConfig<f64, 6>) -> (&'static str, &'static str, f64) {
        match PosturePlanner::new(config).plan(&PlanRequest::paper_section5()) {
            Err(Error::InvalidParameter {
                name,
                reason,
                value,
            }) => (name, reason, value),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn gravity_in_centimetres_per_second_squared_is_refused() {
        let (name, reason, value) = refusal(PlannerConfig {
            gravity: 981.0,
            ..PlannerConfig::paper()
        });
        assert_eq!((name, value), ("gravity", 981.0));
        assert!(reason.contains("m/s²"), "{reason}");
        for gravity in [1.62, 24.8, 50.0] {
            let config = PlannerConfig {
                gravity,
                ..PlannerConfig::paper()
            };
            let planned = PosturePlanner::new(config).plan(&PlanRequest::paper_section5());
            assert!(
                !matches!(planned, Err(Error::InvalidParameter { .. })),
                "{gravity}: {planned:?}"
            );
        }
    }

    #[test]
    fn heights_and_tolerances_in_millimetres_are_refused() {
        let paper = PlannerConfig::<f64, 6>::paper;
        let cases = [
            (
                "swing height",
                PlannerConfig {
                    swing_height: 30.0,
                    ..paper()
                },
            ),
            (
                "ground tolerance",
                PlannerConfig {
                    ground_tolerance: 10.0,
                    ..paper()
                },
            ),
            (
                "air clearance",
                PlannerConfig {
                    air_clearance: 5.0,
                    ..paper()
                },
            ),
        ];
        for (field, config) in cases {
            let (name, reason, _) = refusal(config);
            assert_eq!(name, field);
            assert!(
                reason.contains("reach") && reason.contains("millimetres"),
                "{reason}"
            );
        }
        // Up to the reach they are accepted (and the plan then fails, or not, on its merits).
        let config = PlannerConfig {
            ground_tolerance: 0.3,
            ..paper()
        };
        PosturePlanner::new(config)
            .plan(&PlanRequest::paper_section5())
            .expect("a loose tolerance is allowed");
    }
}

/// Controller settings in the wrong unit: corrections in degrees, the IMU age in milliseconds.
mod controller_settings {
    use hexapose::{ControllerConfig, Error, HexapodPlanner, PlanRequest, PostureController};

    fn refusal(config: ControllerConfig<f64>) -> (&'static str, &'static str, f64) {
        let plan = HexapodPlanner::paper()
            .plan(&PlanRequest::paper_section5())
            .expect("the paper's plan");
        match PostureController::new(plan, config) {
            Err(Error::InvalidParameter {
                name,
                reason,
                value,
            }) => (name, reason, value),
            other => panic!("{:?}", other.map(|_| ())),
        }
    }

    #[test]
    fn corrections_in_degrees_are_refused() {
        let (name, reason, value) = refusal(ControllerConfig {
            max_correction: 3.0,
            ..Default::default()
        });
        assert_eq!((name, value), ("max correction", 3.0));
        assert!(reason.contains("degrees"), "{reason}");
        let (name, _, value) = refusal(ControllerConfig {
            max_integral: 2.0,
            ..Default::default()
        });
        assert_eq!((name, value), ("max integral", 2.0));
    }

    #[test]
    fn an_imu_age_in_milliseconds_is_refused() {
        let (name, reason, value) = refusal(ControllerConfig {
            max_imu_age: 50.0,
            ..Default::default()
        });
        assert_eq!((name, value), ("max IMU age", 50.0));
        assert!(reason.contains("milliseconds"), "{reason}");
    }

    #[test]
    fn settings_at_the_bounds_pass() {
        let plan = HexapodPlanner::paper()
            .plan(&PlanRequest::paper_section5())
            .expect("the paper's plan");
        let config = ControllerConfig {
            max_correction: core::f64::consts::FRAC_PI_4,
            max_integral: core::f64::consts::FRAC_PI_4,
            max_imu_age: 1.0,
            ..Default::default()
        };
        assert!(PostureController::new(plan, config).is_ok());
    }
}

#[test]
fn a_huge_value_prints_in_exponent_form_in_the_report_and_the_file_error() {
    // f64::MAX printed plainly is 309 digits; the report and a file's error give `1.7976931348623157e308`.
    let mut specs = paper_prototype::<f64>().specs();
    specs[4].limits.femur.max_rate = f64::MAX;
    specs[0].links.coxa = -1e300;
    let lines = report_lines(specs);
    assert_eq!(
        lines,
        [
            "legs[0].links.coxa: must not be negative (got -1e300)".to_string(),
            "legs[4].limits.femur.max_rate: rate limit is above 100 rad/s, faster than any leg \
             joint turns: is it in °/s? rates are in rad/s; write `max_rate_deg_s` for degrees \
             (got 1.7976931348623157e308)"
                .to_string(),
        ]
    );
    for line in &lines {
        assert!(line.len() < 300, "{line}");
    }
}
