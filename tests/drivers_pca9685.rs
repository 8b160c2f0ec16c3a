//! The PCA9685 adapter against the datasheet's register writes (embedded-hal-mock), and the
//! calibration's round trip through the 12-bit counter.
#![cfg(feature = "pca9685")]

use embedded_hal::i2c::{ErrorType, I2c, Operation};
use embedded_hal_mock::eh1::delay::NoopDelay;
use embedded_hal_mock::eh1::i2c::{Mock, Transaction};
use hexapose::drivers::{
    Channel, DriverError, Pca9685Servos, PwmConfig, ServoCalibration, ServoJoint,
};
use hexapose::hal::JointActuators;
use hexapose::{Error, Joint, LegMotion};
use proptest::prelude::*;
use std::cell::RefCell;
use std::rc::Rc;

const MODE1: u8 = 0x00;
const PRE_SCALE: u8 = 0xFE;
const LED0_ON_L: u8 = 0x06;
const SLEEP: u8 = 1 << 4;
const AI: u8 = 1 << 5;
const RESTART: u8 = 1 << 7;
const ALLCALL: u8 = 1;

/// Leg i's joint j on board i / 3, channel 3·(i mod 3) + j; mirrored femurs on the left.
fn calibration() -> ServoCalibration<f64, 6> {
    ServoCalibration::from_fn(|leg, joint| {
        let sign = if leg % 2 == 0 && joint == Joint::Femur {
            -1.0
        } else {
            1.0
        };
        ServoJoint {
            channel: Channel::new((leg / 3) as u8, (3 * (leg % 3) + joint.index()) as u8),
            zero_us: 1500.0,
            us_per_rad: sign * 2000.0 / std::f64::consts::PI,
            min_us: 500.0,
            max_us: 2500.0,
        }
    })
    .unwrap()
}

fn init(address: u8, mode1_read: u8) -> Vec<Transaction> {
    let mut t = vec![
        Transaction::write(address, vec![MODE1, SLEEP | ALLCALL]),
        Transaction::write(address, vec![PRE_SCALE, 121]),
        Transaction::write(address, vec![MODE1, ALLCALL]),
        Transaction::write_read(address, vec![MODE1], vec![mode1_read]),
    ];
    if mode1_read & RESTART != 0 {
        t.push(Transaction::write(address, vec![MODE1, ALLCALL]));
        t.push(Transaction::write(address, vec![MODE1, RESTART | ALLCALL]));
    }
    t
}

/// The 65-byte burst from LED0_ON_L: ON = 0 and OFF = `ticks` for the used channels, FULL OFF
/// (bit 4 of LEDn_OFF_H) for the rest.
fn burst(address: u8, ticks: &[(usize, u16)]) -> Transaction {
    let mut data = vec![LED0_ON_L];
    for ch in 0..16 {
        match ticks.iter().find(|(c, _)| *c == ch) {
            Some(&(_, t)) => data.extend([0, 0, t as u8, (t >> 8) as u8]),
            None => data.extend([0, 0, 0, 0x10]),
        }
    }
    Transaction::write(address, data)
}

#[test]
fn setup_and_two_steps_write_exactly_the_datasheet_registers() {
    // 1500 µs = 307.4 counts of 122 / 25 MHz = 4.88 µs → 307; +30° on leg 1's coxa is
    // 1500 + 333.3 µs = 1833.3 µs → 375.7 → 376; its mirrored femur at +30° → 1166.7 µs → 239.
    let centred: Vec<(usize, u16)> = (0..9).map(|c| (c, 307)).collect();
    let mut moved = centred.clone();
    moved[0].1 = 376;
    moved[1].1 = 239;
    let mut t0 = init(0x40, ALLCALL);
    t0.push(Transaction::write(0x40, vec![MODE1, AI | ALLCALL]));
    t0.push(burst(0x40, &centred));
    t0.push(burst(0x40, &moved));
    // The second board was running before (RESTART set): it is restarted.
    let mut t1 = init(0x41, RESTART | ALLCALL);
    t1.push(Transaction::write(0x41, vec![MODE1, AI | ALLCALL]));
    t1.push(burst(0x41, &centred));
    t1.push(burst(0x41, &centred));
    let buses = [(Mock::new(&t0), 0x40), (Mock::new(&t1), 0x41)];
    let mut servos =
        Pca9685Servos::new(buses, calibration(), PwmConfig::default(), &mut NoopDelay).unwrap();
    let mut targets = [LegMotion::default(); 6];
    servos.write_joints(&targets).unwrap();
    targets[0].joints.x = 30f64.to_radians();
    targets[0].joints.y = 30f64.to_radians();
    // The second write needs no MODE1 write: auto-increment is already on.
    servos.write_joints(&targets).unwrap();
    for mut bus in servos.release() {
        bus.done();
    }
}

#[test]
fn a_target_outside_the_range_reaches_no_board() {
    let buses = [
        (Mock::new(&init(0x40, ALLCALL)), 0x40),
        (Mock::new(&init(0x41, ALLCALL)), 0x41),
    ];
    let mut servos =
        Pca9685Servos::new(buses, calibration(), PwmConfig::default(), &mut NoopDelay).unwrap();
    let mut targets = [LegMotion::default(); 6];
    // 95° needs 2555.6 µs, past 2500: refused on leg 5 (board 1), and board 0 sees nothing either.
    targets[4].joints.z = 95f64.to_radians();
    match servos.write_joints(&targets) {
        Err(DriverError::Refused(Error::CommandOutOfRange {
            leg: 5,
            joint: Joint::Tibia,
            ..
        })) => {}
        other => panic!("{other:?}"),
    }
    targets[4].joints.z = f64::NAN;
    assert!(matches!(
        servos.write_joints(&targets),
        Err(DriverError::Refused(Error::NonFinite { leg: Some(5), .. }))
    ));
    for mut bus in servos.release() {
        bus.done();
    }
}

