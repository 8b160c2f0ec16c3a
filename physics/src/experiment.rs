//! Runs of a plan on the physics robot: settling under gravity, then the plan in closed loop
//! (the [`PostureController`]) or with its commands forced open loop, and what is measured.

use hexapose::control::{ControllerConfig, PostureController};
use hexapose::hal::{AttitudeSensor, JointActuators};
use hexapose::nalgebra::Vector3;
use hexapose::stability::{pressure_centre, BodyMotion};
use hexapose::{Attitude, Error, LegRole, PosturePlan, Profile};

use crate::config::PhysicsConfig;
use crate::robot::PhysicsRobot;

/// How the plan's joints reach the servos.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// The [`PostureController`] with this configuration, reading the IMU.
    ClosedLoop(ControllerConfig<f64>),
    /// The plan's own joint angles and rates at each control step, whatever the body does.
    OpenLoop,
}

/// The timing of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    /// The control rate (Hz).
    pub control_rate_hz: f64,
    /// How long the robot stands under gravity, holding the start joints, before the plan
    /// starts (s).
    pub settle_time: f64,
    /// How long to keep stepping after the plan's end (s).
    pub watch_time: f64,
    /// The body tilt away from the plan's attitude (rad) beyond which the robot counts as
    /// tipped.
    pub tip_angle: f64,
    /// How long a support foot may carry no load (s) before it counts as a lost contact.
    pub contact_loss_time: f64,
}

impl RunOptions {
    /// The options of the `table5` example: 500 Hz control, 1 s of settling, 1 s watched
    /// after the end, 10° tilt, 20 ms without load.
    pub fn table5() -> Self {
        RunOptions {
            control_rate_hz: 500.0,
            settle_time: 1.0,
            watch_time: 1.0,
            tip_angle: 10f64.to_radians(),
            contact_loss_time: 0.02,
        }
    }
}

/// How still the robot stood at the end of settling: over the second half of the settling time.
#[derive(Clone, Debug, PartialEq)]
pub struct SettleReport {
    /// How long the check lasted (s).
    pub window: f64,
    /// How far the body origin moved (m).
    pub body_drift: f64,
    /// How far the body turned (rad).
    pub body_turn: f64,
    /// The largest slip of a loaded foot along the ground (m): its sliding velocity at the
    /// contact point, integrated.
    pub foot_slip: f64,
    /// The largest displacement of a loaded foot's centre along the ground (m): slip plus the
    /// rolling of the ball foot.
    pub foot_shift: f64,
    /// Where the body ended, relative to where it started (m): the sag under gravity.
    pub sag: Vector3<f64>,
    /// The body's attitude at the end of settling.
    pub attitude: Attitude<f64>,
    /// Which feet carry load at the end.
    pub loaded: Vec<bool>,
}

/// Lets the robot stand for `time` seconds holding its present commands, and measures its
/// motion over the second half.
pub fn settle<const N: usize>(robot: &mut PhysicsRobot<N>, time: f64) -> SettleReport {
    let start_pos = robot.body_position();
    let t0 = robot.time();
    robot.advance_to(t0 + time / 2.0);
    let t1 = robot.time();
    let p1 = robot.body_position();
    let r1 = robot.body_rotation();
    let loaded: Vec<bool> = robot
        .contacts()
        .iter()
        .map(|c| c.normal_force > 0.0)
        .collect();
    let feet1: Vec<Vector3<f64>> = (0..N).map(|i| robot.foot_position(i)).collect();
    let n = robot.ground().normal;
    let mut slip = 0.0f64;
    let mut shift = 0.0f64;
    let mut slid = vec![Vector3::zeros(); N];
    let mut drift = 0.0f64;
    let mut turn = 0.0f64;
    while robot.time() + 1e-9 < t0 + time {
        robot.step();
        drift = drift.max((robot.body_position() - p1).norm());
        turn = turn.max(r1.angle_to(&robot.body_rotation()));
        for i in 0..N {
            if loaded[i] {
                let d = robot.foot_position(i) - feet1[i];
                shift = shift.max((d - n * n.dot(&d)).norm());
                slid[i] += robot.foot_slip_velocity(i) * robot.config().timestep;
                slip = slip.max(slid[i].norm());
            }
        }
    }
    SettleReport {
        window: robot.time() - t1,
        body_drift: drift,
        body_turn: turn,
        foot_slip: slip,
        foot_shift: shift,
        sag: robot.body_position() - start_pos,
        attitude: robot.body_attitude(),
        loaded: robot
            .contacts()
            .iter()
            .map(|c| c.normal_force > 0.0)
            .collect(),
    }
}

