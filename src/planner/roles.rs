//! Support-leg versus follower-leg judgement: Algorithm 1 of the paper, checked along the whole
//! path (MODEL §7).
//!
//! A grounded leg is a **support** leg when, with its foot fixed, its inverse kinematics succeeds
//! inside the joint limits (and away from a singular Jacobian) at every point of the path
//! `E(s) = E_f + (E_a − E_f)·s`, `s ∈ [0, 1]`; otherwise it is a **follower**. The paper checks
//! E_a only, and its printed algorithm has two typos (line 6 should read θ > θmax, and the limit
//! test belongs inside the loop); this is the corrected, whole-path form.
//!
//! The path is sampled at `samples + 1` evenly spaced values of `s`, and the smallest joint-limit
//! clearance is then refined between samples by golden-section search, so a limit crossed
//! between two samples is still found.

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::Error;
use crate::mapping::{BodyPose, Stance};
use crate::planner::LegRole;
use crate::robot::Robot;
use crate::scalar::{c, Real};

/// The judgement of one leg along the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegJudgement<T> {
    /// Its role.
    pub role: LegRole,
    /// For a support leg, the smallest joint-limit clearance along the path (rad), and the path
    /// parameter `s` where it occurs. For a follower, the first `s` at which it fails.
    pub clearance: T,
    /// See `clearance`.
    pub at_s: T,
    /// For a follower, why it cannot support (the first failure along the path).
    pub reason: Option<Error>,
}

/// The attitude at path parameter `s`.
pub(crate) fn attitude_at<T: Real>(from: &Attitude<T>, to: &Attitude<T>, s: T) -> Attitude<T> {
    *from + (*to - *from) * s
}

/// Judges every leg (Algorithm 1 along the whole path). Legs not in `stance.grounded` are
/// [`LegRole::Air`].
///
/// # Example
/// ```
/// use hexapose::{paper_prototype, Attitude, BodyPose, LegRole, PlanRequest, Stance};
/// use hexapose::planner::roles::judge;
/// let robot = paper_prototype::<f64>();
/// let req = PlanRequest::<f64, 6>::paper_section5();
/// let stance = Stance::measure(&robot, &req.joints, req.grounded, &BodyPose::from_attitude(req.from))?;
/// let j = judge(&robot, &stance, &req.from, &req.to, 256);
/// let roles = j.map(|l| l.role);
/// assert_eq!(roles, [LegRole::Follower, LegRole::Support, LegRole::Support,
///                    LegRole::Air, LegRole::Air, LegRole::Support]);
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn judge<T: Real, const N: usize>(
    robot: &Robot<T, N>,
    stance: &Stance<T, N>,
    from: &Attitude<T>,
    to: &Attitude<T>,
    samples: usize,
) -> [LegJudgement<T>; N] {
    let mut out = [LegJudgement {
        role: LegRole::Air,
        clearance: T::zero(),
        at_s: T::zero(),
        reason: None,
    }; N];
    let samples = samples.max(2);
    for (i, o) in out.iter_mut().enumerate() {
        if !stance.grounded[i] {
            continue;
        }
        *o = judge_leg(robot, i, &stance.feet[i], from, to, samples);
    }
    out
}

/// The clearance of leg `i` at `s`: the smallest joint-limit clearance (rad), or the error.
fn clearance_at<T: Real, const N: usize>(
    robot: &Robot<T, N>,
    i: usize,
    foot: &Vector3<T>,
    from: &Attitude<T>,
    to: &Attitude<T>,
    s: T,
) -> Result<T, Error> {
    let pose = BodyPose::from_attitude(attitude_at(from, to, s));
    let delta = *to - *from;
    let rates = crate::mapping::BodyRates::from_attitude_rates(delta);
    // Rates with ṡ = 1: a singular Jacobian makes the leg unusable for support.
    let m = robot.leg_motion_at(i, foot, &pose, &rates)?;
    Ok(robot.legs()[i].limit_clearance(&m.joints))
}

fn judge_leg<T: Real, const N: usize>(
    robot: &Robot<T, N>,
    i: usize,
    foot: &Vector3<T>,
    from: &Attitude<T>,
    to: &Attitude<T>,
    samples: usize,
) -> LegJudgement<T> {
    let n: T = c(samples as f64);
    let mut best = T::max_value().unwrap_or(T::one() / T::default_epsilon());
    let mut best_k = 0;
    for k in 0..=samples {
        let s = c::<T>(k as f64) / n;
        match clearance_at(robot, i, foot, from, to, s) {
            Ok(cl) => {
                if cl < best {
                    best = cl;
                    best_k = k;
                }
            }
            Err(e) => {
                return LegJudgement {
                    role: LegRole::Follower,
                    clearance: T::zero(),
                    at_s: s,
                    reason: Some(e),
                }
            }
        }
    }
    // Refine the smallest clearance between the neighbouring samples.
    let lo = c::<T>(best_k.saturating_sub(1) as f64) / n;
    let hi = c::<T>((best_k + 1).min(samples) as f64) / n;
    let f = |s: T| match clearance_at(robot, i, foot, from, to, s) {
        Ok(cl) => cl,
        Err(_) => -T::one(),
    };
    let (s_min, cl_min) = golden_min(f, lo, hi, 40);
    if cl_min < best {
        best = cl_min;
        if cl_min < T::zero() {
            return LegJudgement {
                role: LegRole::Follower,
                clearance: cl_min,
                at_s: s_min,
                reason: clearance_at(robot, i, foot, from, to, s_min).err(),
            };
        }
        return LegJudgement {
            role: LegRole::Support,
            clearance: best,
            at_s: s_min,
            reason: None,
        };
    }
    LegJudgement {
        role: LegRole::Support,
        clearance: best,
        at_s: c::<T>(best_k as f64) / n,
        reason: None,
    }
}

/// Golden-section search for the minimum of `f` on `[lo, hi]`: returns `(x, f(x))` of the best
/// point visited, ends included.
pub(crate) fn golden_min<T: Real>(f: impl Fn(T) -> T, lo: T, hi: T, iterations: usize) -> (T, T) {
    let inv_phi: T = c(0.618_033_988_749_894_8);
    let (mut a, mut b) = (lo, hi);
    let mut best = (lo, f(lo));
    let fh = f(hi);
    if fh < best.1 {
        best = (hi, fh);
    }
    let mut x1 = b - (b - a) * inv_phi;
    let mut x2 = a + (b - a) * inv_phi;
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    for _ in 0..iterations {
        if f1 < best.1 {
            best = (x1, f1);
        }
        if f2 < best.1 {
            best = (x2, f2);
        }
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - (b - a) * inv_phi;
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + (b - a) * inv_phi;
            f2 = f(x2);
        }
    }
    if f1 < best.1 {
        best = (x1, f1);
    }
    if f2 < best.1 {
        best = (x2, f2);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_an_interior_minimum() {
        let (x, fx) = golden_min(|x: f64| (x - 0.3) * (x - 0.3) + 1.0, 0.0, 1.0, 60);
        approx::assert_relative_eq!(x, 0.3, epsilon = 1e-8);
        approx::assert_relative_eq!(fx, 1.0, epsilon = 1e-12);
    }

    #[test]
    fn golden_section_keeps_an_endpoint_minimum() {
        let (x, _) = golden_min(|x: f64| x, 0.2, 1.0, 30);
        assert_eq!(x, 0.2);
    }
}
