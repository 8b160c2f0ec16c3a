//! The viewer's server over real HTTP on a loopback port: good requests plan exactly as the
//! library does, bad ones are 400s with a message, and the binary binds to loopback by default.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};
use std::time::Duration;

use hexapose::nalgebra::Vector3;
use hexapose::profile::AnyProfile;
use hexapose::{
    corner_hexapod, paper_prototype, Attitude, PeriodChoice, PlanRequest, PlannerConfig,
    PosturePlanner, Robot,
};
use hexapose_tools::viewer::{Viewer, MAX_BODY_BYTES};
use serde_json::{json, Value};

/// One request with `Connection: close`; the status and the body parsed as JSON (or the text as
/// a JSON string when it is not JSON).
fn http(viewer: &Viewer, method: &str, path: &str, body: &[u8]) -> (u16, Value) {
    let mut s = TcpStream::connect(viewer.addr()).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(30)))
        .expect("timeout");
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: {}\r\nContent-Type: application/json\r\n\
         Content-Length: {}\r\nConnection: close\r\n\r\n",
        viewer.addr(),
        body.len()
    );
    s.write_all(head.as_bytes()).expect("write head");
    // An oversized body may be refused before it is all sent; the answer still comes.
    let _ = s.write_all(body);
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).expect("read");
    let text = String::from_utf8_lossy(&raw).into_owned();
    let (head, body) = text.split_once("\r\n\r\n").expect("a header and a body");
    let status: u16 = head
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .expect("a status code");
    let value = serde_json::from_str(body).unwrap_or(Value::String(body.to_string()));
    (status, value)
}

fn post(viewer: &Viewer, request: &Value) -> (u16, Value) {
    http(viewer, "POST", "/api/plan", request.to_string().as_bytes())
}

fn start() -> Viewer {
    Viewer::start("127.0.0.1:0").expect("the viewer starts on a free loopback port")
}

fn paper_request() -> Value {
    json!({
        "robot": { "preset": "paper_prototype" },
        "stance": { "joints_deg": [[19.4, -5.0, -54.2], [10.0, 20.0, -108.0], [0.0, 10.0, -100.0],
                                   [0.0, 30.0, -90.0], [0.0, 30.0, -90.0], [-10.0, 2.0, -92.0]] },
        "grounded": [true, true, true, false, false, true],
        "from_deg": [0.0, 5.0, 0.0],
        "to_deg": [5.0, 18.0, 10.0],
        "method": "smooth",
        "period": "natural",
    })
}

fn corner_request(to: [f64; 3], period: Value) -> Value {
    json!({
        "robot": { "preset": "corner_hexapod" },
        "stance": { "joints_deg": vec![[0.0, 15.0, -105.0]; 6] },
        "grounded": vec![true; 6],
        "from_deg": [0.0, 0.0, 0.0],
        "to_deg": to,
        "method": "smooth",
        "period": period,
    })
}

fn roles_of(v: &Value) -> Vec<String> {
    v["roles"]
        .as_array()
        .expect("roles")
        .iter()
        .map(|r| r.as_str().expect("a role name").to_string())
        .collect()
}

fn library_plan<const N: usize>(
    robot: Robot<f64, N>,
    joints_deg: [f64; 3],
    to: [f64; 3],
    period: PeriodChoice<f64>,
) -> Result<(Vec<String>, f64), hexapose::Error> {
    let config = PlannerConfig {
        profile: AnyProfile::paper(),
        period,
        ..PlannerConfig::new(robot)
    };
    let request = PlanRequest::attitude(
        [Vector3::from(joints_deg).map(f64::to_radians); N],
        [true; N],
        Attitude::zero(),
        Attitude::from_degrees(to),
    );
    let plan = PosturePlanner::new(config).plan(&request)?;
    Ok((
        plan.roles().iter().map(|r| r.name().to_string()).collect(),
        plan.period(),
    ))
}

