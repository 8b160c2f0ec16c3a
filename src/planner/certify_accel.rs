//! Proof that a leg's joint accelerations stay inside their limits *between* the instants the
//! planner samples ([model: certified accelerations](crate::model#certified-accelerations)).
//!
//! The rate proof's argument one derivative up. On an interval of normalised time τ of
//! half-width `h` around `m`, the foot (heel frame) moves at most `V`, accelerates at most `A`
//! ([`Motion::on_interval`]) and its jerk is at most `J` ([`heel_jerk_bound`]). In the foot's
//! ball of radius `h·V` the joints' rates, accelerations and jerks are bounded in closed form
//! ([`FootBall`]), so `|d²q_j/dτ²| ≤ |d²q_j/dτ²(m)| + h·G_j` with `G_j` the jerk bound. That
//! bound shrinks with the interval, so halving proves any goal the accelerations stay below.
//!
//! A profile whose acceleration jumps (the trapezoid) has no jerk bound across the jump, only
//! between its knots ([`Profile::peak_jerk_between_knots`]): an interval that contains a knot
//! is split there and each side bounded on its own, from its own midpoint. The bounds hold for
//! each segment's motion continued to its ends, which is what the joint does on either side of
//! the jump.

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::{f64_of, Error, Joint};
use crate::kinematics::Branch;
use crate::planner::certify::{
    FootBounds, Motion, RateFailure, RateGoal, RateProof, RATE_INTERVAL_BUDGET, START_INTERVALS,
};
use crate::planner::foot_ball::FootBall;
use crate::planner::halving::{prove_by_halving, Verdict};
use crate::scalar::{c, Real};

/// `|Δα|²|Δβ| + |Δγ|·(|Δα||Δβ| + (|Δα| + |Δβ|)²)`: what the Euler rates' triple products add
/// to `|ω̈|` per `|s'|³` ([`heel_jerk_bound`]).
pub(crate) fn turn_cubed<T: Real>(delta: &Attitude<T>) -> T {
    let (a, b, g) = (delta.yaw.abs(), delta.pitch.abs(), delta.roll.abs());
    a * a * b + g * (a * b + (a + b) * (a + b))
}

/// A bound on `|d³p/dτ³|`, the heel-frame foot's jerk, within `h` of τ = `m`, where the
/// profile's `s'` and `s''` are `sd_m` and `sdd_m`, rounded up; `motion.profile.s3` bounds
/// `|s'''|` there.
///
/// With `r = P − c` the foot relative to the body origin in W and `p = Rᵀ·r − mount`, each
/// derivative of `Rᵀ·x` is `Rᵀ·(ẋ − ω × x)`, so `p''' = Rᵀ·D³r` with `D x = ẋ − ω × x`:
///
/// `D³r = r''' − 3·ω × r'' − 3·ω̇ × r' + 3·ω × (ω × r') − ω̈ × r + ω̇ × (ω × r) +
/// 2·ω × (ω̇ × r) − ω × (ω × (ω × r))`,
///
/// so `|p'''| ≤ |r'''| + 3|ω||r''| + 3(|ω̇| + |ω|²)|r'| + (|ω̈| + 3|ω||ω̇| + |ω|³)|r|`. With
/// ω = `α̇·ẑ + β̇·u + γ̇·v` (as in [`Motion::turn_bounds`]), `|ω̈| ≤ |ΔE|₁·|s'''| +
/// 3·(|Δα||Δβ| + |Δα||Δγ| + |Δβ||Δγ|)·|s'||s''| + turn_cubed·|s'|³`. The foot's own motion
/// enters through the swing's bounds over the whole swing, the body's shift through `|Δc|`
/// times the profile's.
pub(crate) fn heel_jerk_bound<T: Real>(
    motion: &Motion<T>,
    turn_cubed: T,
    sd_m: T,
    sdd_m: T,
    h: T,
) -> T {
    let peaks = &motion.profile;
    if !peaks.s3.is_finite() {
        return T::max_value().unwrap_or(T::one() / T::default_epsilon());
    }
    let grow = T::one() + c::<T>(64.0) * T::default_epsilon();
    let at = peaks.on_interval(sd_m, sdd_m, h);
    let (sd, sdd, sddd) = (at.sd * grow, at.sdd * grow, peaks.s3);
    let (w, wd) = motion.turn_bounds(sd, sdd);
    let wdd = turn_jerk_bound(motion, turn_cubed, [sd, sdd, sddd]);
    let swing_jerk = motion.swing.as_ref().map_or(T::zero(), |s| s.1);
    let r = [
        motion.far,
        motion.speed + motion.shift * sd,
        motion.accel + motion.shift * sdd,
        swing_jerk + motion.shift * sddd,
    ];
    frame_jerk_bound(r, [w, wd, wdd]) * grow
}

