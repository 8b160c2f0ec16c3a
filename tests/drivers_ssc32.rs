//! The SSC-32 adapter's group-move strings, byte for byte, on an in-memory `embedded-io` writer.
#![cfg(feature = "ssc32")]

use hexapose::drivers::{Channel, DriverError, ServoCalibration, ServoJoint, Ssc32};
use hexapose::hal::JointActuators;
use hexapose::{Error, Joint, LegMotion};

/// Leg i's joint j on channel 16·(i / 3) + 4·(i mod 3) + j (the SSC-32's two banks of 16).
fn calibration() -> ServoCalibration<f64, 6> {
    ServoCalibration::from_fn(|leg, joint| {
        let index = 16 * (leg / 3) + 4 * (leg % 3) + joint.index();
        let sign = if leg % 2 == 0 { -1.0 } else { 1.0 };
        ServoJoint::from_degrees(
            Channel::new(0, index as u8),
            1500.0,
            sign * 10.0,
            600.0,
            2400.0,
        )
    })
    .unwrap()
}

#[test]
fn one_group_move_per_step_with_the_control_period_as_its_time() {
    let mut ssc = Ssc32::new(Vec::new(), calibration(), 20).unwrap();
    let mut targets = [LegMotion::default(); 6];
    targets[0].joints.x = 10f64.to_radians(); // mirrored: 1500 − 100
    targets[1].joints.z = (-45.04f64).to_radians(); // 1049.6 µs → 1050
    ssc.write_joints(&targets).unwrap();
    ssc.set_move_time(33).unwrap();
    targets[5].joints.y = 0.5f64.to_radians(); // 1505
    ssc.write_joints(&targets).unwrap();
    let first = "#0P1400#1P1500#2P1500#4P1500#5P1500#6P1050#8P1500#9P1500#10P1500\
                 #16P1500#17P1500#18P1500#20P1500#21P1500#22P1500#24P1500#25P1500#26P1500T20\r";
    let second = first.replace("#25P1500", "#25P1505").replace("T20", "T33");
    assert_eq!(
        String::from_utf8(ssc.release()).unwrap(),
        format!("{first}{second}")
    );
}

#[test]
fn a_refused_target_writes_nothing() {
    let mut ssc = Ssc32::new(Vec::new(), calibration(), 20).unwrap();
    let mut targets = [LegMotion::default(); 6];
    targets[3].joints.y = 95f64.to_radians();
    match ssc.write_joints(&targets) {
        Err(DriverError::Refused(Error::CommandOutOfRange {
            leg: 4,
            joint: Joint::Femur,
            command,
            ..
        })) => {
            assert_eq!(command, 2450.0)
        }
        other => panic!("{other:?}"),
    }
    assert!(ssc.port().is_empty());
}

#[test]
fn what_the_ssc32_cannot_do_is_refused_when_made() {
    let wide = ServoCalibration::<f64, 1>::from_fn(|_, j| {
        ServoJoint::from_degrees(
            Channel::new(0, j.index() as u8),
            1500.0,
            10.0,
            400.0,
            2400.0,
        )
    })
    .unwrap();
    assert!(matches!(
        Ssc32::new(Vec::new(), wide, 20),
        Err(Error::InvalidCalibration {
            leg: 1,
            joint: Joint::Coxa,
            field: "min_us",
            ..
        })
    ));
    let second_board = ServoCalibration::<f64, 1>::from_fn(|_, j| {
        ServoJoint::from_degrees(
            Channel::new(1, j.index() as u8),
            1500.0,
            10.0,
            600.0,
            2400.0,
        )
    })
    .unwrap();
    assert!(matches!(
        Ssc32::new(Vec::new(), second_board, 20),
        Err(Error::InvalidCalibration { field: "board", .. })
    ));
    assert!(matches!(
        Ssc32::new(Vec::new(), calibration(), 0),
        Err(Error::InvalidParameter {
            name: "SSC-32 move time",
            ..
        })
    ));
}
