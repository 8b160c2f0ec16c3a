//! The Dynamixel Protocol 2.0 packets, byte for byte: the ROBOTIS e-manual's worked examples,
//! byte stuffing, the Sync Write of a whole robot and the Sync Read of its positions.
#![cfg(feature = "dynamixel")]

use hexapose::drivers::{
    crc16, dynamixel_packet, DriverError, Dynamixel, DynamixelJoint, Model, ReplyKind,
};
use hexapose::hal::{JointActuators, JointSensors};
use hexapose::{Error, Joint, LegMotion};

fn packet(id: u8, instruction: u8, params: &[u8]) -> Vec<u8> {
    let mut buf = [0u8; 256];
    let n = dynamixel_packet(&mut buf, id, instruction, params).unwrap();
    buf[..n].to_vec()
}

/// The e-manual's Protocol 2.0 examples: each packet with the CRC it prints.
#[test]
fn the_e_manual_examples_and_their_crc() {
    // Ping, ID 1.
    assert_eq!(
        packet(0x01, 0x01, &[]),
        [0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E]
    );
    // Ping's status packet from ID 1 (model 1030, firmware 38).
    let status = [
        0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26,
    ];
    assert_eq!(crc16(0, &status).to_le_bytes(), [0x65, 0x5D]);
    // Sync Write: Goal Position (116), 4 bytes, 150 to ID 1 and 170 to ID 2.
    assert_eq!(
        packet(
            0xFE,
            0x83,
            &[0x74, 0x00, 0x04, 0x00, 0x01, 0x96, 0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00]
        ),
        [
            0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00, 0x01, 0x96,
            0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87
        ]
    );
    // Sync Read: Present Position (132), 4 bytes, of IDs 1 and 2.
    assert_eq!(
        packet(0xFE, 0x82, &[0x84, 0x00, 0x04, 0x00, 0x01, 0x02]),
        [
            0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04, 0x00, 0x01, 0x02,
            0xCE, 0xFA
        ]
    );
}

#[test]
fn ff_ff_fd_in_the_parameters_is_stuffed_and_counted() {
    // Write (0x03) to ID 1 at 116 the bytes FF FF FD 00: an FD goes in after FF FF FD.
    let p = packet(0x01, 0x03, &[0x74, 0x00, 0xFF, 0xFF, 0xFD, 0x00]);
    let body = [
        0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x0A, 0x00, 0x03, 0x74, 0x00, 0xFF, 0xFF, 0xFD, 0xFD, 0x00,
    ];
    assert_eq!(p[..15], body);
    assert_eq!(p[15..], crc16(0, &body).to_le_bytes());
    // The instruction counts as part of what is stuffed; the header does not.
    let q = packet(0x01, 0xFF, &[0xFF, 0xFD]);
    assert_eq!(q[5..11], [0x06, 0x00, 0xFF, 0xFF, 0xFD, 0xFD]);
    // A buffer too short for the packet gives None, not a panic.
    assert_eq!(dynamixel_packet(&mut [0u8; 9], 1, 1, &[]), None);
}

/// IDs 1 to 18 in leg order; left legs' femur and tibia servos mirrored.
fn joints() -> [[DynamixelJoint; 3]; 6] {
    core::array::from_fn(|leg| {
        core::array::from_fn(|j| DynamixelJoint {
            forward: !(leg % 2 == 0 && j > 0),
            ..DynamixelJoint::centred((3 * leg + j + 1) as u8, Model::X)
        })
    })
}

fn expected_sync_write(start: u16, len: u16, data: impl Fn(u8) -> Vec<u8>) -> Vec<u8> {
    let mut params = start.to_le_bytes().to_vec();
    params.extend(len.to_le_bytes());
    for id in 1..=18u8 {
        params.push(id);
        params.extend(data(id));
    }
    let mut p = vec![0xFF, 0xFF, 0xFD, 0x00, 0xFE];
    p.extend(((params.len() + 3) as u16).to_le_bytes());
    p.push(0x83);
    p.extend(params);
    let crc = crc16(0, &p);
    p.extend(crc.to_le_bytes());
    p
}

#[test]
fn all_eighteen_goal_positions_in_one_sync_write() {
    let mut bus = Dynamixel::<_, f64, 6>::new(Vec::new(), Model::X, joints()).unwrap();
    let mut targets = [LegMotion::default(); 6];
    targets[0].joints.y = 90f64.to_radians(); // ID 2, mirrored: 2048 − 1024
    targets[1].joints.x = (-45f64).to_radians(); // ID 4: 2048 − 512
    targets[5].joints.z = 0.1; // ID 18: 2048 + 65.19 → 2113
    bus.write_joints(&targets).unwrap();
    let position = |id: u8| -> Vec<u8> {
        let p: i32 = match id {
            2 => 1024,
            4 => 1536,
            18 => 2113,
            _ => 2048,
        };
        p.to_le_bytes().to_vec()
    };
    assert_eq!(bus.release(), expected_sync_write(116, 4, position));
}

