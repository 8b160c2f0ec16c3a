//! The whole-body pose-to-joint mapping with the feet fixed in the world (Eq. 6-9 and 17-22,
//! [model: fixed-feet mapping](crate::model#fixed-feet-mapping), [model: joint rates](crate::model#joint-rates)), for the full 6-DoF body pose.
//!
//! With a body origin `c` and rotation `R` (body to world), a grounded foot at `W_P` is, in its
//! heel frame,
//!
//! ```text
//! G_P = Rᵀ·(W_P − c) − B_P_G                      (Eq. 9, with translation)
//! G_Ṗ = −Rᵀ·(ω × (W_P − c) + ċ)                   (Eq. 21, ω the world angular velocity)
//! θ = IK(G_P),   θ̇ = J⁻¹·G_Ṗ                      (Eq. 2 → [model: one leg](crate::model#one-leg), Eq. 22)
//! ```
//!
//! With `c = 0` and `ċ = 0` this is the paper's attitude-only mapping.

use nalgebra::{Matrix3, Vector3};

use crate::attitude::Attitude;
use crate::error::Error;
use crate::kinematics::Branch;
use crate::robot::Robot;
use crate::scalar::{all_finite, Real};

/// The body's pose in the world frame W: the position of the body origin (the CoM, m) and the
/// attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BodyPose<T: Real> {
    /// The body origin in W (m). The paper keeps it at zero.
    pub position: Vector3<T>,
    /// The attitude.
    pub attitude: Attitude<T>,
}

impl<T: Real> BodyPose<T> {
    /// A pure attitude at the world origin, as in the paper.
    ///
    /// # Example
    /// ```
    /// let pose = hexapose::BodyPose::from_attitude(hexapose::Attitude::new(0.0, 0.1, 0.0));
    /// assert_eq!(pose.position, hexapose::nalgebra::Vector3::zeros());
    /// ```
    pub fn from_attitude(attitude: Attitude<T>) -> Self {
        BodyPose {
            position: Vector3::zeros(),
            attitude,
        }
    }

    fn check_finite(&self) -> Result<(), Error> {
        if all_finite(&self.position) && self.attitude.is_finite() {
            Ok(())
        } else {
            Err(Error::NonFinite {
                what: "body pose",
                leg: None,
            })
        }
    }
}

/// The body's velocity: the rate of the body origin (m/s) and the Euler rates (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BodyRates<T: Real> {
    /// The body origin's velocity in W (m/s).
    pub velocity: Vector3<T>,
    /// The Euler rates (α̇, β̇, γ̇) (rad/s).
    pub attitude_rates: Attitude<T>,
}

impl<T: Real> BodyRates<T> {
    /// Euler rates only, no translation.
    pub fn from_attitude_rates(attitude_rates: Attitude<T>) -> Self {
        BodyRates {
            velocity: Vector3::zeros(),
            attitude_rates,
        }
    }

    fn check_finite(&self) -> Result<(), Error> {
        if all_finite(&self.velocity) && self.attitude_rates.is_finite() {
            Ok(())
        } else {
            Err(Error::NonFinite {
                what: "body rates",
                leg: None,
            })
        }
    }
}

/// One leg's joint angles and joint rates.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LegMotion<T: Real> {
    /// (θ1, θ2, θ3) (rad).
    pub joints: Vector3<T>,
    /// (θ̇1, θ̇2, θ̇3) (rad/s).
    pub rates: Vector3<T>,
}

/// Which feet stay fixed, where they are in the world, and the joints of the legs in the air.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned")
)]
pub struct Stance<T: Real, const N: usize> {
    /// Each foot's position in W (m). Only grounded feet are used by the mapping.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub feet: [Vector3<T>; N],
    /// Which legs have their foot fixed on the ground.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub grounded: [bool; N],
    /// The joint angles each leg was measured at: legs in the air hold them, and grounded legs
    /// continue from their branch ([`Leg::branch`](crate::Leg::branch)).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub held: [Vector3<T>; N],
}

