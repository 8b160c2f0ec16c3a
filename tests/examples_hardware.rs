//! What the hardware examples do without hardware: the example calibration file covers every
//! joint of the paper's robot over its whole joint range, `raspberry_pi_pca9685 --check`
//! accepts it and refuses one the plan does not fit, a missing device is one clean error line,
//! and `dynamixel_serial` on a port that is a plain file writes the torque packet and then one
//! well-formed Sync Write per 50 Hz step, the last at the plan's final pose.
//!
//! Run with the examples' features, after building them with the same ones (the runs use the
//! binaries in `target/debug/examples/`, as `.ci/run` does):
//! `cargo build --examples --features pca9685,ssc32,dynamixel,bno055,json,toml` then
//! `cargo test --features pca9685,ssc32,dynamixel,bno055,json,toml --test examples_hardware`.

#![cfg(feature = "toml")]

mod example_support;

use hexapose::drivers::ServoCalibration;
use hexapose::{paper_prototype, Joint};

const CALIBRATION: &str = "robots/paper_prototype.calibration.toml";

#[test]
fn the_example_calibration_covers_every_joint_over_its_limits() {
    let cal = ServoCalibration::<f64, 6>::load(CALIBRATION).expect("the calibration loads");
    let robot = paper_prototype();
    let mut channels = Vec::new();
    for (i, leg) in robot.legs().iter().enumerate() {
        for joint in Joint::ALL {
            let ch = cal.joint(i, joint).channel;
            assert!(
                ch.board < 2 && ch.index < 16,
                "leg {} {joint:?}: {ch:?}",
                i + 1
            );
            channels.push(ch);
            // The controller keeps every command inside the joint limits: each must fit.
            let l = leg.limits().get(joint);
            for bound in [l.min, l.max] {
                assert!(
                    cal.pulse_us(i, joint, bound).is_ok(),
                    "leg {} {joint:?} at {bound} rad: {:?}",
                    i + 1,
                    cal.pulse_us(i, joint, bound)
                );
            }
        }
    }
    channels.sort_by_key(|c| (c.board, c.index));
    channels.dedup();
    assert_eq!(channels.len(), 18, "two joints share a channel");
    // Both boards are used: the left legs on one, the right legs on the other.
    assert!(channels.iter().any(|c| c.board == 0) && channels.iter().any(|c| c.board == 1));
}

#[cfg(all(feature = "pca9685", feature = "bno055", target_os = "linux"))]
mod pca9685 {
    use super::example_support::{assert_fails_cleanly, run};
    use super::CALIBRATION;

    const NAME: &str = "raspberry_pi_pca9685";

    #[test]
    fn check_accepts_the_example_calibration() {
        let (ok, out, err) = run(NAME, &[CALIBRATION, "--check"]);
        assert!(ok, "{err}");
        assert!(out.contains("fits at 50 Hz"), "{out}");
        assert!(!out.contains("warning"), "{out}");
    }

    /// A calibration whose femur range is too narrow for the plan: refused before the bus is
    /// opened, naming the time, the leg and the joint.
    #[test]
    fn check_refuses_a_calibration_the_plan_does_not_fit() {
        let text = std::fs::read_to_string(CALIBRATION).expect("read");
        // Leg 2's femur (the first right-side femur, 1500 µs at 0°, 9.5 µs/°) to 1450..1550 µs.
        let narrow = text.replacen(
            "channel = 1, zero_us = 1500, us_per_deg = 9.5, min_us = 600, max_us = 2400",
            "channel = 1, zero_us = 1500, us_per_deg = 9.5, min_us = 1450, max_us = 1550",
            1,
        );
        assert_ne!(narrow, text, "the pattern is in the file");
        let path =
            std::env::temp_dir().join(format!("hexapose-narrow-{}.toml", std::process::id()));
        std::fs::write(&path, narrow).expect("write");
        let (ok, out, err) = run(NAME, &[path.to_str().expect("utf-8"), "--check"]);
        let _ = std::fs::remove_file(&path);
        assert!(!ok, "{out}");
        assert!(
            err.starts_with("error: the plan does not fit the calibration at t = ")
                && err.contains("leg 2: femur"),
            "{err}"
        );
    }

