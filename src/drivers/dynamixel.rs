//! Dynamixel servos on Protocol 2.0 (feature `dynamixel`): one Sync Write of every joint's Goal
//! Position (and, optionally, Profile Velocity) per control step, and a Sync Read of Present
//! Position, over `embedded-io` 0.6. No allocation: packets are built in a fixed buffer.
//!
//! The packet is the ROBOTIS e-manual's: header `FF FF FD 00`, the ID, the length (instruction,
//! parameters and CRC, after stuffing) little-endian, the instruction, the parameters with byte
//! stuffing (`FD` added after every `FF FF FD` in them), and the CRC-16 of everything before it
//! ([`crc16`]), low byte first.

use embedded_io::{Read, ReadExactError, Write};

use super::{DriverError, ReplyKind};
use crate::error::{f64_of, Error, Joint};
use crate::hal::{ErrorType, JointActuators, JointSensors};
use crate::mapping::LegMotion;
use crate::scalar::{c, Real};
use nalgebra::Vector3;

/// The CRC-16 of the Dynamixel Protocol 2.0 (polynomial 0x8005, initial value 0, no
/// reflection, no final XOR), continued from `crc` over `bytes`: start from 0 over the whole
/// packet from its header to the byte before the CRC.
///
/// # Example
/// ```
/// // The e-manual's Ping instruction for ID 1: FF FF FD 00 01 03 00 01, CRC 19 4E.
/// let crc = hexapose::drivers::crc16(0, &[0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01]);
/// assert_eq!(crc.to_le_bytes(), [0x19, 0x4E]);
/// ```
pub fn crc16(crc: u16, bytes: &[u8]) -> u16 {
    let mut crc = crc;
    for &b in bytes {
        crc ^= u16::from(b) << 8;
        for _ in 0..8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ 0x8005
            } else {
                crc << 1
            };
        }
    }
    crc
}

/// The instruction packet for `id` (0xFE to broadcast) into `buf`: header, ID, length,
/// `instruction`, the stuffed `params` and the CRC. Returns its length, or `None` when `buf` is
/// too short.
///
/// # Example
/// ```
/// let mut buf = [0; 16];
/// let n = hexapose::drivers::dynamixel_packet(&mut buf, 1, 0x01, &[]).unwrap();
/// assert_eq!(&buf[..n], [0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E]);
/// ```
pub fn dynamixel_packet(buf: &mut [u8], id: u8, instruction: u8, params: &[u8]) -> Option<usize> {
    const BODY: usize = 7;
    buf.get_mut(..BODY + 1)?
        .copy_from_slice(&[0xFF, 0xFF, 0xFD, 0x00, id, 0, 0, instruction]);
    let mut n = BODY + 1;
    for &b in params {
        *buf.get_mut(n)? = b;
        n += 1;
        // Stuffing looks at the instruction and parameters only, not at the header.
        if n >= BODY + 3 && buf[n - 3..n] == [0xFF, 0xFF, 0xFD] {
            *buf.get_mut(n)? = 0xFD;
            n += 1;
        }
    }
    let length = u16::try_from(n - BODY + 2).ok()?;
    buf[5..7].copy_from_slice(&length.to_le_bytes());
    let crc = crc16(0, &buf[..n]);
    buf.get_mut(n..n + 2)?.copy_from_slice(&crc.to_le_bytes());
    Some(n + 2)
}

/// The servo series, for its position units and control table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Model {
    /// X-series (XL430, XM430, XH540, ...): 4096 positions per turn, 0..=4095 in position
    /// mode, centre 2048; Profile Velocity in 0.229 rpm; Goal Position at 116.
    X,
    /// MX-28/64/106 with the Protocol 2.0 firmware: the X-series' units and control table.
    Mx,
    /// AX-12/18: 1024 positions over 300°, 0..=1023, centre 512, speed in 0.111 rpm. These speak
    /// Protocol 1.0 only, so [`Dynamixel`] refuses them; the conversions are here for a
    /// Protocol 1.0 driver of your own.
    Ax,
}

impl Model {
    /// Positions per radian.
    pub fn ticks_per_rad(self) -> f64 {
        match self {
            Model::X | Model::Mx => 4096.0 / core::f64::consts::TAU,
            Model::Ax => 1024.0 / 300f64.to_radians(),
        }
    }

    /// The position range in position mode.
    pub fn range(self) -> (i32, i32) {
        match self {
            Model::X | Model::Mx => (0, 4095),
            Model::Ax => (0, 1023),
        }
    }

    /// The centre position (the horn's mark).
    pub fn centre(self) -> i32 {
        match self {
            Model::X | Model::Mx => 2048,
            Model::Ax => 512,
        }
    }

