//! Driver errors mid-plan: an actuator or IMU failure is returned as `Error::Driver` with the
//! driver's kind, nothing else is written (the servos hold the last safe command), and the
//! controller carries on when the driver recovers. During an abort, a dead IMU does not stop
//! the stop.

#![cfg(feature = "sim")]

mod hal_support;

use hal_support::{at, check_command, smooth, Scripted};
use hexapose::control::{measure_request, ControllerConfig, Phase, PostureController};
use hexapose::hal::{self, AttitudeSensor, Device, ErrorType, ImuReading, JointActuators, Rig};
use hexapose::sim::{SimConfig, SimRobot};
use hexapose::{Attitude, DriverFault, Error, LegMotion, PlanRequest};

const DT: f64 = 0.002;

#[test]
fn actuator_failure_mid_plan_holds_the_last_command_and_is_returned() {
    let plan = smooth();
    let mut sim = SimRobot::from_plan(plan, SimConfig::default()).unwrap();
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    let mut t = 0.0;
    let mut k = 0;
    while t < 0.8 {
        sim.advance_to(t).unwrap();
        ctl.step(sim.now(), &mut sim).unwrap();
        k += 1;
        t = k as f64 * DT;
    }
    let held = *ctl.last_command();
    let held_time = ctl.last_command_time().unwrap();
    let received = sim.commands_received();
    let in_sim = *sim.command();
    sim.inject_fault(Device::JointActuators, DriverFault::Timeout, 25);
    for _ in 0..25 {
        sim.advance_to(t).unwrap();
        let r = ctl.step(sim.now(), &mut sim);
        assert_eq!(
            r,
            Err(Error::Driver {
                device: Device::JointActuators,
                fault: DriverFault::Timeout
            })
        );
        assert_eq!(ctl.last_command(), &held);
        assert_eq!(ctl.last_command_time(), Some(held_time));
        assert_eq!(sim.commands_received(), received);
        assert_eq!(sim.command(), &in_sim);
        k += 1;
        t = k as f64 * DT;
    }
    // The driver recovers: the controller resumes within the rate limits of the held command.
    sim.advance_to(t).unwrap();
    let rep = ctl.step(sim.now(), &mut sim).unwrap();
    check_command(
        plan.robot(),
        &held,
        sim.now().secs_since(held_time),
        &rep.command,
    )
    .unwrap();
    while ctl.phase() != Phase::Finished {
        k += 1;
        t = k as f64 * DT;
        // The plan's period plus the 50 ms the fault held it up, with room: a controller that
        // never finishes fails here instead of hanging.
        assert!(t < plan.period() + 0.5, "not finished at t = {t}");
        sim.advance_to(t).unwrap();
        ctl.step(sim.now(), &mut sim).unwrap();
    }
    let end = plan.sample(plan.period()).unwrap();
    for i in 0..6 {
        assert!(
            (ctl.last_command()[i].joints - end.legs[i].joints)
                .abs()
                .max()
                < 0.02
        );
    }
}

#[test]
fn imu_failure_mid_plan_writes_nothing_and_is_returned() {
    let plan = smooth();
    let mut sim = SimRobot::from_plan(plan, SimConfig::default()).unwrap();
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    for k in 0..300 {
        let t = k as f64 * DT;
        sim.advance_to(t).unwrap();
        ctl.step(sim.now(), &mut sim).unwrap();
    }
    let held = *ctl.last_command();
    let received = sim.commands_received();
    sim.inject_fault(Device::AttitudeSensor, DriverFault::Communication, 3);
    for k in 300..303 {
        let t = k as f64 * DT;
        sim.advance_to(t).unwrap();
        assert_eq!(
            ctl.step(sim.now(), &mut sim),
            Err(Error::Driver {
                device: Device::AttitudeSensor,
                fault: DriverFault::Communication
            })
        );
        assert_eq!(sim.commands_received(), received);
        assert_eq!(ctl.last_command(), &held);
    }
    let t = 303.0 * DT;
    sim.advance_to(t).unwrap();
    ctl.step(sim.now(), &mut sim).unwrap();
    assert_eq!(sim.commands_received(), received + 1);
}

#[test]
fn an_abort_goes_on_without_the_imu() {
    let plan = smooth();
    let mut sim = SimRobot::from_plan(plan, SimConfig::default()).unwrap();
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    let mut k = 0;
    let mut t = 0.0;
    while t < 0.7 {
        sim.advance_to(t).unwrap();
        ctl.step(sim.now(), &mut sim).unwrap();
        k += 1;
        t = k as f64 * DT;
    }
    // The IMU dies; the caller aborts.
    sim.inject_fault(Device::AttitudeSensor, DriverFault::Timeout, u32::MAX);
    sim.advance_to(t).unwrap();
    assert!(ctl.step(sim.now(), &mut sim).is_err());
    let stop = ctl.abort().unwrap();
    assert!(stop.duration() > 0.0);
    let correction = ctl.correction();
    let mut prev = *ctl.last_command();
    let mut prev_t = ctl.last_command_time().unwrap();
    let abort_time = t;
    while ctl.phase() != Phase::Stopped {
        k += 1;
        t = k as f64 * DT;
        assert!(
            t < abort_time + stop.duration() + 0.1,
            "not stopped at t = {t}, {} s after the abort",
            t - abort_time
        );
        sim.advance_to(t).unwrap();
        let rep = ctl.step(sim.now(), &mut sim).unwrap();
        assert!(matches!(
            rep.imu_error,
            Some(Error::Driver {
                device: Device::AttitudeSensor,
                ..
            })
        ));
        assert!(rep.measured.is_none());
        assert_eq!(rep.correction, correction, "the correction is frozen");
        check_command(
            plan.robot(),
            &prev,
            sim.now().secs_since(prev_t),
            &rep.command,
        )
        .unwrap();
        prev = rep.command;
        prev_t = sim.now();
    }
    assert_eq!(ctl.path().velocity, 0.0);
    assert!(ctl.path().position < 1.0);
}

