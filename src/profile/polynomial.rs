//! Polynomial rest-to-rest profiles: the quintic of Eq. 25-26 ([model: follower leg](crate::model#follower-leg)) and the septic.

use crate::error::Error;
use crate::scalar::{c, Real};

#[cfg(feature = "serde")]
use super::common::PeriodParams;
use super::common::{inside, period_serde, with_period};
use super::{Knots, Profile, ProfileSample};

/// `poly(x)` for x ≤ 1/2 and `1 − poly(1 − x)` above: both polynomials satisfy
/// s(τ) + s(1 − τ) = 1, and the mirrored form avoids the cancellation of large coefficients
/// near τ = 1 (which costs several ulps in `f32`).
#[inline]
fn odd_about_half<T: Real>(x: T, poly: impl Fn(T) -> T) -> T {
    if x <= c(0.5) {
        poly(x)
    } else {
        T::one() - poly(T::one() - x)
    }
}

/// The quintic s = 10τ³ − 15τ⁴ + 6τ⁵ with τ = t/T (Eq. 25-26, [model: follower leg](crate::model#follower-leg)).
///
/// It is the fifth-order polynomial of Eq. 25 with s, s' and s'' zero at t = 0 and 1, 0, 0 at
/// T. Eq. 26 as printed drops the powers of t (it reads `10·Δ/T³ + ...` with no `t³`); this is
/// the intended form. s' and s'' are continuous and zero at both ends (Eq. 10), but the jerk
/// jumps from 0 to 60/T³ at the ends.
///
/// Peaks: s' = 15/(8T) at τ = 1/2, |s''| = 10/(√3·T²) at τ = (3 ∓ √3)/6, |s'''| = 60/T³ at
/// the ends.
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
pub struct Quintic<T> {
    period: T,
}
period_serde!(Quintic);

impl<T: Real> Quintic<T> {
    /// The quintic of period `period` (s).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `period` is not finite and positive, or so short that
    /// the jerk 1/T³ overflows the scalar type.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{Profile, Quintic};
    /// let p = Quintic::new(2.0)?;
    /// assert_relative_eq!(p.sample(1.0).position, 0.5);
    /// assert_relative_eq!(p.peak_velocity(), 15.0 / 16.0);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(period: T) -> Result<Self, Error> {
        with_period(
            period,
            |period| Quintic { period },
            Self::peak_jerk,
            "too small for the scalar type (the jerk overflows)",
        )
    }

    /// The period T (s).
    pub fn period(&self) -> T {
        self.period
    }
}

impl<T: Real> Profile<T> for Quintic<T> {
    fn duration(&self) -> T {
        self.period
    }

    /// Eq. 26 with its powers of t restored: s = 10τ³ − 15τ⁴ + 6τ⁵.
    fn sample(&self, t: T) -> ProfileSample<T> {
        let t = match inside(t, self.period) {
            Ok(t) => t,
            Err(end) => return end,
        };
        let tt = self.period;
        let x = t / tt;
        let y = T::one() - x;
        let k = |v: f64| c::<T>(v);
        ProfileSample {
            position: odd_about_half(x, |x| {
                // 10τ³ − 15τ⁴ + 6τ⁵ = τ³·(10 − 15τ + 6τ²)
                x * x * x * (k(10.0) + x * (k(-15.0) + k(6.0) * x))
            }),
            velocity: k(30.0) * x * x * y * y / tt,
            acceleration: k(60.0) * x * y * (y - x) / (tt * tt),
            jerk: k(60.0) * (T::one() - k(6.0) * x * y) / (tt * tt * tt),
        }
    }

    /// 15/(8T).
    fn peak_velocity(&self) -> T {
        c::<T>(15.0 / 8.0) / self.period
    }

    /// 10/(√3·T²).
    fn peak_acceleration(&self) -> T {
        (c::<T>(10.0) / c::<T>(3.0).sqrt()) / (self.period * self.period)
    }

    /// 60/T³, at the ends.
    fn peak_jerk(&self) -> T {
        c::<T>(60.0) / (self.period * self.period * self.period)
    }

    fn knots(&self) -> Knots<T> {
        Knots::from_slice(&[T::zero(), self.period])
    }
}

/// The septic s = 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷ with τ = t/T: rest-to-rest with zero velocity,
/// acceleration **and jerk** at both ends.
///
/// Peaks: s' = 35/(16T) at τ = 1/2, |s''| = 84/(5√5·T²) at τ = (5 ∓ √5)/10,
/// |s'''| = 105/(2T³) at τ = 1/2.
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
pub struct Septic<T> {
    period: T,
}
period_serde!(Septic);

impl<T: Real> Septic<T> {
    /// The septic of period `period` (s).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `period` is not finite and positive, or so short that
    /// the jerk 1/T³ overflows the scalar type.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{Profile, Septic};
    /// let p = Septic::new(2.0)?;
    /// assert_relative_eq!(p.sample(1.0).position, 0.5);
    /// // Unlike the quintic, the jerk starts at zero.
    /// assert_eq!(p.sample(0.0).jerk, 0.0);
    /// assert_relative_eq!(p.peak_jerk(), 52.5 / 8.0);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(period: T) -> Result<Self, Error> {
        with_period(
            period,
            |period| Septic { period },
            Self::peak_jerk,
            "too small for the scalar type (the jerk overflows)",
        )
    }

    /// The period T (s).
    pub fn period(&self) -> T {
        self.period
    }
}

