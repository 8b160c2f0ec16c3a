//! The viewer in a real browser: the system Chromium, headless, driven over the DevTools
//! protocol (`headless_chrome`). It loads the page from an in-process server, checks that the
//! robot is drawn, moves a slider, checks that the roles and period shown are what the library
//! plans for that request, triggers a refusal and checks its message, and saves screenshots in
//! `target/viewer-screenshots/`.
//!
//! Needs `--features browser` and a Chromium at `/usr/bin/chromium` (or `$CHROMIUM`); `.ci/run`
//! installs Debian's `chromium` and runs it:
//! `cargo test -p hexapose-tools --features browser --test viewer_browser`.

use std::ffi::OsStr;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use headless_chrome::protocol::cdp::Page::CaptureScreenshotFormatOption;
use headless_chrome::{Browser, LaunchOptions, Tab};
use hexapose::{Attitude, HexapodPlanner, PlanRequest};
use hexapose_tools::viewer::Viewer;
use serde_json::Value;

/// How long the page may take to plan and draw.
const WAIT: Duration = Duration::from_secs(30);

fn chromium() -> PathBuf {
    std::env::var_os("CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"))
}

fn screenshots_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/viewer-screenshots");
    std::fs::create_dir_all(&dir).expect("the screenshot folder");
    dir
}

/// A JavaScript expression's value (the expression must give a JSON-able value; objects are
/// passed as JSON text).
fn eval(tab: &Tab, expression: &str) -> Value {
    let wrapped = format!("JSON.stringify(({expression}))");
    let result = tab.evaluate(&wrapped, false).expect("the page evaluates");
    match result.value {
        Some(Value::String(text)) => serde_json::from_str(&text).expect("JSON from the page"),
        other => panic!("{expression}: no value ({other:?})"),
    }
}

/// Waits until `condition` (a JavaScript expression) is true; while the page is still loading
/// an evaluation may fail, which counts as not yet.
fn wait_for(tab: &Tab, condition: &str, what: &str) {
    let start = Instant::now();
    let wrapped = format!("Boolean({condition})");
    while start.elapsed() < WAIT {
        let done = tab
            .evaluate(&wrapped, false)
            .ok()
            .and_then(|r| r.value)
            .and_then(|v| v.as_bool());
        if done == Some(true) {
            return;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let state = eval(
        tab,
        "({ state: document.body.dataset.planState, status: document.getElementById('status').textContent })",
    );
    panic!("timed out waiting for {what} ({condition}); page: {state}");
}

fn screenshot(tab: &Tab, name: &str) -> PathBuf {
    let png = tab
        .capture_screenshot(CaptureScreenshotFormatOption::Png, None, None, true)
        .expect("a screenshot");
    let path = screenshots_dir().join(name);
    std::fs::write(&path, png).expect("the screenshot is saved");
    path
}

/// Distinct colours among a grid of pixels of the 3D canvas, and how many of them differ from
/// the background colour: a blank canvas has one colour, the background.
fn canvas_colours(tab: &Tab) -> (u64, u64) {
    let v = eval(
        tab,
        "(() => {
            const src = document.getElementById('scene');
            const c = document.createElement('canvas');
            c.width = src.width; c.height = src.height;
            const ctx = c.getContext('2d');
            ctx.drawImage(src, 0, 0);
            const data = ctx.getImageData(0, 0, c.width, c.height).data;
            const seen = new Set();
            let off = 0;
            const bg = [0xe9, 0xed, 0xf2];
            for (let y = 0; y < c.height; y += 4) for (let x = 0; x < c.width; x += 4) {
                const i = (y * c.width + x) * 4;
                seen.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
                if (Math.abs(data[i] - bg[0]) + Math.abs(data[i + 1] - bg[1]) + Math.abs(data[i + 2] - bg[2]) > 30) off++;
            }
            return [seen.size, off];
        })()",
    );
    (
        v[0].as_u64().expect("a count"),
        v[1].as_u64().expect("a count"),
    )
}

/// Sets a range input and fires `input`, as dragging it does.
fn move_slider(tab: &Tab, id: &str, value: f64) {
    eval(
        tab,
        &format!(
            "(() => {{ const el = document.getElementById('{id}'); el.value = '{value}';
                       el.dispatchEvent(new Event('input', {{ bubbles: true }})); return true; }})()"
        ),
    );
}

/// The roles the page lists, and the period it shows (s).
fn shown_plan(tab: &Tab) -> (Vec<String>, f64) {
    let v = eval(
        tab,
        "({ roles: [...document.querySelectorAll('#roles [data-leg-role]')].map((li) => li.dataset.legRole),
            period: Number(document.getElementById('period').dataset.periodS),
            text: document.getElementById('period').textContent })",
    );
    let roles = v["roles"]
        .as_array()
        .expect("roles")
        .iter()
        .map(|r| r.as_str().expect("a role").to_string())
        .collect();
    let period = v["period"].as_f64().expect("a period");
    let text = v["text"].as_str().expect("the period as shown");
    assert_eq!(
        text,
        format!("{period:.5}"),
        "the period shown is the plan's"
    );
    (roles, period)
}

/// The paper's Section 5 request with another target, planned by the library directly.
fn library_plan(to_deg: [f64; 3]) -> Result<(Vec<String>, f64), hexapose::Error> {
    let request = PlanRequest {
        to: Attitude::from_degrees(to_deg),
        ..PlanRequest::paper_section5()
    };
    let plan = HexapodPlanner::<f64>::paper().plan(&request)?;
    Ok((
        plan.roles().iter().map(|r| r.name().to_string()).collect(),
        plan.period(),
    ))
}

