//! A jerk-limited stop along the path: from a moving state (ṡ₀, s̈₀) to rest, with bounded
//! jerk. [`PostureController::abort`](crate::control::PostureController::abort) uses it.

use crate::error::{f64_of, Error};
use crate::profile::{rest, ProfileSample};
use crate::scalar::{c, Real};

/// A stop of the path parameter s from velocity ṡ₀ ≥ 0 and acceleration s̈₀ to rest
/// (ṡ = s̈ = 0), with jerk of magnitude at most [`JerkLimitedStop::peak_jerk`].
///
/// The stop is the minimum-distance one for its jerk bound J: jerk −J until the acceleration
/// reaches −a_p, then +J until ṡ and s̈ reach zero together, with
/// `a_p = √(J·ṡ₀ + s̈₀²/2)`. When the body already decelerates so hard that releasing it at J
/// would reverse the motion (`s̈₀ < 0` and `J·ṡ₀ < s̈₀²/2`), the stop is a single phase of jerk
/// `s̈₀²/(2·ṡ₀)`, the smallest that stops without going backwards; the peak jerk then exceeds
/// J, and no stop with jerk J exists. s never decreases.
///
/// Positions are displacements from the start of the stop; outside `[0, duration]` a sample
/// clamps to the start or the rest state, and a NaN time gives the start state.
///
/// # Example
/// ```
/// use hexapose::approx::assert_relative_eq;
/// use hexapose::profile::JerkLimitedStop;
/// // Moving at 0.5 /s and still accelerating at 1 /s², stopped with jerk 8 /s³.
/// let stop = JerkLimitedStop::new(0.5, 1.0, 8.0)?;
/// let end = stop.sample(stop.duration());
/// assert_relative_eq!(end.velocity, 0.0, epsilon = 1e-12);
/// assert_relative_eq!(end.acceleration, 0.0, epsilon = 1e-12);
/// assert_relative_eq!(end.position, stop.distance(), epsilon = 1e-12);
/// assert_eq!(stop.peak_jerk(), 8.0);
/// # Ok::<(), hexapose::Error>(())
/// ```
///
/// With the `serde` feature it serialises as the three values it was built from (`velocity`,
/// `acceleration`, `jerk`) and deserialises through [`JerkLimitedStop::new`], so a loaded stop
/// has the checks and the phases a built one has.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "StopParams<T>",
        into = "StopParams<T>",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct JerkLimitedStop<T> {
    /// The jerk bound it was built with.
    jerk: T,
    v0: T,
    a0: T,
    /// Jerk magnitude of the first (braking) phase and its duration.
    j1: T,
    d1: T,
    /// Jerk magnitude of the second (releasing) phase and its duration.
    j2: T,
    d2: T,
    /// State at the knot between the phases.
    s1: T,
    v1: T,
    a1: T,
    distance: T,
}

/// The serialised form of a [`JerkLimitedStop`]: what [`JerkLimitedStop::new`] takes.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct StopParams<T> {
    velocity: T,
    acceleration: T,
    jerk: T,
}

