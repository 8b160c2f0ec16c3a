//! The paper's "uniform speed" baselines (its ref. \[29\], [model: profiles](crate::model#profiles)): a trapezoidal velocity
//! profile and a linear one. Both break Eq. 10 on purpose.

use crate::error::{f64_of, Error};
use crate::scalar::{c, Real};

#[cfg(feature = "serde")]
use super::common::PeriodParams;
use super::common::{infinity, inside, period_serde, positive, with_period};
use super::{Knots, Profile, ProfileSample};

/// A trapezoidal velocity profile: constant acceleration for `f·T`, cruise, constant
/// deceleration for `f·T`.
///
/// **Parameters:** the period T (s) and the acceleration-phase fraction f ∈ (0, 1/2]
/// (f = 1/2 is the triangular profile without cruise). Then the cruise speed is
/// v = 1/((1 − f)·T) and the acceleration is a = v/(f·T) = 1/(f·(1 − f)·T²).
///
/// This is one of the paper's "uniform speed" baselines (its ref. \[29\], [model: profiles](crate::model#profiles)), kept for
/// comparison. It **breaks Eq. 10 on purpose**: s'' jumps from 0 to a at t = 0, from a to 0
/// (or to −a) at the end of the acceleration inside, and back to 0 at T, so s'' is not
/// continuous and not zero at the ends, and its [`peak_jerk`](Profile::peak_jerk) is infinite.
/// [`Profile::sample`] reports zero jerk inside every segment.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "TrapezoidalParams<T>",
        into = "TrapezoidalParams<T>",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct Trapezoidal<T> {
    period: T,
    acceleration_fraction: T,
}

/// The serialised form of a [`Trapezoidal`], rebuilt through [`Trapezoidal::new`].
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct TrapezoidalParams<T> {
    period: T,
    acceleration_fraction: T,
}

