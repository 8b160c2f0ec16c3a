//! The time-optimal jerk-limited rest-to-rest profile (seven segments, [model: profiles](crate::model#profiles) "beyond the
//! paper").

use crate::error::{f64_of, Error};
use crate::scalar::{c, Real};

use super::common::{inside, positive};
use super::{Knots, Profile, ProfileSample};

/// Velocity, acceleration and jerk limits of one axis (in the axis's units: rad, m, ...).
///
/// The limits are symmetric: |x'| ≤ `velocity`, |x''| ≤ `acceleration`, |x'''| ≤ `jerk`.
/// The fields are public so a limit set can be written as a literal; every constructor that
/// takes one validates it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JerkLimits<T> {
    /// Largest speed |x'| (units/s).
    pub velocity: T,
    /// Largest acceleration |x''| (units/s²).
    pub acceleration: T,
    /// Largest jerk |x'''| (units/s³).
    pub jerk: T,
}

impl<T: Real> JerkLimits<T> {
    /// Limits from the largest speed, acceleration and jerk.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when any of them is NaN, infinite, zero or negative.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// let lim = hexapose::JerkLimits::new(1.0, 2.0, 10.0)?;
    /// // 3 units at these limits take 3/1 + 1/2 + 2/10 = 3.7 s at best.
    /// assert_relative_eq!(lim.min_duration(3.0)?, 3.7, epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(velocity: T, acceleration: T, jerk: T) -> Result<Self, Error> {
        JerkLimits {
            velocity,
            acceleration,
            jerk,
        }
        .validated()
    }

    /// The limits, checked: each finite and positive.
    fn validated(self) -> Result<Self, Error> {
        Ok(JerkLimits {
            velocity: positive("velocity limit", self.velocity)?,
            acceleration: positive("acceleration limit", self.acceleration)?,
            jerk: positive("jerk limit", self.jerk)?,
        })
    }

    /// The limits divided by `|d|`: the limits on s = x/d.
    fn normalised(self, d: T) -> Self {
        let m = d.abs();
        JerkLimits {
            velocity: self.velocity / m,
            acceleration: self.acceleration / m,
            jerk: self.jerk / m,
        }
    }

    /// The shortest rest-to-rest time for a move of `displacement` under these limits (s);
    /// zero for a zero displacement.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite displacement or invalid limits.
    pub fn min_duration(&self, displacement: T) -> Result<T, Error> {
        let lim = self.validated()?;
        if !displacement.is_finite() {
            return Err(Error::InvalidParameter {
                name: "displacement",
                reason: "must be finite",
                value: f64_of(displacement),
            });
        }
        if displacement == T::zero() {
            return Ok(T::zero());
        }
        Ok(SevenSegment::solve(lim.normalised(displacement))?.duration())
    }
}

/// The time-optimal rest-to-rest profile for a displacement under velocity, acceleration and
/// jerk limits: the classic seven-segment jerk-limited ("double S") profile.
///
/// The jerk is `+J, 0, −J, 0, −J, 0, +J` on the segments
///
/// 1. jerk up for T_j, 2. constant acceleration for T_c, 3. jerk down for T_j (speed reached),
/// 4. cruise for T_v, 5.-7. the mirror image back to rest.
///
/// Phases that the limits make vanish are dropped, giving the standard closed-form cases:
///
/// - **v and a reached**: T_j = a/j, T_c = v/a − a/j, cruise T_v = d/v − (2T_j + T_c);
/// - **v reached, a not** (v·j < a²): T_j = √(v/j), T_c = 0;
/// - **a reached, v not** (no cruise): T_j = a/j, peak speed v_p the root of
///   v_p²/a + v_p·a/j = d, T_c = v_p/a − a/j;
/// - **neither reached**: T_j = ∛(d/(2j)), T_c = T_v = 0, duration 4·T_j.
///
/// The duration T = 4·T_j + 2·T_c + T_v is the true minimum (checked against `rsruckig` in the
/// crate's tests).
///
/// As a [`Profile`] it is normalised: s = x/d rises from 0 to 1 whatever the sign of d, with
/// rates `x'/|d|`, ... The real-unit motion is [`JerkLimited::sample_real`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "JerkLimitedParams<T>",
        into = "JerkLimitedParams<T>",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct JerkLimited<T> {
    displacement: T,
    limits: JerkLimits<T>,
    shape: SevenSegment<T>,
}