    #[test]
    fn a_missing_bus_or_file_is_one_clean_error() {
        assert_fails_cleanly(NAME, &[CALIBRATION, "--bus", "/dev/no-such-i2c-bus"]);
        let (_, _, err) = run(NAME, &[CALIBRATION, "--bus", "/dev/no-such-i2c-bus"]);
        assert!(err.contains("cannot open /dev/no-such-i2c-bus"), "{err}");
        assert_fails_cleanly(
            NAME,
            &[CALIBRATION, "--bus", "/dev/no-such-i2c-bus", "--imu"],
        );
        // A device that is not an I²C bus.
        assert_fails_cleanly(NAME, &[CALIBRATION, "--bus", "/dev/null"]);
        let (_, _, err) = run(NAME, &[CALIBRATION, "--bus", "/dev/null"]);
        assert!(err.contains("is it an I²C bus?"), "{err}");
        assert_fails_cleanly(NAME, &["robots/no-such.calibration.toml"]);
        assert_fails_cleanly(NAME, &[]);
        assert_fails_cleanly(NAME, &[CALIBRATION, "--frobnicate"]);
    }
}

#[cfg(feature = "dynamixel")]
mod dynamixel {
    use hexapose::drivers::crc16;
    use hexapose::{HexapodPlanner, PlanRequest};

    use super::example_support::{assert_fails_cleanly, run};

    const NAME: &str = "dynamixel_serial";

    /// Splits a byte stream into Protocol 2.0 packets, checking each one's CRC: (ID,
    /// instruction, unstuffed parameters).
    fn packets(mut bytes: &[u8]) -> Vec<(u8, u8, Vec<u8>)> {
        let mut out = Vec::new();
        while !bytes.is_empty() {
            assert_eq!(bytes[..4], [0xFF, 0xFF, 0xFD, 0x00], "a header");
            let length = usize::from(u16::from_le_bytes([bytes[5], bytes[6]]));
            let (packet, rest) = bytes.split_at(7 + length);
            let crc = u16::from_le_bytes([packet[packet.len() - 2], packet[packet.len() - 1]]);
            assert_eq!(crc16(0, &packet[..packet.len() - 2]), crc, "the CRC");
            let mut params = Vec::new();
            for &b in &packet[8..packet.len() - 2] {
                if b == 0xFD && params.ends_with(&[0xFF, 0xFF, 0xFD]) {
                    continue;
                }
                params.push(b);
            }
            out.push((packet[4], packet[7], params));
            bytes = rest;
        }
        out
    }

    #[test]
    fn a_file_port_gets_torque_on_then_one_sync_write_per_step() {
        let path = std::env::temp_dir().join(format!("hexapose-dxl-{}.bin", std::process::id()));
        std::fs::write(&path, b"").expect("create");
        let (ok, out, err) = run(NAME, &[path.to_str().expect("utf-8"), "--no-read"]);
        let bytes = std::fs::read(&path).expect("read");
        let _ = std::fs::remove_file(&path);
        assert!(ok, "{err}");
        assert!(out.contains("OPEN LOOP, NO FEEDBACK"), "{out}");
        let packets = packets(&bytes);
        // Torque Enable (64) = 1, broadcast.
        assert_eq!(packets[0], (0xFE, 0x03, vec![64, 0, 1]));
        let plan = HexapodPlanner::<f64>::paper()
            .plan(&PlanRequest::paper_section5())
            .expect("plan");
        let steps = &packets[1..];
        // 50 Hz over the period, and the first step after it (Finished).
        let expected = (plan.period() * 50.0).ceil() as usize + 1;
        assert!(
            steps.len().abs_diff(expected) <= 2,
            "{} steps, expected about {expected}",
            steps.len()
        );
        for (id, instruction, params) in steps {
            assert_eq!((*id, *instruction), (0xFE, 0x83), "a broadcast Sync Write");
            // Goal Position (116), 4 bytes, then ID and position for IDs 1 to 18.
            assert_eq!(params[..4], [116, 0, 4, 0]);
            assert_eq!(params.len(), 4 + 18 * 5);
            let ids: Vec<u8> = params[4..].chunks(5).map(|c| c[0]).collect();
            assert_eq!(ids, (1..=18).collect::<Vec<u8>>());
        }
        // The last step commands the plan's final pose, horns centred at 2048, 4096 per turn.
        let end = plan.sample(plan.period()).expect("end");
        let last = &steps.last().expect("steps").2;
        for (k, c) in last[4..].chunks(5).enumerate() {
            let ticks = i32::from_le_bytes([c[1], c[2], c[3], c[4]]);
            let angle = end.legs[k / 3].joints[k % 3];
            let want = (2048.0 + angle * 4096.0 / std::f64::consts::TAU).round() as i32;
            assert_eq!(ticks, want, "ID {}", k + 1);
        }
    }

