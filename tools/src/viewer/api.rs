//! The viewer's planning API: the JSON request the page sends, the plan or refusal it gets back.
//!
//! Everything here goes through hexapose's public API: a [`PlannerConfig`] and a
//! [`PlanRequest`] built from the request, [`PosturePlanner::plan`], and the plan sampled with
//! [`PosturePlan::samples`]. Every value a request carries is checked against a stated range
//! before it reaches the planner, and the planner's own checks follow.

use std::fmt::Write as _;

use hexapose::nalgebra::{Matrix3, Vector3};
use hexapose::profile::AnyProfile;
use hexapose::stability::{pressure_centre, BodyMotion};
use hexapose::{
    corner_hexapod, paper_prototype, quadruped, Attitude, Cause, Error, Joint, Leg, LegRole,
    PeriodChoice, PlanRequest, PlannerConfig, PosturePlan, PosturePlanner, Profile, Robot,
};
use serde::Deserialize;
use serde_json::{json, Value};

/// The presets a request may name, with what the page calls them.
pub const PRESETS: [(&str, &str); 3] = [
    ("paper_prototype", "the paper's prototype (6 legs)"),
    ("corner_hexapod", "a PhantomX-style hexapod (6 legs)"),
    ("quadruped", "a quadruped (4 legs)"),
];

/// The leg counts an uploaded robot description may have.
pub const LEG_COUNTS: [usize; 3] = [4, 6, 8];

/// The largest |angle| (deg) of an attitude component or a measured joint in a request.
pub const MAX_ANGLE_DEG: f64 = 180.0;

/// The allowed fixed period (s).
pub const PERIOD_RANGE_S: (f64, f64) = (0.05, 60.0);

/// The allowed display rate (Hz), and the rate used when a request gives none.
pub const RATE_RANGE_HZ: (f64, f64) = (1.0, 240.0);

/// The display rate used when a request gives none (Hz).
pub const DEFAULT_RATE_HZ: f64 = 30.0;

/// The most samples a plan is sent with: a long plan is sent at a lower rate, which the
/// response states (`rate_hz`).
pub const MAX_SAMPLES: usize = 2000;

/// The allowed standing height and spread (m): below each heel and out from it.
pub const STANDING_RANGE_M: (f64, f64) = (0.001, 1.0);

/// A request the viewer refuses before planning: malformed, out of range or inconsistent.
#[derive(Debug, Clone, PartialEq)]
pub struct BadRequest {
    /// What is wrong, in words for the page.
    pub message: String,
    /// The request field it is about (`to_deg[1]`, `grounded`), when there is one.
    pub field: Option<String>,
}

impl BadRequest {
    fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        BadRequest {
            message: message.into(),
            field: Some(field.into()),
        }
    }

    /// The JSON body of the 400 response.
    pub fn to_json(&self) -> Value {
        json!({ "error": { "kind": "bad_request", "message": self.message, "field": self.field } })
    }
}

/// Why a request got no plan.
#[derive(Debug, Clone, PartialEq)]
pub enum Refusal {
    /// The request itself is unusable.
    BadRequest(BadRequest),
    /// The planner refused it: hexapose's error, and the robot at the request's start (each
    /// leg's heel, hip, knee and foot in W, m) for the page to draw the refused leg on.
    Planner(Box<Error>, Option<Value>),
    /// The robot description did not load: every problem, as the loader words them.
    Robot(String),
}

impl Refusal {
    /// The JSON body of the 400 response: `{"error": {"kind", "message", ...}}` with the
    /// structured fields of the refusal (leg, joint, reason, the point of the path).
    pub fn to_json(&self) -> Value {
        match self {
            Refusal::BadRequest(b) => b.to_json(),
            Refusal::Planner(e, preview) => {
                let mut err = planner_error_json(e);
                if let (Some(o), Some(p)) = (err.as_object_mut(), preview) {
                    o.insert("preview".into(), p.clone());
                }
                json!({ "error": err })
            }
            Refusal::Robot(message) => {
                json!({ "error": { "kind": "invalid_robot", "message": message } })
            }
        }
    }

    /// The message, as the page shows it.
    pub fn message(&self) -> String {
        match self {
            Refusal::BadRequest(b) => b.message.clone(),
            Refusal::Planner(e, _) => e.to_string(),
            Refusal::Robot(m) => m.clone(),
        }
    }
}

impl From<BadRequest> for Refusal {
    fn from(b: BadRequest) -> Self {
        Refusal::BadRequest(b)
    }
}

