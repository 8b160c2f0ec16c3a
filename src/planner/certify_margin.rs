//! Proof that the stability margin, inertial term included, stays at or above its threshold
//! *between* the instants where it is evaluated ([model: certified margin](crate::model#certified-margin)).
//!
//! The margin is the signed distance from the pressure centre `p` to the support polygon's
//! boundary, which moves by at most `|p(t) − p(t_m)|` when `p` does (a distance is
//! 1-Lipschitz). So on an interval of half-width `h` around `t_m` the margin is at least
//! `margin(t_m) − δ`, where `δ` bounds how far `p = com − N/D` (with `N = f·h_c + n × ḣ`,
//! `D = n·f`) can move within `h` of `t_m`. `δ` is built term by term from the values at
//! `t_m` and bounds on how far each ingredient can move:
//!
//! - the path parameter moves by at most `h·ṡ_max`, so the body turns by at most
//!   `θ = |ΔE|₁·h·ṡ_max` (its angular velocity is at most `|ΔE|₁·|ṡ|`) and its origin moves by
//!   at most `|Δc|·h·ṡ_max`;
//! - the world angular velocity `ω = Σ u_k·Ė_k` is a sum of unit axes `u_k` that turn at most at
//!   `|ω|`, so `|ω| ≤ w·ṡ`, `|ω̇| ≤ w·|s̈| + w²·ṡ²` and
//!   `|ω̈| ≤ w·|s⃛| + 3w²·|ṡ|·|s̈| + 2w³·|ṡ|³` with `w = |ΔE|₁`; `ω` and `ω̇` move by at most
//!   `h` times the next bound (or by the sum of the two magnitudes, whichever is smaller);
//! - the rotated CoM offset and inertia move by at most `θ·|c_off|` and `2θ·‖I‖`;
//! - products and the quotient `N/D` follow by the triangle inequality, as long as `|D|`
//!   cannot reach zero on the interval (otherwise the bound is infinite and the interval is
//!   halved).
//!
//! `ṡ`, `s̈`, `s⃛` on the interval are bounded by their midpoint values and the profile's peaks
//! (`|ṡ(t)| ≤ min(ṡ_peak, |ṡ(t_m)| + h·s̈_peak)`, and so on). A profile whose velocity steps
//! (the linear baseline) has infinite accelerations at its steps, which no margin includes:
//! its margin is proven between the steps, where `s̈ = 0`. A profile whose acceleration steps
//! (the trapezoid) has no jerk bound, so its `s̈` is bounded by its peak on every interval.

use nalgebra::Vector3;

use crate::error::Error;
use crate::planner::certify::turn_rate_bound;
use crate::planner::profile_bounds::{OnInterval, ProfilePeaks};
use crate::profile::{AttitudeTrajectory, Profile};
use crate::scalar::{c, Real};
use crate::stability::{pressure_parts, BodyMotion, MassProperties, Plane, PressureParts};

/// The bounds on a plan's body motion at its period that the pressure centre's drift rests on.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MotionBounds<T> {
    /// The profile's largest `|ṡ|` (1/s), `|s̈|` (1/s², infinite when the velocity steps) and
    /// `|s⃛|` (1/s³, infinite when the acceleration steps).
    profile: ProfilePeaks<T>,
    /// `|ΔE|₁` (rad per unit of s).
    turn: T,
    /// `|Δc|` (m per unit of s).
    shift: T,
    /// `|c_off|`, the CoM's distance from the body origin (m).
    offset: T,
    /// The inertia's Frobenius norm, at least its largest principal moment (kg·m²).
    inertia: T,
    /// The body's mass (kg).
    mass: T,
}

/// The body's state at an interval's midpoint: the profile's rates there, the world angular
/// velocity and acceleration, and the pressure centre's terms.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MidState<T: Real> {
    /// `ṡ(t_m)` (1/s).
    pub(crate) sd: T,
    /// `s̈(t_m)` (1/s²).
    pub(crate) sdd: T,
    /// `ω(t_m)` (rad/s).
    pub(crate) omega: Vector3<T>,
    /// `ω̇(t_m)` (rad/s²).
    pub(crate) omega_dot: Vector3<T>,
    /// The pressure centre and its terms at `t_m`.
    pub(crate) parts: PressureParts<T>,
}