#[test]
fn the_page_draws_replans_and_refuses_in_chromium() {
    let viewer = Viewer::start("127.0.0.1:0").expect("the viewer starts");
    let profile =
        std::env::temp_dir().join(format!("hexapose-viewer-chromium-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&profile);
    let extra = [
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ];
    let options = LaunchOptions::default_builder()
        .path(Some(chromium()))
        .headless(true)
        .sandbox(false)
        .enable_gpu(false)
        .user_data_dir(Some(profile.clone()))
        .window_size(Some((1400, 1000)))
        .idle_browser_timeout(Duration::from_secs(120))
        .args(extra.iter().map(OsStr::new).collect())
        .build()
        .expect("launch options");
    let browser = Browser::new(options).expect("Chromium starts");
    let tab = browser.new_tab().expect("a tab");
    tab.set_default_timeout(WAIT);
    // Polled below rather than `wait_until_navigated`, whose event this Chromium may not send.
    tab.navigate_to(&viewer.url()).expect("navigates");

    // The first plan: the paper's Section 5 maneuver, drawn.
    wait_for(
        &tab,
        "document.body && document.body.dataset.planState === 'planned'",
        "the first plan",
    );
    assert_eq!(eval(&tab, "window.viewerState.webgl"), Value::Bool(true));
    assert_eq!(eval(&tab, "window.viewerState.legsInScene"), 6);
    // Let a few frames render, then read the canvas back.
    std::thread::sleep(Duration::from_millis(500));
    let (colours, off_background) = canvas_colours(&tab);
    assert!(colours > 20, "the canvas is blank: {colours} colours");
    assert!(
        off_background > 200,
        "hardly anything drawn: {off_background} pixels"
    );
    let (roles, period) = shown_plan(&tab);
    let (lib_roles, lib_period) = library_plan([5.0, 18.0, 10.0]).expect("the paper's plan");
    assert_eq!(roles, lib_roles);
    assert_eq!(period, lib_period);
    screenshot(&tab, "01-paper-maneuver.png");

    // Move the pitch slider: after the debounce the page re-plans, and shows the library's plan
    // for the new target.
    let count = eval(&tab, "window.viewerState.planCount")
        .as_u64()
        .expect("a count");
    move_slider(&tab, "to-pitch", 10.0);
    wait_for(
        &tab,
        &format!(
            "window.viewerState.planCount > {count} && document.body.dataset.planState === 'planned'"
        ),
        "the re-plan after the slider",
    );
    let sent: Vec<f64> = eval(&tab, "window.viewerState.lastRequest.to_deg")
        .as_array()
        .expect("the target sent")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect();
    assert_eq!(sent, [5.0, 10.0, 10.0]);
    let (roles, period) = shown_plan(&tab);
    let (lib_roles, lib_period) = library_plan([5.0, 10.0, 10.0]).expect("plans");
    assert_eq!(roles, lib_roles);
    assert_eq!(period, lib_period);
    // Pause and scrub to the middle: the time shown follows.
    eval(&tab, "(document.getElementById('play').click(), true)");
    eval(
        &tab,
        "(() => { const s = document.getElementById('scrub'); s.value = '500';
                  s.dispatchEvent(new Event('input', { bubbles: true })); return true; })()",
    );
    let t = eval(&tab, "window.viewerState.time")
        .as_f64()
        .expect("a time");
    assert!(
        (t - period / 2.0).abs() < 1e-9,
        "scrubbed to {t}, period {period}"
    );
    screenshot(&tab, "02-replanned-pitch-10.png");

    // A yaw the coxae cannot follow: refused, on the leg the library names, in its words.
    move_slider(&tab, "to-yaw", 30.0);
    wait_for(
        &tab,
        "document.body.dataset.planState === 'refused'",
        "the refusal",
    );
    let e = library_plan([30.0, 10.0, 10.0]).expect_err("a 30° yaw is beyond the coxa limits");
    let refusal = eval(
        &tab,
        "({ hidden: document.getElementById('refusal').hidden,
            leg: document.getElementById('refusal').dataset.leg,
            words: document.getElementById('refusal-words').textContent,
            message: document.getElementById('refusal-message').textContent,
            marked: [...document.querySelectorAll('#legs-table tr.refused')].map((tr) => tr.dataset.leg),
            scene: window.viewerState.sceneRoles })",
    );
    assert_eq!(refusal["hidden"], false);
    assert_eq!(refusal["message"].as_str(), Some(e.to_string().as_str()));
    // The legs that cannot support (the first is the one the error names), or its one leg.
    let legs: Vec<usize> = match e {
        hexapose::Error::TooFewSupportLegs { blocked, .. } => {
            blocked.iter().map(|b| b.leg).collect()
        }
        hexapose::Error::JointLimit { leg: Some(l), .. } => vec![l],
        other => panic!("expected a refusal that names a leg, got {other}"),
    };
    let leg = legs[0];
    assert_eq!(refusal["leg"], leg.to_string());
    let marked: Vec<String> = legs.iter().map(|l| l.to_string()).collect();
    assert_eq!(refusal["marked"], serde_json::json!(marked));
    for (i, role) in refusal["scene"]
        .as_array()
        .expect("the scene's legs")
        .iter()
        .enumerate()
    {
        assert_eq!(
            role == "refused",
            legs.contains(&(i + 1)),
            "leg {}: {role}",
            i + 1
        );
    }
    let words = refusal["words"].as_str().expect("words");
    assert!(words.contains(&format!("leg {leg}")), "{words}");
    screenshot(&tab, "03-refused-yaw-30.png");

    drop(tab);
    drop(browser);
    let _ = std::fs::remove_dir_all(&profile);
    viewer.stop();
}