#[test]
fn profile_velocity_rides_in_the_same_sync_write() {
    let mut bus = Dynamixel::<_, f64, 6>::new(Vec::new(), Model::X, joints())
        .unwrap()
        .with_profile_velocity(true);
    let mut targets = [LegMotion::default(); 6];
    // 1 rad/s = 41.7 units of 0.229 rpm → 42; a joint at rest gets 1 (0 would mean no limit).
    targets[2].rates.z = -1.0; // ID 9
    bus.write_joints(&targets).unwrap();
    let data = |id: u8| -> Vec<u8> {
        let mut d = (if id == 9 { 42u32 } else { 1 }).to_le_bytes().to_vec();
        d.extend(2048i32.to_le_bytes());
        d
    };
    assert_eq!(bus.release(), expected_sync_write(112, 8, data));
}

#[test]
fn a_position_outside_the_limits_sends_nothing() {
    let mut j = joints();
    j[3][1].max = 3000;
    let mut bus = Dynamixel::<_, f64, 6>::new(Vec::new(), Model::X, j).unwrap();
    let mut targets = [LegMotion::default(); 6];
    targets[3].joints.y = 90f64.to_radians(); // 3072 > 3000
    match bus.write_joints(&targets) {
        Err(DriverError::Refused(Error::CommandOutOfRange {
            leg: 4,
            joint: Joint::Femur,
            command,
            unit: "ticks",
            ..
        })) => {
            assert_eq!(command, 3072.0)
        }
        other => panic!("{other:?}"),
    }
    assert!(bus.port().is_empty());
}

#[test]
fn bad_servo_tables_are_refused() {
    let mut j = joints();
    j[2][2].id = 4;
    assert!(matches!(
        Dynamixel::<Vec<u8>, f64, 6>::new(Vec::new(), Model::X, j),
        Err(Error::InvalidCalibration {
            leg: 3,
            joint: Joint::Tibia,
            field: "id",
            ..
        })
    ));
    let mut j = joints();
    j[0][0].max = 4096;
    assert!(matches!(
        Dynamixel::<Vec<u8>, f64, 6>::new(Vec::new(), Model::X, j),
        Err(Error::InvalidCalibration {
            leg: 1,
            joint: Joint::Coxa,
            field: "max",
            ..
        })
    ));
    assert!(matches!(
        Dynamixel::<Vec<u8>, f64, 6>::new(Vec::new(), Model::Ax, joints()),
        Err(Error::InvalidParameter {
            name: "Dynamixel model",
            ..
        })
    ));
    // AX units where they differ: 1024 over 300°, centre 512.
    assert!((Model::Ax.ticks_per_rad() - 1024.0 / 300f64.to_radians()).abs() < 1e-9);
    assert_eq!((Model::Ax.centre(), Model::Ax.range()), (512, (0, 1023)));
    assert!((Model::X.ticks_per_rad() * std::f64::consts::TAU - 4096.0).abs() < 1e-9);
}

/// A half-duplex bus in memory: what was written, and the replies to read.
#[derive(Debug)]
struct Port {
    sent: Vec<u8>,
    reply: Vec<u8>,
    at: usize,
}

impl embedded_io::ErrorType for Port {
    type Error = core::convert::Infallible;
}

impl embedded_io::Write for Port {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        self.sent.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

impl embedded_io::Read for Port {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        let n = buf.len().min(self.reply.len() - self.at);
        buf[..n].copy_from_slice(&self.reply[self.at..self.at + n]);
        self.at += n;
        Ok(n)
    }
}

fn status(id: u8, error: u8, position: i32) -> Vec<u8> {
    let mut p = vec![0xFF, 0xFF, 0xFD, 0x00, id, 0x08, 0x00, 0x55, error];
    p.extend(position.to_le_bytes());
    let crc = crc16(0, &p);
    p.extend(crc.to_le_bytes());
    p
}

fn one_leg(reply: Vec<u8>) -> Dynamixel<Port, f64, 1> {
    let port = Port {
        sent: Vec::new(),
        reply,
        at: 0,
    };
    Dynamixel::new(
        port,
        Model::X,
        [[1, 2, 3].map(|id| DynamixelJoint::centred(id, Model::X))],
    )
    .unwrap()
}

