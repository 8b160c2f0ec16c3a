//! The shortest period that keeps every joint within its rate (and acceleration) limit, by
//! time scaling ([model: profiles](crate::model#profiles)).

use crate::error::{f64_of, Error};
use crate::scalar::Real;

use super::common::positive;

/// One joint's peak motion observed along a plan run at a reference period T0, with its limits.
///
/// Build one with [`PeakAtReference::rate`] and, to bound the acceleration too,
/// [`PeakAtReference::with_acceleration`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PeakAtReference<T> {
    /// max |θ̇| over the plan at T0 (rad/s), ≥ 0.
    pub peak_rate: T,
    /// The joint's rate limit V (rad/s), > 0.
    pub rate_limit: T,
    /// max |θ̈| over the plan at T0 (rad/s²), ≥ 0; ignored without an acceleration limit.
    pub peak_acceleration: T,
    /// The joint's acceleration limit A (rad/s²), > 0, if it has one.
    pub acceleration_limit: Option<T>,
}

impl<T: Real> PeakAtReference<T> {
    /// A joint with peak rate `peak_rate` at T0 and rate limit `rate_limit`, and no
    /// acceleration limit.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::profile::{shortest_period, PeakAtReference};
    /// // At T0 = 2 s one joint peaks at 0.6 rad/s (limit 0.3), another at 0.2 rad/s
    /// // (limit 1) and 2 rad/s² (limit 0.5).
    /// let joints = [
    ///     PeakAtReference::rate(0.6, 0.3),
    ///     PeakAtReference::rate(0.2, 1.0).with_acceleration(2.0, 0.5),
    /// ];
    /// // Rates scale as 1/T and accelerations as 1/T²: T_min = 2·max(2, 0.2, √4) = 4 s.
    /// assert_relative_eq!(shortest_period(2.0, joints)?, 4.0);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn rate(peak_rate: T, rate_limit: T) -> Self {
        PeakAtReference {
            peak_rate,
            rate_limit,
            peak_acceleration: T::zero(),
            acceleration_limit: None,
        }
    }

    /// The same joint with peak acceleration `peak_acceleration` at T0 and acceleration limit
    /// `acceleration_limit`.
    pub fn with_acceleration(self, peak_acceleration: T, acceleration_limit: T) -> Self {
        PeakAtReference {
            peak_acceleration,
            acceleration_limit: Some(acceleration_limit),
            ..self
        }
    }
}

/// `Ok(x)` when `x` is finite and `≥ 0`.
fn magnitude<T: Real>(name: &'static str, x: T) -> Result<T, Error> {
    if x.is_finite() && x >= T::zero() {
        Ok(x)
    } else {
        Err(Error::InvalidParameter {
            name,
            reason: "must be a finite magnitude (≥ 0)",
            value: f64_of(x),
        })
    }
}