/// A bound on `|ω̈|` per unit τ where `|s'|`, `|s''|`, `|s'''|` are at most `s`, rounded up:
/// `|ΔE|₁·|s'''| + 3·(|Δα||Δβ| + |Δα||Δγ| + |Δβ||Δγ|)·|s'||s''| + turn_cubed·|s'|³`
/// ([`heel_jerk_bound`]).
pub(crate) fn turn_jerk_bound<T: Real>(motion: &Motion<T>, turn_cubed: T, s: [T; 3]) -> T {
    let grow = T::one() + c::<T>(64.0) * T::default_epsilon();
    let [sd, sdd, sddd] = s;
    (motion.turn * sddd + c::<T>(3.0) * motion.pair * sd * sdd + turn_cubed * sd * sd * sd) * grow
}

/// `|d³(Rᵀ·r)/dt³|` at most, from `r = [|r|, |r'|, |r''|, |r'''|]` and
/// `turn = [|ω|, |ω̇|, |ω̈|]`: `|r'''| + 3|ω||r''| + 3(|ω̇| + |ω|²)|r'| +
/// (|ω̈| + 3|ω||ω̇| + |ω|³)|r|` ([`heel_jerk_bound`]).
pub(crate) fn frame_jerk_bound<T: Real>(r: [T; 4], turn: [T; 3]) -> T {
    let three: T = c(3.0);
    let [r0, r1, r2, r3] = r;
    let [w, wd, wdd] = turn;
    r3 + three * w * r2 + three * (wd + w * w) * r1 + (wdd + three * w * wd + w * w * w) * r0
}

/// Where an acceleration proof failed (normalised time) and why.
type Failure<T> = (T, RateFailure<T>);

/// What the acceleration proof knows of a leg's foot motion: the rate proof's bounds (with
/// `motion.profile.s3` bounding `|s'''|` between the knots), [`turn_cubed`] of the path's turn,
/// and the profile's inner knots, where `s''` may jump (empty for a profile whose
/// acceleration is continuous).
pub(crate) struct JerkMotion<'a, T: Real> {
    pub(crate) motion: Motion<T>,
    pub(crate) turn_cubed: T,
    pub(crate) knots: &'a [T],
}

