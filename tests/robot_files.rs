//! The shipped robot files load, equal the presets, and a broken file reports every problem at
//! once with its path; angles load from degrees as well as radians; saved robots load back equal.
//!
//! The parts that go through `RobotSpec` and a parser (dev-dependencies) run in every
//! `cargo test`; the convenience loaders (`Robot::from_json_str`, `from_toml_str`, `load`) need
//! `--features json,toml`.

use hexapose::{corner_hexapod, paper_prototype, Hexapod, LegSpec, Robot, RobotSpec};
use proptest::prelude::*;

const PAPER_TOML: &str = include_str!("../robots/paper_prototype.toml");
const PAPER_DEG_TOML: &str = include_str!("../robots/paper_prototype_deg.toml");
const CORNER_JSON: &str = include_str!("../robots/corner_hexapod.json");
const BROKEN_TOML: &str = include_str!("data/broken_paper.toml");
const BROKEN_JSON: &str = include_str!("data/broken_corner.json");

/// Every number of two leg descriptions agrees within `tol`, and the sides match.
fn assert_leg_close(a: &LegSpec<f64>, b: &LegSpec<f64>, tol: f64, what: &str) {
    let nums = |s: &LegSpec<f64>| {
        let l = &s.limits;
        let mut v = vec![s.mount[0], s.mount[1], s.mount[2], s.mount_yaw];
        v.extend([s.links.coxa, s.links.femur, s.links.tibia]);
        for j in [&l.coxa, &l.femur, &l.tibia] {
            v.extend([j.min, j.max, j.max_rate, j.max_acceleration.unwrap_or(-1.0)]);
        }
        v
    };
    assert_eq!(a.side, b.side, "{what}: side");
    for (k, (x, y)) in nums(a).into_iter().zip(nums(b)).enumerate() {
        assert!((x - y).abs() <= tol, "{what}: value {k}: {x} vs {y}");
    }
}

fn assert_robot_close(a: &Hexapod<f64>, b: &Hexapod<f64>, what: &str) {
    for (i, (x, y)) in a.legs().iter().zip(b.legs()).enumerate() {
        assert_leg_close(x.spec(), y.spec(), 1e-12, &format!("{what} legs[{i}]"));
    }
}

#[test]
fn paper_toml_is_the_paper_preset() {
    let spec: RobotSpec<f64, 6> = toml::from_str(PAPER_TOML).expect("parses");
    let robot = spec.into_robot().expect("valid");
    assert_robot_close(&robot, &paper_prototype(), "paper_prototype.toml");
    // The same file in f32.
    let spec: RobotSpec<f32, 6> = toml::from_str(PAPER_TOML).expect("parses as f32");
    assert_eq!(
        spec.into_robot().expect("valid f32"),
        paper_prototype::<f32>()
    );
}

#[test]
fn corner_json_is_the_corner_preset() {
    let spec: RobotSpec<f64, 6> = serde_json::from_str(CORNER_JSON).expect("parses");
    let robot = spec.into_robot().expect("valid");
    assert_robot_close(&robot, &corner_hexapod(), "corner_hexapod.json");
    // A validating `Robot` deserialises from the same text.
    let direct: Hexapod<f64> = serde_json::from_str(CORNER_JSON).expect("robot");
    assert_eq!(direct, robot);
}

#[test]
fn presets_round_trip_through_both_formats() {
    for preset in [paper_prototype::<f64>(), corner_hexapod()] {
        let spec = RobotSpec::from(preset);
        let json = serde_json::to_string(&spec).expect("json");
        let back: RobotSpec<f64, 6> = serde_json::from_str(&json).expect("json back");
        assert_eq!(back, spec);
        let toml_text = toml::to_string(&spec).expect("toml");
        let back: RobotSpec<f64, 6> = toml::from_str(&toml_text).expect("toml back");
        assert_eq!(back.into_robot().expect("valid"), preset);
    }
}

