//! Shared by the `quadruped` and `phantomx` examples: parse the arguments, plan a pitch-and-roll
//! change for any robot, and print the leg layout, the roles, the period and a joint table.
//!
//! Options (angles in degrees):
//! - `--to a,b,g`: the target attitude E_a (yaw, pitch, roll; the start is level);
//! - `--shortest`: the shortest period the joint limits allow (default: the paper's S-curve at
//!   its natural period, 1.98889 s);
//! - `--rate HZ`: rows per second of the joint table (default 10).

use std::fmt::Write as _;
use std::process::ExitCode;

use hexapose::{
    Attitude, LegRole, PeriodChoice, PlanRequest, PlannerConfig, PosturePlanner, Robot, Side,
};
use nalgebra::Vector3;

/// A robot, the stance it starts from and the default target.
pub(crate) struct Demo<const N: usize> {
    /// What the output calls the robot.
    pub(crate) name: &'static str,
    pub(crate) robot: Robot<f64, N>,
    /// The joint angles (deg) of every leg at the start: with every mount at body height zero
    /// and the body level, equal angles put every foot at the same height, so all the feet stand
    /// on one flat floor.
    pub(crate) stance_deg: [f64; 3],
    /// The default target attitude E_a (deg).
    pub(crate) to_deg: [f64; 3],
}

struct Args {
    to: [f64; 3],
    shortest: bool,
    rate: f64,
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
        *o = p
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{what}: {p:?} is not a finite number"))?;
    }
    Ok(out)
}

fn parse_args(argv: &[String], default_to: [f64; 3]) -> Result<Args, String> {
    let mut args = Args {
        to: default_to,
        shortest: false,
        rate: 10.0,
    };
    let mut it = argv.iter();
    while let Some(flag) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match flag.as_str() {
            "--to" => args.to = parse_triple(&value("--to")?, "--to")?,
            "--shortest" => args.shortest = true,
            "--rate" => {
                let v = value("--rate")?;
                args.rate = v
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|r| r.is_finite() && *r > 0.0 && *r <= 10_000.0)
                    .ok_or_else(|| format!("--rate: expected a number in (0, 10000], got {v:?}"))?;
            }
            "--help" | "-h" => return Err("usage: [--to a,b,g] [--shortest] [--rate HZ]".into()),
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    Ok(args)
}

fn report<const N: usize>(demo: &Demo<N>, args: &Args) -> Result<String, String> {
    let q = Vector3::from(demo.stance_deg).map(f64::to_radians);
    let request = PlanRequest::attitude(
        [q; N],
        [true; N],
        Attitude::zero(),
        Attitude::from_degrees(args.to),
    );
    let config = PlannerConfig {
        period: if args.shortest {
            PeriodChoice::Shortest
        } else {
            PeriodChoice::Natural
        },
        ..PlannerConfig::new(demo.robot)
    };
    let plan = PosturePlanner::new(config)
        .plan(&request)
        .map_err(|e| format!("cannot plan: {e}"))?;

    let mut o = String::new();
    let _ = writeln!(o, "hexapose: {}, {N} legs", demo.name);
    let _ = writeln!(o, "\nleg layout (body frame: x right, y forward):");
    for (i, leg) in demo.robot.legs().iter().enumerate() {
        let spec = leg.spec();
        let m = spec.mount.map(|v| v * 100.0);
        let side = match spec.side {
            Side::Left => "left, σ = -1",
            Side::Right => "right, σ = +1",
        };
        let _ = writeln!(
            o,
            "  leg {}: heel at ({:6.1}, {:6.1}, {:4.1}) cm, mount yaw ψ = {:6.1}°, {side}",
            i + 1,
            m[0],
            m[1],
            m[2],
            spec.mount_yaw.to_degrees()
        );
    }
    let s = demo.stance_deg;
    let _ = writeln!(
        o,
        "\nstance: every leg at θ = ({}, {}, {})°, all feet on the flat floor, body level",
        s[0], s[1], s[2]
    );
    let t = args.to;
    let _ = writeln!(
        o,
        "E_f = [0, 0, 0] deg  ->  E_a = [{}, {}, {}] deg",
        t[0], t[1], t[2]
    );
    let _ = writeln!(o, "\nleg roles:");
    for (i, role) in plan.roles().iter().enumerate() {
        let _ = writeln!(o, "  leg {}: {}", i + 1, role.name());
    }
    let r = plan.report();
    let why = if args.shortest {
        "the shortest that the joint limits and the stability margin allow".to_string()
    } else {
        format!(
            "the paper's S-curve, A = 8 s^-3, T_a = 0.3 s; the joint limits would allow {:.5} s",
            r.shortest_period
        )
    };
    let _ = writeln!(o, "\nperiod T = {:.5} s ({why})", plan.period());
    for (i, fh) in plan.footholds().iter().enumerate() {
        if let Some(p) = fh {
            let p = p * 100.0;
            let _ = writeln!(
                o,
                "follower leg {} steps to (world, cm) [{:.2}, {:.2}, {:.2}]",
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
        "smallest joint-limit clearance: {:.2} deg (leg {} {})",
        r.min_clearance.to_degrees(),
        r.min_clearance_leg,
        r.min_clearance_joint
    );

    let _ = writeln!(o, "\njoint trajectories at {} Hz (deg):", args.rate);
    // Every label and every value is right-aligned in a column COL wide, one space apart; a
    // leg's name spans its three joint columns.
    const COL: usize = 7;
    let moving: Vec<usize> = (0..N)
        .filter(|&i| plan.roles()[i] != LegRole::Air)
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
    for s in plan.samples(args.rate).map_err(|e| e.to_string())? {
        let s = s.map_err(|e| e.to_string())?;
        let e = s.attitude.to_degrees();
        let e = e.map(shown);
        let _ = write!(
            o,
            "{:COL$.3} {:COL$.2} {:COL$.2} {:COL$.2}",
            s.time, e[0], e[1], e[2]
        );
        for &i in &moving {
            let q = s.legs[i].joints.map(|x| shown(x.to_degrees()));
            let _ = write!(o, " {:COL$.2} {:COL$.2} {:COL$.2}", q.x, q.y, q.z);
        }
        let _ = writeln!(o);
    }
    Ok(o)
}

/// Rounded to the two printed decimals, so that a tiny negative prints as 0.00, not -0.00.
fn shown(x: f64) -> f64 {
    (x * 100.0).round() / 100.0 + 0.0
}

/// Runs a demo from the command line: prints the report, or one `error:` line and exits 1.
pub(crate) fn main<const N: usize>(demo: &Demo<N>) -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    match parse_args(&argv, demo.to_deg).and_then(|args| report(demo, &args)) {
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
