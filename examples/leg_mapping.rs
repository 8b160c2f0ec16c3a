//! Maps the paper's Section 5 stance from E_f = [0, 5, 0]° to E_a = [5, 18, 10]° with the feet
//! fixed, and prints each grounded leg's joint angles in degrees (the paper's unit).
//!
//! Run: `cargo run --example leg_mapping`

use hexapose::{paper_prototype, Attitude, BodyPose, Stance};
use nalgebra::Vector3;

fn main() {
    let robot = paper_prototype::<f64>();
    let deg = |v: [f64; 3]| Vector3::new(v[0], v[1], v[2]).map(f64::to_radians);
    let measured = [
        deg([19.4, -5.0, -54.2]),
        deg([10.0, 20.0, -108.0]),
        deg([0.0, 10.0, -100.0]),
        deg([0.0, 30.0, -90.0]),
        deg([0.0, 30.0, -90.0]),
        deg([-10.0, 2.0, -92.0]),
    ];
    let grounded = [true, true, true, false, false, true];
    let start = BodyPose::from_attitude(Attitude::from_degrees([0.0, 5.0, 0.0]));
    let target = BodyPose::from_attitude(Attitude::from_degrees([5.0, 18.0, 10.0]));
    let stance = match Stance::measure(&robot, &measured, grounded, &start) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    println!("leg  grounded  theta at E_a (deg)");
    for (i, &on_ground) in grounded.iter().enumerate() {
        if !on_ground {
            println!("{:>3}  no        (in the air, holds its joints)", i + 1);
            continue;
        }
        match robot.leg_joints_at(i, &stance.feet[i], &target) {
            Ok(q) => {
                let q = q.map(f64::to_degrees);
                println!(
                    "{:>3}  yes       ({:8.3}, {:8.3}, {:8.3})",
                    i + 1,
                    q.x,
                    q.y,
                    q.z
                );
            }
            Err(e) => println!("{:>3}  yes       {e}", i + 1),
        }
    }
}