/// The serialised form of a [`JerkLimited`]: displacement and limits, rebuilt through
/// [`JerkLimited::new`] on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct JerkLimitedParams<T> {
    displacement: T,
    limits: JerkLimits<T>,
}

#[cfg(feature = "serde")]
impl<T: Real> From<JerkLimited<T>> for JerkLimitedParams<T> {
    fn from(p: JerkLimited<T>) -> Self {
        JerkLimitedParams {
            displacement: p.displacement,
            limits: p.limits,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real> TryFrom<JerkLimitedParams<T>> for JerkLimited<T> {
    type Error = Error;
    fn try_from(p: JerkLimitedParams<T>) -> Result<Self, Error> {
        JerkLimited::new(p.displacement, p.limits)
    }
}

impl<T: Real> JerkLimited<T> {
    /// The time-optimal rest-to-rest move of `displacement` (any sign, not zero) under `limits`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when the displacement is zero or not finite, when a limit is
    /// not finite and positive, or when the duration overflows the scalar type or a limit on
    /// s = x/d falls below 1e-30 (the subnormal range, where the samples lose their accuracy).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{JerkLimited, JerkLimits, Profile};
    /// let p = JerkLimited::new(-3.0, JerkLimits::new(1.0, 2.0, 10.0)?)?;
    /// // Both limits reached: T = d/v + v/a + a/j.
    /// assert_relative_eq!(p.duration(), 3.0 + 0.5 + 0.2, epsilon = 1e-12);
    /// assert_relative_eq!(p.reached_velocity(), 1.0, epsilon = 1e-12);
    /// // Normalised: s rises to 1; the real motion ends at -3.
    /// assert_relative_eq!(p.sample(p.duration()).position, 1.0);
    /// assert_relative_eq!(p.sample_real(p.duration()).position, -3.0);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(displacement: T, limits: JerkLimits<T>) -> Result<Self, Error> {
        let limits = limits.validated()?;
        if !displacement.is_finite() || displacement == T::zero() {
            return Err(Error::InvalidParameter {
                name: "displacement",
                reason: "must be finite and non-zero",
                value: f64_of(displacement),
            });
        }
        let shape = SevenSegment::solve(limits.normalised(displacement))?;
        Ok(JerkLimited {
            displacement,
            limits,
            shape,
        })
    }

    /// One normalised profile s(t) that moves every axis `i` by `displacements[i]` at once,
    /// x_i(t) = d_i·s(t), in the shortest time that keeps every axis within its own `limits[i]`.
    ///
    /// This is phase synchronisation: every axis follows the same time law, so a straight line
    /// in joint or Euler space stays straight ([model: support-leg judgement](crate::model#support-leg-judgement)). Axis `i` bounds s by
    /// |s'| ≤ v_i/|d_i|, |s''| ≤ a_i/|d_i|, |s'''| ≤ j_i/|d_i|, so the result is the time-optimal
    /// profile under the smallest of each over the axes (zero displacements impose nothing). The
    /// returned profile has unit [`displacement`](JerkLimited::displacement) and those
    /// normalised [`limits`](JerkLimited::limits).
    ///
    /// **Its duration can exceed the largest per-axis minimum duration.** When the axis that
    /// is slowest alone is bound by, say, its speed, while another axis is bound by its jerk,
    /// no single time law meets both within the slowest axis's time: stretching the slowest
    /// axis's own optimal profile would break the other axis's jerk limit. Per-axis time laws
    /// that finish together (`rsruckig`'s time synchronisation) can be faster, but they bend
    /// the straight path. When one axis has the smallest normalised limit in all three
    /// derivatives (for example, equal limits on every axis), the duration equals that axis's
    /// own minimum and agrees with `rsruckig`'s phase synchronisation.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when the two slices differ in length, when every
    /// displacement is zero (nothing to move; that includes empty slices), or for a non-finite
    /// displacement or an invalid limit.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{JerkLimited, JerkLimits, Profile};
    /// let lim = JerkLimits::new(1.0, 2.0, 10.0)?;
    /// let d = [3.0, -1.5, 0.0];
    /// let s = JerkLimited::synchronized(&d, &[lim; 3])?;
    /// // Equal limits: the largest move sets the pace.
    /// assert_relative_eq!(s.duration(), lim.min_duration(3.0)?, epsilon = 1e-12);
    /// // Axis 1 peaks at half the speed of axis 0.
    /// assert_relative_eq!(d[1] * s.peak_velocity(), -0.5, epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn synchronized(displacements: &[T], limits: &[JerkLimits<T>]) -> Result<Self, Error> {
        if displacements.len() != limits.len() {
            return Err(Error::InvalidParameter {
                name: "limits",
                reason: "need exactly one limit set per displacement",
                value: limits.len() as f64,
            });
        }
        let mut combined: Option<JerkLimits<T>> = None;
        for (&d, lim) in displacements.iter().zip(limits) {
            let lim = lim.validated()?;
            if !d.is_finite() {
                return Err(Error::InvalidParameter {
                    name: "displacement",
                    reason: "must be finite",
                    value: f64_of(d),
                });
            }
            if d == T::zero() {
                continue;
            }
            let n = lim.normalised(d);
            combined = Some(match combined {
                None => n,
                Some(m) => JerkLimits {
                    velocity: m.velocity.min(n.velocity),
                    acceleration: m.acceleration.min(n.acceleration),
                    jerk: m.jerk.min(n.jerk),
                },
            });
        }
        let Some(limits) = combined else {
            return Err(Error::InvalidParameter {
                name: "displacements",
                reason: "all are zero: nothing to move",
                value: 0.0,
            });
        };
        JerkLimited::new(T::one(), limits)
    }

    /// The displacement d (axis units); 1 for a [`synchronized`](JerkLimited::synchronized)
    /// profile.
    pub fn displacement(&self) -> T {
        self.displacement
    }

    /// The limits the profile was built for (axis units).
    pub fn limits(&self) -> JerkLimits<T> {
        self.limits
    }

    /// T_j, the duration of each of the four jerk phases (s).
    pub fn jerk_time(&self) -> T {
        self.shape.tj
    }

    /// T_c, the duration of each constant-acceleration phase (s); zero when the acceleration
    /// limit is not reached.
    pub fn acceleration_time(&self) -> T {
        self.shape.tc
    }

    /// T_v, the cruise duration (s); zero when the velocity limit is not reached.
    pub fn cruise_time(&self) -> T {
        self.shape.tv
    }

    /// The largest speed reached, |x'| (axis units/s), at most the velocity limit.
    pub fn reached_velocity(&self) -> T {
        self.shape.vpeak * self.displacement.abs()
    }

    /// The largest acceleration reached, |x''| (axis units/s²), at most the acceleration limit.
    pub fn reached_acceleration(&self) -> T {
        self.shape.apeak * self.displacement.abs()
    }

    /// The motion in axis units at time `t` (s): x = d·s(t) from 0 to d, and its derivatives
    /// (signed: negative for a negative displacement). Clamps like [`Profile::sample`].
    pub fn sample_real(&self, t: T) -> ProfileSample<T> {
        let s = self.sample(t);
        let d = self.displacement;
        ProfileSample {
            position: s.position * d,
            velocity: s.velocity * d,
            acceleration: s.acceleration * d,
            jerk: s.jerk * d,
        }
    }
}

impl<T: Real> Profile<T> for JerkLimited<T> {
    fn duration(&self) -> T {
        self.shape.times[7]
    }