impl<T: Real> MidState<T> {
    /// The state at time `t` (clamped to the trajectory) of a body of `mass` under gravity `g`
    /// (m/s²), its pressure centre on `plane`.
    pub(crate) fn at<P: Profile<T>>(
        trajectory: &AttitudeTrajectory<T, P>,
        plane: &Plane<T>,
        mass: &MassProperties<T>,
        g: T,
        t: T,
    ) -> Result<Self, Error> {
        let sample = trajectory.sample(t.clamp(T::zero(), trajectory.duration()));
        let (rotation, omega, omega_dot) =
            sample.attitude.motion(&sample.rate, &sample.acceleration);
        let motion = BodyMotion {
            rotation,
            position: sample.position,
            omega,
            omega_dot,
            acceleration: sample.linear_acceleration,
        };
        Ok(MidState {
            sd: sample.path.velocity,
            sdd: sample.path.acceleration,
            omega,
            omega_dot,
            parts: pressure_parts(plane, mass, &motion, g)?,
        })
    }
}

impl<T: Real> MotionBounds<T> {
    /// The bounds of `trajectory` (at its own period) carrying a body of `mass`.
    pub(crate) fn of<P: Profile<T>>(
        trajectory: &AttitudeTrajectory<T, P>,
        mass: &MassProperties<T>,
    ) -> Self {
        let profile = trajectory.profile();
        let path = trajectory.path();
        MotionBounds {
            profile: ProfilePeaks::of(profile),
            turn: turn_rate_bound(&path.delta()),
            shift: path.translation().norm(),
            offset: mass.com_offset.norm(),
            inertia: mass.inertia.norm(),
            mass: mass.mass,
        }
    }

    /// How far the pressure centre can be from `mid.parts.point` anywhere within `h` (s) of
    /// the midpoint (m), rounded up; infinite when the normal force could reach zero there.
    pub(crate) fn pressure_drift(&self, mid: &MidState<T>, h: T) -> T {
        let inf = T::max_value().unwrap_or(T::one()) * c::<T>(2.0);
        let s3 = self.profile.s3;
        let (steps, smooth) = (self.profile.velocity_steps(), self.profile.smooth());
        // The profile on the interval: |ṡ| at most sd, |s̈| at most sdd, s̈ moves by at most dsdd.
        let OnInterval { sd, sdd, dsdd } = self.profile.on_interval(mid.sd, mid.sdd, h);
        let ds = h * sd;
        // The body's turn and angular motion.
        let w = self.turn;
        let theta = w * ds;
        let w1 = w * sd;
        let w2 = w * sdd + w * w * sd * sd;
        let (om, omd) = (mid.omega.norm(), mid.omega_dot.norm());
        let d_omega = if steps {
            w1 + om
        } else {
            (h * w2).min(w1 + om)
        };
        let d_omega_dot = if smooth {
            let two: T = c(2.0);
            let three: T = c(3.0);
            let w3 = w * s3 + three * w * w * sd * sdd + two * w * w * w * sd * sd * sd;
            (h * w3).min(w2 + omd)
        } else {
            w2 + omd
        };
        // The CoM and its acceleration a = c̈ + ω̇ × b + ω × (ω × b), b = R·c_off.
        let beta = self.offset;
        let db = theta * beta;
        let d_com = self.shift * ds + db;
        let d_acc = self.shift * dsdd
            + d_omega_dot * beta
            + omd * db
            + d_omega * beta * (w1 + om)
            + om * om * db;
        let d_force = self.mass * d_acc;
        // ḣ = I_W·ω̇ + ω × (I_W·ω), I_W = R·I·Rᵀ.
        let iota = self.inertia;
        let d_inertia = c::<T>(2.0) * theta * iota;
        let d_h_dot = d_inertia * (omd + d_omega_dot)
            + iota * d_omega_dot
            + d_omega * iota * w1
            + om * (d_inertia * w1 + iota * d_omega);
        // N = f·h_c + n × ḣ, D = n·f, p = com − N/D.
        let parts = &mid.parts;
        let d_height = d_com;
        let d_num =
            d_force * (parts.height.abs() + d_height) + parts.force.norm() * d_height + d_h_dot;
        let den = parts.normal_force.abs();
        if d_force >= den || !d_force.is_finite() {
            return inf;
        }
        let drift = d_com + (d_num + parts.numerator.norm() * d_force / den) / (den - d_force);
        let grow = T::one() + c::<T>(64.0) * T::default_epsilon();
        if drift.is_finite() {
            drift * grow
        } else {
            inf
        }
    }
}

