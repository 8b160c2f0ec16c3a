//! Normalised rest-to-rest motion profiles s: [0, T] → [0, 1] (Eq. 10, 12-16, [model: profiles](crate::model#profiles)).
//!
//! Every attitude change moves along the straight line `E(s) = E_f + (E_a − E_f)·s` in Euler
//! space ([model: support-leg judgement](crate::model#support-leg-judgement)); a profile only decides the time law `s(t)`. Profiles know nothing of
//! robots.

use crate::error::Error;
use crate::scalar::Real;

mod any;
mod baselines;
pub(crate) mod common;
mod jerk_limited;
mod paper_scurve;
mod period;
mod polynomial;
mod scaled;
mod stop;
mod trajectory;

pub use any::AnyProfile;
pub use baselines::{Linear, Trapezoidal};
pub(crate) use common::rest;
pub use jerk_limited::{JerkLimited, JerkLimits};
pub use paper_scurve::PaperSCurve;
pub use period::{shortest_period, PeakAtReference};
pub use polynomial::{Quintic, Septic};
pub use scaled::Scaled;
pub use stop::JerkLimitedStop;
pub use trajectory::{AttitudePath, AttitudeSample, AttitudeTrajectory};

/// One sample of a normalised profile: position and its first three time derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ProfileSample<T> {
    /// s(t), from 0 to 1.
    pub position: T,
    /// s'(t) (1/s).
    pub velocity: T,
    /// s''(t) (1/s²).
    pub acceleration: T,
    /// s'''(t) (1/s³). At a knot, the value of the segment that starts there.
    pub jerk: T,
}

/// The knots (segment boundaries) of a piecewise profile, at most 8, in increasing order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knots<T> {
    times: [T; 8],
    len: usize,
}

impl<T: Real> Knots<T> {
    /// Knots from a slice of at most 8 increasing times; extra entries are ignored.
    pub fn from_slice(times: &[T]) -> Self {
        let mut out = [T::zero(); 8];
        let len = times.len().min(8);
        out[..len].copy_from_slice(&times[..len]);
        Knots { times: out, len }
    }

    /// The knot times (s).
    pub fn as_slice(&self) -> &[T] {
        &self.times[..self.len]
    }
}

/// A normalised rest-to-rest profile: s(0) = 0, s(T) = 1, at rest at both ends.
///
/// Sampling is O(1), allocation-free and `no_std`. Outside `[0, T]` a sample clamps to the end
/// states (s = 0 or 1, all derivatives zero). Every profile in this crate returns the start
/// state (s = 0 at rest) for a NaN time, never a NaN sample.
pub trait Profile<T: Real> {
    /// The duration T (s).
    fn duration(&self) -> T;

    /// The position, velocity, acceleration and jerk at time `t` (s).
    fn sample(&self, t: T) -> ProfileSample<T>;

    /// The largest |s'| over the profile (1/s).
    fn peak_velocity(&self) -> T;

    /// The largest |s''| over the profile (1/s²).
    fn peak_acceleration(&self) -> T;

    /// The largest |s'''| over the profile (1/s³); infinite when s'' jumps.
    fn peak_jerk(&self) -> T;

    /// The largest |s'''| inside the segments between the [`knots`](Profile::knots) (1/s³),
    /// where the profile is smooth: finite for a profile whose acceleration jumps only at its
    /// knots (the trapezoid's is zero). The planner's acceleration proof splits its intervals
    /// at the knots and bounds each piece with it. By default the peak jerk, which is always
    /// an upper bound (infinite, and so no use to the proof, when s'' jumps).
    fn peak_jerk_between_knots(&self) -> T {
        self.peak_jerk()
    }

    /// The segment boundaries, including 0 and T.
    fn knots(&self) -> Knots<T>;

    /// This profile stretched to last `period` (s), keeping its shape: see [`Scaled`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `period` is not finite and positive.
    fn scaled_to(self, period: T) -> Result<Scaled<T, Self>, Error>
    where
        Self: Sized,
    {
        Scaled::new(self, period)
    }
}