    /// One unit of velocity (rad/s): 0.229 rpm (X, MX 2.0), 0.111 rpm (AX).
    pub fn velocity_unit(self) -> f64 {
        let rpm = match self {
            Model::X | Model::Mx => 0.229,
            Model::Ax => 0.111,
        };
        rpm * core::f64::consts::TAU / 60.0
    }

    /// `true` for the series that speak Protocol 2.0.
    pub fn speaks_protocol_2(self) -> bool {
        matches!(self, Model::X | Model::Mx)
    }
}

/// One joint's Dynamixel: its ID and how its position relates to the joint angle.
///
/// `position = zero + direction · θ · ticks_per_rad`, to the nearest position; a target whose
/// position is outside `[min, max]` is refused ([`Error::CommandOutOfRange`], unit `ticks`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DynamixelJoint {
    /// The servo's ID (0..=252).
    pub id: u8,
    /// The position at θ = 0 (2048 for an X-series horn mounted at its mark).
    pub zero: i32,
    /// `false` when the servo turns the crate's negative way for increasing positions.
    pub forward: bool,
    /// The lowest position allowed (the servo's Min Position Limit, or tighter).
    pub min: i32,
    /// The highest position allowed (the servo's Max Position Limit, or tighter).
    pub max: i32,
}

impl DynamixelJoint {
    /// A servo with ID `id`, its horn at the model's centre at θ = 0, turning the crate's
    /// positive way, over the model's whole range.
    pub fn centred(id: u8, model: Model) -> Self {
        let (min, max) = model.range();
        DynamixelJoint {
            id,
            zero: model.centre(),
            forward: true,
            min,
            max,
        }
    }
}

const SYNC_WRITE: u8 = 0x83;
const SYNC_READ: u8 = 0x82;
const STATUS: u8 = 0x55;
const BROADCAST: u8 = 0xFE;
const PROFILE_VELOCITY: u16 = 112;
const GOAL_POSITION: u16 = 116;
const PRESENT_POSITION: u16 = 132;
/// The largest Profile Velocity written (the X-series' Velocity Limit range).
const MAX_PROFILE_VELOCITY: f64 = 32767.0;
/// Parameters of the largest Sync Write (4 + 9 bytes per servo).
const MAX_PARAMS: usize = 4 + 9 * 54;
/// A packet of [`MAX_PARAMS`] with the worst stuffing (one byte in three) and the framing.
const MAX_PACKET: usize = 10 + MAX_PARAMS + MAX_PARAMS / 3 + 1;

/// The Dynamixels of an `N`-legged robot on one Protocol 2.0 bus: [`JointActuators`] (one Sync
/// Write of every Goal Position per step, with each joint's Profile Velocity from its
/// feed-forward rate when [`with_profile_velocity`](Self::with_profile_velocity) is on) and,
/// on a port that also reads, [`JointSensors`] (a Sync Read of every Present Position).
///
/// The servos must be in position mode with torque on; set that up (and the baud rate) once
/// with the ROBOTIS tools.
///
/// # Example
/// ```
/// use hexapose::drivers::{Dynamixel, DynamixelJoint, Model};
/// use hexapose::hal::JointActuators;
/// use hexapose::LegMotion;
///
/// // One leg, IDs 1 to 3, horns at their marks at θ = 0.
/// let joints = [[1, 2, 3].map(|id| DynamixelJoint::centred(id, Model::X))];
/// let mut bus = Dynamixel::<_, f64, 1>::new(Vec::new(), Model::X, joints)?;
/// bus.write_joints(&[LegMotion::default()]).map_err(|e| e.to_string())?;
/// // Sync Write to 0xFE: Goal Position (116 = 0x74), 4 bytes, then ID and 2048 for each.
/// assert_eq!(&bus.port()[..14], [0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x16, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00, 0x01, 0x00]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Dynamixel<P, T, const N: usize> {
    port: P,
    model: Model,
    joints: [[DynamixelJoint; 3]; N],
    profile_velocity: bool,
    _scalar: core::marker::PhantomData<T>,
}