    /// A status packet from `id` with a four-byte Present Position.
    fn status(id: u8, position: i32) -> Vec<u8> {
        let mut p = vec![0xFF, 0xFF, 0xFD, 0x00, id, 0x08, 0x00, 0x55, 0x00];
        p.extend(position.to_le_bytes());
        let crc = crc16(0, &p);
        p.extend(crc.to_le_bytes());
        p
    }

    /// The start pose is the servos' Present Position, not the paper's: a "port" file holding
    /// 18 status replies (after room for the torque and Sync Read packets the example writes
    /// over its start) is read as the servos, with ID 1 turned 20 units (1.8°) off the paper's
    /// pose, and the first command is that measured pose.
    #[test]
    fn the_plan_starts_from_the_present_positions_read() {
        let paper = PlanRequest::<f64, 6>::paper_section5().joints;
        let ticks = |k: usize| {
            let t = (2048.0 + paper[k / 3][k % 3] * 4096.0 / std::f64::consts::TAU).round() as i32;
            if k == 0 {
                t + 20
            } else {
                t
            }
        };
        // Torque Enable (10 bytes of framing + 3) and the Sync Read of 18 IDs (10 + 4 + 18).
        const WRITTEN: usize = 13 + 32;
        let mut file = vec![0u8; WRITTEN];
        for k in 0..18 {
            file.extend(status(k as u8 + 1, ticks(k)));
        }
        let path =
            std::env::temp_dir().join(format!("hexapose-dxl-read-{}.bin", std::process::id()));
        std::fs::write(&path, &file).expect("write");
        let (ok, out, err) = run(NAME, &[path.to_str().expect("utf-8")]);
        let bytes = std::fs::read(&path).expect("read");
        let _ = std::fs::remove_file(&path);
        assert!(ok, "{err}\n{out}");
        assert!(out.contains("measured start pose"), "{out}");
        let replies = &bytes[WRITTEN..WRITTEN + 18 * 15];
        assert_eq!(
            replies,
            &file[WRITTEN..],
            "the replies were read, not overwritten"
        );
        let mut sent = packets(&bytes[..WRITTEN]);
        sent.extend(packets(&bytes[WRITTEN + 18 * 15..]));
        assert_eq!(sent[0], (0xFE, 0x03, vec![64, 0, 1]));
        // Sync Read (0x82) of Present Position (132), 4 bytes, IDs 1 to 18.
        let mut read = vec![132, 0, 4, 0];
        read.extend(1..=18u8);
        assert_eq!(sent[1], (0xFE, 0x82, read));
        let first = &sent[2].2;
        for (k, c) in first[4..].chunks(5).enumerate() {
            let t = i32::from_le_bytes([c[1], c[2], c[3], c[4]]);
            assert!(
                (t - ticks(k)).abs() <= 1,
                "ID {}: {t}, measured {}",
                k + 1,
                ticks(k)
            );
        }
    }

    #[test]
    fn a_missing_port_or_silent_bus_is_one_clean_error() {
        assert_fails_cleanly(NAME, &["/dev/no-such-tty"]);
        assert_fails_cleanly(NAME, &[]);
        assert_fails_cleanly(NAME, &["/dev/null", "--frobnicate"]);
        // /dev/null reads nothing: no servo answers the Sync Read.
        assert_fails_cleanly(NAME, &["/dev/null"]);
        let (_, _, err) = run(NAME, &["/dev/null"]);
        assert!(
            err.contains("reading the present positions: the reply was cut short"),
            "{err}"
        );
    }
}
