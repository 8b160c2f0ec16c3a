//! The attitude trajectory E(t) = E_f + (E_a − E_f)·s(t) (Eq. 12, MODEL §6).

use crate::attitude::Attitude;
use crate::error::{f64_of, Error};
use crate::scalar::Real;

use super::common::representable;
use super::Profile;

/// One sample of an [`AttitudeTrajectory`]: the attitude and its first three time derivatives
/// (Euler rates, not an angular velocity; see [`Attitude::angular_velocity`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AttitudeSample<T> {
    /// E(t) (rad).
    pub attitude: Attitude<T>,
    /// Ė(t), the Euler rates (rad/s).
    pub rate: Attitude<T>,
    /// Ë(t), the Euler accelerations (rad/s²).
    pub acceleration: Attitude<T>,
    /// E⃛(t), the Euler jerk (rad/s³).
    pub jerk: Attitude<T>,
}

/// A straight-line attitude change driven by a profile: E(t) = E_f + (E_a − E_f)·s(t)
/// (Eq. 12, first line), Ė = (E_a − E_f)·s'(t), Ë = (E_a − E_f)·s''(t).
///
/// `s` runs in real time (MODEL §6), so Eq. 12's 1/T and 1/T² factors are already inside s'
/// and s''. All three axes share one s, so they start and finish together and the path is the
/// straight segment from E_f to E_a in Euler space whatever the profile (MODEL §7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeTrajectory<T, P> {
    start: Attitude<T>,
    target: Attitude<T>,
    delta: Attitude<T>,
    profile: P,
}

impl<T: Real, P: Profile<T>> AttitudeTrajectory<T, P> {
    /// The move from `start` (E_f) to `target` (E_a) along `profile`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when either attitude has a NaN or infinite component;
    /// [`Error::InvalidParameter`] when the change is so large that its rates overflow.
    ///
    /// # Example
    /// ```
    /// use approx::assert_relative_eq;
    /// use hexapose::{Attitude, AttitudeTrajectory, PaperSCurve, Profile};
    /// // The paper's case: E_f = [0, 5, 0]° to E_a = [5, 18, 10]° with A = 8, T_a = 0.3.
    /// let e_f = Attitude::from_degrees([0.0, 5.0, 0.0]);
    /// let e_a = Attitude::from_degrees([5.0, 18.0, 10.0]);
    /// let traj = AttitudeTrajectory::new(e_f, e_a, PaperSCurve::new(8.0_f64, 0.3)?)?;
    /// let end = traj.sample(traj.duration());
    /// assert_eq!(end.attitude, e_a);
    /// assert_eq!(end.rate, Attitude::zero());
    /// // Peak pitch rate: 13° × A·T_a² = 9.36 °/s.
    /// assert_relative_eq!(traj.peak_rates().pitch.to_degrees(), 9.36, epsilon = 1e-9);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(start: Attitude<T>, target: Attitude<T>, profile: P) -> Result<Self, Error> {
        let start = start.check_finite("start attitude")?;
        let target = target.check_finite("target attitude")?;
        let delta = (target - start).check_finite("attitude change")?;
        // The rates, accelerations and jerk (the change times the profile's peaks) must be
        // representable too (found by fuzzing: a 1e306 rad change gave an infinite jerk).
        let m = delta.yaw.abs().max(delta.pitch.abs()).max(delta.roll.abs());
        if !(representable(profile.peak_velocity(), m, 1)
            && representable(profile.peak_acceleration(), m, 1)
            && representable(profile.peak_jerk(), m, 1))
        {
            return Err(Error::InvalidParameter {
                name: "attitude change",
                reason: "too large for this profile's rates in the scalar type",
                value: f64_of(m),
            });
        }
        Ok(AttitudeTrajectory {
            start,
            target,
            delta,
            profile,
        })
    }

    /// E_f, the attitude at t ≤ 0.
    pub fn start(&self) -> Attitude<T> {
        self.start
    }

    /// E_a, the attitude at t ≥ T.
    pub fn target(&self) -> Attitude<T> {
        self.target
    }

    /// The profile s(t).
    pub fn profile(&self) -> &P {
        &self.profile
    }

    /// The duration T (s), the profile's.
    pub fn duration(&self) -> T {
        self.profile.duration()
    }

    /// E(t) and its derivatives at `t` (s). Before the start (and at NaN) this is E_f at rest;
    /// from T on it is exactly E_a at rest.
    pub fn sample(&self, t: T) -> AttitudeSample<T> {
        let s = self.profile.sample(t);
        let attitude = if s.position == T::one() {
            self.target
        } else {
            self.start + self.delta * s.position
        };
        AttitudeSample {
            attitude,
            rate: self.delta * s.velocity,
            acceleration: self.delta * s.acceleration,
            jerk: self.delta * s.jerk,
        }
    }

    /// E(t) (rad).
    pub fn attitude(&self, t: T) -> Attitude<T> {
        self.sample(t).attitude
    }

    /// The largest |Ė| of each axis over the move: |E_a − E_f|·max|s'| (rad/s).
    pub fn peak_rates(&self) -> Attitude<T> {
        abs(self.delta) * self.profile.peak_velocity()
    }

    /// The largest |Ë| of each axis over the move: |E_a − E_f|·max|s''| (rad/s²); infinite
    /// on a moving axis when s' jumps.
    pub fn peak_accelerations(&self) -> Attitude<T> {
        let a = self.profile.peak_acceleration();
        let d = abs(self.delta);
        // 0·∞ would be NaN: an axis that does not move has no acceleration.
        let f = |x: T| if x == T::zero() { x } else { x * a };
        Attitude::new(f(d.yaw), f(d.pitch), f(d.roll))
    }
}