#[cfg(feature = "serde")]
impl<T: Real> From<Trapezoidal<T>> for TrapezoidalParams<T> {
    fn from(p: Trapezoidal<T>) -> Self {
        TrapezoidalParams {
            period: p.period,
            acceleration_fraction: p.acceleration_fraction,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real> TryFrom<TrapezoidalParams<T>> for Trapezoidal<T> {
    type Error = Error;
    fn try_from(p: TrapezoidalParams<T>) -> Result<Self, Error> {
        Trapezoidal::new(p.period, p.acceleration_fraction)
    }
}

impl<T: Real> Trapezoidal<T> {
    /// The trapezoidal profile of period `period` (s) whose acceleration and deceleration
    /// phases each last `acceleration_fraction·period`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `period` is not finite and positive or
    /// `acceleration_fraction` is not in (0, 1/2].
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{Profile, Trapezoidal};
    /// let p = Trapezoidal::new(2.0_f64, 0.25)?;
    /// // v = 1/((1 − f)·T) and a = 1/(f·(1 − f)·T²).
    /// assert_relative_eq!(p.peak_velocity(), 1.0 / 1.5, epsilon = 1e-12);
    /// assert_relative_eq!(p.acceleration(), 1.0 / (0.25 * 0.75 * 4.0), epsilon = 1e-12);
    /// assert!(p.peak_jerk().is_infinite());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(period: T, acceleration_fraction: T) -> Result<Self, Error> {
        let period = positive("period T", period)?;
        let f = positive("acceleration fraction", acceleration_fraction)?;
        if f > c(0.5) {
            return Err(Error::InvalidParameter {
                name: "acceleration fraction",
                reason: "must be at most 1/2 (the two ramps fill the period)",
                value: f64_of(f),
            });
        }
        let p = Trapezoidal {
            period,
            acceleration_fraction: f,
        };
        if !p.acceleration().is_finite() {
            return Err(Error::InvalidParameter {
                name: "period T",
                reason: "too small for the scalar type (the acceleration overflows)",
                value: f64_of(period),
            });
        }
        Ok(p)
    }

    /// The period T (s).
    pub fn period(&self) -> T {
        self.period
    }

    /// The acceleration-phase fraction f, in (0, 1/2].
    pub fn acceleration_fraction(&self) -> T {
        self.acceleration_fraction
    }

    /// The duration of each constant-acceleration inside, f·T (s).
    pub fn acceleration_time(&self) -> T {
        self.acceleration_fraction * self.period
    }

    /// The cruise speed v = 1/((1 − f)·T) (1/s).
    pub fn cruise_velocity(&self) -> T {
        T::one() / ((T::one() - self.acceleration_fraction) * self.period)
    }

    /// The constant acceleration a = 1/(f·(1 − f)·T²) (1/s²): the size of the jump in s'' at
    /// t = 0 and at T.
    pub fn acceleration(&self) -> T {
        self.cruise_velocity() / self.acceleration_time()
    }
}

impl<T: Real> Profile<T> for Trapezoidal<T> {
    fn duration(&self) -> T {
        self.period
    }

    /// At a knot, the segment that starts there: s''(0) = a, s''(T) = 0 (rest).
    fn sample(&self, t: T) -> ProfileSample<T> {
        let t = match inside(t, self.period) {
            Ok(t) => t,
            Err(end) => return end,
        };
        let ta = self.acceleration_time();
        let v = self.cruise_velocity();
        let a = self.acceleration();
        let half = c::<T>(0.5);
        let (position, velocity, acceleration) = if t < ta {
            (half * a * t * t, a * t, a)
        } else if t < self.period - ta {
            (half * v * ta + v * (t - ta), v, T::zero())
        } else {
            let u = self.period - t;
            (T::one() - half * a * u * u, a * u, -a)
        };
        ProfileSample {
            position,
            velocity,
            acceleration,
            jerk: T::zero(),
        }
    }

    fn peak_velocity(&self) -> T {
        self.cruise_velocity()
    }

    fn peak_acceleration(&self) -> T {
        self.acceleration()
    }

    /// Infinite: s'' jumps.
    fn peak_jerk(&self) -> T {
        infinity()
    }

    /// Zero: s'' is constant on every segment; it jumps only at the knots.
    fn peak_jerk_between_knots(&self) -> T {
        T::zero()
    }

    fn knots(&self) -> Knots<T> {
        let ta = self.acceleration_time();
        let tt = self.period;
        if tt - ta > ta {
            Knots::from_slice(&[T::zero(), ta, tt - ta, tt])
        } else {
            Knots::from_slice(&[T::zero(), ta, tt])
        }
    }
}

/// The linear profile s = t/T: uniform speed 1/T from start to end.
///
/// **Parameter:** the period T (s).
///
/// This is one of the paper's "uniform speed" baselines (its ref. \[29\], [model: profiles](crate::model#profiles)), kept for
/// comparison. It **breaks Eq. 10 on purpose**: s' steps from 0 to 1/T at t = 0 and back to 0
/// at T, so s' is neither zero at the ends nor continuous, and its
/// [`peak_acceleration`](Profile::peak_acceleration) and [`peak_jerk`](Profile::peak_jerk) are
/// infinite. [`Profile::sample`] reports zero acceleration and jerk inside the motion.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "PeriodParams<T>",
        into = "PeriodParams<T>",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct Linear<T> {
    period: T,
}

period_serde!(Linear);

impl<T: Real> Linear<T> {
    /// The linear profile of period `period` (s).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `period` is not finite and positive, or so short that
    /// 1/T overflows.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{Linear, Profile};
    /// let p = Linear::new(2.0_f64)?;
    /// assert_relative_eq!(p.sample(0.5).position, 0.25);
    /// assert_relative_eq!(p.sample(0.5).velocity, 0.5);
    /// assert!(p.peak_acceleration().is_infinite());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(period: T) -> Result<Self, Error> {
        with_period(
            period,
            |period| Linear { period },
            Self::peak_velocity,
            "too small for the scalar type (the velocity overflows)",
        )
    }

    /// The period T (s).
    pub fn period(&self) -> T {
        self.period
    }
}

impl<T: Real> Profile<T> for Linear<T> {
    fn duration(&self) -> T {
        self.period
    }

