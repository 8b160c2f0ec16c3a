//! Robot-description deserialisation from arbitrary bytes, as JSON and as TOML: the plain
//! `RobotSpec` with `validate_all`, the validating `Robot` deserialiser and the loaders. A
//! description that loads is finite and valid; the report agrees with `Robot::new`; every error
//! prints.
#![no_main]

use hexapose::robot::LoadError;
use hexapose::{Robot, RobotSpec};
use hexapose_fuzz::{finite, printable, Float};
use libfuzzer_sys::fuzz_target;
use serde::de::DeserializeOwned;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    check::<f64, 6>(text);
    check::<f32, 6>(text);
    check::<f64, 4>(text);
});

fn check<T: Float + DeserializeOwned + serde::Serialize, const N: usize>(text: &str) {
    // JSON.
    let plain = serde_json::from_str::<RobotSpec<T, N>>(text);
    let plain_ok = plain.is_ok();
    match plain {
        Ok(spec) => spec_oracle(spec),
        Err(e) => printable(&e),
    }
    let loaded = Robot::<T, N>::from_json_str(text);
    loader_oracle(&loaded, plain_ok);
    match loaded {
        Ok(robot) => robot_oracle(&robot),
        Err(e) => printable(&e),
    }
    match serde_json::from_str::<Robot<T, N>>(text) {
        Ok(robot) => robot_oracle(&robot),
        Err(e) => printable(&e),
    }
    // TOML.
    let plain = toml::from_str::<RobotSpec<T, N>>(text);
    let plain_ok = plain.is_ok();
    match plain {
        Ok(spec) => spec_oracle(spec),
        Err(e) => printable(&e),
    }
    let loaded = Robot::<T, N>::from_toml_str(text);
    loader_oracle(&loaded, plain_ok);
    match loaded {
        Ok(robot) => robot_oracle(&robot),
        Err(e) => printable(&e),
    }
}

/// The loader's shape check mirrors serde: it never refuses a description that serde reads
/// (`plain_ok`), and the loader never accepts one that serde refuses.
fn loader_oracle<T: Float, const N: usize>(
    loaded: &Result<Robot<T, N>, LoadError<T, N>>,
    plain_ok: bool,
) {
    match loaded {
        Err(LoadError::Shape { problems, .. }) => {
            assert!(
                !plain_ok,
                "the shape check refused what serde reads: {problems:?}"
            );
            assert!(!problems.is_empty(), "a shape error without problems");
        }
        Err(LoadError::Parse { .. }) => assert!(!plain_ok, "a parse error for what serde reads"),
        Ok(_) | Err(LoadError::Invalid(_)) => {
            assert!(plain_ok, "the loader accepted what serde refuses")
        }
        Err(_) => {}
    }
}

fn spec_oracle<T: Float + serde::Serialize + DeserializeOwned, const N: usize>(
    spec: RobotSpec<T, N>,
) {
    let report = spec.validate_all();
    assert_eq!(report.len(), report.problems().count(), "report count");
    for p in report.problems() {
        printable(&p);
        printable(&p.path());
        printable(&p.to_error());
    }
    printable(&report);
    match Robot::new(spec.legs) {
        Ok(robot) => {
            assert!(
                report.is_empty(),
                "Robot::new accepted what the report refuses"
            );
            robot_oracle(&robot);
        }
        Err(e) => {
            printable(&e);
            let first = report
                .first()
                .expect("Robot::new refused a description with no problems");
            assert_eq!(e.to_string(), first.to_error().to_string(), "first problem");
        }
    }
}

fn robot_oracle<T: Float + serde::Serialize + DeserializeOwned, const N: usize>(
    robot: &Robot<T, N>,
) {
    for leg in robot.legs() {
        let s = leg.spec();
        for x in s.mount {
            finite("mount", x);
        }
        finite("mount yaw", s.mount_yaw);
        finite("links", s.links.coxa);
        finite("links", s.links.femur);
        finite("links", s.links.tibia);
        for j in [&s.limits.coxa, &s.limits.femur, &s.limits.tibia] {
            finite("limit", j.min);
            finite("limit", j.max);
            finite("rate limit", j.max_rate);
            assert!(j.min <= j.max, "LIMIT: min > max in a loaded robot");
        }
    }
    // What loads serialises and loads back to the same robot.
    let json = serde_json::to_string(robot).expect("a valid robot serialises");
    let back: Robot<T, N> = serde_json::from_str(&json).expect("and loads back");
    assert_eq!(&back, robot, "JSON round trip");
}
