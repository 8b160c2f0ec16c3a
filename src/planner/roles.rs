//! Support-leg versus follower-leg judgement: Algorithm 1 of the paper, checked along the whole
//! path (MODEL §7).
//!
//! A grounded leg is a **support** leg when, with its foot fixed, its inverse kinematics succeeds
//! inside the joint limits (and away from a singular Jacobian) at every point of the path
//! `E(s) = E_f + (E_a − E_f)·s`, `s ∈ [0, 1]`; otherwise it is a **follower**. The paper checks
//! E_a only, and its printed algorithm has two typos (line 6 should read θ > θmax, and the limit
//! test belongs inside the loop); this is the corrected, whole-path form.
//!
//! The path is sampled at `samples + 1` evenly spaced values of `s`, and every local minimum of
//! the joint-limit clearance is then refined between its neighbouring samples by golden-section
//! search, so a limit crossed between two samples is still found.

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::Error;
use crate::mapping::{BodyPose, BodyRates, LegMotion, Stance};
use crate::planner::extrema::Troughs;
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

/// Leg `i`'s joints and rates (for ṡ = 1) at `s`, with its foot held at `foot`.
fn motion_at<T: Real, const N: usize>(
    robot: &Robot<T, N>,
    i: usize,
    foot: &Vector3<T>,
    from: &Attitude<T>,
    to: &Attitude<T>,
    s: T,
) -> Result<LegMotion<T>, Error> {
    let pose = BodyPose::from_attitude(attitude_at(from, to, s));
    let rates = BodyRates::from_attitude_rates(*to - *from);
    // The rates matter only through the Jacobian: a singular one makes the leg unusable for
    // support.
    robot.leg_motion_at(i, foot, &pose, &rates)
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
    let m = motion_at(robot, i, foot, from, to, s)?;
    Ok(robot.legs()[i].limit_clearance(&m.joints))
}

/// How many local minima of the sampled clearance are refined.
const TROUGHS: usize = 4;

fn judge_leg<T: Real, const N: usize>(
    robot: &Robot<T, N>,
    i: usize,
    foot: &Vector3<T>,
    from: &Attitude<T>,
    to: &Attitude<T>,
    samples: usize,
) -> LegJudgement<T> {
    let n: T = c(samples as f64);
    let mut troughs = Troughs::<T, TROUGHS>::new();
    for k in 0..=samples {
        let s = c::<T>(k as f64) / n;
        match clearance_at(robot, i, foot, from, to, s) {
            Ok(cl) => troughs.push(s, cl),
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
    // Refine every local minimum of the sampled clearance, so a limit crossed between two
    // samples is found even when another trough's samples are lower.
    let f = |s: T| clearance_at(robot, i, foot, from, to, s).unwrap_or(-T::one());
    let (at_s, clearance) = troughs.refine(f, 40).unwrap_or((T::zero(), T::zero()));
    let reason = failure_at(robot, i, foot, from, to, at_s);
    LegJudgement {
        role: if reason.is_some() {
            LegRole::Follower
        } else {
            LegRole::Support
        },
        clearance,
        at_s,
        reason,
    }
}

/// Why leg `i` cannot hold its foot at `s`: the mapping's error, or the joint limit it breaks
/// (beyond rounding); `None` when it can.
fn failure_at<T: Real, const N: usize>(
    robot: &Robot<T, N>,
    i: usize,
    foot: &Vector3<T>,
    from: &Attitude<T>,
    to: &Attitude<T>,
    s: T,
) -> Option<Error> {
    let m = match motion_at(robot, i, foot, from, to, s) {
        Ok(m) => m,
        Err(e) => return Some(e),
    };
    robot.legs()[i]
        .check_limits(&m.joints)
        .err()
        .map(|e| e.with_leg(i + 1))
}