impl<P, T: Real, const N: usize> Dynamixel<P, T, N> {
    /// The servos of `joints[leg][joint]`, all of `model`, on `port`.
    ///
    /// # Errors
    /// [`Error::InvalidCalibration`] naming the leg and joint for an ID past 252 or used
    /// twice, a `min`/`max` outside the model's range or empty, or a `zero` outside it;
    /// [`Error::InvalidParameter`] for a model without Protocol 2.0 (AX) or more servos than
    /// one packet holds.
    pub fn new(port: P, model: Model, joints: [[DynamixelJoint; 3]; N]) -> Result<Self, Error> {
        if !model.speaks_protocol_2() {
            return Err(Error::InvalidParameter {
                name: "Dynamixel model",
                reason: "speaks Protocol 1.0 only (AX series); this driver speaks Protocol 2.0",
                value: 1.0,
            });
        }
        if 3 * N > 54 {
            return Err(Error::InvalidParameter {
                name: "Dynamixel servo count",
                reason: "is more than the 54 servos one Sync Write packet here holds",
                value: (3 * N) as f64,
            });
        }
        let (lo, hi) = model.range();
        for (i, leg) in joints.iter().enumerate() {
            for (j, joint) in leg.iter().enumerate() {
                let bad = |field, reason, value: i32| Error::InvalidCalibration {
                    leg: i + 1,
                    joint: Joint::ALL[j],
                    field,
                    reason,
                    value: f64::from(value),
                };
                if joint.id > 252 {
                    return Err(bad("id", "must be 0 to 252", i32::from(joint.id)));
                }
                let earlier = joints[..i]
                    .iter()
                    .flatten()
                    .chain(&leg[..j])
                    .any(|o| o.id == joint.id);
                if earlier {
                    return Err(bad(
                        "id",
                        "is already used by another joint",
                        i32::from(joint.id),
                    ));
                }
                if joint.min < lo || joint.min >= joint.max {
                    return Err(bad(
                        "min",
                        "must be within the model's position range and below max",
                        joint.min,
                    ));
                }
                if joint.max > hi {
                    return Err(bad("max", "is past the model's position range", joint.max));
                }
                if joint.zero < lo || joint.zero > hi {
                    return Err(bad(
                        "zero",
                        "is outside the model's position range",
                        joint.zero,
                    ));
                }
            }
        }
        Ok(Dynamixel {
            port,
            model,
            joints,
            profile_velocity: false,
            _scalar: core::marker::PhantomData,
        })
    }

    /// Also writes each joint's Profile Velocity (address 112, just before Goal Position, in the
    /// same Sync Write): the magnitude of its feed-forward rate, at least one unit (0 would
    /// mean no limit at all).
    pub fn with_profile_velocity(mut self, on: bool) -> Self {
        self.profile_velocity = on;
        self
    }

    /// The position (ticks) for leg `leg`'s (0-based) joint at `angle` (rad), range-checked.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::CommandOutOfRange`], naming the leg and joint.
    pub fn position(&self, leg: usize, joint: Joint, angle: T) -> Result<i32, Error> {
        let cal = &self.joints[leg][joint.index()];
        if !angle.is_finite() {
            return Err(Error::NonFinite {
                what: "joint target",
                leg: Some(leg + 1),
            });
        }
        let sign = if cal.forward { 1.0 } else { -1.0 };
        let exact = f64::from(cal.zero) + sign * f64_of(angle) * self.model.ticks_per_rad();
        let ticks = libm::round(exact);
        if ticks < f64::from(cal.min) || ticks > f64::from(cal.max) {
            return Err(Error::CommandOutOfRange {
                leg: leg + 1,
                joint,
                angle: f64_of(angle),
                command: exact,
                min: f64::from(cal.min),
                max: f64::from(cal.max),
                unit: "ticks",
            });
        }
        Ok(ticks as i32)
    }

    /// The joint angle (rad) of leg `leg`'s (0-based) joint at position `ticks`.
    pub fn angle(&self, leg: usize, joint: Joint, ticks: i32) -> T {
        let cal = &self.joints[leg][joint.index()];
        let sign = if cal.forward { 1.0 } else { -1.0 };
        c(sign * f64::from(ticks - cal.zero) / self.model.ticks_per_rad())
    }

    /// The port.
    pub fn port(&self) -> &P {
        &self.port
    }

    /// Gives back the port.
    pub fn release(self) -> P {
        self.port
    }
}

impl<P: embedded_io::ErrorType, T, const N: usize> ErrorType for Dynamixel<P, T, N> {
    type Error = DriverError<P::Error>;
}

impl<P: Write, T: Real, const N: usize> JointActuators<T, N> for Dynamixel<P, T, N> {
    fn write_joints(&mut self, targets: &[LegMotion<T>; N]) -> Result<(), Self::Error> {
        let mut params = [0u8; MAX_PARAMS];
        let (start, len) = if self.profile_velocity {
            (PROFILE_VELOCITY, 8u16)
        } else {
            (GOAL_POSITION, 4)
        };
        params[..2].copy_from_slice(&start.to_le_bytes());
        params[2..4].copy_from_slice(&len.to_le_bytes());
        let mut n = 4;
        for (i, target) in targets.iter().enumerate() {
            for joint in Joint::ALL {
                let k = joint.index();
                let position = self.position(i, joint, target.joints[k])?;
                params[n] = self.joints[i][k].id;
                n += 1;
                if self.profile_velocity {
                    let rate = f64_of(target.rates[k]).abs();
                    if !rate.is_finite() {
                        return Err(DriverError::Refused(Error::NonFinite {
                            what: "joint rate",
                            leg: Some(i + 1),
                        }));
                    }
                    let units = libm::ceil(rate / self.model.velocity_unit())
                        .clamp(1.0, MAX_PROFILE_VELOCITY) as u32;
                    params[n..n + 4].copy_from_slice(&units.to_le_bytes());
                    n += 4;
                }
                params[n..n + 4].copy_from_slice(&position.to_le_bytes());
                n += 4;
            }
        }
        let mut packet = [0u8; MAX_PACKET];
        let size = dynamixel_packet(&mut packet, BROADCAST, SYNC_WRITE, &params[..n]).ok_or(
            DriverError::Refused(Error::Degenerate {
                what: "Dynamixel packet longer than its buffer",
            }),
        )?;
        self.port
            .write_all(&packet[..size])
            .map_err(DriverError::Bus)?;
        self.port.flush().map_err(DriverError::Bus)
    }
}

