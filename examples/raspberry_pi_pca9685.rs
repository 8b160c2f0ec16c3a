//! The paper's Section 5 maneuver on real hobby servos: two PCA9685 boards on a Linux board's
//! I²C bus (a Raspberry Pi's `/dev/i2c-1`), a calibration file, and a `PostureController` at
//! 50 Hz on the wall clock; optionally a BNO055 IMU on the same bus for closed-loop correction.
//!
//! Run (on the robot):
//!
//! ```text
//! cargo run --example raspberry_pi_pca9685 --features pca9685,bno055,toml -- \
//!     robots/paper_prototype.calibration.toml [--bus /dev/i2c-1] [--imu] [--check]
//! ```
//!
//! - The boards are at 0x40 (board 0 in the calibration) and 0x41 (board 1, the A0 jumper
//!   closed), 50 Hz frames from the internal 25 MHz oscillator.
//! - **Without `--imu` it runs open loop, with no feedback**: the controller needs an attitude
//!   sensor, and gets a stand-in that reports the plan's own attitude (so the correction stays
//!   zero), with `ControllerConfig::open_loop()`. The joint, rate and acceleration limits still
//!   hold every command.
//! - `--imu`: a BNO055 at 0x28 on the same bus, in NDOF fusion, mounted flat with its x axis to
//!   the robot's right and y forward; the run waits up to 10 s for its fusion to calibrate, then
//!   corrects with the default gains.
//! - `--check`: loads the calibration, plans, checks that every 50 Hz sample of the plan and
//!   every joint limit fits the calibrated pulse ranges, and exits without opening the bus.
//!
//! The robot must stand in the plan's start pose before the run: the first command is that
//! pose, and hobby servos jump to it at full speed. At the end the servos hold the final pose.
//! On an error (a board that does not answer, an IMU reading refused) the error is printed, the
//! body is stopped along the path, and the program exits non-zero; it never panics on a missing
//! device. The I²C bus must be enabled (`raspi-config`, or `dtparam=i2c_arm=on`) and readable
//! (the `i2c` group).

#[cfg(target_os = "linux")]
mod hardware;

use std::process::ExitCode;

#[cfg(target_os = "linux")]
mod app {
    use hexapose::control::{ControllerConfig, PostureController};
    use hexapose::drivers::bno055_crate::{BNO055OperationMode, Bno055};
    use hexapose::drivers::{Bno055Imu, Pca9685Servos, PwmConfig, ServoCalibration};
    use hexapose::hal::Rig;
    use hexapose::{HexapodPlanner, Joint, PlanRequest, PosturePlan, Profile};
    use linux_embedded_hal::{Delay, I2cdev};

    use crate::hardware::{self, PlannedAttitude, StepClock, RATE_HZ};

    const USAGE: &str =
        "usage: raspberry_pi_pca9685 CALIBRATION.toml [--bus /dev/i2c-1] [--imu] [--check]";
    /// The boards' addresses, board 0 then board 1.
    const BOARDS: [u8; 2] = [0x40, 0x41];

    struct Args {
        calibration: String,
        bus: String,
        imu: bool,
        check: bool,
    }

    fn parse(args: &[String]) -> Result<Args, String> {
        let mut calibration = None;
        let mut bus = "/dev/i2c-1".to_string();
        let (mut imu, mut check) = (false, false);
        let mut it = args.iter();
        while let Some(a) = it.next() {
            match a.as_str() {
                "--bus" => {
                    bus = it
                        .next()
                        .ok_or_else(|| format!("--bus needs a device path; {USAGE}"))?
                        .clone();
                }
                "--imu" => imu = true,
                "--check" => check = true,
                other if other.starts_with("--") => {
                    return Err(format!("unknown option {other:?}; {USAGE}"))
                }
                path if calibration.is_none() => calibration = Some(path.to_string()),
                extra => return Err(format!("unexpected argument {extra:?}; {USAGE}")),
            }
        }
        Ok(Args {
            calibration: calibration.ok_or_else(|| USAGE.to_string())?,
            bus,
            imu,
            check,
        })
    }