/// The planner's centre of pressure at plan time `t` (clamped to the plan): the body at the
/// plan's attitude, angular velocity and acceleration, its origin fixed, with the plan's mass
/// properties and gravity (the legs' masses neglected, as the planner does).
///
/// # Errors
/// Those of [`pressure_centre`].
pub fn predicted_pressure_centre<P: Profile<f64>, const N: usize>(
    plan: &PosturePlan<f64, N, P>,
    t: f64,
) -> Result<Vector3<f64>, Error> {
    let s = plan.path_at(t.clamp(0.0, plan.period()));
    let (rotation, omega, omega_dot) = s.attitude.motion(&s.rate, &s.acceleration);
    let motion = BodyMotion {
        rotation,
        position: Vector3::zeros(),
        omega,
        omega_dot,
        acceleration: Vector3::zeros(),
    };
    pressure_centre(
        plan.ground(),
        &plan.config().mass,
        &motion,
        plan.config().gravity,
    )
}

/// One control step of a run. Times are plan times (0 at the plan's start); angles in rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step<const N: usize> {
    /// Plan time (s).
    pub time: f64,
    /// The plan's Euler rates at this time.
    pub target_rates: Attitude<f64>,
    /// The IMU reading's timestamp (plan time, s).
    pub imu_time: f64,
    /// The reading is new at this step.
    pub new_reading: bool,
    /// The plan's Euler rates at the reading's timestamp.
    pub imu_target_rates: Attitude<f64>,
    /// The Euler rates from the reading's gyro.
    pub imu_rates: Attitude<f64>,
    /// The body's true attitude.
    pub body_attitude: Attitude<f64>,
    /// The body's true world angular velocity (rad/s).
    pub body_omega: Vector3<f64>,
    /// The measured centre of pressure on the plan's ground plane (W, m); `None` in the air.
    pub measured_cop: Option<Vector3<f64>>,
    /// The planner's centre of pressure.
    pub predicted_cop: Vector3<f64>,
    /// The whole robot's CoM (legs included) projected vertically on the plane: the static
    /// centre of pressure of the real mass distribution.
    pub static_cop: Vector3<f64>,
    /// The plan's margin at this time (m).
    pub predicted_margin: f64,
    /// The margin of the measured CoP in the plan's support polygon (m).
    pub measured_margin: Option<f64>,
    /// Every foot's normal force (N).
    pub normal_forces: [f64; N],
    /// Only the plan's support feet carry load (the follower is in the air): the phase the
    /// planner's three-foot CoP model describes.
    pub support_only: bool,
}

/// The point of largest deviation on one axis, as in the paper's Table 5 and
/// `hexapose::sim::AxisDeviation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisDeviation {
    /// When (plan time of the reading, s).
    pub time: f64,
    /// The target Euler rate n (rad/s).
    pub target: f64,
    /// The measured Euler rate m (rad/s).
    pub measured: f64,
    /// `|m − n|/|n|`, the paper's deviation (infinite where n = 0).
    pub of_target: f64,
    /// `|m − n|` over the axis's peak |n| during the plan.
    pub of_peak: f64,
}