    fn sample(&self, t: T) -> ProfileSample<T> {
        self.shape.sample(t)
    }

    fn peak_velocity(&self) -> T {
        self.shape.vpeak
    }

    fn peak_acceleration(&self) -> T {
        self.shape.apeak
    }

    fn peak_jerk(&self) -> T {
        self.shape.jerk
    }

    /// The segment boundaries; a dropped phase contributes no knot.
    fn knots(&self) -> Knots<T> {
        let mut out = [T::zero(); 8];
        let mut n = 1;
        for &t in &self.shape.times[1..] {
            if t > out[n - 1] {
                out[n] = t;
                n += 1;
            }
        }
        Knots::from_slice(&out[..n])
    }
}

/// The signs of the jerk on the seven segments.
const JERK_SIGN: [i8; 7] = [1, 0, -1, 0, -1, 0, 1];

/// A unit-displacement seven-segment profile: knot times and the state at each knot.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SevenSegment<T> {
    tj: T,
    tc: T,
    tv: T,
    jerk: T,
    vpeak: T,
    apeak: T,
    times: [T; 8],
    /// Position, velocity and acceleration at each knot.
    states: [[T; 3]; 8],
    /// The signed jerk on each segment (JERK_SIGN times the jerk), so sampling does not branch
    /// on the sign.
    jerks: [T; 7],
}

