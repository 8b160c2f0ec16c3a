//! Support-leg versus follower-leg judgement: Algorithm 1 of the paper, checked along the whole
//! path ([model: support-leg judgement](crate::model#support-leg-judgement)).
//!
//! A grounded leg is a **support** leg when, with its foot fixed, its inverse kinematics succeeds
//! inside the joint limits (and away from a singular Jacobian) at every point of the path
//! `E(s) = E_f + (E_a − E_f)·s`, `s ∈ [0, 1]`, on the branch it was measured in; otherwise it is a
//! **follower**. The paper checks E_a only, and its printed algorithm has two typos (line 6
//! should read θ > θmax, and the limit test belongs inside the loop); this is the corrected,
//! whole-path form.
//!
//! "Every point" is proven, not sampled: the judgement is the proof of
//! [`certify`](super::certify), started from `samples` equal intervals of `s` and halved where it
//! needs to be. A leg it proves is a support leg, with a proven lower bound of its clearance; a
//! leg it refutes is a follower, with the first failure the proof met (the earliest in `s`).

use crate::error::Error;
use crate::mapping::Stance;
use crate::planner::certify::{certify_leg, FixedFoot, LegCertificate};
use crate::planner::LegRole;
use crate::profile::AttitudePath;
use crate::robot::Robot;
use crate::scalar::Real;

/// The judgement of one leg along the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegJudgement<T> {
    /// Its role.
    pub role: LegRole,
    /// For a support leg, a proven lower bound of its smallest joint-limit clearance along the
    /// path (rad); for a follower, zero.
    pub clearance: T,
    /// For a support leg, the path parameter `s` of the interval that bound comes from; for a
    /// follower, where it fails: the first point of the path where the proof found it out of
    /// reach, singular, past a joint limit (or within rounding of one) or half a turn from its
    /// measured angle.
    pub at_s: T,
    /// For a follower, why it cannot support (its failure at `at_s`).
    pub reason: Option<Error>,
    /// For a support leg, the proof that it stays reachable, regular and inside its limits
    /// everywhere on the path (see [`certify`](super::certify)).
    pub certificate: Option<LegCertificate<T>>,
}

/// Judges every leg (Algorithm 1 along the whole path, proven between points), starting the
/// proof from `samples` equal intervals of the path (at least one). Legs not in
/// `stance.grounded` are [`LegRole::Air`].
///
/// # Example
/// ```
/// use hexapose::{paper_prototype, AttitudePath, BodyPose, LegRole, PlanRequest, Stance};
/// use hexapose::planner::roles::judge;
/// let robot = paper_prototype::<f64>();
/// let req = PlanRequest::<f64, 6>::paper_section5();
/// let stance = Stance::measure(&robot, &req.joints, req.grounded, &BodyPose::from_attitude(req.from))?;
/// let j = judge(&robot, &stance, &AttitudePath::new(req.from, req.to)?, 64);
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
    for (i, (o, leg)) in out.iter_mut().zip(robot.legs()).enumerate() {
        if !stance.grounded[i] {
            continue;
        }
        let foot = FixedFoot {
            mount: *leg.mount(),
            foot: stance.feet[i],
            path,
        };
        let branch = leg.branch(&stance.held[i]);
        *o = match certify_leg(leg, i + 1, &branch, &foot, samples.max(1)) {
            Ok(cert) => LegJudgement {
                role: LegRole::Support,
                clearance: cert.min_clearance,
                at_s: cert.at,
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
        };
    }
    out
}
