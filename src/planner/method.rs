//! The attitude time law the planner uses: the paper's S-curve, the time-optimal jerk-limited
//! profile, or the paper's "uniform speed" baselines (MODEL §6).

use crate::error::Error;
use crate::profile::{
    AnyProfile, JerkLimited, JerkLimits, Linear, PaperSCurve, Quintic, Septic, Trapezoidal,
};
use crate::scalar::{c, Real};

/// Which profile shapes s(t). Each variant states its parameters; the planner's
/// [`PeriodChoice`](crate::PeriodChoice) then keeps the natural duration or rescales the shape.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Method<T> {
    /// The paper's five-segment S-curve (Eq. 13-16): jerk ±A (s⁻³) for phases of T_a (s). Its
    /// natural period is T = 4·T_a + (1 − 2·A·T_a³)/(A·T_a²).
    PaperSCurve {
        /// A (s⁻³).
        jerk: T,
        /// T_a (s).
        jerk_time: T,
    },
    /// The time-optimal seven-segment profile of unit displacement under limits on s.
    JerkLimited {
        /// Largest ṡ (1/s).
        max_velocity: T,
        /// Largest s̈ (1/s²).
        max_acceleration: T,
        /// Largest s⃛ (1/s³).
        max_jerk: T,
    },
    /// The trapezoidal-velocity baseline: constant acceleration for a fraction of the period at
    /// each end, so the acceleration jumps.
    Trapezoidal {
        /// The period (s).
        period: T,
        /// The share of the period spent accelerating at each end, in (0, 1/2].
        acceleration_fraction: T,
    },
    /// The plainest uniform-speed method: constant ṡ = 1/T, a velocity step at each end.
    Linear {
        /// The period (s).
        period: T,
    },
    /// The minimum-jerk quintic 10τ³ − 15τ⁴ + 6τ⁵.
    Quintic {
        /// The period (s).
        period: T,
    },
    /// The septic 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷, zero jerk at both ends too.
    Septic {
        /// The period (s).
        period: T,
    },
}

impl<T: Real> Method<T> {
    /// The paper's Section 5 S-curve: A = 8 s⁻³, T_a = 0.3 s (T = 1.98889 s).
    ///
    /// # Example
    /// ```
    /// use hexapose::{planner::Method, Profile};
    /// let p = Method::<f64>::paper().profile()?;
    /// approx::assert_relative_eq!(p.duration(), 1.988888888888889, epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn paper() -> Self {
        Method::PaperSCurve {
            jerk: c(8.0),
            jerk_time: c(0.3),
        }
    }

    /// The trapezoidal baseline with a quarter of the period accelerating at each end.
    pub fn trapezoidal(period: T) -> Self {
        Method::Trapezoidal {
            period,
            acceleration_fraction: c(0.25),
        }
    }

    /// A jerk-limited profile whose limits on s are ṡ ≤ 1 s⁻¹, s̈ ≤ 4 s⁻², s⃛ ≤ 20 s⁻³ (about
    /// 1.45 s natural duration); with a period choice other than natural only its shape matters.
    pub fn jerk_limited() -> Self {
        Method::JerkLimited {
            max_velocity: c(1.0),
            max_acceleration: c(4.0),
            max_jerk: c(20.0),
        }
    }

    /// A short name: `smooth`, `jerk-limited`, `trapezoidal`, `linear`, `quintic` or `septic`.
    pub const fn name(&self) -> &'static str {
        match self {
            Method::PaperSCurve { .. } => "smooth",
            Method::JerkLimited { .. } => "jerk-limited",
            Method::Trapezoidal { .. } => "trapezoidal",
            Method::Linear { .. } => "linear",
            Method::Quintic { .. } => "quintic",
            Method::Septic { .. } => "septic",
        }
    }

    /// Builds the profile, validating the parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for NaN, non-positive or infeasible parameters.
    pub fn profile(&self) -> Result<AnyProfile<T>, Error> {
        Ok(match *self {
            Method::PaperSCurve { jerk, jerk_time } => PaperSCurve::new(jerk, jerk_time)?.into(),
            Method::JerkLimited {
                max_velocity,
                max_acceleration,
                max_jerk,
            } => JerkLimited::new(
                T::one(),
                JerkLimits::new(max_velocity, max_acceleration, max_jerk)?,
            )?
            .into(),
            Method::Trapezoidal {
                period,
                acceleration_fraction,
            } => Trapezoidal::new(period, acceleration_fraction)?.into(),
            Method::Linear { period } => Linear::new(period)?.into(),
            Method::Quintic { period } => Quintic::new(period)?.into(),
            Method::Septic { period } => Septic::new(period)?.into(),
        })
    }
}