impl<T: Real, const N: usize> Stance<T, N> {
    /// The stance from measured joint angles at a measured pose ([model: fixed-feet mapping](crate::model#fixed-feet-mapping)):
    /// `W_P_i = c + R·(B_P_Gi + FK(θ_i))`. Legs in the air hold their measured angles.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite angle (naming the leg) or pose.
    ///
    /// # Example
    /// ```
    /// use hexapose::{Attitude, BodyPose, Stance};
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = hexapose::nalgebra::Vector3::new(0.0, 0.2, -1.6);
    /// let pose = BodyPose::from_attitude(Attitude::new(0.0, 0.05, 0.0));
    /// let stance = Stance::measure(&robot, &[q; 6], [true; 6], &pose)?;
    /// hexapose::approx::assert_relative_eq!(
    ///     stance.feet[2],
    ///     pose.attitude.matrix() * robot.legs()[2].foot_in_body(&q),
    /// );
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn measure(
        robot: &Robot<T, N>,
        joints: &[Vector3<T>; N],
        grounded: [bool; N],
        pose: &BodyPose<T>,
    ) -> Result<Self, Error> {
        pose.check_finite()?;
        for (i, q) in joints.iter().enumerate() {
            if !all_finite(q) {
                return Err(Error::NonFinite {
                    what: "measured joint angles",
                    leg: Some(i + 1),
                });
            }
        }
        Ok(Stance {
            feet: robot.feet_in_world(joints, pose),
            grounded,
            held: *joints,
        })
    }

    /// How many legs are grounded.
    pub fn grounded_count(&self) -> usize {
        self.grounded.iter().filter(|&&g| g).count()
    }
}

/// The pose quantities shared by every leg, computed once per pose.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PoseFrame<T: Real> {
    rt: Matrix3<T>,
    position: Vector3<T>,
    omega: Vector3<T>,
    velocity: Vector3<T>,
}

impl<T: Real> PoseFrame<T> {
    pub(crate) fn new(pose: &BodyPose<T>, rates: &BodyRates<T>) -> Self {
        let (r, omega, _) = pose
            .attitude
            .motion(&rates.attitude_rates, &Attitude::zero());
        PoseFrame {
            rt: r.transpose(),
            position: pose.position,
            omega,
            velocity: rates.velocity,
        }
    }

    /// A frame from a rotation computed elsewhere, so it is built once per instant.
    pub(crate) fn from_rotation(
        rotation: &Matrix3<T>,
        position: &Vector3<T>,
        omega: &Vector3<T>,
        velocity: &Vector3<T>,
    ) -> Self {
        PoseFrame {
            rt: rotation.transpose(),
            position: *position,
            omega: *omega,
            velocity: *velocity,
        }
    }

    /// A fixed foot's position and velocity in the heel frame of a leg mounted at `mount`.
    #[inline(always)]
    pub(crate) fn foot_in_heel(
        &self,
        mount: &Vector3<T>,
        foot_world: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        self.moving_foot_in_heel(mount, foot_world, &Vector3::zeros())
    }

    /// A foot moving at `foot_velocity` in W: `G_Ṗ = Rᵀ·(Ṗ_W − ω × (W_P − c) − ċ)`. With a
    /// fixed foot (`Ṗ_W = 0`) this is Eq. 17-21: differentiating Eq. 8 with `Ṙ = [ω]×·R`
    /// (Eq. 18, with ω the true angular velocity instead of Eq. 19's Euler rates).
    #[inline(always)]
    pub(crate) fn moving_foot_in_heel(
        &self,
        mount: &Vector3<T>,
        foot_world: &Vector3<T>,
        foot_velocity: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        let rel = foot_world - self.position;
        let p = self.rt * rel - mount;
        let v = self.rt * (foot_velocity - self.omega.cross(&rel) - self.velocity);
        (p, v)
    }
}

