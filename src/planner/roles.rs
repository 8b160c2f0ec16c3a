//! Support-leg versus follower-leg judgement: Algorithm 1 of the paper, checked along the whole
//! path ([model: support-leg judgement](crate::model#support-leg-judgement)).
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

use crate::error::{f64_of, Error, Joint};
use crate::kinematics::Branch;
use crate::mapping::{leg_motion, BodyPose, BodyRates, LegMotion, PoseFrame, Stance};
use crate::planner::build::jumps;
use crate::planner::certify::{certify_leg, FixedFoot, LegCertificate};
use crate::planner::extrema::Troughs;
use crate::planner::LegRole;
use crate::profile::AttitudePath;
use crate::robot::Robot;
use crate::scalar::{c, Real};

/// The judgement of one leg along the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegJudgement<T> {
    /// Its role.
    pub role: LegRole,
    /// For a support leg, the smallest joint-limit clearance along the path (rad), and the path
    /// parameter `s` where it occurs. For a follower, where it fails: the first sampled `s` at
    /// which the mapping fails (out of reach, singular), or else the `s` of its deepest
    /// joint-limit violation.
    pub clearance: T,
    /// See `clearance`.
    pub at_s: T,
    /// For a follower, why it cannot support (its failure at `at_s`).
    pub reason: Option<Error>,
    /// For a support leg, the proof that it stays reachable, regular and inside its limits
    /// everywhere on the path, not only at the samples (see [`certify`](super::certify)).
    pub certificate: Option<LegCertificate<T>>,
}

/// Judges every leg (Algorithm 1 along the whole path). Legs not in `stance.grounded` are
/// [`LegRole::Air`].
///
/// # Example
/// ```
/// use hexapose::{paper_prototype, AttitudePath, BodyPose, LegRole, PlanRequest, Stance};
/// use hexapose::planner::roles::judge;
/// let robot = paper_prototype::<f64>();
/// let req = PlanRequest::<f64, 6>::paper_section5();
/// let stance = Stance::measure(&robot, &req.joints, req.grounded, &BodyPose::from_attitude(req.from))?;
/// let j = judge(&robot, &stance, &AttitudePath::new(req.from, req.to)?, 256);
/// let roles = j.map(|l| l.role);
/// assert_eq!(roles, [LegRole::Follower, LegRole::Support, LegRole::Support,
///                    LegRole::Air, LegRole::Air, LegRole::Support]);
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn judge<T: Real, const N: usize>(
    robot: &Robot<T, N>,
    stance: &Stance<T, N>,
    path: &AttitudePath<T>,
    samples: usize,
) -> [LegJudgement<T>; N] {
    let mut out = [LegJudgement {
        role: LegRole::Air,
        clearance: T::zero(),
        at_s: T::zero(),
        reason: None,
        certificate: None,
    }; N];
    let samples = samples.max(2);
    for (i, o) in out.iter_mut().enumerate() {
        if !stance.grounded[i] {
            continue;
        }
        let leg = HeldLeg {
            robot,
            i,
            foot: &stance.feet[i],
            path,
            branch: robot.legs()[i].branch(&stance.held[i]),
        };
        *o = judge_leg(&leg, samples);
    }
    out
}

/// One grounded leg with its foot held, along the path.
struct HeldLeg<'a, T: Real, const N: usize> {
    robot: &'a Robot<T, N>,
    i: usize,
    foot: &'a Vector3<T>,
    path: &'a AttitudePath<T>,
    /// The branch the leg was measured in, which it must stay on.
    branch: Branch<T>,
}

