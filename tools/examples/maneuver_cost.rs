//! The planning cost of each of the planner bench's 32 maneuvers, as instructions under
//! `valgrind --tool=callgrind` (repeatable whatever else the machine does) or as wall time:
//!
//! ```text
//! cargo build --release -p hexapose-tools --example maneuver_cost
//! target/release/examples/maneuver_cost 200        # each maneuver planned 200 times, µs a plan
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/maneuver_cost 1 paper/3   # one maneuver, by name prefix
//! ```

#[path = "../benches/support/maneuvers.rs"]
#[allow(dead_code)]
mod maneuvers;

use hexapose::PosturePlanner;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let repeats: usize = args
        .first()
        .and_then(|a| a.parse().ok())
        .ok_or("usage: maneuver_cost REPEATS [NAME-PREFIX]")?;
    let prefix = args.get(1).cloned().unwrap_or_default();
    let mut acc = 0.0;
    for (name, config, request) in maneuvers::maneuvers() {
        if !name.starts_with(&prefix) {
            continue;
        }
        let planner = PosturePlanner::new(config);
        let start = std::time::Instant::now();
        for _ in 0..repeats {
            acc += planner
                .plan(std::hint::black_box(&request))
                .map_err(|e| format!("{name}: {e}"))?
                .period();
        }
        let us = start.elapsed().as_secs_f64() * 1e6 / repeats as f64;
        println!("{name:40} {us:9.1} µs");
    }
    println!("({acc})");
    Ok(())
}