/// The shortest period T_min for which a shape-preserving time scaling of a plan keeps every
/// joint within its limits ([model: profiles](crate::model#profiles)):
///
/// T_min = T0 · max( max_i peak_rate_i / V_i , max_i √(peak_acceleration_i / A_i) ),
///
/// where the peaks were observed with the plan run at `reference_period` T0. Under
/// s_T(t) = s(t·T0/T) every joint rate scales as T0/T and every joint acceleration as
/// (T0/T)², so at T_min the binding joint reaches its limit exactly and every period
/// T ≥ T_min is admissible. Joints without an acceleration limit only bound the rate.
///
/// # Errors
/// - [`Error::InvalidParameter`] when T0 or a limit is not finite and positive, or a peak is
///   negative or not finite.
/// - [`Error::Degenerate`] when no joint moves (every peak is zero, or `items` is empty): then
///   every period is admissible and there is no shortest one. The caller picks its own period.
///
/// # Example
/// ```
/// use hexapose::approx::assert_relative_eq;
/// use hexapose::{PaperSCurve, Profile};
/// use hexapose::profile::{shortest_period, PeakAtReference};
/// // A joint that moves 0.5 rad along the paper's S-curve (T0 = 1.98889 s) peaks at
/// // 0.5·A·T_a² = 0.36 rad/s. With a 0.18 rad/s limit the move must take twice as long.
/// let s = PaperSCurve::new(8.0, 0.3)?;
/// let t = shortest_period(s.duration(), [PeakAtReference::rate(0.5 * s.peak_velocity(), 0.18)])?;
/// assert_relative_eq!(t, 2.0 * s.duration(), epsilon = 1e-12);
/// let fast_enough = s.scaled_to(t)?;
/// assert_relative_eq!(0.5 * fast_enough.peak_velocity(), 0.18, epsilon = 1e-12);
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn shortest_period<T: Real>(
    reference_period: T,
    items: impl IntoIterator<Item = PeakAtReference<T>>,
) -> Result<T, Error> {
    let t0 = positive("reference period T0", reference_period)?;
    let mut ratio = T::zero();
    for item in items {
        let rate = magnitude("peak joint rate", item.peak_rate)?;
        let v = positive("joint rate limit", item.rate_limit)?;
        ratio = ratio.max(rate / v);
        if let Some(a) = item.acceleration_limit {
            let a = positive("joint acceleration limit", a)?;
            let acc = magnitude("peak joint acceleration", item.peak_acceleration)?;
            ratio = ratio.max((acc / a).sqrt());
        }
    }
    if ratio == T::zero() {
        return Err(Error::Degenerate {
            what: "no joint moves at the reference period, so there is no shortest period",
        });
    }
    let t_min = t0 * ratio;
    if !(t_min.is_finite() && t_min > T::zero()) {
        return Err(Error::InvalidParameter {
            name: "shortest period",
            reason: "overflows or underflows the scalar type",
            value: f64_of(t_min),
        });
    }
    Ok(t_min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rate_and_acceleration_bounds() {
        let t = shortest_period(
            1.0f64,
            [
                PeakAtReference::rate(1.0, 2.0),
                PeakAtReference::rate(0.1, 1.0).with_acceleration(9.0, 1.0),
            ],
        )
        .unwrap();
        assert_relative_eq!(t, 3.0);
        // The acceleration rule divides the peak by the limit under the square root:
        // √(8 / 2) = 2 at a 1 s reference.
        let t = shortest_period(
            1.0f64,
            [PeakAtReference::rate(0.1, 1.0).with_acceleration(8.0, 2.0)],
        )
        .unwrap();
        assert_relative_eq!(t, 2.0);
        // A faster reference than necessary gives a factor below one.
        let t = shortest_period(2.0f32, [PeakAtReference::rate(0.25, 1.0)]).unwrap();
        assert_relative_eq!(t, 0.5);
    }

    #[test]
    fn zero_motion_and_bad_input_are_errors() {
        assert!(matches!(
            shortest_period(1.0f64, []),
            Err(Error::Degenerate { .. })
        ));
        assert!(matches!(
            shortest_period(1.0f64, [PeakAtReference::rate(0.0, 1.0)]),
            Err(Error::Degenerate { .. })
        ));
        for bad in [f64::NAN, f64::INFINITY, -1.0] {
            assert!(shortest_period(bad, [PeakAtReference::rate(1.0, 1.0)]).is_err());
            assert!(shortest_period(1.0, [PeakAtReference::rate(bad, 1.0)]).is_err());
            assert!(shortest_period(1.0, [PeakAtReference::rate(1.0, bad)]).is_err());
            let acc = PeakAtReference::rate(1.0, 1.0).with_acceleration(bad, 1.0);
            assert!(shortest_period(1.0, [acc]).is_err());
            let acc = PeakAtReference::rate(1.0, 1.0).with_acceleration(1.0, bad);
            assert!(shortest_period(1.0, [acc]).is_err());
        }
        assert!(shortest_period(0.0, [PeakAtReference::rate(1.0, 1.0)]).is_err());
        assert!(shortest_period(1.0, [PeakAtReference::rate(1.0, 0.0)]).is_err());
        assert!(shortest_period(1e300, [PeakAtReference::rate(1e300, 1e-300)]).is_err());
        // A period that underflows to zero is refused, not returned.
        assert!(shortest_period(1e-200, [PeakAtReference::rate(1e-200, 1.0)]).is_err());
    }
}