impl<T: Real, const N: usize> HeldLeg<'_, T, N> {
    /// The leg's joints and rates (for ṡ = 1) at `s`.
    fn motion_at(&self, s: T) -> Result<LegMotion<T>, Error> {
        let pose = BodyPose::from_attitude(self.path.at(s));
        let rates = BodyRates::from_attitude_rates(self.path.delta());
        // The rates matter only through the Jacobian: a singular one makes the leg unusable
        // for support.
        let frame = PoseFrame::new(&pose, &rates);
        leg_motion(
            &self.robot.legs()[self.i],
            &frame,
            self.foot,
            Some(&self.branch),
        )
        .map_err(|e| e.with_leg(self.i + 1))
    }

    /// The smallest joint-limit clearance at `s` (rad), or the error.
    fn clearance_at(&self, s: T) -> Result<T, Error> {
        let m = self.motion_at(s)?;
        Ok(self.robot.legs()[self.i].limit_clearance(&m.joints))
    }

    /// Why the leg cannot hold its foot at `s`: the mapping's error, or the joint limit it
    /// breaks (beyond rounding); `None` when it can.
    fn failure_at(&self, s: T) -> Option<Error> {
        let m = match self.motion_at(s) {
            Ok(m) => m,
            Err(e) => return Some(e),
        };
        self.robot.legs()[self.i]
            .check_limits(&m.joints)
            .err()
            .map(|e| e.with_leg(self.i + 1))
    }
}

/// How many local minima of the sampled clearance are refined.
const TROUGHS: usize = 4;

fn judge_leg<T: Real, const N: usize>(leg: &HeldLeg<'_, T, N>, samples: usize) -> LegJudgement<T> {
    let n: T = c(samples as f64);
    let mut troughs = Troughs::<T, TROUGHS>::new();
    let mut last: Option<Vector3<T>> = None;
    let limbs = &leg.robot.legs()[leg.i];
    for k in 0..=samples {
        let s = c::<T>(k as f64) / n;
        let fail = |e| LegJudgement {
            role: LegRole::Follower,
            clearance: T::zero(),
            at_s: s,
            reason: Some(e),
            certificate: None,
        };
        match leg.motion_at(s) {
            Ok(m) => {
                if let Some(l) = last.filter(|l| jumps(l, &m.joints)) {
                    return fail(turn_error(leg.i, &l, &m.joints, &leg.branch));
                }
                last = Some(m.joints);
                troughs.push(s, limbs.limit_clearance(&m.joints));
            }
            Err(e) => return fail(e),
        }
    }
    // Refine every local minimum of the sampled clearance, so a limit crossed between two
    // samples is found even when another trough's samples are lower.
    let f = |s: T| leg.clearance_at(s).unwrap_or(-T::one());
    let (at_s, clearance) = troughs.refine(f, 40).unwrap_or((T::zero(), T::zero()));
    if let Some(reason) = leg.failure_at(at_s) {
        return LegJudgement {
            role: LegRole::Follower,
            clearance,
            at_s,
            reason: Some(reason),
            certificate: None,
        };
    }
    // The samples found no failure: prove it between them too.
    let foot = FixedFoot {
        mount: *limbs.mount(),
        foot: *leg.foot,
        path: leg.path,
    };
    match certify_leg(limbs, leg.i + 1, &leg.branch, &foot) {
        Ok(cert) => LegJudgement {
            role: LegRole::Support,
            clearance,
            at_s,
            reason: None,
            certificate: Some(cert),
        },
        Err((s, e)) => LegJudgement {
            role: LegRole::Follower,
            clearance: T::zero(),
            at_s: s,
            reason: Some(e),
            certificate: None,
        },
    }
}

/// The refusal for a joint that would wrap between `a` and `b`: it would turn half a turn from
/// the angle it was measured at, which one branch of the inverse kinematics cannot follow.
pub(super) fn turn_error<T: Real>(
    i: usize,
    a: &Vector3<T>,
    b: &Vector3<T>,
    branch: &Branch<T>,
) -> Error {
    let d = b - a;
    let j = d.iamax();
    Error::HalfTurn {
        leg: Some(i + 1),
        joint: Joint::from_index(j).unwrap_or(Joint::Coxa),
        measured: f64_of(branch.reference()[j]),
        reached: f64_of(a[j]),
    }
}
