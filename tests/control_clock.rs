//! The controller's clock: a step whose interval overflows is refused before anything is
//! written, so no NaN ever reaches a driver.

mod hal_support;

use hal_support::{accel_limited_plan, Scripted};
use hexapose::control::{ControllerConfig, PostureController};
use hexapose::hal::ImuReading;
use hexapose::Error;
use nalgebra::Vector3;

/// Two finite instants whose difference overflows to +∞: with acceleration-limited joints the
/// limiter's second-order step turned that into NaN for every servo. The step is refused with
/// a typed error, nothing is written, and the last command (finite) holds.
#[test]
fn an_overflowing_step_is_refused_before_anything_is_written() {
    let plan = accel_limited_plan();
    let mut ctl = PostureController::new(*plan, ControllerConfig::default()).unwrap();
    let mut hw = Scripted::new();
    let e0 = plan.attitudes().0;
    let reading = |time| ImuReading {
        attitude: e0,
        angular_velocity: Vector3::zeros(),
        time,
    };
    hw.next = Ok(reading(-f64::MAX));
    ctl.step(-f64::MAX, &mut hw).unwrap();
    let held = *ctl.last_command();
    hw.next = Ok(reading(f64::MAX));
    let r = ctl.step(f64::MAX, &mut hw);
    assert!(
        matches!(r, Err(Error::NonFinite { leg: None, .. })),
        "{r:?}"
    );
    assert_eq!(hw.writes.len(), 1, "nothing written");
    assert_eq!(ctl.last_command(), &held);
    assert!(held
        .iter()
        .all(|m| m.joints.iter().chain(m.rates.iter()).all(|x| x.is_finite())));
}