/// Which robot to plan for.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum RobotChoice {
    /// One of [`PRESETS`] by name.
    Preset(String),
    /// A robot description in the crate's JSON robot-file form (`{"legs": [...]}`).
    File(Value),
}

/// The joints at the start.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum StanceChoice {
    /// Every leg's measured (θ1, θ2, θ3) in degrees, one triple per leg.
    JointsDeg(Vec<[f64; 3]>),
    /// Every foot `height_m` below its heel and `spread_m` out from it along the leg's mount
    /// direction, in the body frame; the joints are the leg's inverse kinematics.
    Standing {
        /// How far below the heel (m).
        height_m: f64,
        /// How far out from the heel, horizontally in the body frame (m).
        spread_m: f64,
    },
}

/// The profile that shapes the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The paper's S-curve (A = 8 s⁻³, T_a = 0.3 s).
    Smooth,
    /// The jerk-limited profile with v = 1, a = 4, j = 20 (normalised path units).
    JerkLimited,
    /// The trapezoidal baseline, shaped on the paper's period.
    Trapezoidal,
    /// The linear baseline, shaped on the paper's period.
    Linear,
}

/// How the period is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PeriodRequest {
    /// The profile's own duration.
    Natural,
    /// The shortest period the joint limits and the margin allow.
    Shortest,
    /// Exactly this many seconds, within [`PERIOD_RANGE_S`].
    Fixed(f64),
}

/// What the page asks for. Unknown fields are refused.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewRequest {
    /// The robot.
    pub robot: RobotChoice,
    /// The joints at the start.
    pub stance: StanceChoice,
    /// Which legs touch the ground, one flag per leg.
    pub grounded: Vec<bool>,
    /// The start attitude E_f (yaw, pitch, roll; degrees).
    pub from_deg: [f64; 3],
    /// The target attitude E_a (yaw, pitch, roll; degrees).
    pub to_deg: [f64; 3],
    /// The body origin's move on the way (x, y, z in the world frame; cm), within
    /// ±[`TRANSLATE_RANGE_CM`]; zero when absent.
    #[serde(default)]
    pub translate_cm: [f64; 3],
    /// The profile.
    pub method: Method,
    /// The period.
    pub period: PeriodRequest,
    /// Samples per second sent back (default [`DEFAULT_RATE_HZ`]).
    #[serde(default)]
    pub rate_hz: Option<f64>,
}

/// Parses a request body: malformed JSON, unknown fields and wrong types are a [`BadRequest`].
///
/// # Errors
/// A [`BadRequest`] with serde's message (line and column included).
pub fn parse_request(body: &str) -> Result<ViewRequest, BadRequest> {
    serde_json::from_str(body).map_err(|e| BadRequest {
        message: format!("the request is not a valid plan request: {e}"),
        field: None,
    })
}

fn check_angle(field: &str, value: f64) -> Result<f64, BadRequest> {
    if !value.is_finite() || value.abs() > MAX_ANGLE_DEG {
        return Err(BadRequest::new(
            field,
            format!(
                "{field} is {value}°, outside [-{MAX_ANGLE_DEG}, {MAX_ANGLE_DEG}]°: angles are in \
                 degrees"
            ),
        ));
    }
    Ok(value)
}

fn check_triple(field: &str, v: [f64; 3]) -> Result<[f64; 3], BadRequest> {
    for (k, x) in v.iter().enumerate() {
        check_angle(&format!("{field}[{k}]"), *x)?;
    }
    Ok(v)
}

/// The largest body translation a request may ask for on each axis (cm): a body moves by
/// centimetres while its feet stay put.
pub const TRANSLATE_RANGE_CM: f64 = 10.0;