/// A body translation (cm) comes back as the library plans it: the last sample's body is
/// where the library's plan ends, and the legs are drawn from it; out of range is a 400.
#[test]
fn a_translated_body_is_planned_as_the_library_plans_it() {
    let viewer = start();
    let mut request = paper_request();
    request["translate_cm"] = json!([0.5, -0.5, 1.0]);
    let (status, v) = post(&viewer, &request);
    assert_eq!(status, 200, "{v}");
    let library = hexapose::HexapodPlanner::<f64>::paper()
        .plan(&PlanRequest::paper_section5().translated(Vector3::new(0.005, -0.005, 0.01)))
        .expect("the raised maneuver plans");
    assert_eq!(v["period_s"].as_f64(), Some(library.period()));
    let last = v["samples"]
        .as_array()
        .expect("samples")
        .last()
        .expect("last")
        .clone();
    let end = library.sample(library.period()).expect("the end");
    assert_eq!(
        last["position_m"],
        json!([end.position.x, end.position.y, end.position.z])
    );
    // Each leg's drawn foot is its foot in the world, body translation included.
    for i in [1, 2, 5] {
        let foot = &last["points_m"][i][3];
        for k in 0..3 {
            let drawn = foot[k].as_f64().expect("a number");
            assert!(
                (drawn - end.feet[i][k]).abs() < 1e-9,
                "leg {}: {foot} against {:?}",
                i + 1,
                end.feet[i]
            );
        }
    }
    request["translate_cm"] = json!([0.0, 0.0, 50.0]);
    let (status, v) = post(&viewer, &request);
    assert_eq!(status, 400, "{v}");
    assert!(
        v["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("translate_cm[2]")),
        "{v}"
    );
}

#[test]
fn the_paper_maneuver_comes_back_as_the_library_plans_it() {
    let viewer = start();
    let (status, v) = post(&viewer, &paper_request());
    assert_eq!(status, 200, "{v}");
    let plan = hexapose::HexapodPlanner::<f64>::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("the paper's maneuver plans");
    let roles: Vec<String> = plan.roles().iter().map(|r| r.name().to_string()).collect();
    assert_eq!(roles_of(&v), roles);
    assert_eq!(v["period_s"].as_f64(), Some(plan.period()));
    let foothold = plan.footholds()[0].expect("leg 1 follows");
    assert_eq!(
        v["footholds_m"][0],
        json!([foothold.x, foothold.y, foothold.z])
    );
    let samples = v["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), plan.samples(30.0).expect("rate").count());
    let last = samples.last().expect("a last sample");
    let end = plan.sample(plan.period()).expect("the end");
    assert_eq!(last["margin_m"].as_f64(), Some(end.margin));
    assert_eq!(
        last["joints_deg"][1][1].as_f64(),
        Some(end.legs[1].joints.y.to_degrees())
    );
    assert!(v["report"]["text"]
        .as_str()
        .is_some_and(|t| t.contains("leg 1: follower")));
}

#[test]
fn other_targets_and_periods_plan_as_the_library_does() {
    let viewer = start();
    for (to, period, choice) in [
        ([0.0, 10.0, -8.0], json!("natural"), PeriodChoice::Natural),
        ([3.0, -6.0, 4.0], json!("shortest"), PeriodChoice::Shortest),
        (
            [0.0, 5.0, 5.0],
            json!({ "fixed": 3.5 }),
            PeriodChoice::Fixed(3.5),
        ),
    ] {
        let (status, v) = post(&viewer, &corner_request(to, period));
        assert_eq!(status, 200, "{to:?}: {v}");
        let (roles, p) =
            library_plan(corner_hexapod(), [0.0, 15.0, -105.0], to, choice).expect("plans");
        assert_eq!(roles_of(&v), roles, "{to:?}");
        assert_eq!(v["period_s"].as_f64(), Some(p), "{to:?}");
    }
}

#[test]
fn an_uploaded_robot_file_plans_as_the_loaded_robot() {
    let viewer = start();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../robots/corner_hexapod.json"
    ))
    .expect("the shipped robot file");
    let file: Value = serde_json::from_str(&text).expect("JSON");
    let mut request = corner_request([0.0, 8.0, 4.0], json!("natural"));
    request["robot"] = json!({ "file": file });
    let (status, v) = post(&viewer, &request);
    assert_eq!(status, 200, "{v}");
    let robot = Robot::<f64, 6>::from_json_str(&text).expect("loads");
    let (roles, p) = library_plan(
        robot,
        [0.0, 15.0, -105.0],
        [0.0, 8.0, 4.0],
        PeriodChoice::Natural,
    )
    .expect("plans");
    assert_eq!(roles_of(&v), roles);
    assert_eq!(v["period_s"].as_f64(), Some(p));

    // A broken file is refused with the loader's words and the field's path.
    let mut broken = file.clone();
    broken["legs"][2]["links"]["femur"] = json!(-0.07);
    request["robot"] = json!({ "file": broken });
    let (status, v) = post(&viewer, &request);
    assert_eq!(status, 400);
    assert_eq!(v["error"]["kind"], "invalid_robot");
    let message = v["error"]["message"].as_str().expect("a message");
    assert!(message.contains("legs[2].links.femur"), "{message}");
}

