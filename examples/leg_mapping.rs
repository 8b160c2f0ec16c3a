//! Maps the paper's Section 5 stance from E_f = [0, 5, 0]° to E_a = [5, 18, 10]° with the feet
//! fixed, and prints each grounded leg's joint angles in degrees (the paper's unit).
//!
//! Run: `cargo run --example leg_mapping`

use hexapose::{paper_prototype, Attitude, BodyPose, PlanRequest, Stance};

fn main() {
    let robot = paper_prototype::<f64>();
    // Table 3's measured angles, legs 4 and 5 in the air.
    let req = PlanRequest::<f64, 6>::paper_section5();
    let (measured, grounded) = (req.joints, req.grounded);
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