fn check_range(
    field: &str,
    value: f64,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<f64, BadRequest> {
    if !(value.is_finite() && value >= lo && value <= hi) {
        return Err(BadRequest::new(
            field,
            format!("{field} is {value} {unit}, outside [{lo}, {hi}] {unit}"),
        ));
    }
    Ok(value)
}

/// A preset robot by name, or `None`.
fn preset_hexapod(name: &str) -> Option<Robot<f64, 6>> {
    match name {
        "paper_prototype" => Some(paper_prototype()),
        "corner_hexapod" => Some(corner_hexapod()),
        _ => None,
    }
}

fn unknown_preset(name: &str) -> BadRequest {
    let names: Vec<&str> = PRESETS.iter().map(|p| p.0).collect();
    BadRequest::new(
        "robot.preset",
        format!(
            "unknown robot preset {name:?}: choose one of {}",
            names.join(", ")
        ),
    )
}

/// Plans a parsed request and renders the response body.
///
/// # Errors
/// A [`Refusal`]: the request is out of range, the robot file does not load, or the planner
/// refuses (its error, with leg, joint and the point of the path where it has them).
pub fn plan_json(request: &ViewRequest) -> Result<Value, Refusal> {
    match &request.robot {
        RobotChoice::Preset(name) => {
            if name == "quadruped" {
                plan_for(&quadruped(), request)
            } else {
                let robot = preset_hexapod(name).ok_or_else(|| unknown_preset(name))?;
                plan_for(&robot, request)
            }
        }
        RobotChoice::File(value) => {
            let count = value
                .get("legs")
                .and_then(Value::as_array)
                .map(Vec::len)
                .ok_or_else(|| {
                    BadRequest::new(
                        "robot.file",
                        "the robot description has no \"legs\" list: it must be \
                         {\"legs\": [...]}, the crate's JSON robot-file form",
                    )
                })?;
            let text = value.to_string();
            match count {
                4 => plan_for(&load::<4>(&text)?, request),
                6 => plan_for(&load::<6>(&text)?, request),
                8 => plan_for(&load::<8>(&text)?, request),
                n => Err(BadRequest::new(
                    "robot.file.legs",
                    format!("the robot description has {n} legs; the viewer plans for 4, 6 or 8"),
                )
                .into()),
            }
        }
    }
}

fn load<const N: usize>(text: &str) -> Result<Robot<f64, N>, Refusal> {
    Robot::<f64, N>::from_json_str(text).map_err(|e| Refusal::Robot(e.to_string()))
}

/// The planner configuration and plan request a viewer request stands for, for a robot of `N`
/// legs: what [`plan_json`] plans, so that a test can plan the same with hexapose directly.
///
/// # Errors
/// A [`Refusal`] for values out of range, lists of the wrong length, or a standing pose a leg
/// cannot reach.
pub fn to_planner<const N: usize>(
    robot: &Robot<f64, N>,
    request: &ViewRequest,
) -> Result<(PlannerConfig<f64, N>, PlanRequest<f64, N>), Refusal> {
    let from = check_triple("from_deg", request.from_deg)?;
    let to = check_triple("to_deg", request.to_deg)?;
    let mut translate = [0.0; 3];
    for (k, x) in request.translate_cm.iter().enumerate() {
        translate[k] = check_range(
            &format!("translate_cm[{k}]"),
            *x,
            (-TRANSLATE_RANGE_CM, TRANSLATE_RANGE_CM),
            "cm",
        )?;
    }
    if request.grounded.len() != N {
        return Err(BadRequest::new(
            "grounded",
            format!(
                "grounded has {} flags; this robot has {N} legs",
                request.grounded.len()
            ),
        )
        .into());
    }
    let mut grounded = [false; N];
    grounded.copy_from_slice(&request.grounded);
    let joints = stance_joints(robot, &request.stance)?;

    let paper_period = AnyProfile::<f64>::paper().duration();
    let (profile, natural) = match request.method {
        Method::Smooth => (Ok(AnyProfile::paper()), PeriodChoice::Natural),
        Method::JerkLimited => (
            AnyProfile::jerk_limited(1.0, 4.0, 20.0),
            PeriodChoice::Natural,
        ),
        Method::Trapezoidal => (AnyProfile::trapezoidal(paper_period), PeriodChoice::Natural),
        Method::Linear => (AnyProfile::linear(paper_period), PeriodChoice::Natural),
    };
    let profile = profile.map_err(|e| Refusal::Planner(Box::new(e), None))?;
    let period = match request.period {
        PeriodRequest::Natural => natural,
        PeriodRequest::Shortest => PeriodChoice::Shortest,
        PeriodRequest::Fixed(p) => {
            PeriodChoice::Fixed(check_range("period.fixed", p, PERIOD_RANGE_S, "s")?)
        }
    };
    let config = PlannerConfig {
        profile,
        period,
        ..PlannerConfig::new(*robot)
    };
    let plan_request = PlanRequest::attitude(
        joints,
        grounded,
        Attitude::from_degrees(from),
        Attitude::from_degrees(to),
    )
    .translated(Vector3::from(translate) / 100.0);
    Ok((config, plan_request))
}

fn stance_joints<const N: usize>(
    robot: &Robot<f64, N>,
    stance: &StanceChoice,
) -> Result<[Vector3<f64>; N], Refusal> {
    let mut joints = [Vector3::zeros(); N];
    match stance {
        StanceChoice::JointsDeg(list) => {
            if list.len() != N {
                return Err(BadRequest::new(
                    "stance.joints_deg",
                    format!(
                        "stance.joints_deg has {} legs' joints; this robot has {N} legs",
                        list.len()
                    ),
                )
                .into());
            }
            for (i, q) in list.iter().enumerate() {
                let q = check_triple(&format!("stance.joints_deg[{i}]"), *q)?;
                joints[i] = Vector3::from(q).map(f64::to_radians);
            }
        }
        StanceChoice::Standing { height_m, spread_m } => {
            let h = check_range("stance.standing.height_m", *height_m, STANDING_RANGE_M, "m")?;
            let r = check_range("stance.standing.spread_m", *spread_m, STANDING_RANGE_M, "m")?;
            for (i, leg) in robot.legs().iter().enumerate() {
                let yaw = leg.spec().mount_yaw;
                let p = Vector3::new(r * yaw.cos(), r * yaw.sin(), -h);
                joints[i] = leg.inverse(&p).map_err(|e| {
                    Refusal::BadRequest(BadRequest::new(
                        "stance.standing",
                        format!(
                            "leg {} cannot stand {h} m below and {r} m out from its heel: {e}",
                            i + 1
                        ),
                    ))
                })?;
            }
        }
    }
    Ok(joints)
}

type Plan<const N: usize> = PosturePlan<f64, N, AnyProfile<f64>>;

/// Plans `request` for `robot` and renders the response.
fn plan_for<const N: usize>(
    robot: &Robot<f64, N>,
    request: &ViewRequest,
) -> Result<Value, Refusal> {
    let rate = match request.rate_hz {
        Some(r) => check_range("rate_hz", r, RATE_RANGE_HZ, "Hz")?,
        None => DEFAULT_RATE_HZ,
    };
    let (config, plan_request) = to_planner(robot, request)?;
    let plan = PosturePlanner::new(config)
        .plan(&plan_request)
        .map_err(|e| Refusal::Planner(Box::new(e), Some(preview(robot, &plan_request))))?;
    render(&plan, rate).map_err(|e| Refusal::Planner(Box::new(e), None))
}

/// Every leg's heel, hip, knee and foot in W (m) at the request's start attitude and joints.
fn preview<const N: usize>(robot: &Robot<f64, N>, request: &PlanRequest<f64, N>) -> Value {
    let rot = request.from.matrix();
    let points: Vec<Vec<[f64; 3]>> = robot
        .legs()
        .iter()
        .zip(&request.joints)
        .map(|(leg, q)| leg_points(leg, q).iter().map(|p| v3(&(rot * p))).collect())
        .collect();
    json!({ "points_m": points })
}

/// The positions (body frame, m) of a leg's heel, hip (femur joint), knee and foot at joints
/// `q`, from the kinematic chain of [`Leg::forward`]: the leg's vertical plane points along
/// φ = ψ + σ·θ1, the coxa runs out along it, the femur rises by θ2 and the tibia by θ2 + θ3.
pub fn leg_points(leg: &Leg<f64>, q: &Vector3<f64>) -> [Vector3<f64>; 4] {
    let spec = leg.spec();
    let phi = spec.mount_yaw + leg.side_sign() * q.x;
    let (s, c) = phi.sin_cos();
    let l = &spec.links;
    let heel = *leg.mount();
    let along = |r: f64, z: f64| heel + Vector3::new(r * c, r * s, z);
    let hip = along(l.coxa, 0.0);
    let r_knee = l.coxa + l.femur * q.y.cos();
    let knee = along(r_knee, l.femur * q.y.sin());
    let foot = heel + leg.forward(q);
    [heel, hip, knee, foot]
}

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn deg3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x.to_degrees(), v.y.to_degrees(), v.z.to_degrees()]
}

