//! Follower legs: a new foothold on the ground plane and the swing to it (Eq. 23-26, [model: follower leg](crate::model#follower-leg)).
//!
//! **The foothold.** The paper takes the centre of the foot's reachable patch, an octahedron cut
//! by the ground plane, but never specifies that octahedron, so its [-18.8, 10.46, -10.96] cm for
//! leg 1 cannot be reproduced. This crate uses a documented approximation instead: the point of
//! the ground plane, near the leg's mid-range foot position, whose inverse kinematics at E_a is
//! deepest inside the joint limits. The score of a point is the smallest joint clearance divided
//! by that joint's half-range (1 at the centre of every range, 0 on a limit). A 31 × 31 grid,
//! aligned with the body's heading so that it turns with the body,
//! spanning the leg's full reach is searched, then an 11 × 11 grid around the best cell. So the
//! foothold is the best of a grid, not the exact optimum: measured on every leg of the three
//! presets, on a level and a tilted ground, at level and at the Section 5 target attitude, its
//! score is within 0.0123 of the best found by a 201 × 201 search of the same square
//! (`tests/foothold_search.rs`).
//! Candidates are kept in score order so that the planner can fall back to the next one when a
//! swing leaves the limits.
//!
//! **The swing.** `P(τ) = P_f + (P_a − P_f)·b(τ) + h·n·λ(τ)`, τ = t/T, with `b` the quintic
//! 10τ³ − 15τ⁴ + 6τ⁵ (Eq. 26 with the powers of t the print drops) or the septic
//! 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷, and a lift `λ` = 64τ³(1−τ)³ or 256τ⁴(1−τ)⁴ along the plane normal
//! `n`, peaking at `h` at mid-swing. Velocity and acceleration (and, for the septic, jerk) are
//! zero at both ends: the boundary conditions of Eq. 24. The paper drags the foot along the ground; `h = 0` does the same.

use nalgebra::Vector3;

use crate::error::Error;
use crate::kinematics::Branch;
use crate::mapping::BodyPose;
use crate::planner::SwingShape;
use crate::robot::Leg;
use crate::scalar::{c, Real};
use crate::stability::Plane;

/// How many foothold candidates are kept per follower.
pub const CANDIDATES: usize = 6;

/// Foothold candidates, best first: `(point, score)`.
pub type Candidates<T> = [(Vector3<T>, T); CANDIDATES];

/// A follower's foot path between two footholds, in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Swing<T: Real> {
    /// Where the foot starts, P_f (m).
    pub from: Vector3<T>,
    /// Where it lands, P_a (m).
    pub to: Vector3<T>,
    /// The lift direction (the ground normal, unit).
    pub up: Vector3<T>,
    /// The lift at mid-swing (m).
    pub height: T,
    /// The path shape.
    pub shape: SwingShape,
}

