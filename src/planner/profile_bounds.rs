//! What a motion profile's peaks say about `ṡ` and `s̈` on a short interval: the proofs'
//! common starting point ([model: certified margin](crate::model#certified-margin)).

use crate::profile::Profile;
use crate::scalar::{c, Real};

/// A profile's largest `|ṡ|`, `|s̈|` and `|s⃛|` (infinite where the profile steps: the linear
/// baseline's velocity, the trapezoid's acceleration).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ProfilePeaks<T> {
    pub(crate) s1: T,
    pub(crate) s2: T,
    pub(crate) s3: T,
}

/// Bounds on the profile over an interval around a midpoint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct OnInterval<T> {
    /// `|ṡ|` at most.
    pub(crate) sd: T,
    /// `|s̈|` at most.
    pub(crate) sdd: T,
    /// How far `s̈` can be from its midpoint value.
    pub(crate) dsdd: T,
}

impl<T: Real> ProfilePeaks<T> {
    /// The peaks of `profile`, at its own period.
    pub(crate) fn of<P: Profile<T>>(profile: &P) -> Self {
        ProfilePeaks {
            s1: profile.peak_velocity(),
            s2: profile.peak_acceleration(),
            s3: profile.peak_jerk(),
        }
    }

    /// Whether the velocity steps (infinite `s2`): the linear baseline.
    pub(crate) fn velocity_steps(&self) -> bool {
        !self.s2.is_finite()
    }

    /// Whether `s̈` is continuous with a finite jerk peak.
    pub(crate) fn smooth(&self) -> bool {
        self.s2.is_finite() && self.s3.is_finite()
    }

    /// The profile within `h` of a midpoint where `|ṡ| = sd_m` and `|s̈| = sdd_m`, by Taylor's
    /// theorem with the next derivative's peak, never above the peaks themselves.
    ///
    /// A profile whose velocity steps (infinite `s2`) moves at a constant rate between its steps,
    /// which is what is bounded here: `ṡ ≤ s1`, `s̈ = 0` (the step itself is not a motion a
    /// joint can follow; the planner treats it at the two ends). Where the acceleration steps
    /// (infinite `s3`), `s̈` is bounded by its peak alone.
    pub(crate) fn on_interval(&self, sd_m: T, sdd_m: T, h: T) -> OnInterval<T> {
        let (s1, s2, s3) = (self.s1, self.s2, self.s3);
        let (sd_m, sdd_m) = (sd_m.abs(), sdd_m.abs());
        if self.velocity_steps() {
            return OnInterval {
                sd: s1,
                sdd: T::zero(),
                dsdd: sdd_m,
            };
        }
        let first = sd_m + h * s2;
        if !self.smooth() {
            return OnInterval {
                sd: s1.min(first),
                sdd: s2,
                dsdd: s2 + sdd_m,
            };
        }
        let second = sd_m + h * sdd_m + h * h / c::<T>(2.0) * s3;
        OnInterval {
            sd: s1.min(first).min(second),
            sdd: s2.min(sdd_m + h * s3),
            dsdd: (h * s3).min(s2 + sdd_m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::{JerkLimited, JerkLimits, Linear, PaperSCurve, Quintic, Trapezoidal};

    /// The bounds on random intervals of `profile`, against its samples on the interval.
    fn check_holds<P: Profile<f64>>(profile: &P, seed: u64) {
        let peaks = ProfilePeaks::of(profile);
        let steps = peaks.s2.is_infinite();
        let span = profile.duration();
        let mut seed = seed;
        let mut draw = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let h = 0.3 * span * draw() * draw();
            let m = h + (span - 2.0 * h) * draw();
            let mid = profile.sample(m);
            let b = peaks.on_interval(mid.velocity, mid.acceleration, h);
            let (mut sd, mut sdd, mut dsdd) = (0.0f64, 0.0f64, 0.0f64);
            for k in 0..=400 {
                let t = m - h + 2.0 * h * k as f64 / 400.0;
                // A stepping velocity is bounded between its steps, which sit at the ends.
                if steps && (t <= 0.0 || t >= span) {
                    continue;
                }
                let x = profile.sample(t);
                sd = sd.max(x.velocity.abs());
                sdd = sdd.max(x.acceleration.abs());
                dsdd = dsdd.max((x.acceleration - mid.acceleration).abs());
            }
            let tol = 1e-12 * (1.0 + peaks.s1);
            assert!(sd <= b.sd + tol, "{sd} above {b:?} at {m} ± {h}");
            assert!(sdd <= b.sdd + tol, "{sdd} above {b:?} at {m} ± {h}");
            assert!(dsdd <= b.dsdd + tol, "{dsdd} above {b:?} at {m} ± {h}");
        }
    }

    /// The bounds hold on random intervals of every kind of profile: smooth, with stepping
    /// acceleration, with stepping velocity.
    #[test]
    fn the_interval_bounds_hold_for_every_profile() {
        check_holds(&Quintic::new(1.0).unwrap(), 1);
        check_holds(&PaperSCurve::new(2.0, 0.5).unwrap(), 2);
        let limits = JerkLimits::new(1.5, 4.0, 30.0).unwrap();
        check_holds(&JerkLimited::new(1.0, limits).unwrap(), 3);
        check_holds(&Trapezoidal::new(1.0, 0.25).unwrap(), 4);
        check_holds(&Linear::new(1.0).unwrap(), 5);
    }

    /// On a tiny interval of a smooth profile the bounds are the midpoint values: `|ṡ|` to
    /// second order in the half-width, `|s̈|` to first; how far `s̈` moves is the jerk's peak
    /// times the half-width.
    #[test]
    fn on_a_tiny_interval_the_bounds_are_the_midpoint_values() {
        let quintic = Quintic::<f64>::new(1.0).unwrap();
        let peaks = ProfilePeaks::of(&quintic);
        let h = 1e-4f64;
        for m in [0.1, 0.3, 0.5, 0.8] {
            let mid = quintic.sample(m);
            let b = peaks.on_interval(mid.velocity, mid.acceleration, h);
            let sd = [m - h, m + h]
                .map(|t| quintic.sample(t).velocity.abs())
                .into_iter()
                .fold(mid.velocity.abs(), f64::max);
            assert!((b.sd - sd).abs() <= h * h * peaks.s3, "{b:?} {sd} at {m}");
            assert!(
                (b.sdd - mid.acceleration.abs()).abs() <= h * peaks.s3 * (1.0 + 1e-12),
                "{b:?} at {m}"
            );
            assert_eq!(b.dsdd, h * peaks.s3);
        }
        // Where the acceleration steps, s̈ is bounded by its peak; where the velocity steps,
        // the velocity between the steps is the peak and s̈ is zero.
        let trapezoid = Trapezoidal::<f64>::new(1.0, 0.25).unwrap();
        let b = ProfilePeaks::of(&trapezoid).on_interval(0.0, 0.0, h);
        assert_eq!(
            (b.sd, b.sdd),
            (
                h * trapezoid.peak_acceleration(),
                trapezoid.peak_acceleration()
            )
        );
        let linear = Linear::<f64>::new(1.0).unwrap();
        let b = ProfilePeaks::of(&linear).on_interval(1.0, 0.0, h);
        assert_eq!((b.sd, b.sdd, b.dsdd), (1.0, 0.0, 0.0));
    }
}
