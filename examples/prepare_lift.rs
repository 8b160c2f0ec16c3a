//! Getting ready to lift a leg: the paper's robot stands on all six legs; to lift leg 1 it must
//! first move its body so that the other five keep it up with some margin. `shift_for_lift`
//! computes that shift (toward the deepest point of the other feet's support polygon, as far as
//! the joints allow); the planner plans it; the margin without leg 1 is printed before and after.
//!
//! Run: `cargo run --release --example prepare_lift` (`--leg N` for another leg, 1 to 6;
//! `--margin CM` for the margin asked for, default 6 cm).

use std::process::ExitCode;

use hexapose::nalgebra::Vector3;
use hexapose::stability::{pressure_centre, BodyMotion, SupportPolygon};
use hexapose::{
    paper_prototype, Attitude, BodyPose, PlanRequest, PlannerConfig, PosturePlanner, Stance,
};

fn parse() -> Result<(usize, f64), String> {
    let (mut leg, mut margin_cm) = (1usize, 6.0f64);
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--leg" => {
                leg = value
                    .trim()
                    .parse()
                    .ok()
                    .filter(|l| (1..=6).contains(l))
                    .ok_or_else(|| format!("--leg: expected 1 to 6, got {value:?}"))?
            }
            "--margin" => {
                margin_cm = value
                    .trim()
                    .parse()
                    .ok()
                    .filter(|m: &f64| m.is_finite())
                    .ok_or_else(|| format!("--margin: {value:?} is not a number"))?
            }
            other => return Err(format!("unknown argument {other:?} (--leg N, --margin CM)")),
        }
    }
    Ok((leg, margin_cm))
}

fn run() -> Result<String, String> {
    let (leg, margin_cm) = parse()?;
    let err = |e: hexapose::Error| e.to_string();
    let config = PlannerConfig::new(paper_prototype::<f64>());
    let standing = PlanRequest::attitude(
        [Vector3::new(0.0, 0.3, -1.6); 6],
        [true; 6],
        Attitude::zero(),
        Attitude::zero(),
    );
    // The static margin without the leg, with the body at rest at `pose`.
    let stance = Stance::measure(
        &config.robot,
        &standing.joints,
        standing.grounded,
        &standing.start_pose(),
    )
    .map_err(err)?;
    let ground = hexapose::Plane::through_points(&stance.feet).map_err(err)?;
    let mut others = [true; 6];
    others[leg - 1] = false;
    let polygon = SupportPolygon::new(&ground, &stance.feet, &others).map_err(err)?;
    let margin_at = |pose: &BodyPose<f64>| -> Result<f64, String> {
        let motion = BodyMotion {
            position: pose.position,
            ..BodyMotion::at_rest(pose.attitude.matrix())
        };
        let cop = pressure_centre(&ground, &config.mass, &motion, config.gravity).map_err(err)?;
        Ok(polygon.margin(&cop))
    };

    let mut out = format!(
        "paper robot standing on six legs; preparing to lift leg {leg} with {margin_cm:.1} cm of margin\n"
    );
    out += &format!(
        "before: body at [0.00, 0.00, 0.00] cm, margin without leg {leg}: {:.2} cm \
         (the other feet's deepest point allows {:.2} cm)\n",
        margin_at(&standing.start_pose())? * 100.0,
        polygon.deepest_point().1 * 100.0
    );
    let request = standing
        .shift_for_lift(&config, leg - 1, margin_cm / 100.0)
        .map_err(err)?;
    let plan = PosturePlanner::new(config)
        .plan(&request)
        .map_err(|e| format!("cannot plan the shift: {e}"))?;
    let end = plan.sample(plan.period()).map_err(err)?;
    let pose = BodyPose {
        position: end.position,
        attitude: end.attitude,
    };
    let c = end.position * 100.0;
    out += &format!(
        "after:  body at [{:.2}, {:.2}, {:.2}] cm, margin without leg {leg}: {:.2} cm \
         (shift planned in {:.3} s, margin proven ≥ {:.2} cm on the way on all six legs)\n",
        c.x,
        c.y,
        c.z,
        margin_at(&pose)? * 100.0,
        plan.period(),
        plan.report().min_margin_bound * 100.0
    );
    Ok(out)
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