/// Proves upper bounds on every joint's `|d²q_j/dτ²|` over τ ∈ [0, 1] for one leg on
/// `branch`, against `goal` (per unit τ², as [`RateGoal`] is per unit τ).
///
/// `point(τ)` gives the foot in the heel frame, `dq/dτ` and `d²q/dτ²` there; `s_dot` gives
/// `s'(τ)` and `s''(τ)`. On each interval, the ball's rate, acceleration and jerk bounds are fed back
/// into each other (each is valid, so their minimum is), as the rate proof does. A failure is
/// [`RateFailure`], its values accelerations per unit τ².
pub(crate) fn prove_accelerations<T: Real>(
    leg: &crate::robot::Leg<T>,
    branch: &Branch<T>,
    jerk_motion: &JerkMotion<'_, T>,
    s_dot: impl Fn(T) -> (T, T),
    point: impl Fn(T) -> Result<[Vector3<T>; 3], Error>,
    goal: RateGoal<T>,
) -> Result<RateProof<T>, (T, RateFailure<T>)> {
    let &JerkMotion {
        ref motion,
        turn_cubed,
        knots,
    } = jerk_motion;
    let links = leg.links();
    let two: T = c(2.0);
    let grow = T::one() + c::<T>(64.0) * T::default_epsilon();
    let (mut goals, rtol) = match goal {
        RateGoal::Below(b) => (b, None),
        RateGoal::Tight { start, rtol } => {
            // As in the rate proof: a joint that hardly accelerates is held to a floor of rtol
            // times the largest (finite) start, so that its bound is not chased to zero.
            let floor = start
                .iter()
                .filter(|s| s.is_finite())
                .fold(T::zero(), |a, &b| a.max(b))
                * rtol;
            (
                start.map(|s| (s * (T::one() + rtol)).max(floor)),
                Some(rtol),
            )
        }
    };
    let mut proven = [T::zero(); 3];
    let mut used = 0usize;
    // One piece of an interval, between knots: `Ok(Some(bounds))` proven below the goals,
    // `Ok(None)` not proven, with the failure to give if it cannot be halved.
    let piece = |a: T, b: T, used: usize, goals: &mut [T; 3]| {
        let m = (a + b) / two;
        let h = (b - a) / two;
        let [p, f, g] = point(m).map_err(|e| (m, RateFailure::Mapping(e)))?;
        for joint in Joint::ALL {
            let j = joint.index();
            let v = g[j].abs();
            match rtol {
                None if v > goals[j] => return Err((m, RateFailure::Exceeds { joint, value: v })),
                Some(r) => goals[j] = goals[j].max(v * (T::one() + r)),
                None => {}
            }
        }
        let (sd_m, sdd_m) = s_dot(m);
        let FootBounds { speed, accel } = motion.on_interval(sd_m, sdd_m, m, h);
        let jerk = heel_jerk_bound(motion, turn_cubed, sd_m, sdd_m, h);
        let Some(ball) = FootBall::around(links, branch.family(), &p, h * speed) else {
            let singular = Error::Singular {
                leg: None,
                value: f64_of((p.x * p.x + p.y * p.y).sqrt()),
                reason: "within rounding of the edge of the workspace or the coxa axis",
            };
            return Ok(Err((m, RateFailure::Mapping(singular))));
        };
        let mut k = ball.rate_bounds(links, speed);
        let mut upper = ball.acceleration_bounds(links, &k, speed, accel);
        // The direct bound M(k) for the rates `k` of each pass (the first pass's is `upper`).
        let mut direct = upper;
        for pass in 0..4 {
            let jerks = ball.jerk_bounds(links, &k, &upper, [speed, accel, jerk]);
            upper = [0, 1, 2].map(|j| {
                direct[j]
                    .min(upper[j])
                    .min((g[j].abs() + h * jerks[j]) * grow)
            });
            k = [0, 1, 2].map(|j| k[j].min((f[j].abs() + h * upper[j]) * grow));
            if pass < 3 {
                direct = ball.acceleration_bounds(links, &k, speed, accel);
            }
        }
        // Past the budget a tight goal is relaxed to what this interval proves.
        if rtol.is_some() && used >= RATE_INTERVAL_BUDGET {
            for j in 0..3 {
                goals[j] = goals[j].max(upper[j]);
            }
        }
        if (0..3).all(|j| upper[j] <= goals[j]) {
            return Ok(Ok(upper));
        }
        let j = (0..3).find(|&j| upper[j] > goals[j]).unwrap_or(0);
        let joint = Joint::from_index(j).unwrap_or(Joint::Coxa);
        Ok(Err((
            m,
            RateFailure::Exceeds {
                joint,
                value: upper[j],
            },
        )))
    };
    let visits = prove_by_halving(
        START_INTERVALS,
        RATE_INTERVAL_BUDGET,
        |a: T, b: T| -> Result<Verdict<Failure<T>>, Failure<T>> {
            used += 1;
            // The interval's pieces between the knots inside it.
            let mut from = a;
            let mut here = [T::zero(); 3];
            for &kn in knots.iter().filter(|&&kn| kn > a && kn < b).chain([&b]) {
                match piece(from, kn, used, &mut goals)? {
                    Ok(bounds) => {
                        for j in 0..3 {
                            here[j] = here[j].max(bounds[j]);
                        }
                    }
                    Err(failure) => return Ok(Verdict::Unproven(failure)),
                }
                from = kn;
            }
            for j in 0..3 {
                proven[j] = proven[j].max(here[j]);
            }
            Ok(Verdict::Proven)
        },
    )?;
    Ok(RateProof {
        bounds: proven,
        intervals: visits,
    })
}

#[cfg(test)]
mod tests {
    //! The heel-frame foot's jerk bound held against the differenced foot: never below it for
    //! random motions with every profile, and attained by each motion alone where its jerk
    //! peaks.
    use super::*;
    use crate::planner::certify::tests::{
        alone, heel_foot, pose, random_path, random_swing, uniform, unit_profile, Alone,
    };
    use crate::planner::certify::FootMotion;
    use crate::planner::profile_bounds::ProfilePeaks;
    use crate::profile::{AnyProfile, AttitudePath, Profile, Scaled};