fn abs<T: Real>(e: Attitude<T>) -> Attitude<T> {
    Attitude::new(e.yaw.abs(), e.pitch.abs(), e.roll.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::{Linear, Quintic};
    use approx::assert_relative_eq;

    #[test]
    fn all_axes_finish_together() {
        let e_f = Attitude::new(0.1f64, -0.2, 0.3);
        let e_a = Attitude::new(-0.4, 0.5, 0.3);
        let tr = AttitudeTrajectory::new(e_f, e_a, Quintic::new(2.0).unwrap()).unwrap();
        assert_eq!(tr.sample(-1.0).attitude, e_f);
        assert_eq!(tr.sample(f64::NAN).attitude, e_f);
        assert_eq!(tr.sample(2.0).attitude, e_a);
        let mid = tr.sample(1.0);
        assert_relative_eq!(
            mid.attitude.to_vector(),
            ((e_f + e_a) * 0.5).to_vector(),
            epsilon = 1e-15
        );
        // The rates point along the path.
        let d = (e_a - e_f).to_vector();
        assert_relative_eq!(mid.rate.to_vector(), d * (15.0 / 16.0), epsilon = 1e-15);
        assert_eq!(mid.rate.roll, 0.0);
        assert_relative_eq!(tr.peak_rates().pitch, 0.7 * 15.0 / 16.0, epsilon = 1e-15);
    }

    #[test]
    fn euler_rates_match_finite_differences() {
        let e_f = Attitude::new(0.0f64, 0.05, 0.0);
        let e_a = Attitude::new(0.09, 0.31, 0.17);
        let tr = AttitudeTrajectory::new(e_f, e_a, Quintic::new(1.5).unwrap()).unwrap();
        let h = 1e-6;
        for i in 1..30 {
            let t = 1.5 * i as f64 / 30.0;
            let fd = (tr.attitude(t + h) - tr.attitude(t - h)) * (0.5 / h);
            assert_relative_eq!(
                fd.to_vector(),
                tr.sample(t).rate.to_vector(),
                epsilon = 1e-8
            );
        }
    }

    #[test]
    fn non_finite_attitudes_are_errors() {
        let q = Quintic::new(1.0f64).unwrap();
        let bad = Attitude::new(f64::NAN, 0.0, 0.0);
        assert!(matches!(
            AttitudeTrajectory::new(bad, Attitude::zero(), q),
            Err(Error::NonFinite { .. })
        ));
        assert!(AttitudeTrajectory::new(Attitude::zero(), bad, q).is_err());
        let big = Attitude::new(f64::MAX, 0.0, 0.0);
        let neg = Attitude::new(-f64::MAX, 0.0, 0.0);
        assert!(AttitudeTrajectory::new(neg, big, q).is_err());
    }

    #[test]
    fn still_axes_have_zero_peak_acceleration_even_for_linear() {
        let tr = AttitudeTrajectory::new(
            Attitude::zero(),
            Attitude::new(0.0f64, 0.2, 0.0),
            Linear::new(1.0).unwrap(),
        )
        .unwrap();
        let a = tr.peak_accelerations();
        assert_eq!(a.yaw, 0.0);
        assert!(a.pitch.is_infinite());
    }
}