/// A validating `Robot` reads keys the parser hands over as owned strings as well as borrowed
/// ones: from a reader, from a `serde_json::Value`, and a key with an escape in it, which the
/// parser must unescape into a buffer of its own; in TOML too. Each refuses an invalid value
/// the same way.
#[test]
fn robot_deserialises_from_owned_keys() {
    let robot = corner_hexapod::<f64>();
    let json = serde_json::to_string(&robot).expect("json");
    let from_reader: Hexapod<f64> = serde_json::from_reader(json.as_bytes()).expect("from_reader");
    assert_eq!(from_reader, robot);
    let value = serde_json::to_value(robot).expect("value");
    let from_value: Hexapod<f64> = serde_json::from_value(value.clone()).expect("from_value");
    assert_eq!(from_value, robot);
    // "l\u0065gs" is "legs" and "mou\u006et" is "mount", each spelt with an escape.
    let escaped = json
        .replace("\"legs\"", "\"l\\u0065gs\"")
        .replace("\"mount\"", "\"mou\\u006et\"");
    assert!(escaped.contains("\"mou\\u006et\":"), "{escaped}");
    let from_escaped: Hexapod<f64> = serde_json::from_str(&escaped).expect("escaped keys");
    assert_eq!(from_escaped, robot);
    let from_toml: Hexapod<f64> =
        toml::from_str(&toml::to_string(&robot).expect("toml")).expect("from toml");
    assert_eq!(from_toml, robot);
    let toml_escaped: Hexapod<f64> = toml::from_str(
        &toml::to_string(&robot)
            .expect("toml")
            .replace("[[legs]]", "[[\"l\\u0065gs\"]]"),
    )
    .expect("escaped toml key");
    assert_eq!(toml_escaped, robot);
    // A `Robot` reads what a `RobotSpec` reads: any angle in degrees too.
    let degrees = json.replacen(
        &format!("\"min\":{}", robot.legs()[0].limits().coxa.min),
        "\"min_deg\":-60",
        1,
    );
    assert_ne!(degrees, json);
    let from_degrees: Hexapod<f64> = serde_json::from_str(&degrees).expect("degrees");
    assert_eq!(
        from_degrees.legs()[0].limits().coxa.min,
        (-60f64).to_radians()
    );
    // The owned paths validate as the borrowed one does.
    let mut bad = value;
    bad["legs"][4]["links"]["tibia"] = serde_json::json!(-0.1);
    let err = serde_json::from_value::<Hexapod<f64>>(bad.clone()).expect_err("invalid");
    assert!(
        err.to_string()
            .contains("legs[4].links.tibia: must be positive (got -0.1)"),
        "{err}"
    );
    let text = serde_json::to_string(&bad).expect("json");
    let err = serde_json::from_reader::<_, Hexapod<f64>>(text.as_bytes()).expect_err("invalid");
    assert!(err.to_string().contains("legs[4].links.tibia"), "{err}");
}

const BROKEN_TOML_PATHS: [&str; 6] = [
    "legs[0].links.femur: must be positive (got -0.07)",
    "legs[2].mount[1]: is not finite (got inf)",
    "legs[2].mount_yaw: must be finite and within [-2π, 2π] (got 7)",
    "legs[3].limits.tibia: min must not exceed max (got 0.5)",
    "legs[5].limits.coxa.max_rate: rate limit must be positive and finite (got NaN)",
    "legs[5].limits.femur.max_acceleration: acceleration limit must be positive and finite (got -1)",
];

const BROKEN_JSON_PATHS: [&str; 3] = [
    "legs[1].limits.coxa: min must not exceed max (got 1.5)",
    "legs[4].links.tibia: must be positive (got -0.133)",
    "legs[4].limits.tibia.max_rate: rate limit must be positive and finite (got 0)",
];

#[test]
fn broken_files_report_every_problem_with_its_path() {
    let spec: RobotSpec<f64, 6> = toml::from_str(BROKEN_TOML).expect("parses");
    let report = spec.validate_all();
    let lines: Vec<String> = report.problems().map(|p| p.to_string()).collect();
    assert_eq!(lines, BROKEN_TOML_PATHS);
    assert_eq!(report.len(), 6);
    let text = report.to_string();
    assert!(
        text.starts_with("6 problems in the robot description:"),
        "{text}"
    );
    // Robot::new stops at the first problem; it is the report's first, 1-based leg.
    let first = report.first().expect("first");
    assert_eq!(
        Robot::new(spec.legs).expect_err("invalid"),
        first.to_error()
    );
    assert_eq!(first.leg_number(), 1);

    let spec: RobotSpec<f64, 6> = serde_json::from_str(BROKEN_JSON).expect("parses");
    let lines: Vec<String> = spec
        .validate_all()
        .problems()
        .map(|p| p.to_string())
        .collect();
    assert_eq!(lines, BROKEN_JSON_PATHS);
    // The validating `Robot` deserialiser reports them all too.
    let err = serde_json::from_str::<Hexapod<f64>>(BROKEN_JSON)
        .expect_err("invalid")
        .to_string();
    for line in BROKEN_JSON_PATHS {
        assert!(err.contains(line), "{err} lacks {line}");
    }
}