#[test]
fn a_calibration_the_boards_cannot_hold_is_refused_before_any_write() {
    let cal = ServoCalibration::<f64, 6>::from_fn(|leg, joint| ServoJoint {
        channel: Channel::new(0, (3 * leg + joint.index()) as u8),
        ..*calibration().joint(0, Joint::Coxa)
    })
    .unwrap();
    // 18 channels on one board of 16.
    let bus = Recorder::default();
    let e = Pca9685Servos::new(
        [(bus.clone(), 0x40)],
        cal,
        PwmConfig::default(),
        &mut NoopDelay,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            DriverError::Refused(Error::InvalidCalibration {
                leg: 6,
                joint: Joint::Femur,
                field: "channel",
                ..
            })
        ),
        "{e:?}"
    );
    // A 2500 µs pulse does not fit a 1 kHz frame.
    let fast = PwmConfig {
        frame_hz: 1000,
        ..PwmConfig::default()
    };
    let e = Pca9685Servos::new(
        [(bus.clone(), 0x40), (bus.clone(), 0x41)],
        calibration(),
        fast,
        &mut NoopDelay,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            DriverError::Refused(Error::InvalidCalibration {
                field: "max_us",
                ..
            })
        ),
        "{e:?}"
    );
    assert!(bus.writes.borrow().is_empty());
}

#[test]
fn the_prescale_follows_the_oscillator() {
    assert_eq!(PwmConfig::default().prescale(), Ok(121));
    let c = PwmConfig {
        oscillator_hz: 27_000_000,
        ..PwmConfig::default()
    };
    assert_eq!(c.prescale(), Ok(131)); // round(27e6 / 204800) − 1 = 132 − 1
    let c = PwmConfig {
        frame_hz: 60,
        ..PwmConfig::default()
    };
    assert_eq!(c.prescale(), Ok(101));
    let given = PwmConfig {
        prescale: Some(125),
        ..PwmConfig::default()
    };
    assert_eq!(given.prescale(), Ok(125));
    assert!(PwmConfig {
        frame_hz: 10,
        ..PwmConfig::default()
    }
    .prescale()
    .is_err());
    assert!(PwmConfig {
        frame_hz: 2000,
        ..PwmConfig::default()
    }
    .prescale()
    .is_err());
    assert!(PwmConfig {
        prescale: Some(2),
        ..PwmConfig::default()
    }
    .prescale()
    .is_err());
}

/// One recorded write: the address and the bytes.
type Write = (u8, Vec<u8>);

/// A bus that records every write, so a test can decode what was sent.
#[derive(Clone, Debug, Default)]
struct Recorder {
    writes: Rc<RefCell<Vec<Write>>>,
}

impl ErrorType for Recorder {
    type Error = core::convert::Infallible;
}

impl I2c for Recorder {
    fn transaction(&mut self, address: u8, ops: &mut [Operation<'_>]) -> Result<(), Self::Error> {
        for op in ops {
            match op {
                Operation::Write(w) => self.writes.borrow_mut().push((address, w.to_vec())),
                Operation::Read(r) => r.fill(0),
            }
        }
        Ok(())
    }
}

fn single_board() -> ServoCalibration<f64, 2> {
    ServoCalibration::from_fn(|leg, joint| ServoJoint {
        channel: Channel::new(0, (3 * leg + joint.index()) as u8),
        zero_us: 1400.0 + 50.0 * joint.index() as f64,
        us_per_rad: if leg == 0 { 640.0 } else { -573.0 },
        min_us: 600.0,
        max_us: 2400.0,
    })
    .unwrap()
}

proptest! {
    #[test]
    fn angle_to_counts_to_angle_within_one_count(angles in prop::array::uniform6(-1.5f64..1.5)) {
        let cal = single_board();
        let mut targets = [LegMotion::default(); 2];
        for k in 0..6 {
            targets[k / 3].joints[k % 3] = angles[k];
        }
        let in_range = cal.pulses_us(&targets).is_ok();
        let bus = Recorder::default();
        let mut servos = Pca9685Servos::new([(bus.clone(), 0x40)], cal, PwmConfig::default(), &mut NoopDelay).unwrap();
        let before = bus.writes.borrow().len();
        let result = servos.write_joints(&targets);
        let tick = servos.us_per_tick();
        let writes = bus.writes.borrow();
        let sent = &writes[before..];
        if !in_range {
            prop_assert!(result.is_err());
            prop_assert!(sent.is_empty(), "a refused command wrote {sent:?}");
        } else {
            prop_assert!(result.is_ok());
            let burst = &sent.last().unwrap().1;
            prop_assert_eq!(burst.len(), 65);
            prop_assert_eq!(burst[0], LED0_ON_L);
            for k in 0..6 {
                let r = &burst[1 + 4 * k..5 + 4 * k];
                prop_assert_eq!((r[0], r[1]), (0, 0));
                let counts = u16::from(r[2]) | u16::from(r[3]) << 8;
                let joint = Joint::from_index(k % 3).unwrap();
                let back = cal.angle(k / 3, joint, f64::from(counts) * tick);
                let step = tick / cal.joint(k / 3, joint).us_per_rad.abs();
                prop_assert!((back - angles[k]).abs() <= step, "{} -> {counts} -> {back}", angles[k]);
            }
        }
    }
}