/// The centre of pressure (W, m) of the plan at a sample, on the plan's ground plane: the point
/// whose distance to the support polygon is the sample's margin.
pub fn centre_of_pressure<const N: usize>(
    plan: &Plan<N>,
    sample: &hexapose::PlanSample<f64, N>,
) -> Option<Vector3<f64>> {
    let (rotation, omega, omega_dot): (Matrix3<f64>, _, _) = sample
        .attitude
        .motion(&sample.attitude_rates, &sample.attitude_accelerations);
    let motion = BodyMotion {
        rotation,
        position: Vector3::zeros(),
        omega,
        omega_dot,
        acceleration: Vector3::zeros(),
    };
    let config = plan.config();
    pressure_centre(plan.ground(), &config.mass, &motion, config.gravity).ok()
}

/// The support polygon's corners in W (m), in the polygon's order: the support feet at the
/// start that are vertices of the hull.
fn polygon_corners<const N: usize>(plan: &Plan<N>, feet: &[Vector3<f64>; N]) -> Vec<[f64; 3]> {
    let poly = plan.support_polygon();
    let mut out = Vec::new();
    for v in poly.vertices() {
        let best = (0..N)
            .filter(|&i| plan.roles()[i] == LegRole::Support)
            .map(|i| (i, (poly.to_plane(&feet[i]) - v).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, d)) = best {
            if d < 1e-9 {
                out.push(v3(&plan.ground().project(&feet[i])));
            }
        }
    }
    out
}

