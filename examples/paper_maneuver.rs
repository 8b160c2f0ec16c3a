//! The paper's Section 5 maneuver, planned end to end.
//!
//! ```text
//! cargo run --release --example paper_maneuver                       # readable report
//! cargo run --release --example paper_maneuver -- --format csv       # 100 Hz CSV
//! cargo run --release --example paper_maneuver -- --method trapezoidal --period 2.5
//! ```
//!
//! Options (angles in degrees, as in the paper):
//! - `--from a,b,g` / `--to a,b,g`: E_f and E_a (default 0,5,0 and 5,18,10);
//! - `--translate dx,dy,dz`: move the body origin by this much (cm, world frame) on the same
//!   path parameter as the attitude (default 0,0,0: the paper's attitude-only change);
//! - `--method smooth|jerk-limited|trapezoidal|linear` (default smooth: A = 8 s⁻³, T_a = 0.3 s);
//! - `--period SECONDS`: a fixed period (default: the profile's own; 1.98889 s for the paper's
//!   S-curve, and the same for the baselines so that they compare on one period);
//! - `--shortest`: the shortest period the joint limits allow;
//! - `--rate HZ`: samples per second (default 100 for csv and json, 10 for the table);
//! - `--format table|csv|json`;
//! - `--leg I=Q1,Q2,Q3` (repeatable): override leg I's measured joint angles;
//! - `--grounded 1,2,3,6`: which legs touch the ground.
//!
//! Legs 4 and 5 default to the air pose `PAPER_AIR_POSE_DEG` (femur up 30°, knee −90°).
//!
//! The CSV format is a contract: `# key: value` comment lines (`period_s`, `leg1`..`leg6` roles,
//! `min_margin_m`, ...), then the header
//! `t,yaw,pitch,roll,yaw_rate,pitch_rate,roll_rate,leg1_q1..leg6_q3,leg1_dq1..leg6_dq3,x,y,z,x_rate,y_rate,z_rate`,
//! in seconds, degrees, degrees per second, and for the body origin's position and velocity in
//! the world frame centimetres and centimetres per second; rows from t = 0 to t = period
//! inclusive.

use std::fmt::Write as _;
use std::process::ExitCode;

use hexapose::profile::AnyProfile;
use hexapose::robot::PAPER_TABLE2_RATE_LIMITS_DEG_S;
use hexapose::{
    Attitude, PeriodChoice, PlanRequest, PlannerConfig, PosturePlan, PosturePlanner, Profile,
};
use nalgebra::Vector3;

#[derive(Clone, Copy, PartialEq)]
enum Format {
    Table,
    Csv,
    Json,
}

struct Args {
    request: PlanRequest<f64, 6>,
    method: String,
    period: Option<f64>,
    shortest: bool,
    rate: Option<f64>,
    format: Format,
}

fn parse_triple(s: &str, what: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!(
            "{what}: expected three comma-separated numbers, got {s:?}"
        ));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(parts) {
        let v: f64 = p
            .trim()
            .parse()
            .map_err(|_| format!("{what}: {p:?} is not a number"))?;
        if !v.is_finite() {
            return Err(format!("{what}: {p:?} is not finite"));
        }
        *o = v;
    }
    Ok(out)
}

fn parse_positive(s: &str, what: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("{what}: expected a positive number, got {s:?}")),
    }
}

