//! One enum over every profile, so a planner can hold "the profile choice" without generics.

use crate::error::Error;
use crate::scalar::Real;

use crate::scalar::c;

use super::{
    JerkLimited, JerkLimits, Knots, Linear, PaperSCurve, Profile, ProfileSample, Quintic, Septic,
    Trapezoidal,
};

/// Any of the crate's six profiles; it implements [`Profile`] by dispatch. It is the profile
/// choice of a [`PlannerConfig`](crate::PlannerConfig).
///
/// Build it with the named constructors ([`AnyProfile::paper`], [`AnyProfile::jerk_limited`],
/// [`AnyProfile::trapezoidal`], ...), with `From` (`AnyProfile::from(PaperSCurve::new(8.0,
/// 0.3)?)`) or `.into()`. Stretch it to another period with [`Profile::scaled_to`], which gives
/// a [`Scaled`](crate::Scaled)`<T, AnyProfile<T>>`. With the `serde` feature it serialises as an
/// externally tagged enum of each profile's parameters, and deserialising validates them through
/// the profile's constructor.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        rename_all = "snake_case",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
#[non_exhaustive]
pub enum AnyProfile<T> {
    /// The paper's five-segment S-curve (Eq. 13-16).
    PaperSCurve(PaperSCurve<T>),
    /// The time-optimal seven-segment jerk-limited profile.
    JerkLimited(JerkLimited<T>),
    /// The trapezoidal-velocity baseline (breaks Eq. 10 on purpose).
    Trapezoidal(Trapezoidal<T>),
    /// The linear baseline (breaks Eq. 10 on purpose).
    Linear(Linear<T>),
    /// The quintic 10τ³ − 15τ⁴ + 6τ⁵ (Eq. 25-26).
    Quintic(Quintic<T>),
    /// The septic 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷.
    Septic(Septic<T>),
}

/// Evaluates `$e` with `$p` bound to the profile inside whichever variant `$self` is.
macro_rules! dispatch {
    ($self:expr, $p:ident => $e:expr) => {
        match $self {
            AnyProfile::PaperSCurve($p) => $e,
            AnyProfile::JerkLimited($p) => $e,
            AnyProfile::Trapezoidal($p) => $e,
            AnyProfile::Linear($p) => $e,
            AnyProfile::Quintic($p) => $e,
            AnyProfile::Septic($p) => $e,
        }
    };
}

macro_rules! from_impls {
    ($($plain:ident),* $(,)?) => {
        $(
            impl<T: Real> From<$plain<T>> for AnyProfile<T> {
                fn from(p: $plain<T>) -> Self {
                    AnyProfile::$plain(p)
                }
            }
        )*
    };
}

from_impls!(
    PaperSCurve,
    JerkLimited,
    Trapezoidal,
    Linear,
    Quintic,
    Septic
);

impl<T: Real> AnyProfile<T> {
    /// The paper's Section 5 S-curve: A = 8 s⁻³, T_a = 0.3 s (T = 1.98889 s); see
    /// [`PaperSCurve::paper`].
    ///
    /// # Example
    /// ```
    /// use hexapose::{AnyProfile, Profile};
    /// let p = AnyProfile::<f64>::paper();
    /// hexapose::approx::assert_relative_eq!(p.duration(), 1.988888888888889, epsilon = 1e-12);
    /// assert_eq!(p.name(), "smooth");
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn paper() -> Self {
        AnyProfile::PaperSCurve(PaperSCurve::paper())
    }