impl<T: Real> SevenSegment<T> {
    /// The time-optimal unit move under normalised limits `lim` (the closed-form cases listed
    /// on [`JerkLimited`]).
    fn solve(lim: JerkLimits<T>) -> Result<Self, Error> {
        let (v, a, j) = (lim.velocity, lim.acceleration, lim.jerk);
        let two = c::<T>(2.0);
        // Ramp to the velocity limit: with a constant-acceleration phase when the acceleration
        // limit is reached on the way (v·j ≥ a²), without one otherwise.
        // v·j ≥ a² compared as v/a ≥ a/j: the products underflow for tiny limits in f32 and
        // picked the wrong case, whose peak speed broke the limit (found by fuzzing: s = 1.8).
        let (tj, tc) = if v / a >= a / j {
            (a / j, (v / a - a / j).max(T::zero()))
        } else {
            ((v / j).sqrt(), T::zero())
        };
        let ramp = two * tj + tc;
        let (tj, tc, tv) = if v * ramp <= T::one() {
            // The velocity limit is reached: cruise for the rest.
            (tj, tc, (T::one() / v - ramp).max(T::zero()))
        } else if v / a >= a / j && two * j * (a / j) * (a / j) * (a / j) <= T::one() {
            // The acceleration limit is reached, the velocity limit is not: the peak speed
            // solves v_p²/a + v_p·a/j = 1 (stable form of the quadratic root).
            let r = a * a / j;
            let vp = two * a / (r + (r * r + c::<T>(4.0) * a).sqrt());
            (a / j, (vp / a - a / j).max(T::zero()), T::zero())
        } else {
            // Neither limit is reached: four jerk phases, 2·j·T_j³ = 1.
            ((T::one() / (two * j)).cbrt(), T::zero(), T::zero())
        };
        let duration = c::<T>(4.0) * tj + two * tc + tv;
        // Limits (on s) below 1e-30 reach the subnormal range, where a·u²/2 rounds away and the
        // samples overshoot (found by fuzzing: an acceleration limit of 5e-324 gave s = 1.98).
        let floor = c::<T>(1e-30);
        if !(duration.is_finite()
            && tj > T::zero()
            && v >= floor
            && a >= floor
            && j >= floor
            && j * tj >= floor)
        {
            return Err(Error::InvalidParameter {
                name: "limits",
                reason: "too extreme for the scalar type (the duration overflows or vanishes)",
                value: f64_of(duration),
            });
        }
        let half = c::<T>(0.5);
        let sixth = T::one() / c::<T>(6.0);
        // The first half forward, exactly; the second half by symmetry,
        // s(T − t) = 1 − s(t), s'(T − t) = s'(t), s''(T − t) = −s''(t).
        let ap = j * tj;
        let s1 = [sixth * j * tj * tj * tj, half * j * tj * tj, ap];
        let s2 = [
            s1[0] + s1[1] * tc + half * ap * tc * tc,
            s1[1] + ap * tc,
            ap,
        ];
        let s3 = [
            s2[0] + s2[1] * tj + half * ap * tj * tj - sixth * j * tj * tj * tj,
            s2[1] + ap * tj - half * j * tj * tj,
            T::zero(),
        ];
        // The shape must be what it claims: peaks within the limits and the distance 1. In f32
        // with limits many decades apart, v/j can fall into the subnormal range and the ramp
        // time lose its digits (found by fuzzing: v = 2.8e-11, j = 3.5e34 reached 1.78·v and
        // s = 1.77). A profile that misses by more than rounding is refused, not returned.
        let rel = c::<T>(1e-3);
        let distance = two * s3[0] + s3[1] * tv;
        if !(s3[1] <= v * (T::one() + rel)
            && ap <= a * (T::one() + rel)
            && (distance - T::one()).abs() <= rel)
        {
            return Err(Error::InvalidParameter {
                name: "limits",
                reason: "too far apart for the scalar type (the shape loses its digits)",
                value: f64_of(v),
            });
        }
        let zero = [T::zero(); 3];
        let mirror = |s: [T; 3]| [T::one() - s[0], s[1], -s[2]];
        let t1 = tj;
        let t2 = tj + tc;
        let t3 = two * tj + tc;
        Ok(SevenSegment {
            jerks: JERK_SIGN.map(|k| j * c::<T>(f64::from(k))),
            tj,
            tc,
            tv,
            jerk: j,
            vpeak: s3[1],
            apeak: ap,
            times: [
                T::zero(),
                t1,
                t2,
                t3,
                duration - t3,
                duration - t2,
                duration - t1,
                duration,
            ],
            states: [
                zero,
                s1,
                s2,
                s3,
                mirror(s3),
                mirror(s2),
                mirror(s1),
                [T::one(), T::zero(), T::zero()],
            ],
        })
    }

