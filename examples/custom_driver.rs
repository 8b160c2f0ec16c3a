//! The template to copy for your own hardware: `hal` drivers for a (pretend) pair of PCA9685
//! PWM boards driving 18 hobby servos and a (pretend) serial IMU, and the paper's Section 5 plan
//! run through them by a `PostureController` at 100 Hz, timed by a (pretend) millisecond tick
//! counter.
//!
//! Run: `cargo run --example custom_driver` (`--steps N` to stop early, `--fail-at N` to make
//! the I²C bus fail at step N and see the controller hold its last safe command).
//!
//! Nothing here touches real hardware: the "bus" is an in-memory register file, and the "IMU"
//! reports the attitude the servos were last told to produce, with a small bias, stamped with
//! the instant that attitude belongs to. Replace the parts marked REPLACE with your own bus
//! writes, sensor reads and clock.

use std::process::ExitCode;

use hexapose::control::{ControllerConfig, PostureController};
use hexapose::hal::{
    AttitudeSensor, ErrorType, ImuReading, Instant, JointActuators, Rig, WrappingTicks,
};
use hexapose::{Attitude, DriverFault, HexapodPlanner, LegMotion, PlanRequest};
use nalgebra::Vector3;

/// One servo channel's calibration: where it sits on which board, and how an angle becomes a
/// pulse width.
#[derive(Clone, Copy, Debug)]
struct Channel {
    board: usize,
    channel: usize,
    /// Pulse width at the joint angle `centre_rad` (µs).
    centre_us: f64,
    /// The joint angle the servo's centre pulse gives (rad): mid-range, not necessarily zero.
    centre_rad: f64,
    /// +1 or -1: how the servo is mounted relative to the crate's joint sign.
    direction: f64,
    /// Microseconds per radian (a typical 180° servo: 2000 µs over π rad).
    us_per_rad: f64,
}

/// Two PCA9685 boards at 50 Hz; leg i's joint j is channel 3·(i mod 3) + j of board i / 3.
#[derive(Debug)]
struct Pca9685Pair {
    channels: [[Channel; 3]; 6],
    /// The boards' 16 LEDn_OFF registers, in 4096ths of the 20 ms PWM period.
    registers: [[u16; 16]; 2],
    /// Makes the bus "fail" on the given write, for the demonstration.
    fail_on_write: Option<usize>,
    writes: usize,
}

impl Pca9685Pair {
    fn new() -> Self {
        let mut channels = [[Channel {
            board: 0,
            channel: 0,
            centre_us: 1500.0,
            centre_rad: 0.0,
            direction: 1.0,
            us_per_rad: 2000.0 / std::f64::consts::PI,
        }; 3]; 6];
        for (i, leg) in channels.iter_mut().enumerate() {
            for (j, ch) in leg.iter_mut().enumerate() {
                ch.board = i / 3;
                ch.channel = 3 * (i % 3) + j;
                // Left-side femur and tibia servos are mirrored on most hexapods.
                ch.direction = if i % 2 == 0 && j > 0 { -1.0 } else { 1.0 };
                // The knee servo is centred at -90°, the middle of its [-150°, 0°] range.
                if j == 2 {
                    ch.centre_rad = -std::f64::consts::FRAC_PI_2;
                }
            }
        }
        Pca9685Pair {
            channels,
            registers: [[0; 16]; 2],
            fail_on_write: None,
            writes: 0,
        }
    }

    /// The pulse width (µs) a channel is set to.
    fn pulse_us(&self, leg: usize, joint: usize) -> f64 {
        let ch = self.channels[leg][joint];
        f64::from(self.registers[ch.board][ch.channel]) * 20_000.0 / 4096.0
    }
}

// REPLACE: your board's error type. `kind()` is how the controller classifies it.
#[derive(Debug)]
enum BusError {
    Nack,
}

impl hexapose::hal::Error for BusError {
    fn kind(&self) -> DriverFault {
        match self {
            BusError::Nack => DriverFault::Communication,
        }
    }
}

impl ErrorType for Pca9685Pair {
    type Error = BusError;
}

// REPLACE: one synchronised write of all 18 targets (on a real PCA9685, one auto-increment
// burst per board starting at LED0_ON_L).
impl JointActuators<f64, 6> for Pca9685Pair {
    fn write_joints(&mut self, targets: &[LegMotion<f64>; 6]) -> Result<(), BusError> {
        self.writes += 1;
        if self.fail_on_write == Some(self.writes) {
            return Err(BusError::Nack);
        }
        let mut next = self.registers;
        for (leg, m) in targets.iter().enumerate() {
            for j in 0..3 {
                let ch = self.channels[leg][j];
                let us =
                    ch.centre_us + ch.direction * ch.us_per_rad * (m.joints[j] - ch.centre_rad);
                // 4096 ticks per 20 ms; servos accept about 500-2500 µs.
                let ticks = (us.clamp(500.0, 2500.0) * 4096.0 / 20_000.0).round() as u16;
                next[ch.board][ch.channel] = ticks;
            }
        }
        self.registers = next;
        Ok(())
    }
}