    /// The heel-frame foot of a foot moving as `foot` while the body moves along `path` at
    /// `profile`; its largest jerk on `[m − h, m + h]` by the third central difference at 101
    /// points, and the bound there (with the profile's jerk between its knots).
    fn differenced_jerk(
        path: &AttitudePath<f64>,
        profile: &Scaled<f64, AnyProfile<f64>>,
        foot: FootMotion<'_, f64>,
        m: f64,
        h: f64,
        d: f64,
    ) -> (f64, f64) {
        let p = heel_foot(path, profile, foot);
        let mut found = 0.0f64;
        for k in 0..=100 {
            let t = m - h + 2.0 * h * f64::from(k) / 100.0;
            let third = p(t + 2.0 * d) - p(t + d) * 2.0 + p(t - d) * 2.0 - p(t - 2.0 * d);
            found = found.max(third.norm() / (2.0 * d * d * d));
        }
        let peaks = ProfilePeaks {
            s3: profile.peak_jerk_between_knots(),
            ..ProfilePeaks::of(profile)
        };
        let motion = Motion::new(path, peaks, foot);
        let mid = profile.sample(m);
        let bound = heel_jerk_bound(
            &motion,
            turn_cubed(&path.delta()),
            mid.velocity,
            mid.acceleration,
            h,
        );
        (found, bound)
    }

    /// Random swings, lifts, fixed feet, shifts and turns with every profile, on random
    /// intervals inside one segment of the profile (the trapezoid's acceleration jumps at its
    /// knots, where the proof splits): the bound is never below the differenced jerk.
    #[test]
    fn the_heel_jerk_bound_holds_for_every_motion() {
        let mut draw = uniform(0x6a09_e667_u64);
        let d = 2e-3;
        let mut checked = 0;
        for case in 0..600 {
            let path = random_path(&mut draw);
            let profile = unit_profile(case as u8);
            let sw = random_swing(&mut draw, case);
            let h = 0.2 * draw(0.0, 1.0).powi(3);
            let m = draw(h + 3.0 * d, 1.0 - h - 3.0 * d);
            let reach = h + 2.0 * d;
            let knots = profile.knots();
            if knots.as_slice().iter().any(|&k| (k - m).abs() <= reach) {
                continue;
            }
            checked += 1;
            for foot in [FootMotion::Swing(&sw), FootMotion::Fixed(&sw.from)] {
                let (found, bound) = differenced_jerk(&path, &profile, foot, m, h, d);
                assert!(
                    found <= bound * (1.0 + 1e-3) + 1e-6,
                    "case {case}: jerk {found} above {bound}"
                );
            }
        }
        assert!(checked > 400, "{checked}");
    }

    /// Each motion alone where its jerk peaks, as the profile starts (s''' is the quintic's
    /// peak, 60, with s' and s'' zero): the body shifting, yawing about a foot level with its
    /// origin, and a level swing on a still body; the bound is the jerk, to the difference's
    /// accuracy.
    #[test]
    fn the_heel_jerk_bound_is_attained_by_each_motion_alone() {
        let quintic = unit_profile(4);
        let (m, h, d) = (5e-4, 1e-6, 2e-4);
        let Alone {
            foot,
            shift,
            yaw,
            still,
            swing: sw,
        } = alone(0.0);
        for (what, path, foot) in [
            ("shift", &shift, FootMotion::Fixed(&foot)),
            ("yaw", &yaw, FootMotion::Fixed(&foot)),
            ("swing", &still, FootMotion::Swing(&sw)),
        ] {
            let (found, bound) = differenced_jerk(path, &quintic, foot, m, h, d);
            assert!(
                found <= bound * (1.0 + 1e-3),
                "{what}: {found} above {bound}"
            );
            assert!(
                bound <= found * (1.0 + 1e-2),
                "{what}: {bound} against {found}"
            );
        }
    }

    /// The body shifting 0.3 m while it yaws slowly (0.005 rad), the foot near its origin,
    /// while the trapezoid accelerates (its jerk zero): the foot's jerk is then the shift's
    /// speed and acceleration turned, `6·|ω|·|Δc|·s'·s''` to first order in the turn, which is
    /// what the bound's `3|ω||r''| + 3|ω̇||r'|` say (the terms of higher order in the turn are a
    /// fraction of a percent).
    #[test]
    fn the_heel_jerk_bound_is_attained_by_a_shift_under_a_slow_turn() {
        let trapezoid = unit_profile(2);
        let yaw = 0.005f64.to_degrees();
        let path = AttitudePath::between(
            pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
            pose([0.0, 0.3, 0.0], [yaw, 0.0, 0.0]),
        )
        .unwrap();
        let foot = Vector3::new(0.05, 0.0, 0.0);
        let m = 0.1;
        assert!(trapezoid.knots().as_slice()[1] > 0.2);
        let (found, bound) =
            differenced_jerk(&path, &trapezoid, FootMotion::Fixed(&foot), m, 1e-6, 2e-4);
        assert!(found <= bound * (1.0 + 1e-3), "{found} above {bound}");
        assert!(bound <= found * 1.02, "{bound} against {found}");
    }

