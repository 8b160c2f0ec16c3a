//! Closed-loop runs of a plan on the simulated robot, and the figures of the paper's Table 5:
//! where the measured attitude rates deviate most from the target, how hard the body jerks,
//! and how much it still moves after the end.

use crate::attitude::Attitude;
use crate::control::{ControllerConfig, PostureController};
use crate::error::Error;
use crate::planner::PosturePlan;
use crate::profile::Profile;
use crate::sim::{SimConfig, SimRobot};

/// A closed-loop run: the simulated robot, the controller, the rate and how long to watch
/// after the end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    /// The control rate (Hz). Default 500 Hz.
    pub control_rate_hz: f64,
    /// How long to keep stepping after the plan's period, to see the body settle (s).
    /// Default 1 s.
    pub settle_time: f64,
    /// The simulated robot. Default [`SimConfig::default`].
    pub sim: SimConfig,
    /// The controller. Default [`ControllerConfig::default`].
    pub controller: ControllerConfig<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            control_rate_hz: 500.0,
            settle_time: 1.0,
            sim: SimConfig::default(),
            controller: ControllerConfig::default(),
        }
    }
}

/// One control step of a run. Angles in rad, rates in rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracePoint {
    /// The step's time (s); the plan starts at 0.
    pub time: f64,
    /// The plan's attitude E(t).
    pub target: Attitude<f64>,
    /// The plan's Euler rates Ė(t).
    pub target_rates: Attitude<f64>,
    /// The timestamp of the IMU reading used at this step (s).
    pub imu_time: f64,
    /// `true` when the reading is new (its timestamp differs from the previous step's).
    pub new_reading: bool,
    /// The plan's Euler rates at the reading's timestamp: what the reading should show.
    pub imu_target_rates: Attitude<f64>,
    /// The IMU's attitude.
    pub imu_attitude: Attitude<f64>,
    /// The Euler rates from the IMU's gyro ([`ImuReading::attitude_rates`](crate::hal::ImuReading::attitude_rates)).
    pub imu_rates: Attitude<f64>,
    /// The body's true attitude.
    pub body_attitude: Attitude<f64>,
    /// The body's true Euler rates.
    pub body_rates: Attitude<f64>,
    /// The magnitude of the body's angular jerk, d(ω̇)/dt, between this step and the last
    /// (rad/s³); zero at the first step.
    pub body_jerk: f64,
    /// The controller's correction.
    pub correction: Attitude<f64>,
    /// The controller fell back to the plan's own sample.
    pub fallback: bool,
    /// The controller clamped a joint.
    pub limited: bool,
}

/// The point of largest deviation on one axis, as in the paper's Table 5.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisDeviation {
    /// When (s): the timestamp of the IMU reading.
    pub time: f64,
    /// The target Euler rate there (rad/s), the paper's "theoretical value" n.
    pub target: f64,
    /// The measured Euler rate (rad/s), the paper's "measurement" m.
    pub measured: f64,
    /// `m − n` (rad/s).
    pub deviation: f64,
    /// `|m − n|/|n|`, the paper's deviation λ (infinite where n = 0).
    pub of_target: f64,
    /// `|m − n|` over the axis's peak |n| during the plan: the same deviation on a scale that
    /// does not blow up where the target crosses zero.
    pub of_peak: f64,
}

/// The figures of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSummary {
    /// The plan's period (s).
    pub period: f64,
    /// For yaw, pitch and roll: the point of largest |m − n| over the readings taken during the
    /// plan (timestamps in `[0, T]`).
    pub deviations: [AxisDeviation; 3],
    /// The peak |Ė| of the plan on each axis (rad/s).
    pub peak_target_rates: [f64; 3],
    /// The plan's peak Euler jerk, max over the axes of |E_a − E_f|·max|s⃛| (rad/s³); infinite
    /// for a profile whose acceleration jumps.
    pub planned_peak_jerk: f64,
    /// The body's peak angular jerk over the run (rad/s³), from the simulation's true state at
    /// the control rate.
    pub body_peak_jerk: f64,
    /// When it happens (s).
    pub body_peak_jerk_time: f64,
    /// The largest |ω| of the body after the plan's end (rad/s).
    pub residual_rate: f64,
    /// The body's attitude swing after the plan's end: the largest peak-to-peak range of any
    /// axis of its true attitude (rad).
    pub residual_swing: f64,
    /// Steps at which the controller fell back to the plan's own sample.
    pub fallbacks: usize,
    /// Steps at which the controller clamped a joint.
    pub limited_steps: usize,
}

/// A finished run: its summary and its time series.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// The figures.
    pub summary: RunSummary,
    /// One point per control step.
    pub trace: Vec<TracePoint>,
}