/// The figures of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// How still the robot stood before the plan.
    pub settle: SettleReport,
    /// The plan's period (s).
    pub period: f64,
    /// Yaw, pitch, roll: the reading with the largest |m − n| during the plan.
    pub deviations: [AxisDeviation; 3],
    /// The same, over the readings taken while only the support feet carry load: the time law's
    /// own effect, without the follower's push-off and landing.
    pub deviations_support_only: [AxisDeviation; 3],
    /// The largest |ω| of the body after the plan's end (rad/s).
    pub residual_rate: f64,
    /// The largest peak-to-peak range of an attitude axis after the end (rad).
    pub residual_swing: f64,
    /// The largest |τ| of any servo during the plan and after (N·m), its leg (0-based) and
    /// joint (0 coxa, 1 femur, 2 tibia).
    pub peak_torque: (f64, usize, usize),
    /// For each support leg: the largest slip of its foot along the ground since the plan
    /// started (m), its sliding velocity at the contact point integrated while it carries load;
    /// `None` for the other legs.
    pub slip: Vec<Option<f64>>,
    /// For each support leg: the largest displacement of its foot's centre (the kinematic foot
    /// point) along the ground (m): slip plus the rolling of the ball foot as the tibia turns.
    pub foot_shift: Vec<Option<f64>>,
    /// For each support leg, the longest time it carried no load (s).
    pub unloaded_time: Vec<Option<f64>>,
    /// The largest distance (m) between the measured and the planner's CoP during the plan.
    pub max_cop_difference: f64,
    /// Its root mean square (m).
    pub rms_cop_difference: f64,
    /// The largest difference while only the support feet carry load (m): the follower
    /// neither pushing off nor landing.
    pub max_cop_difference_support_only: f64,
    /// The support-only phase (s): its start and end plan times, `None` when there is none.
    pub support_only_phase: Option<(f64, f64)>,
    /// The largest distance between the measured CoP and the whole robot's static CoP (m),
    /// while only the support feet carry load.
    pub max_cop_vs_static: f64,
    /// The smallest margin of the measured CoP during the plan (m).
    pub min_measured_margin: f64,
    /// The smallest margin the plan predicts (m).
    pub min_predicted_margin: f64,
    /// The largest tilt of the body away from the plan's attitude (rad).
    pub max_tilt_error: f64,
    /// The robot tipped (tilt beyond the options' angle) or a support foot lost its contact.
    pub tipped: bool,
}

/// A finished run.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsRun<const N: usize> {
    /// The figures.
    pub summary: RunSummary,
    /// One entry per control step from the plan's start.
    pub trace: Vec<Step<N>>,
}