    /// The time-optimal seven-segment profile of unit displacement whose limits on s are
    /// ṡ ≤ `max_velocity` (1/s), s̈ ≤ `max_acceleration` (1/s²), s⃛ ≤ `max_jerk` (1/s³).
    ///
    /// # Errors
    /// As [`JerkLimits::new`] and [`JerkLimited::new`].
    ///
    /// # Example
    /// ```
    /// use hexapose::{AnyProfile, Profile};
    /// let p = AnyProfile::<f64>::jerk_limited(1.0, 4.0, 20.0)?;
    /// assert!((p.duration() - 1.45).abs() < 0.01);
    /// assert!(AnyProfile::<f64>::jerk_limited(1.0, -4.0, 20.0).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn jerk_limited(max_velocity: T, max_acceleration: T, max_jerk: T) -> Result<Self, Error> {
        let limits = JerkLimits::new(max_velocity, max_acceleration, max_jerk)?;
        Ok(JerkLimited::new(T::one(), limits)?.into())
    }

    /// The trapezoidal-velocity baseline of `period` (s) with a quarter of the period
    /// accelerating at each end ([`Trapezoidal::new`] takes any fraction).
    ///
    /// # Errors
    /// As [`Trapezoidal::new`].
    pub fn trapezoidal(period: T) -> Result<Self, Error> {
        Ok(Trapezoidal::new(period, c(0.25))?.into())
    }

    /// The linear baseline of `period` (s): constant ṡ = 1/T, a velocity step at each end.
    ///
    /// # Errors
    /// As [`Linear::new`].
    pub fn linear(period: T) -> Result<Self, Error> {
        Ok(Linear::new(period)?.into())
    }

    /// The minimum-jerk quintic of `period` (s).
    ///
    /// # Errors
    /// As [`Quintic::new`].
    pub fn quintic(period: T) -> Result<Self, Error> {
        Ok(Quintic::new(period)?.into())
    }

    /// The septic of `period` (s), with zero jerk at both ends too.
    ///
    /// # Errors
    /// As [`Septic::new`].
    pub fn septic(period: T) -> Result<Self, Error> {
        Ok(Septic::new(period)?.into())
    }

    /// A short name: `smooth` (the paper's S-curve, the paper's own word), `jerk-limited`,
    /// `trapezoidal`, `linear`, `quintic` or `septic`.
    pub const fn name(&self) -> &'static str {
        match self {
            AnyProfile::PaperSCurve(_) => "smooth",
            AnyProfile::JerkLimited(_) => "jerk-limited",
            AnyProfile::Trapezoidal(_) => "trapezoidal",
            AnyProfile::Linear(_) => "linear",
            AnyProfile::Quintic(_) => "quintic",
            AnyProfile::Septic(_) => "septic",
        }
    }

    /// `true` when s' and s'' are continuous and zero at both ends (Eq. 10): every profile but
    /// the two baselines.
    pub fn satisfies_eq10(&self) -> bool {
        !matches!(self, AnyProfile::Trapezoidal(_) | AnyProfile::Linear(_))
    }
}

impl<T: Real> Profile<T> for AnyProfile<T> {
    fn duration(&self) -> T {
        dispatch!(self, p => p.duration())
    }

    fn sample(&self, t: T) -> ProfileSample<T> {
        dispatch!(self, p => p.sample(t))
    }

    fn peak_velocity(&self) -> T {
        dispatch!(self, p => p.peak_velocity())
    }

    fn peak_acceleration(&self) -> T {
        dispatch!(self, p => p.peak_acceleration())
    }

    fn peak_jerk(&self) -> T {
        dispatch!(self, p => p.peak_jerk())
    }

    fn peak_jerk_between_knots(&self) -> T {
        dispatch!(self, p => p.peak_jerk_between_knots())
    }