#[cfg(feature = "serde")]
impl<T: Real> From<JerkLimitedStop<T>> for StopParams<T> {
    fn from(s: JerkLimitedStop<T>) -> Self {
        StopParams {
            velocity: s.v0,
            acceleration: s.a0,
            jerk: s.jerk,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real> TryFrom<StopParams<T>> for JerkLimitedStop<T> {
    type Error = Error;
    fn try_from(p: StopParams<T>) -> Result<Self, Error> {
        JerkLimitedStop::new(p.velocity, p.acceleration, p.jerk)
    }
}

impl<T: Real> JerkLimitedStop<T> {
    /// The stop from velocity `velocity` (≥ 0; a negative value is taken as 0) and
    /// acceleration `acceleration`, with jerk bound `jerk` (> 0).
    ///
    /// A body at rest or with `velocity = 0` and `acceleration ≤ 0` is stopped at once (zero
    /// duration).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite velocity or acceleration, or a jerk that is
    /// not positive and finite.
    pub fn new(velocity: T, acceleration: T, jerk: T) -> Result<Self, Error> {
        let bad = |name, value: T| Error::InvalidParameter {
            name,
            reason: "must be finite",
            value: f64_of(value),
        };
        if !velocity.is_finite() {
            return Err(bad("stop velocity", velocity));
        }
        if !acceleration.is_finite() {
            return Err(bad("stop acceleration", acceleration));
        }
        if !jerk.is_finite() || jerk <= T::zero() {
            return Err(Error::InvalidParameter {
                name: "stop jerk",
                reason: "must be positive and finite",
                value: f64_of(jerk),
            });
        }
        let v0 = velocity.max(T::zero());
        let a0 = acceleration;
        let zero = T::zero();
        if v0 <= zero && a0 <= zero {
            return Ok(Self::at_rest(jerk));
        }
        let two = c::<T>(2.0);
        let ap2 = jerk * v0 + a0 * a0 / two;
        let (j1, d1, j2, d2) = if a0 >= zero || a0 * a0 <= ap2 {
            let ap = ap2.sqrt();
            (jerk, (a0 + ap) / jerk, jerk, ap / jerk)
        } else {
            // Releasing the deceleration at `jerk` would reverse: release it just fast enough.
            let j = a0 * a0 / (two * v0);
            (zero, zero, j, -a0 / j)
        };
        let six = c::<T>(6.0);
        let s1 = v0 * d1 + a0 * d1 * d1 / two - j1 * d1 * d1 * d1 / six;
        let v1 = v0 + a0 * d1 - j1 * d1 * d1 / two;
        let a1 = a0 - j1 * d1;
        let s2 = v1 * d2 + a1 * d2 * d2 / two + j2 * d2 * d2 * d2 / six;
        Ok(JerkLimitedStop {
            jerk,
            v0,
            a0,
            j1,
            d1,
            j2,
            d2,
            s1,
            v1,
            a1,
            distance: s1 + s2,
        })
    }

    /// The stop from `velocity` and `acceleration` that travels at most `max_distance`: the
    /// stop of [`JerkLimitedStop::new`] with jerk `jerk` if it is short enough, otherwise with
    /// the smallest larger jerk (found by bisection, to a relative 1e-12) whose stop fits. The
    /// controller uses it so that an abort near the end of the path ends at s = 1, not past it.
    ///
    /// # Errors
    /// Those of [`JerkLimitedStop::new`], and [`Error::InvalidParameter`] for a NaN
    /// `max_distance`.
    ///
    /// # Example
    /// ```
    /// use hexapose::profile::JerkLimitedStop;
    /// let free = JerkLimitedStop::new(0.5, 0.0, 8.0)?;
    /// let short = JerkLimitedStop::within(0.5, 0.0, 8.0, free.distance() / 2.0)?;
    /// assert!(short.distance() <= free.distance() / 2.0);
    /// assert!(short.peak_jerk() > 8.0);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn within(velocity: T, acceleration: T, jerk: T, max_distance: T) -> Result<Self, Error> {
        if max_distance.partial_cmp(&T::zero()).is_none() {
            return Err(Error::InvalidParameter {
                name: "stop distance",
                reason: "must not be NaN",
                value: f64::NAN,
            });
        }
        let free = Self::new(velocity, acceleration, jerk)?;
        if free.distance <= max_distance {
            return Ok(free);
        }
        if max_distance <= T::zero() {
            return Ok(Self::at_rest(jerk));
        }
        // The distance falls towards zero as the jerk grows: bracket, then bisect.
        let two = c::<T>(2.0);
        let mut lo = jerk;
        let mut hi = jerk * two;
        let mut best = Self::at_rest(jerk);
        let mut found = false;
        for _ in 0..400 {
            let s = Self::new(velocity, acceleration, hi)?;
            if s.distance <= max_distance {
                best = s;
                found = true;
                break;
            }
            lo = hi;
            hi *= two;
            if !hi.is_finite() {
                break;
            }
        }
        if !found {
            return Ok(Self::at_rest(jerk));
        }
        let tol = c::<T>(1e-12);
        for _ in 0..200 {
            if hi - lo <= tol * hi {
                break;
            }
            let mid = (lo + hi) / two;
            let s = Self::new(velocity, acceleration, mid)?;
            if s.distance <= max_distance {
                hi = mid;
                best = s;
            } else {
                lo = mid;
            }
        }
        Ok(best)
    }

    /// The stop of a body already at rest (zero duration), for the jerk bound `jerk`.
    fn at_rest(jerk: T) -> Self {
        let z = T::zero();
        JerkLimitedStop {
            jerk,
            v0: z,
            a0: z,
            j1: z,
            d1: z,
            j2: z,
            d2: z,
            s1: z,
            v1: z,
            a1: z,
            distance: z,
        }
    }

    /// How long the stop takes (s).
    pub fn duration(&self) -> T {
        self.d1 + self.d2
    }

    /// How far s travels before it rests.
    pub fn distance(&self) -> T {
        self.distance
    }

    /// The largest |s⃛| of the stop (1/s³).
    pub fn peak_jerk(&self) -> T {
        self.j1.max(self.j2)
    }

    /// The largest deceleration −s̈ reached (1/s²); zero when the stop never decelerates.
    pub fn peak_deceleration(&self) -> T {
        (-self.a1).max(T::zero())
    }

    /// The displacement, velocity, acceleration and jerk `t` seconds into the stop.
    pub fn sample(&self, t: T) -> ProfileSample<T> {
        let two = c::<T>(2.0);
        let six = c::<T>(6.0);
        let cubic = |s: T, v: T, a: T, j: T, u: T| ProfileSample {
            position: s + v * u + a * u * u / two + j * u * u * u / six,
            velocity: v + a * u + j * u * u / two,
            acceleration: a + j * u,
            jerk: j,
        };
        // `!(t > 0)` is true for NaN as well as for t ≤ 0.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(t > T::zero()) {
            let jerk = if self.d1 > T::zero() {
                -self.j1
            } else {
                self.j2
            };
            return ProfileSample {
                position: T::zero(),
                velocity: self.v0,
                acceleration: self.a0,
                jerk: if self.duration() > T::zero() {
                    jerk
                } else {
                    T::zero()
                },
            };
        }
        if t >= self.duration() {
            return rest(self.distance);
        }
        if t < self.d1 {
            cubic(T::zero(), self.v0, self.a0, -self.j1, t)
        } else {
            let mut s = cubic(self.s1, self.v1, self.a1, self.j2, t - self.d1);
            // Rounding must not let s run backwards just before the end.
            s.velocity = s.velocity.max(T::zero());
            s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(stop: &JerkLimitedStop<f64>, v0: f64, a0: f64) {
        let n = 2000;
        let d = stop.duration();
        let first = stop.sample(0.0);
        assert_eq!((first.velocity, first.acceleration), (v0.max(0.0), a0));
        let mut prev = stop.sample(0.0);
        for k in 1..=n {
            let t = d * k as f64 / n as f64;
            let s = stop.sample(t);
            assert!(s.position >= prev.position - 1e-15, "s went back at {t}");
            assert!(s.velocity >= 0.0);
            assert!(s.jerk.abs() <= stop.peak_jerk());
            // Continuity of velocity and acceleration.
            let h = d / n as f64;
            let amax = a0.abs().max(stop.peak_deceleration());
            assert!((s.acceleration - prev.acceleration).abs() <= stop.peak_jerk() * h * 1.000_001);
            assert!((s.velocity - prev.velocity).abs() <= amax * h * 1.000_001 + 1e-15);
            prev = s;
        }
        let end = stop.sample(d);
        assert!(end.velocity.abs() < 1e-12 && end.acceleration.abs() < 1e-12);
        // The last phase ends exactly at rest.
        let just = stop.sample(d * (1.0 - 1e-12));
        assert!(just.velocity.abs() < 1e-9 && just.acceleration.abs() < 1e-9);
        assert!((just.position - stop.distance()).abs() < 1e-9);
    }

    #[test]
    fn stops_from_every_kind_of_state() {
        for &(v0, a0) in &[
            (0.5, 1.0),
            (0.5, 0.0),
            (0.72, 0.0),
            (0.3, -1.0),
            (0.01, -2.0), // single phase: braking too hard to release at J
            (0.0, 2.4),
            (1e-9, 0.0),
        ] {
            let stop = JerkLimitedStop::new(v0, a0, 8.0).unwrap();
            check(&stop, v0, a0);
            if a0 >= 0.0 || a0 * a0 <= 2.0 * 8.0 * v0 {
                assert_eq!(stop.peak_jerk(), 8.0);
            } else {
                assert!((stop.peak_jerk() - a0 * a0 / (2.0 * v0)).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn paper_peak_velocity_stop_decelerates_like_the_paper() {
        // From the S-curve's cruise (ṡ = A·T_a² = 0.72), jerk A = 8 reaches a_p = 2.4 = A·T_a.
        let stop = JerkLimitedStop::<f64>::new(0.72, 0.0, 8.0).unwrap();
        assert!((stop.peak_deceleration() - 2.4).abs() < 1e-12);
        assert!((stop.duration() - 0.6).abs() < 1e-12);
        assert!((stop.distance() - 0.216).abs() < 1e-12);
    }

    #[test]
    fn rest_and_reversing_states_stop_at_once() {
        for &(v0, a0) in &[(0.0, 0.0), (0.0, -1.0), (-0.1, 0.0)] {
            let stop = JerkLimitedStop::new(v0, a0, 8.0).unwrap();
            assert_eq!(stop.duration(), 0.0);
            assert_eq!(stop.distance(), 0.0);
        }
    }

    #[test]
    fn within_shortens_the_stop_by_raising_the_jerk() {
        for &(v0, a0) in &[(0.5, 1.0), (0.4, -0.5), (0.72, 0.0)] {
            let free = JerkLimitedStop::new(v0, a0, 8.0).unwrap();
            for frac in [1.5, 0.9, 0.5, 0.1] {
                let d = free.distance() * frac;
                let s = JerkLimitedStop::within(v0, a0, 8.0, d).unwrap();
                assert!(s.distance() <= d + 1e-15);
                if frac < 1.0 {
                    assert!(s.peak_jerk() > 8.0);
                    assert!(s.distance() > d * (1.0 - 1e-6), "{} vs {d}", s.distance());
                } else {
                    assert_eq!(s, free);
                }
                check(&s, v0, a0);
            }
        }
        let none = JerkLimitedStop::within(0.5, 0.0, 8.0, 0.0).unwrap();
        assert_eq!(none.duration(), 0.0);
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        assert!(JerkLimitedStop::new(f64::NAN, 0.0, 8.0).is_err());
        assert!(JerkLimitedStop::new(0.1, f64::INFINITY, 8.0).is_err());
        assert!(JerkLimitedStop::new(0.1, 0.0, 0.0).is_err());
        assert!(JerkLimitedStop::new(0.1, 0.0, f64::NAN).is_err());
        assert!(JerkLimitedStop::within(0.1, 0.0, 8.0, f64::NAN).is_err());
        let s = JerkLimitedStop::new(0.1, 0.0, 8.0).unwrap();
        assert_eq!(s.sample(f64::NAN).position, 0.0);
    }

    #[test]
    fn works_in_f32() {
        let s = JerkLimitedStop::<f32>::new(0.5, 0.3, 8.0).unwrap();
        let end = s.sample(s.duration());
        assert_eq!(end.velocity, 0.0);
        assert!((end.position - s.distance()).abs() < 1e-6);
    }

    /// A stop serialises as what `new` takes and loads through `new`: equal to the stop built
    /// from the same values (those of `within` too), and refused where `new` refuses. Before,
    /// its phases loaded as given, a negative jerk and all.
    #[cfg(feature = "serde")]
    #[test]
    fn a_loaded_stop_is_the_one_new_builds() {
        use serde_json::json;
        let stops = [
            JerkLimitedStop::new(0.5, 1.0, 8.0).unwrap(),
            JerkLimitedStop::new(0.01, -2.0, 8.0).unwrap(),
            JerkLimitedStop::new(-0.1, 0.0, 8.0).unwrap(),
            JerkLimitedStop::within(0.5, 0.0, 8.0, 0.01).unwrap(),
            JerkLimitedStop::within(0.5, 0.0, 8.0, 0.0).unwrap(),
        ];
        for stop in stops {
            let value = serde_json::to_value(stop).unwrap();
            let keys: std::vec::Vec<_> = value.as_object().unwrap().keys().cloned().collect();
            assert_eq!(keys, ["acceleration", "jerk", "velocity"]);
            let back: JerkLimitedStop<f64> = serde_json::from_value(value).unwrap();
            assert_eq!(back, stop);
        }
        let built = JerkLimitedStop::new(0.5, 1.0, 8.0).unwrap();
        let loaded: JerkLimitedStop<f64> =
            serde_json::from_value(json!({"velocity": 0.5, "acceleration": 1.0, "jerk": 8.0}))
                .unwrap();
        assert_eq!(loaded, built);
        for jerk in [-8.0, 0.0] {
            let v = json!({"velocity": 0.5, "acceleration": 1.0, "jerk": jerk});
            let err = serde_json::from_value::<JerkLimitedStop<f64>>(v).unwrap_err();
            assert!(err.to_string().contains("stop jerk"), "{err}");
        }
    }
}