impl<T: Real, const N: usize> Robot<T, N> {
    /// Every foot in the world frame from joint angles at a pose (Eq. 1, 6, 8):
    /// `W_P_i = c + R·(B_P_Gi + FK(θ_i))`.
    ///
    /// # Example
    /// ```
    /// use hexapose::{Attitude, BodyPose};
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let feet = robot.feet_in_world(&[hexapose::nalgebra::Vector3::zeros(); 6], &BodyPose::default());
    /// hexapose::approx::assert_relative_eq!(feet[1].x, 0.02 + 0.26);
    /// ```
    pub fn feet_in_world(&self, joints: &[Vector3<T>; N], pose: &BodyPose<T>) -> [Vector3<T>; N] {
        let r = pose.attitude.matrix();
        let mut out = [Vector3::zeros(); N];
        for ((o, leg), q) in out.iter_mut().zip(self.legs()).zip(joints) {
            *o = pose.position + r * leg.foot_in_body(q);
        }
        out
    }

    /// The joint angles of leg `i` (0-based) with its foot fixed at `foot_world`, at `pose`
    /// (Eq. 9 + [model: one leg](crate::model#one-leg) IK, inside the limits).
    ///
    /// # Errors
    /// Those of [`Leg::inverse`](crate::Leg::inverse), naming leg `i + 1`, and
    /// [`Error::InvalidParameter`] for a leg index past the last leg.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{Attitude, BodyPose};
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = hexapose::nalgebra::Vector3::new(10f64, 20.0, -108.0).map(f64::to_radians);
    /// let start = BodyPose::from_attitude(Attitude::from_degrees([0.0, 5.0, 0.0]));
    /// let foot = robot.feet_in_world(&[q; 6], &start)[1];
    /// let target = BodyPose::from_attitude(Attitude::from_degrees([5.0, 18.0, 10.0]));
    /// let at_target = robot.leg_joints_at(1, &foot, &target)?;
    /// let want = hexapose::nalgebra::Vector3::new(-6.155, 23.510, -97.645);
    /// assert_relative_eq!(at_target.map(f64::to_degrees), want, epsilon = 1e-3);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn leg_joints_at(
        &self,
        i: usize,
        foot_world: &Vector3<T>,
        pose: &BodyPose<T>,
    ) -> Result<Vector3<T>, Error> {
        self.leg_solve(i, foot_world, pose).map(|s| s.joints)
    }

    /// Leg `i` (0-based) for a mapping at `pose`: a typed error for an index past the last leg
    /// or a non-finite pose.
    fn checked_leg(&self, i: usize, pose: &BodyPose<T>) -> Result<&crate::Leg<T>, Error> {
        let leg = self.leg(i).ok_or(Error::InvalidParameter {
            name: "leg index",
            reason: "is past the last leg",
            value: i as f64,
        })?;
        pose.check_finite()?;
        Ok(leg)
    }

    fn leg_solve(
        &self,
        i: usize,
        foot_world: &Vector3<T>,
        pose: &BodyPose<T>,
    ) -> Result<crate::kinematics::LegSolution<T>, Error> {
        let leg = self.checked_leg(i, pose)?;
        let frame = PoseFrame::new(pose, &BodyRates::default());
        let (p, _) = frame.foot_in_heel(leg.mount(), foot_world);
        leg.solve(&p).map_err(|e| e.with_leg(i + 1))
    }

    /// The joint angles and rates of leg `i` (0-based) with its foot fixed at `foot_world`, for a
    /// body moving at `rates` through `pose` (Eq. 9 and 22, [model: joint rates](crate::model#joint-rates)).
    ///
    /// # Errors
    /// Those of [`Robot::leg_joints_at`], and [`Error::Singular`] when the rates are undefined.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{Attitude, BodyPose, BodyRates};
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = hexapose::nalgebra::Vector3::new(0.0, 0.2, -1.6);
    /// let foot = robot.feet_in_world(&[q; 6], &BodyPose::default())[2];
    /// let pose = |t: f64| BodyPose::from_attitude(Attitude::new(0.1 * t, 0.2 * t, -0.1 * t));
    /// let rates = BodyRates::from_attitude_rates(Attitude::new(0.1, 0.2, -0.1));
    /// let m = robot.leg_motion_at(2, &foot, &pose(0.5), &rates)?;
    /// let h = 1e-6;
    /// let fd = (robot.leg_joints_at(2, &foot, &pose(0.5 + h))?
    ///     - robot.leg_joints_at(2, &foot, &pose(0.5 - h))?) / (2.0 * h);
    /// assert_relative_eq!(m.rates, fd, epsilon = 1e-7);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn leg_motion_at(
        &self,
        i: usize,
        foot_world: &Vector3<T>,
        pose: &BodyPose<T>,
        rates: &BodyRates<T>,
    ) -> Result<LegMotion<T>, Error> {
        let leg = self.checked_leg(i, pose)?;
        rates.check_finite()?;
        if !all_finite(foot_world) {
            return Err(Error::NonFinite {
                what: "foot position",
                leg: Some(i + 1),
            });
        }
        let frame = PoseFrame::new(pose, rates);
        leg_motion(leg, &frame, foot_world, None).map_err(|e| e.with_leg(i + 1))
    }

    /// The joint angles and rates of leg `i` (0-based) whose foot moves through `foot_world`
    /// at `foot_velocity` (both in W), for a body moving at `rates` through `pose`. This is the
    /// follower-leg (swing) mapping; with a zero foot velocity it is [`Robot::leg_motion_at`].
    ///
    /// # Errors
    /// Those of [`Robot::leg_motion_at`].
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{BodyPose, BodyRates};
    /// use hexapose::nalgebra::Vector3;
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = Vector3::new(0.0, 0.2, -1.6);
    /// let foot = robot.feet_in_world(&[q; 6], &BodyPose::default())[0];
    /// let v = Vector3::new(0.0, 0.05, 0.02);
    /// let at = |t: f64| robot.leg_joints_at(0, &(foot + v * t), &BodyPose::default());
    /// let m = robot.swing_motion_at(0, &foot, &v, &BodyPose::default(), &BodyRates::default())?;
    /// let h = 1e-6;
    /// assert_relative_eq!(m.rates, (at(h)? - at(-h)?) / (2.0 * h), epsilon = 1e-7);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn swing_motion_at(
        &self,
        i: usize,
        foot_world: &Vector3<T>,
        foot_velocity: &Vector3<T>,
        pose: &BodyPose<T>,
        rates: &BodyRates<T>,
    ) -> Result<LegMotion<T>, Error> {
        let leg = self.checked_leg(i, pose)?;
        rates.check_finite()?;
        if !all_finite(foot_world) || !all_finite(foot_velocity) {
            return Err(Error::NonFinite {
                what: "foot position or velocity",
                leg: Some(i + 1),
            });
        }
        let frame = PoseFrame::new(pose, rates);
        swing_motion(leg, &frame, foot_world, foot_velocity, None).map_err(|e| e.with_leg(i + 1))
    }

    /// The whole robot at once: the joint angles and rates of every grounded leg with its foot
    /// fixed, and the held angles (zero rates) of every leg in the air. The rotation and ω are
    /// computed once; nothing is allocated. Each grounded leg is solved on the branch of its
    /// [`Stance::held`] angles (the measured ones, for [`Stance::measure`]): the same family and
    /// knee, each angle within half a turn of them ([`Leg::solve_on`](crate::Leg::solve_on)).
    ///
    /// # Errors
    /// The first failing grounded leg's error, naming the leg; `out` is then partly written.
    ///
    /// # Example
    /// ```
    /// use hexapose::{Attitude, BodyPose, BodyRates, LegMotion, Stance};
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = hexapose::nalgebra::Vector3::new(0.0, 0.2, -1.6);
    /// let stance = Stance::measure(&robot, &[q; 6], [true; 6], &BodyPose::default())?;
    /// let mut out = [LegMotion::default(); 6];
    /// let pose = BodyPose::from_attitude(Attitude::new(0.0, 0.05, 0.02));
    /// let rates = BodyRates::from_attitude_rates(Attitude::new(0.0, 0.1, 0.0));
    /// robot.map_pose(&stance, &pose, &rates, &mut out)?;
    /// assert!(out.iter().all(|m| m.rates.iter().all(|r| r.is_finite())));
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn map_pose(
        &self,
        stance: &Stance<T, N>,
        pose: &BodyPose<T>,
        rates: &BodyRates<T>,
        out: &mut [LegMotion<T>; N],
    ) -> Result<(), Error> {
        pose.check_finite()?;
        rates.check_finite()?;
        let frame = PoseFrame::new(pose, rates);
        for (i, (o, leg)) in out.iter_mut().zip(self.legs()).enumerate() {
            *o = if stance.grounded[i] {
                let branch = leg.branch(&stance.held[i]);
                leg_motion(leg, &frame, &stance.feet[i], Some(&branch))
                    .map_err(|e| e.with_leg(i + 1))?
            } else {
                LegMotion {
                    joints: stance.held[i],
                    rates: Vector3::zeros(),
                }
            };
        }
        Ok(())
    }

    /// The joint angles of every leg at `pose` (grounded legs by Eq. 9 + IK on the branch of
    /// their [`Stance::held`] angles, as in [`Robot::map_pose`]; legs in the air holding their
    /// angles).
    ///
    /// # Example
    /// ```
    /// use hexapose::{BodyPose, Stance};
    /// let robot = hexapose::paper_prototype::<f64>();
    /// let q = hexapose::nalgebra::Vector3::new(0.0, 0.2, -1.6);
    /// let stance = Stance::measure(&robot, &[q; 6], [true; 6], &BodyPose::default())?;
    /// let joints = robot.joints_at(&stance, &BodyPose::default())?;
    /// hexapose::approx::assert_relative_eq!(joints[4], q, epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn joints_at(
        &self,
        stance: &Stance<T, N>,
        pose: &BodyPose<T>,
    ) -> Result<[Vector3<T>; N], Error> {
        pose.check_finite()?;
        let frame = PoseFrame::new(pose, &BodyRates::default());
        let mut out = stance.held;
        for (i, (o, leg)) in out.iter_mut().zip(self.legs()).enumerate() {
            if stance.grounded[i] {
                let (p, _) = frame.foot_in_heel(leg.mount(), &stance.feet[i]);
                *o = leg
                    .solve_on(&p, &leg.branch(&stance.held[i]))
                    .map_err(|e| e.with_leg(i + 1))?
                    .joints;
            }
        }
        Ok(out)
    }
}

