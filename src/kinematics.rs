//! One leg: forward kinematics (Eq. 1), exact inverse kinematics ([model: one leg](crate::model#one-leg), replacing the printed
//! Eq. 2), the Jacobian (Eq. 4, with row 1's side sign corrected) and joint rates (Eq. 3).
//!
//! Everything here is in the leg's heel frame G_i: origin at the heel (coxa) joint, axes parallel
//! to the body frame B. With the mount yaw ψ and side sign σ of the leg, the foot is
//!
//! ```text
//! φ = ψ + σ·θ1,   r = l1 + l2·c2 + l3·c23,   z = l2·s2 + l3·s23
//! G_P = (r·cos φ, r·sin φ, z)
//! ```
//!
//! which is Eq. 1 exactly for the paper's legs (ψ = π, σ = -1 on the left; ψ = 0, σ = +1 on the
//! right).
//!
//! **Joint values.** Every joint vector a [`Leg`] method takes or returns (and so every joint
//! vector of the mapping, the planner, the controller and the simulator) is in the joints' own
//! values q, related to the model angles θ of the equations by the leg's
//! [`LegZeros`](crate::LegZeros): `q = direction·θ + offset` per joint. The equations
//! are evaluated in θ, converted here and nowhere else; limits are checked and reported in q,
//! and rates and accelerations are q̇ = direction·θ̇ and q̈ = direction·θ̈. Without zeros (the
//! identity) q is θ, bit for bit.

use nalgebra::{Matrix3, Vector3};

use crate::error::{f64_of, Error, Joint, LimitKind};
use crate::robot::Leg;
use crate::scalar::{all_finite, atan2, c, Real};

/// An inverse-kinematics solution with the intermediate values that the Jacobian and the joint
/// rates reuse, so that no trigonometric function is evaluated twice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegSolution<T: Real> {
    /// The joint values (rad): the model angles (θ1, θ2, θ3) through the leg's
    /// [`LegZeros`](crate::LegZeros), which are the angles themselves without zeros.
    pub joints: Vector3<T>,
    cos_phi: T,
    sin_phi: T,
    r: T,
    z: T,
    s23: T,
    c23: T,
    s3: T,
}

/// Which of the two inverse-kinematics families a solution belongs to ([model: one leg](crate::model#one-leg)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Family {
    /// r ≥ 0: the foot is in front of the coxa axis, the usual case.
    Ahead,
    /// r < 0: the foot is behind the coxa axis; θ1 is turned by π.
    Behind,
}

/// Which way the knee bends ([model: one leg](crate::model#one-leg)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Knee {
    /// sin θ3 ≤ 0: the knee points up and the tibia hangs down, the usual stance.
    Down,
    /// sin θ3 > 0: the knee is bent the other way.
    Up,
}

/// The inverse-kinematics branch a leg stands in, and the angles to continue from.
///
/// A foot position has up to four solutions within a turn of each joint (two [`Family`]s times
/// two [`Knee`]s), and every angle is defined only up to whole turns. A leg that moves must stay
/// on the solution it started from: [`Leg::solve_on`] returns the solution of this branch whose
/// angles are each within half a turn of [`Branch::reference`], so a coxa measured at 170° goes on
/// to 190° rather than jumping to −170°, and a leg measured behind its coxa axis or knee-up stays
/// so. The planner takes each leg's branch from its measured joints.
///
/// # Example
/// ```
/// use hexapose::kinematics::{Family, Knee};
/// use hexapose::nalgebra::Vector3;
/// let robot = hexapose::paper_prototype::<f64>();
/// let leg = &robot.legs()[1];
/// let q = Vector3::new(0.2, 0.3, -1.5);
/// let branch = leg.branch(&q);
/// assert_eq!((branch.family(), branch.knee()), (Family::Ahead, Knee::Down));
/// assert_eq!(branch.reference(), q);
/// ```
///
/// With the `serde` feature it deserialises only with a finite reference: a NaN or infinite
/// one is refused, since every angle solved on the branch is unwrapped towards it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "BranchParams<T>",
        into = "BranchParams<T>",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct Branch<T: Real> {
    family: Family,
    knee: Knee,
    reference: Vector3<T>,
}

/// The serialised form of a [`Branch`], its reference checked on the way in.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    bound(
        serialize = "T: Real + serde::Serialize",
        deserialize = "T: Real + serde::Deserialize<'de>"
    )
)]
struct BranchParams<T: Real> {
    family: Family,
    knee: Knee,
    reference: Vector3<T>,
}

#[cfg(feature = "serde")]
impl<T: Real> From<Branch<T>> for BranchParams<T> {
    fn from(b: Branch<T>) -> Self {
        BranchParams {
            family: b.family,
            knee: b.knee,
            reference: b.reference,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real> TryFrom<BranchParams<T>> for Branch<T> {
    type Error = Error;
    fn try_from(b: BranchParams<T>) -> Result<Self, Error> {
        if !b.reference.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                what: "branch reference angles",
                leg: None,
            });
        }
        Ok(Branch {
            family: b.family,
            knee: b.knee,
            reference: b.reference,
        })
    }
}

impl<T: Real> Branch<T> {
    /// The solution family.
    pub fn family(&self) -> Family {
        self.family
    }

    /// The knee's bend.
    pub fn knee(&self) -> Knee {
        self.knee
    }

    /// The joint angles (rad) that solutions are unwrapped towards: each returned angle is
    /// within half a turn of its reference.
    pub fn reference(&self) -> Vector3<T> {
        self.reference
    }
}

/// `x` moved by whole turns to within half a turn of `reference`; `x` itself, bit for bit, when
/// it already is.
#[inline(always)]
fn unwrap_towards<T: Real>(x: T, reference: T) -> T {
    let d = x - reference;
    if d.abs() <= T::pi() {
        return x;
    }
    let turns = (-d / T::two_pi()).round();
    x + turns * T::two_pi()
}

impl<T: Real> Leg<T> {
    /// Forward kinematics, Eq. 1 generalised to a mount yaw: the foot in the heel frame G_i (m)
    /// from the joint angles (rad).
    ///
    /// Non-finite angles give non-finite positions; use [`Leg::try_forward`] to have them
    /// refused instead.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// // Leg 2 with every joint at zero points straight right, fully stretched.
    /// let p = robot.legs()[1].forward(&Vector3::zeros());
    /// assert_relative_eq!(p, Vector3::new(0.06 + 0.07 + 0.13, 0.0, 0.0), epsilon = 1e-15);
    /// ```
    pub fn forward(&self, q: &Vector3<T>) -> Vector3<T> {
        let g = self.geometry(q);
        Vector3::new(g.r * g.cos_phi, g.r * g.sin_phi, g.z)
    }

    /// The solution intermediates at joint angles `q`, with `s3` left at zero (only the joint
    /// rates need it).
    #[inline(always)]
    fn geometry(&self, q: &Vector3<T>) -> LegSolution<T> {
        let theta = self.spec.zeros.to_model(q);
        let (s1, c1) = theta.x.sin_cos();
        let (s2, c2) = theta.y.sin_cos();
        let (s23, c23) = sum_sin_cos(s2, c2, theta.z);
        let l = &self.spec.links;
        let (cos_phi, sin_phi) = self.foot_direction(c1, s1);
        LegSolution {
            joints: *q,
            cos_phi,
            sin_phi,
            r: l.coxa + l.femur * c2 + l.tibia * c23,
            z: l.femur * s2 + l.tibia * s23,
            s23,
            c23,
            s3: T::zero(),
        }
    }

