//! Shared by the controller and simulator tests: plans of the Section 5 maneuver with each
//! method (built once), a scripted driver, and the check that a command keeps every limit.

#![allow(dead_code)]

use std::sync::OnceLock;

use hexapose::hal::{AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators};
use hexapose::profile::AnyProfile;
use hexapose::{
    DriverFault, LegMotion, PeriodChoice, PlanRequest, PlannerConfig, PosturePlan, PosturePlanner,
    Robot,
};

pub(crate) type Plan = PosturePlan<f64, 6, AnyProfile<f64>>;

/// The method names, in the order of [`plans`].
pub(crate) const METHODS: [&str; 4] = ["linear", "trapezoidal", "smooth", "jerk-limited"];

/// The Section 5 maneuver with each method on the paper's period (as the compare_methods
/// example builds them), built once per test binary.
pub(crate) fn plans() -> &'static [Plan; 4] {
    static PLANS: OnceLock<[Plan; 4]> = OnceLock::new();
    PLANS.get_or_init(|| {
        let request = PlanRequest::<f64, 6>::paper_section5();
        let plan = |profile, period| {
            PosturePlanner::new(PlannerConfig {
                profile,
                period,
                ..PlannerConfig::paper()
            })
            .plan(&request)
            .expect("the Section 5 maneuver plans")
        };
        let smooth = plan(AnyProfile::paper(), PeriodChoice::Natural);
        let t = smooth.period();
        let jerk_limited = AnyProfile::jerk_limited(1.0, 4.0, 20.0).expect("valid limits");
        [
            plan(AnyProfile::linear(t).expect("valid"), PeriodChoice::Natural),
            plan(
                AnyProfile::trapezoidal(t).expect("valid"),
                PeriodChoice::Natural,
            ),
            smooth,
            plan(jerk_limited, PeriodChoice::Fixed(t)),
        ]
    })
}

/// The instant `t` seconds after the epoch (`t` finite and not negative).
pub(crate) fn at(t: f64) -> Instant {
    Instant::from_secs_f64(t).expect("a time in seconds after the epoch")
}

/// The paper's S-curve plan.
pub(crate) fn smooth() -> &'static Plan {
    &plans()[2]
}

/// A driver whose IMU returns whatever the test puts in `next`, and whose actuators record
/// what they are sent (or fail with `fail_write`).
#[derive(Debug)]
pub(crate) struct Scripted {
    pub(crate) next: Result<ImuReading<f64>, DriverFault>,
    pub(crate) fail_write: Option<DriverFault>,
    pub(crate) reads: usize,
    pub(crate) writes: Vec<[LegMotion<f64>; 6]>,
}

impl Scripted {
    pub(crate) fn new() -> Self {
        Scripted {
            next: Err(DriverFault::Other),
            fail_write: None,
            reads: 0,
            writes: Vec::new(),
        }
    }
}

impl ErrorType for Scripted {
    type Error = DriverFault;
}

impl JointActuators<f64, 6> for Scripted {
    fn write_joints(&mut self, targets: &[LegMotion<f64>; 6]) -> Result<(), DriverFault> {
        if let Some(f) = self.fail_write {
            return Err(f);
        }
        self.writes.push(*targets);
        Ok(())
    }
}

impl AttitudeSensor<f64> for Scripted {
    fn read_attitude(&mut self) -> Result<ImuReading<f64>, DriverFault> {
        self.reads += 1;
        self.next
    }
}