    fn knots(&self) -> Knots<T> {
        dispatch!(self, p => p.knots())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::JerkLimits;

    fn all() -> [AnyProfile<f64>; 6] {
        [
            PaperSCurve::new(8.0, 0.3).unwrap().into(),
            JerkLimited::new(0.4, JerkLimits::new(0.3, 0.5, 2.0).unwrap())
                .unwrap()
                .into(),
            Trapezoidal::new(2.0, 0.2).unwrap().into(),
            Linear::new(2.0).unwrap().into(),
            Quintic::new(2.0).unwrap().into(),
            Septic::new(2.0).unwrap().into(),
        ]
    }

    #[test]
    fn named_constructors_build_their_variant() {
        assert_eq!(
            AnyProfile::<f64>::paper(),
            PaperSCurve::new(8.0, 0.3).unwrap().into()
        );
        let names = [
            AnyProfile::<f64>::paper().name(),
            AnyProfile::<f64>::jerk_limited(1.0, 4.0, 20.0)
                .unwrap()
                .name(),
            AnyProfile::<f64>::trapezoidal(2.0).unwrap().name(),
            AnyProfile::<f64>::linear(2.0).unwrap().name(),
            AnyProfile::<f64>::quintic(2.0).unwrap().name(),
            AnyProfile::<f64>::septic(2.0).unwrap().name(),
        ];
        let expected = [
            "smooth",
            "jerk-limited",
            "trapezoidal",
            "linear",
            "quintic",
            "septic",
        ];
        assert_eq!(names, expected);
        assert_eq!(all().map(|p| p.name()), expected);
        assert_eq!(
            all().map(|p| p.satisfies_eq10()),
            [true, true, false, false, true, true]
        );
        assert_eq!(
            AnyProfile::<f64>::trapezoidal(2.0).unwrap(),
            Trapezoidal::new(2.0, 0.25).unwrap().into()
        );
        assert!(AnyProfile::<f64>::linear(-1.0).is_err());
        assert!(AnyProfile::<f64>::quintic(f64::NAN).is_err());
        assert!(AnyProfile::<f64>::septic(0.0).is_err());
        assert!(AnyProfile::<f64>::trapezoidal(0.0).is_err());
    }

    #[test]
    fn dispatch_matches_the_inner_profile() {
        let p = PaperSCurve::new(8.0, 0.3).unwrap();
        let a = AnyProfile::from(p);
        assert_eq!(a.duration(), p.duration());
        assert_eq!(a.sample(0.7), p.sample(0.7));
        assert_eq!(a.knots(), p.knots());
        for a in all() {
            let s = a.scaled_to(3.0).unwrap();
            assert_eq!(s.duration(), 3.0);
            assert_eq!(s.sample(3.0).position, 1.0);
            assert_eq!(s.inner(), &a);
            let k = a.duration() / 3.0;
            let (x, y) = (a.sample(a.duration() * 0.3), s.sample(0.9));
            assert!((x.velocity * k - y.velocity).abs() < 1e-12);
        }
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_round_trips_and_validates() {
        for a in all() {
            let json = serde_json::to_string(&a).unwrap();
            let back: AnyProfile<f64> = serde_json::from_str(&json).unwrap();
            assert_eq!(back, a, "{json}");
            let s = a.scaled_to(2.5).unwrap();
            let json = serde_json::to_string(&s).unwrap();
            let back: crate::profile::Scaled<f64, AnyProfile<f64>> =
                serde_json::from_str(&json).unwrap();
            assert_eq!(back, s, "{json}");
        }
        let json = r#"{"paper_s_curve":{"jerk":8.0,"jerk_time":0.3}}"#;
        let p: AnyProfile<f64> = serde_json::from_str(json).unwrap();
        assert!((p.duration() - 1.988_888_888_9).abs() < 1e-9);
        // Invalid parameters are refused, not turned into a NaN profile.
        for bad in [
            r#"{"paper_s_curve":{"jerk":8.0,"jerk_time":0.5}}"#,
            r#"{"quintic":{"period":-1.0}}"#,
            r#"{"trapezoidal":{"period":1.0,"acceleration_fraction":0.7}}"#,
            r#"{"jerk_limited":{"displacement":0.0,"limits":{"velocity":1.0,"acceleration":1.0,"jerk":1.0}}}"#,
        ] {
            assert!(
                serde_json::from_str::<AnyProfile<f64>>(bad).is_err(),
                "{bad}"
            );
        }
    }
}