/// Builds the robot of `plan` in the engine, lets it settle, then drives the plan for its
/// period plus the watch time, and measures.
///
/// # Errors
/// [`Error::InvalidParameter`] for a bad configuration or rate, and any controller error.
pub fn run<P: Profile<f64> + Clone, const N: usize>(
    plan: &PosturePlan<f64, N, P>,
    config: PhysicsConfig,
    options: &RunOptions,
    drive: Drive,
) -> Result<PhysicsRun<N>, Error> {
    let rate = options.control_rate_hz;
    if !(rate.is_finite() && rate > 0.0 && rate <= 1.0 / config.timestep + 1e-9) {
        return Err(Error::InvalidParameter {
            name: "control rate (Hz)",
            reason: "must be positive and at most the physics step rate",
            value: rate,
        });
    }
    let mut robot = PhysicsRobot::from_plan(plan, config)?;
    let settle = settle(&mut robot, options.settle_time);
    let mut ctl = match drive {
        Drive::ClosedLoop(c) => Some(PostureController::new(plan.clone(), c)?),
        Drive::OpenLoop => None,
    };
    let period = plan.period();
    let t0 = robot.time();
    let support: Vec<bool> = plan
        .roles()
        .iter()
        .map(|r| *r == LegRole::Support)
        .collect();
    let feet0: Vec<Vector3<f64>> = (0..N).map(|i| robot.foot_position(i)).collect();
    let n = robot.ground().normal;
    let polygon = *plan.support_polygon();
    let dt_ctl = 1.0 / rate;
    let steps = ((period + options.watch_time) * rate).ceil() as usize;

    let mut trace = Vec::with_capacity(steps + 1);
    let mut peak_torque = (0.0f64, 0usize, 0usize);
    let mut slip = vec![0.0f64; N];
    let mut shift = vec![0.0f64; N];
    let mut slid = vec![Vector3::zeros(); N];
    let mut unloaded = vec![0.0f64; N];
    let mut unloaded_max = vec![0.0f64; N];
    let mut last_stamp = f64::NAN;
    let mut max_tilt = 0.0f64;
    for k in 0..=steps {
        let t_plan = k as f64 * dt_ctl;
        // Engine steps up to this control instant, tracking torque, slip and load each step.
        while robot.time() + 1e-9 < t0 + t_plan {
            robot.step();
            let tp = robot.time() - t0;
            for (i, leg) in robot.joint_torques().iter().enumerate() {
                for (j, tau) in leg.iter().enumerate() {
                    if tau.abs() > peak_torque.0 {
                        peak_torque = (tau.abs(), i, j);
                    }
                }
            }
            // A support foot counts as unloaded only while no other foot carries load: a
            // follower that lands and takes weight off a support foot is not a fall.
            let others_loaded =
                (0..N).any(|i| !support[i] && robot.contacts()[i].normal_force > 0.0);
            for i in 0..N {
                if !support[i] {
                    continue;
                }
                let d = robot.foot_position(i) - feet0[i];
                shift[i] = shift[i].max((d - n * n.dot(&d)).norm());
                if robot.contacts()[i].normal_force > 0.0 {
                    slid[i] += robot.foot_slip_velocity(i) * config.timestep;
                }
                slip[i] = slip[i].max(slid[i].norm());
                if others_loaded || robot.contacts()[i].normal_force > 0.0 {
                    unloaded[i] = 0.0;
                } else {
                    unloaded[i] += config.timestep;
                    unloaded_max[i] = unloaded_max[i].max(unloaded[i]);
                }
            }
            let target = plan.path_at(tp.clamp(0.0, period)).attitude;
            let tilt = target
                .rotation()
                .angle_to(&robot.body_rotation().to_rotation_matrix());
            max_tilt = max_tilt.max(tilt);
        }
        let reading = match ctl.as_mut() {
            Some(c) => {
                let now = robot.now();
                let rep = c.step(now, &mut robot)?;
                rep.measured
            }
            None => {
                let s = plan.sample(t_plan.min(period))?;
                let mut legs = s.legs;
                if t_plan >= period {
                    for m in legs.iter_mut() {
                        m.rates = Vector3::zeros();
                    }
                }
                let _ = robot.write_joints(&legs);
                robot.read_attitude().ok()
            }
        };
        let (imu_time, imu_rates) = match &reading {
            Some(r) => (
                r.time.as_secs_f64() - t0,
                r.attitude_rates().unwrap_or(Attitude::zero()),
            ),
            None => (t_plan, Attitude::zero()),
        };
        let new_reading = reading.is_some() && imu_time != last_stamp;
        last_stamp = imu_time;
        let predicted_cop = predicted_pressure_centre(plan, t_plan)?;
        let measured_cop = robot.centre_of_pressure();
        let sample = plan.sample(t_plan.min(period))?;
        trace.push(Step {
            time: t_plan,
            target_rates: sample.attitude_rates,
            imu_time,
            new_reading,
            imu_target_rates: plan.path_at(imu_time.clamp(0.0, period)).rate,
            imu_rates,
            body_attitude: robot.body_attitude(),
            body_omega: robot.body_omega(),
            measured_cop,
            predicted_cop,
            static_cop: robot.static_pressure_centre(),
            predicted_margin: sample.margin,
            measured_margin: measured_cop.map(|p| polygon.margin(&p)),
            normal_forces: robot.contacts().map(|c| c.normal_force),
            support_only: (0..N).all(|i| support[i] || robot.contacts()[i].normal_force <= 0.0),
        });
    }
    let tipped = max_tilt > options.tip_angle
        || (0..N).any(|i| support[i] && unloaded_max[i] > options.contact_loss_time);
    let summary = summarise(
        plan,
        &trace,
        settle,
        peak_torque,
        (0..N).map(|i| support[i].then_some(slip[i])).collect(),
        (0..N).map(|i| support[i].then_some(shift[i])).collect(),
        (0..N)
            .map(|i| support[i].then_some(unloaded_max[i]))
            .collect(),
        max_tilt,
        tipped,
    );
    Ok(PhysicsRun { summary, trace })
}