/// The response body of a plan sampled at `rate` Hz (lowered to keep within [`MAX_SAMPLES`]).
fn render<const N: usize>(plan: &Plan<N>, rate: f64) -> Result<Value, Error> {
    let period = plan.period();
    let rate = rate.min((MAX_SAMPLES - 1) as f64 / period);
    let robot = plan.robot();
    let mut samples = Vec::new();
    let mut first_feet = None;
    for s in plan.samples(rate)? {
        let s = s?;
        let rot = s.attitude.matrix();
        let points: Vec<Vec<[f64; 3]>> = robot
            .legs()
            .iter()
            .zip(&s.legs)
            .map(|(leg, m)| {
                leg_points(leg, &m.joints)
                    .iter()
                    .map(|p| v3(&(rot * p + s.position)))
                    .collect()
            })
            .collect();
        if first_feet.is_none() {
            first_feet = Some(s.feet);
        }
        let cop = centre_of_pressure(plan, &s).map(|p| v3(&p));
        samples.push(json!({
            "t": s.time,
            "attitude_deg": s.attitude.to_degrees(),
            "attitude_rates_deg_s": s.attitude_rates.to_degrees(),
            "position_m": v3(&s.position),
            "joints_deg": s.legs.iter().map(|m| deg3(&m.joints)).collect::<Vec<_>>(),
            "rates_deg_s": s.legs.iter().map(|m| deg3(&m.rates)).collect::<Vec<_>>(),
            "feet_m": s.feet.iter().map(v3).collect::<Vec<_>>(),
            "points_m": points,
            "cop_m": cop,
            "margin_m": s.margin,
        }));
    }
    let feet = first_feet.unwrap_or([Vector3::zeros(); N]);
    let report = plan.report();
    let limits: Vec<Value> = robot
        .legs()
        .iter()
        .map(|leg| {
            let l = leg.limits();
            let one = |j: &hexapose::JointLimits<f64>| {
                json!({
                    "min_deg": j.min.to_degrees(),
                    "max_deg": j.max.to_degrees(),
                    "max_rate_deg_s": j.max_rate.to_degrees(),
                })
            };
            json!([one(&l.coxa), one(&l.femur), one(&l.tibia)])
        })
        .collect();
    let swings: Vec<Value> = (0..N)
        .map(|i| match plan.follower_foot(i, 0.0) {
            None => Value::Null,
            Some(_) => {
                let steps = 40;
                let path: Vec<[f64; 3]> = (0..=steps)
                    .filter_map(|k| plan.follower_foot(i, period * k as f64 / steps as f64))
                    .map(|f| v3(&f.position))
                    .collect();
                json!(path)
            }
        })
        .collect();
    let ground = plan.ground();
    Ok(json!({
        "legs": N,
        "roles": plan.roles().iter().map(|r| r.name()).collect::<Vec<_>>(),
        "period_s": period,
        "rate_hz": rate,
        "footholds_m": plan.footholds().iter().map(|f| f.as_ref().map(v3)).collect::<Vec<_>>(),
        "swings_m": swings,
        "support_polygon_m": polygon_corners(plan, &feet),
        "ground": { "normal": v3(&ground.normal), "point_m": v3(&ground.point) },
        "threshold_m": plan.config().stability_threshold,
        "limits": limits,
        "report": {
            "static_margin_m": report.static_margin,
            "min_margin_m": report.min_margin,
            "min_margin_time_s": report.min_margin_time,
            "min_clearance_deg": report.min_clearance.to_degrees(),
            "min_clearance_leg": report.min_clearance_leg,
            "min_clearance_joint": report.min_clearance_joint.name(),
            "shortest_period_s": report.shortest_period,
            "text": report_text(plan),
        },
        "samples": samples,
    }))
}