/// Runs `plan` in closed loop on a [`SimRobot`] built from the plan's start
/// ([`SimRobot::from_plan`]), stepping a [`PostureController`] at the experiment's rate from
/// t = 0 to the period plus the settle time.
///
/// # Errors
/// [`Error::InvalidParameter`] for a rate that is not positive and finite (at most 100 kHz) or
/// a negative settle time, and any error of the simulation or a controller step.
///
/// # Example
/// ```
/// use hexapose::sim::{run, Experiment, SimConfig};
/// use hexapose::{HexapodPlanner, PlanRequest};
/// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
/// let ideal = Experiment { sim: SimConfig::ideal(), settle_time: 0.1, ..Default::default() };
/// let r = run(&plan, &ideal)?;
/// // An ideal robot under the PI loop lags the plan by less than one control step.
/// assert!(r.summary.deviations.iter().all(|d| d.of_peak < 0.05));
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn run<P: Profile<f64> + Clone, const N: usize>(
    plan: &PosturePlan<f64, N, P>,
    experiment: &Experiment,
) -> Result<Run, Error> {
    let rate = experiment.control_rate_hz;
    if !rate.is_finite() || rate <= 0.0 || rate > 1e5 {
        return Err(Error::InvalidParameter {
            name: "control rate",
            reason: "must be positive and at most 100 kHz",
            value: rate,
        });
    }
    let settle = experiment.settle_time;
    if !settle.is_finite() || settle < 0.0 {
        return Err(Error::InvalidParameter {
            name: "settle time",
            reason: "must be finite and not negative",
            value: settle,
        });
    }
    let period = plan.period();
    let rates_at = |t: f64| plan.path_at(t.clamp(0.0, period)).rate;

    let mut sim = SimRobot::from_plan(plan, experiment.sim)?;
    let mut ctl = PostureController::new(plan.clone(), experiment.controller)?;
    let dt = 1.0 / rate;
    let steps = ((period + settle) * rate).ceil() as usize;
    let mut trace = Vec::with_capacity(steps + 1);
    let mut last_acc = None;
    let mut last_stamp = f64::NAN;
    for k in 0..=steps {
        let t = k as f64 * dt;
        sim.advance_to(t)?;
        let rep = ctl.step(sim.now(), &mut sim)?;
        let acc = sim.body_angular_acceleration();
        let jerk = last_acc.map_or(0.0, |a: nalgebra::Vector3<f64>| (acc - a).norm() / dt);
        last_acc = Some(acc);
        let (imu_time, imu_attitude, imu_rates) = match &rep.measured {
            Some(r) => (
                r.time.as_secs_f64(),
                r.attitude,
                r.attitude_rates().unwrap_or(Attitude::zero()),
            ),
            // Not reached: without an accepted reading a running step fails.
            None => (t, Attitude::zero(), Attitude::zero()),
        };
        let new_reading = rep.measured.is_some() && imu_time != last_stamp;
        last_stamp = imu_time;
        trace.push(TracePoint {
            time: t,
            target: rep.target,
            target_rates: rep.target_rates,
            imu_time,
            new_reading,
            imu_target_rates: rates_at(imu_time),
            imu_attitude,
            imu_rates,
            body_attitude: sim.body_attitude(),
            body_rates: sim.body_attitude_rates().unwrap_or(Attitude::zero()),
            body_jerk: jerk,
            correction: rep.correction,
            fallback: rep.fallback,
            limited: rep.limited,
        });
    }
    Ok(Run {
        summary: summarise(plan, &trace),
        trace,
    })
}

fn summarise<P: Profile<f64>, const N: usize>(
    plan: &PosturePlan<f64, N, P>,
    trace: &[TracePoint],
) -> RunSummary {
    let period = plan.period();
    let law = plan.trajectory();
    let peak_rates = law.peak_rates().to_vector();
    let peak_target_rates = [0, 1, 2].map(|a| peak_rates[a]);
    let planned_peak_jerk = law.peak_jerks().to_vector().max();

    let mut deviations = [AxisDeviation {
        time: 0.0,
        target: 0.0,
        measured: 0.0,
        deviation: 0.0,
        of_target: 0.0,
        of_peak: 0.0,
    }; 3];
    let mut best = [-1.0f64; 3];
    for p in trace
        .iter()
        .filter(|p| p.new_reading && p.imu_time >= 0.0 && p.imu_time <= period)
    {
        let n = p.imu_target_rates.to_vector();
        let m = p.imu_rates.to_vector();
        for a in 0..3 {
            let dev = m[a] - n[a];
            if dev.abs() > best[a] {
                best[a] = dev.abs();
                deviations[a] = AxisDeviation {
                    time: p.imu_time,
                    target: n[a],
                    measured: m[a],
                    deviation: dev,
                    of_target: if n[a] != 0.0 {
                        dev.abs() / n[a].abs()
                    } else {
                        f64::INFINITY
                    },
                    of_peak: if peak_target_rates[a] > 0.0 {
                        dev.abs() / peak_target_rates[a]
                    } else {
                        0.0
                    },
                };
            }
        }
    }

    let (mut body_peak_jerk, mut body_peak_jerk_time) = (0.0f64, 0.0);
    let mut residual_rate = 0.0f64;
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in trace {
        if p.body_jerk > body_peak_jerk {
            body_peak_jerk = p.body_jerk;
            body_peak_jerk_time = p.time;
        }
        if p.time >= period {
            let w = p.body_attitude.angular_velocity(&p.body_rates).norm();
            residual_rate = residual_rate.max(w);
            let e = p.body_attitude.to_vector();
            for a in 0..3 {
                lo[a] = lo[a].min(e[a]);
                hi[a] = hi[a].max(e[a]);
            }
        }
    }
    let residual_swing =
        (0..3)
            .map(|a| hi[a] - lo[a])
            .fold(0.0f64, |m, x| if x.is_finite() { m.max(x) } else { m });
    RunSummary {
        period,
        deviations,
        peak_target_rates,
        planned_peak_jerk,
        body_peak_jerk,
        body_peak_jerk_time,
        residual_rate,
        residual_swing,
        fallbacks: trace.iter().filter(|p| p.fallback).count(),
        limited_steps: trace.iter().filter(|p| p.limited).count(),
    }
}
