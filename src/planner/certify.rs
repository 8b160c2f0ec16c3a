//! Proof that a leg stays reachable, regular and inside its joint limits *between* the instants
//! the planner samples ([model: certified limits](crate::model#certified-limits)).
//!
//! A leg's foot moves in its heel frame along a parameter `x ∈ [0, 1]`: the path parameter `s`
//! for a support leg (its foot is fixed in the world and the body turns along E(s), so the
//! proof holds whatever the profile and period), normalised time τ for a follower (its foot
//! swings in τ while the body turns along E(s(τ))). A bound `V` on `|dp/dx|` holds
//! everywhere. On an interval `[m − h, m + h]` the foot then stays in the ball of
//! radius `δ = h·V` around `p(m)`, and inside that ball:
//!
//! - the horizontal distance ρ from the coxa axis is at least `ρ(m) − δ` and the femur-to-foot
//!   distance `d` is within `d(m) ± δ` (both are 1-Lipschitz in the foot position);
//! - so if `ρ(m) − δ > 0` and `|l2 − l3| < d(m) − δ`, `d(m) + δ < l2 + l3`, the foot is
//!   reachable and the Jacobian is regular everywhere on the interval (the proof asks for
//!   `ρ` and `|sin θ3|` at least √ε, the margins [`Leg::rates_at`] needs, so every instant maps), `|sin θ3|` is at least
//!   its smaller value at the two ends of the `d` range (it is unimodal in `d`), and the closed
//!   form of `J⁻¹` (Eq. 3) bounds each joint's rate: `|θ̇1| ≤ V/ρ`, `|θ̇2| ≤ V/(l2·|s3|)`,
//!   `|θ̇3| ≤ d·V/(l2·l3·|s3|)`;
//! - so each joint stays within `q(m) ± h·K_j` (mean-value theorem on the branch, which is
//!   smooth there), and the interval is proven when that enclosure, widened by a rounding
//!   margin, is inside the limits and within half a turn of the branch's reference.
//!
//! An interval that is not proven is halved, depth first, until it is, or the midpoint itself
//! fails (a violation, located to the interval's width), or the interval is narrower than
//! [`MIN_WIDTH`] (a limit touched within rounding, refused as unproven). Nothing is allocated:
//! the stack of pending halves is an array as deep as the halving can go.

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::{f64_of, Error, Joint, LimitKind};
use crate::kinematics::Branch;
use crate::mapping::Stance;
use crate::planner::certify_accel::{heel_jerk_bound, JerkMotion};
use crate::planner::foot_ball::FootBall;
use crate::planner::foothold::Swing;
use crate::planner::SwingShape;
use crate::profile::{AttitudePath, AttitudeTrajectory, Profile, Scaled};
use crate::robot::{Leg, Robot};
use crate::scalar::{c, Real};

/// How many equal intervals of `[0, 1]` a leg's rate proof, and [`certify_support`]'s
/// proof, start from.
pub const START_INTERVALS: usize = 32;

/// The most starting intervals a proof takes (more are clamped to this).
const MAX_START: usize = 1 << 16;

/// How many intervals beyond its starting ones a leg's angle proof may look at before it gives
/// up (the leg is then not proven: a follower, or no foothold): it bounds the time a proof can
/// take where a path runs along a limit within the bounds' slack.
pub const VISIT_BUDGET: usize = 1 << 15;

/// Intervals narrower than this (in `x`) are not halved further.
pub const MIN_WIDTH: f64 = 1e-9;

/// How deep the halving can go: 32 · 2³⁰ intervals of width 2⁻³⁵ < [`MIN_WIDTH`].
const MAX_DEPTH: usize = 32;

/// The rounding margin on a computed joint angle, in units of the scalar's epsilon: `4096 ε`
/// rad (about 9e-13 rad in f64, 5e-4 rad in f32), widened by `1 + |q|`.
pub const ANGLE_ROUNDING_EPS: f64 = 4096.0;

/// What one leg's proof established.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LegCertificate<T> {
    /// How many intervals were proven.
    pub intervals: usize,
    /// A proven lower bound of the smallest joint-limit clearance along the whole path (rad).
    pub min_clearance: T,
    /// The joint it belongs to.
    pub joint: Joint,
    /// The parameter (`s` for a support leg, τ for a follower) of the interval it comes from.
    pub at: T,
}

/// A leg's foot in its heel frame along `x ∈ [0, 1]`.
pub(crate) trait FootPath<T: Real> {
    /// The foot in the heel frame at `x`.
    fn foot(&self, x: T) -> Vector3<T>;
    /// A bound on `|dp/dx|` valid on all of `[0, 1]`.
    fn speed_bound(&self) -> T;
}

/// Proves that grounded leg `i` (0-based) of `robot`, its foot held where `stance` has it,
/// stays reachable, regular and inside its limits on the branch it was measured in, along the
/// whole of `path` (every `s ∈ [0, 1]`, not only sampled ones). This is the proof the planner's
/// support-leg judgement rests on.
///
/// # Errors
/// [`Error::InvalidParameter`] for a leg index past the last leg; otherwise the first failure
/// along the path, naming the leg: [`Error::OutOfReach`], [`Error::Singular`],
/// [`Error::JointLimit`] (an angle outside its limit, or within rounding of it so that it
/// cannot be proven inside) or [`Error::HalfTurn`].
///
/// # Example
/// ```
/// use hexapose::{paper_prototype, AttitudePath, BodyPose, PlanRequest, Stance};
/// use hexapose::planner::certify::certify_support;
/// let robot = paper_prototype::<f64>();
/// let req = PlanRequest::<f64, 6>::paper_section5();
/// let stance = Stance::measure(&robot, &req.joints, req.grounded, &BodyPose::from_attitude(req.from))?;
/// let path = AttitudePath::new(req.from, req.to)?;
/// // Leg 2 supports the body along the whole path: a proven lower bound of its clearance.
/// let cert = certify_support(&robot, &stance, &path, 1)?;
/// assert!(cert.min_clearance > 0.0);
/// // Leg 1 cannot: its heel joint leaves its ±30°.
/// assert!(certify_support(&robot, &stance, &path, 0).is_err());
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn certify_support<T: Real, const N: usize>(
    robot: &Robot<T, N>,
    stance: &Stance<T, N>,
    path: &AttitudePath<T>,
    i: usize,
) -> Result<LegCertificate<T>, Error> {
    let leg = robot.leg(i).ok_or(Error::InvalidParameter {
        name: "leg index",
        reason: "is past the last leg",
        value: i as f64,
    })?;
    let foot = FixedFoot {
        mount: *leg.mount(),
        foot: stance.feet[i],
        path,
    };
    certify_leg(
        leg,
        i + 1,
        &leg.branch(&stance.held[i]),
        &foot,
        START_INTERVALS,
    )
    .map_err(|(_, e)| e)
}

/// `|ω|` per unit of path: each Euler rate turns the body about a unit axis (R = Rz·Rx·Ry), so
/// `|ω| ≤ |α̇| + |β̇| + |γ̇|`.
pub(crate) fn turn_rate_bound<T: Real>(delta: &Attitude<T>) -> T {
    delta.yaw.abs() + delta.pitch.abs() + delta.roll.abs()
}

/// A support leg: the foot fixed at `foot` in W, the body turning along E(s) and its origin
/// moving along c(s).
pub(crate) struct FixedFoot<'a, T: Real> {
    pub(crate) mount: Vector3<T>,
    pub(crate) foot: Vector3<T>,
    pub(crate) path: &'a AttitudePath<T>,
}

impl<T: Real> FootPath<T> for FixedFoot<'_, T> {
    fn foot(&self, s: T) -> Vector3<T> {
        self.path.at(s).matrix().transpose() * (self.foot - self.path.position_at(s)) - self.mount
    }

    fn speed_bound(&self) -> T {
        // d/ds (Rᵀ (F − c)) = −Rᵀ (ω_s × (F − c)) − Rᵀ Δc, and |F − c(s)| is convex in s,
        // so largest at an end.
        turn_rate_bound(&self.path.delta()) * fixed_foot_reach(&self.foot, self.path)
            + self.path.translation().norm()
    }
}

/// The largest distance `|F − c(s)|` of a point fixed in W from the body origin along `path`:
/// the distance is convex in s, so it is the larger of its two ends.
pub(crate) fn fixed_foot_reach<T: Real>(foot: &Vector3<T>, path: &AttitudePath<T>) -> T {
    (foot - path.start_position())
        .norm()
        .max((foot - path.target_position()).norm())
}

/// A follower: the foot on its swing in τ, the body along E(s(τ)), c(s(τ)) at period 1.
pub(crate) struct SwingFoot<'a, T: Real, P> {
    pub(crate) mount: Vector3<T>,
    pub(crate) swing: &'a Swing<T>,
    pub(crate) unit: &'a AttitudeTrajectory<T, Scaled<T, P>>,
}

impl<T: Real, P: Profile<T>> FootPath<T> for SwingFoot<'_, T, P> {
    fn foot(&self, tau: T) -> Vector3<T> {
        let (p, _, _) = self.swing.at(tau);
        let body = self.unit.sample(tau);
        body.attitude.matrix().transpose() * (p - body.position) - self.mount
    }

    fn speed_bound(&self) -> T {
        let (b1, l1) = swing_speed_bounds::<T>(self.swing.shape);
        let d = (self.swing.to - self.swing.from).norm();
        let lift = self.swing.height.abs();
        let path = self.unit.path();
        let shift = path.translation().norm();
        let s1 = self.unit.profile().peak_velocity();
        let foot_speed = d * b1 + lift * l1 + shift * s1;
        let farthest = (self.swing.from - path.start_position()).norm() + d + lift + shift;
        let omega = turn_rate_bound(&path.delta()) * s1;
        // With r = P − c: d/dτ (Rᵀ r) = Rᵀ (r' − ω_τ × r), |r'| ≤ |P'| + |Δc|·|s'|.
        foot_speed + omega * farthest
    }
}

