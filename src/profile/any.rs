//! One enum over every profile, so a planner can hold "the profile choice" without generics.

use crate::error::Error;
use crate::scalar::Real;

use super::{
    JerkLimited, Knots, Linear, PaperSCurve, Profile, ProfileSample, Quintic, Scaled, Septic,
    Trapezoidal,
};

/// Any of the crate's profiles, plain or stretched by [`Scaled`]; it implements [`Profile`] by
/// dispatch.
///
/// Build it with `From` (`AnyProfile::from(PaperSCurve::new(8.0, 0.3)?)`) or `.into()`, and
/// restretch it with [`AnyProfile::scaled_to`], which never nests scalings. With the `serde`
/// feature it serialises as an externally tagged enum of each profile's parameters, and
/// deserialising validates them through the profile's constructor.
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
    /// A paper S-curve stretched to another period.
    ScaledPaperSCurve(Scaled<T, PaperSCurve<T>>),
    /// A jerk-limited profile stretched to another period.
    ScaledJerkLimited(Scaled<T, JerkLimited<T>>),
    /// A trapezoidal profile stretched to another period.
    ScaledTrapezoidal(Scaled<T, Trapezoidal<T>>),
    /// A linear profile stretched to another period.
    ScaledLinear(Scaled<T, Linear<T>>),
    /// A quintic stretched to another period.
    ScaledQuintic(Scaled<T, Quintic<T>>),
    /// A septic stretched to another period.
    ScaledSeptic(Scaled<T, Septic<T>>),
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
            AnyProfile::ScaledPaperSCurve($p) => $e,
            AnyProfile::ScaledJerkLimited($p) => $e,
            AnyProfile::ScaledTrapezoidal($p) => $e,
            AnyProfile::ScaledLinear($p) => $e,
            AnyProfile::ScaledQuintic($p) => $e,
            AnyProfile::ScaledSeptic($p) => $e,
        }
    };
}

macro_rules! from_impls {
    ($($plain:ident, $scaled:ident);* $(;)?) => {
        $(
            impl<T: Real> From<$plain<T>> for AnyProfile<T> {
                fn from(p: $plain<T>) -> Self {
                    AnyProfile::$plain(p)
                }
            }
            impl<T: Real> From<Scaled<T, $plain<T>>> for AnyProfile<T> {
                fn from(p: Scaled<T, $plain<T>>) -> Self {
                    AnyProfile::$scaled(p)
                }
            }
        )*
    };
}

from_impls! {
    PaperSCurve, ScaledPaperSCurve;
    JerkLimited, ScaledJerkLimited;
    Trapezoidal, ScaledTrapezoidal;
    Linear, ScaledLinear;
    Quintic, ScaledQuintic;
    Septic, ScaledSeptic;
}

impl<T: Real> AnyProfile<T> {
    /// The same shape stretched to `period` (s). A plain profile becomes its `Scaled*`
    /// variant; a scaled one is rescaled from its unscaled inner profile (no nesting).
    ///
    /// # Errors
    /// As [`Scaled::new`].
    ///
    /// # Example
    /// ```
    /// use approx::assert_relative_eq;
    /// use hexapose::{AnyProfile, PaperSCurve, Profile};
    /// let p: AnyProfile<f64> = PaperSCurve::new(8.0, 0.3)?.into();
    /// let slow = p.scaled_to(4.0)?.scaled_to(6.0)?;
    /// assert!(matches!(slow, AnyProfile::ScaledPaperSCurve(_)));
    /// assert_relative_eq!(slow.duration(), 6.0);
    /// assert_relative_eq!(slow.peak_velocity(), p.peak_velocity() * p.duration() / 6.0, epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn scaled_to(self, period: T) -> Result<Self, Error> {
        Ok(match self {
            AnyProfile::PaperSCurve(p) => Scaled::new(p, period)?.into(),
            AnyProfile::JerkLimited(p) => Scaled::new(p, period)?.into(),
            AnyProfile::Trapezoidal(p) => Scaled::new(p, period)?.into(),
            AnyProfile::Linear(p) => Scaled::new(p, period)?.into(),
            AnyProfile::Quintic(p) => Scaled::new(p, period)?.into(),
            AnyProfile::Septic(p) => Scaled::new(p, period)?.into(),
            AnyProfile::ScaledPaperSCurve(p) => p.with_period(period)?.into(),
            AnyProfile::ScaledJerkLimited(p) => p.with_period(period)?.into(),
            AnyProfile::ScaledTrapezoidal(p) => p.with_period(period)?.into(),
            AnyProfile::ScaledLinear(p) => p.with_period(period)?.into(),
            AnyProfile::ScaledQuintic(p) => p.with_period(period)?.into(),
            AnyProfile::ScaledSeptic(p) => p.with_period(period)?.into(),
        })
    }

    /// `true` when s' and s'' are continuous and zero at both ends (Eq. 10): every profile but
    /// the two baselines.
    pub fn satisfies_eq10(&self) -> bool {
        !matches!(
            self,
            AnyProfile::Trapezoidal(_)
                | AnyProfile::Linear(_)
                | AnyProfile::ScaledTrapezoidal(_)
                | AnyProfile::ScaledLinear(_)
        )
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
            assert_eq!(s.satisfies_eq10(), a.satisfies_eq10());
            let k = a.duration() / 3.0;
            let (x, y) = (a.sample(a.duration() * 0.3), s.sample(0.9));
            assert!((x.velocity * k - y.velocity).abs() < 1e-12);
        }
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_round_trips_and_validates() {
        for a in all() {
            let s = a.scaled_to(2.5).unwrap();
            for p in [a, s] {
                let json = serde_json::to_string(&p).unwrap();
                let back: AnyProfile<f64> = serde_json::from_str(&json).unwrap();
                assert_eq!(back, p, "{json}");
            }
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
            r#"{"scaled_linear":{"profile":{"period":1.0},"period":0.0}}"#,
        ] {
            assert!(
                serde_json::from_str::<AnyProfile<f64>>(bad).is_err(),
                "{bad}"
            );
        }
    }
}