impl<T: Real> Profile<T> for Septic<T> {
    fn duration(&self) -> T {
        self.period
    }

    fn sample(&self, t: T) -> ProfileSample<T> {
        let t = match inside(t, self.period) {
            Ok(t) => t,
            Err(end) => return end,
        };
        let tt = self.period;
        let x = t / tt;
        let y = T::one() - x;
        let k = |v: f64| c::<T>(v);
        let u = x * y;
        ProfileSample {
            position: odd_about_half(x, |x| {
                // τ⁴·(35 − 84τ + 70τ² − 20τ³)
                x * x * x * x * (k(35.0) + x * (k(-84.0) + x * (k(70.0) + k(-20.0) * x)))
            }),
            velocity: k(140.0) * u * u * u / tt,
            acceleration: k(420.0) * u * u * (y - x) / (tt * tt),
            jerk: k(840.0) * u * (T::one() - k(5.0) * u) / (tt * tt * tt),
        }
    }

    /// 35/(16T).
    fn peak_velocity(&self) -> T {
        c::<T>(35.0 / 16.0) / self.period
    }

    /// 84/(5√5·T²).
    fn peak_acceleration(&self) -> T {
        (c::<T>(84.0) / (c::<T>(5.0) * c::<T>(5.0).sqrt())) / (self.period * self.period)
    }

    /// 105/(2T³), at τ = 1/2.
    fn peak_jerk(&self) -> T {
        c::<T>(52.5) / (self.period * self.period * self.period)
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

    /// Central differences of position, velocity and acceleration match the next derivative.
    fn check_derivatives<P: Profile<f64>>(p: &P) {
        let tt = p.duration();
        let h = 1e-5 * tt;
        for i in 1..100 {
            let t = tt * i as f64 / 100.0;
            let (m, s, q) = (p.sample(t - h), p.sample(t), p.sample(t + h));
            let scale = |x: f64| x.abs().max(1.0);
            assert_relative_eq!(
                (q.position - m.position) / (2.0 * h),
                s.velocity,
                epsilon = 1e-6 * scale(s.velocity)
            );
            assert_relative_eq!(
                (q.velocity - m.velocity) / (2.0 * h),
                s.acceleration,
                epsilon = 1e-6 * scale(s.acceleration)
            );
            assert_relative_eq!(
                (q.acceleration - m.acceleration) / (2.0 * h),
                s.jerk,
                epsilon = 1e-5 * scale(s.jerk)
            );
        }
    }

    /// The dense-sampled peaks equal the closed forms.
    fn check_peaks<P: Profile<f64>>(p: &P) {
        let n = 20_000;
        let (mut v, mut a, mut j) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..n {
            let s = p.sample(p.duration() * i as f64 / n as f64);
            v = v.max(s.velocity.abs());
            a = a.max(s.acceleration.abs());
            j = j.max(s.jerk.abs());
        }
        assert_relative_eq!(v, p.peak_velocity(), max_relative = 1e-6);
        assert_relative_eq!(a, p.peak_acceleration(), max_relative = 1e-6);
        assert_relative_eq!(j, p.peak_jerk(), max_relative = 1e-6);
    }

    #[test]
    fn quintic_is_eq26_with_powers_restored() {
        let p = Quintic::new(1.7f64).unwrap();
        for i in 0..=10 {
            let t = 1.7 * i as f64 / 10.0;
            let x = t / 1.7;
            let s = 10.0 * x.powi(3) - 15.0 * x.powi(4) + 6.0 * x.powi(5);
            assert_relative_eq!(p.sample(t).position, s, epsilon = 1e-13);
        }
        check_derivatives(&p);
        check_peaks(&p);
    }

    #[test]
    fn septic_matches_its_polynomial() {
        let p = Septic::new(0.8f64).unwrap();
        for i in 0..=10 {
            let t = 0.8 * i as f64 / 10.0;
            let x = t / 0.8;
            let s = 35.0 * x.powi(4) - 84.0 * x.powi(5) + 70.0 * x.powi(6) - 20.0 * x.powi(7);
            assert_relative_eq!(p.sample(t).position, s, epsilon = 1e-13);
        }
        check_derivatives(&p);
        check_peaks(&p);
        // Zero jerk at both ends.
        assert_eq!(p.sample(0.0).jerk, 0.0);
        assert_relative_eq!(p.sample(1e-9).jerk, 0.0, epsilon = 1e-4);
        assert_relative_eq!(p.sample(0.8 - 1e-9).jerk, 0.0, epsilon = 1e-4);
    }

    #[test]
    fn bad_periods_are_typed_errors() {
        for bad in [0.0f32, -1.0, f32::NAN, f32::INFINITY] {
            assert!(matches!(
                Quintic::new(bad),
                Err(Error::InvalidParameter { .. })
            ));
            assert!(matches!(
                Septic::new(bad),
                Err(Error::InvalidParameter { .. })
            ));
        }
        assert_eq!(Quintic::new(1.0).unwrap().sample(f64::NAN), rest(0.0));
        assert_eq!(Septic::new(1.0).unwrap().sample(f64::NAN), rest(0.0));
    }
}