    /// At a knot, the segment that starts there: s'(0) = 1/T, s'(T) = 0 (rest).
    fn sample(&self, t: T) -> ProfileSample<T> {
        match inside(t, self.period) {
            Err(end) => end,
            Ok(t) => ProfileSample {
                position: t / self.period,
                velocity: T::one() / self.period,
                acceleration: T::zero(),
                jerk: T::zero(),
            },
        }
    }

    fn peak_velocity(&self) -> T {
        T::one() / self.period
    }

    /// Infinite: s' jumps.
    fn peak_acceleration(&self) -> T {
        infinity()
    }

    /// Infinite: s' jumps.
    fn peak_jerk(&self) -> T {
        infinity()
    }

    /// Zero: between its two knots (its ends) s' is constant.
    fn peak_jerk_between_knots(&self) -> T {
        T::zero()
    }

    fn knots(&self) -> Knots<T> {
        Knots::from_slice(&[T::zero(), self.period])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::common::rest;
    use approx::assert_relative_eq;

    #[test]
    fn trapezoid_acceleration_jumps_by_what_its_parameters_imply() {
        for (tt, f) in [(2.0f64, 0.25), (1.0, 0.5), (3.0, 0.1)] {
            let p = Trapezoidal::new(tt, f).unwrap();
            let a = 1.0 / (f * (1.0 - f) * tt * tt);
            let eps = 1e-9 * tt;
            let ta = f * tt;
            // At t = 0: from rest (0) to a.
            assert_eq!(p.sample(-eps).acceleration, 0.0);
            assert_relative_eq!(p.sample(eps).acceleration, a, epsilon = 1e-12);
            // At the end of the ramp: from a to 0 (cruise) or to −a (triangle).
            let after = if f < 0.5 { 0.0 } else { -a };
            assert_relative_eq!(p.sample(ta - eps).acceleration, a, epsilon = 1e-12);
            assert_relative_eq!(p.sample(ta + eps).acceleration, after, epsilon = 1e-12);
            // At T: from −a to rest.
            assert_relative_eq!(p.sample(tt - eps).acceleration, -a, epsilon = 1e-12);
            assert_eq!(p.sample(tt).acceleration, 0.0);
            // Velocity is continuous, position ends at 1.
            assert_relative_eq!(
                p.sample(ta - eps).velocity,
                p.sample(ta + eps).velocity,
                epsilon = 1e-6
            );
            assert_relative_eq!(p.sample(tt - eps).position, 1.0, epsilon = 1e-9);
            assert_relative_eq!(p.sample(tt * 0.5).position, 0.5, epsilon = 1e-12);
            assert!(p.peak_jerk().is_infinite());
        }
    }

    #[test]
    fn linear_has_velocity_steps_at_the_ends() {
        let p = Linear::new(4.0f32).unwrap();
        assert_eq!(p.sample(-1e-6).velocity, 0.0);
        assert_eq!(p.sample(1e-6).velocity, 0.25);
        assert_eq!(p.sample(4.0 - 1e-5).velocity, 0.25);
        assert_eq!(p.sample(4.0).velocity, 0.0);
        assert_eq!(p.sample(2.0).position, 0.5);
        assert!(p.peak_acceleration().is_infinite() && p.peak_jerk().is_infinite());
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Linear::new(bad),
                Err(Error::InvalidParameter { .. })
            ));
            assert!(matches!(
                Trapezoidal::new(bad, 0.25),
                Err(Error::InvalidParameter { .. })
            ));
            assert!(matches!(
                Trapezoidal::new(1.0, bad),
                Err(Error::InvalidParameter { .. })
            ));
        }
        assert!(Trapezoidal::new(1.0, 0.6).is_err());
        let p = Trapezoidal::new(1.0, 0.2).unwrap();
        assert_eq!(p.sample(f64::NAN), rest(0.0));
        assert_eq!(Linear::new(1.0).unwrap().sample(f64::NAN), rest(0.0));
    }
}