    /// [`Leg::forward`], refusing non-finite joint angles with [`Error::NonFinite`].
    ///
    /// # Example
    /// ```
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = hexapose::nalgebra::Vector3::new(f64::NAN, 0.0, 0.0);
    /// assert!(robot.legs()[0].try_forward(&q).is_err());
    /// ```
    pub fn try_forward(&self, q: &Vector3<T>) -> Result<Vector3<T>, Error> {
        if !all_finite(q) {
            return Err(Error::NonFinite {
                what: "joint angles",
                leg: None,
            });
        }
        Ok(self.forward(q))
    }

    /// The foot in the body frame B: `B_P_Gi + G_P_i` (Eq. 6).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let leg = &robot.legs()[1];
    /// let q = hexapose::nalgebra::Vector3::new(0.1, 0.2, -1.0);
    /// assert_relative_eq!(leg.foot_in_body(&q), leg.mount() + leg.forward(&q));
    /// ```
    pub fn foot_in_body(&self, q: &Vector3<T>) -> Vector3<T> {
        self.mount + self.forward(q)
    }

    /// The unit direction (cos φ, sin φ) of the leg's vertical plane, φ = ψ + σ·θ1.
    #[inline(always)]
    fn foot_direction(&self, c1: T, s1: T) -> (T, T) {
        let s1 = self.sigma * s1;
        (
            self.cos_yaw * c1 - self.sin_yaw * s1,
            self.sin_yaw * c1 + self.cos_yaw * s1,
        )
    }