    fn duration(&self) -> T {
        self.times[7]
    }

    #[inline]
    fn sample(&self, t: T) -> ProfileSample<T> {
        let t = match inside(t, self.duration()) {
            Ok(t) => t,
            Err(end) => return end,
        };
        // The last segment that starts at or before t (zero-length segments are skipped).
        let mut k = 0;
        for i in 1..7 {
            if self.times[i] <= t {
                k = i;
            }
        }
        let jerk = self.jerks[k];
        let [p, v, a] = self.states[k];
        let u = t - self.times[k];
        let half = c::<T>(0.5);
        let sixth = T::one() / c::<T>(6.0);
        ProfileSample {
            position: p + u * (v + u * (half * a + u * sixth * jerk)),
            velocity: v + u * (a + u * half * jerk),
            acceleration: a + u * jerk,
            jerk,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::common::rest;
    use approx::assert_relative_eq;

    fn lim(v: f64, a: f64, j: f64) -> JerkLimits<f64> {
        JerkLimits::new(v, a, j).unwrap()
    }

    /// In axis units every derivative is the unit profile's times the displacement, sign
    /// included.
    #[test]
    fn sample_real_scales_every_derivative_by_the_displacement() {
        let p = JerkLimited::new(-2.5, lim(3.0, 4.0, 20.0)).unwrap();
        for k in 0..=20 {
            let t = p.duration() * k as f64 / 20.0;
            let (s, r) = (p.sample(t), p.sample_real(t));
            assert_eq!(r.position, s.position * -2.5);
            assert_eq!(r.velocity, s.velocity * -2.5);
            assert_eq!(r.acceleration, s.acceleration * -2.5);
            assert_eq!(r.jerk, s.jerk * -2.5);
        }
    }

    #[test]
    fn four_closed_form_cases() {
        // v and a reached.
        let p = JerkLimited::new(3.0, lim(1.0, 2.0, 10.0)).unwrap();
        assert_relative_eq!(p.duration(), 3.7, epsilon = 1e-12);
        assert!(p.cruise_time() > 0.0 && p.acceleration_time() > 0.0);
        assert_eq!(p.knots().as_slice().len(), 8);
        // v reached, a not: v·j < a².
        let p = JerkLimited::new(3.0, lim(1.0, 5.0, 4.0)).unwrap();
        assert_relative_eq!(p.jerk_time(), 0.5, epsilon = 1e-12);
        assert_eq!(p.acceleration_time(), 0.0);
        assert_relative_eq!(p.duration(), 3.0 + 2.0 * 0.5, epsilon = 1e-12);
        assert_relative_eq!(p.reached_acceleration(), 2.0, epsilon = 1e-12);
        assert_eq!(p.knots().as_slice().len(), 6);
        // a reached, v not.
        let p = JerkLimited::new(1.0, lim(10.0, 1.0, 10.0)).unwrap();
        assert_eq!(p.cruise_time(), 0.0);
        assert!(p.acceleration_time() > 0.0);
        let vp = p.reached_velocity();
        assert_relative_eq!(vp * vp / 1.0 + vp * 1.0 / 10.0, 1.0, epsilon = 1e-12);
        assert_eq!(p.knots().as_slice().len(), 7);
        // neither.
        let p = JerkLimited::new(0.25, lim(10.0, 10.0, 2.0)).unwrap();
        assert_relative_eq!(p.duration(), 4.0 * (0.25f64 / 4.0).cbrt(), epsilon = 1e-12);
        assert_eq!(p.knots().as_slice().len(), 5);
    }

    #[test]
    fn negative_displacement_is_mirrored_in_real_units() {
        let p = JerkLimited::new(-2.0, lim(1.0, 2.0, 10.0)).unwrap();
        let q = JerkLimited::new(2.0, lim(1.0, 2.0, 10.0)).unwrap();
        assert_eq!(p.duration(), q.duration());
        for i in 0..=20 {
            let t = p.duration() * i as f64 / 20.0;
            assert_eq!(p.sample(t), q.sample(t));
            assert_relative_eq!(p.sample_real(t).position, -q.sample_real(t).position);
        }
    }

    #[test]
    fn synchronized_can_be_slower_than_the_slowest_axis() {
        // Axis 0 alone is speed bound (10.2 s), axis 1 alone jerk bound (4 s).
        let a0 = lim(0.1, 10.0, 10.0);
        let a1 = lim(100.0, 100.0, 0.5);
        let t0 = a0.min_duration(1.0).unwrap();
        let t1 = a1.min_duration(1.0).unwrap();
        assert_relative_eq!(t0, 10.2, epsilon = 1e-12);
        assert_relative_eq!(t1, 4.0, epsilon = 1e-12);
        // Stretching axis 0's optimal law would need jerk 10 on axis 1 (limit 0.5).
        let own = JerkLimited::new(1.0, a0).unwrap();
        assert!(own.peak_jerk() > a1.jerk);
        let s = JerkLimited::synchronized(&[1.0, 1.0], &[a0, a1]).unwrap();
        assert_relative_eq!(
            s.duration(),
            10.0 + 2.0 * (0.1f64 / 0.5).sqrt(),
            epsilon = 1e-12
        );
        assert!(s.peak_jerk() <= a1.jerk * (1.0 + 1e-12));
        assert!(s.peak_velocity() <= a0.velocity * (1.0 + 1e-12));
    }

    #[test]
    fn synchronized_rejects_bad_input() {
        let l = lim(1.0, 1.0, 1.0);
        assert!(JerkLimited::synchronized(&[1.0, 2.0], &[l]).is_err());
        assert!(JerkLimited::<f64>::synchronized(&[], &[]).is_err());
        assert!(JerkLimited::synchronized(&[0.0, 0.0], &[l, l]).is_err());
        assert!(JerkLimited::synchronized(&[f64::NAN], &[l]).is_err());
        let bad = JerkLimits {
            velocity: -1.0,
            ..l
        };
        assert!(JerkLimited::synchronized(&[1.0], &[bad]).is_err());
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        let l = lim(1.0, 1.0, 1.0);
        for d in [0.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                JerkLimited::new(d, l),
                Err(Error::InvalidParameter { .. })
            ));
        }
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            for k in 0..3 {
                let mut x = [1.0; 3];
                x[k] = bad;
                assert!(matches!(
                    JerkLimits::new(x[0], x[1], x[2]),
                    Err(Error::InvalidParameter { .. })
                ));
                let raw = JerkLimits {
                    velocity: x[0],
                    acceleration: x[1],
                    jerk: x[2],
                };
                assert!(JerkLimited::new(1.0, raw).is_err());
                assert!(raw.min_duration(1.0).is_err());
            }
        }
        assert_eq!(l.min_duration(0.0), Ok(0.0));
        assert!(l.min_duration(f64::NAN).is_err());
    }

    #[test]
    fn nan_time_gives_the_start_state() {
        let p = JerkLimited::new(1.0f32, JerkLimits::new(1.0, 1.0, 1.0).unwrap()).unwrap();
        assert_eq!(p.sample(f32::NAN), rest(0.0));
        assert_eq!(p.sample(f32::INFINITY), rest(1.0));
        assert_eq!(p.sample(f32::NEG_INFINITY), rest(0.0));
    }
}