#[allow(clippy::too_many_arguments)]
fn summarise<P: Profile<f64>, const N: usize>(
    plan: &PosturePlan<f64, N, P>,
    trace: &[Step<N>],
    settle: SettleReport,
    peak_torque: (f64, usize, usize),
    slip: Vec<Option<f64>>,
    foot_shift: Vec<Option<f64>>,
    unloaded_time: Vec<Option<f64>>,
    max_tilt_error: f64,
    tipped: bool,
) -> RunSummary {
    let period = plan.period();
    let peak = plan.trajectory().peak_rates().to_vector();
    let deviations = largest_deviations(trace, period, peak, |_| true);
    let deviations_support_only = largest_deviations(trace, period, peak, |p| p.support_only);
    let mut residual_rate = 0.0f64;
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let (mut max_d, mut sum_sq, mut count, mut max_static) = (0.0f64, 0.0, 0usize, 0.0f64);
    let (mut min_meas, mut min_pred) = (f64::INFINITY, f64::INFINITY);
    let mut max_d_support = 0.0f64;
    let mut phase: Option<(f64, f64)> = None;
    for p in trace {
        if p.time >= period {
            residual_rate = residual_rate.max(p.body_omega.norm());
            let e = p.body_attitude.to_vector();
            for a in 0..3 {
                lo[a] = lo[a].min(e[a]);
                hi[a] = hi[a].max(e[a]);
            }
        }
        if p.time <= period {
            min_pred = min_pred.min(p.predicted_margin);
            match p.measured_cop {
                Some(c) => {
                    let d = (c - p.predicted_cop).norm();
                    max_d = max_d.max(d);
                    sum_sq += d * d;
                    count += 1;
                    if p.support_only {
                        max_static = max_static.max((c - p.static_cop).norm());
                        max_d_support = max_d_support.max(d);
                        phase = Some(phase.map_or((p.time, p.time), |(a, _)| (a, p.time)));
                    }
                }
                None => max_d = f64::INFINITY,
            }
            if let Some(m) = p.measured_margin {
                min_meas = min_meas.min(m);
            }
        }
    }
    let residual_swing =
        (0..3)
            .map(|a| hi[a] - lo[a])
            .fold(0.0f64, |m, x| if x.is_finite() { m.max(x) } else { m });
    RunSummary {
        settle,
        period,
        deviations,
        deviations_support_only,
        residual_rate,
        residual_swing,
        peak_torque,
        slip,
        foot_shift,
        unloaded_time,
        max_cop_difference: max_d,
        max_cop_difference_support_only: max_d_support,
        support_only_phase: phase,
        rms_cop_difference: if count > 0 {
            (sum_sq / count as f64).sqrt()
        } else {
            f64::INFINITY
        },
        max_cop_vs_static: max_static,
        min_measured_margin: min_meas,
        min_predicted_margin: min_pred,
        max_tilt_error,
        tipped,
    }
}

/// The reading with the largest |m − n| on each axis among the new readings taken during the
/// plan (timestamps in `[0, period]`) that `keep` accepts.
fn largest_deviations<const N: usize>(
    trace: &[Step<N>],
    period: f64,
    peak: Vector3<f64>,
    keep: impl Fn(&Step<N>) -> bool,
) -> [AxisDeviation; 3] {
    let mut deviations = [AxisDeviation {
        time: 0.0,
        target: 0.0,
        measured: 0.0,
        of_target: 0.0,
        of_peak: 0.0,
    }; 3];
    let mut best = [-1.0f64; 3];
    for p in trace
        .iter()
        .filter(|p| p.new_reading && p.imu_time >= 0.0 && p.imu_time <= period && keep(p))
    {
        let nn = p.imu_target_rates.to_vector();
        let m = p.imu_rates.to_vector();
        for a in 0..3 {
            let dev = m[a] - nn[a];
            if dev.abs() > best[a] {
                best[a] = dev.abs();
                deviations[a] = AxisDeviation {
                    time: p.imu_time,
                    target: nn[a],
                    measured: m[a],
                    of_target: if nn[a] != 0.0 {
                        dev.abs() / nn[a].abs()
                    } else {
                        f64::INFINITY
                    },
                    of_peak: if peak[a] > 0.0 {
                        dev.abs() / peak[a]
                    } else {
                        0.0
                    },
                };
            }
        }
    }
    deviations
}
