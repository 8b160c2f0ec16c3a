//! The fixed set of varied maneuvers the planner bench plans: two robots, different targets,
//! grounded sets, profiles and period choices, with and without a follower. Every one plans.

use hexapose::nalgebra::Vector3;
use hexapose::robot::{LegLimits, LegSpec, LinkLengths, Side};
use hexapose::{
    corner_hexapod, paper_prototype, AnyProfile, Attitude, JointLimits, PeriodChoice, PlanRequest,
    PlannerConfig, Robot,
};

/// One maneuver: its name, the configuration and the request.
pub(crate) type Maneuver = (String, PlannerConfig<f64, 6>, PlanRequest<f64, 6>);

/// 32 maneuvers: the paper robot from the Section 5 stance (leg 1 a follower) and from a
/// six-legged stance, and the corner-mounted hexapod from a six-legged stance; each at four
/// targets, with a profile and period choice that vary along the list.
pub(crate) fn maneuvers() -> Vec<Maneuver> {
    let profiles = [
        AnyProfile::paper(),
        AnyProfile::jerk_limited(1.0, 4.0, 20.0).expect("valid"),
        AnyProfile::trapezoidal(2.0).expect("valid"),
        AnyProfile::quintic(2.0).expect("valid"),
    ];
    let mut out = Vec::new();
    let section5 = PlanRequest::<f64, 6>::paper_section5();
    let standing = |to: [f64; 3]| {
        PlanRequest::attitude(
            [Vector3::new(0.0, 0.3, -1.6); 6],
            [true; 6],
            Attitude::zero(),
            Attitude::from_degrees(to),
        )
    };
    let section5_targets = [
        [5.0, 18.0, 10.0],
        [3.0, 15.0, 8.0],
        [5.0, 17.0, 9.0],
        [4.0, 19.0, 9.0],
    ];
    let standing_targets = [
        [4.0, 6.0, -3.0],
        [-5.0, 3.0, 4.0],
        [8.0, -4.0, 2.0],
        [0.0, 7.0, 6.0],
    ];
    let mut k = 0;
    for (robot_name, robot) in [
        ("paper", paper_prototype::<f64>()),
        ("corner", corner_hexapod()),
    ] {
        let cases: Vec<PlanRequest<f64, 6>> = if robot_name == "paper" {
            section5_targets
                .iter()
                .map(|&to| PlanRequest {
                    to: Attitude::from_degrees(to),
                    ..section5
                })
                .chain(standing_targets.iter().map(|&to| standing(to)))
                .collect()
        } else {
            // Smaller turns for the corner robot's narrower coxa ranges.
            standing_targets
                .iter()
                .copied()
                .chain(
                    section5_targets
                        .iter()
                        .map(|t| [t[0] * 0.5, t[1] * 0.4, t[2] * 0.5]),
                )
                .map(standing)
                .collect()
        };
        for req in cases {
            for shortest in [false, true] {
                let mut config = PlannerConfig::new(robot);
                config.profile = profiles[k % profiles.len()];
                config.period = if shortest {
                    PeriodChoice::Shortest
                } else {
                    PeriodChoice::Natural
                };
                let name = format!(
                    "{robot_name}/{}/{}/{}",
                    k,
                    config.profile.name(),
                    if shortest { "shortest" } else { "natural" }
                );
                out.push((name, config, req));
                k += 1;
            }
        }
    }
    out
}

/// A ring robot of `N` identical legs around a 0.1 m body, for the scaling bench.
pub(crate) fn ring<const N: usize>() -> (Robot<f64, N>, PlanRequest<f64, N>) {
    let specs: [LegSpec<f64>; N] = core::array::from_fn(|k| {
        let a = core::f64::consts::TAU * (k as f64 + 0.5) / N as f64;
        LegSpec {
            mount: [0.1 * a.cos(), 0.1 * a.sin(), 0.0],
            mount_yaw: a,
            // θ1 > 0 swings every foot forward: the legs pointing left are left legs.
            side: if a.cos() < 0.0 {
                Side::Left
            } else {
                Side::Right
            },
            links: LinkLengths {
                coxa: 0.05,
                femur: 0.08,
                tibia: 0.13,
            },
            limits: LegLimits {
                coxa: JointLimits::from_degrees(hexapose::DegreeLimits {
                    min_deg: -45.0,
                    max_deg: 45.0,
                    max_rate_deg_s: 300.0,
                }),
                femur: JointLimits::from_degrees(hexapose::DegreeLimits {
                    min_deg: -80.0,
                    max_deg: 80.0,
                    max_rate_deg_s: 300.0,
                }),
                tibia: JointLimits::from_degrees(hexapose::DegreeLimits {
                    min_deg: -160.0,
                    max_deg: 0.0,
                    max_rate_deg_s: 300.0,
                }),
            },
            zeros: hexapose::LegZeros::identity(),
        }
    });
    let robot = Robot::new(specs).expect("a valid ring");
    let request = PlanRequest::attitude(
        [Vector3::new(0.0, 0.3, -1.6); N],
        [true; N],
        Attitude::zero(),
        Attitude::from_degrees([4.0, 5.0, -3.0]),
    );
    (robot, request)
}
