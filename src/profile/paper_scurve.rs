//! The paper's five-segment S-curve (Eq. 13-16, [model: profiles](crate::model#profiles)).

use crate::error::{f64_of, Error};
use crate::scalar::{c, Real};

use super::common::{inside, positive};
use super::{Knots, Profile, ProfileSample};

/// The paper's five-segment S-curve (Section 3.2, Eq. 13-16), in real time with unit
/// displacement.
///
/// The jerk is `+A, −A, 0, −A, +A` on the segments `[0, T_a]`, `[T_a, 2T_a]`,
/// `[2T_a, T − 2T_a]`, `[T − 2T_a, T − T_a]`, `[T − T_a, T]`: two jerk phases up to the cruise
/// speed, a cruise, and two jerk phases back to rest. There is no constant-acceleration phase.
/// The closed forms ([model: profiles](crate::model#profiles)) are
///
/// - peak s' = A·T_a² (the cruise speed) and peak s'' = A·T_a;
/// - T = 4·T_a + (1 − 2·A·T_a³)/(A·T_a²) (Eq. 13 with L1 = A·T_a³/6, L2 = 5·A·T_a³/6);
/// - valid while 2·A·T_a³ ≤ 1 (at equality the cruise vanishes).
///
/// `s` here is a function of real time t (s), as Eq. 14-16 are written. Eq. 12's `1/T` and
/// `1/T²` factors belong to a normalised τ = t/T and do **not** apply to this s ([model: profiles](crate::model#profiles)): the
/// rates returned by [`Profile::sample`] are already per second.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "PaperSCurveParams<T>",
        into = "PaperSCurveParams<T>",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct PaperSCurve<T> {
    /// Jerk A (1/s³).
    jerk: T,
    /// Jerk-phase time T_a (s).
    jerk_time: T,
    /// Period T (s).
    period: T,
}

/// The serialised form of a [`PaperSCurve`]: its two parameters. Deserialising goes through
/// [`PaperSCurve::new`], so an invalid file is an error, never an invalid profile.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct PaperSCurveParams<T> {
    jerk: T,
    jerk_time: T,
}