#[test]
fn an_impossible_maneuver_is_refused_with_the_librarys_error() {
    let viewer = start();
    let to = [60.0, 0.0, 0.0];
    let (status, v) = post(&viewer, &corner_request(to, json!("natural")));
    assert_eq!(status, 400, "{v}");
    let e = library_plan(
        corner_hexapod(),
        [0.0, 15.0, -105.0],
        to,
        PeriodChoice::Natural,
    )
    .expect_err("a 60° yaw on fixed feet is beyond the coxa limits");
    let err = &v["error"];
    assert_eq!(err["kind"], "planner");
    assert_eq!(err["message"].as_str(), Some(e.to_string().as_str()));
    match e {
        hexapose::Error::TooFewSupportLegs { blocked, .. } => {
            let first = blocked.iter().next().expect("a blocked leg");
            assert_eq!(err["leg"].as_u64(), Some(first.leg as u64));
            assert_eq!(err["at_s"].as_f64(), Some(first.at_s));
            assert_eq!(err["blocked"][0]["cause"], first.cause.to_string());
        }
        other => panic!("expected too few support legs, got {other}"),
    }
    assert_eq!(err["joint"], "coxa");
    assert_eq!(err["preview"]["points_m"].as_array().map(Vec::len), Some(6));
}

#[test]
fn bad_requests_are_400s_with_a_message() {
    let viewer = start();
    let mut unknown = paper_request();
    unknown["speed"] = json!(3);
    let mut out_of_range = paper_request();
    out_of_range["to_deg"] = json!([0.0, 500.0, 0.0]);
    let mut bad_period = paper_request();
    bad_period["period"] = json!({ "fixed": -1.0 });
    let mut short = paper_request();
    short["grounded"] = json!([true, true, true]);
    let mut bad_preset = paper_request();
    bad_preset["robot"] = json!({ "preset": "spider" });
    let mut bad_method = paper_request();
    bad_method["method"] = json!("fast");
    let cases: [(&str, Vec<u8>, &str); 8] = [
        (
            "malformed",
            b"{\"robot\": ".to_vec(),
            "not a valid plan request",
        ),
        ("not UTF-8", vec![0xff, 0xfe, 0x00], "not UTF-8"),
        (
            "unknown field",
            unknown.to_string().into_bytes(),
            "unknown field `speed`",
        ),
        (
            "out of range",
            out_of_range.to_string().into_bytes(),
            "to_deg[1] is 500°",
        ),
        (
            "bad period",
            bad_period.to_string().into_bytes(),
            "period.fixed is -1 s",
        ),
        (
            "short list",
            short.to_string().into_bytes(),
            "grounded has 3 flags",
        ),
        (
            "preset",
            bad_preset.to_string().into_bytes(),
            "unknown robot preset \"spider\"",
        ),
        (
            "method",
            bad_method.to_string().into_bytes(),
            "unknown variant `fast`",
        ),
    ];
    for (what, body, expected) in cases {
        let (status, v) = http(&viewer, "POST", "/api/plan", &body);
        assert_eq!(status, 400, "{what}: {v}");
        let message = v["error"]["message"].as_str().expect("a message");
        assert!(message.contains(expected), "{what}: {message}");
    }
}