#[test]
fn sync_read_of_present_positions() {
    // The e-manual's Sync Read replies: ID 1 at 166 (0xA6), ID 2 at 2079 (0x081F).
    let mut reply = vec![
        0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0,
    ];
    reply.extend([
        0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x08, 0x00, 0x55, 0x00, 0x1F, 0x08, 0x00, 0x00, 0xBA, 0xBE,
    ]);
    assert_eq!(reply[..15], status(1, 0, 166)[..]);
    assert_eq!(reply[15..], status(2, 0, 2079)[..]);
    reply.extend(status(3, 0, 3072));
    let mut bus = one_leg(reply);
    let q = bus.read_joints().unwrap()[0];
    let unit = std::f64::consts::TAU / 4096.0;
    assert!((q.x - (166.0 - 2048.0) * unit).abs() < 1e-12);
    assert!((q.y - 31.0 * unit).abs() < 1e-12);
    assert!((q.z - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert_eq!(
        bus.release().sent,
        packet(0xFE, 0x82, &[0x84, 0x00, 0x04, 0x00, 1, 2, 3])
    );
}

#[test]
fn bad_replies_are_driver_errors_never_zeros() {
    let mut corrupt = status(1, 0, 2048);
    corrupt[10] ^= 0x01;
    let cases = [
        (corrupt, ReplyKind::Checksum),
        (
            status(2, 0, 2048),
            ReplyKind::WrongId {
                expected: 1,
                got: 2,
            },
        ),
        (
            status(1, 0x80, 2048),
            ReplyKind::Status { id: 1, error: 0x80 },
        ),
        (status(1, 0, 2048)[..9].to_vec(), ReplyKind::Truncated),
        (vec![0xFF, 0xFF, 0xFD, 0x01, 1, 8, 0], ReplyKind::Malformed),
    ];
    for (reply, kind) in cases {
        let mut bus = one_leg(reply);
        assert_eq!(bus.read_joints().unwrap_err(), DriverError::Reply(kind));
    }
}

/// The Goal Positions of a Sync Write of 4-byte positions (no Profile Velocity), unstuffed, in
/// the order sent.
fn goal_positions(packet: &[u8]) -> Vec<(u8, i32)> {
    let mut params = Vec::new();
    for &b in &packet[8..packet.len() - 2] {
        if b == 0xFD && params.ends_with(&[0xFF, 0xFF, 0xFD]) {
            continue;
        }
        params.push(b);
    }
    assert_eq!(params[..4], [116, 0, 4, 0]);
    params[4..]
        .chunks(5)
        .map(|c| (c[0], i32::from_le_bytes([c[1], c[2], c[3], c[4]])))
        .collect()
}

proptest::proptest! {
    /// Angle → position → angle, both ways the position travels: the Goal Position written is
    /// the target to within half a position unit (rounded to the nearest), and reading that
    /// position back as the Present Position gives the target to within one unit; a target
    /// whose position is outside the limits sends nothing. Over random horns (zero, direction)
    /// on both Protocol 2.0 series.
    #[test]
    fn angle_to_position_to_angle_within_one_unit(
        in_range_angles in proptest::array::uniform18(-1.5f64..1.5),
        wild in proptest::option::of((0usize..18, -3.3f64..3.3)),
        zeros in proptest::array::uniform18(1000i32..3100),
        forward in proptest::array::uniform18(proptest::bool::ANY),
        mx in proptest::bool::ANY,
    ) {
        // Within ±1.5 rad (±978 units) of a zero in 1000..3100 every position is in 0..=4095;
        // a wild joint anywhere in ±3.3 rad may not be.
        let mut angles = in_range_angles;
        if let Some((k, angle)) = wild {
            angles[k] = angle;
        }
        let model = if mx { Model::Mx } else { Model::X };
        let unit = 1.0 / model.ticks_per_rad();
        let table: [[DynamixelJoint; 3]; 6] = core::array::from_fn(|leg| {
            core::array::from_fn(|j| DynamixelJoint {
                zero: zeros[3 * leg + j],
                forward: forward[3 * leg + j],
                ..DynamixelJoint::centred((3 * leg + j + 1) as u8, model)
            })
        });
        let mut targets = [LegMotion::default(); 6];
        for k in 0..18 {
            targets[k / 3].joints[k % 3] = angles[k];
        }
        let mut bus = Dynamixel::<_, f64, 6>::new(Vec::new(), model, table).unwrap();
        let in_range = (0..18).all(|k| {
            let joint = Joint::from_index(k % 3).unwrap();
            bus.position(k / 3, joint, angles[k]).is_ok()
        });
        let result = bus.write_joints(&targets);
        let sent = bus.release();
        if !in_range {
            proptest::prop_assert!(result.is_err());
            proptest::prop_assert!(sent.is_empty(), "a refused command sent {sent:?}");
            return Ok(());
        }
        proptest::prop_assert!(result.is_ok(), "{result:?}");
        let goals = goal_positions(&sent);
        proptest::prop_assert_eq!(goals.len(), 18);
        let reader = Dynamixel::<Vec<u8>, f64, 6>::new(Vec::new(), model, table).unwrap();
        let mut replies = Vec::new();
        for (k, &(id, ticks)) in goals.iter().enumerate() {
            proptest::prop_assert_eq!(usize::from(id), k + 1);
            let joint = Joint::from_index(k % 3).unwrap();
            let back = reader.angle(k / 3, joint, ticks);
            proptest::prop_assert!(
                (back - angles[k]).abs() <= 0.5 * unit + 1e-12,
                "ID {}: {} rad -> {ticks} -> {back} rad", k + 1, angles[k]
            );
            replies.extend(status(id, 0, ticks));
        }
        let mut servos = Dynamixel::<_, f64, 6>::new(
            Port { sent: Vec::new(), reply: replies, at: 0 },
            model,
            table,
        )
        .unwrap();
        let present = servos.read_joints().unwrap();
        for k in 0..18 {
            let q = present[k / 3][k % 3];
            proptest::prop_assert!(
                (q - angles[k]).abs() <= unit,
                "ID {}: {} rad read back as {q} rad", k + 1, angles[k]
            );
        }
    }
}