#[cfg(feature = "serde")]
impl<T: Real> From<PaperSCurve<T>> for PaperSCurveParams<T> {
    fn from(p: PaperSCurve<T>) -> Self {
        PaperSCurveParams {
            jerk: p.jerk,
            jerk_time: p.jerk_time,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real> TryFrom<PaperSCurveParams<T>> for PaperSCurve<T> {
    type Error = Error;
    fn try_from(p: PaperSCurveParams<T>) -> Result<Self, Error> {
        PaperSCurve::new(p.jerk, p.jerk_time)
    }
}

impl<T: Real> PaperSCurve<T> {
    /// The S-curve with jerk `a` = A (1/s³) and jerk-phase time `t_a` = T_a (s); its period
    /// follows from Eq. 13: T = 4·T_a + (1 − 2·A·T_a³)/(A·T_a²).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `a` or `t_a` is NaN, infinite, zero or negative, or when
    /// 2·A·T_a³ > 1 (the jerk phases alone would overshoot the unit displacement).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{PaperSCurve, Profile};
    /// // The paper's parameters: A = 8 s⁻³, T_a = 0.3 s.
    /// let s = PaperSCurve::new(8.0, 0.3)?;
    /// assert_relative_eq!(s.duration(), 1.988_888_9, epsilon = 1e-6);
    /// assert_relative_eq!(s.peak_velocity(), 8.0 * 0.3 * 0.3, epsilon = 1e-12);
    /// assert_relative_eq!(s.sample(s.duration()).position, 1.0);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(a: T, t_a: T) -> Result<Self, Error> {
        let a = positive("jerk A", a)?;
        let t_a = positive("jerk-phase time T_a", t_a)?;
        let two_l = c::<T>(2.0) * a * t_a * t_a * t_a;
        if two_l > T::one() {
            return Err(Error::InvalidParameter {
                name: "2·A·T_a³",
                reason: "must be at most 1 (the jerk phases alone exceed the unit displacement)",
                value: f64_of(two_l),
            });
        }
        // Eq. 13: T = 4·T_a + (1 − 2·L1 − 2·L2)/(A·T_a²) with L1 + L2 = A·T_a³.
        let period = c::<T>(4.0) * t_a + (T::one() - two_l) / (a * t_a * t_a);
        if !period.is_finite() {
            return Err(Error::InvalidParameter {
                name: "period T",
                reason: "must be finite (A·T_a² underflows)",
                value: f64_of(period),
            });
        }
        Ok(PaperSCurve {
            jerk: a,
            jerk_time: t_a,
            period,
        })
    }

    /// The paper's Section 5 curve: A = 8 s⁻³ and T_a = 0.3 s, so T = 1.98889 s (Eq. 13).
    ///
    /// # Example
    /// ```
    /// use hexapose::{PaperSCurve, Profile};
    /// assert_eq!(PaperSCurve::<f64>::paper(), PaperSCurve::new(8.0, 0.3)?);
    /// hexapose::approx::assert_relative_eq!(PaperSCurve::<f32>::paper().duration(), 1.988_889, epsilon = 1e-5);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn paper() -> Self {
        let (a, t_a): (T, T) = (c(8.0), c(0.3));
        // Valid by construction: 2·A·T_a³ = 0.432 ≤ 1, so no check of `new` can fail here.
        let two_l = c::<T>(2.0) * a * t_a * t_a * t_a;
        PaperSCurve {
            jerk: a,
            jerk_time: t_a,
            period: c::<T>(4.0) * t_a + (T::one() - two_l) / (a * t_a * t_a),
        }
    }

    /// The S-curve of period `period` (s) whose jerk phases each last
    /// `T_a = jerk_fraction·period`, for time scaling: A = 1/(T_a²·(T − 2·T_a)), which is
    /// Eq. 13 solved for A.
    ///
    /// `jerk_fraction` is in (0, 1/4]; at 1/4 there is no cruise. Every such curve is the same
    /// shape stretched in time, so all curves with one `jerk_fraction` are time scalings of each
    /// other (rates scale as 1/T, accelerations as 1/T²).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `period` is not finite and positive, or `jerk_fraction`
    /// is not in (0, 1/4].
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{PaperSCurve, Profile};
    /// let paper = PaperSCurve::new(8.0, 0.3)?;
    /// let same = PaperSCurve::from_period(paper.duration(), 0.3 / paper.duration())?;
    /// assert_relative_eq!(same.jerk(), 8.0, epsilon = 1e-12);
    /// // Twice as slow: half the speed, a quarter of the acceleration.
    /// let slow = PaperSCurve::from_period(2.0 * paper.duration(), paper.jerk_fraction())?;
    /// assert_relative_eq!(slow.peak_velocity(), paper.peak_velocity() / 2.0, epsilon = 1e-12);
    /// assert_relative_eq!(slow.peak_acceleration(), paper.peak_acceleration() / 4.0, epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn from_period(period: T, jerk_fraction: T) -> Result<Self, Error> {
        let period = positive("period T", period)?;
        let f = positive("jerk fraction T_a/T", jerk_fraction)?;
        if f > c(0.25) {
            return Err(Error::InvalidParameter {
                name: "jerk fraction T_a/T",
                reason: "must be at most 1/4 (four jerk phases fill the period)",
                value: f64_of(f),
            });
        }
        let t_a = f * period;
        let a = T::one() / (t_a * t_a * (period - c::<T>(2.0) * t_a));
        if !(a.is_finite() && t_a > T::zero()) {
            return Err(Error::InvalidParameter {
                name: "period T",
                reason: "too small or too large for the scalar type (jerk A overflows)",
                value: f64_of(period),
            });
        }
        Ok(PaperSCurve {
            jerk: a,
            jerk_time: t_a,
            period,
        })
    }

    /// The jerk A (1/s³).
    pub fn jerk(&self) -> T {
        self.jerk
    }