    /// `Rᵀ·r` for a body turning about ẑ by `theta(t)` and a point at `r(t)`, differenced three
    /// times at t = 0 (the third central difference of step 1e-3).
    fn turned_jerk(theta: impl Fn(f64) -> f64, r: impl Fn(f64) -> Vector3<f64>) -> f64 {
        let p = |t: f64| {
            nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), theta(t)).transpose() * r(t)
        };
        let d = 1e-3;
        let third = p(2.0 * d) - p(d) * 2.0 + p(-d) * 2.0 - p(-2.0 * d);
        third.norm() / (2.0 * d * d * d)
    }

    /// Each term of the frame's jerk bound is attained by the motion that has it alone: the
    /// point's own jerk; its acceleration, speed and position turned at a constant rate
    /// (`3|ω||r''|`, `3|ω|²|r'|`, `|ω|³|r|`); its speed under a turn starting to accelerate
    /// (`3|ω̇||r'|`); a still point under a turn whose acceleration ramps (`|ω̈||r|`); and a
    /// point under a slow turn accelerating hard (`3|ω||ω̇||r|`, whose companion `|ω|³|r|`
    /// is orthogonal and negligible).
    #[test]
    fn each_term_of_the_frame_jerk_bound_is_attained_alone() {
        let x = Vector3::x();
        let (w, wd, wdd, a) = (1.3, 2.1, 4.7, 0.4);
        let cases: [(&str, [f64; 4], [f64; 3], f64); 7] = [
            (
                "r'''",
                [0.0, 0.0, 0.0, a],
                [0.0; 3],
                turned_jerk(|_| 0.0, |t| x * (a * t * t * t / 6.0)),
            ),
            (
                "3ωr''",
                [0.0, 0.0, a, 0.0],
                [w, 0.0, 0.0],
                turned_jerk(|t| w * t, |t| x * (a * t * t / 2.0)),
            ),
            (
                "3ω²r'",
                [0.0, a, 0.0, 0.0],
                [w, 0.0, 0.0],
                turned_jerk(|t| w * t, |t| x * (a * t)),
            ),
            (
                "ω³r",
                [a, 0.0, 0.0, 0.0],
                [w, 0.0, 0.0],
                turned_jerk(|t| w * t, |_| x * a),
            ),
            (
                "3ω̇r'",
                [0.0, a, 0.0, 0.0],
                [0.0, wd, 0.0],
                turned_jerk(|t| wd * t * t / 2.0, |t| x * (a * t)),
            ),
            (
                "ω̈r",
                [a, 0.0, 0.0, 0.0],
                [0.0, 0.0, wdd],
                turned_jerk(|t| wdd * t * t * t / 6.0, |_| x * a),
            ),
            (
                "3ωω̇r",
                [a, 0.0, 0.0, 0.0],
                [1e-3, 50.0, 0.0],
                turned_jerk(|t| 1e-3 * t + 25.0 * t * t, |_| x * a),
            ),
        ];
        for (what, r, turn, found) in cases {
            let bound = frame_jerk_bound(r, turn);
            assert!(
                found <= bound * (1.0 + 1e-5),
                "{what}: {found} above {bound}"
            );
            assert!(
                bound <= found * (1.0 + 1e-4),
                "{what}: {bound} against {found}"
            );
        }
    }

    /// `|ω̈|` at the attitude `from` on a path turning by `delta`, where the profile has
    /// `s' = s[0]`, `s'' = s[1]` and `s''' = s[2]`: the angular acceleration along the cubic
    /// `s(t)`, differenced.
    fn angular_jerk(from: Attitude<f64>, delta: Attitude<f64>, s: [f64; 3]) -> f64 {
        let [s1, s2, s3] = s;
        let at = |t: f64| {
            let along = s1 * t + s2 * t * t / 2.0 + s3 * t * t * t / 6.0;
            let e = Attitude::from_vector(&(from.to_vector() + delta.to_vector() * along));
            let rates =
                Attitude::from_vector(&(delta.to_vector() * (s1 + s2 * t + s3 * t * t / 2.0)));
            let acc = Attitude::from_vector(&(delta.to_vector() * (s2 + s3 * t)));
            e.angular_acceleration(&rates, &acc)
        };
        let d = 1e-5;
        ((at(d) - at(-d)) / (2.0 * d)).norm()
    }

    /// The turn's jerk bound for a path from rest to `delta`, at profile state `s`.
    fn turn_bound(delta: Attitude<f64>, s: [f64; 3]) -> f64 {
        let path = AttitudePath::between(pose([0.0; 3], [0.0; 3]), {
            let mut p = pose([0.0; 3], [0.0; 3]);
            p.attitude = delta;
            p
        })
        .unwrap();
        let motion = Motion::new(
            &path,
            ProfilePeaks::of(&unit_profile(4)),
            FootMotion::Fixed(&Vector3::x()),
        );
        turn_jerk_bound(&motion, turn_cubed(&delta), s.map(f64::abs))
    }

    /// The turn's jerk bound is never below `|ω̈|` differenced along random turns from random
    /// attitudes at random profile states, and is attained where one term
    /// alone is present: one axis under the profile's jerk alone (`|ΔE|₁·|s'''|`), yaw and
    /// pitch at constant rates (`|Δα|²|Δβ|·|s'|³`), and yaw and pitch slow but accelerating
    /// hard (`3·|Δα||Δβ|·|s'||s''|`, its companion `|s'|³` term orthogonal and negligible).
    #[test]
    fn the_turn_jerk_bound_holds_and_is_attained() {
        let mut draw = uniform(0xbb67_ae85_u64);
        for _ in 0..2000 {
            let delta = Attitude::new(draw(-2.0, 2.0), draw(-1.5, 1.5), draw(-2.0, 2.0));
            let from = Attitude::new(draw(-3.0, 3.0), draw(-1.5, 1.5), draw(-3.0, 3.0));
            let s = [draw(-2.0, 2.0), draw(-6.0, 6.0), draw(-60.0, 60.0)];
            let (found, bound) = (angular_jerk(from, delta, s), turn_bound(delta, s));
            assert!(
                found <= bound * (1.0 + 1e-6) + 1e-9,
                "{delta:?} {s:?}: {found} above {bound}"
            );
        }
        for (what, delta, s, tol) in [
            (
                "one axis",
                Attitude::new(0.0, 0.7, 0.0),
                [0.0, 0.0, 30.0],
                1e-6,
            ),
            (
                "constant rates",
                Attitude::new(0.8, -0.6, 0.0),
                [1.5, 0.0, 0.0],
                1e-6,
            ),
            (
                "accelerating",
                Attitude::new(0.8, -0.6, 0.0),
                [1e-3, 5.0, 0.0],
                1e-5,
            ),
        ] {
            let from = Attitude::new(0.4, -0.3, 0.2);
            let (found, bound) = (angular_jerk(from, delta, s), turn_bound(delta, s));
            assert!(
                found <= bound * (1.0 + 1e-6),
                "{what}: {found} above {bound}"
            );
            assert!(
                bound <= found * (1.0 + tol),
                "{what}: {bound} against {found}"
            );
        }
    }

    /// The triple products of the turn: zero for a turn about one axis alone; `|Δα|²|Δβ|` for
    /// yaw and pitch, `|Δγ|·|Δα|²` for yaw and roll, `|Δγ|·|Δβ|²` for pitch and roll (the
    /// later axes are the ones the earlier angles turn), and the whole sum for all three.
    #[test]
    fn the_turn_cubed_counts_the_turned_axes() {
        let a = |y: f64, p: f64, r: f64| turn_cubed(&Attitude::new(y, p, r));
        assert_eq!(a(0.7, 0.0, 0.0), 0.0);
        assert_eq!(a(0.0, 0.7, 0.0), 0.0);
        assert_eq!(a(0.0, 0.0, 0.7), 0.0);
        assert_eq!(a(2.0, 3.0, 0.0), 12.0);
        assert_eq!(a(-2.0, 0.0, 5.0), 20.0);
        assert_eq!(a(0.0, 3.0, -5.0), 45.0);
        assert_eq!(a(1.0, 2.0, 3.0), 2.0 + 3.0 * (2.0 + 9.0));
    }
}