    /// Every 50 Hz sample of the plan must fit the calibration (or the run would stop at the
    /// first that does not); a joint limit outside it is a warning, since the controller keeps
    /// its commands inside the joint limits and a correction could reach one.
    fn check_fit<P: Profile<f64>>(
        plan: &PosturePlan<f64, 6, P>,
        cal: &ServoCalibration<f64, 6>,
    ) -> Result<Vec<String>, String> {
        for sample in plan
            .samples(f64::from(RATE_HZ))
            .map_err(|e| e.to_string())?
        {
            let sample = sample.map_err(|e| e.to_string())?;
            cal.pulses_us(&sample.legs).map_err(|e| {
                format!(
                    "the plan does not fit the calibration at t = {:.2} s: {e}",
                    sample.time
                )
            })?;
        }
        let mut warnings = Vec::new();
        for (i, leg) in plan.robot().legs().iter().enumerate() {
            for joint in Joint::ALL {
                let l = leg.limits().get(joint);
                for bound in [l.min, l.max] {
                    if let Err(e) = cal.pulse_us(i, joint, bound) {
                        warnings.push(format!("warning: at its joint limit, {e}"));
                    }
                }
            }
        }
        Ok(warnings)
    }

    pub(crate) fn run() -> Result<(), String> {
        let args: Vec<String> = std::env::args().skip(1).collect();
        let args = parse(&args)?;
        let cal = ServoCalibration::<f64, 6>::load(&args.calibration)
            .map_err(|e| format!("{}: {e}", args.calibration))?;
        let plan = HexapodPlanner::<f64>::paper()
            .plan(&PlanRequest::paper_section5())
            .map_err(|e| e.to_string())?;
        let warnings = check_fit(&plan, &cal)?;
        if args.check {
            for w in &warnings {
                println!("{w}");
            }
            println!(
                "{}: every joint on boards {:?}; the plan ({:.3} s) fits at {RATE_HZ} Hz",
                args.calibration,
                BOARDS.map(|a| format!("0x{a:02X}")),
                plan.period()
            );
            return Ok(());
        }
        let open = |what: &str| {
            I2cdev::new(&args.bus).map_err(|e| {
                format!(
                    "cannot open {} for {what}: {e} (is it an I²C bus? `ls /dev/i2c-*` lists \
                     them; on a Raspberry Pi enable I²C with raspi-config)",
                    args.bus
                )
            })
        };
        let boards = [(open("board 0")?, BOARDS[0]), (open("board 1")?, BOARDS[1])];
        let servos = Pca9685Servos::new(boards, cal, PwmConfig::default(), &mut Delay)
            .map_err(|e| format!("PCA9685 setup on {}: {e}", args.bus))?;
        for w in &warnings {
            println!("{w}");
        }
        let clock = StepClock::new();
        if args.imu {
            let mut bno = Bno055::new(open("the BNO055")?);
            bno.init(&mut Delay)
                .map_err(|e| format!("BNO055 at 0x28 on {}: {e:?}", args.bus))?;
            bno.set_mode(BNO055OperationMode::NDOF, &mut Delay)
                .map_err(|e| format!("BNO055 mode: {e:?}"))?;
            let stamp = clock.clone();
            let mut imu = Bno055Imu::new(bno, move || stamp.step_instant());
            wait_for_fusion(&mut imu)?;
            let mut controller = PostureController::new(plan, ControllerConfig::default())
                .map_err(|e| e.to_string())?;
            println!("closed loop: BNO055 attitude feedback, default gains");
            let mut rig = Rig {
                actuators: servos,
                imu,
                joints: (),
            };
            hardware::run(&mut controller, &mut rig, &clock)
        } else {
            let mut controller = PostureController::new(plan, ControllerConfig::open_loop())
                .map_err(|e| e.to_string())?;
            println!(
                "OPEN LOOP, NO FEEDBACK: no IMU (add --imu for a BNO055); the attitude \
                 \"reading\" is the plan's own"
            );
            let mut rig = Rig {
                actuators: servos,
                imu: PlannedAttitude::new(plan, clock.clone()),
                joints: (),
            };
            hardware::run(&mut controller, &mut rig, &clock)
        }
    }

    /// Waits up to 10 s for the BNO055's fusion (system and gyro calibration at least 1).
    fn wait_for_fusion<C: FnMut() -> hexapose::Instant>(
        imu: &mut Bno055Imu<I2cdev, C>,
    ) -> Result<(), String> {
        for _ in 0..100 {
            let s = imu
                .calibration_status()
                .map_err(|e| format!("BNO055: {e}"))?;
            if s.sys >= 1 && s.gyr >= 1 {
                return Ok(());
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        Err(
            "the BNO055's fusion did not calibrate in 10 s: keep the robot still for a few \
             seconds, or run without --imu (open loop)"
                .to_string(),
        )
    }
}

#[cfg(target_os = "linux")]
fn main() -> ExitCode {
    match app::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn main() -> ExitCode {
    eprintln!("error: this example opens /dev/i2c-* through linux-embedded-hal: Linux only");
    ExitCode::FAILURE
}