impl<T: Real> Default for BodyPose<T> {
    /// Level, at the world origin.
    fn default() -> Self {
        BodyPose::from_attitude(Attitude::zero())
    }
}

impl<T: Real> Default for BodyRates<T> {
    /// At rest.
    fn default() -> Self {
        BodyRates::from_attitude_rates(Attitude::zero())
    }
}

impl<T: Real> Default for LegMotion<T> {
    /// All joints at zero, at rest.
    fn default() -> Self {
        LegMotion {
            joints: Vector3::zeros(),
            rates: Vector3::zeros(),
        }
    }
}

#[inline(always)]
/// A fixed foot's leg motion; see [`swing_motion`].
pub(crate) fn leg_motion<T: Real>(
    leg: &crate::Leg<T>,
    frame: &PoseFrame<T>,
    foot_world: &Vector3<T>,
    branch: Option<&Branch<T>>,
) -> Result<LegMotion<T>, Error> {
    swing_motion(leg, frame, foot_world, &Vector3::zeros(), branch)
}

/// A moving foot's leg motion: on `branch` when given ([`Leg::solve_on`](crate::Leg::solve_on)),
/// else the first solution inside the limits ([`Leg::solve`](crate::Leg::solve)).
#[inline(always)]
pub(crate) fn swing_motion<T: Real>(
    leg: &crate::Leg<T>,
    frame: &PoseFrame<T>,
    foot_world: &Vector3<T>,
    foot_velocity: &Vector3<T>,
    branch: Option<&Branch<T>>,
) -> Result<LegMotion<T>, Error> {
    let (p, v) = frame.moving_foot_in_heel(leg.mount(), foot_world, foot_velocity);
    let sol = match branch {
        Some(b) => leg.solve_on(&p, b)?,
        None => leg.solve(&p)?,
    };
    let rates = leg.rates_at(&sol, &v)?;
    Ok(LegMotion {
        joints: sol.joints,
        rates,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper_prototype;

    /// A non-finite foot, and a foot out of reach, are refused naming the leg (from 1) they
    /// were asked for, by both the support and the swing mapping.
    #[test]
    fn a_bad_foot_names_its_leg() {
        let robot = paper_prototype::<f64>();
        let pose = BodyPose::from_attitude(Attitude::zero());
        let rates = BodyRates::from_attitude_rates(Attitude::zero());
        let nan = Vector3::new(f64::NAN, 0.0, 0.0);
        let far = Vector3::new(5.0, 0.0, 0.0);
        let zero = Vector3::zeros();
        for i in [0, 3, 5] {
            let leg = |e: Error| match e {
                Error::NonFinite { leg, .. } | Error::OutOfReach { leg, .. } => leg,
                other => panic!("{other:?}"),
            };
            let err = |r: Result<LegMotion<f64>, Error>| leg(r.unwrap_err());
            assert_eq!(
                err(robot.leg_motion_at(i, &nan, &pose, &rates)),
                Some(i + 1)
            );
            assert_eq!(
                err(robot.swing_motion_at(i, &nan, &zero, &pose, &rates)),
                Some(i + 1)
            );
            assert_eq!(
                err(robot.swing_motion_at(i, &far, &zero, &pose, &rates)),
                Some(i + 1)
            );
        }
    }

    /// A stance counts the legs it holds on the ground, not the legs of the robot.
    #[test]
    fn a_stance_counts_its_grounded_legs() {
        let robot = paper_prototype::<f64>();
        let q = [Vector3::new(0.1, 0.2, -1.2); 6];
        let pose = BodyPose::from_attitude(Attitude::zero());
        for (grounded, n) in [
            ([true; 6], 6),
            ([true, false, true, true, false, true], 4),
            ([false, false, true, false, true, true], 3),
        ] {
            let stance = Stance::measure(&robot, &q, grounded, &pose).expect("a stance");
            assert_eq!(stance.grounded_count(), n, "{grounded:?}");
        }
    }

    /// A non-finite body pose or body rates is refused as such, whichever part of it is not
    /// finite: the position or the attitude, the velocity or the Euler rates.
    #[test]
    fn non_finite_poses_and_rates_are_refused() {
        let robot = paper_prototype::<f64>();
        let q = Vector3::new(0.1, 0.2, -1.2);
        let pose = BodyPose::from_attitude(Attitude::from_degrees([0.0, 5.0, 0.0]));
        let foot = robot.feet_in_world(&[q; 6], &pose)[1];
        let rates = BodyRates::from_attitude_rates(Attitude::new(0.1, -0.2, 0.05));
        assert!(robot.leg_motion_at(1, &foot, &pose, &rates).is_ok());
        let what = |r: Result<LegMotion<f64>, Error>| match r {
            Err(Error::NonFinite { what, .. }) => what,
            other => panic!("{other:?}"),
        };
        let bad_position = BodyPose {
            position: Vector3::new(0.0, f64::NAN, 0.0),
            ..pose
        };
        let bad_attitude = BodyPose {
            attitude: Attitude::new(0.0, f64::INFINITY, 0.0),
            ..pose
        };
        for p in [bad_position, bad_attitude] {
            assert_eq!(what(robot.leg_motion_at(1, &foot, &p, &rates)), "body pose");
            assert!(matches!(
                robot.leg_joints_at(1, &foot, &p),
                Err(Error::NonFinite {
                    what: "body pose",
                    ..
                })
            ));
        }
        let bad_velocity = BodyRates {
            velocity: Vector3::new(f64::NAN, 0.0, 0.0),
            ..rates
        };
        let bad_euler = BodyRates {
            attitude_rates: Attitude::new(0.0, 0.0, f64::NAN),
            ..rates
        };
        for r in [bad_velocity, bad_euler] {
            assert_eq!(what(robot.leg_motion_at(1, &foot, &pose, &r)), "body rates");
        }
    }
}