    /// Exact inverse kinematics ([model: one leg](crate::model#one-leg)): the joint angles that put the foot at `p` in the heel
    /// frame, on the knee-down branch (θ3 ≤ 0), inside the joint limits.
    ///
    /// Both families of [model: one leg](crate::model#one-leg) are tried: the foot ahead of the coxa axis (r ≥ 0) first, then
    /// behind it (θ1 + π), and the first inside the limits is returned.
    ///
    /// # Errors
    /// - [`Error::NonFinite`] for a NaN or infinite `p`;
    /// - [`Error::OutOfReach`] when the femur and tibia cannot span the distance (`|D| > 1`),
    ///   never a silent clamp;
    /// - [`Error::JointLimit`] when the point is reachable only outside the limits; it names the
    ///   joint, the angle and the bound.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let leg = &robot.legs()[0];
    /// let q = Vector3::new(19.4f64, -5.0, -54.2).map(f64::to_radians);
    /// let back = leg.inverse(&leg.forward(&q))?;
    /// assert_relative_eq!(back, q, epsilon = 1e-12);
    /// // Twice the leg's length away is out of reach.
    /// assert!(leg.inverse(&Vector3::new(-0.6, 0.0, 0.0)).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn inverse(&self, p: &Vector3<T>) -> Result<Vector3<T>, Error> {
        self.solve(p).map(|s| s.joints)
    }

    /// [`Leg::inverse`], keeping the intermediates for [`Leg::rates_at`] and
    /// [`LegSolution::jacobian`].
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let leg = &robot.legs()[2];
    /// let q = hexapose::nalgebra::Vector3::new(0.0, 10f64.to_radians(), -100f64.to_radians());
    /// let sol = leg.solve(&leg.forward(&q))?;
    /// assert_relative_eq!(sol.jacobian(leg), leg.jacobian(&q), epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn solve(&self, p: &Vector3<T>) -> Result<LegSolution<T>, Error> {
        if !all_finite(p) {
            return Err(Error::NonFinite {
                what: "foot position",
                leg: None,
            });
        }
        let (cu, su, rho) = self.heel_direction(p);
        let ahead = self.solve_family(Family::Ahead, Knee::Down, cu, su, rho, p.z);
        let ahead_err = match ahead {
            Ok(s) => match self.check_limits(&self.spec.zeros.to_joints(&s.joints)) {
                Ok(q) => return Ok(LegSolution { joints: q, ..s }),
                Err(e) => e,
            },
            Err(e) => e,
        };
        let behind = self.solve_family(Family::Behind, Knee::Down, cu, su, rho, p.z);
        match behind {
            Ok(s) => match self.check_limits(&self.spec.zeros.to_joints(&s.joints)) {
                Ok(q) => Ok(LegSolution { joints: q, ..s }),
                // Report the more natural family's reason, unless only the other one reaches.
                Err(e) => Err(if matches!(ahead_err, Error::OutOfReach { .. }) {
                    e
                } else {
                    ahead_err
                }),
            },
            Err(_) => Err(ahead_err),
        }
    }

    /// The horizontal direction (cos, sin) of `p` from the coxa axis and its distance ρ; on the
    /// axis, where the direction is free, the one that gives θ1 = 0.
    #[inline(always)]
    fn heel_direction(&self, p: &Vector3<T>) -> (T, T, T) {
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let tiny = T::default_epsilon() * self.spec.links.coxa.max(T::one());
        if rho > tiny {
            let inv = T::one() / rho;
            (p.x * inv, p.y * inv, rho)
        } else {
            (self.cos_yaw, self.sin_yaw, rho)
        }
    }

    /// The branch that joint angles `q` stand in ([`Branch`]): the family from the sign of the
    /// reach `r = l1 + l2·c2 + l3·c23` (ahead when `r ≥ 0`), the knee from the sign of `sin θ3`
    /// (down when `sin θ3 ≤ 0`), and `q` itself as the reference to unwrap towards.
    ///
    /// # Example
    /// ```
    /// use hexapose::kinematics::{Family, Knee};
    /// use hexapose::nalgebra::Vector3;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let leg = &robot.legs()[0];
    /// // Femur pointing down and back, knee folded: the foot is behind the coxa axis.
    /// let behind = leg.branch(&Vector3::new(0.2, -1.57, -2.6));
    /// assert_eq!(behind.family(), Family::Behind);
    /// assert_eq!(leg.branch(&Vector3::new(0.0, 0.3, 1.2)).knee(), Knee::Up);
    /// ```
    pub fn branch(&self, q: &Vector3<T>) -> Branch<T> {
        let theta = self.spec.zeros.to_model(q);
        let (s2, c2) = theta.y.sin_cos();
        let (s3, _) = theta.z.sin_cos();
        let (_, c23) = sum_sin_cos(s2, c2, theta.z);
        let l = &self.spec.links;
        let r = l.coxa + l.femur * c2 + l.tibia * c23;
        Branch {
            family: if r >= T::zero() {
                Family::Ahead
            } else {
                Family::Behind
            },
            knee: if s3 > T::zero() { Knee::Up } else { Knee::Down },
            reference: *q,
        }
    }

    /// Inverse kinematics on one branch: the solution for the foot at `p` (heel frame) in
    /// `branch`'s family and knee, each angle unwrapped to within half a turn of the branch's
    /// reference, inside the joint limits. This is the solver for a leg that moves: no family
    /// switch, no knee flip, no wrap of an angle, as long as the leg stays on its branch.
    ///
    /// # Errors
    /// - [`Error::NonFinite`] for a NaN or infinite `p`;
    /// - [`Error::OutOfReach`] when the femur and tibia cannot span the distance;
    /// - [`Error::JointLimit`] when this branch's solution is outside the limits (another
    ///   branch's may not be; [`Leg::solve`] picks any).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// // A coxa that turns 200° each way, standing at 170°.
    /// let mut spec = *hexapose::paper_prototype::<f64>().legs()[1].spec();
    /// spec.limits.coxa = hexapose::JointLimits::from_degrees(hexapose::DegreeLimits { min_deg: -200.0, max_deg: 200.0, max_rate_deg_s: 300.0 });
    /// let leg = hexapose::Leg::new(spec)?;
    /// let q = Vector3::new(170f64.to_radians(), 0.2, -1.4);
    /// let branch = leg.branch(&q);
    /// // The foot where the coxa would be at 190°: solve_on continues to 190°, not −170°.
    /// let p = leg.forward(&Vector3::new(190f64.to_radians(), 0.2, -1.4));
    /// let sol = leg.solve_on(&p, &branch)?;
    /// assert_relative_eq!(sol.joints.x.to_degrees(), 190.0, epsilon = 1e-9);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn solve_on(&self, p: &Vector3<T>, branch: &Branch<T>) -> Result<LegSolution<T>, Error> {
        if !all_finite(p) {
            return Err(Error::NonFinite {
                what: "foot position",
                leg: None,
            });
        }
        let (cu, su, rho) = self.heel_direction(p);
        let s = self.solve_family(branch.family, branch.knee, cu, su, rho, p.z)?;
        let r = &branch.reference;
        // Joint values and model angles differ by a sign and a shift, so unwrapping in joint
        // values keeps the same half-turn window.
        let q = self.spec.zeros.to_joints(&s.joints);
        let q = Vector3::new(
            unwrap_towards(q.x, r.x),
            unwrap_towards(q.y, r.y),
            unwrap_towards(q.z, r.z),
        );
        let joints = self.check_limits(&q)?;
        Ok(LegSolution { joints, ..s })
    }

    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn solve_family(
        &self,
        family: Family,
        knee: Knee,
        cu: T,
        su: T,
        rho: T,
        z: T,
    ) -> Result<LegSolution<T>, Error> {
        let l = &self.spec.links;
        let (cphi, sphi, r) = match family {
            Family::Ahead => (cu, su, rho),
            Family::Behind => (-cu, -su, -rho),
        };
        let xp = r - l.coxa;
        let d2 = xp * xp + z * z;
        let d = (d2 - self.ik_sum_sq) * self.ik_inv_2l2l3;
        let slack = c::<T>(64.0) * T::default_epsilon();
        if d > T::one() + slack || d < -T::one() - slack {
            return Err(Error::OutOfReach {
                leg: None,
                distance: f64_of(d2.sqrt()),
                min: f64_of((l.femur - l.tibia).abs()),
                max: f64_of(l.femur + l.tibia),
            });
        }
        // Only rounding (|D| - 1 below 64 ε) is absorbed here.
        let c3 = d.clamp(-T::one(), T::one());
        let root = (T::one() - c3 * c3).max(T::zero()).sqrt();
        let s3 = match knee {
            Knee::Down => -root,
            Knee::Up => root,
        };
        let k1 = l.femur + l.tibia * c3;
        let k2 = l.tibia * s3;
        // (x', z) = [[k1, -k2], [k2, k1]]·(c2, s2), and |(x', z)|² = k1² + k2² = n, so this
        // inverse is already a unit vector (to rounding): no normalising square root needed.
        let n = k1 * k1 + k2 * k2;
        let (a, b) = (k1 * xp + k2 * z, k1 * z - k2 * xp);
        let (mut c2, mut s2) = if n > T::zero() {
            let inv = T::one() / n;
            (a * inv, b * inv)
        } else {
            (T::one(), T::zero())
        };
        // For tiny links in f32, n (a length to the fourth power) underflows and the cheap form
        // loses the unit length (found by fuzzing: 1e-19 m links gave an infinite Jacobian);
        // then normalise (a, b) directly, scaled first so that nothing underflows.
        let unit_err = (c2 * c2 + s2 * s2 - T::one()).abs();
        // (`unit_err != unit_err` catches NaN.)
        #[allow(clippy::eq_op)]
        if unit_err > c::<T>(1e-3) || unit_err != unit_err {
            let m = a.abs().max(b.abs());
            if m > T::zero() && m.is_finite() {
                let (a, b) = (a / m, b / m);
                let len = (a * a + b * b).sqrt();
                c2 = a / len;
                s2 = b / len;
            } else {
                c2 = T::one();
                s2 = T::zero();
            }
        }
        let theta2 = atan2(s2, c2);
        let theta3 = atan2(s3, c3);
        // θ1 = σ·(φ - ψ), wrapped to (-π, π] by atan2 of the relative direction.
        let rel_s = sphi * self.cos_yaw - cphi * self.sin_yaw;
        let rel_c = cphi * self.cos_yaw + sphi * self.sin_yaw;
        let theta1 = self.sigma * atan2(rel_s, rel_c);
        let c23 = c2 * c3 - s2 * s3;
        let s23 = s2 * c3 + c2 * s3;
        Ok(LegSolution {
            joints: Vector3::new(theta1, theta2, theta3),
            cos_phi: cphi,
            sin_phi: sphi,
            r,
            z,
            s23,
            c23,
            s3,
        })
    }

    /// Checks joint angles against the limits. Angles past a bound by rounding only (64 ε
    /// relative) are set onto the bound; anything further is [`Error::JointLimit`] naming the
    /// joint, the value and the bound. NaN is [`Error::NonFinite`].
    ///
    /// # Example
    /// ```
    /// use hexapose::{Error, Joint};
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = hexapose::nalgebra::Vector3::new(0.0, 0.0, 0.5); // knee bent the wrong way
    /// match robot.legs()[0].check_limits(&q) {
    ///     Err(Error::JointLimit { joint: Joint::Tibia, bound, .. }) => assert_eq!(bound, 0.0),
    ///     other => panic!("{other:?}"),
    /// }
    /// ```
    #[inline]
    pub fn check_limits(&self, q: &Vector3<T>) -> Result<Vector3<T>, Error> {
        let mut out = *q;
        for joint in Joint::ALL {
            let i = joint.index();
            let lim = self.spec.limits.get(joint);
            let v = q[i];
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    what: "joint angle",
                    leg: None,
                });
            }
            if lim.contains(v) {
                continue;
            }
            let bound = lim.nearest_bound(v);
            let tol = c::<T>(64.0) * T::default_epsilon() * (T::one() + bound.abs());
            if (v - bound).abs() <= tol {
                out[i] = bound;
            } else {
                return Err(Error::JointLimit {
                    leg: None,
                    joint,
                    kind: LimitKind::Angle,
                    value: f64_of(v),
                    bound: f64_of(bound),
                    time: None,
                });
            }
        }
        Ok(out)
    }

    /// The smallest distance (rad) from any joint angle to its nearer bound: positive when all
    /// three are inside their limits.
    ///
    /// # Example
    /// ```
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = hexapose::nalgebra::Vector3::new(0.0, 0.0, -1.0);
    /// hexapose::approx::assert_relative_eq!(robot.legs()[0].limit_clearance(&q), 30f64.to_radians());
    /// ```
    pub fn limit_clearance(&self, q: &Vector3<T>) -> T {
        Joint::ALL
            .iter()
            .map(|&j| self.spec.limits.get(j).clearance(q[j.index()]))
            .fold(
                T::max_value().unwrap_or(T::one() / T::default_epsilon()),
                |a, b| a.min(b),
            )
    }

    /// The Jacobian `∂G_P/∂θ` (Eq. 4 with row 1 multiplied by σ, [model: one leg](crate::model#one-leg), and generalised to a
    /// mount yaw).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let leg = &robot.legs()[0];
    /// let q = Vector3::new(0.2, 0.3, -1.2);
    /// let h = 1e-6;
    /// let fd = (leg.forward(&(q + Vector3::x() * h)) - leg.forward(&(q - Vector3::x() * h))) / (2.0 * h);
    /// assert_relative_eq!(leg.jacobian(&q).column(0).into_owned(), fd, epsilon = 1e-8);
    /// ```
    pub fn jacobian(&self, q: &Vector3<T>) -> Matrix3<T> {
        self.geometry(q).jacobian(self)
    }

    /// Joint rates from a foot velocity in the heel frame (Eq. 3, `θ̇ = J⁻¹·Ṗ`), solved in closed
    /// form. Non-finite inputs, and rates that overflow the scalar type, give
    /// [`Error::NonFinite`].
    ///
    /// # Errors
    /// [`Error::Singular`] when the knee is within `√ε` of straight (`|sin θ3|`) or the foot is
    /// within `√ε·(l1 + l2 + l3)` of the coxa axis (`|r|`).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let leg = &robot.legs()[1];
    /// let q = Vector3::new(0.1, 0.3, -1.5);
    /// let qd = Vector3::new(0.5, -0.2, 0.7);
    /// let v = leg.jacobian(&q) * qd;
    /// assert_relative_eq!(leg.joint_rates(&q, &v)?, qd, epsilon = 1e-12);
    /// // A straight knee is singular.
    /// assert!(leg.joint_rates(&Vector3::zeros(), &v).is_err());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn joint_rates(
        &self,
        q: &Vector3<T>,
        foot_velocity: &Vector3<T>,
    ) -> Result<Vector3<T>, Error> {
        if !all_finite(q) {
            return Err(Error::NonFinite {
                what: "joint angles",
                leg: None,
            });
        }
        let sol = LegSolution {
            s3: self.spec.zeros.tibia.to_model(q.z).sin(),
            ..self.geometry(q)
        };
        self.rates_at(&sol, foot_velocity)
    }

    /// Joint rates for a foot velocity at an inverse-kinematics solution, reusing its
    /// intermediates (no trigonometry). Same errors as [`Leg::joint_rates`].
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let leg = &robot.legs()[5];
    /// let q = Vector3::new(-10f64, 2.0, -92.0).map(f64::to_radians);
    /// let sol = leg.solve(&leg.forward(&q))?;
    /// let v = Vector3::new(0.01, 0.0, -0.02);
    /// assert_relative_eq!(leg.rates_at(&sol, &v)?, leg.joint_rates(&q, &v)?, epsilon = 1e-9);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn rates_at(&self, sol: &LegSolution<T>, v: &Vector3<T>) -> Result<Vector3<T>, Error> {
        if !all_finite(v) {
            return Err(Error::NonFinite {
                what: "foot velocity",
                leg: None,
            });
        }
        let l = &self.spec.links;
        let knee_tol = T::default_epsilon().sqrt();
        if sol.s3.abs() < knee_tol {
            return Err(Error::Singular {
                leg: None,
                value: f64_of(sol.s3),
                reason: "straight knee",
            });
        }
        if sol.r.abs() < knee_tol * (l.coxa + l.femur + l.tibia) {
            return Err(Error::Singular {
                leg: None,
                value: f64_of(sol.r),
                reason: "foot on the coxa axis",
            });
        }
        let vu = v.x * sol.cos_phi + v.y * sol.sin_phi;
        let vv = v.y * sol.cos_phi - v.x * sol.sin_phi;
        let det = l.femur * l.tibia * sol.s3;
        let rl = sol.r - l.coxa;
        let rates = self.spec.zeros.rates_to_joints(&Vector3::new(
            vv / (self.sigma * sol.r),
            l.tibia * (sol.c23 * vu + sol.s23 * v.z) / det,
            -(rl * vu + sol.z * v.z) / det,
        ));
        // A finite but huge foot velocity can overflow the rates (found by fuzzing).
        if !all_finite(&rates) {
            return Err(Error::NonFinite {
                what: "joint rates",
                leg: None,
            });
        }
        Ok(rates)
    }
}