/// Proves that `leg`, on `branch`, follows `path` over all of `[0, 1]` reachable, regular and
/// inside its limits, or returns where it does not (`x` and the error, leg numbered `number`).
pub(crate) fn certify_leg<T: Real>(
    leg: &Leg<T>,
    number: usize,
    branch: &Branch<T>,
    path: &impl FootPath<T>,
    start: usize,
) -> Result<LegCertificate<T>, (T, Error)> {
    let links = leg.links();
    let eps = T::default_epsilon();
    let speed = path.speed_bound() * (T::one() + c::<T>(64.0) * eps);
    let limits = leg.limits();
    let reference = branch.reference();
    let min_width: T = c(MIN_WIDTH);
    let mut cert = LegCertificate {
        intervals: 0,
        min_clearance: T::max_value().unwrap_or(T::one() / eps),
        joint: Joint::Coxa,
        at: T::zero(),
    };
    let start = start.clamp(1, MAX_START);
    let n: T = c(start as f64);
    let mut stack = [(T::zero(), T::zero()); MAX_DEPTH + 1];
    let mut visits = 0usize;
    for k in 0..start {
        let mut depth = 1;
        stack[0] = (c::<T>(k as f64) / n, c::<T>((k + 1) as f64) / n);
        while depth > 0 {
            depth -= 1;
            visits += 1;
            let (a, b) = stack[depth];
            let m = (a + b) / c::<T>(2.0);
            let h = (b - a) / c::<T>(2.0);
            let fail = |e: Error| (m, e.with_leg(number));
            let mut wrapped = None;
            let p = path.foot(m);
            let sol = leg.solve_on(&p, branch).map_err(fail)?;
            let q = sol.joints;
            // The foot's ball, regular by the margins the joint rates need.
            let ball = FootBall::around(links, branch.family(), &p, h * speed);
            let regular = ball.is_some();
            let mut proven = false;
            if let Some(ball) = ball {
                let k_rate = ball.rate_bounds(links, speed);
                proven = true;
                let mut worst = (T::max_value().unwrap_or(T::one() / eps), Joint::Coxa);
                for joint in Joint::ALL {
                    let j = joint.index();
                    let round = c::<T>(ANGLE_ROUNDING_EPS) * eps * (T::one() + q[j].abs());
                    let spread = h * k_rate[j] + round;
                    let (lo, hi) = (q[j] - spread, q[j] + spread);
                    let lim = limits.get(joint);
                    let clearance = (lo - lim.min).min(lim.max - hi);
                    let no_wrap = hi - reference[j] < T::pi() && reference[j] - lo < T::pi();
                    if !no_wrap {
                        wrapped = Some(joint);
                    }
                    if clearance < T::zero() || !no_wrap {
                        proven = false;
                        break;
                    }
                    if clearance < worst.0 {
                        worst = (clearance, joint);
                    }
                }
                if proven {
                    cert.intervals += 1;
                    if worst.0 < cert.min_clearance {
                        cert.min_clearance = worst.0;
                        cert.joint = worst.1;
                        cert.at = m;
                    }
                }
            }
            if proven {
                continue;
            }
            if b - a < min_width || depth + 2 > stack.len() || visits > start + VISIT_BUDGET {
                return Err(fail(match wrapped {
                    // Within rounding of half a turn from where the joint was measured.
                    Some(joint) => Error::HalfTurn {
                        leg: None,
                        joint,
                        measured: f64_of(reference[joint.index()]),
                        reached: f64_of(q[joint.index()]),
                    },
                    None => unproven(leg, &q, regular),
                }));
            }
            // Depth first, the left half on top, so the first failure found is the earliest.
            stack[depth] = (m, b);
            stack[depth + 1] = (a, m);
            depth += 2;
        }
    }
    Ok(cert)
}

/// The refusal for an interval that could not be proven although its midpoint is fine: the
/// path comes within rounding of a limit, of the edge of the workspace or of a singularity.
fn unproven<T: Real>(leg: &Leg<T>, q: &Vector3<T>, regular: bool) -> Error {
    if !regular {
        return Error::Singular {
            leg: None,
            value: f64_of(leg.spec().zeros.tibia.to_model(q.z).sin()),
            reason: "within rounding of the edge of the workspace or the coxa axis",
        };
    }
    let limits = leg.limits();
    let joint = Joint::ALL
        .into_iter()
        .min_by(|a, b| {
            let ca = limits.get(*a).clearance(q[a.index()]);
            let cb = limits.get(*b).clearance(q[b.index()]);
            ca.partial_cmp(&cb).unwrap_or(core::cmp::Ordering::Equal)
        })
        .unwrap_or(Joint::Coxa);
    let lim = limits.get(joint);
    Error::JointLimit {
        leg: None,
        joint,
        kind: LimitKind::Angle,
        value: f64_of(q[joint.index()]),
        bound: f64_of(lim.nearest_bound(q[joint.index()])),
        time: None,
    }
}

/// What a leg's joint rates are proven against, per unit of normalised time τ (a rate at
/// period `T` is the τ-rate divided by `T`).
#[derive(Clone, Copy, Debug)]
pub(crate) enum RateGoal<T> {
    /// Prove `|dq_j/dτ| ≤ bound_j` everywhere (a natural or fixed period).
    Below([T; 3]),
    /// Find proven upper bounds within a relative `rtol` of the largest rates found, starting
    /// from the sampled peaks (the shortest period is then set from the bounds).
    Tight {
        /// The sampled peaks `|dq_j/dτ|`, a lower bound of the truth.
        start: [T; 3],
        /// The relative gap allowed between the proven bound and the largest value found.
        rtol: T,
    },
}

/// Why a rate proof failed: the mapping's error, or a joint whose rate breaks the goal at τ
/// (`value` per unit τ), or one that could not be brought under it within the budget.
#[derive(Clone, Copy, Debug)]
// The mapping error is the large variant; it is returned once per failed proof, not stored.
#[allow(clippy::large_enum_variant)]
pub(crate) enum RateFailure<T> {
    /// The leg did not map (out of reach, singular, a limit).
    Mapping(Error),
    /// Joint `joint`'s τ-rate `value` at τ exceeds its goal.
    Exceeds {
        /// The joint.
        joint: Joint,
        /// Its rate per unit τ found there, or, when the rate could not be proven below the
        /// goal within the budget, the bound the proof reached.
        value: T,
    },
}

/// The bounds a leg's foot motion in τ obeys, for the rate proof.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Motion<T: Real> {
    /// `|ΔE|₁`: the body's turn rate per unit of path parameter is at most this.
    pub(crate) turn: T,
    /// `|Δα||Δβ| + |Δα||Δγ| + |Δβ||Δγ|`: what the Euler rates' products add to `|ω̇|`.
    pub(crate) pair: T,
    /// The profile's peaks at period 1.
    pub(crate) profile: crate::planner::profile_bounds::ProfilePeaks<T>,
    /// `|P − c|` in W at most: the foot's distance from the body origin (the fixed foot's, or
    /// the swing's farthest point, the body's translation included).
    pub(crate) far: T,
    /// `|dP/dτ|` and `|d²P/dτ²|` of the foot in W at most (zero for a support leg).
    pub(crate) speed: T,
    pub(crate) accel: T,
    /// Where the body origin starts (c_f) and `|Δc|`, how far it moves along the path: the
    /// origin's own speed and acceleration are `|Δc|·|s'|` and `|Δc|·|s''|`.
    pub(crate) origin: Vector3<T>,
    pub(crate) shift: T,
    /// A follower's swing and the largest `|d³P/dτ³|` of it, to bound the foot's speed and
    /// acceleration on each interval from their values at its midpoint.
    pub(crate) swing: Option<(Swing<T>, T)>,
}

/// Where a leg's foot is in W while the body moves: held fixed, or swung in τ.
#[derive(Clone, Copy, Debug)]
pub(crate) enum FootMotion<'a, T: Real> {
    /// A support leg's foot, or a follower's that does not swing.
    Fixed(&'a Vector3<T>),
    /// A follower's swing.
    Swing(&'a Swing<T>),
}

/// Bounds on the foot's motion in the heel frame over an interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FootBounds<T> {
    /// `|dp/dτ|` at most.
    pub(crate) speed: T,
    /// `|d²p/dτ²|` at most.
    pub(crate) accel: T,
}

impl<T: Real> Motion<T> {
    /// The bounds of a foot moving as `foot` while the body moves along `path` with a profile
    /// of period 1 whose peaks are `profile`.
    pub(crate) fn new(
        path: &AttitudePath<T>,
        profile: crate::planner::profile_bounds::ProfilePeaks<T>,
        foot: FootMotion<'_, T>,
    ) -> Self {
        let delta = path.delta();
        let origin = path.start_position();
        let shift = path.translation().norm();
        let (far, speed, accel, swing) = match foot {
            FootMotion::Swing(sw) => {
                let d = (sw.to - sw.from).norm();
                let lift = sw.height.abs();
                let (b1, l1) = swing_speed_bounds::<T>(sw.shape);
                let (b2, l2) = swing_acceleration_bounds::<T>(sw.shape);
                let (b3, l3) = swing_jerk_bounds::<T>(sw.shape);
                (
                    (sw.from - origin).norm() + d + lift + shift,
                    d * b1 + lift * l1,
                    d * b2 + lift * l2,
                    Some((*sw, d * b3 + lift * l3)),
                )
            }
            FootMotion::Fixed(f) => (fixed_foot_reach(f, path), T::zero(), T::zero(), None),
        };
        let (y, p, r) = (delta.yaw.abs(), delta.pitch.abs(), delta.roll.abs());
        Motion {
            turn: turn_rate_bound(&delta),
            pair: y * p + y * r + p * r,
            profile,
            far,
            speed,
            accel,
            origin,
            shift,
            swing,
        }
    }

    /// Bounds on `|ω|` and `|ω̇|` per unit τ where `|s'| ≤ sd` and `|s''| ≤ sdd`, rounded up:
    /// with R = Rz(α)·Rx(β)·Ry(γ), ω is `α̇·ẑ + β̇·u + γ̇·v` for unit axes u, v that the
    /// earlier angles turn (`u̇ = α̇·ẑ × u`, `v̇ = (α̇·ẑ + β̇·u) × v`), so `|ω| ≤ |ΔE|₁·|s'|` and
    /// `|ω̇| ≤ |ΔE|₁·|s''| + (|Δα||Δβ| + |Δα||Δγ| + |Δβ||Δγ|)·s'²`.
    pub(crate) fn turn_bounds(&self, sd: T, sdd: T) -> (T, T) {
        let grow = T::one() + c::<T>(64.0) * T::default_epsilon();
        (
            self.turn * sd * grow,
            (self.turn * sdd + self.pair * sd * sd) * grow,
        )
    }

    /// The foot's speed and acceleration in the heel frame within `h` of τ = `m`, where the
    /// profile's `s'` and `s''` are `sd_m` and `sdd_m`, rounded up.
    ///
    /// The foot is `p = Rᵀ(P − c) − mount`, so with `r = P − c`, `p' = Rᵀ(r' − ω × r)` and
    /// `p'' = Rᵀ(r'' − ω̇ × r − 2·ω × r' + ω × (ω × r))`: `|p'| ≤ |r'| + |ω||r|` and
    /// `|p''| ≤ |r''| + (|ω̇| + |ω|²)|r| + 2|ω||r'|`, with |ω| and |ω̇| from
    /// [`turn_bounds`](Self::turn_bounds) and the profile on the interval from its peaks.
    pub(crate) fn on_interval(&self, sd_m: T, sdd_m: T, m: T, h: T) -> FootBounds<T> {
        let grow = T::one() + c::<T>(64.0) * T::default_epsilon();
        let two: T = c(2.0);
        let at = self.profile.on_interval(sd_m, sdd_m, h);
        let (sd, sdd) = (at.sd * grow, at.sdd * grow);
        let (omega, omega_dot) = self.turn_bounds(sd, sdd);
        // The foot's own motion on this interval: from its midpoint values and the next
        // derivative's bound, never above the whole swing's bounds.
        let (far, speed, accel) = match &self.swing {
            Some((sw, jerk)) => {
                let (pm, vm, am) = sw.at(m);
                (
                    ((pm - self.origin).norm() + h * self.speed + self.shift).min(self.far),
                    (vm.norm() + h * self.accel).min(self.speed),
                    (am.norm() + h * *jerk).min(self.accel),
                )
            }
            None => (self.far, self.speed, self.accel),
        };
        // The foot relative to the body origin: r = P − c, r' = P' − Δc·s', r'' = P'' − Δc·s''.
        let speed = speed + self.shift * sd;
        let accel = accel + self.shift * sdd;
        FootBounds {
            speed: (speed + omega * far) * grow,
            accel: (accel + (omega_dot + omega * omega) * far + two * omega * speed) * grow,
        }
    }
}