fn parse_args(argv: &[String]) -> Result<Args, String> {
    let mut args = Args {
        request: PlanRequest::paper_section5(),
        method: "smooth".into(),
        period: None,
        shortest: false,
        rate: None,
        format: Format::Table,
    };
    let mut it = argv.iter();
    while let Some(flag) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match flag.as_str() {
            "--from" => args.request.from = Attitude::from_degrees(parse_triple(&value("--from")?, "--from")?),
            "--to" => args.request.to = Attitude::from_degrees(parse_triple(&value("--to")?, "--to")?),
            "--translate" => {
                let d = parse_triple(&value("--translate")?, "--translate")?;
                args.request = args.request.translated(Vector3::from(d) / 100.0);
            }
            "--method" => {
                let m = value("--method")?;
                if !["smooth", "jerk-limited", "trapezoidal", "linear"].contains(&m.as_str()) {
                    return Err(format!(
                        "--method: expected smooth, jerk-limited, trapezoidal or linear, got {m:?}"
                    ));
                }
                args.method = m;
            }
            "--period" => args.period = Some(parse_positive(&value("--period")?, "--period")?),
            "--shortest" => args.shortest = true,
            "--rate" => args.rate = Some(parse_positive(&value("--rate")?, "--rate")?),
            "--format" => {
                args.format = match value("--format")?.as_str() {
                    "table" => Format::Table,
                    "csv" => Format::Csv,
                    "json" => Format::Json,
                    other => return Err(format!("--format: expected table, csv or json, got {other:?}")),
                }
            }
            "--leg" => {
                let v = value("--leg")?;
                let (i, q) = v
                    .split_once('=')
                    .ok_or_else(|| format!("--leg: expected I=Q1,Q2,Q3, got {v:?}"))?;
                let i: usize = i
                    .trim()
                    .parse()
                    .ok()
                    .filter(|i| (1..=6).contains(i))
                    .ok_or_else(|| format!("--leg: leg number must be 1 to 6, got {i:?}"))?;
                let q = parse_triple(q, "--leg")?;
                args.request.joints[i - 1] = Vector3::from(q).map(f64::to_radians);
            }
            "--grounded" => {
                let v = value("--grounded")?;
                let mut g = [false; 6];
                for p in v.split(',') {
                    let i: usize = p
                        .trim()
                        .parse()
                        .ok()
                        .filter(|i| (1..=6).contains(i))
                        .ok_or_else(|| format!("--grounded: leg numbers must be 1 to 6, got {p:?}"))?;
                    g[i - 1] = true;
                }
                args.request.grounded = g;
            }
            "--help" | "-h" => {
                return Err("usage: paper_maneuver [--from a,b,g] [--to a,b,g] [--translate dx,dy,dz] [--method smooth|jerk-limited|trapezoidal|linear] [--period S] [--shortest] [--rate HZ] [--format table|csv|json] [--leg I=Q1,Q2,Q3]... [--grounded 1,2,3,6]".into())
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    if args.shortest && args.period.is_some() {
        return Err("--shortest and --period exclude each other".into());
    }
    Ok(args)
}

type Plan = PosturePlan<f64, 6, AnyProfile<f64>>;

fn plan(args: &Args) -> Result<Plan, String> {
    // The baselines compare on the paper's own period unless one is given.
    let paper_period = AnyProfile::<f64>::paper().duration();
    let shape_period = args.period.unwrap_or(paper_period);
    let profile = match args.method.as_str() {
        "smooth" => Ok(AnyProfile::paper()),
        "jerk-limited" => AnyProfile::jerk_limited(1.0, 4.0, 20.0),
        "trapezoidal" => AnyProfile::trapezoidal(shape_period),
        _ => AnyProfile::linear(shape_period),
    }
    .map_err(|e| e.to_string())?;
    let period = if args.shortest {
        PeriodChoice::Shortest
    } else if let Some(p) = args.period {
        PeriodChoice::Fixed(p)
    } else if args.method == "jerk-limited" {
        PeriodChoice::Fixed(paper_period)
    } else {
        PeriodChoice::Natural
    };
    let config = PlannerConfig {
        profile,
        period,
        ..PlannerConfig::paper()
    };
    PosturePlanner::new(config)
        .plan(&args.request)
        .map_err(|e| format!("cannot plan: {e}"))
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn table(plan: &Plan, rate: f64) -> Result<String, String> {
    let mut o = String::new();
    let (from, to) = plan.attitudes();
    let r = plan.report();
    let _ = writeln!(o, "hexapose: the paper's Section 5 posture adjustment");
    let f = from.to_degrees();
    let t = to.to_degrees();
    let _ = writeln!(
        o,
        "E_f = [{:.2}, {:.2}, {:.2}] deg  ->  E_a = [{:.2}, {:.2}, {:.2}] deg",
        f[0], f[1], f[2], t[0], t[1], t[2]
    );
    let path = plan.trajectory().path();
    let (c0, c1) = (
        path.start_position() * 100.0,
        path.target_position() * 100.0,
    );
    let _ = writeln!(
        o,
        "c_f = [{:.2}, {:.2}, {:.2}] cm  ->  c_a = [{:.2}, {:.2}, {:.2}] cm (body origin, world)",
        c0.x, c0.y, c0.z, c1.x, c1.y, c1.z
    );
    let _ = writeln!(o, "\nleg roles:");
    for (i, role) in plan.roles().iter().enumerate() {
        let _ = writeln!(o, "  leg {}: {}", i + 1, role.name());
    }
    let _ = writeln!(o, "\nperiod T = {:.5} s", plan.period());
    for (i, fh) in plan.footholds().iter().enumerate() {
        if let Some(p) = fh {
            let p = p * 100.0;
            let _ = writeln!(
                o,
                "follower leg {} foothold (world, cm) = [{:.2}, {:.2}, {:.2}]",
                i + 1,
                p.x,
                p.y,
                p.z
            );
        }
    }
    let _ = writeln!(
        o,
        "stability margin: static {:.2} cm, minimum {:.2} cm at t = {:.3} s, proven ≥ {:.2} cm \
         everywhere",
        r.static_margin * 100.0,
        r.min_margin * 100.0,
        r.min_margin_time,
        r.min_margin_bound * 100.0
    );
    let _ = writeln!(
        o,
        "smallest joint-limit clearance: {:.2} deg (leg {} {}, t = {:.3} s)",
        deg(r.min_clearance),
        r.min_clearance_leg,
        r.min_clearance_joint,
        r.min_clearance_time
    );
    let _ = writeln!(
        o,
        "shortest period under the joints' rate limits: {:.5} s",
        r.shortest_period
    );
    let ve = PAPER_TABLE2_RATE_LIMITS_DEG_S.map(f64::to_radians);
    let _ = writeln!(
        o,
        "shortest period Table 2's V_e = (5, 20, 15) deg/s would allow: {:.3} s",
        plan.shortest_period_with_rate_limits(ve)
            .expect("Table 2's V_e are rate limits a robot accepts")
    );
    let _ = writeln!(o, "\npeak joint rates (deg/s) against the limits:");
    for (i, role) in plan.roles().iter().enumerate() {
        if role.name() == "air" {
            continue;
        }
        let p = r.peak_rates[i].map(deg);
        let l = r.rate_limits[i].map(deg);
        let _ = writeln!(
            o,
            "  leg {} ({:>8}): {:7.2} {:7.2} {:7.2}   (limits {:.0} {:.0} {:.0})",
            i + 1,
            role.name(),
            p[0],
            p[1],
            p[2],
            l[0],
            l[1],
            l[2]
        );
    }
    let _ = writeln!(o, "\njoint trajectories at {rate} Hz (deg):");
    // Every label and every value is right-aligned in a column COL wide, one space apart; a
    // leg's name spans its three joint columns.
    const COL: usize = 7;
    let moving: Vec<usize> = (0..plan.roles().len())
        .filter(|&i| plan.roles()[i].name() != "air")
        .collect();
    let mut legs = format!("{:COL$} {:COL$} {:COL$} {:COL$}", "", "", "", "");
    let mut labels = format!(
        "{:>COL$} {:>COL$} {:>COL$} {:>COL$}",
        "t (s)", "yaw", "pitch", "roll"
    );
    for &i in &moving {
        let _ = write!(legs, " {:>w$}", format!("leg {}", i + 1), w = 3 * COL + 2);
        let _ = write!(labels, " {:>COL$} {:>COL$} {:>COL$}", "q1", "q2", "q3");
    }
    let _ = writeln!(o, "{legs}\n{labels}");
    for s in plan.samples(rate).map_err(|e| e.to_string())? {
        let s = s.map_err(|e| e.to_string())?;
        let e = s.attitude.to_degrees();
        let _ = write!(
            o,
            "{:COL$.3} {:COL$.2} {:COL$.2} {:COL$.2}",
            s.time, e[0], e[1], e[2]
        );
        for &i in &moving {
            let q = s.legs[i].joints.map(deg);
            let _ = write!(o, " {:COL$.2} {:COL$.2} {:COL$.2}", q.x, q.y, q.z);
        }
        let _ = writeln!(o);
    }
    Ok(o)
}

fn csv(plan: &Plan, rate: f64) -> Result<String, String> {
    let mut o = String::new();
    let r = plan.report();
    let _ = writeln!(o, "# period_s: {:.9}", plan.period());
    for (i, role) in plan.roles().iter().enumerate() {
        let _ = writeln!(o, "# leg{}: {}", i + 1, role.name());
    }
    let _ = writeln!(o, "# min_margin_m: {:.9}", r.min_margin);
    let _ = writeln!(o, "# static_margin_m: {:.9}", r.static_margin);
    let _ = writeln!(o, "# shortest_period_s: {:.9}", r.shortest_period);
    let _ = writeln!(o, "# units: s, deg, deg/s; x,y,z in cm and cm/s");
    let mut header = String::from("t,yaw,pitch,roll,yaw_rate,pitch_rate,roll_rate");
    for prefix in ["q", "dq"] {
        for i in 1..=6 {
            for j in 1..=3 {
                let _ = write!(header, ",leg{i}_{prefix}{j}");
            }
        }
    }
    header.push_str(",x,y,z,x_rate,y_rate,z_rate");
    let _ = writeln!(o, "{header}");
    for s in plan.samples(rate).map_err(|e| e.to_string())? {
        let s = s.map_err(|e| e.to_string())?;
        let e = s.attitude.to_degrees();
        let d = s.attitude_rates.to_degrees();
        let _ = write!(
            o,
            "{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            s.time, e[0], e[1], e[2], d[0], d[1], d[2]
        );
        for leg in &s.legs {
            for q in leg.joints.iter() {
                let _ = write!(o, ",{:.6}", deg(*q));
            }
        }
        for leg in &s.legs {
            for q in leg.rates.iter() {
                let _ = write!(o, ",{:.6}", deg(*q));
            }
        }
        for x in s.position.iter().chain(s.velocity.iter()) {
            let _ = write!(o, ",{:.6}", x * 100.0);
        }
        let _ = writeln!(o);
    }
    Ok(o)
}

fn json(plan: &Plan, rate: f64) -> Result<String, String> {
    let samples: Result<Vec<_>, _> = plan.samples(rate).map_err(|e| e.to_string())?.collect();
    let samples = samples.map_err(|e| e.to_string())?;
    let value = serde_json::json!({
        "units": "SI: s, rad, rad/s, m",
        "period_s": plan.period(),
        "roles": plan.roles(),
        "footholds_m": plan.footholds(),
        "report": plan.report(),
        "samples": samples,
    });
    serde_json::to_string_pretty(&value).map_err(|e| e.to_string())
}

fn run() -> Result<String, String> {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = parse_args(&argv)?;
    let plan = plan(&args)?;
    match args.format {
        Format::Table => table(&plan, args.rate.unwrap_or(10.0)),
        Format::Csv => csv(&plan, args.rate.unwrap_or(100.0)),
        Format::Json => json(&plan, args.rate.unwrap_or(100.0)),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
