//! Small helpers shared by the profile files: parameter checks and rest states.

use crate::error::{f64_of, Error};
use crate::scalar::{c, Real};

use super::ProfileSample;

/// The rest state at `position`: every derivative zero.
#[inline]
pub(crate) fn rest<T: Real>(position: T) -> ProfileSample<T> {
    ProfileSample {
        position,
        velocity: T::zero(),
        acceleration: T::zero(),
        jerk: T::zero(),
    }
}

/// +∞ in `T` (the peak jerk of a profile whose acceleration jumps).
#[inline]
pub(crate) fn infinity<T: Real>() -> T {
    c(f64::INFINITY)
}

/// `Ok(x)` when `x` is finite and `> 0`, a typed [`Error::InvalidParameter`] otherwise.
pub(crate) fn positive<T: Real>(name: &'static str, x: T) -> Result<T, Error> {
    if !x.is_finite() {
        Err(Error::InvalidParameter {
            name,
            reason: "must be finite",
            value: f64_of(x),
        })
    } else if x <= T::zero() {
        Err(Error::InvalidParameter {
            name,
            reason: "must be positive",
            value: f64_of(x),
        })
    } else {
        Ok(x)
    }
}

/// `true` when `peak · scaleᵖᵒʷᵉʳ` is finite, or when `peak` is already infinite (a deliberate
/// step, such as the linear baseline's acceleration). Multiplying one factor at a time keeps a
/// tiny peak times a huge scale from overflowing early.
pub(crate) fn representable<T: Real>(peak: T, scale: T, power: u32) -> bool {
    let mut x = peak;
    for _ in 0..power {
        x *= scale;
    }
    !peak.is_finite() || x.is_finite()
}

/// A profile whose only parameter is its period: `build(period)` once `period` is finite and
/// positive and the profile's `peak`, its highest derivative that must stay finite, is
/// representable. A period so short that the peak overflows (1/T, 1/T³ of a subnormal T, found
/// by fuzzing) is [`Error::InvalidParameter`] with `reason`.
pub(crate) fn with_period<T: Real, P>(
    period: T,
    build: impl FnOnce(T) -> P,
    peak: impl FnOnce(&P) -> T,
    reason: &'static str,
) -> Result<P, Error> {
    let profile = build(positive("period T", period)?);
    if peak(&profile).is_finite() {
        Ok(profile)
    } else {
        Err(Error::InvalidParameter {
            name: "period T",
            reason,
            value: f64_of(period),
        })
    }
}

/// `Ok(t)` for `t` inside `[0, period)`; otherwise `Err` with the rest state that applies: the
/// start (s = 0) before the motion and for NaN, the end (s = 1) from `period` on. Every unit
/// rest-to-rest profile samples through this, so the two rest states are defined once.
#[inline]
pub(crate) fn inside<T: Real>(t: T, period: T) -> Result<T, ProfileSample<T>> {
    // `!(t >= 0)` is true for NaN as well as for negative times.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(t >= T::zero()) {
        Err(rest(T::zero()))
    } else if t >= period {
        Err(rest(T::one()))
    } else {
        Ok(t)
    }
}

/// The serialised form of a profile whose only parameter is its period (the linear baseline,
/// the quintic, the septic), rebuilt through the profile's validating `new`.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
pub(crate) struct PeriodParams<T> {
    pub(crate) period: T,
}

/// The `From`/`TryFrom` pair between a period-only profile `$ty` and [`PeriodParams`].
macro_rules! period_serde {
    ($ty:ident) => {
        #[cfg(feature = "serde")]
        impl<T: Real> From<$ty<T>> for $crate::profile::common::PeriodParams<T> {
            fn from(p: $ty<T>) -> Self {
                $crate::profile::common::PeriodParams { period: p.period }
            }
        }

        #[cfg(feature = "serde")]
        impl<T: Real> TryFrom<$crate::profile::common::PeriodParams<T>> for $ty<T> {
            type Error = $crate::error::Error;
            fn try_from(
                p: $crate::profile::common::PeriodParams<T>,
            ) -> Result<Self, $crate::error::Error> {
                $ty::new(p.period)
            }
        }
    };
}
pub(crate) use period_serde;

#[cfg(test)]
mod tests {
    use super::*;

    /// A peak times a scale is representable when the product is finite, or when the peak is
    /// infinite on purpose; a product that overflows is not, although the sum would not.
    #[test]
    fn representable_is_about_the_product() {
        assert!(representable(1.0e200, 1.0e100, 1));
        assert!(!representable(1.0e200, 1.0e200, 1));
        assert!(!representable(2.0, 1.0e150, 3));
        assert!(representable(1.0e-300, 1.0e300, 2));
        assert!(representable(f64::INFINITY, 2.0, 1));
    }
}