#[cfg(test)]
mod tests {
    //! The drift bound held against the pressure centre's largest distance from its midpoint
    //! value found by sampling the interval densely: never below it, for random maneuvers,
    //! bodies and intervals with every profile; and shrinking with the interval.
    use super::*;
    use crate::attitude::Attitude;
    use crate::mapping::BodyPose;
    use crate::profile::{AnyProfile, AttitudePath};
    use nalgebra::{Matrix3, Vector3};
    use proptest::prelude::*;

    fn profile(kind: u8, period: f64) -> AnyProfile<f64> {
        match kind % 6 {
            0 => AnyProfile::paper(),
            1 => AnyProfile::jerk_limited(0.9, 2.5, 20.0).unwrap(),
            2 => AnyProfile::trapezoidal(period).unwrap(),
            3 => AnyProfile::linear(period).unwrap(),
            4 => AnyProfile::quintic(period).unwrap(),
            _ => AnyProfile::septic(period).unwrap(),
        }
    }

    struct Case {
        trajectory: AttitudeTrajectory<f64, AnyProfile<f64>>,
        mass: MassProperties<f64>,
        plane: Plane<f64>,
    }

    #[allow(clippy::too_many_arguments)]
    fn case(
        kind: u8,
        period: f64,
        start: [f64; 3],
        turn: [f64; 3],
        shift: [f64; 3],
        offset: [f64; 3],
        tilt: f64,
    ) -> Case {
        let pose = |p: [f64; 3], e: [f64; 3]| BodyPose {
            position: Vector3::from(p),
            attitude: Attitude::new(e[0], e[1], e[2]),
        };
        let path = AttitudePath::between(
            pose([0.0; 3], start),
            pose(
                shift,
                [start[0] + turn[0], start[1] + turn[1], start[2] + turn[2]],
            ),
        )
        .unwrap();
        let trajectory = AttitudeTrajectory::along(path, profile(kind, period)).unwrap();
        let mass = MassProperties {
            mass: 2.5,
            inertia: Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.04),
            com_offset: Vector3::from(offset),
        };
        let normal = Vector3::new(tilt, 0.0, 1.0).normalize();
        let plane = Plane::new(normal, Vector3::new(0.0, 0.0, -0.12)).unwrap();
        Case {
            trajectory,
            mass,
            plane,
        }
    }

    impl Case {
        fn state(&self, t: f64) -> MidState<f64> {
            MidState::at(&self.trajectory, &self.plane, &self.mass, 9.81, t).unwrap()
        }

        /// The largest |p(t) − p(t_m)| over `k` instants spread over [t_m − h, t_m + h].
        fn sampled_drift(&self, tm: f64, h: f64, k: usize) -> f64 {
            let pm = self.state(tm).parts.point;
            (0..=k)
                .map(|i| tm - h + 2.0 * h * i as f64 / k as f64)
                .filter(|t| (0.0..=self.trajectory.duration()).contains(t))
                .map(|t| (self.state(t).parts.point - pm).norm())
                .fold(0.0, f64::max)
        }

        fn bound(&self, tm: f64, h: f64) -> f64 {
            MotionBounds::of(&self.trajectory, &self.mass).pressure_drift(&self.state(tm), h)
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn the_drift_bound_is_never_below_the_sampled_drift(
            kind in 0u8..6,
            period in 0.3f64..3.0,
            start in prop::array::uniform3(-0.3f64..0.3),
            turn in prop::array::uniform3(-0.6f64..0.6),
            shift in prop::array::uniform3(-0.04f64..0.04),
            offset in prop::array::uniform3(-0.03f64..0.03),
            tilt in -0.2f64..0.2,
            at in 0.0f64..1.0,
            width in 0.0005f64..0.2,
        ) {
            let c = case(kind, period, start, turn, shift, offset, tilt);
            let duration = c.trajectory.duration();
            let (tm, h) = (at * duration, width * duration);
            let sampled = c.sampled_drift(tm, h, 400);
            let bound = c.bound(tm, h);
            prop_assert!(sampled <= bound, "sampled {sampled} above the bound {bound}");
        }
    }

    #[test]
    fn the_drift_bound_shrinks_with_the_interval_for_a_smooth_profile() {
        // The paper's S-curve, a turn and a shift with an offset CoM: halving the interval
        // about halves the bound (it is linear in h to first order), and it approaches the
        // sampled drift within a small factor.
        let c = case(
            0,
            2.0,
            [0.1, -0.05, 0.02],
            [0.3, 0.25, -0.2],
            [0.01, -0.02, 0.015],
            [0.01, 0.02, -0.01],
            0.1,
        );
        let tm = 0.37 * c.trajectory.duration();
        let mut last = c.bound(tm, 0.08);
        for k in 1..8 {
            let h = 0.08 / f64::from(1 << k);
            let b = c.bound(tm, h);
            assert!(b < 0.55 * last, "h = {h}: {b} against {last}");
            assert!(b < 20.0 * c.sampled_drift(tm, h, 64), "h = {h}: {b}");
            last = b;
        }
    }

    #[test]
    fn a_profile_whose_velocity_steps_is_bounded_between_its_steps() {
        // The linear baseline carrying the body sideways, no turn, a centred CoM on level
        // ground: s̈ = 0 between the steps, so the pressure centre moves with the CoM, at
        // |Δc|·ṡ. The bound counts that move twice (once in the CoM, once through its height,
        // which it cannot tell stays level), and nothing else.
        let c = case(3, 1.5, [0.0; 3], [0.0; 3], [0.02, 0.01, 0.0], [0.0; 3], 0.0);
        let (tm, h) = (0.7, 0.1);
        let sampled = c.sampled_drift(tm, h, 400);
        let bound = c.bound(tm, h);
        assert!(sampled > 0.0);
        assert!(
            sampled <= bound && bound <= 2.0 * sampled * (1.0 + 1e-9),
            "{sampled} {bound}"
        );
        // With a turn the bound covers the jump of ω at the first step too.
        let c = case(
            3,
            1.5,
            [0.0; 3],
            [0.3, 0.1, 0.0],
            [0.0; 3],
            [0.01, 0.0, 0.0],
            0.0,
        );
        let (tm, h) = (0.05, 0.05);
        assert!(c.sampled_drift(tm, h, 400) <= c.bound(tm, h));
    }

    #[test]
    fn a_force_that_could_vanish_has_no_bound() {
        // A fast quintic lowering the body by half a metre: over a long interval around its
        // midpoint the body could accelerate downwards at more than g, where the normal force
        // is zero, so no drift can be bounded; over a short one it can.
        let c = case(4, 0.3, [0.0; 3], [0.0; 3], [0.0, 0.0, -0.5], [0.0; 3], 0.0);
        let tm = 0.15;
        assert!(c.bound(tm, 0.1) > 1e300);
        let short = c.bound(tm, 2e-4);
        assert!(short < 0.01, "{short}");
        assert!(c.sampled_drift(tm, 2e-4, 64) <= short);
    }
}