    /// The jerk-phase time T_a (s).
    pub fn jerk_time(&self) -> T {
        self.jerk_time
    }

    /// T_a/T, in (0, 1/4].
    pub fn jerk_fraction(&self) -> T {
        self.jerk_time / self.period
    }

    /// The cruise time T − 4·T_a (s), zero when 2·A·T_a³ = 1.
    pub fn cruise_time(&self) -> T {
        (self.period - c::<T>(4.0) * self.jerk_time).max(T::zero())
    }
}

impl<T: Real> Profile<T> for PaperSCurve<T> {
    fn duration(&self) -> T {
        self.period
    }

    /// Eq. 14 (s''), Eq. 15 (s') and Eq. 16 (s), segment by segment, as printed.
    fn sample(&self, t: T) -> ProfileSample<T> {
        let t = match inside(t, self.period) {
            Ok(t) => t,
            Err(end) => return end,
        };
        let a = self.jerk;
        let ta = self.jerk_time;
        let tt = self.period;
        let two = c::<T>(2.0);
        let half = c::<T>(0.5);
        let sixth = T::one() / c::<T>(6.0);
        let vmax = a * ta * ta; // A·T_a², the cruise speed
        let l = vmax * ta; // A·T_a³
        if t < ta {
            ProfileSample {
                position: sixth * a * t * t * t,
                velocity: half * a * t * t,
                acceleration: a * t,
                jerk: a,
            }
        } else if t < two * ta {
            let u = t - two * ta;
            ProfileSample {
                position: -sixth * a * u * u * u + vmax * t - l,
                velocity: -half * a * u * u + vmax,
                acceleration: -a * u,
                jerk: -a,
            }
        } else if t < tt - two * ta {
            ProfileSample {
                position: vmax * t - l,
                velocity: vmax,
                acceleration: T::zero(),
                jerk: T::zero(),
            }
        } else if t < tt - ta {
            let u = t - (tt - two * ta);
            ProfileSample {
                position: -sixth * a * u * u * u + vmax * t - l,
                velocity: -half * a * u * u + vmax,
                acceleration: -a * u,
                jerk: -a,
            }
        } else {
            let u = t - tt;
            ProfileSample {
                position: sixth * a * u * u * u - two * l + vmax * tt,
                velocity: half * a * u * u,
                acceleration: a * u,
                jerk: a,
            }
        }
    }

    /// A·T_a² ([model: profiles](crate::model#profiles)).
    fn peak_velocity(&self) -> T {
        self.jerk * self.jerk_time * self.jerk_time
    }

    /// A·T_a ([model: profiles](crate::model#profiles)).
    fn peak_acceleration(&self) -> T {
        self.jerk * self.jerk_time
    }

    /// A.
    fn peak_jerk(&self) -> T {
        self.jerk
    }