impl<T: Real> Leg<T> {
    /// Joint accelerations for a foot acceleration `a` (heel frame, m/s²) at a solution moving
    /// at joint rates `rates`: `θ̈ = J⁻¹·(a − J̇·θ̇)`, in closed form (the second derivative of
    /// Eq. 1 in the leg's cylindrical coordinates r, φ, z), no trigonometry.
    ///
    /// # Errors
    /// Those of [`Leg::rates_at`] at a singular solution or for non-finite input.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let leg = &robot.legs()[1];
    /// // A joint path q(t) = q0 + w·t + b·t²/2, and the foot's acceleration along it.
    /// let (q0, w, b) = (Vector3::new(0.1, 0.3, -1.5), Vector3::new(0.5, -0.2, 0.7), Vector3::new(-1.0, 2.0, 0.5));
    /// let foot = |t: f64| leg.forward(&(q0 + w * t + b * (t * t / 2.0)));
    /// let h = 1e-4;
    /// let a = (foot(h) - foot(0.0) * 2.0 + foot(-h)) / (h * h);
    /// let sol = leg.solve(&foot(0.0))?;
    /// assert_relative_eq!(leg.accelerations_at(&sol, &w, &a)?, b, epsilon = 1e-5);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn accelerations_at(
        &self,
        sol: &LegSolution<T>,
        rates: &Vector3<T>,
        a: &Vector3<T>,
    ) -> Result<Vector3<T>, Error> {
        if !all_finite(a) || !all_finite(rates) {
            return Err(Error::NonFinite {
                what: "foot acceleration or joint rates",
                leg: None,
            });
        }
        let l = &self.spec.links;
        let knee_tol = T::default_epsilon().sqrt();
        if sol.s3.abs() < knee_tol || sol.r.abs() < knee_tol * (l.coxa + l.femur + l.tibia) {
            return Err(Error::Singular {
                leg: None,
                value: f64_of(sol.s3),
                reason: "straight knee or foot on the coxa axis",
            });
        }
        // The model's rates (a direction of -1 is its own inverse).
        let rates = &self.spec.zeros.rates_to_joints(rates);
        let rl = sol.r - l.coxa;
        // l2·c2 and l2·s2 from the solution's r, z and θ2 + θ3.
        let l2c2 = rl - l.tibia * sol.c23;
        let l2s2 = sol.z - l.tibia * sol.s23;
        let phi_dot = self.sigma * rates.x;
        let w23 = rates.y + rates.z;
        let r_dot = -l2s2 * rates.y - l.tibia * sol.s23 * w23;
        let au = a.x * sol.cos_phi + a.y * sol.sin_phi;
        let av = a.y * sol.cos_phi - a.x * sol.sin_phi;
        let two: T = c(2.0);
        // Tangential: r·φ̈ + 2·ṙ·φ̇ = a_v; radial: r̈ − r·φ̇² = a_u.
        let theta1 = (av - two * r_dot * phi_dot) / (self.sigma * sol.r);
        let r_ddot = au + sol.r * phi_dot * phi_dot;
        // The velocity-squared terms of r̈ and z̈, then the planar 2×2 inverse of the rates.
        let qr = -l2c2 * rates.y * rates.y - l.tibia * sol.c23 * w23 * w23;
        let qz = -l2s2 * rates.y * rates.y - l.tibia * sol.s23 * w23 * w23;
        let (wu, wz) = (r_ddot - qr, a.z - qz);
        let det = l.femur * l.tibia * sol.s3;
        let acc = self.spec.zeros.rates_to_joints(&Vector3::new(
            theta1,
            l.tibia * (sol.c23 * wu + sol.s23 * wz) / det,
            -(rl * wu + sol.z * wz) / det,
        ));
        if !all_finite(&acc) {
            return Err(Error::NonFinite {
                what: "joint accelerations",
                leg: None,
            });
        }
        Ok(acc)
    }
}