#[test]
fn an_oversized_body_is_a_400() {
    let viewer = start();
    // A valid request padded with spaces past the bound: refused for its size alone.
    let mut body = paper_request().to_string().into_bytes();
    body.resize(MAX_BODY_BYTES + 1024, b' ');
    let (status, v) = http(&viewer, "POST", "/api/plan", &body);
    assert_eq!(status, 400, "{v}");
    let message = v["error"]["message"].as_str().expect("a message");
    assert!(message.contains("larger than 256 KiB"), "{message}");
    // The same request within the bound plans.
    body.truncate(MAX_BODY_BYTES);
    let (status, _) = http(&viewer, "POST", "/api/plan", &body);
    assert_eq!(status, 200);
}

#[test]
fn the_page_presets_and_assets_are_served_offline() {
    let viewer = start();
    let (status, page) = http(&viewer, "GET", "/", b"");
    assert_eq!(status, 200);
    let page = page.as_str().expect("HTML").to_string();
    assert!(page.contains("/assets/vendor/three/three.module.min.js"));
    // Nothing is fetched from another host.
    assert!(
        !page.contains("http://") && !page.contains("https://"),
        "{page}"
    );
    let (status, presets) = http(&viewer, "GET", "/api/presets", b"");
    assert_eq!(status, 200);
    let names: Vec<&str> = presets["presets"]
        .as_array()
        .expect("presets")
        .iter()
        .map(|p| p["name"].as_str().expect("a name"))
        .collect();
    assert_eq!(names, ["paper_prototype", "corner_hexapod", "quadruped"]);
    // Every preset's default request plans.
    for p in presets["presets"].as_array().expect("presets") {
        let (status, v) = post(&viewer, &p["request"]);
        assert_eq!(status, 200, "{}: {v}", p["name"]);
    }
    assert_eq!(http(&viewer, "GET", "/missing", b"").0, 404);
    assert_eq!(http(&viewer, "PUT", "/api/plan", b"{}").0, 405);
}

#[test]
fn the_binary_binds_to_loopback_by_default_and_prints_its_url() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_viewer"))
        .args(["--port", "0"])
        .stdout(Stdio::piped())
        .spawn()
        .expect("the viewer binary runs");
    let mut line = String::new();
    let read = BufReader::new(child.stdout.take().expect("stdout")).read_line(&mut line);
    let _ = child.kill();
    let _ = child.wait();
    read.expect("a first line");
    assert!(line.contains("http://127.0.0.1:"), "{line}");
    let status = Command::new(env!("CARGO_BIN_EXE_viewer"))
        .args(["--bind", "not-an-address"])
        .output()
        .expect("runs");
    assert!(!status.status.success());
    assert!(String::from_utf8_lossy(&status.stderr).contains("--bind: expected an IP address"));
}

#[test]
fn a_paper_robot_refusal_names_a_leg_the_page_can_mark() {
    // The page marks the leg a refusal names; every planner refusal the viewer sends for a
    // grounded-leg problem names one.
    let viewer = start();
    let mut request = paper_request();
    request["to_deg"] = json!([30.0, 18.0, 10.0]);
    let (status, v) = post(&viewer, &request);
    assert_eq!(status, 400, "{v}");
    let leg = v["error"]["leg"].as_u64().expect("a leg");
    assert!((1..=6).contains(&leg));
    let joints = paper_prototype::<f64>();
    assert_eq!(
        v["error"]["preview"]["points_m"].as_array().map(Vec::len),
        Some(joints.leg_count())
    );
}