/// The plan in words: roles, period, footholds, margins, clearance and peak rates.
pub fn report_text<const N: usize>(plan: &Plan<N>) -> String {
    let mut o = String::new();
    let (from, to) = plan.attitudes();
    let (f, t) = (from.to_degrees(), to.to_degrees());
    let _ = writeln!(
        o,
        "E_f = [{:.2}, {:.2}, {:.2}]° -> E_a = [{:.2}, {:.2}, {:.2}]°",
        f[0], f[1], f[2], t[0], t[1], t[2]
    );
    for (i, role) in plan.roles().iter().enumerate() {
        let _ = writeln!(o, "leg {}: {}", i + 1, role.name());
    }
    let r = plan.report();
    let _ = writeln!(
        o,
        "period T = {:.5} s (the joint limits allow {:.5} s)",
        plan.period(),
        r.shortest_period
    );
    for (i, fh) in plan.footholds().iter().enumerate() {
        if let Some(p) = fh {
            let p = p * 100.0;
            let _ = writeln!(
                o,
                "follower leg {} steps to [{:.2}, {:.2}, {:.2}] cm (world)",
                i + 1,
                p.x,
                p.y,
                p.z
            );
        }
    }
    let _ = writeln!(
        o,
        "stability margin: static {:.2} cm, minimum {:.2} cm at t = {:.3} s (threshold {:.2} cm)",
        r.static_margin * 100.0,
        r.min_margin * 100.0,
        r.min_margin_time,
        plan.config().stability_threshold * 100.0
    );
    let _ = writeln!(
        o,
        "smallest joint-limit clearance: {:.2}° (leg {} {}, t = {:.3} s)",
        r.min_clearance.to_degrees(),
        r.min_clearance_leg,
        r.min_clearance_joint,
        r.min_clearance_time
    );
    for (i, role) in plan.roles().iter().enumerate() {
        if *role == LegRole::Air {
            continue;
        }
        let p = r.peak_rates[i].map(f64::to_degrees);
        let l = r.rate_limits[i].map(f64::to_degrees);
        let _ = writeln!(
            o,
            "leg {} peak rates {:.1}, {:.1}, {:.1} °/s (limits {:.0}, {:.0}, {:.0})",
            i + 1,
            p[0],
            p[1],
            p[2],
            l[0],
            l[1],
            l[2]
        );
    }
    o
}

fn joint_name(j: Joint) -> &'static str {
    j.name()
}

/// The planner's error as the page gets it: the message (hexapose's `Display`), a kind, and
/// the leg (1-based), joint, reason and point of the path where the error has them.
pub fn planner_error_json(e: &Error) -> Value {
    let mut v = json!({ "kind": "planner", "message": e.to_string() });
    let set = |v: &mut Value, k: &str, x: Value| {
        if let Some(o) = v.as_object_mut() {
            o.insert(k.to_string(), x);
        }
    };
    match *e {
        Error::JointLimit {
            leg,
            joint,
            kind,
            time,
            ..
        } => {
            set(&mut v, "reason", json!(format!("{kind} limit")));
            set(&mut v, "leg", json!(leg));
            set(&mut v, "joint", json!(joint_name(joint)));
            set(&mut v, "time_s", json!(time));
        }
        Error::OutOfReach { leg, .. } => {
            set(&mut v, "reason", json!("out of reach"));
            set(&mut v, "leg", json!(leg));
        }
        Error::Singular { leg, reason, .. } => {
            set(&mut v, "reason", json!(reason));
            set(&mut v, "leg", json!(leg));
        }
        Error::HalfTurn { leg, joint, .. } => {
            set(
                &mut v,
                "reason",
                json!("half a turn from the measured angle"),
            );
            set(&mut v, "leg", json!(leg));
            set(&mut v, "joint", json!(joint_name(joint)));
        }
        Error::TooFewSupportLegs { count, blocked, .. } => {
            set(
                &mut v,
                "reason",
                json!(format!("only {count} legs can keep their feet fixed")),
            );
            let list: Vec<Value> = blocked
                .iter()
                .map(|b| {
                    let (reason, joint) = match b.cause {
                        Cause::JointLimit { joint, .. } => ("joint limit", Some(joint.name())),
                        Cause::HalfTurn { joint } => ("half turn", Some(joint.name())),
                        Cause::OutOfReach { .. } => ("out of reach", None),
                        Cause::Singular { .. } => ("singular", None),
                        _ => ("inverse kinematics fails", None),
                    };
                    json!({
                        "leg": b.leg,
                        "at_s": b.at_s,
                        "attitude_deg": b.attitude.map(f64::to_degrees),
                        "reason": reason,
                        "joint": joint,
                        "cause": b.cause.to_string(),
                    })
                })
                .collect();
            if let Some(first) = list.first() {
                set(&mut v, "leg", first["leg"].clone());
                set(&mut v, "joint", first["joint"].clone());
                set(&mut v, "at_s", first["at_s"].clone());
            }
            set(&mut v, "blocked", json!(list));
        }
        Error::Unstable { time, support, .. } => {
            set(
                &mut v,
                "reason",
                json!("stability margin below the threshold"),
            );
            set(&mut v, "time_s", json!(time));
            set(&mut v, "support", json!(support.iter().collect::<Vec<_>>()));
        }
        Error::GroundContact { leg, at_s, .. } => {
            set(
                &mut v,
                "reason",
                json!("a foot in the air touches the ground"),
            );
            set(&mut v, "leg", json!(leg));
            set(&mut v, "at_s", json!(at_s));
        }
        Error::OffGround { leg, .. } => {
            set(
                &mut v,
                "reason",
                json!("a grounded foot is off the ground plane"),
            );
            set(&mut v, "leg", json!(leg));
        }
        Error::NoFoothold { leg } => {
            set(&mut v, "reason", json!("no foothold"));
            set(&mut v, "leg", json!(leg));
        }
        Error::NonFinite { leg, .. } => {
            set(&mut v, "reason", json!("not finite"));
            set(&mut v, "leg", json!(leg));
        }
        Error::InvalidRobot { leg, reason, .. } => {
            set(&mut v, "reason", json!(reason));
            set(&mut v, "leg", json!(leg));
        }
        Error::InvalidParameter { name, reason, .. } => {
            set(&mut v, "reason", json!(reason));
            set(&mut v, "field", json!(name));
        }
        Error::OutOfRange { name, .. } => {
            set(&mut v, "reason", json!("out of range"));
            set(&mut v, "field", json!(name));
        }
        _ => {}
    }
    v
}

