//! Shape-preserving time scaling of any profile ([model: profiles](crate::model#profiles) "beyond the paper").

use crate::error::{f64_of, Error};
use crate::scalar::Real;

use super::common::{inside, positive, representable};
use super::{Knots, Profile, ProfileSample};

/// A profile stretched (or compressed) in time to a new period T′, keeping its shape:
/// s_T′(t) = s(t·T0/T′), where T0 is the inner profile's duration.
///
/// With k = T0/T′, every rate scales by k, every acceleration by k² and the jerk by k³; this is
/// what makes the shortest admissible period a closed form ([`shortest_period`]).
///
/// [`shortest_period`]: crate::profile::shortest_period
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "ScaledParams<T, P>",
        into = "ScaledParams<T, P>",
        bound(
            serialize = "T: Real + serde::Serialize, P: Profile<T> + Clone + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>, P: Profile<T> + serde::Deserialize<'de>"
        )
    )
)]
pub struct Scaled<T, P> {
    inner: P,
    period: T,
    /// k = T0/T′.
    rate: T,
}

/// The serialised form of a [`Scaled`]: the inner profile and the new period, rebuilt through
/// [`Scaled::new`].
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct ScaledParams<T, P> {
    profile: P,
    period: T,
}

#[cfg(feature = "serde")]
impl<T: Real, P: Profile<T>> From<Scaled<T, P>> for ScaledParams<T, P> {
    fn from(s: Scaled<T, P>) -> Self {
        ScaledParams {
            profile: s.inner,
            period: s.period,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real, P: Profile<T>> TryFrom<ScaledParams<T, P>> for Scaled<T, P> {
    type Error = Error;
    fn try_from(p: ScaledParams<T, P>) -> Result<Self, Error> {
        Scaled::new(p.profile, p.period)
    }
}

impl<T: Real, P: Profile<T>> Scaled<T, P> {
    /// `inner` stretched to last `period` (s). [`Profile::scaled_to`] is the same.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `period` is not finite and positive, or when the ratio
    /// of the periods overflows the scalar type.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{PaperSCurve, Profile, Scaled};
    /// let paper = PaperSCurve::new(8.0, 0.3)?;
    /// let slow = Scaled::new(paper, 2.0 * paper.duration())?;
    /// assert_relative_eq!(slow.duration(), 2.0 * paper.duration());
    /// assert_relative_eq!(slow.peak_velocity(), paper.peak_velocity() / 2.0, epsilon = 1e-12);
    /// assert_relative_eq!(slow.peak_acceleration(), paper.peak_acceleration() / 4.0, epsilon = 1e-12);
    /// assert_relative_eq!(slow.peak_jerk(), paper.peak_jerk() / 8.0, epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(inner: P, period: T) -> Result<Self, Error> {
        let period = positive("period T", period)?;
        let rate = inner.duration() / period;
        // The scaled peaks must be representable too: k times the peak rate, k squared times the
        // peak acceleration, k cubed times the peak jerk (an inner peak that is already
        // infinite, a deliberate step, stays so). Found by fuzzing: A = 1.7e-306 scaled to
        // 4.5 s gave an infinite jerk sample.
        if !(rate.is_finite()
            && rate > T::zero()
            && representable(inner.peak_velocity(), rate, 1)
            && representable(inner.peak_acceleration(), rate, 2)
            && representable(inner.peak_jerk(), rate, 3))
        {
            return Err(Error::InvalidParameter {
                name: "period T",
                reason: "too far from the profile's own duration for the scalar type",
                value: f64_of(period),
            });
        }
        Ok(Scaled {
            inner,
            period,
            rate,
        })
    }

    /// The same inner profile stretched to another period (not a scaling of a scaling).
    ///
    /// # Errors
    /// As [`Scaled::new`].
    pub fn with_period(self, period: T) -> Result<Self, Error> {
        Scaled::new(self.inner, period)
    }

    /// The unscaled profile.
    pub fn inner(&self) -> &P {
        &self.inner
    }

    /// The unscaled profile, by value.
    pub fn into_inner(self) -> P {
        self.inner
    }

    /// k = T0/T′: the factor on rates (k² on accelerations, k³ on jerk).
    pub fn rate_factor(&self) -> T {
        self.rate
    }
}

impl<T: Real, P: Profile<T>> Profile<T> for Scaled<T, P> {
    fn duration(&self) -> T {
        self.period
    }

    fn sample(&self, t: T) -> ProfileSample<T> {
        let t = match inside(t, self.period) {
            Ok(t) => t,
            Err(end) => return end,
        };
        let k = self.rate;
        let s = self.inner.sample(t * k);
        ProfileSample {
            position: s.position,
            velocity: s.velocity * k,
            acceleration: s.acceleration * k * k,
            jerk: s.jerk * k * k * k,
        }
    }

    fn peak_velocity(&self) -> T {
        self.inner.peak_velocity() * self.rate
    }

    fn peak_acceleration(&self) -> T {
        self.inner.peak_acceleration() * self.rate * self.rate
    }

    fn peak_jerk(&self) -> T {
        self.inner.peak_jerk() * self.rate * self.rate * self.rate
    }

    fn peak_jerk_between_knots(&self) -> T {
        self.inner.peak_jerk_between_knots() * self.rate * self.rate * self.rate
    }

    /// The inner knots times T′/T0 (the last one exactly T′; knots that rounding merges count
    /// once).
    fn knots(&self) -> Knots<T> {
        let inner = self.inner.knots();
        let src = inner.as_slice();
        let mut out = [T::zero(); 8];
        let mut n = 0;
        for (i, &t) in src.iter().enumerate() {
            // The last knot is exactly T′; none passes it.
            let t = if i + 1 == src.len() {
                self.period
            } else {
                (t / self.rate).min(self.period)
            };
            if n == 0 || t > out[n - 1] {
                out[n] = t;
                n += 1;
            }
        }
        Knots::from_slice(&out[..n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::common::rest;
    use crate::profile::{JerkLimited, JerkLimits, Quintic};
    use approx::assert_relative_eq;

    #[test]
    fn rates_scale_by_powers_of_k() {
        let q = Quintic::new(1.0f64).unwrap();
        let s = Scaled::new(q, 4.0).unwrap();
        assert_relative_eq!(s.rate_factor(), 0.25);
        let a = s.sample(1.3);
        let b = q.sample(1.3 * 0.25);
        assert_eq!(a.position, b.position);
        assert_relative_eq!(a.velocity, b.velocity / 4.0);
        assert_relative_eq!(a.acceleration, b.acceleration / 16.0);
        assert_relative_eq!(a.jerk, b.jerk / 64.0);
        // A scaled quintic is the quintic of the new period.
        let q4 = Quintic::new(4.0).unwrap();
        assert_relative_eq!(a.velocity, q4.sample(1.3).velocity, epsilon = 1e-15);
    }

    #[test]
    fn scaled_jerk_limited_is_jerk_limited_with_scaled_limits() {
        // The time-optimal profile under (v·k, a·k², j·k³) is the original run k times faster.
        let lim = JerkLimits::new(1.0f64, 2.0, 10.0).unwrap();
        let p = JerkLimited::new(3.0, lim).unwrap();
        let k = 0.5;
        let s = p.scaled_to(p.duration() / k).unwrap();
        let slow = JerkLimits::new(k, 2.0 * k * k, 10.0 * k * k * k).unwrap();
        let q = JerkLimited::new(3.0, slow).unwrap();
        assert_relative_eq!(s.duration(), q.duration(), epsilon = 1e-12);
        for i in 0..=50 {
            let t = s.duration() * i as f64 / 50.0;
            assert_relative_eq!(s.sample(t).position, q.sample(t).position, epsilon = 1e-12);
            assert_relative_eq!(s.sample(t).velocity, q.sample(t).velocity, epsilon = 1e-12);
        }
        let k = s.knots();
        assert_eq!(k.as_slice().len(), 8);
        assert_eq!(*k.as_slice().last().unwrap(), s.duration());
    }

    #[test]
    fn bad_period_is_a_typed_error() {
        let q = Quintic::new(1.0f64).unwrap();
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Scaled::new(q, bad),
                Err(Error::InvalidParameter { .. })
            ));
        }
        assert!(Scaled::new(q, 1e-320).is_err());
        let s = Scaled::new(q, 2.0).unwrap();
        assert_eq!(s.sample(f64::NAN), rest(0.0));
        assert_eq!(s.with_period(3.0).unwrap().duration(), 3.0);
    }
}