/// `Err` with a description when `cmd` leaves a joint's angle limits, commands a rate above a
/// rate limit, is not finite, or moves a joint farther from `prev` than its rate limit allows
/// in `dt` seconds.
pub(crate) fn check_command(
    robot: &Robot<f64, 6>,
    prev: &[LegMotion<f64>; 6],
    dt: f64,
    cmd: &[LegMotion<f64>; 6],
) -> Result<(), String> {
    for (i, leg) in robot.legs().iter().enumerate() {
        for (j, joint) in hexapose::Joint::ALL.iter().enumerate() {
            let l = leg.limits().get(*joint);
            let (q, r, q0) = (cmd[i].joints[j], cmd[i].rates[j], prev[i].joints[j]);
            if !q.is_finite() || !r.is_finite() {
                return Err(format!("leg {} {joint}: not finite ({q}, {r})", i + 1));
            }
            if q < l.min || q > l.max {
                return Err(format!(
                    "leg {} {joint}: angle {q} outside [{}, {}]",
                    i + 1,
                    l.min,
                    l.max
                ));
            }
            if r.abs() > l.max_rate {
                return Err(format!(
                    "leg {} {joint}: rate {r} above {}",
                    i + 1,
                    l.max_rate
                ));
            }
            let allowed = l.max_rate * dt * (1.0 + 1e-9) + 1e-12;
            if (q - q0).abs() > allowed {
                return Err(format!(
                    "leg {} {joint}: moved {} in {dt} s, more than {allowed}",
                    i + 1,
                    (q - q0).abs()
                ));
            }
        }
    }
    Ok(())
}

/// The acceleration limit [`accel_limited_plan`]'s robot gives every joint (rad/s²).
pub(crate) const JOINT_ACCELERATION: f64 = 4.0;

/// The Section 5 maneuver (paper's S-curve, shortest period) on the paper's robot with every
/// joint limited to [`JOINT_ACCELERATION`], built once per test binary.
pub(crate) fn accel_limited_plan() -> &'static Plan {
    static PLAN: OnceLock<Plan> = OnceLock::new();
    PLAN.get_or_init(|| {
        let mut specs = hexapose::paper_prototype::<f64>().specs();
        for s in &mut specs {
            for l in [&mut s.limits.coxa, &mut s.limits.femur, &mut s.limits.tibia] {
                l.max_acceleration = Some(JOINT_ACCELERATION);
            }
        }
        let robot = Robot::new(specs).expect("valid robot");
        PosturePlanner::new(PlannerConfig {
            period: PeriodChoice::Shortest,
            ..PlannerConfig::new(robot)
        })
        .plan(&PlanRequest::paper_section5())
        .expect("the Section 5 maneuver plans")
    })
}

/// `Err` with a description when the velocity implied by the commands, `(q − q_prev)/dt`,
/// changes from `v_prev` (implied the same way over the step before, `dt_prev` long; 0 for
/// none) by more than a joint's acceleration limit allows in `dt`. Returns the implied
/// velocities.
pub(crate) fn check_acceleration(
    robot: &Robot<f64, 6>,
    prev: &[LegMotion<f64>; 6],
    (v_prev, dt_prev): (&[[f64; 3]; 6], f64),
    dt: f64,
    cmd: &[LegMotion<f64>; 6],
) -> Result<[[f64; 3]; 6], String> {
    let mut v = [[0.0; 3]; 6];
    if dt <= 0.0 {
        return Ok(*v_prev);
    }
    for (i, leg) in robot.legs().iter().enumerate() {
        for (j, joint) in hexapose::Joint::ALL.iter().enumerate() {
            let (q, q0) = (cmd[i].joints[j], prev[i].joints[j]);
            v[i][j] = (q - q0) / dt;
            let Some(a) = leg.limits().get(*joint).max_acceleration else {
                continue;
            };
            // The rounding of the angles, divided by each step's length: an implied velocity
            // is only as exact as the positions it is rebuilt from.
            let per_step = 8.0 * f64::EPSILON * (1.0 + q.abs());
            let rounding = per_step / dt
                + if dt_prev > 0.0 {
                    per_step / dt_prev
                } else {
                    0.0
                };
            let allowed = a * dt * (1.0 + 1e-9) + rounding;
            let dv = (v[i][j] - v_prev[i][j]).abs();
            if dv > allowed {
                return Err(format!(
                    "leg {} {joint}: velocity changed by {dv} in {dt} s, more than {allowed}",
                    i + 1
                ));
            }
        }
    }
    Ok(v)
}
