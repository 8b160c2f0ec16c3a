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

/// `Ok(profile)` of a fixed-period profile when `peak`, its highest derivative that must stay
/// finite, is representable; a period so short that `peak` overflows (1/T, 1/T³ of a subnormal
/// T, found by fuzzing) is [`Error::InvalidParameter`] naming `what` overflowed.
pub(crate) fn period_fits<T: Real, P>(
    profile: P,
    peak: T,
    period: T,
    reason: &'static str,
) -> Result<P, Error> {
    if peak.is_finite() {
        Ok(profile)
    } else {
        Err(Error::InvalidParameter {
            name: "period T",
            reason,
            value: f64_of(period),
        })
    }
}

/// Where a time `t` falls relative to a profile of duration `period`.
pub(crate) enum Phase<T> {
    /// Before the start, or NaN: the start rest state applies.
    Before,
    /// Inside `[0, period)`.
    Inside(T),
    /// At or after the end: the end rest state applies.
    After,
}

/// Classifies `t` against `[0, period)`. NaN counts as [`Phase::Before`], so sampling at NaN
/// returns the start rest state.
#[inline]
pub(crate) fn phase<T: Real>(t: T, period: T) -> Phase<T> {
    // `!(t >= 0)` is true for NaN as well as for negative times.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(t >= T::zero()) {
        Phase::Before
    } else if t >= period {
        Phase::After
    } else {
        Phase::Inside(t)
    }
}
