//! The BNO055 adapter against its register reads (embedded-hal-mock): the fused quaternion and
//! gyro become an `ImuReading`, and an uncalibrated chip or an I²C error is a driver error.
#![cfg(feature = "bno055")]

use embedded_hal::i2c::ErrorKind;
use embedded_hal_mock::eh1::i2c::{Mock, Transaction};
use hexapose::drivers::bno055_crate::{BNO055OperationMode, Bno055};
use hexapose::drivers::{Bno055Imu, DriverError, ReplyKind};
use hexapose::hal::{AttitudeSensor, ImuReading, Instant};
use hexapose::Attitude;

const ADDR: u8 = 0x29;
const PAGE_ID: u8 = 0x07;
const CALIB_STAT: u8 = 0x35;
const QUA_DATA_W_LSB: u8 = 0x20;
const GYR_DATA_X_LSB: u8 = 0x14;

fn page0() -> Transaction {
    Transaction::write(ADDR, vec![PAGE_ID, 0])
}

fn imu(t: &[Transaction]) -> Bno055Imu<Mock, impl FnMut() -> Instant> {
    let mut bno = Bno055::new(Mock::new(t));
    bno.mode = BNO055OperationMode::NDOF;
    Bno055Imu::new(bno, || Instant::from_millis(1234))
}

#[test]
fn quaternion_and_gyro_registers_become_a_reading() {
    // A 10° turn about the body's x axis (pitch, front up): w = cos 5°, x = sin 5°, in 2^-14.
    let (w, x) = (
        (5f64.to_radians().cos() * 16384.0).round() as i16,
        (5f64.to_radians().sin() * 16384.0).round() as i16,
    );
    let mut q = Vec::new();
    for v in [w, x, 0, 0] {
        q.extend(v.to_le_bytes());
    }
    // Gyro 16 LSB per °/s: x = 1.5 °/s, y = −2 °/s, z = 0.
    let mut g = Vec::new();
    for v in [24i16, -32, 0] {
        g.extend(v.to_le_bytes());
    }
    let t = [
        page0(),
        Transaction::write_read(ADDR, vec![CALIB_STAT], vec![0b11_11_11_00]),
        page0(),
        Transaction::write_read(ADDR, vec![QUA_DATA_W_LSB], q),
        page0(),
        Transaction::write_read(ADDR, vec![GYR_DATA_X_LSB], g),
    ];
    let mut sensor = imu(&t);
    let r: ImuReading<f64> = sensor.read_attitude().unwrap();
    let e = Attitude::from_degrees([0.0, 10.0, 0.0]);
    assert!(
        (r.attitude.to_vector() - e.to_vector()).norm() < 1e-3,
        "{:?}",
        r.attitude
    );
    assert!((r.angular_velocity.x - 1.5f64.to_radians()).abs() < 1e-12);
    assert!((r.angular_velocity.y + 2f64.to_radians()).abs() < 1e-12);
    assert_eq!(r.time, Instant::from_millis(1234));
    sensor.release().destroy().done();
}

#[test]
fn an_uncalibrated_chip_is_an_error_not_a_zero() {
    // System calibration 0: refused before the quaternion is read.
    let t = [
        page0(),
        Transaction::write_read(ADDR, vec![CALIB_STAT], vec![0b00_11_11_11]),
    ];
    let mut sensor = imu(&t);
    let e = AttitudeSensor::<f64>::read_attitude(&mut sensor).unwrap_err();
    assert!(
        matches!(
            e,
            DriverError::Reply(ReplyKind::Status {
                id: 0,
                error: 0b00_11_11_11
            })
        ),
        "{e:?}"
    );
    assert_eq!(
        hexapose::hal::Error::kind(&e),
        hexapose::DriverFault::Device
    );
    sensor.release().destroy().done();
}

#[test]
fn an_i2c_error_is_a_bus_error() {
    let t = [
        page0(),
        Transaction::write_read(ADDR, vec![CALIB_STAT], vec![0xFF]),
        page0(),
        Transaction::write_read(ADDR, vec![QUA_DATA_W_LSB], vec![0; 8])
            .with_error(ErrorKind::Other),
    ];
    let mut sensor = imu(&t);
    let e = AttitudeSensor::<f64>::read_attitude(&mut sensor).unwrap_err();
    assert!(matches!(e, DriverError::Bus(_)), "{e:?}");
    assert_eq!(
        hexapose::hal::Error::kind(&e),
        hexapose::DriverFault::Communication
    );
    sensor.release().destroy().done();
}