/// A servo board whose own error type says more than the kind.
#[derive(Debug)]
struct Board {
    broken: bool,
    sent: usize,
}

#[derive(Debug)]
enum BoardError {
    Nack { address: u8 },
}

impl hal::Error for BoardError {
    fn kind(&self) -> DriverFault {
        match self {
            BoardError::Nack { .. } => DriverFault::Device,
        }
    }
}

impl ErrorType for Board {
    type Error = BoardError;
}

impl JointActuators<f64, 6> for Board {
    fn write_joints(&mut self, _: &[LegMotion<f64>; 6]) -> Result<(), BoardError> {
        if self.broken {
            return Err(BoardError::Nack { address: 0x40 });
        }
        self.sent += 1;
        Ok(())
    }
}

#[test]
fn separate_drivers_in_a_rig_report_their_own_kind() {
    let plan = smooth();
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    let mut imu = Scripted::new();
    imu.next = Ok(ImuReading {
        attitude: plan.attitudes().0,
        angular_velocity: Default::default(),
        time: at(0.0),
    });
    let mut rig = Rig {
        actuators: Board {
            broken: false,
            sent: 0,
        },
        imu: &mut imu,
        joints: (),
    };
    ctl.step(at(0.0), &mut rig).unwrap();
    assert_eq!(rig.actuators.sent, 1);
    rig.actuators.broken = true;
    assert_eq!(
        ctl.step(at(0.002), &mut rig),
        Err(Error::Driver {
            device: Device::JointActuators,
            fault: DriverFault::Device
        })
    );
    // The rig keeps the drivers' errors apart.
    let e = rig.write_joints(&[LegMotion::default(); 6]).unwrap_err();
    assert!(matches!(
        e,
        hal::RigError::Actuators(BoardError::Nack { address: 0x40 })
    ));
    rig.imu.next = Err(DriverFault::Timeout);
    assert!(matches!(
        rig.read_attitude(),
        Err(hal::RigError::Imu(DriverFault::Timeout))
    ));
}

#[test]
fn a_plan_request_comes_from_the_sensors() {
    let plan = smooth();
    let mut sim = SimRobot::from_plan(plan, SimConfig::ideal()).unwrap();
    let req = PlanRequest::<f64, 6>::paper_section5();
    let got = measure_request(&mut sim, req.grounded, req.to).unwrap();
    assert!((got.from.to_vector() - req.from.to_vector()).abs().max() < 1e-12);
    for i in 0..6 {
        assert!((got.joints[i] - req.joints[i]).abs().max() < 1e-15);
    }
    sim.inject_fault(Device::JointSensors, DriverFault::Timeout, 1);
    assert_eq!(
        measure_request(&mut sim, req.grounded, req.to),
        Err(Error::Driver {
            device: Device::JointSensors,
            fault: DriverFault::Timeout
        })
    );
    sim.inject_fault(Device::AttitudeSensor, DriverFault::Other, 1);
    assert!(matches!(
        measure_request(&mut sim, req.grounded, Attitude::zero()),
        Err(Error::Driver {
            device: Device::AttitudeSensor,
            ..
        })
    ));
}

/// An IMU attitude no body has (an angle beyond two turns, such as 1e300 rad, finite but far
/// out of range, or 90 for 90°) is refused like a NaN one, with the angle in degrees and what to
/// do: it made a meaningless correction (and a NaN one inside an `Ok` step report). A wrapped
/// reading (yaw + 2π) is still the same attitude, and accepted.
#[test]
fn an_imu_attitude_beyond_two_turns_is_refused() {
    let plan = smooth();
    for bad in [1e300, -1e300, 1e20, 90.0, -13.0] {
        for axis in 0..3 {
            let mut hw = Scripted::new();
            let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
            let mut refused = 0;
            for k in 0..20 {
                let now = at(1.0 + k as f64 * DT);
                let mut a = plan.path_at(k as f64 * DT).attitude.to_vector();
                if k >= 5 {
                    a[axis] = bad;
                }
                hw.next = Ok(ImuReading {
                    attitude: Attitude::from_vector(&a),
                    angular_velocity: Default::default(),
                    time: now,
                });
                match ctl.step(now, &mut hw) {
                    Ok(report) => {
                        assert!(k < 5, "axis {axis} = {bad} accepted: {report:?}");
                        assert!(report.correction.is_finite(), "{report:?}");
                    }
                    Err(e) => {
                        assert!(k >= 5, "{e}");
                        assert!(matches!(e, Error::OutOfRange { .. }), "{e:?}");
                        let text = e.to_string();
                        assert!(text.contains('°') && text.len() < 400, "{text}");
                        refused += 1;
                    }
                }
                assert!(ctl.correction().is_finite(), "axis {axis} = {bad}");
            }
            assert_eq!(refused, 15);
        }
    }
    // Within a turn, a wrapped yaw is the same attitude.
    let mut hw = Scripted::new();
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    for k in 0..10 {
        let now = at(1.0 + k as f64 * DT);
        let mut a = plan.path_at(k as f64 * DT).attitude;
        a.yaw += 2.0 * std::f64::consts::PI;
        hw.next = Ok(ImuReading {
            attitude: a,
            angular_velocity: Default::default(),
            time: now,
        });
        let report = ctl.step(now, &mut hw).unwrap();
        assert!(report.correction.to_vector().norm() < 1e-9, "{report:?}");
    }
}