impl<P: Read + Write, T: Real, const N: usize> JointSensors<T, N> for Dynamixel<P, T, N> {
    fn read_joints(&mut self) -> Result<[Vector3<T>; N], Self::Error> {
        let mut params = [0u8; MAX_PARAMS];
        params[..2].copy_from_slice(&PRESENT_POSITION.to_le_bytes());
        params[2..4].copy_from_slice(&4u16.to_le_bytes());
        for (k, joint) in self.joints.iter().flatten().enumerate() {
            params[4 + k] = joint.id;
        }
        let mut packet = [0u8; MAX_PACKET];
        let size = dynamixel_packet(&mut packet, BROADCAST, SYNC_READ, &params[..4 + 3 * N])
            .ok_or(DriverError::Refused(Error::Degenerate {
                what: "Dynamixel packet longer than its buffer",
            }))?;
        self.port
            .write_all(&packet[..size])
            .map_err(DriverError::Bus)?;
        self.port.flush().map_err(DriverError::Bus)?;
        let mut out = [Vector3::zeros(); N];
        // The servos answer in the order of the IDs in the request.
        for i in 0..N {
            for joint in Joint::ALL {
                let id = self.joints[i][joint.index()].id;
                let data = read_status(&mut self.port, id)?;
                out[i][joint.index()] = self.angle(i, joint, i32::from_le_bytes(data));
            }
        }
        Ok(out)
    }
}

/// Reads one status packet from `id` carrying four bytes of data, checking its header, ID,
/// length, instruction, CRC and error byte.
fn read_status<P: Read>(port: &mut P, id: u8) -> Result<[u8; 4], DriverError<P::Error>> {
    // Header, ID, length (2), instruction, error, 4 data bytes, CRC (2): 15 bytes, and up to
    // one stuffing byte in the data.
    let mut raw = [0u8; 16];
    read(port, &mut raw[..7])?;
    if raw[..4] != [0xFF, 0xFF, 0xFD, 0x00] {
        return Err(DriverError::Reply(ReplyKind::Malformed));
    }
    let length = usize::from(u16::from_le_bytes([raw[5], raw[6]]));
    if !(8..=9).contains(&length) {
        return Err(DriverError::Reply(ReplyKind::Malformed));
    }
    read(port, &mut raw[7..7 + length])?;
    let end = 7 + length;
    let crc = u16::from_le_bytes([raw[end - 2], raw[end - 1]]);
    if crc16(0, &raw[..end - 2]) != crc {
        return Err(DriverError::Reply(ReplyKind::Checksum));
    }
    if raw[4] != id {
        return Err(DriverError::Reply(ReplyKind::WrongId {
            expected: id,
            got: raw[4],
        }));
    }
    if raw[7] != STATUS {
        return Err(DriverError::Reply(ReplyKind::Malformed));
    }
    if raw[8] != 0 {
        return Err(DriverError::Reply(ReplyKind::Status { id, error: raw[8] }));
    }
    // Unstuff the data: drop the FD after an FF FF FD.
    let mut data = [0u8; 4];
    let mut n = 0;
    let mut k = 9;
    while k < end - 2 {
        if n >= 3 && data[n - 3..n] == [0xFF, 0xFF, 0xFD] && raw[k] == 0xFD {
            k += 1;
            continue;
        }
        if n == 4 {
            return Err(DriverError::Reply(ReplyKind::Malformed));
        }
        data[n] = raw[k];
        n += 1;
        k += 1;
    }
    if n != 4 {
        return Err(DriverError::Reply(ReplyKind::Malformed));
    }
    Ok(data)
}

fn read<P: Read>(port: &mut P, buf: &mut [u8]) -> Result<(), DriverError<P::Error>> {
    port.read_exact(buf).map_err(|e| match e {
        ReadExactError::UnexpectedEof => DriverError::Reply(ReplyKind::Truncated),
        ReadExactError::Other(e) => DriverError::Bus(e),
    })
}