/// The largest `|b'''|` and `|λ'''|` of the swing shapes over τ ∈ [0, 1], rounded up.
pub(crate) fn swing_jerk_bounds<T: Real>(shape: SwingShape) -> (T, T) {
    match shape {
        SwingShape::Quintic => (c(60.0), c(384.0)),
        SwingShape::Septic => (c(52.5), c(252.966)),
    }
}

/// The largest `|b''|` and `|λ''|` of the swing shapes over τ ∈ [0, 1], rounded up.
pub(crate) fn swing_acceleration_bounds<T: Real>(shape: SwingShape) -> (T, T) {
    match shape {
        SwingShape::Quintic => (c(5.7736), c(24.0)),
        SwingShape::Septic => (c(7.5132), c(32.0)),
    }
}

/// The largest `|b'|` and `|λ'|` of the swing shapes over τ ∈ [0, 1], rounded up.
pub(crate) fn swing_speed_bounds<T: Real>(shape: SwingShape) -> (T, T) {
    match shape {
        SwingShape::Quintic => (c(1.875), c(3.4347)),
        SwingShape::Septic => (c(2.1875), c(3.8083)),
    }
}

/// What a leg's rate proof proved: an upper bound of each joint's `|dq_j/dτ|` over τ ∈ [0, 1],
/// and how many intervals it looked at to prove it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RateProof<T> {
    /// The bounds, per unit τ.
    pub(crate) bounds: [T; 3],
    /// The intervals looked at, proven or halved (at most [`RATE_INTERVAL_BUDGET`]).
    pub(crate) intervals: usize,
}

/// What the rate proof's second-order bound needs ([`prove_rates`]): the foot's motion with
/// the profile's jerk between its knots and the knots where `s''` jumps, and the joints'
/// accelerations `d²q/dτ²` at a normalised time.
pub(crate) struct SecondOrder<'a, T: Real, G> {
    /// The foot's jerk bound's inputs.
    pub(crate) jerk: &'a JerkMotion<'a, T>,
    /// `d²q/dτ²` at τ.
    pub(crate) accelerations: G,
}

/// How many intervals a leg's rate proof may look at: past it, a proof against fixed limits
/// gives up (the plan is refused), and a proof for the shortest period accepts looser bounds.
pub const RATE_INTERVAL_BUDGET: usize = 1 << 14;