    /// 0, T_a, 2T_a, T − 2T_a, T − T_a, T (the two middle knots coincide without a cruise).
    fn knots(&self) -> Knots<T> {
        let ta = self.jerk_time;
        let tt = self.period;
        let two = c::<T>(2.0);
        if tt - two * ta > two * ta {
            Knots::from_slice(&[T::zero(), ta, two * ta, tt - two * ta, tt - ta, tt])
        } else {
            Knots::from_slice(&[T::zero(), ta, two * ta, tt - ta, tt])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::common::rest;
    use approx::assert_relative_eq;

    /// The knots are where the jerk changes: six with a cruise between T − 2·T_a and 2·T_a,
    /// five when the jerk phases fill the period (2·A·T_a³ = 1, T = 4·T_a).
    #[test]
    fn the_knots_are_the_jerk_phase_ends() {
        let p = PaperSCurve::new(8.0, 0.3).unwrap();
        let t = p.duration();
        assert!(t > 1.2);
        assert_eq!(p.knots().as_slice(), &[0.0, 0.3, 0.6, t - 0.6, t - 0.3, t]);
        let full = PaperSCurve::new(4.0, 0.5).unwrap();
        assert_eq!(full.duration(), 2.0);
        assert_eq!(full.knots().as_slice(), &[0.0, 0.5, 1.0, 1.5, 2.0]);
    }

    #[test]
    fn paper_period_is_1_98889() {
        let s = PaperSCurve::new(8.0f64, 0.3).unwrap();
        assert_relative_eq!(s.duration(), 1.988_888_888_9, epsilon = 1e-9);
        assert!((s.duration() - 1.98889).abs() < 1e-5);
        let s32 = PaperSCurve::new(8.0f32, 0.3).unwrap();
        assert!((s32.duration() - 1.98889).abs() < 1e-5);
    }

    #[test]
    fn knot_values_match_model_closed_forms() {
        let (a, ta) = (8.0f64, 0.3);
        let s = PaperSCurve::new(a, ta).unwrap();
        let l = a * ta * ta * ta;
        assert_relative_eq!(s.sample(ta).position, l / 6.0, epsilon = 1e-14);
        assert_relative_eq!(s.sample(2.0 * ta).position, l, epsilon = 1e-14);
        assert_relative_eq!(s.sample(ta).acceleration, a * ta, epsilon = 1e-14);
        assert_relative_eq!(s.sample(2.0 * ta).velocity, a * ta * ta, epsilon = 1e-14);
        assert_relative_eq!(s.peak_velocity(), a * ta * ta);
        assert_relative_eq!(s.peak_acceleration(), a * ta);
        // By symmetry: s(T − 2T_a) = 1 − A·T_a³ and s(T − T_a) = 1 − A·T_a³/6.
        let tt = s.duration();
        assert_relative_eq!(s.sample(tt - 2.0 * ta).position, 1.0 - l, epsilon = 1e-14);
        assert_relative_eq!(s.sample(tt - ta).position, 1.0 - l / 6.0, epsilon = 1e-14);
    }

    #[test]
    fn no_cruise_at_the_limit() {
        // 2·A·T_a³ = 1 exactly: A = 1/(2·0.5³) = 4.
        let s = PaperSCurve::new(4.0f64, 0.5).unwrap();
        assert_relative_eq!(s.duration(), 2.0);
        assert_eq!(s.cruise_time(), 0.0);
        assert_eq!(s.knots().as_slice(), &[0.0, 0.5, 1.0, 1.5, 2.0]);
        assert_relative_eq!(s.sample(1.0).position, 0.5, epsilon = 1e-15);
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        for (a, ta) in [
            (f64::NAN, 0.3),
            (8.0, f64::NAN),
            (0.0, 0.3),
            (8.0, 0.0),
            (-8.0, 0.3),
            (8.0, -0.3),
            (f64::INFINITY, 0.3),
            (8.0, 0.5), // 2·8·0.125 = 2 > 1
        ] {
            assert!(
                matches!(PaperSCurve::new(a, ta), Err(Error::InvalidParameter { .. })),
                "{a} {ta}"
            );
        }
        for (tt, f) in [
            (f64::NAN, 0.1),
            (0.0, 0.1),
            (-1.0, 0.1),
            (2.0, 0.0),
            (2.0, 0.26),
            (2.0, f64::NAN),
        ] {
            assert!(matches!(
                PaperSCurve::from_period(tt, f),
                Err(Error::InvalidParameter { .. })
            ));
        }
    }

    #[test]
    fn nan_time_gives_the_start_state() {
        let s = PaperSCurve::new(8.0f64, 0.3).unwrap();
        assert_eq!(s.sample(f64::NAN), rest(0.0));
        assert_eq!(s.sample(-1.0), rest(0.0));
        assert_eq!(s.sample(10.0), rest(1.0));
    }

    #[test]
    fn from_period_round_trips_new() {
        let s = PaperSCurve::new(8.0f64, 0.3).unwrap();
        let p = PaperSCurve::from_period(s.duration(), s.jerk_fraction()).unwrap();
        assert_relative_eq!(p.jerk(), 8.0, epsilon = 1e-12);
        assert_relative_eq!(p.jerk_time(), 0.3, epsilon = 1e-15);
    }
}