impl<T: Real> LegSolution<T> {
    /// The Jacobian at this solution (Eq. 4, corrected), without trigonometry.
    pub fn jacobian(&self, leg: &Leg<T>) -> Matrix3<T> {
        let l = leg.links();
        let z = &leg.spec.zeros;
        let mut j = jacobian_from(
            leg.side_sign(),
            l.coxa,
            l.tibia,
            self.cos_phi,
            self.sin_phi,
            self.r,
            self.z,
            self.s23,
            self.c23,
        );
        // ∂P/∂q = ∂P/∂θ·diag(direction): column j turns with joint j.
        for (k, joint) in [z.coxa, z.femur, z.tibia].iter().enumerate() {
            if joint.direction != T::one() {
                j.column_mut(k).neg_mut();
            }
        }
        j
    }

    /// `r = l1 + l2·c2 + l3·c23`, the foot's signed horizontal distance from the coxa axis (m).
    pub fn reach(&self) -> T {
        self.r
    }
}

/// sin and cos of θ2 + θ3 from those of θ2 and from θ3, by the addition formulas: the sum
/// itself can overflow for huge finite angles (found by fuzzing: θ2 = θ3 = −f64::MAX gave NaN).
#[inline(always)]
fn sum_sin_cos<T: Real>(s2: T, c2: T, q3: T) -> (T, T) {
    let (s3, c3) = q3.sin_cos();
    (s2 * c3 + c2 * s3, c2 * c3 - s2 * s3)
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn jacobian_from<T: Real>(
    sigma: T,
    l1: T,
    l3: T,
    cphi: T,
    sphi: T,
    r: T,
    z: T,
    s23: T,
    c23: T,
) -> Matrix3<T> {
    let sr = sigma * r;
    let a = l3 * s23;
    Matrix3::new(
        -sr * sphi,
        -z * cphi,
        -a * cphi,
        sr * cphi,
        -z * sphi,
        -a * sphi,
        T::zero(),
        r - l1,
        l3 * c23,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper_prototype;
    use approx::assert_relative_eq;

    /// A foot within rounding of the coxa axis (1e-10 m from it, under the √ε·(l1 + l2 + l3)
    /// threshold) has no joint rates: its coxa rate is unbounded there. It is refused as
    /// singular, not answered with a rate of 1e8 rad/s.
    #[test]
    fn rates_on_the_coxa_axis_are_refused() {
        let mut spec = *paper_prototype::<f64>().legs()[1].spec();
        spec.limits.femur.min = -3.0;
        spec.limits.femur.max = 3.0;
        spec.limits.tibia.min = -3.0;
        let leg = Leg::new(spec).unwrap();
        let sol = leg.solve(&Vector3::new(1e-10, 0.0, -0.15)).unwrap();
        match leg.rates_at(&sol, &Vector3::new(0.0, 0.01, 0.0)) {
            Err(Error::Singular { reason, .. }) => assert_eq!(reason, "foot on the coxa axis"),
            other => panic!("{other:?}"),
        }
        let off = leg.solve(&Vector3::new(0.01, 0.0, -0.15)).unwrap();
        assert!(leg.rates_at(&off, &Vector3::new(0.0, 0.01, 0.0)).is_ok());
    }

    /// A foot only the second family (behind the coxa axis) reaches inside the limits is solved
    /// in joint values, as the first family's is: with zero offsets on the coxa and femur, the
    /// model angles would be 0.1 and −0.05 rad off.
    #[test]
    fn the_behind_family_returns_joint_values() {
        let mut spec = *crate::paper_prototype::<f64>().legs()[1].spec();
        spec.zeros.coxa.offset = 0.1;
        spec.zeros.femur.offset = -0.05;
        spec.limits.coxa.min = 0.0;
        spec.limits.coxa.max = 1.0;
        spec.limits.femur.min = -2.5;
        spec.limits.femur.max = 1.0;
        spec.limits.tibia.min = -3.0;
        spec.limits.tibia.max = 0.0;
        let leg = Leg::new(spec).unwrap();
        let q = Vector3::new(0.4, -2.15, -1.2);
        assert_eq!(leg.branch(&q).family(), Family::Behind);
        let back = leg.solve(&leg.forward(&q)).unwrap().joints;
        assert!((back - q).amax() < 1e-12, "{back:?} for {q:?}");
    }

    fn deg(v: [f64; 3]) -> Vector3<f64> {
        Vector3::new(v[0], v[1], v[2]).map(f64::to_radians)
    }

    /// A leg with zero offsets and directions, and its limits seen through them.
    fn zeroed<T: Real>(leg: &Leg<T>, zeros: crate::LegZeros<T>) -> Leg<T> {
        let mut spec = *leg.spec();
        spec.zeros = zeros;
        for j in Joint::ALL {
            let z = zeros.get(j);
            let lim = leg.limits().get(j);
            let (a, b) = (z.to_joint(lim.min), z.to_joint(lim.max));
            let out = match j {
                Joint::Coxa => &mut spec.limits.coxa,
                Joint::Femur => &mut spec.limits.femur,
                Joint::Tibia => &mut spec.limits.tibia,
            };
            out.min = a.min(b);
            out.max = a.max(b);
        }
        Leg::new(spec).expect("valid zeros")
    }

    fn zeros_law<T: Real>(tol: f64) {
        let robot = paper_prototype::<T>();
        let zeros = crate::LegZeros {
            coxa: crate::JointZero {
                offset: c(0.4),
                direction: -T::one(),
            },
            femur: crate::JointZero {
                offset: c(-1.1),
                direction: T::one(),
            },
            tibia: crate::JointZero {
                offset: c(2.0),
                direction: -T::one(),
            },
        };
        let tol: T = c(tol);
        for (i, plain) in robot.legs().iter().enumerate() {
            let leg = zeroed(plain, zeros);
            let theta = Vector3::new(c::<T>(0.1 * i as f64 - 0.2), c(0.3), c(-1.4));
            let q = zeros.to_joints(&theta);
            // Forward kinematics reads joint values.
            assert!((leg.forward(&q) - plain.forward(&theta)).amax() < tol);
            // Inverse kinematics returns them, on either solver.
            let p = plain.forward(&theta);
            assert!((leg.inverse(&p).expect("ik") - q).amax() < tol);
            let on = leg.solve_on(&p, &leg.branch(&q)).expect("ik on branch");
            assert!((on.joints - q).amax() < tol);
            assert_eq!(leg.branch(&q).family(), plain.branch(&theta).family());
            assert_eq!(leg.branch(&q).knee(), plain.branch(&theta).knee());
            // The Jacobian is ∂P/∂q and the rates are q̇ = direction·θ̇.
            let qd = Vector3::new(c::<T>(0.3), c(-0.2), c(0.5));
            let v = leg.jacobian(&q) * qd;
            let theta_dot = zeros.rates_to_joints(&qd);
            assert!((v - plain.jacobian(&theta) * theta_dot).amax() < tol);
            assert!((on.jacobian(&leg) - leg.jacobian(&q)).amax() < tol);
            assert!((leg.joint_rates(&q, &v).expect("rates") - qd).amax() < tol * c(10.0));
            assert!((leg.rates_at(&on, &v).expect("rates") - qd).amax() < tol * c(10.0));
            let a = Vector3::new(c::<T>(0.01), c(-0.02), c(0.03));
            let plain_sol = plain.solve_on(&p, &plain.branch(&theta)).expect("ik");
            let acc = leg.accelerations_at(&on, &qd, &a).expect("acc");
            let plain_acc = plain
                .accelerations_at(&plain_sol, &theta_dot, &a)
                .expect("acc");
            assert!((acc - zeros.rates_to_joints(&plain_acc)).amax() < tol * c(100.0));
            // Limits and clearances are in joint values.
            assert!((leg.limit_clearance(&q) - plain.limit_clearance(&theta)).abs() < tol);
        }
    }

    #[test]
    fn zeros_convert_at_the_leg_f64() {
        zeros_law::<f64>(1e-12);
    }

    #[test]
    fn zeros_convert_at_the_leg_f32() {
        zeros_law::<f32>(1e-4);
    }

    /// The identity's conversions return their input, bit for bit, even −0 and NaN.
    #[test]
    fn identity_zero_is_bit_exact() {
        let z = crate::JointZero::<f64>::identity();
        for x in [
            0.0,
            -0.0,
            1.5,
            -3.0e-300,
            f64::NAN,
            f64::INFINITY,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(z.to_joint(x).to_bits(), x.to_bits());
            assert_eq!(z.to_model(x).to_bits(), x.to_bits());
        }
        let z = crate::JointZero::<f32>::identity();
        for x in [0.0f32, -0.0, 1.5, -3.0e-30, f32::NAN] {
            assert_eq!(z.to_joint(x).to_bits(), x.to_bits());
            assert_eq!(z.to_model(x).to_bits(), x.to_bits());
        }
    }

    #[test]
    fn eq1_matches_printed_form_for_paper_legs() {
        let robot = paper_prototype::<f64>();
        let q = deg([19.4, -5.0, -54.2]);
        for (i, leg) in robot.legs().iter().enumerate() {
            let side = if (i + 1) % 2 == 0 { 1.0 } else { -1.0 };
            let (l1, l2, l3) = (0.06, 0.07, 0.13);
            let r = l1 + l2 * q.y.cos() + l3 * (q.y + q.z).cos();
            let printed = Vector3::new(
                side * q.x.cos() * r,
                q.x.sin() * r,
                l2 * q.y.sin() + l3 * (q.y + q.z).sin(),
            );
            assert_relative_eq!(leg.forward(&q), printed, epsilon = 1e-15);
        }
    }

    #[test]
    fn printed_eq2_gets_leg1_sign_wrong_but_ours_does_not() {
        // docs/model.md#one-leg: the printed θ1 = sgn(y)·arctan(y/x) returns -19.4° for leg 1's +19.4°.
        let robot = paper_prototype::<f64>();
        let leg = &robot.legs()[0];
        let q = deg([19.4, -5.0, -54.2]);
        let p = leg.forward(&q);
        let printed = p.y.signum() * (p.y / p.x).atan();
        assert_relative_eq!(printed.to_degrees(), -19.4, epsilon = 1e-9);
        assert_relative_eq!(leg.inverse(&p).expect("reachable"), q, epsilon = 1e-12);
    }

    #[test]
    fn behind_the_coxa_axis_is_solved_by_the_second_family() {
        let robot = paper_prototype::<f64>();
        for leg in robot.legs() {
            let q = deg([12.0, -90.0, -150.0]);
            let p = leg.forward(&q);
            let sol = leg.solve(&p).expect("in limits");
            assert!(sol.reach() < 0.0);
            assert_relative_eq!(sol.joints, q, epsilon = 1e-12);
        }
    }

    #[test]
    fn jacobian_row1_carries_the_side_sign() {
        let robot = paper_prototype::<f64>();
        let q = deg([10.0, 20.0, -108.0]);
        let left = robot.legs()[0].jacobian(&q);
        let right = robot.legs()[1].jacobian(&q);
        for j in 0..3 {
            assert_relative_eq!(left[(0, j)], -right[(0, j)], epsilon = 1e-15);
            assert_relative_eq!(left[(1, j)], right[(1, j)], epsilon = 1e-15);
        }
    }

    #[test]
    fn bad_input_gives_typed_errors() {
        let robot = paper_prototype::<f64>();
        let leg = &robot.legs()[0];
        assert!(matches!(
            leg.inverse(&Vector3::new(f64::NAN, 0.0, 0.0)),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            leg.inverse(&Vector3::new(f64::INFINITY, 0.0, 0.0)),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            leg.inverse(&Vector3::new(-0.4, 0.0, 0.0)),
            Err(Error::OutOfReach { .. })
        ));
        // Reachable but the knee would have to bend backwards (θ3 > 0 only) or θ1 out of range.
        assert!(matches!(
            leg.inverse(&Vector3::new(0.0, 0.15, -0.05)),
            Err(Error::JointLimit {
                joint: Joint::Coxa,
                ..
            })
        ));
        assert!(matches!(
            leg.joint_rates(&Vector3::new(0.0, 0.2, 0.0), &Vector3::x()),
            Err(Error::Singular {
                reason: "straight knee",
                ..
            })
        ));
        assert!(matches!(
            leg.joint_rates(
                &Vector3::new(0.0, 0.2, -1.0),
                &Vector3::new(f64::NAN, 0.0, 0.0)
            ),
            Err(Error::NonFinite { .. })
        ));
    }

    /// A foot put by forward kinematics with a joint on its bound comes back inside the
    /// limits: the solver's rounding past a bound is set onto it, never returned.
    #[test]
    fn a_foot_at_a_joint_bound_is_solved_inside_the_limits() {
        let robot = paper_prototype::<f64>();
        let mut past_by_rounding = 0;
        for leg in robot.legs() {
            let lim = leg.limits();
            for k in 0..24 {
                let f = k as f64 / 23.0;
                let mid = |l: &crate::robot::JointLimits<f64>| l.min + (l.max - l.min) * f;
                let cases = [
                    Vector3::new(lim.coxa.max, mid(&lim.femur) * 0.9, -0.4 - 1.5 * f),
                    Vector3::new(lim.coxa.min, 0.3 - 0.5 * f, mid(&lim.tibia) * 0.9 - 0.1),
                    Vector3::new(mid(&lim.coxa), 0.2 - 0.4 * f, lim.tibia.min),
                ];
                for q in cases {
                    let p = leg.forward(&q);
                    let sol = leg.solve(&p).expect("reachable in limits");
                    for joint in Joint::ALL {
                        let v = sol.joints[joint.index()];
                        assert!(lim.get(joint).contains(v), "{joint:?} at {v} for {q:?}");
                    }
                    // How often the raw solution lies past a bound by rounding (so that this
                    // test exercises the setting onto the bound).
                    let raw = leg
                        .solve_family(
                            Family::Ahead,
                            Knee::Down,
                            p.x / p.xy().norm(),
                            p.y / p.xy().norm(),
                            p.xy().norm(),
                            p.z,
                        )
                        .map(|s| s.joints);
                    if let Ok(raw) = raw {
                        let past = |j: Joint| {
                            let l = lim.get(j);
                            let v = raw[j.index()];
                            !l.contains(v) && l.clearance(v) > -1e-12
                        };
                        if Joint::ALL.iter().any(|&j| past(j)) {
                            past_by_rounding += 1;
                        }
                    }
                }
            }
        }
        assert!(
            past_by_rounding > 0,
            "no case lies past a bound by rounding"
        );
    }

    /// A leg stretched straight (the knee on its 0 bound, the foot at exactly femur + tibia
    /// from the femur joint) is within reach: rounding of the reach test is absorbed.
    #[test]
    fn a_straight_leg_is_within_reach() {
        let robot = paper_prototype::<f64>();
        for leg in robot.legs() {
            for k in 0..16 {
                let q = Vector3::new(0.02 * k as f64 - 0.15, 0.1 * k as f64 - 0.8, 0.0);
                let back = leg.inverse(&leg.forward(&q)).expect("within reach");
                assert_relative_eq!(back, q, epsilon = 1e-6);
            }
        }
    }

    /// Each family refuses a foot the femur and tibia cannot span, too far or too close, as out
    /// of reach, naming the distance from the femur joint and the span [|l2 − l3|, l2 + l3].
    #[test]
    fn a_family_refuses_a_foot_out_of_its_span() {
        let robot = paper_prototype::<f64>();
        let leg = &robot.legs()[1];
        let l = *leg.links();
        let (cu, su) = (leg.spec().mount_yaw.cos(), leg.spec().mount_yaw.sin());
        // 1 mm inside and 1 mm outside each end of the span, straight out from the femur joint,
        // and exactly on each end (folded, stretched), where only rounding is past the span.
        for (distance, reachable) in [
            (l.tibia - l.femur - 1e-3, false),
            (l.tibia - l.femur, true),
            (l.tibia - l.femur + 1e-3, true),
            (l.femur + l.tibia - 1e-3, true),
            (l.femur + l.tibia, true),
            (l.femur + l.tibia + 1e-3, false),
        ] {
            let got = leg.solve_family(Family::Ahead, Knee::Down, cu, su, l.coxa + distance, 0.0);
            match got {
                Ok(_) => assert!(reachable, "{distance} solved"),
                Err(Error::OutOfReach {
                    distance: d,
                    min,
                    max,
                    ..
                }) => {
                    assert!(!reachable, "{distance} refused");
                    assert_relative_eq!(d, distance, epsilon = 1e-12);
                    assert_relative_eq!(min, l.tibia - l.femur, epsilon = 1e-15);
                    assert_relative_eq!(max, l.femur + l.tibia, epsilon = 1e-15);
                }
                Err(e) => panic!("{e:?}"),
            }
        }
    }

    /// The solution carries the Jacobian of the joints it returns, across the knee's whole
    /// range (every 0.01°) and for legs of metre-scale links, where the cheap unit-vector form
    /// of (cos θ2, sin θ2) has to be exact, not merely close enough for the fallback to
    /// renormalise it.
    #[test]
    fn the_solution_carries_the_jacobian_of_its_joints() {
        use crate::robot::{JointLimits, LegLimits, LegSpec, LinkLengths, Side};
        let wide = |lo: f64, hi: f64| {
            JointLimits::from_degrees(crate::robot::DegreeLimits {
                min_deg: lo,
                max_deg: hi,
                max_rate_deg_s: 300.0,
            })
        };
        for (femur, tibia) in [(1.0, 1.5), (0.07, 0.13), (1.2, 0.9)] {
            let leg = Leg::new(LegSpec {
                mount: [0.1, 0.2, 0.0],
                mount_yaw: 0.3,
                side: Side::Right,
                links: LinkLengths {
                    coxa: 0.3 * femur,
                    femur,
                    tibia,
                },
                limits: LegLimits {
                    coxa: wide(-180.0, 180.0),
                    femur: wide(-180.0, 180.0),
                    tibia: wide(-179.9, 0.0),
                },
                zeros: crate::LegZeros::identity(),
            })
            .expect("valid leg");
            for k in 0..17_800 {
                let q = deg([10.0, 25.0, -178.0 + 0.01 * k as f64]);
                let sol = leg.solve(&leg.forward(&q)).expect("reachable");
                let want = leg.jacobian(&sol.joints);
                let got = sol.jacobian(&leg);
                assert!(
                    (got - want).amax() <= 1e-9 * want.amax(),
                    "{femur}/{tibia} at {q:?}: {got} against {want}"
                );
            }
        }
    }

    /// An angle past a bound by at most 64 ε relative (`64 ε·(1 + |bound|)`) is rounding and is
    /// set onto the bound; a little further is refused, naming the joint.
    #[test]
    fn check_limits_absorbs_only_rounding_past_a_bound() {
        let robot = paper_prototype::<f64>();
        let leg = &robot.legs()[0];
        let lim = *leg.limits();
        let inside = Vector3::new(0.0, 0.1, -1.0);
        for (joint, bound, outward) in [
            (Joint::Coxa, lim.coxa.max, 1.0),
            (Joint::Femur, lim.femur.min, -1.0),
            (Joint::Tibia, lim.tibia.min, -1.0),
            (Joint::Tibia, lim.tibia.max, 1.0),
        ] {
            let tol = 64.0 * f64::EPSILON * (1.0 + f64::abs(bound));
            let mut q = inside;
            q[joint.index()] = bound + outward * 0.9 * tol;
            let set = leg.check_limits(&q).expect("rounding only");
            assert_eq!(set[joint.index()], bound, "{joint:?}");
            q[joint.index()] = bound + outward * 1.1 * tol;
            assert!(
                matches!(leg.check_limits(&q), Err(Error::JointLimit { joint: j, .. }) if j == joint),
                "{joint:?} past by 1.1 tolerances"
            );
        }
    }

    /// Forward and inverse kinematics round-trip on legs mounted at any yaw (the corner
    /// hexapod's ±45° and ±135°, the quadruped's) and on both sides.
    #[test]
    fn round_trip_at_every_mount_yaw() {
        let corner = crate::corner_hexapod::<f64>();
        let quad = crate::quadruped::<f64>();
        let legs = corner.legs().iter().chain(quad.legs().iter());
        for leg in legs {
            for q in [
                deg([20.0, 15.0, -100.0]),
                deg([-35.0, -20.0, -60.0]),
                deg([5.0, 60.0, -140.0]),
            ] {
                let back = leg.inverse(&leg.forward(&q)).expect("reachable in limits");
                assert_relative_eq!(back, q, epsilon = 1e-10);
            }
        }
    }

    #[test]
    fn joint_accelerations_are_the_second_derivative_on_every_side_and_family() {
        let robot = paper_prototype::<f64>();
        let w = Vector3::new(0.4, -0.3, 0.6);
        let b = Vector3::new(-0.8, 1.5, 0.9);
        for leg in robot.legs() {
            // Ahead, and behind the coxa axis (r < 0).
            for q0 in [deg([10.0, 20.0, -100.0]), deg([12.0, -90.0, -150.0])] {
                let path = |t: f64| q0 + w * t + b * (t * t / 2.0);
                let foot = |t: f64| leg.forward(&path(t));
                let h = 1e-4;
                let a = (foot(h) - foot(0.0) * 2.0 + foot(-h)) / (h * h);
                let branch = leg.branch(&q0);
                let sol = leg.solve_on(&foot(0.0), &branch).expect("in limits");
                let acc = leg.accelerations_at(&sol, &w, &a).expect("regular");
                assert_relative_eq!(acc, b, epsilon = 1e-5);
            }
        }
    }

    #[test]
    fn f32_round_trip() {
        let robot = paper_prototype::<f32>();
        let q = Vector3::new(0.2f32, 0.4, -1.6);
        for leg in robot.legs() {
            let back = leg.inverse(&leg.forward(&q)).expect("reachable");
            assert_relative_eq!(back, q, epsilon = 1e-4);
        }
    }

    /// A branch loads back equal, and a NaN or infinite reference is refused: every angle
    /// solved on the branch is unwrapped towards it, so it would turn every solution into NaN.
    #[cfg(feature = "serde")]
    #[test]
    fn a_loaded_branch_has_a_finite_reference() {
        let robot = paper_prototype::<f64>();
        let branch = robot.legs()[0].branch(&Vector3::new(0.2, -1.57, -2.6));
        let text = toml::to_string(&branch).expect("serialises");
        assert_eq!(toml::from_str::<Branch<f64>>(&text).expect("loads"), branch);
        for bad in [f64::NAN, f64::INFINITY] {
            let mut table: toml::Table = toml::from_str(&text).expect("a table");
            table["reference"][1] = toml::Value::Float(bad);
            let text = toml::to_string(&table).expect("toml");
            let err = toml::from_str::<Branch<f64>>(&text).expect_err("refused");
            assert!(
                err.to_string()
                    .contains("branch reference angles is not finite"),
                "{err}"
            );
        }
    }

    /// The branch's boundaries are as documented: a straight knee (sin θ3 = 0) is knee-down,
    /// and a foot exactly on the coxa axis (r = 0: a coxa as long as the femur and tibia
    /// together, both pointing straight back) is ahead.
    #[test]
    fn a_branch_boundary_is_knee_down_and_ahead() {
        let mut spec = *paper_prototype::<f64>().legs()[1].spec();
        spec.links = crate::robot::LinkLengths {
            coxa: 0.75,
            femur: 0.25,
            tibia: 0.5,
        };
        spec.limits.femur.max = 3.2;
        let leg = Leg::new(spec).unwrap();
        let straight_back = Vector3::new(0.0, core::f64::consts::PI, 0.0);
        let branch = leg.branch(&straight_back);
        assert_eq!(branch.knee(), Knee::Down);
        assert_eq!(branch.family(), Family::Ahead);
        // Bent the other way by a hair, the knee is up.
        let bent = leg.branch(&Vector3::new(0.0, core::f64::consts::PI, 1e-9));
        assert_eq!(bent.knee(), Knee::Up);
    }

    /// The joint accelerations refuse what the rates refuse: a non-finite foot acceleration
    /// or joint rate alone (either one), a foot within the margin of the coxa axis with the
    /// knee well bent, and a knee within `√ε` of straight with the foot well off the axis.
    #[test]
    fn accelerations_refuse_bad_input_and_singular_solutions_one_at_a_time() {
        let robot = paper_prototype::<f64>();
        let leg = &robot.legs()[1];
        let q = Vector3::new(0.2, -0.4, -1.2);
        let sol = leg.solve(&leg.forward(&q)).unwrap();
        let (rates, a) = (Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.01, 0.0, -0.02));
        assert!(leg.accelerations_at(&sol, &rates, &a).is_ok());
        for bad in [f64::NAN, f64::INFINITY] {
            let bad_a = Vector3::new(0.01, bad, -0.02);
            let bad_rates = Vector3::new(0.1, -0.2, bad);
            for r in [
                leg.accelerations_at(&sol, &rates, &bad_a),
                leg.accelerations_at(&sol, &bad_rates, &a),
            ] {
                // Refused as the input it is, not later as a non-finite result.
                assert!(
                    matches!(
                        r,
                        Err(Error::NonFinite {
                            what: "foot acceleration or joint rates",
                            ..
                        })
                    ),
                    "{r:?}"
                );
            }
        }
        let l = leg.links();
        let margin = f64::EPSILON.sqrt() * (l.coxa + l.femur + l.tibia);
        let near_axis = leg
            .solve_on(
                &Vector3::new(0.5 * margin, 0.0, -0.1),
                &leg.branch(&Vector3::new(0.0, -1.0, -1.0)),
            )
            .unwrap();
        assert!(near_axis.s3.abs() > 0.1, "{near_axis:?}");
        // The knee straight to rounding: the foot at the full reach.
        let reach = l.femur + l.tibia;
        let straight = leg
            .solve(&Vector3::new(l.coxa + reach * (1.0 - 1e-17), 0.0, 0.0))
            .unwrap();
        assert!(straight.s3.abs() < f64::EPSILON.sqrt(), "{straight:?}");
        assert!(straight.r.abs() > 0.1, "{straight:?}");
        for sol in [near_axis, straight] {
            let r = leg.accelerations_at(&sol, &rates, &a);
            assert!(matches!(r, Err(Error::Singular { .. })), "{r:?}");
        }
    }

    /// The rates and the accelerations are refused as singular only within `√ε·(l1 + l2 + l3)`
    /// of the coxa axis, the margin the proofs keep: a foot at 0.6 of it is refused, one at 1.5 of it is not; for
    /// legs whose links differ (so that a sum taken as a difference or a product, or the
    /// margin divided by the length, moves the threshold past one of the two).
    #[test]
    fn rates_are_singular_only_within_the_margin_of_the_coxa_axis() {
        let base = *paper_prototype::<f64>().legs()[1].spec();
        for links in [(0.06, 0.07, 0.13), (0.03, 0.11, 0.09), (0.08, 0.05, 0.16)] {
            let mut spec = base;
            spec.links = crate::robot::LinkLengths {
                coxa: links.0,
                femur: links.1,
                tibia: links.2,
            };
            for lim in [
                &mut spec.limits.coxa,
                &mut spec.limits.femur,
                &mut spec.limits.tibia,
            ] {
                (lim.min, lim.max) = (-3.1, 3.1);
            }
            let leg = Leg::new(spec).unwrap();
            let margin = f64::EPSILON.sqrt() * (links.0 + links.1 + links.2);
            // The foot below the femur joint, on the coxa axis's side: reachable, knee bent.
            let z = -0.8 * links.1.max(links.2);
            for (gap, singular) in [(0.6, true), (1.5, false)] {
                let p = Vector3::new(gap * margin, 0.0, z);
                let q = Vector3::new(0.0, -1.0, -1.0);
                let sol = leg.solve_on(&p, &leg.branch(&q));
                let sol = match sol {
                    Ok(sol) => sol,
                    Err(e) => panic!("{links:?} {gap}: {e}"),
                };
                let r = leg.rates_at(&sol, &Vector3::new(0.0, 0.01, 0.0));
                assert_eq!(
                    matches!(
                        r,
                        Err(Error::Singular {
                            reason: "foot on the coxa axis",
                            ..
                        })
                    ),
                    singular,
                    "{links:?} at {gap} of the margin: {r:?}"
                );
                // The accelerations keep the same margin.
                let rates = Vector3::new(0.0, 0.01, -0.02);
                let acc = leg.accelerations_at(&sol, &rates, &Vector3::new(0.0, 0.0, 0.01));
                assert_eq!(
                    matches!(acc, Err(Error::Singular { .. })),
                    singular,
                    "{links:?} at {gap} of the margin: {acc:?}"
                );
            }
        }
    }

    /// A leg whose femur and tibia are equally long, folded to within 3e-8 m of shut (f64) or
    /// 2e-4 m (f32): the knee's cosine is within rounding of −1, so the quick unit vector
    /// for θ2 (whose length rests on the law of cosines) is off by more than 1e-3, and the
    /// solver renormalises it. The solution's Jacobian, from that vector, agrees with the one
    /// from its joints; with the femur level, raised by 0.8 rad (where neither of the
    /// direction's parts is small), and raised and lowered to within 1e-4 rad of vertical.
    #[test]
    fn a_leg_folded_all_but_shut_keeps_a_unit_femur_direction() {
        fn check<T: Real>(fold: f64, tol: f64) {
            let mut spec = *paper_prototype::<T>().legs()[1].spec();
            spec.links.femur = c(0.1);
            spec.links.tibia = c(0.1);
            spec.limits.femur.min = c(-3.0);
            spec.limits.femur.max = c(3.0);
            spec.limits.tibia.min = c(-3.3);
            let leg = Leg::new(spec).unwrap();
            let up = core::f64::consts::FRAC_PI_2 - 1e-4;
            for femur in [0.0, 0.8, up, -up] {
                let q = Vector3::new(0.0, femur, fold - core::f64::consts::PI).map(c::<T>);
                let sol = leg.solve(&leg.forward(&q)).unwrap();
                let (from_sol, from_joints) = (sol.jacobian(&leg), leg.jacobian(&sol.joints));
                let err = f64_of((from_sol - from_joints).norm() / from_joints.norm());
                assert!(err < tol, "femur {femur}: {err}");
            }
        }
        check::<f64>(3e-7, 1e-6);
        check::<f32>(2e-3, 1e-3);
    }
}