/// A serial IMU. Here it "measures" the attitude the plan asked for at the last step, with a
/// 0.2° pitch bias, so that the controller has something to correct.
#[derive(Debug)]
struct SerialImu {
    /// The latest sample: the attitude, and the instant it describes.
    attitude: Attitude<f64>,
    sampled: Instant,
}

impl SerialImu {
    /// The pretend sensor samples the body at `attitude` at the instant `at`.
    fn sample(&mut self, attitude: Attitude<f64>, at: Instant) {
        self.attitude = attitude;
        self.sampled = at;
    }
}

impl ErrorType for SerialImu {
    type Error = core::convert::Infallible;
}

// REPLACE: parse your sensor's latest packet. Stamp it with the instant it describes (when the
// sensor sampled: the packet's arrival on your clock minus the sensor's latency), not with the
// instant you read it: the controller compares the reading with the plan at its stamp, so a
// reading stamped later than it was taken looks like an attitude error wherever the body moves.
impl AttitudeSensor<f64> for SerialImu {
    fn read_attitude(&mut self) -> Result<ImuReading<f64>, Self::Error> {
        let bias = Attitude::from_degrees([0.0, 0.2, 0.0]);
        Ok(ImuReading {
            attitude: self.attitude + bias,
            angular_velocity: Vector3::zeros(),
            time: self.sampled,
        })
    }
}

fn parse(args: &[String]) -> Result<(Option<usize>, Option<usize>), String> {
    let (mut steps, mut fail_at) = (None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut number = |name: &str| -> Result<usize, String> {
            it.next()
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| format!("{name} needs a whole number"))
        };
        match a.as_str() {
            "--steps" => steps = Some(number("--steps")?),
            "--fail-at" => fail_at = Some(number("--fail-at")?),
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    Ok((steps, fail_at))
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (steps, fail_at) = parse(&args)?;
    let plan = HexapodPlanner::<f64>::paper()
        .plan(&PlanRequest::paper_section5())
        .map_err(|e| e.to_string())?;
    let period = plan.period();
    let start = plan.attitudes().0;
    let mut controller =
        PostureController::new(plan, ControllerConfig::default()).map_err(|e| e.to_string())?;
    let mut boards = Pca9685Pair::new();
    boards.fail_on_write = fail_at;
    // REPLACE: your board's millisecond tick counter (`HAL_GetTick()` on an STM32 HAL, `millis()`
    // on an Arduino), a `u32` that wraps after 49.7 days. This pretend one starts 1 s before it
    // wraps, so the plan runs through a wrap. `WrappingTicks` turns its counts into `Instant`s
    // that do not wrap; a 64-bit clock (embassy-time's `Instant::as_ticks()`) goes through
    // `Instant::from_ticks` instead.
    let mut systick: u32 = u32::MAX - 999;
    let mut clock = WrappingTicks::new(1_000).map_err(|e| e.to_string())?;
    let mut rig = Rig {
        actuators: boards,
        // Standing at the start: the first reading is of the start attitude, taken now.
        imu: SerialImu {
            attitude: start,
            sampled: clock.instant(systick),
        },
        joints: (),
    };
    let period_ms = 10; // 100 Hz
    let n = steps.unwrap_or((period * 100.0).ceil() as usize + 1);
    println!("step  t (s)   leg 2 pulses (µs)        leg 6 pulses (µs)        correction (°)");
    for k in 0..n {
        let now = clock.instant(systick);
        match controller.step(now, &mut rig) {
            Ok(report) => {
                // The pretend body takes this step's planned attitude, and the pretend IMU
                // samples it now; the next step reads that sample, one period old.
                let planned = controller
                    .plan()
                    .sample(report.plan_time)
                    .map_err(|e| e.to_string())?
                    .attitude;
                rig.imu.sample(planned, now);
                if k % 20 == 0 || k + 1 == n {
                    let b = &rig.actuators;
                    let c = controller.correction().to_degrees();
                    println!(
                        "{k:4}  {:5.2}   {:6.0} {:6.0} {:6.0}     {:6.0} {:6.0} {:6.0}     [{:+.3}, {:+.3}, {:+.3}]",
                        report.plan_time,
                        b.pulse_us(1, 0),
                        b.pulse_us(1, 1),
                        b.pulse_us(1, 2),
                        b.pulse_us(5, 0),
                        b.pulse_us(5, 1),
                        b.pulse_us(5, 2),
                        c[0],
                        c[1],
                        c[2]
                    );
                }
            }
            Err(e) => {
                let t = controller
                    .start_time()
                    .map_or(0.0, |start| now.secs_since(start));
                println!(
                    "{k:4}  {t:5.2}   driver error: {e}; the servos hold the last safe command"
                );
                let stop = controller.abort().map_err(|e| e.to_string())?;
                println!(
                    "      abort: a jerk-limited stop along the path, {:.3} s long",
                    stop.duration()
                );
                return Ok(());
            }
        }
        // On hardware the counter ticks by itself while the loop waits for its next period.
        systick = systick.wrapping_add(period_ms);
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