/// Every preset's default request, as the page fills its form with: the paper's Section 5
/// maneuver for the prototype (legs 4 and 5 in the air), and for the others every leg at one
/// stance on a flat floor with a pitch-and-roll target.
pub fn presets_json() -> Value {
    let paper = PlanRequest::<f64, 6>::paper_section5();
    let deg = |q: &Vector3<f64>| deg3(q);
    let entries: Vec<Value> = PRESETS
        .iter()
        .map(|(name, label)| {
            let (joints, grounded, from, to): (Vec<[f64; 3]>, Vec<bool>, [f64; 3], [f64; 3]) =
                match *name {
                    "paper_prototype" => (
                        paper.joints.iter().map(deg).collect(),
                        paper.grounded.to_vec(),
                        paper.from.to_degrees(),
                        paper.to.to_degrees(),
                    ),
                    "corner_hexapod" => (
                        vec![[0.0, 15.0, -105.0]; 6],
                        vec![true; 6],
                        [0.0; 3],
                        [0.0, 10.0, -8.0],
                    ),
                    _ => (
                        vec![[0.0, 20.0, -100.0]; 4],
                        vec![true; 4],
                        [0.0; 3],
                        [0.0, 8.0, 6.0],
                    ),
                };
            let round = |x: f64| (x * 1e9).round() / 1e9;
            json!({
                "name": name,
                "label": label,
                "legs": joints.len(),
                "request": {
                    "robot": { "preset": name },
                    "stance": { "joints_deg": joints.iter().map(|q| q.map(round)).collect::<Vec<_>>() },
                    "grounded": grounded,
                    "from_deg": from.map(round),
                    "to_deg": to.map(round),
                    "method": "smooth",
                    "period": "natural",
                }
            })
        })
        .collect();
    json!({ "presets": entries, "max_angle_deg": MAX_ANGLE_DEG })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapose::approx::assert_relative_eq;

    fn paper_request() -> ViewRequest {
        let v = &presets_json()["presets"][0]["request"];
        serde_json::from_value(v.clone()).expect("the preset request parses")
    }

    #[test]
    fn leg_points_end_at_the_foot_and_keep_the_link_lengths() {
        let robot = corner_hexapod::<f64>();
        for leg in robot.legs() {
            let q = Vector3::new(0.3, 0.4, -1.2);
            let [heel, hip, knee, foot] = leg_points(leg, &q);
            let l = leg.links();
            assert_relative_eq!(foot, leg.foot_in_body(&q), epsilon = 1e-12);
            assert_relative_eq!((hip - heel).norm(), l.coxa, epsilon = 1e-12);
            assert_relative_eq!((knee - hip).norm(), l.femur, epsilon = 1e-12);
            assert_relative_eq!((foot - knee).norm(), l.tibia, epsilon = 1e-12);
        }
    }

    #[test]
    fn the_centre_of_pressure_has_the_samples_margin() {
        let request = paper_request();
        let (config, req) = to_planner(&paper_prototype(), &request).expect("in range");
        let plan = PosturePlanner::new(config).plan(&req).expect("plans");
        for s in plan.samples(20.0).expect("rate") {
            let s = s.expect("sample");
            let cop = centre_of_pressure(&plan, &s).expect("a pressure centre");
            assert_relative_eq!(
                plan.support_polygon().margin(&cop),
                s.margin,
                epsilon = 1e-9
            );
        }
    }

    #[test]
    fn the_paper_request_plans_as_the_library_does() {
        let request = paper_request();
        let v = plan_json(&request).expect("plans");
        let plan = hexapose::HexapodPlanner::<f64>::paper()
            .plan(&PlanRequest::paper_section5())
            .expect("plans");
        let roles: Vec<&str> = plan.roles().iter().map(|r| r.name()).collect();
        assert_eq!(v["roles"], json!(roles));
        assert_relative_eq!(v["period_s"].as_f64().expect("a number"), plan.period());
        assert_eq!(v["support_polygon_m"].as_array().map(Vec::len), Some(3));
        let samples = v["samples"].as_array().expect("samples");
        assert_eq!(
            samples.len(),
            plan.samples(DEFAULT_RATE_HZ).expect("rate").count()
        );
        for (i, role) in roles.iter().enumerate() {
            assert_eq!(
                v["swings_m"][i].is_array(),
                *role == "follower",
                "leg {}",
                i + 1
            );
            assert_eq!(
                v["footholds_m"][i].is_array(),
                *role == "follower",
                "leg {}",
                i + 1
            );
        }
        assert!(
            roles.contains(&"follower"),
            "the paper's maneuver has a follower"
        );
    }

    #[test]
    fn a_long_plan_is_sent_at_a_lower_rate() {
        let mut request = paper_request();
        request.period = PeriodRequest::Fixed(50.0);
        request.rate_hz = Some(240.0);
        let v = plan_json(&request).expect("plans");
        let n = v["samples"].as_array().map(Vec::len).expect("samples");
        assert!(n <= MAX_SAMPLES && n > MAX_SAMPLES / 2, "{n}");
        assert!(v["rate_hz"].as_f64().expect("rate") < 240.0);
    }

    #[test]
    fn out_of_range_values_are_refused_with_their_field() {
        type Edit = fn(&mut ViewRequest);
        let cases: [(Edit, &str); 6] = [
            (|r| r.to_deg[1] = 500.0, "to_deg[1]"),
            (|r| r.from_deg[0] = f64::NAN, "from_deg[0]"),
            (|r| r.period = PeriodRequest::Fixed(0.0), "period.fixed"),
            (|r| r.rate_hz = Some(1e6), "rate_hz"),
            (|r| r.grounded.pop().map(drop).unwrap_or(()), "grounded"),
            (
                |r| r.robot = RobotChoice::Preset("spider".into()),
                "robot.preset",
            ),
        ];
        for (edit, field) in cases {
            let mut r = paper_request();
            edit(&mut r);
            match plan_json(&r) {
                Err(Refusal::BadRequest(b)) => assert_eq!(b.field.as_deref(), Some(field)),
                other => panic!("{field}: {other:?}"),
            }
        }
    }

    #[test]
    fn a_standing_pose_puts_every_foot_where_asked() {
        let robot = quadruped::<f64>();
        let stance = StanceChoice::Standing {
            height_m: 0.1,
            spread_m: 0.12,
        };
        let joints = stance_joints(&robot, &stance).expect("reachable");
        for (leg, q) in robot.legs().iter().zip(&joints) {
            let p = leg.forward(q);
            assert_relative_eq!(p.z, -0.1, epsilon = 1e-9);
            assert_relative_eq!(p.xy().norm(), 0.12, epsilon = 1e-9);
        }
        let far = StanceChoice::Standing {
            height_m: 0.9,
            spread_m: 0.9,
        };
        assert!(matches!(
            stance_joints(&robot, &far),
            Err(Refusal::BadRequest(b)) if b.message.contains("leg 1 cannot stand")
        ));
    }

    #[test]
    fn a_refusal_names_its_leg_and_joint() {
        let e = Error::JointLimit {
            leg: Some(3),
            joint: Joint::Femur,
            kind: hexapose::LimitKind::Rate,
            value: 1.0,
            bound: 0.5,
            time: Some(0.25),
        };
        let v = planner_error_json(&e);
        assert_eq!(v["leg"], 3);
        assert_eq!(v["joint"], "femur");
        assert_eq!(v["time_s"], 0.25);
        assert_eq!(v["message"], e.to_string());
    }
}
