//! A fixed amount of planner work for instruction counting: 20 plans, or 5 samplings at 1 kHz,
//! of the paper's Section 5 maneuver, attitude-only (`plain`) or with the body raised 1 cm on
//! the way (`raised`). Under `valgrind --tool=callgrind` the counts are repeatable, whatever else
//! the machine does, so the cost of planning the body's position reads off as a ratio:
//!
//! ```text
//! cargo build --release -p hexapose-tools --example pose_cost
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/pose_cost plan raised
//! ```

use hexapose::nalgebra::Vector3;
use hexapose::{HexapodPlanner, PlanRequest};

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (what, body) = match args.as_slice() {
        [w, b]
            if ["plan", "sample"].contains(&w.as_str())
                && ["plain", "raised"].contains(&b.as_str()) =>
        {
            (w.as_str(), b.as_str())
        }
        _ => return Err("usage: pose_cost plan|sample plain|raised".into()),
    };
    let mut request = PlanRequest::<f64, 6>::paper_section5();
    if body == "raised" {
        request = request.translated(Vector3::new(0.0, 0.0, 0.01));
    }
    let planner = HexapodPlanner::<f64>::paper();
    let mut acc = 0.0;
    if what == "plan" {
        for _ in 0..20 {
            acc += planner
                .plan(std::hint::black_box(&request))
                .map_err(|e| e.to_string())?
                .period();
        }
    } else {
        let plan = planner.plan(&request).map_err(|e| e.to_string())?;
        for _ in 0..5 {
            for s in plan.samples(1000.0).map_err(|e| e.to_string())? {
                let s = s.map_err(|e| e.to_string())?;
                acc += s.margin + s.legs[5].rates.z;
            }
        }
    }
    println!("{acc}");
    Ok(())
}
