//! Shared by the hardware examples (`raspberry_pi_pca9685`, `dynamixel_serial`): the wall clock
//! as `hexapose::Instant`s, the "planned attitude" stand-in for a robot without an IMU, and the
//! fixed-rate control loop with its abort.

#![allow(dead_code)]

use std::cell::Cell;
use std::rc::Rc;
use std::time::{Duration, Instant as StdInstant};

use hexapose::control::{Phase, PostureController, StepReport};
use hexapose::hal::{AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators};
use hexapose::{DriverFault, PosturePlan, Profile};
use nalgebra::Vector3;

/// The control rate (Hz): the hobby servos' PWM frame rate.
pub(crate) const RATE_HZ: u32 = 50;

/// `std::time::Instant` as `hexapose::Instant`: the time since the program started, in
/// nanoseconds, and the instant of the step being run, which the sensors stamp their readings
/// with (a reading stamped later than the step's instant would be "from the future" to the
/// controller).
#[derive(Clone, Debug)]
pub(crate) struct StepClock {
    origin: StdInstant,
    step: Rc<Cell<Instant>>,
}

impl StepClock {
    pub(crate) fn new() -> Self {
        StepClock {
            origin: StdInstant::now(),
            step: Rc::new(Cell::new(Instant::EPOCH)),
        }
    }

    /// The wall clock now.
    pub(crate) fn now(&self) -> Instant {
        // u64 nanoseconds last 584 years.
        Instant::from_nanos(u64::try_from(self.origin.elapsed().as_nanos()).unwrap_or(u64::MAX))
    }

    /// Starts a step: its instant is now.
    pub(crate) fn begin_step(&self) -> Instant {
        let now = self.now();
        self.step.set(now);
        now
    }

    /// The instant of the step being run.
    pub(crate) fn step_instant(&self) -> Instant {
        self.step.get()
    }
}

/// NO FEEDBACK: an "attitude sensor" that reports the plan's own attitude at the step's
/// instant. The controller needs an [`AttitudeSensor`]; with this one the attitude error is
/// always zero, so run it with `ControllerConfig::open_loop()` and read it as what it is: the
/// plan executed open loop, nothing measured.
#[derive(Debug)]
pub(crate) struct PlannedAttitude<P> {
    plan: PosturePlan<f64, 6, P>,
    clock: StepClock,
    start: Option<Instant>,
}

impl<P> PlannedAttitude<P> {
    pub(crate) fn new(plan: PosturePlan<f64, 6, P>, clock: StepClock) -> Self {
        PlannedAttitude {
            plan,
            clock,
            start: None,
        }
    }
}

impl<P> ErrorType for PlannedAttitude<P> {
    type Error = DriverFault;
}

impl<P: Profile<f64>> AttitudeSensor<f64> for PlannedAttitude<P> {
    fn read_attitude(&mut self) -> Result<ImuReading<f64>, DriverFault> {
        let now = self.clock.step_instant();
        // The plan starts at the controller's first step, which is the first reading.
        let start = *self.start.get_or_insert(now);
        let t = now.secs_since(start).min(self.plan.period());
        let sample = self.plan.sample(t).map_err(|_| DriverFault::Other)?;
        Ok(ImuReading {
            attitude: sample.attitude,
            angular_velocity: Vector3::zeros(),
            time: now,
        })
    }
}

/// Runs `controller` on `rig` at [`RATE_HZ`] against the wall clock until the plan is
/// finished, printing a row every half second. On an error: prints it, aborts (a jerk-limited
/// stop along the path, the IMU no longer needed) and steps on until the body is at rest or a
/// second error, then returns the first error.
pub(crate) fn run<H, P>(
    controller: &mut PostureController<f64, 6, P>,
    rig: &mut H,
    clock: &StepClock,
) -> Result<(), String>
where
    H: JointActuators<f64, 6> + AttitudeSensor<f64>,
    P: Profile<f64>,
{
    let period = Duration::from_secs(1) / RATE_HZ;
    let mut next = StdInstant::now();
    let mut overruns = 0usize;
    let mut failure: Option<String> = None;
    println!("step  t (s)   target yaw/pitch/roll (°)       correction (°)              limited");
    for k in 0usize.. {
        let now = clock.begin_step();
        match controller.step(now, rig) {
            Ok(report) => {
                let done = match report.phase {
                    Phase::Finished => failure.is_none(),
                    Phase::Stopped => true,
                    _ => false,
                };
                if k % (RATE_HZ as usize / 2) == 0 || done {
                    print_row(k, &report);
                }
                if done {
                    break;
                }
            }
            Err(e) => {
                let t = controller
                    .start_time()
                    .map_or(0.0, |start| now.secs_since(start));
                let what = format!("step {k} at t = {t:.2} s: {e}");
                if let Some(first) = failure {
                    return Err(format!("{first}; while stopping, {what}"));
                }
                println!("{k:4}  {t:5.2}   {e}; the servos hold the last safe command");
                let stop = controller.abort().map_err(|e| e.to_string())?;
                println!(
                    "      abort: a jerk-limited stop along the path, {:.3} s long",
                    stop.duration()
                );
                failure = Some(what);
            }
        }
        next += period;
        let after = StdInstant::now();
        if next > after {
            std::thread::sleep(next - after);
        } else {
            // Late: start the next period now rather than run steps back to back.
            overruns += 1;
            next = after;
        }
    }
    if overruns > 0 {
        println!("{overruns} steps started late (the loop missed its {RATE_HZ} Hz period)");
    }
    match failure {
        Some(f) => Err(f),
        None => Ok(()),
    }
}

fn print_row(k: usize, r: &StepReport<f64, 6>) {
    let e = r.target.to_degrees();
    let c = r.correction.to_degrees();
    println!(
        "{k:4}  {:5.2}   [{:+7.3}, {:+7.3}, {:+7.3}]   [{:+.3}, {:+.3}, {:+.3}]   {}",
        r.plan_time,
        e[0],
        e[1],
        e[2],
        c[0],
        c[1],
        c[2],
        if r.limited { "yes" } else { "no" }
    );
}