/// Proves upper bounds on every joint's `|dq_j/dτ|` over τ ∈ [0, 1] for one leg on `branch`.
///
/// On an interval of half-width `h` around `m`, the foot (heel frame) moves at most `V` and
/// accelerates at most `A` ([`Motion::on_interval`]: from the profile's `s'` and `s''` at `m`
/// and its peaks, the turn, the shift and the swing). In the
/// foot's ball of radius `h·V` the certificate's bounds `K_j` on the joint rates hold, and the
/// closed form of the joint accelerations (`Leg::accelerations_at`) bounds them by `M_j`; so
/// `|dq_j/dτ| ≤ |dq_j/dτ(m)| + h·M_j` on the interval. Intervals are halved until every joint's
/// bound meets the goal. `point(τ)` gives the foot in the heel frame and `dq/dτ` there; `s_dot`
/// gives `s'(τ)` and `s''(τ)`.
///
/// Where that bound misses the goal and `second` is given, the interval also gets the
/// second-order bound `|dq_j/dτ| ≤ |dq_j/dτ(m)| + h·|d²q_j/dτ²(m)| + h²/2·G_j` (Taylor's
/// theorem with the remainder bounded by `G_j`, the ball's bound on the joint's jerk,
/// [`FootBall::jerk_bounds`]), and keeps the smaller. Near a smooth peak of a rate the
/// acceleration at the midpoint is small, so this bound shrinks with `h²` where the first-order
/// one shrinks with `h`: the tight goal of the shortest period is met with far fewer intervals.
/// It is used only on intervals without a knot where `s''` jumps, and an interval the first
/// bound proves is never looked at again, so it never loosens a proof.
pub(crate) fn prove_rates<T: Real, G: Fn(T) -> Result<Vector3<T>, Error>>(
    leg: &Leg<T>,
    branch: &Branch<T>,
    motion: &Motion<T>,
    s_dot: impl Fn(T) -> (T, T),
    point: impl Fn(T) -> Result<(Vector3<T>, Vector3<T>), Error>,
    second: Option<SecondOrder<'_, T, G>>,
    goal: RateGoal<T>,
) -> Result<RateProof<T>, (T, RateFailure<T>)> {
    let links = leg.links();
    let eps = T::default_epsilon();
    let two: T = c(2.0);
    let grow = T::one() + c::<T>(64.0) * eps;
    let min_width: T = c(MIN_WIDTH);
    let (mut goals, rtol) = match goal {
        RateGoal::Below(b) => (b, None),
        RateGoal::Tight { start, rtol } => {
            // A joint that hardly moves is held to a floor of rtol times the fastest one, so
            // that its bound is not chased to zero.
            let floor = start.iter().fold(T::zero(), |a, &b| a.max(b)) * rtol;
            (
                start.map(|s| (s * (T::one() + rtol)).max(floor)),
                Some(rtol),
            )
        }
    };
    let mut proven = [T::zero(); 3];
    let mut used = 0usize;
    let n: T = c(START_INTERVALS as f64);
    let mut stack = [(T::zero(), T::zero()); MAX_DEPTH + 1];
    for k in 0..START_INTERVALS {
        let mut depth = 1;
        stack[0] = (c::<T>(k as f64) / n, c::<T>((k + 1) as f64) / n);
        while depth > 0 {
            depth -= 1;
            // Every interval looked at counts against the budget, proven or not.
            used += 1;
            let (a, b) = stack[depth];
            let m = (a + b) / two;
            let h = (b - a) / two;
            let (p, f) = point(m).map_err(|e| (m, RateFailure::Mapping(e)))?;
            // A rate found above a fixed goal is a violation; above a tight goal, the goal rises.
            for joint in Joint::ALL {
                let j = joint.index();
                let v = f[j].abs();
                match rtol {
                    None if v > goals[j] => {
                        return Err((m, RateFailure::Exceeds { joint, value: v }))
                    }
                    Some(r) => goals[j] = goals[j].max(v * (T::one() + r)),
                    None => {}
                }
            }
            let (sd_m, sdd_m) = s_dot(m);
            let FootBounds {
                speed: v_bound,
                accel: a_bound,
            } = motion.on_interval(sd_m, sdd_m, m, h);
            let mut done = false;
            if let Some(ball) = FootBall::around(links, branch.family(), &p, h * v_bound) {
                // Rate bounds K give acceleration bounds M(K), which give rate bounds
                // |f(m)| + h·M(K), valid again and usually far below K: feed them back.
                let mut k = ball.rate_bounds(links, v_bound);
                let mut upper = k;
                for _ in 0..4 {
                    let m2 = ball.acceleration_bounds(links, &k, v_bound, a_bound);
                    upper = [0, 1, 2].map(|j| (f[j].abs() + h * m2[j]) * grow);
                    k = [0, 1, 2].map(|j| k[j].min(upper[j]));
                }
                if let Some(second) = &second {
                    let short = (0..3).any(|j| upper[j] > goals[j]);
                    let jump_inside = second.jerk.knots.iter().any(|&kn| kn > a && kn < b);
                    if short && !jump_inside {
                        if let Ok(g) = (second.accelerations)(m) {
                            let m2 = ball.acceleration_bounds(links, &k, v_bound, a_bound);
                            let jerk = heel_jerk_bound(
                                &second.jerk.motion,
                                second.jerk.turn_cubed,
                                sd_m,
                                sdd_m,
                                h,
                            );
                            let jerks = ball.jerk_bounds(links, &k, &m2, [v_bound, a_bound, jerk]);
                            let half_h2 = h * h / two;
                            for j in 0..3 {
                                let taylor =
                                    (f[j].abs() + h * g[j].abs() + half_h2 * jerks[j]) * grow;
                                // (A NaN bound is not smaller: the first-order one stays.)
                                if taylor < upper[j] {
                                    upper[j] = taylor;
                                }
                            }
                        }
                    }
                }
                // Past the budget, or at the narrowest width, a tight goal is relaxed to what
                // this interval proves: the bound stays proven, the period it sets only gets
                // longer.
                if rtol.is_some() && (used >= RATE_INTERVAL_BUDGET || b - a < min_width) {
                    for j in 0..3 {
                        goals[j] = goals[j].max(upper[j]);
                    }
                }
                if (0..3).all(|j| upper[j] <= goals[j]) {
                    done = true;
                    for j in 0..3 {
                        proven[j] = proven[j].max(upper[j]);
                    }
                } else if b - a < min_width || used >= RATE_INTERVAL_BUDGET {
                    let j = (0..3).find(|&j| upper[j] > goals[j]).unwrap_or(0);
                    return Err((
                        m,
                        RateFailure::Exceeds {
                            joint: Joint::from_index(j).unwrap_or(Joint::Coxa),
                            value: upper[j],
                        },
                    ));
                }
            }
            if done {
                continue;
            }
            if b - a < min_width || depth + 2 > stack.len() || used >= RATE_INTERVAL_BUDGET {
                return Err((
                    m,
                    RateFailure::Mapping(Error::Singular {
                        leg: None,
                        value: f64_of((p.x * p.x + p.y * p.y).sqrt()),
                        reason: "within rounding of the edge of the workspace or the coxa axis",
                    }),
                ));
            }
            stack[depth] = (m, b);
            stack[depth + 1] = (a, m);
            depth += 2;
        }
    }
    Ok(RateProof {
        bounds: proven,
        intervals: used,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    //! The foot-speed bounds the proofs rest on, held against the largest speed found by
    //! differencing the foot's path: never below it (sound) for any motion, and equal to it
    //! (tight) for each motion on its own, where the bound is attained.
    use super::*;
    use crate::kinematics::Family;
    use crate::mapping::BodyPose;
    use crate::planner::certify_accel::turn_cubed;
    use crate::planner::profile_bounds::ProfilePeaks;
    use crate::profile::{AnyProfile, Quintic};

    /// Uniform draws in `[lo, hi)` from a 64-bit linear congruential generator (Knuth's MMIX
    /// constants) seeded with `seed`: the same cases on every run.
    pub(crate) fn uniform(mut seed: u64) -> impl FnMut(f64, f64) -> f64 {
        move |lo, hi| {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    /// A body path between random poses: origins within 0.1 m of W's, attitudes within 60° on
    /// every axis.
    pub(crate) fn random_path(draw: &mut dyn FnMut(f64, f64) -> f64) -> AttitudePath<f64> {
        let mut v = |r: f64| [draw(-r, r), draw(-r, r), draw(-r, r)];
        let (c0, c1) = (v(0.1), v(0.1));
        let (e0, e1) = (v(60.0), v(60.0));
        AttitudePath::between(pose(c0, e0), pose(c1, e1)).unwrap()
    }

    /// The largest `|dp/dx|` over `[0, 1]`, by central differences at 4001 points.
    fn sampled_speed(p: impl Fn(f64) -> Vector3<f64>) -> f64 {
        let (n, h) = (4000, 1e-6);
        (0..=n)
            .map(|k| {
                let x = k as f64 / n as f64;
                let (a, b) = ((x - h).max(0.0), (x + h).min(1.0));
                (p(b) - p(a)).norm() / (b - a)
            })
            .fold(0.0, f64::max)
    }

    /// A random swing within 0.3 m of the body origin on each axis, lifted up to 0.1 m:
    /// quintic for half the cases, septic for the others.
    pub(crate) fn random_swing(draw: &mut dyn FnMut(f64, f64) -> f64, case: usize) -> Swing<f64> {
        let mut v = |r: f64| Vector3::new(draw(-r, r), draw(-r, r), draw(-r, r));
        let (from, to) = (v(0.3), v(0.3));
        Swing {
            from,
            to,
            up: Vector3::z(),
            height: draw(0.0, 0.1),
            shape: if case % 4 < 2 {
                SwingShape::Quintic
            } else {
                SwingShape::Septic
            },
        }
    }

    pub(crate) fn pose(position: [f64; 3], deg: [f64; 3]) -> BodyPose<f64> {
        BodyPose {
            position: Vector3::from(position),
            attitude: Attitude::from_degrees(deg),
        }
    }

    /// The body moving from `from` to `to` along the quintic profile at period 1.
    fn unit_body(
        from: BodyPose<f64>,
        to: BodyPose<f64>,
    ) -> AttitudeTrajectory<f64, Scaled<f64, Quintic<f64>>> {
        let profile = Scaled::new(Quintic::new(1.0).unwrap(), 1.0).unwrap();
        AttitudeTrajectory::along(AttitudePath::between(from, to).unwrap(), profile).unwrap()
    }

    /// A fixed foot seen from a body that only translates moves at |Δc|; seen from a body that
    /// only yaws about a vertical axis through the foot's height, at |Δα|·|F − c|. The bound is
    /// each of those exactly.
    #[test]
    fn a_fixed_foot_speed_bound_is_attained_by_each_motion_alone() {
        let mount = Vector3::new(0.06, 0.04, 0.0);
        let foot = Vector3::new(0.2, 0.1, -0.08);
        let shift = AttitudePath::between(
            pose([0.01, 0.0, 0.0], [10.0, 5.0, -3.0]),
            pose([0.04, -0.02, 0.06], [10.0, 5.0, -3.0]),
        )
        .unwrap();
        let f: FixedFoot<'_, f64> = FixedFoot {
            mount,
            foot,
            path: &shift,
        };
        let want = Vector3::<f64>::new(0.03, -0.02, 0.06).norm();
        assert!((FootPath::<f64>::speed_bound(&f) - want).abs() < 1e-15);
        assert!((sampled_speed(|s| FootPath::<f64>::foot(&f, s)) - want).abs() < 1e-9);
        // Yaw only, the body origin level with the foot: the whole of F − c turns.
        let yaw = AttitudePath::between(
            pose([0.05, 0.0, -0.08], [0.0, 0.0, 0.0]),
            pose([0.05, 0.0, -0.08], [40.0, 0.0, 0.0]),
        )
        .unwrap();
        let f: FixedFoot<'_, f64> = FixedFoot {
            mount,
            foot,
            path: &yaw,
        };
        let want = 40f64.to_radians() * Vector3::<f64>::new(0.15, 0.1, 0.0).norm();
        assert!((FootPath::<f64>::speed_bound(&f) - want).abs() < 1e-15);
        assert!((sampled_speed(|s| FootPath::<f64>::foot(&f, s)) - want).abs() < 1e-7 * want);
    }

    /// |F − c| is largest at whichever end of the path the body origin is farther from the foot.
    #[test]
    fn the_fixed_foot_reach_is_its_larger_end() {
        let foot = Vector3::new(0.2, 0.0, 0.0);
        let path = |from: [f64; 3], to: [f64; 3]| {
            AttitudePath::between(pose(from, [0.0; 3]), pose(to, [0.0; 3])).unwrap()
        };
        let away = path([0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]);
        assert!((fixed_foot_reach(&foot, &away) - 0.3).abs() < 1e-15);
        let towards = path([-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]);
        assert!((fixed_foot_reach(&foot, &towards) - 0.3).abs() < 1e-15);
    }

    /// A follower's swing on a body that does not move: a level swing moves at most d·max|b'|,
    /// a vertical lift at most h·max|λ'|. A foot that stays put on a body that only translates
    /// or only yaws moves at |Δc|·max|s'| or |Δα|·max|s'|·|P − c|. The bound is each of those,
    /// to its rounded-up constants.
    #[test]
    fn a_swing_speed_bound_is_attained_by_each_motion_alone() {
        let still = unit_body(
            pose([0.05, 0.0, 0.1], [0.0; 3]),
            pose([0.05, 0.0, 0.1], [0.0; 3]),
        );
        let swing = |from: [f64; 3], to: [f64; 3], height: f64| Swing {
            from: Vector3::from(from),
            to: Vector3::from(to),
            up: Vector3::z(),
            height,
            shape: SwingShape::Quintic,
        };
        let check = |sw: &Swing<f64>, body: &AttitudeTrajectory<f64, Scaled<f64, Quintic<f64>>>| {
            let f = SwingFoot {
                mount: Vector3::new(0.06, 0.0, 0.0),
                swing: sw,
                unit: body,
            };
            let (bound, sampled) = (
                FootPath::<f64>::speed_bound(&f),
                sampled_speed(|t| FootPath::<f64>::foot(&f, t)),
            );
            assert!(bound >= sampled, "{bound} below {sampled}");
            assert!(bound <= sampled * (1.0 + 2e-4), "{bound} against {sampled}");
        };
        check(&swing([0.2, 0.0, 0.0], [0.2, 0.08, 0.0], 0.0), &still);
        check(&swing([0.2, 0.0, 0.0], [0.2, 0.0, 0.0], 0.05), &still);
        let shift = unit_body(
            pose([0.05, 0.0, 0.1], [0.0; 3]),
            pose([0.0, 0.03, 0.14], [0.0; 3]),
        );
        check(&swing([0.2, 0.0, 0.0], [0.2, 0.0, 0.0], 0.0), &shift);
        let yaw = unit_body(
            pose([0.05, 0.0, 0.0], [0.0; 3]),
            pose([0.05, 0.0, 0.0], [30.0, 0.0, 0.0]),
        );
        check(&swing([0.2, 0.1, 0.0], [0.2, 0.1, 0.0], 0.0), &yaw);
    }

    /// A turning body carries a lifted foot, and a foot it moves away from, around with it:
    /// the bound counts the lift and the shift in the foot's distance from the body origin.
    /// With the foot starting at the origin, those distances are all there is to turn.
    #[test]
    fn a_turn_carries_the_lift_and_the_shift() {
        let origin = [0.05, 0.0, 0.0];
        let lift = Swing {
            from: Vector3::from(origin),
            to: Vector3::from(origin),
            up: Vector3::z(),
            height: 0.04,
            shape: SwingShape::Quintic,
        };
        let still = Swing {
            height: 0.0,
            ..lift
        };
        let roll = unit_body(pose(origin, [0.0; 3]), pose(origin, [0.0, 0.0, 115.0]));
        let shift_and_yaw = unit_body(
            pose(origin, [0.0; 3]),
            pose([0.1, 0.05, 0.0], [60.0, 0.0, 0.0]),
        );
        for (sw, body) in [(&lift, &roll), (&still, &shift_and_yaw)] {
            let f = SwingFoot {
                mount: Vector3::new(0.06, 0.0, 0.0),
                swing: sw,
                unit: body,
            };
            let bound = FootPath::<f64>::speed_bound(&f);
            let sampled = sampled_speed(|t| FootPath::<f64>::foot(&f, t));
            assert!(bound >= sampled, "{bound} below {sampled}");
        }
    }

    /// Any mix of swing, lift, shift and turn (the swing starting anywhere, even at the body
    /// origin, and turns up to a radian on every axis): the bound is never below the speed.
    #[test]
    fn a_swing_speed_bound_holds_for_every_motion() {
        let mut draw = uniform(0x2545_f491_u64);
        for _ in 0..200 {
            let path = random_path(&mut draw);
            let v = |d: &mut dyn FnMut(f64, f64) -> f64, r: f64| [d(-r, r), d(-r, r), d(-r, r)];
            let from = v(&mut draw, 0.3);
            let to = v(&mut draw, 0.3);
            let height = draw(0.0, 0.1);
            let shape = if draw(0.0, 1.0) < 0.5 {
                SwingShape::Quintic
            } else {
                SwingShape::Septic
            };
            let profile = Scaled::new(Quintic::new(1.0).unwrap(), 1.0).unwrap();
            let body = AttitudeTrajectory::along(path, profile).unwrap();
            let sw = Swing {
                from: Vector3::from(from),
                to: Vector3::from(to),
                up: Vector3::z(),
                height,
                shape,
            };
            let f = SwingFoot {
                mount: Vector3::new(0.06, 0.0, 0.0),
                swing: &sw,
                unit: &body,
            };
            let (bound, sampled) = (
                FootPath::<f64>::speed_bound(&f),
                sampled_speed(|t| FootPath::<f64>::foot(&f, t)),
            );
            assert!(bound >= sampled, "{bound} below {sampled}: {sw:?} {path:?}");
            let fixed = FixedFoot {
                mount: Vector3::new(0.06, 0.0, 0.0),
                foot: Vector3::from(from),
                path: &path,
            };
            let (bound, sampled) = (
                FootPath::<f64>::speed_bound(&fixed),
                sampled_speed(|s| FootPath::<f64>::foot(&fixed, s)),
            );
            assert!(
                bound >= sampled,
                "{bound} below {sampled}: {from:?} {path:?}"
            );
        }
    }

    /// The profiles the rate proof meets, at period 1: smooth, with stepping acceleration,
    /// with stepping velocity.
    pub(crate) fn unit_profile(kind: u8) -> Scaled<f64, AnyProfile<f64>> {
        let p = match kind % 6 {
            0 => AnyProfile::paper(),
            1 => AnyProfile::jerk_limited(0.9, 2.5, 20.0).unwrap(),
            2 => AnyProfile::trapezoidal(1.0).unwrap(),
            3 => AnyProfile::linear(1.0).unwrap(),
            4 => AnyProfile::quintic(1.0).unwrap(),
            _ => AnyProfile::septic(1.0).unwrap(),
        };
        Scaled::new(p, 1.0).unwrap()
    }

    /// The heel-frame foot `p(τ) = Rᵀ(P − c) − mount` (for a fixed mount) of a foot moving as
    /// `foot` while the body moves along `path` at `profile`.
    pub(crate) fn heel_foot<'a>(
        path: &'a AttitudePath<f64>,
        profile: &'a Scaled<f64, AnyProfile<f64>>,
        foot: FootMotion<'a, f64>,
    ) -> impl Fn(f64) -> Vector3<f64> + 'a {
        let mount = Vector3::new(0.06, 0.02, -0.01);
        move |tau: f64| {
            let s = profile.sample(tau).position;
            let world = match foot {
                FootMotion::Fixed(f) => *f,
                FootMotion::Swing(sw) => sw.at(tau).0,
            };
            path.at(s).matrix().transpose() * (world - path.position_at(s)) - mount
        }
    }

    /// The heel-frame foot ([`heel_foot`]) of a foot moving as `foot` while the
    /// body moves along `path` at `profile`; its largest speed and acceleration on
    /// `[m − h, m + h]` by central differences at 201 points (kept a step inside `[0, 1]`,
    /// where a stepping velocity is constant); and `Motion::on_interval`'s bounds there.
    fn differenced(
        path: &AttitudePath<f64>,
        profile: &Scaled<f64, AnyProfile<f64>>,
        foot: FootMotion<'_, f64>,
        m: f64,
        h: f64,
    ) -> (FootBounds<f64>, FootBounds<f64>) {
        let p = heel_foot(path, profile, foot);
        let d = 1e-4;
        let mut found = FootBounds {
            speed: 0.0f64,
            accel: 0.0f64,
        };
        for k in 0..=200 {
            let t = (m - h + 2.0 * h * f64::from(k) / 200.0).clamp(d, 1.0 - d);
            let (a, b, x) = (p(t - d), p(t + d), p(t));
            found.speed = found.speed.max((b - a).norm() / (2.0 * d));
            found.accel = found.accel.max((b - x * 2.0 + a).norm() / (d * d));
        }
        let motion = Motion::new(path, ProfilePeaks::of(profile), foot);
        let mid = profile.sample(m);
        (
            found,
            motion.on_interval(mid.velocity, mid.acceleration, m, h),
        )
    }

    /// The turn's bounds against the body's angular velocity and acceleration: never below
    /// them at random attitudes, turns and profile rates, and equal to them where they are
    /// attained: one axis turning (`|ω| = |Δ|·s'`, `|ω̇| = |Δ|·|s''|`), and the yaw with the
    /// next angle at constant rates (`|ω̇| = |Δα||Δβ|·s'²`, the rates' product alone).
    #[test]
    fn the_turn_bounds_hold_and_are_attained() {
        let mut draw = uniform(0x51_7cc1_b727_220a_u64);
        let motion_of = |delta: Attitude<f64>| {
            let path = AttitudePath::between(
                pose([0.0; 3], [0.0; 3]),
                BodyPose {
                    position: Vector3::zeros(),
                    attitude: delta,
                },
            )
            .unwrap();
            Motion::new(
                &path,
                ProfilePeaks::of(&unit_profile(4)),
                FootMotion::Fixed(&Vector3::x()),
            )
        };
        for _ in 0..2000 {
            let delta = Attitude::new(draw(-2.0, 2.0), draw(-2.0, 2.0), draw(-2.0, 2.0));
            let e = Attitude::new(draw(-3.0, 3.0), draw(-1.5, 1.5), draw(-3.0, 3.0));
            let (sd, sdd) = (draw(-2.0, 2.0), draw(-6.0, 6.0));
            let rates = Attitude::from_vector(&(delta.to_vector() * sd));
            let accelerations = Attitude::from_vector(&(delta.to_vector() * sdd));
            let (w, wd) = motion_of(delta).turn_bounds(sd.abs(), sdd.abs());
            let omega = e.angular_velocity(&rates).norm();
            let omega_dot = e.angular_acceleration(&rates, &accelerations).norm();
            assert!(omega <= w, "{omega} above {w}");
            assert!(omega_dot <= wd, "{omega_dot} above {wd}");
        }
        let e = Attitude::new(0.4, -0.3, 0.2);
        for delta in [
            Attitude::new(0.7, 0.0, 0.0),
            Attitude::new(0.0, -0.7, 0.0),
            Attitude::new(0.0, 0.0, 0.7),
        ] {
            let rates = Attitude::from_vector(&(delta.to_vector() * 1.5));
            let accelerations = Attitude::from_vector(&(delta.to_vector() * -4.0));
            let (w, wd) = motion_of(delta).turn_bounds(1.5, 4.0);
            let tight = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
            assert!(tight(e.angular_velocity(&rates).norm(), w), "{delta:?}");
            assert!(
                tight(e.angular_acceleration(&rates, &accelerations).norm(), wd),
                "{delta:?}"
            );
        }
        let delta = Attitude::new(0.7, -0.5, 0.0);
        let rates = Attitude::from_vector(&(delta.to_vector() * 1.5));
        let (_, wd) = motion_of(delta).turn_bounds(1.5, 0.0);
        let omega_dot = e.angular_acceleration(&rates, &Attitude::new(0.0, 0.0, 0.0));
        assert!(
            (omega_dot.norm() - wd).abs() <= 1e-12 * wd,
            "{omega_dot} {wd}"
        );
    }

    /// The foot's bounds on an interval, for random swings, lifts, fixed feet, shifts and
    /// turns with every profile on random intervals: never below the differenced foot.
    #[test]
    fn the_interval_foot_bounds_hold_for_every_motion() {
        let mut draw = uniform(0x2f6b_3c9d_u64);
        for case in 0..600 {
            let path = random_path(&mut draw);
            let profile = unit_profile(case as u8);
            let sw = random_swing(&mut draw, case);
            let h = 0.25 * draw(0.0, 1.0).powi(3);
            let m = draw(h, 1.0 - h);
            for foot in [FootMotion::Swing(&sw), FootMotion::Fixed(&sw.from)] {
                let (found, bound) = differenced(&path, &profile, foot, m, h);
                let tol = 1e-5 * (1.0 + bound.accel);
                assert!(
                    found.speed <= bound.speed * (1.0 + 1e-7),
                    "case {case}: speed {} above {bound:?}",
                    found.speed
                );
                assert!(
                    found.accel <= bound.accel + tol,
                    "case {case}: acceleration {} above {bound:?}",
                    found.accel
                );
            }
        }
    }

    /// Motions one at a time: a foot, the body shifting without turning, yawing about an origin
    /// level with the foot, holding still, and a swing (lifted by `height`).
    pub(crate) struct Alone {
        pub(crate) foot: Vector3<f64>,
        pub(crate) shift: AttitudePath<f64>,
        pub(crate) yaw: AttitudePath<f64>,
        pub(crate) still: AttitudePath<f64>,
        pub(crate) swing: Swing<f64>,
    }

    pub(crate) fn alone(height: f64) -> Alone {
        Alone {
            foot: Vector3::new(0.25, 0.1, -0.05),
            shift: AttitudePath::between(
                pose([0.0, 0.0, 0.0], [20.0, -5.0, 3.0]),
                pose([0.05, -0.03, 0.02], [20.0, -5.0, 3.0]),
            )
            .unwrap(),
            yaw: AttitudePath::between(
                pose([0.05, 0.0, -0.05], [0.0; 3]),
                pose([0.05, 0.0, -0.05], [40.0, 0.0, 0.0]),
            )
            .unwrap(),
            still: AttitudePath::between(pose([0.0; 3], [0.0; 3]), pose([0.0; 3], [0.0; 3]))
                .unwrap(),
            swing: Swing {
                from: Vector3::new(0.2, -0.05, -0.1),
                to: Vector3::new(0.25, 0.05, -0.1),
                up: Vector3::z(),
                height,
                shape: SwingShape::Quintic,
            },
        }
    }

    /// Each motion alone on a tiny interval, where the bound is attained: the body shifting
    /// (speed where ṡ peaks, acceleration where s̈ does), turning about one axis (the speed,
    /// the centripetal acceleration where s̈ is zero, the tangential one where ṡ is), and a
    /// swing on a still body (its speed and acceleration at the interval's midpoint).
    #[test]
    fn the_interval_foot_bounds_are_attained_by_each_motion_alone() {
        let h = 1e-5;
        let quintic = unit_profile(4);
        let trapezoid = unit_profile(2);
        let peak_s2 = 0.5 - 3f64.sqrt() / 6.0;
        let Alone {
            foot,
            shift,
            yaw,
            still,
            swing: sw,
        } = alone(0.04);
        let near = |found: f64, bound: f64, what: &str| {
            assert!(
                found <= bound * (1.0 + 1e-7),
                "{what}: {found} above {bound}"
            );
            assert!(
                bound <= found * (1.0 + 2e-3),
                "{what}: {bound} against {found}"
            );
        };
        let fixed = FootMotion::Fixed(&foot);
        let (f, b) = differenced(&shift, &quintic, fixed, 0.5, h);
        near(f.speed, b.speed, "shift, speed");
        let (f, b) = differenced(&shift, &quintic, fixed, peak_s2, h);
        near(f.accel, b.accel, "shift, acceleration");
        let (f, b) = differenced(&yaw, &quintic, fixed, 0.37, h);
        near(f.speed, b.speed, "yaw, speed");
        let (f, b) = differenced(&yaw, &quintic, fixed, 0.5, h);
        near(f.accel, b.accel, "yaw, centripetal");
        let (f, b) = differenced(&yaw, &trapezoid, fixed, 2.0 * h, h);
        near(f.accel, b.accel, "yaw, tangential");
        for m in [0.2, 0.5, 0.7] {
            let (f, b) = differenced(&still, &quintic, FootMotion::Swing(&sw), m, h);
            near(f.speed, b.speed, "swing, speed");
            near(f.accel, b.accel, "swing, acceleration");
        }
        // A level swing across the yawing body's front, against the turn: halfway, where the
        // profile and the swing are at their fastest, it moves straight against the turn's
        // sweep at 0.2 m from the body origin, so its speeds add. The bound takes the foot's
        // distance there, not the swing's farthest.
        let across = Swing {
            from: Vector3::new(0.25, 0.1, -0.05),
            to: Vector3::new(0.25, -0.1, -0.05),
            height: 0.0,
            ..sw
        };
        let (f, b) = differenced(&yaw, &quintic, FootMotion::Swing(&across), 0.5, h);
        near(f.speed, b.speed, "a swing against the turn, speed");
        // A short one, on a wider interval: the distance grows by the swing's speed bound
        // times the half-width, nothing more.
        let short = Swing {
            from: Vector3::new(0.25, 0.01, -0.05),
            to: Vector3::new(0.25, -0.01, -0.05),
            ..across
        };
        let (f, b) = differenced(&yaw, &quintic, FootMotion::Swing(&short), 0.5, 1e-4);
        near(f.speed, b.speed, "a short swing against the turn, speed");
    }

    /// A foot that stays put while the body yaws and moves sideways along the turn's sweep:
    /// late in the path its distance from the body origin has grown by the shift, and its
    /// speeds add, so the bound must count the shift in the distance.
    #[test]
    fn the_interval_foot_distance_counts_the_shift() {
        let path = AttitudePath::between(
            pose([0.05, 0.0, -0.05], [0.0; 3]),
            pose([0.05, 0.1, -0.05], [40.0, 0.0, 0.0]),
        )
        .unwrap();
        let still = Swing {
            from: Vector3::new(0.25, 0.0, -0.05),
            to: Vector3::new(0.25, 0.0, -0.05),
            up: Vector3::z(),
            height: 0.0,
            shape: SwingShape::Quintic,
        };
        for m in [0.8, 0.9, 0.95] {
            let (f, b) = differenced(&path, &unit_profile(4), FootMotion::Swing(&still), m, 1e-5);
            assert!(f.speed <= b.speed, "at {m}: {} above {b:?}", f.speed);
        }
    }

    /// A foot path that stands still at `p0` except for a tent around `x0`: it moves out along
    /// the unit vector `u` at speed `v` for `w`, and back. Its speed bound is `v`, attained.
    struct Tent {
        p0: Vector3<f64>,
        u: Vector3<f64>,
        x0: f64,
        w: f64,
        v: f64,
    }

    impl FootPath<f64> for Tent {
        fn foot(&self, x: f64) -> Vector3<f64> {
            self.p0 + self.u * (self.v * (self.w - (x - self.x0).abs()).max(0.0))
        }
        fn speed_bound(&self) -> f64 {
            self.v
        }
    }

    /// Leg 2 of the paper's robot (heel frame along its coxa at θ1 = 0) with wide limits, the
    /// coxa's upper one at `coxa_max`.
    fn wide_leg(coxa_max: f64) -> Leg<f64> {
        let mut spec = *crate::paper_prototype::<f64>().legs()[1].spec();
        spec.limits.coxa.min = -2.0;
        spec.limits.coxa.max = coxa_max;
        spec.limits.femur.min = -3.0;
        spec.limits.femur.max = 3.0;
        spec.limits.tibia.min = -3.3;
        spec.limits.tibia.max = 0.0;
        Leg::new(spec).unwrap()
    }

    /// A test's rate proof: its result, the largest rates found at 20 001 instants (`None` if
    /// some instant does not map), and whether every starting interval's midpoint maps.
    type TestProof = (
        Result<RateProof<f64>, (f64, RateFailure<f64>)>,
        Option<[f64; 3]>,
        bool,
    );

    /// A swing on a still body whose lift carries the foot along the femur-to-foot line to
    /// `gap` (m) short of the edge of the reach at mid-swing (beyond it if negative): straight
    /// out to full reach, or with `folded` in to the folded knee's; reaching forwards or, with
    /// `behind`, backwards over the coxa axis. The rate proof's result for it, the largest rates
    /// found at 20 001 instants (`None` if some instant does not map), and whether every
    /// starting interval's midpoint maps.
    fn rates_near_the_edge(gap: f64, behind: bool, folded: bool, tight: bool) -> TestProof {
        let leg = wide_leg(2.0);
        let links = leg.links();
        let reach = links.femur + links.tibia;
        let forwards = if behind { -1.0 } else { 1.0 };
        // Folded, the foot is close to the femur joint: steeply below it, clear of the coxa axis.
        let down = if folded { 60f64 } else { 30f64 }.to_radians();
        let u = Vector3::new(forwards * down.cos(), 0.0, -down.sin());
        let femur = Vector3::new(links.coxa, 0.0, 0.0);
        let mount = leg.mount();
        let (edge, inwards) = if folded {
            ((links.femur - links.tibia).abs(), -1.0)
        } else {
            (reach, 1.0)
        };
        let start = mount + femur + u * (edge - inwards * 0.02);
        let sw = Swing {
            from: start,
            to: start,
            up: u * inwards,
            height: 0.02 - gap,
            shape: SwingShape::Quintic,
        };
        let family = if behind {
            Family::Behind
        } else {
            Family::Ahead
        };
        prove_swing(&leg, &sw, family, tight)
    }

    /// The rate proof for leg `leg` on a still body while its foot swings along `sw`, on the
    /// branch it starts in (which must be of `family`); the largest rates found at 20 001
    /// instants (`None` if some instant does not map), and whether every starting interval's
    /// midpoint maps.
    fn prove_swing(leg: &Leg<f64>, sw: &Swing<f64>, family: Family, tight: bool) -> TestProof {
        let still =
            AttitudePath::between(pose([0.0; 3], [0.0; 3]), pose([0.0; 3], [0.0; 3])).unwrap();
        prove_level(leg, &still, 4, FootMotion::Swing(sw), family, tight)
    }

    /// The rate proof for leg `leg` while the body moves along `path` without turning (level
    /// throughout) with the profile `unit_profile(kind)`, its foot moving as `foot`; as
    /// [`prove_swing`].
    fn prove_level(
        leg: &Leg<f64>,
        path: &AttitudePath<f64>,
        kind: u8,
        foot: FootMotion<'_, f64>,
        family: Family,
        tight: bool,
    ) -> TestProof {
        // With `tight`, bounds close to the rates found where there are any; else a fixed goal
        // far above any rate, so that only the reach can make the proof halve, and the bounds
        // are those of the starting intervals, where the peaks fall between the midpoints.
        let goal = |found: Option<[f64; 3]>, _: &dyn Fn(f64) -> [f64; 3]| match found {
            Some(start) if tight => RateGoal::Tight { start, rtol: 1e-3 },
            _ => RateGoal::Below([1e9; 3]),
        };
        prove_level_to(leg, path, kind, foot, family, goal, true)
    }

    /// As [`prove_level`], against the goal `goal(found, rates)` makes from the largest rates
    /// found and the joint rates' magnitudes at τ, with the second-order bound (as the planner
    /// runs it) or with the first-order one alone.
    fn prove_level_to(
        leg: &Leg<f64>,
        path: &AttitudePath<f64>,
        kind: u8,
        foot: FootMotion<'_, f64>,
        family: Family,
        goal: impl FnOnce(Option<[f64; 3]>, &dyn Fn(f64) -> [f64; 3]) -> RateGoal<f64>,
        second_order: bool,
    ) -> TestProof {
        let profile = unit_profile(kind);
        prove_level_on(leg, path, &profile, foot, family, goal, second_order)
    }

    /// As [`prove_level_to`], with `profile` at period 1.
    fn prove_level_on(
        leg: &Leg<f64>,
        path: &AttitudePath<f64>,
        profile: &Scaled<f64, AnyProfile<f64>>,
        foot: FootMotion<'_, f64>,
        family: Family,
        goal: impl FnOnce(Option<[f64; 3]>, &dyn Fn(f64) -> [f64; 3]) -> RateGoal<f64>,
        second_order: bool,
    ) -> TestProof {
        assert_eq!(turn_rate_bound(&path.delta()), 0.0);
        let mount = leg.mount();
        let point = |tau: f64| {
            let x = profile.sample(tau);
            let (world, v) = match foot {
                FootMotion::Swing(sw) => {
                    let (p, v, _) = sw.at(tau);
                    (p, v)
                }
                FootMotion::Fixed(f) => (*f, Vector3::zeros()),
            };
            let p = world - path.position_at(x.position) - mount;
            let v = v - path.translation() * x.velocity;
            let sol = leg.solve(&p)?;
            Ok((p, leg.rates_at(&sol, &v)?))
        };
        let (start, _) = point(0.0).unwrap();
        let branch = leg.branch(&leg.solve(&start).unwrap().joints);
        assert_eq!(branch.family(), family);
        let mut found = Some([0.0f64; 3]);
        for k in 0..=20_000 {
            match (point(f64::from(k) / 20_000.0), found.as_mut()) {
                (Ok((_, f)), Some(found)) => {
                    for j in 0..3 {
                        found[j] = found[j].max(f[j].abs());
                    }
                }
                _ => found = None,
            }
        }
        let n = START_INTERVALS as f64;
        let midpoints_map = (0..START_INTERVALS).all(|k| point((k as f64 + 0.5) / n).is_ok());
        let motion = Motion::new(path, ProfilePeaks::of(profile), foot);
        let rates = |tau: f64| point(tau).map_or([f64::NAN; 3], |(_, f)| f.abs().into());
        let goal = goal(found, &rates);
        // The second-order bound's inputs, as the planner gives them: the joints' accelerations
        // and the foot's motion with the profile's jerk between its knots.
        let accelerations = |tau: f64| {
            SECOND_ORDER_AT.with(|at| at.borrow_mut().push(tau));
            let x = profile.sample(tau);
            let (world, v, a) = match foot {
                FootMotion::Swing(sw) => sw.at(tau),
                FootMotion::Fixed(f) => (*f, Vector3::zeros(), Vector3::zeros()),
            };
            let p = world - path.position_at(x.position) - mount;
            let v = v - path.translation() * x.velocity;
            let a = a - path.translation() * x.acceleration;
            let sol = leg.solve(&p)?;
            let rates = leg.rates_at(&sol, &v)?;
            leg.accelerations_at(&sol, &rates, &a)
        };
        let knots = profile.knots();
        let knots = knots.as_slice();
        let jerk = JerkMotion {
            motion: Motion::new(
                path,
                ProfilePeaks {
                    s3: profile.peak_jerk_between_knots(),
                    ..ProfilePeaks::of(profile)
                },
                foot,
            ),
            turn_cubed: turn_cubed(&path.delta()),
            knots: if profile.peak_jerk().is_finite() || knots.len() < 3 {
                &[]
            } else {
                &knots[1..knots.len() - 1]
            },
        };
        let proof = prove_rates(
            leg,
            &branch,
            &motion,
            |tau| {
                let x = profile.sample(tau);
                (x.velocity, x.acceleration)
            },
            point,
            second_order.then_some(SecondOrder {
                jerk: &jerk,
                accelerations,
            }),
            goal,
        );
        (proof, found, midpoints_map)
    }

    /// A fixed foot seen from a body that translates at a constant rate (the linear baseline
    /// between its steps): the foot moves on a straight line at constant speed, so the joints'
    /// accelerations are all velocity-squared terms, and the bounds, which rest on them, still
    /// hold: the tight ones, and those of the starting intervals alone. The foot moving in, out
    /// and up, and across.
    #[test]
    fn a_rate_proof_holds_where_the_joint_accelerations_are_all_velocity_terms() {
        let leg = wide_leg(2.0);
        let mount = leg.mount();
        for (foot, shift, family) in [
            ([0.16, 0.0, -0.09], [-0.05, 0.0, 0.0], Family::Ahead),
            ([0.16, 0.0, -0.09], [0.03, 0.0, 0.04], Family::Ahead),
            ([0.14, 0.02, -0.10], [0.0, 0.1, 0.0], Family::Ahead),
        ] {
            let foot = mount + Vector3::from(foot);
            let path =
                AttitudePath::between(pose([0.0; 3], [0.0; 3]), pose(shift, [0.0; 3])).unwrap();
            for (kind, tight) in [(3, true), (3, false), (4, true), (4, false)] {
                let (proof, found, _) =
                    prove_level(&leg, &path, kind, FootMotion::Fixed(&foot), family, tight);
                let case = format!("{foot:?} {shift:?} profile {kind}, tight {tight}");
                let (bounds, found) = (proof.expect(&case).bounds, found.expect(&case));
                for j in 0..3 {
                    assert!(bounds[j] >= found[j], "{case}: {bounds:?} below {found:?}");
                }
            }
        }
    }

    /// Close to the edge of the reach, straight or folded (the knee's rate grows as the
    /// reciprocal of its sine), the bounds hold, tight or from the starting intervals alone
    /// (whose midpoints miss the peak); a foot that leaves the reach for a moment
    /// between the starting intervals' midpoints is refused, because each interval's whole ball
    /// of foot positions must be regular, not only its midpoint. At full reach both in front of
    /// the coxa axis and behind it, where the reach is measured from the femur joint on the far
    /// side.
    #[test]
    fn a_rate_proof_near_the_edge_of_the_reach_looks_at_the_whole_ball() {
        for (behind, folded) in [(false, false), (true, false), (false, true)] {
            let case = format!("behind {behind}, folded {folded}");
            for gap in [1e-3, 1e-4, 1e-5] {
                for tight in [true, false] {
                    let (proof, found, _) = rates_near_the_edge(gap, behind, folded, tight);
                    let (bounds, found) = (proof.unwrap().bounds, found.unwrap());
                    for j in 0..3 {
                        assert!(
                            bounds[j] >= found[j],
                            "gap {gap}, {case}, tight {tight}: {bounds:?} below {found:?}"
                        );
                    }
                }
            }
            let (proof, found, midpoints_map) = rates_near_the_edge(-3e-5, behind, folded, false);
            assert!(midpoints_map && found.is_none(), "{case}");
            assert!(
                matches!(proof, Err((_, RateFailure::Mapping(_)))),
                "{case}: {proof:?}"
            );
        }
    }

    std::thread_local! {
        /// The midpoints where [`prove_level_to`]'s proof asked for the joints' accelerations
        /// (the second-order bound), in this test's thread.
        static SECOND_ORDER_AT: std::cell::RefCell<Vec<f64>> =
            const { std::cell::RefCell::new(Vec::new()) };
    }

    /// The half-width of the interval a rate proof's midpoint `m` belongs to: the one dyadic
    /// width `w = 2⁻⁽⁵⁺ᵈ⁾` (halvings of the 32 starting intervals) with `m/w − 1/2` whole.
    fn half_width_of(m: f64) -> f64 {
        (0..40)
            .map(|d| 1.0 / (32.0 * 2f64.powi(d)))
            .find(|w| {
                let k = m / w - 0.5;
                k.fract() == 0.0
            })
            .expect("a dyadic midpoint")
            / 2.0
    }

    /// A wide leg, a foot fixed in W in front of it, and a body that shifts along all three
    /// axes without turning.
    fn foot_under_a_shift() -> (Leg<f64>, Vector3<f64>, AttitudePath<f64>) {
        let leg = wide_leg(2.0);
        let foot = leg.mount() + Vector3::new(0.14, 0.02, -0.10);
        let shift = pose([0.03, 0.1, 0.04], [0.0; 3]);
        let path = AttitudePath::between(pose([0.0; 3], [0.0; 3]), shift).unwrap();
        (leg, foot, path)
    }

    /// The second-order bound is looked up only where the first-order one falls short, and
    /// never on an interval with a knot of the trapezoid inside, where `s''` jumps and no
    /// Taylor bound through it holds: a fixed foot under a body that shifts, against a goal
    /// far above every rate (the starting intervals prove it at first order: no look-up),
    /// and against a tight goal (look-ups, none across a knot), with the trapezoid and with
    /// the S-curve (no knot where the acceleration jumps: look-ups anywhere).
    #[test]
    fn the_second_order_bound_is_used_only_where_needed_and_never_across_a_jump() {
        let (leg, foot, path) = foot_under_a_shift();
        // The trapezoid's knots at 0.29 and 0.71, inside starting intervals (dyadic knots
        // would only ever be interval ends); the S-curve's.
        let trapezoid = AnyProfile::from(crate::Trapezoidal::new(1.0, 0.29).unwrap());
        for (jumps, profile) in [
            (true, Scaled::new(trapezoid, 1.0).unwrap()),
            (false, unit_profile(0)),
        ] {
            let knots = profile.knots();
            let knots = knots.as_slice();
            let inner = &knots[1..knots.len() - 1];
            assert!(!inner.is_empty(), "{profile:?}");
            for tight in [false, true] {
                SECOND_ORDER_AT.with(|at| at.borrow_mut().clear());
                let goal = |found: Option<[f64; 3]>, _: &dyn Fn(f64) -> [f64; 3]| match found {
                    Some(start) if tight => RateGoal::Tight { start, rtol: 1e-3 },
                    _ => RateGoal::Below([1e9; 3]),
                };
                let foot = FootMotion::Fixed(&foot);
                let (proof, found, _) =
                    prove_level_on(&leg, &path, &profile, foot, Family::Ahead, goal, true);
                let case = format!("jumps {jumps}, tight {tight}");
                let (proof, found) = (proof.expect(&case), found.expect(&case));
                for j in 0..3 {
                    assert!(proof.bounds[j] >= found[j], "{case}: {proof:?}");
                }
                let at = SECOND_ORDER_AT.with(|at| at.borrow().clone());
                if !tight {
                    assert_eq!(proof.intervals, START_INTERVALS, "{case}");
                    assert!(at.is_empty(), "{case}: {at:?}");
                    continue;
                }
                assert!(at.len() > 4, "{case}: {at:?}");
                let across = |m: f64| {
                    let h = half_width_of(m);
                    inner.iter().any(|&k| k > m - h && k < m + h)
                };
                if jumps {
                    let crossing: Vec<_> = at.iter().filter(|&&m| across(m)).collect();
                    assert!(crossing.is_empty(), "{case}: across a knot at {crossing:?}");
                } else {
                    // The S-curve's knots are not jumps: the bound is used across them too.
                    assert!(at.iter().any(|&m| across(m)), "{case}: {at:?}");
                }
            }
        }
    }

    /// Whether `m` is the midpoint of one of the narrowest intervals the halving looks at: of
    /// width 2⁻³⁰, the first below [`MIN_WIDTH`] from the starting width 2⁻⁵, so an odd
    /// multiple of 2⁻³¹.
    fn at_the_narrowest_width(m: f64) -> bool {
        let k = m * 2f64.powi(31);
        k.fract() == 0.0 && k % 2.0 == 1.0
    }

    /// A fixed goal a hair (1e-11 of itself) above one joint's peak rate, and far above the
    /// others', for the first-order bound alone: no midpoint finds a rate above it and no
    /// interval wider than the narrowest proves a bound below it, so the proof halves towards
    /// the peak until it gives up there, naming that joint and a bound above its goal. Where
    /// the peak is at an end of the motion, with the rate steepest there (the linear baseline's
    /// velocity steps), the bound's slack and the rate's fall are both linear in the width, a
    /// few intervals per level stay unproven, and the proof is refused at the narrowest width.
    /// Where the peak is a smooth maximum inside, the rate falls only quadratically, ever more
    /// intervals around it stay unproven as they narrow, and the budget runs out first.
    ///
    /// The second-order bound's slack is quadratic in the width, at a smooth maximum (where
    /// the acceleration vanishes) and at an end (where its first-order term follows the rate's
    /// rise): it proves every one of those goals, with a bound between the peak and the goal,
    /// in few intervals. A fixed foot under a body that shifts along all three axes.
    #[test]
    fn a_goal_a_hair_above_a_peak_is_refused_naming_its_joint() {
        let (leg, foot, path) = foot_under_a_shift();
        // The profile, the joint, and whether its peak is at the end.
        for (kind, joint, at_end) in [
            (3, Joint::Coxa, false),
            (3, Joint::Femur, true),
            (3, Joint::Tibia, true),
            (4, Joint::Coxa, false),
            (4, Joint::Femur, false),
            (4, Joint::Tibia, false),
        ] {
            let j = joint.index();
            let (mut at, mut peak, mut hair) = (0.0, 0.0, 0.0);
            let goal = |_: Option<[f64; 3]>, rates: &dyn Fn(f64) -> [f64; 3]| {
                // The peak: the best of 1001 instants, refined by golden sections.
                let g = |tau: f64| rates(tau)[j];
                let best = (0..=1000).map(|k| f64::from(k) / 1000.0);
                let best = best.fold(0.0, |b: f64, t| if g(t) > g(b) { t } else { b });
                let (mut lo, mut hi) = ((best - 1e-3).max(0.0), (best + 1e-3).min(1.0));
                let r = (5f64.sqrt() - 1.0) / 2.0;
                (at, peak) = (best, g(best));
                for _ in 0..200 {
                    let (x1, x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
                    let (g1, g2) = (g(x1), g(x2));
                    for (x, v) in [(x1, g1), (x2, g2)] {
                        if v > peak {
                            (at, peak) = (x, v);
                        }
                    }
                    if g1 > g2 {
                        hi = x2;
                    } else {
                        lo = x1;
                    }
                }
                hair = peak * (1.0 + 1e-11);
                let mut goals = [1e9; 3];
                goals[j] = hair;
                RateGoal::Below(goals)
            };
            let foot = FootMotion::Fixed(&foot);
            let (proof, _, _) = prove_level_to(&leg, &path, kind, foot, Family::Ahead, goal, false);
            let case = format!("profile {kind}, {joint}: peak {peak} at {at}");
            assert!(peak > 0.5, "{case}");
            assert_eq!(at > 1.0 - 1e-6, at_end, "{case}");
            assert!(at_end || at > 0.1, "{case}");
            match proof {
                Err((
                    m,
                    RateFailure::Exceeds {
                        joint: named,
                        value,
                    },
                )) if named == joint
                    && value > hair
                    && value < peak * (1.0 + 1e-4)
                    && at_the_narrowest_width(m) == at_end
                    && (m - at).abs() < 1e-3 => {}
                other => panic!("{case}: {other:?}"),
            }
            // The same goal (the goal closure is deterministic) with the second-order bound.
            let goal = |_: Option<[f64; 3]>, _: &dyn Fn(f64) -> [f64; 3]| {
                let mut goals = [1e9; 3];
                goals[j] = hair;
                RateGoal::Below(goals)
            };
            let (second, _, _) = prove_level_to(&leg, &path, kind, foot, Family::Ahead, goal, true);
            let proof = second.unwrap_or_else(|e| panic!("{case}, second order: {e:?}"));
            assert!(proof.bounds[j] >= peak && proof.bounds[j] <= hair, "{case}");
            assert!(proof.intervals < 1000, "{case}: {proof:?}");
        }
    }

    /// A fixed foot under a body that shifts at a constant rate (the linear baseline), ending
    /// with the foot at the edge of the reach, straight or folded, in front of the coxa axis or
    /// behind it. Every interval's midpoint maps, but the last interval's ball of foot
    /// positions reaches the edge however narrow it is: the proof halves towards the end and is
    /// refused as singular at the narrowest width, neither halving past it nor giving up sooner.
    #[test]
    fn a_foot_that_ends_at_the_edge_of_the_reach_is_refused_at_the_narrowest_width() {
        let leg = wide_leg(2.0);
        let links = *leg.links();
        for (behind, folded) in [(false, false), (true, false), (false, true)] {
            let case = format!("behind {behind}, folded {folded}");
            let forwards = if behind { -1.0 } else { 1.0 };
            let down = if folded { 60f64 } else { 30f64 }.to_radians();
            let u = Vector3::new(forwards * down.cos(), 0.0, -down.sin());
            let (edge, inwards) = if folded {
                ((links.femur - links.tibia).abs(), -1.0)
            } else {
                (links.femur + links.tibia, 1.0)
            };
            let femur = Vector3::new(links.coxa, 0.0, 0.0);
            let foot = leg.mount() + femur + u * edge;
            let from = (u * (0.02 * inwards)).into();
            let path = AttitudePath::between(pose(from, [0.0; 3]), pose([0.0; 3], [0.0; 3]));
            let family = if behind {
                Family::Behind
            } else {
                Family::Ahead
            };
            let foot = FootMotion::Fixed(&foot);
            let (proof, _, _) = prove_level(&leg, &path.unwrap(), 3, foot, family, false);
            match proof {
                Err((m, RateFailure::Mapping(Error::Singular { .. })))
                    if at_the_narrowest_width(m) && m > 1.0 - 1e-3 => {}
                other => panic!("{case}: {other:?}"),
            }
        }
    }

    /// A foot that crosses the coxa axis halfway through its swing, on the boundary between two
    /// starting intervals, so that every starting midpoint maps: the proof is refused there,
    /// because each interval's ball must keep clear of the axis.
    #[test]
    fn a_rate_proof_refuses_a_foot_crossing_the_coxa_axis_between_midpoints() {
        let leg = wide_leg(2.0);
        let links = leg.links();
        let z = -0.6 * (links.femur + links.tibia);
        let sw = Swing {
            from: leg.mount() + Vector3::new(0.03, 0.01, z),
            to: leg.mount() + Vector3::new(-0.03, -0.01, z),
            up: Vector3::z(),
            height: 0.0,
            shape: SwingShape::Quintic,
        };
        let (proof, found, midpoints_map) = prove_swing(&leg, &sw, Family::Ahead, false);
        assert!(midpoints_map && found.is_none());
        assert!(proof.is_err(), "{proof:?}");
    }

    /// The tent of height `rise` (m) around x = 1/32, one of the starting intervals' ends: every
    /// starting midpoint sees the foot at rest, so only the bounds can tell the proof that the
    /// foot leaves.
    fn tent(p0: Vector3<f64>, u: Vector3<f64>, rise: f64) -> Tent {
        let w = 1.0 / 64.0;
        Tent {
            p0,
            u: u.normalize(),
            x0: 1.0 / 32.0,
            w,
            v: rise / w,
        }
    }

    /// Soundness against paths built to slip between the intervals: the foot steps out along a
    /// tent that starts and ends between two starting midpoints, at the speed the bound allows,
    /// and crosses a joint limit, the edge of the reach (straight or folded) or the coxa axis
    /// only near its peak. The proof, whose bounds are what it has to see the tent by, refuses
    /// every one; with the foot at rest it proves the same leg.
    #[test]
    fn a_foot_that_slips_out_between_the_intervals_is_caught() {
        // Only the error's kind matters here (the leg's own error is large, so not returned).
        let certify = |leg: &Leg<f64>, q0: Vector3<f64>, path: &Tent| {
            certify_leg(leg, 2, &leg.branch(&q0), path, START_INTERVALS).map_err(|(_, e)| e)
        };
        let at_rest = |p0| tent(p0, Vector3::x(), 0.0);
        // The coxa: the foot steps sideways, turning the coxa by about 0.039 rad at the peak,
        // against a limit 99% of the way there.
        let q0 = Vector3::new(0.0, 0.2, -1.4);
        let probe = wide_leg(1.0);
        let p0 = probe.forward(&q0);
        let side = tent(p0, Vector3::new(-p0.y, p0.x, 0.0), 0.008);
        let peak = probe
            .solve_on(&side.foot(side.x0), &probe.branch(&q0))
            .unwrap()
            .joints
            .x;
        let leg = wide_leg(0.99 * peak);
        assert!(certify(&leg, q0, &at_rest(p0)).is_ok());
        match certify(&leg, q0, &side) {
            Err(Error::JointLimit {
                joint: Joint::Coxa,
                leg: Some(2),
                ..
            }) => {}
            other => panic!("{other:?}"),
        }
        // The knee and the femur: the foot steps along its femur-to-foot line (only the knee
        // turns, at the rate the knee's bound allows), or across it in the leg's plane with the
        // tibia at right angles to that line (where the femur's bound is attained), against
        // a limit 99% of the way to the peak.
        let leg = wide_leg(1.0);
        let l = *leg.links();
        let femur_joint = Vector3::new(l.coxa, 0.0, 0.0);
        let right =
            ((l.tibia * l.tibia - l.femur * l.femur) - l.femur * l.femur - l.tibia * l.tibia)
                / (2.0 * l.femur * l.tibia);
        for (q0, across, joint) in [
            (Vector3::new(0.0, -0.5, -1.0), false, Joint::Tibia),
            (Vector3::new(0.0, -0.3, -right.acos()), true, Joint::Femur),
        ] {
            let p0 = leg.forward(&q0);
            let along = p0 - femur_joint;
            let u = if across {
                Vector3::new(along.z, 0.0, -along.x)
            } else {
                along
            };
            let step = tent(p0, u, 0.006);
            let j = joint.index();
            let peak = leg
                .solve_on(&step.foot(step.x0), &leg.branch(&q0))
                .unwrap()
                .joints[j];
            let mut spec = *leg.spec();
            let limit = q0[j] + 0.99 * (peak - q0[j]);
            let lim = match joint {
                Joint::Femur => &mut spec.limits.femur,
                _ => &mut spec.limits.tibia,
            };
            if peak > q0[j] {
                lim.max = limit;
            } else {
                lim.min = limit;
            }
            let narrow = Leg::new(spec).unwrap();
            assert!(certify(&narrow, q0, &at_rest(p0)).is_ok(), "{joint}");
            match certify(&narrow, q0, &step) {
                Err(Error::JointLimit { joint: j, .. }) if j == joint => {}
                other => panic!("{joint}: {other:?}"),
            }
        }
        // The reach: a leg all but straight (knee at −8°) steps out along its femur-to-foot
        // line to twice its gap to the reach; one all but folded (knee at −166°) steps in.
        let leg = wide_leg(1.0);
        let l = *leg.links();
        let femur_joint = Vector3::new(l.coxa, 0.0, 0.0);
        for (femur, knee, outwards) in [(-0.5, -0.14, 1.0), (1.0, -2.9, -1.0)] {
            let q0 = Vector3::new(0.0, femur, knee);
            let p0 = leg.forward(&q0);
            let d0 = (p0 - femur_joint).norm();
            let gap = if outwards > 0.0 {
                l.femur + l.tibia - d0
            } else {
                d0 - (l.femur - l.tibia).abs()
            };
            let out = tent(p0, (p0 - femur_joint) * outwards, 2.0 * gap);
            assert!(certify(&leg, q0, &at_rest(p0)).is_ok(), "knee {knee}");
            match certify(&leg, q0, &out) {
                Err(Error::OutOfReach { .. } | Error::Singular { .. }) => {}
                other => panic!("knee {knee}: {other:?}"),
            }
        }
        // The coxa axis: a foot 3 cm off it steps 3.5 cm in, past it.
        let q0 = Vector3::new(0.0, -0.3, -2.11);
        let p0 = leg.forward(&q0);
        let rho = (p0.x * p0.x + p0.y * p0.y).sqrt();
        assert!((0.01..0.05).contains(&rho), "{rho}");
        let inwards = tent(p0, Vector3::new(-p0.x, -p0.y, 0.0), rho + 0.005);
        assert!(certify(&leg, q0, &at_rest(p0)).is_ok());
        assert!(certify(&leg, q0, &inwards).is_err());
    }

    /// A foot that comes within 1e-8 rad of a coxa limit at one point (the tent's peak) and
    /// never crosses it is proven, by halving only around that point (on fewer than a hundred
    /// intervals in all here), with its smallest clearance found there.
    #[test]
    fn a_path_a_hair_from_a_limit_at_one_point_is_proven_by_halving_there() {
        let q0 = Vector3::new(0.0, 0.2, -1.4);
        let probe = wide_leg(1.0);
        let p0 = probe.forward(&q0);
        let side = tent(p0, Vector3::new(-p0.y, p0.x, 0.0), 0.008);
        let branch = probe.branch(&q0);
        let peak = probe
            .solve_on(&side.foot(side.x0), &branch)
            .unwrap()
            .joints
            .x;
        // At 3e-10 rad the halving goes some eighteen levels deep, into the left half each
        // time (the peak is the left end of the interval after it): the proof has to keep that
        // many halves pending.
        for hair in [1e-8, 3e-10] {
            let leg = wide_leg(peak + hair);
            let cert = certify_leg(&leg, 2, &branch, &side, START_INTERVALS).map_err(|(_, e)| e);
            let cert = cert.unwrap();
            assert_eq!(cert.joint, Joint::Coxa);
            assert!(
                cert.min_clearance > 0.0 && cert.min_clearance <= hair,
                "{cert:?}"
            );
            assert!((cert.at - side.x0).abs() < 1e-5, "{cert:?}");
            assert!(cert.intervals < 300, "{cert:?}");
        }
    }
}