#[test]
fn shape_errors_come_from_the_parser() {
    // Five legs for a hexapod.
    let spec: Result<RobotSpec<f64, 5>, _> = serde_json::from_str(CORNER_JSON);
    assert!(spec
        .expect_err("six legs")
        .to_string()
        .contains("exactly 5"));
    // A misspelt optional field is refused, not ignored.
    let typo = PAPER_TOML.replacen(
        "max_rate = 5.235987755982989 }",
        "max_rate = 5.2, max_acceleraton = 9.0 }",
        1,
    );
    let err = toml::from_str::<RobotSpec<f64, 6>>(&typo)
        .expect_err("typo")
        .to_string();
    assert!(err.contains("max_acceleraton"), "{err}");
    let err = serde_json::from_str::<RobotSpec<f64, 6>>(r#"{"legs": [], "name": "x"}"#)
        .expect_err("shape")
        .to_string();
    assert!(!err.is_empty());
}

#[test]
fn degree_file_is_the_paper_preset() {
    let spec: RobotSpec<f64, 6> = toml::from_str(PAPER_DEG_TOML).expect("parses");
    let robot = spec.into_robot().expect("valid");
    // To the last bit: the preset is built from the same degrees with `f64::to_radians`.
    assert_eq!(robot, paper_prototype());
    // And within 1e-15 rad of its radian twin, the hand-written file.
    let twin: RobotSpec<f64, 6> = toml::from_str(PAPER_TOML).expect("radians");
    for (i, (a, b)) in robot.specs().iter().zip(&twin.legs).enumerate() {
        assert_leg_close(a, b, 1e-15, &format!("degree twin legs[{i}]"));
    }
    let spec: RobotSpec<f32, 6> = toml::from_str(PAPER_DEG_TOML).expect("parses as f32");
    assert_eq!(
        spec.into_robot().expect("valid f32"),
        paper_prototype::<f32>()
    );
    // The same description as JSON (any serde format reads the degree names).
    let value: toml::Value = toml::from_str(PAPER_DEG_TOML).expect("value");
    let json = serde_json::to_string(&value).expect("json");
    assert!(json.contains("\"min_deg\":-30"), "{json}");
    let spec: RobotSpec<f64, 6> = serde_json::from_str(&json).expect("json parses");
    assert_eq!(spec.into_robot().expect("valid"), paper_prototype());
}

/// The corner preset's JSON with the `remove` keys taken out of leg 0's limits of `joint` (of
/// leg 0 itself when `joint` is empty) and the fields of the object `insert` put in.
fn corner_with(joint: &str, remove: &[&str], insert: serde_json::Value) -> String {
    let mut value: serde_json::Value = serde_json::from_str(CORNER_JSON).expect("json");
    let leg = &mut value["legs"][0];
    let table = if joint.is_empty() {
        leg.as_object_mut().expect("leg")
    } else {
        leg["limits"][joint].as_object_mut().expect("joint")
    };
    for key in remove {
        table.remove(*key);
    }
    for (k, v) in insert.as_object().expect("fields") {
        table.insert(k.clone(), v.clone());
    }
    serde_json::to_string(&value).expect("json")
}

proptest! {
    /// `x_deg` reads as exactly `x.to_radians()`, for every angle, in f64 and f32.
    #[test]
    fn degrees_convert_exactly(
        x in prop_oneof![
            -720.0f64..720.0,
            Just(0.1 + 0.2),
            Just(1e-7),
            Just(-80.0),
            Just(-1.3962634015954636),
            Just(359.99999999999994),
        ]
    ) {
        let fields = [
            ("", "mount_yaw", "mount_yaw_deg"),
            ("femur", "min", "min_deg"),
            ("tibia", "max", "max_deg"),
            ("coxa", "max_rate", "max_rate_deg_s"),
            ("femur", "max_acceleration", "max_acceleration_deg_s2"),
        ];
        for (joint, rad, deg) in fields {
            let text = corner_with(joint, &[rad], serde_json::json!({ deg: x }));
            let spec: RobotSpec<f64, 6> = serde_json::from_str(&text).expect("reads");
            let spec32: RobotSpec<f32, 6> = serde_json::from_str(&text).expect("reads f32");
            let got = |s: &LegSpec<f64>| match rad {
                "mount_yaw" => s.mount_yaw,
                "min" => s.limits.femur.min,
                "max" => s.limits.tibia.max,
                "max_rate" => s.limits.coxa.max_rate,
                _ => s.limits.femur.max_acceleration.expect("given"),
            };
            let s = &spec32.legs[0];
            let got32 = match rad {
                "mount_yaw" => s.mount_yaw,
                "min" => s.limits.femur.min,
                "max" => s.limits.tibia.max,
                "max_rate" => s.limits.coxa.max_rate,
                _ => s.limits.femur.max_acceleration.expect("given"),
            };
            prop_assert_eq!(got(&spec.legs[0]), x.to_radians(), "{}", deg);
            prop_assert_eq!(got32, x.to_radians() as f32, "{} (f32)", deg);
            // Every other leg and field is untouched.
            let corner = RobotSpec::from(corner_hexapod::<f64>());
            prop_assert_eq!(&spec.legs[1..], &corner.legs[1..]);
        }
    }
}

#[test]
fn both_or_neither_form_is_refused_by_serde() {
    let both = corner_with("coxa", &[], serde_json::json!({ "min_deg": -60 }));
    let err = serde_json::from_str::<RobotSpec<f64, 6>>(&both)
        .expect_err("both forms")
        .to_string();
    assert!(
        err.contains("both `min` (radians) and `min_deg` (degrees) are given; keep one"),
        "{err}"
    );
    let neither = corner_with("", &["mount_yaw"], serde_json::json!({}));
    let err = serde_json::from_str::<RobotSpec<f64, 6>>(&neither)
        .expect_err("neither form")
        .to_string();
    assert!(
        err.contains("missing field `mount_yaw` (radians) or `mount_yaw_deg` (degrees)"),
        "{err}"
    );
    // An optional angle given as null in one form and as a number in the other is given once.
    let once = corner_with(
        "tibia",
        &[],
        serde_json::json!({ "max_acceleration": null, "max_acceleration_deg_s2": 1000 }),
    );
    let spec: RobotSpec<f64, 6> = serde_json::from_str(&once).expect("given once");
    assert_eq!(
        spec.legs[0].limits.tibia.max_acceleration,
        Some(1000f64.to_radians())
    );
    // A duplicate degree key is refused like any duplicate.
    let dup = corner_with("coxa", &["min"], serde_json::json!({ "min_deg": -60 })).replacen(
        "\"min_deg\"",
        "\"min_deg\":1,\"min_deg\"",
        1,
    );
    let err = serde_json::from_str::<RobotSpec<f64, 6>>(&dup).expect_err("duplicate");
    assert!(
        err.to_string().contains("duplicate field `min_deg`"),
        "{err}"
    );
}

#[cfg(all(feature = "json", feature = "toml"))]
mod loaders {
    use super::*;
    use hexapose::robot::LoadError;

    fn repo(path: &str) -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
    }

    #[test]
    fn load_picks_the_format_by_extension() {
        let paper = Hexapod::<f64>::load(repo("robots/paper_prototype.toml")).expect("toml");
        assert_robot_close(&paper, &paper_prototype(), "load toml");
        let corner = Hexapod::<f64>::load(repo("robots/corner_hexapod.json")).expect("json");
        assert_robot_close(&corner, &corner_hexapod(), "load json");
        assert!(matches!(
            Hexapod::<f64>::load(repo("robots/nothing.toml")),
            Err(LoadError::Read { .. })
        ));
        assert!(matches!(
            Hexapod::<f64>::load(repo("Cargo.lock")),
            Err(LoadError::UnknownFormat { .. })
        ));
    }

    #[test]
    fn loaders_report_every_problem() {
        match Hexapod::<f64>::from_toml_str(BROKEN_TOML) {
            Err(LoadError::Invalid(report)) => {
                let lines: Vec<String> = report.problems().map(|p| p.to_string()).collect();
                assert_eq!(lines, BROKEN_TOML_PATHS);
            }
            other => panic!("{other:?}"),
        }
        let err = Hexapod::<f64>::from_json_str(BROKEN_JSON).expect_err("invalid");
        let text = err.to_string();
        assert!(text.starts_with("3 problems"), "{text}");
        for line in BROKEN_JSON_PATHS {
            assert!(text.contains(line), "{text}");
        }
        let err = Hexapod::<f64>::from_toml_str("legs = 3").expect_err("shape");
        assert_eq!(
            err.to_string(),
            "1 problem with the shape of the TOML robot description:\n  \
             legs: expected a list of legs, found a number"
        );
        let err = Hexapod::<f64>::from_toml_str("legs = [").expect_err("syntax");
        assert!(
            matches!(err, LoadError::Parse { format: "TOML", .. }),
            "{err:?}"
        );
        assert!(err
            .to_string()
            .starts_with("not a valid TOML robot description"));
        let err = Hexapod::<f64>::from_json_str("{").expect_err("syntax");
        assert!(err.to_string().contains("line 1"), "{err}");
    }

    /// A byte-order mark before a JSON description is skipped, as the TOML parser skips one
    /// before a TOML description: a file saved by an editor that writes one loads either way.
    #[test]
    fn a_byte_order_mark_is_skipped_in_both_formats() {
        let robot = corner_hexapod::<f64>();
        let json = format!("\u{feff}{}", robot.to_json_string().expect("json"));
        assert_eq!(
            Hexapod::<f64>::from_json_str(&json).expect("json with a BOM"),
            robot
        );
        let toml_text = format!("\u{feff}{}", robot.to_toml_string().expect("toml"));
        assert_eq!(
            Hexapod::<f64>::from_toml_str(&toml_text).expect("toml with a BOM"),
            robot
        );
        let dir = std::env::temp_dir().join(format!("hexapose-bom-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        for (name, text) in [("robot.json", &json), ("robot.toml", &toml_text)] {
            let path = dir.join(name);
            std::fs::write(&path, text).expect("write");
            assert_eq!(Hexapod::<f64>::load(&path).expect(name), robot, "{name}");
        }
        std::fs::remove_dir_all(&dir).expect("clean up");
        // The mark is skipped once, at the start only: anywhere else it is not JSON.
        let inside = robot
            .to_json_string()
            .expect("json")
            .replacen('{', "{\u{feff}", 1);
        assert!(Hexapod::<f64>::from_json_str(&inside).is_err());
        // Its shape problems are still reported, with their paths.
        let misshapen = format!("\u{feff}{}", r#"{"legs": 3}"#);
        let err = Hexapod::<f64>::from_json_str(&misshapen).expect_err("misshapen");
        assert!(matches!(err, LoadError::Shape { .. }), "{err:?}");
    }

    const MISSHAPEN_TOML: &str = include_str!("data/misshapen_paper.toml");

    /// Every shape mistake in the file, in the schema's order (top level last).
    const MISSHAPEN_TOML_PROBLEMS: [&str; 6] = [
        "legs[0].limits.coxa.max_acceleraton: unknown field; expected one of min, min_deg, max, \
         max_deg, max_rate, max_rate_deg_s, max_acceleration, max_acceleration_deg_s2",
        "legs[1].mount_yaw: missing; give `mount_yaw` in radians or `mount_yaw_deg` in degrees",
        "legs[2].side: expected \"left\" or \"right\", found \"up\"",
        "legs[3].mount: expected 3 numbers, found 2 items",
        "legs[4].links.femur: expected a number, found a string",
        "name: unknown field; expected only `legs`",
    ];

    fn shape_problems<T: std::fmt::Debug, const N: usize>(err: LoadError<T, N>) -> Vec<String> {
        match err {
            LoadError::Shape { problems, .. } => problems.iter().map(ToString::to_string).collect(),
            other => panic!("not a shape error: {other:?}"),
        }
    }

    #[test]
    fn every_shape_problem_is_reported_with_its_path() {
        let err = Hexapod::<f64>::from_toml_str(MISSHAPEN_TOML).expect_err("misshapen");
        let text = err.to_string();
        assert!(
            text.starts_with("6 problems with the shape of the TOML robot description:"),
            "{text}"
        );
        assert_eq!(shape_problems(err), MISSHAPEN_TOML_PROBLEMS);
        // The plain serde parser stops at the first of them.
        assert!(toml::from_str::<RobotSpec<f64, 6>>(MISSHAPEN_TOML).is_err());

        // The same kinds of mistake in JSON, and the wrong number of legs.
        let mut value: serde_json::Value = serde_json::from_str(CORNER_JSON).expect("json");
        let legs = value["legs"].as_array_mut().expect("legs");
        legs.pop();
        legs[0]["side"] = serde_json::Value::Bool(true);
        legs[1]["limits"]["tibia"]
            .as_object_mut()
            .expect("tibia")
            .remove("max_rate");
        legs[2]["links"] = serde_json::json!([0.05, 0.07]);
        let text = serde_json::to_string(&value).expect("json");
        let lines = shape_problems(Hexapod::<f64>::from_json_str(&text).expect_err("misshapen"));
        assert_eq!(
            lines,
            [
                "legs: expected exactly 6 legs, found 5",
                "legs[0].side: expected \"left\" or \"right\", found a boolean",
                "legs[1].limits.tibia.max_rate: missing; give `max_rate` in radians or \
                 `max_rate_deg_s` in degrees",
                "legs[2].links: expected a table, or a list of 3 values (coxa, femur, tibia), \
                 found a list of 2",
            ]
        );
    }

    /// serde's other forms (a struct as a list of its fields, a unit variant as a one-key table)
    /// load, and the shape check does not complain about them when it explains another mistake.
    #[test]
    fn serdes_alternative_forms_load_and_are_not_blamed() {
        let mut value: serde_json::Value = serde_json::from_str(CORNER_JSON).expect("json");
        let leg = &mut value["legs"][0];
        let links = leg["links"].clone();
        leg["links"] = serde_json::json!([links["coxa"], links["femur"], links["tibia"]]);
        let coxa = leg["limits"]["coxa"].clone();
        leg["limits"]["coxa"] = serde_json::json!([coxa["min"], coxa["max"], coxa["max_rate"]]);
        let side = leg["side"].as_str().expect("side").to_string();
        leg["side"] = serde_json::json!({ side: null });
        let text = serde_json::to_string(&value).expect("json");
        assert_eq!(
            Hexapod::<f64>::from_json_str(&text).expect("loads"),
            corner_hexapod()
        );
        // With one real mistake added, only that one is reported.
        value["legs"][1]["mount_yaw"] = serde_json::json!("45°");
        let text = serde_json::to_string(&value).expect("json");
        let lines = shape_problems(Hexapod::<f64>::from_json_str(&text).expect_err("mistake"));
        assert_eq!(
            lines,
            ["legs[1].mount_yaw: expected a number, found a string"]
        );
        // A duplicate key is refused by serde, which the value tree cannot see: serde's message.
        let dup = CORNER_JSON.replacen("\"mount_yaw\"", "\"mount_yaw\": 0.0, \"mount_yaw\"", 1);
        let err = Hexapod::<f64>::from_json_str(&dup).expect_err("duplicate");
        assert!(
            matches!(&err, LoadError::Parse { message, .. } if message.contains("duplicate")),
            "{err:?}"
        );
    }

    /// The shape check mirrors the serde form of `RobotSpec`: every preset, in either format and
    /// with the optional acceleration limits set or not, passes it and loads back unchanged.
    #[test]
    fn every_serialised_preset_passes_the_shape_check() {
        for preset in [paper_prototype::<f64>(), corner_hexapod()] {
            let mut spec = RobotSpec::from(preset);
            for with_acceleration in [false, true] {
                if with_acceleration {
                    for leg in &mut spec.legs {
                        leg.limits.femur.max_acceleration = Some(12.5);
                    }
                }
                let robot = spec.into_robot().expect("valid");
                let json = serde_json::to_string(&spec).expect("json");
                assert_eq!(
                    Hexapod::<f64>::from_json_str(&json).expect("json loads"),
                    robot
                );
                // serde refuses a duplicate key, which the value tree hides (it keeps the last):
                // the shape check then sees this whole valid description and must find
                // nothing to blame, so the error is serde's own.
                let dup = format!("{{\"legs\": [], {}", &json[1..]);
                let err = Hexapod::<f64>::from_json_str(&dup).expect_err("duplicate key");
                assert!(matches!(err, LoadError::Parse { .. }), "{err:?}");
                let toml_text = toml::to_string(&spec).expect("toml");
                assert_eq!(
                    Hexapod::<f64>::from_toml_str(&toml_text).expect("toml loads"),
                    robot
                );
            }
        }
        // A quadruped description is checked against its own leg count.
        let quad = RobotSpec::from(hexapose::quadruped::<f64>());
        let json = serde_json::to_string(&quad).expect("json");
        assert!(Robot::<f64, 4>::from_json_str(&json).is_ok());
        let lines = shape_problems(Hexapod::<f64>::from_json_str(&json).expect_err("4 legs"));
        assert_eq!(lines, ["legs: expected exactly 6 legs, found 4"]);
    }

    /// Both forms of an angle, or neither, are shape problems naming the path and both keys,
    /// reported together with the other shape problems, in TOML and in JSON.
    #[test]
    fn both_or_neither_form_is_a_shape_problem_with_its_path() {
        let text = PAPER_DEG_TOML
            .replacen(
                "mount_yaw_deg = 180",
                "mount_yaw_deg = 180\nmount_yaw = 3.14",
                1,
            )
            .replacen("max_deg = 30,", "max_deg = 30, max = 0.5,", 2)
            .replacen("min_deg = -150, ", "", 1)
            .replacen("max_rate_deg_s = 300 }", "max_rate_deg_s = \"fast\" }", 1);
        let expected = [
            "legs[0].mount_yaw: given twice, as `mount_yaw` (radians) and `mount_yaw_deg` \
             (degrees); keep one",
            "legs[0].limits.coxa.max: given twice, as `max` (radians) and `max_deg` (degrees); \
             keep one",
            "legs[0].limits.coxa.max_rate_deg_s: expected a number, found a string",
            "legs[0].limits.tibia.min: missing; give `min` in radians or `min_deg` in degrees",
            "legs[1].limits.coxa.max: given twice, as `max` (radians) and `max_deg` (degrees); \
             keep one",
        ];
        let err = Hexapod::<f64>::from_toml_str(&text).expect_err("misshapen");
        assert_eq!(shape_problems(err), expected);

        let value: toml::Value = toml::from_str(&text).expect("toml value");
        let json = serde_json::to_string(&value).expect("json");
        let err = Hexapod::<f64>::from_json_str(&json).expect_err("misshapen json");
        assert_eq!(shape_problems(err), expected);

        // The optional acceleration limit may be absent or null in both forms, but not given
        // twice.
        let text = PAPER_DEG_TOML.replacen(
            "max_rate_deg_s = 300 }",
            "max_rate_deg_s = 300, max_acceleration = 50.0, max_acceleration_deg_s2 = 3000 }",
            1,
        );
        let err = Hexapod::<f64>::from_toml_str(&text).expect_err("twice");
        assert_eq!(
            shape_problems(err),
            [
                "legs[0].limits.coxa.max_acceleration: given twice, as `max_acceleration` \
              (radians) and `max_acceleration_deg_s2` (degrees); keep one"
            ]
        );
    }

    /// Awkward finite values that valid robots may hold, for the round trips.
    const AWKWARD: [f64; 8] = [
        0.1 + 0.2,
        1e-7,
        -1.3962634015954636,
        5e-324,
        2.2250738585072014e-308,
        0.30000000000000004e-5,
        1e300,
        999.9999999999999,
    ];

    /// A valid robot from raw numbers in [0, 1) and picks of awkward values.
    fn robot_from(raw: &[f64; 22], picks: &[usize; 22], awkward: &[bool; 22]) -> Hexapod<f64> {
        let v = |k: usize, lo: f64, hi: f64| {
            let a = AWKWARD[picks[k] % AWKWARD.len()];
            if awkward[k] && (lo..=hi).contains(&a) {
                a
            } else {
                lo + (hi - lo) * raw[k]
            }
        };
        let mut specs = corner_hexapod::<f64>().specs();
        for (i, s) in specs.iter_mut().enumerate() {
            // Each leg draws its own values from the same numbers, shifted.
            let k0 = |k: usize| (k + 3 * i) % 22;
            s.mount = [
                v(k0(0), -5.0, 5.0),
                v(k0(1), -1.0, 1.0),
                v(k0(2), -0.1, 0.1),
            ];
            s.mount_yaw = v(k0(3), -std::f64::consts::TAU, std::f64::consts::TAU);
            // The side the leg points to, which a leg pointing out to a side must have.
            s.side = if s.mount_yaw.cos() < 0.0 {
                hexapose::Side::Left
            } else {
                hexapose::Side::Right
            };
            s.links.coxa = v(k0(4), 1e-3, 1.0);
            s.links.femur = v(k0(5), 1e-3, 1.0);
            s.links.tibia = v(k0(6), 1e-3, 5.0);
            for (j, lim) in [&mut s.limits.coxa, &mut s.limits.femur, &mut s.limits.tibia]
                .into_iter()
                .enumerate()
            {
                let k = 7 + 5 * j;
                lim.min = v(k0(k), -6.0, 0.0);
                lim.max = v(k0(k + 1), 0.0, 6.0);
                lim.max_rate = v(k0(k + 2), 1e-3, 100.0);
                lim.max_acceleration = (raw[k0(k + 3)] < 0.5).then(|| v(k0(k + 4), 1e-3, 1e5));
            }
        }
        Robot::new(specs).expect("valid by construction")
    }

    /// The robot, saved as JSON and as TOML, loads back equal to the last bit.
    fn assert_round_trips<T, const N: usize>(robot: &Robot<T, N>, what: &str)
    where
        T: hexapose::Real + serde::Serialize + serde::de::DeserializeOwned,
    {
        let json = robot.to_json_string().expect("json");
        let back = Robot::<T, N>::from_json_str(&json).expect("json loads");
        assert_eq!(&back, robot, "{what}: JSON\n{json}");
        let text = robot.to_toml_string().expect("toml");
        let back = Robot::<T, N>::from_toml_str(&text).expect("toml loads");
        assert_eq!(&back, robot, "{what}: TOML\n{text}");
    }

    #[test]
    fn presets_round_trip_exactly_in_f64_and_f32() {
        assert_round_trips(&paper_prototype::<f64>(), "paper f64");
        assert_round_trips(&paper_prototype::<f32>(), "paper f32");
        assert_round_trips(&corner_hexapod::<f64>(), "corner f64");
        assert_round_trips(&corner_hexapod::<f32>(), "corner f32");
        assert_round_trips(&hexapose::quadruped::<f64>(), "quadruped f64");
        assert_round_trips(&hexapose::quadruped::<f32>(), "quadruped f32");
        // With every awkward value where it is valid.
        let robot = robot_from(&[0.5; 22], &core::array::from_fn(|k| k), &[true; 22]);
        assert_round_trips(&robot, "awkward f64");
        // Saved robots are in radians, the canonical form, with the units named.
        let text = paper_prototype::<f64>().to_toml_string().expect("toml");
        assert!(text.starts_with(
            "# A hexapose robot description. Lengths in metres, angles \
             in radians, rates in rad/s.\n"
        ));
        assert!(!text.contains("_deg"), "{text}");
    }

    proptest! {
        #[test]
        fn random_valid_robots_round_trip_exactly(
            raw in prop::array::uniform22(0.0f64..1.0),
            picks in prop::array::uniform22(0usize..8),
            awkward in prop::array::uniform22(any::<bool>()),
        ) {
            let robot = robot_from(&raw, &picks, &awkward);
            assert_round_trips(&robot, "random f64");
            // The same robot in f32, when it is still valid there (tiny values become zero).
            let specs = robot.specs().map(|s| LegSpec {
                mount: s.mount.map(|x| x as f32),
                mount_yaw: s.mount_yaw as f32,
                side: s.side,
                links: hexapose::LinkLengths {
                    coxa: s.links.coxa as f32,
                    femur: s.links.femur as f32,
                    tibia: s.links.tibia as f32,
                },
                limits: hexapose::LegLimits {
                    coxa: narrow(s.limits.coxa),
                    femur: narrow(s.limits.femur),
                    tibia: narrow(s.limits.tibia),
                },
                zeros: hexapose::LegZeros::identity(),
            });
            if let Ok(robot32) = Robot::<f32, 6>::new(specs) {
                assert_round_trips(&robot32, "random f32");
            }
        }
    }

    fn narrow(l: hexapose::JointLimits<f64>) -> hexapose::JointLimits<f32> {
        hexapose::JointLimits {
            min: l.min as f32,
            max: l.max as f32,
            max_rate: l.max_rate as f32,
            max_acceleration: l.max_acceleration.map(|a| a as f32),
        }
    }

    /// A fresh directory under the system's temporary directory, removed on drop.
    struct TempDir(std::path::PathBuf);

    impl TempDir {
        fn new(name: &str) -> Self {
            let dir = std::env::temp_dir().join(format!("hexapose-{name}-{}", std::process::id()));
            std::fs::create_dir_all(&dir).expect("temp dir");
            TempDir(dir)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn save_then_load_through_a_temp_dir() {
        let dir = TempDir::new("save");
        let quad = hexapose::quadruped::<f32>();
        for robot in [paper_prototype::<f64>(), corner_hexapod()] {
            for name in ["robot.toml", "robot.json", "ROBOT.JSON"] {
                let path = dir.0.join(name);
                robot.save(&path).expect("saves");
                assert_eq!(Hexapod::<f64>::load(&path).expect("loads"), robot, "{name}");
            }
        }
        let path = dir.0.join("quadruped.toml");
        quad.save(&path).expect("saves");
        assert_eq!(Robot::<f32, 4>::load(&path).expect("loads"), quad);
        // The degree file, loaded and saved, is the radian file's robot.
        let path = dir.0.join("from_degrees.json");
        let robot = Hexapod::<f64>::load(repo("robots/paper_prototype_deg.toml")).expect("deg");
        robot.save(&path).expect("saves");
        assert_eq!(
            Hexapod::<f64>::load(&path).expect("loads"),
            paper_prototype()
        );

        // Errors name the file and say what to do.
        let err = quad.save(dir.0.join("robot.yaml")).expect_err("yaml");
        let text = err.to_string();
        assert!(
            text.contains("robot.yaml") && text.contains("name the file .json"),
            "{text}"
        );
        assert!(std::error::Error::source(&err).is_none());
        let missing = dir.0.join("no such dir").join("robot.toml");
        let err = quad.save(&missing).expect_err("no directory");
        let text = err.to_string();
        assert!(
            text.starts_with(&format!("cannot write {}: ", missing.display())),
            "{text}"
        );
        let source = std::error::Error::source(&err).expect("the io error");
        assert!(source.downcast_ref::<std::io::Error>().is_some());
    }
}