impl<T: Real> Swing<T> {
    /// The foot's position and its first two derivatives with respect to τ ∈ [0, 1] (clamped).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::planner::foothold::Swing;
    /// use hexapose::SwingShape;
    /// use hexapose::nalgebra::Vector3;
    /// let s = Swing { from: Vector3::zeros(), to: Vector3::x(), up: Vector3::z(), height: 0.03, shape: SwingShape::Quintic };
    /// let (p, v, a) = s.at(0.5);
    /// assert_relative_eq!(p, Vector3::new(0.5, 0.0, 0.03), epsilon = 1e-15);
    /// let (_, v0, a0) = s.at(0.0);
    /// assert_eq!((v0, a0), (Vector3::zeros(), Vector3::zeros()));
    /// # let _ = (v, a);
    /// ```
    pub fn at(&self, tau: T) -> (Vector3<T>, Vector3<T>, Vector3<T>) {
        let t = if tau.is_finite() {
            tau.clamp(T::zero(), T::one())
        } else {
            T::zero()
        };
        let g = t * (T::one() - t);
        let g1 = T::one() - c::<T>(2.0) * t;
        let (b, b1, b2, l, l1, l2) = match self.shape {
            SwingShape::Quintic => {
                let b = t * t * t * (c::<T>(10.0) + t * (c::<T>(-15.0) + c::<T>(6.0) * t));
                let b1 = c::<T>(30.0) * g * g;
                let b2 = c::<T>(60.0) * g * g1;
                let l = c::<T>(64.0) * g * g * g;
                let l1 = c::<T>(192.0) * g * g * g1;
                let l2 = c::<T>(384.0) * g * (g1 * g1 - g);
                (b, b1, b2, l, l1, l2)
            }
            SwingShape::Septic => {
                let t4 = t * t * t * t;
                let b = t4
                    * (c::<T>(35.0) + t * (c::<T>(-84.0) + t * (c::<T>(70.0) + c::<T>(-20.0) * t)));
                let b1 = c::<T>(140.0) * g * g * g;
                let b2 = c::<T>(420.0) * g * g * g1;
                let l = c::<T>(256.0) * g * g * g * g;
                let l1 = c::<T>(1024.0) * g * g * g * g1;
                let l2 = c::<T>(1024.0) * (c::<T>(3.0) * g * g * g1 * g1 - c::<T>(2.0) * g * g * g);
                (b, b1, b2, l, l1, l2)
            }
        };
        let d = self.to - self.from;
        let up = self.up * self.height;
        let inside = tau.is_finite() && tau > T::zero() && tau < T::one();
        let (v, a) = if inside {
            (d * b1 + up * l1, d * b2 + up * l2)
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        (self.from + d * b + up * l, v, a)
    }
}

/// The foothold score of a world point for `leg` with the body at `position` turned by
/// `at_rt`ᵀ: the smallest joint clearance over that joint's half-range, or `None` where the
/// point is unreachable or out of limits.
fn score<T: Real>(
    leg: &Leg<T>,
    branch: &Branch<T>,
    at_rt: &nalgebra::Matrix3<T>,
    position: &Vector3<T>,
    x: &Vector3<T>,
) -> Option<T> {
    let q = leg
        .solve_on(&(at_rt * (x - position) - leg.mount()), branch)
        .ok()?
        .joints;
    let lim = leg.limits();
    let two: T = c(2.0);
    let mut s = T::max_value().unwrap_or(T::one() / T::default_epsilon());
    for (j, l) in [lim.coxa, lim.femur, lim.tibia].iter().enumerate() {
        let half = (l.max - l.min) / two;
        let cl = l.clearance(q[j]);
        let sj = if half > T::zero() {
            cl / half
        } else {
            T::zero()
        };
        s = s.min(sj);
    }
    Some(s)
}

/// Inserts `(x, s)` into the best-first candidate list.
fn insert<T: Real>(
    best: &mut [(Vector3<T>, T); CANDIDATES],
    count: &mut usize,
    x: Vector3<T>,
    s: T,
) {
    let mut k = (*count).min(CANDIDATES);
    if k == CANDIDATES {
        if s <= best[CANDIDATES - 1].1 {
            return;
        }
        k -= 1;
    } else {
        *count += 1;
    }
    best[k] = (x, s);
    while k > 0 && best[k].1 > best[k - 1].1 {
        best.swap(k, k - 1);
        k -= 1;
    }
}

/// The foothold candidates of a follower leg on `plane` at the target pose, best first
/// (see the module docs for the approximation), each solved on `branch` (the branch the leg
/// stands in, so that its swing never changes solution). Each is `(point, score)`; `count` says
/// how many were found.
///
/// # Errors
/// [`Error::NoFoothold`] (naming `leg_number`) when no point of the plane is reachable inside
/// the limits.
///
/// # Example
/// ```
/// use hexapose::planner::foothold::footholds;
/// use hexapose::{paper_prototype, Attitude, BodyPose, Plane};
/// let robot = paper_prototype::<f64>();
/// let ground = Plane::horizontal(-0.11);
/// let target = BodyPose::from_attitude(Attitude::from_degrees([5.0, 18.0, 10.0]));
/// let leg = &robot.legs()[0];
/// let branch = leg.branch(&hexapose::nalgebra::Vector3::new(0.3, -0.1, -1.0));
/// let (cands, count) = footholds(leg, 1, &ground, &target, &branch)?;
/// assert!(count > 0 && cands[0].1 > 0.0);
/// assert!(ground.height_of(&cands[0].0).abs() < 1e-12);
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn footholds<T: Real>(
    leg: &Leg<T>,
    leg_number: usize,
    plane: &Plane<T>,
    at: &BodyPose<T>,
    branch: &Branch<T>,
) -> Result<(Candidates<T>, usize), Error> {
    let r = at.attitude.matrix();
    let position = &at.position;
    let rt = r.transpose();
    let lim = leg.limits();
    let two: T = c(2.0);
    let mid = Vector3::new(
        (lim.coxa.min + lim.coxa.max) / two,
        (lim.femur.min + lim.femur.max) / two,
        (lim.tibia.min + lim.tibia.max) / two,
    );
    let centre = plane.project_vertically(&(r * leg.foot_in_body(&mid) + position));
    let links = leg.links();
    let reach = links.coxa + links.femur + links.tibia;
    // A basis of the plane aligned with the body's heading at the target, so that the grid,
    // and with it the foothold, turns with the body: a turn about the vertical gives the same
    // foothold in the body frame whatever the heading.
    let n = plane.normal;
    let heading = r * Vector3::x();
    let mut u = heading - n * n.dot(&heading);
    if u.norm() < c(0.1) {
        // The body's x axis is nearly along the normal: take its y axis instead.
        let side = r * Vector3::y();
        u = side - n * n.dot(&side);
    }
    let u = u.normalize();
    let v = n.cross(&u);
    let mut best = [(Vector3::zeros(), -T::one()); CANDIDATES];
    let mut count = 0;
    let coarse = 15i32;
    let step = reach / c::<T>(coarse as f64);
    for a in -coarse..=coarse {
        for b in -coarse..=coarse {
            let x = centre + u * (step * c::<T>(a as f64)) + v * (step * c::<T>(b as f64));
            if let Some(s) = score(leg, branch, &rt, position, &x) {
                insert(&mut best, &mut count, x, s);
            }
        }
    }
    if count == 0 {
        return Err(Error::NoFoothold { leg: leg_number });
    }
    // Refine around the best coarse point.
    let seed = best[0].0;
    let fine = 5i32;
    let fstep = step / c::<T>(fine as f64);
    for a in -fine..=fine {
        for b in -fine..=fine {
            if a == 0 && b == 0 {
                continue;
            }
            let x = seed + u * (fstep * c::<T>(a as f64)) + v * (fstep * c::<T>(b as f64));
            if let Some(s) = score(leg, branch, &rt, position, &x) {
                insert(&mut best, &mut count, x, s);
            }
        }
    }
    Ok((best, count))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn swing_derivatives_match_finite_differences() {
        for shape in [SwingShape::Quintic, SwingShape::Septic] {
            let s = Swing {
                from: Vector3::new(0.1, 0.2, -0.1),
                to: Vector3::new(-0.05, 0.3, -0.12),
                up: Vector3::new(0.0, 0.1, 1.0).normalize(),
                height: 0.03,
                shape,
            };
            let h = 1e-6;
            for &t in &[0.1, 0.33, 0.5, 0.77, 0.95] {
                let (_, v, a) = s.at(t);
                let fd_v = (s.at(t + h).0 - s.at(t - h).0) / (2.0 * h);
                let fd_a = (s.at(t + h).1 - s.at(t - h).1) / (2.0 * h);
                assert_relative_eq!(v, fd_v, epsilon = 1e-6);
                assert_relative_eq!(a, fd_a, epsilon = 1e-5);
            }
            assert_relative_eq!(s.at(1.0).0, s.to, epsilon = 1e-15);
            assert_relative_eq!(
                s.at(0.5).0,
                (s.from + s.to) / 2.0 + s.up * 0.03,
                epsilon = 1e-15
            );
        }
    }
}
