//! The body's path E(s) = E_f + (E_a − E_f)·s, c(s) = c_f + (c_a − c_f)·s and the time law
//! E(t) = E(s(t)), c(t) = c(s(t)) (Eq. 12, with the body's position beside its attitude).

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::{f64_of, Error};
use crate::mapping::BodyPose;
use crate::scalar::{all_finite, Real};

use super::common::representable;
use super::{Profile, ProfileSample, Scaled};

/// One sample of an [`AttitudeTrajectory`]: the path parameter and the attitude, each with its
/// first three time derivatives (Euler rates, not an angular velocity; see
/// [`Attitude::angular_velocity`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound(
        serialize = "T: Real + serde::Serialize",
        deserialize = "T: Real + serde::Deserialize<'de>"
    ))
)]
pub struct AttitudeSample<T> {
    /// The path parameter s(t) ∈ [0, 1] with ṡ, s̈ and s⃛: the profile's sample.
    pub path: ProfileSample<T>,
    /// E(t) (rad).
    pub attitude: Attitude<T>,
    /// Ė(t), the Euler rates (rad/s).
    pub rate: Attitude<T>,
    /// Ë(t), the Euler accelerations (rad/s²).
    pub acceleration: Attitude<T>,
    /// E⃛(t), the Euler jerk (rad/s³).
    pub jerk: Attitude<T>,
    /// c(t), the body origin (the CoM) in the world frame W (m); constant for a path that
    /// changes the attitude only.
    pub position: Vector3<T>,
    /// ċ(t), its velocity in W (m/s).
    pub velocity: Vector3<T>,
    /// c̈(t), its acceleration in W (m/s²).
    pub linear_acceleration: Vector3<T>,
}

/// The straight path from E_f to E_a in Euler space, as a function of the path parameter
/// s ∈ [0, 1]: E(s) = E_f + (E_a − E_f)·s; and, for a path built with
/// [`between`](Self::between), the straight segment of the body origin from c_f to c_a on the
/// same s: c(s) = c_f + (c_a − c_f)·s. [`new`](Self::new) keeps the body origin at W's origin,
/// as the paper does.
///
/// Every profile moves the body along this same path; a profile only decides s(t) (see the
/// [model](crate::model#support-leg-judgement)). So reachability and joint limits are properties
/// of s alone, and [`AttitudeTrajectory`] is this path joined with a profile.
///
/// # Example
/// ```
/// use hexapose::{Attitude, AttitudePath};
/// let e_f = Attitude::from_degrees([0.0, 5.0, 0.0]);
/// let e_a = Attitude::from_degrees([5.0, 18.0, 10.0]);
/// let path = AttitudePath::new(e_f, e_a)?;
/// assert_eq!(path.at(0.0), e_f);
/// assert_eq!(path.at(1.0), e_a);
/// hexapose::approx::assert_relative_eq!(path.at(0.5).to_degrees()[1], 11.5, epsilon = 1e-12);
/// # Ok::<(), hexapose::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "PathParams<T>",
        into = "PathParams<T>",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct AttitudePath<T> {
    start: Attitude<T>,
    target: Attitude<T>,
    delta: Attitude<T>,
    start_position: Vector3<T>,
    target_position: Vector3<T>,
    translation: Vector3<T>,
}

/// The serialised form of an [`AttitudePath`]: its two ends, rebuilt through
/// [`AttitudePath::between`]. The positions are left out when they are zero (an attitude-only
/// path reads and writes as it always did).
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(bound(
    serialize = "T: Real + serde::Serialize",
    deserialize = "T: Real + serde::Deserialize<'de>"
))]
struct PathParams<T: Real> {
    start: Attitude<T>,
    target: Attitude<T>,
    #[serde(default = "Vector3::zeros", skip_serializing_if = "is_zero")]
    start_position: Vector3<T>,
    #[serde(default = "Vector3::zeros", skip_serializing_if = "is_zero")]
    target_position: Vector3<T>,
}

#[cfg(feature = "serde")]
fn is_zero<T: Real>(v: &Vector3<T>) -> bool {
    v.iter().all(|x| *x == T::zero())
}

#[cfg(feature = "serde")]
impl<T: Real> From<AttitudePath<T>> for PathParams<T> {
    fn from(p: AttitudePath<T>) -> Self {
        PathParams {
            start: p.start,
            target: p.target,
            start_position: p.start_position,
            target_position: p.target_position,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real> TryFrom<PathParams<T>> for AttitudePath<T> {
    type Error = Error;
    fn try_from(p: PathParams<T>) -> Result<Self, Error> {
        AttitudePath::between(
            BodyPose {
                position: p.start_position,
                attitude: p.start,
            },
            BodyPose {
                position: p.target_position,
                attitude: p.target,
            },
        )
    }
}

impl<T: Real> AttitudePath<T> {
    /// The path from `start` (E_f) to `target` (E_a).
    ///
    /// # Errors
    /// [`Error::NonFinite`] when either attitude, or their difference, has a NaN or infinite
    /// component.
    pub fn new(start: Attitude<T>, target: Attitude<T>) -> Result<Self, Error> {
        AttitudePath::between(
            BodyPose::from_attitude(start),
            BodyPose::from_attitude(target),
        )
    }

    /// The path of the whole body pose from `start` (E_f, c_f) to `target` (E_a, c_a): the
    /// attitude and the body origin both move on one path parameter s.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when either pose, or their difference, has a NaN or infinite
    /// component.
    ///
    /// # Example
    /// ```
    /// use hexapose::nalgebra::Vector3;
    /// use hexapose::{Attitude, AttitudePath, BodyPose};
    /// let start = BodyPose::from_attitude(Attitude::zero());
    /// let lowered = BodyPose {
    ///     position: Vector3::new(0.0, 0.0, -0.02),
    ///     attitude: Attitude::from_degrees([0.0, 5.0, 0.0]),
    /// };
    /// let path = AttitudePath::between(start, lowered)?;
    /// assert_eq!(path.position_at(1.0), lowered.position);
    /// hexapose::approx::assert_relative_eq!(path.position_at(0.5).z, -0.01, epsilon = 1e-15);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn between(start: BodyPose<T>, target: BodyPose<T>) -> Result<Self, Error> {
        let non_finite = |what| Error::NonFinite { what, leg: None };
        let start_attitude = start.attitude.check_finite("start attitude")?;
        let target_attitude = target.attitude.check_finite("target attitude")?;
        let delta = (target_attitude - start_attitude).check_finite("attitude change")?;
        if !all_finite(&start.position) {
            return Err(non_finite("start position"));
        }
        if !all_finite(&target.position) {
            return Err(non_finite("target position"));
        }
        let translation = target.position - start.position;
        if !all_finite(&translation) {
            return Err(non_finite("body translation"));
        }
        Ok(AttitudePath {
            start: start_attitude,
            target: target_attitude,
            delta,
            start_position: start.position,
            target_position: target.position,
            translation,
        })
    }

    /// E_f, the attitude at s = 0.
    pub fn start(&self) -> Attitude<T> {
        self.start
    }

    /// E_a, the attitude at s = 1.
    pub fn target(&self) -> Attitude<T> {
        self.target
    }

    /// E_a − E_f: dE/ds, the same everywhere on the path (rad).
    pub fn delta(&self) -> Attitude<T> {
        self.delta
    }

    /// c_f, the body origin at s = 0 (m, in W).
    pub fn start_position(&self) -> Vector3<T> {
        self.start_position
    }

    /// c_a, the body origin at s = 1 (m, in W).
    pub fn target_position(&self) -> Vector3<T> {
        self.target_position
    }

    /// c_a − c_f: dc/ds, the same everywhere on the path (m); zero for an attitude-only path.
    pub fn translation(&self) -> Vector3<T> {
        self.translation
    }

    /// E(s) = E_f + (E_a − E_f)·s; exactly E_a at s = 1.
    pub fn at(&self, s: T) -> Attitude<T> {
        if s == T::one() {
            self.target
        } else {
            self.start + self.delta * s
        }
    }

    /// c(s) = c_f + (c_a − c_f)·s; exactly c_a at s = 1.
    pub fn position_at(&self, s: T) -> Vector3<T> {
        if s == T::one() {
            self.target_position
        } else {
            self.start_position + self.translation * s
        }
    }

    /// The body pose (c(s), E(s)).
    pub fn pose_at(&self, s: T) -> BodyPose<T> {
        BodyPose {
            position: self.position_at(s),
            attitude: self.at(s),
        }
    }

    /// The pose and its time derivatives when the path parameter moves as `s` (Eq. 12):
    /// E(s), Ė = ΔE·ṡ, Ë = ΔE·s̈, E⃛ = ΔE·s⃛; c(s), ċ = Δc·ṡ, c̈ = Δc·s̈.
    pub fn sample(&self, s: ProfileSample<T>) -> AttitudeSample<T> {
        AttitudeSample {
            path: s,
            attitude: self.at(s.position),
            rate: self.delta * s.velocity,
            acceleration: self.delta * s.acceleration,
            jerk: self.delta * s.jerk,
            position: self.position_at(s.position),
            velocity: self.translation * s.velocity,
            linear_acceleration: self.translation * s.acceleration,
        }
    }
}

/// A straight-line attitude change driven by a profile: E(t) = E_f + (E_a − E_f)·s(t)
/// (Eq. 12, first line), Ė = (E_a − E_f)·s'(t), Ë = (E_a − E_f)·s''(t): an [`AttitudePath`]
/// joined with a [`Profile`].
///
/// This is the crate's one time law: a [`PosturePlan`](crate::PosturePlan) owns one (its
/// profile stretched to the plan's period by [`Scaled`]), and the controller and the simulator
/// read it from the plan.
///
/// `s` runs in real time (see the [model](crate::model#profiles)), so Eq. 12's 1/T and 1/T²
/// factors are already inside s' and s''. All three axes share one s, so they start and finish
/// together and the path is the straight segment from E_f to E_a in Euler space whatever the
/// profile.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "TrajectoryParams<T, P>",
        into = "TrajectoryParams<T, P>",
        bound(
            serialize = "T: Real + serde::Serialize, P: Profile<T> + Clone + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>, P: Profile<T> + serde::Deserialize<'de>"
        )
    )
)]
pub struct AttitudeTrajectory<T, P> {
    path: AttitudePath<T>,
    profile: P,
}

/// The serialised form of an [`AttitudeTrajectory`], rebuilt through its checks.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(bound(
    serialize = "T: Real + serde::Serialize, P: serde::Serialize",
    deserialize = "T: Real + serde::Deserialize<'de>, P: serde::Deserialize<'de>"
))]
struct TrajectoryParams<T, P> {
    path: AttitudePath<T>,
    profile: P,
}

#[cfg(feature = "serde")]
impl<T: Real, P: Profile<T>> From<AttitudeTrajectory<T, P>> for TrajectoryParams<T, P> {
    fn from(t: AttitudeTrajectory<T, P>) -> Self {
        TrajectoryParams {
            path: t.path,
            profile: t.profile,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real, P: Profile<T>> TryFrom<TrajectoryParams<T, P>> for AttitudeTrajectory<T, P> {
    type Error = Error;
    fn try_from(p: TrajectoryParams<T, P>) -> Result<Self, Error> {
        AttitudeTrajectory::along(p.path, p.profile)
    }
}

impl<T: Real, P: Profile<T>> AttitudeTrajectory<T, P> {
    /// The move from `start` (E_f) to `target` (E_a) along `profile`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when either attitude has a NaN or infinite component;
    /// [`Error::InvalidParameter`] when the change is so large that its rates overflow.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{Attitude, AttitudeTrajectory, PaperSCurve, Profile};
    /// // The paper's case: E_f = [0, 5, 0]° to E_a = [5, 18, 10]° with A = 8, T_a = 0.3.
    /// let e_f = Attitude::from_degrees([0.0, 5.0, 0.0]);
    /// let e_a = Attitude::from_degrees([5.0, 18.0, 10.0]);
    /// let traj = AttitudeTrajectory::new(e_f, e_a, PaperSCurve::new(8.0_f64, 0.3)?)?;
    /// let end = traj.sample(traj.duration());
    /// assert_eq!(end.attitude, e_a);
    /// assert_eq!(end.rate, Attitude::zero());
    /// // Peak pitch rate: 13° × A·T_a² = 9.36 °/s.
    /// assert_relative_eq!(traj.peak_rates().pitch.to_degrees(), 9.36, epsilon = 1e-9);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(start: Attitude<T>, target: Attitude<T>, profile: P) -> Result<Self, Error> {
        AttitudeTrajectory::along(AttitudePath::new(start, target)?, profile)
    }

    /// `path` driven by `profile`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when the change is so large that its rates, accelerations or
    /// jerk overflow the scalar type.
    pub fn along(path: AttitudePath<T>, profile: P) -> Result<Self, Error> {
        // The rates, accelerations and jerk (the change times the profile's peaks) must be
        // representable too (found by fuzzing: a 1e306 rad change gave an infinite jerk).
        let d = path.delta;
        let m = d.yaw.abs().max(d.pitch.abs()).max(d.roll.abs());
        if !(representable(profile.peak_velocity(), m, 1)
            && representable(profile.peak_acceleration(), m, 1)
            && representable(profile.peak_jerk(), m, 1))
        {
            return Err(Error::InvalidParameter {
                name: "attitude change",
                reason: "too large for this profile's rates in the scalar type",
                value: f64_of(m),
            });
        }
        Ok(AttitudeTrajectory { path, profile })
    }

    /// The same path and profile shape stretched to last `period` (s): every rate scales by
    /// T0/T, every acceleration by (T0/T)², the jerk by (T0/T)³ (see [`Scaled`]).
    ///
    /// # Errors
    /// As [`Scaled::new`] and [`AttitudeTrajectory::along`].
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::{Attitude, AttitudeTrajectory, Quintic};
    /// let pitch = Attitude::new(0.0, 0.2, 0.0);
    /// let fast = AttitudeTrajectory::new(Attitude::zero(), pitch, Quintic::new(1.0)?)?;
    /// let slow = fast.scaled_to(2.0)?;
    /// assert_relative_eq!(slow.peak_rates().pitch, fast.peak_rates().pitch / 2.0, epsilon = 1e-15);
    /// assert_eq!(slow.sample(2.0).attitude, fast.sample(1.0).attitude);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn scaled_to(&self, period: T) -> Result<AttitudeTrajectory<T, Scaled<T, P>>, Error>
    where
        P: Clone,
    {
        AttitudeTrajectory::along(self.path, Scaled::new(self.profile.clone(), period)?)
    }

    /// The path E(s) the trajectory follows.
    pub fn path(&self) -> &AttitudePath<T> {
        &self.path
    }

    /// E_f, the attitude at t ≤ 0.
    pub fn start(&self) -> Attitude<T> {
        self.path.start
    }

    /// E_a, the attitude at t ≥ T.
    pub fn target(&self) -> Attitude<T> {
        self.path.target
    }

    /// The profile s(t).
    pub fn profile(&self) -> &P {
        &self.profile
    }

    /// The duration T (s), the profile's.
    pub fn duration(&self) -> T {
        self.profile.duration()
    }

    /// s(t), E(t) and their derivatives at `t` (s). Before the start (and at NaN) this is E_f at
    /// rest; from T on it is exactly E_a at rest.
    pub fn sample(&self, t: T) -> AttitudeSample<T> {
        self.path.sample(self.profile.sample(t))
    }

    /// E(t) (rad).
    pub fn attitude(&self, t: T) -> Attitude<T> {
        self.sample(t).attitude
    }

    /// The largest |Ė| of each axis over the move: |E_a − E_f|·max|s'| (rad/s).
    pub fn peak_rates(&self) -> Attitude<T> {
        abs(self.path.delta) * self.profile.peak_velocity()
    }

    /// The largest |Ë| of each axis over the move: |E_a − E_f|·max|s''| (rad/s²); infinite
    /// on a moving axis when s' jumps.
    pub fn peak_accelerations(&self) -> Attitude<T> {
        self.peak_times(self.profile.peak_acceleration())
    }

    /// The largest |E⃛| of each axis over the move: |E_a − E_f|·max|s'''| (rad/s³); infinite
    /// on a moving axis when s'' jumps.
    pub fn peak_jerks(&self) -> Attitude<T> {
        self.peak_times(self.profile.peak_jerk())
    }

    /// |ΔE|·`peak` per axis; an axis that does not move stays zero (0·∞ would be NaN).
    fn peak_times(&self, peak: T) -> Attitude<T> {
        let d = abs(self.path.delta);
        let f = |x: T| if x == T::zero() { x } else { x * peak };
        Attitude::new(f(d.yaw), f(d.pitch), f(d.roll))
    }
}

impl<T: Real, P: Profile<T>> AttitudeTrajectory<T, Scaled<T, P>> {
    /// The same stretched trajectory at another period (rescaled from the unscaled profile, not
    /// a scaling of a scaling).
    ///
    /// # Errors
    /// As [`Scaled::with_period`].
    pub fn with_period(&self, period: T) -> Result<Self, Error>
    where
        P: Clone,
    {
        AttitudeTrajectory::along(self.path, self.profile.clone().with_period(period)?)
    }
}

fn abs<T: Real>(e: Attitude<T>) -> Attitude<T> {
    Attitude::new(e.yaw.abs(), e.pitch.abs(), e.roll.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::{Linear, Quintic};
    use approx::assert_relative_eq;

    /// A change whose jerk alone overflows f64 (1e307 rad: its rate and acceleration along the
    /// quintic are finite, its jerk 60e307 is not) is refused, as are those whose rate or
    /// acceleration overflow.
    #[test]
    fn a_change_whose_jerk_alone_overflows_is_refused() {
        let q = Quintic::new(1.0).unwrap();
        for m in [1e307, 5e307, 1e308] {
            let r = AttitudeTrajectory::new(Attitude::zero(), Attitude::new(m, 0.0, 0.0), q);
            assert!(
                matches!(
                    r,
                    Err(Error::InvalidParameter {
                        name: "attitude change",
                        ..
                    })
                ),
                "{m}"
            );
        }
        assert!(
            AttitudeTrajectory::new(Attitude::zero(), Attitude::new(1e305, 0.0, 0.0), q).is_ok()
        );
    }

    /// A path's file form leaves out the body positions when both are zero (an attitude-only
    /// path reads and writes as before positions existed), and keeps them otherwise.
    #[cfg(feature = "serde")]
    #[test]
    fn a_path_file_leaves_out_zero_positions() {
        let e = Attitude::new(0.1, 0.2, 0.3);
        let still =
            serde_json::to_string(&AttitudePath::new(Attitude::zero(), e).unwrap()).unwrap();
        assert!(!still.contains("position"), "{still}");
        let moved = AttitudePath::between(
            BodyPose::from_attitude(Attitude::zero()),
            BodyPose {
                position: Vector3::new(0.0, 0.0, 0.01),
                attitude: e,
            },
        )
        .unwrap();
        let moved = serde_json::to_string(&moved).unwrap();
        assert!(
            moved.contains("target_position") && !moved.contains("start_position"),
            "{moved}"
        );
    }

    #[test]
    fn the_path_ends_exactly_and_its_rates_follow_s() {
        let e_f = Attitude::new(0.1f64, -0.2, 0.3);
        let e_a = Attitude::new(0.7, 0.4, -0.9);
        let path = AttitudePath::new(e_f, e_a).unwrap();
        assert_eq!(path.at(0.0), e_f);
        // E_a exactly, not E_f + (E_a − E_f)·1, which can differ in the last bit.
        assert_eq!(path.at(1.0), e_a);
        assert_eq!(path.delta(), e_a - e_f);
        let s = ProfileSample {
            position: 0.25,
            velocity: 2.0,
            acceleration: -3.0,
            jerk: 5.0,
        };
        let x = path.sample(s);
        assert_eq!(x.path, s);
        assert_eq!(x.attitude, e_f + (e_a - e_f) * 0.25);
        assert_eq!(x.rate, (e_a - e_f) * 2.0);
        assert_eq!(x.acceleration, (e_a - e_f) * -3.0);
        assert_eq!(x.jerk, (e_a - e_f) * 5.0);
        let bad = Attitude::new(f64::INFINITY, 0.0, 0.0);
        assert!(AttitudePath::new(bad, e_a).is_err());
        assert!(AttitudePath::new(e_f, bad).is_err());
    }

    #[test]
    fn a_stretched_trajectory_rescales_from_its_own_profile() {
        let e_a = Attitude::new(0.0f64, 0.3, 0.1);
        let q = Quintic::new(1.0).unwrap();
        let tr = AttitudeTrajectory::new(Attitude::zero(), e_a, q).unwrap();
        let a = tr.scaled_to(3.0).unwrap().with_period(5.0).unwrap();
        let b = tr.scaled_to(5.0).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.profile().inner(), &q);
        assert_eq!(a.duration(), 5.0);
        // Rates by 1/5, accelerations by 1/25, jerk by 1/125 against the 1 s original.
        assert_relative_eq!(
            a.peak_rates().pitch,
            tr.peak_rates().pitch / 5.0,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            a.peak_accelerations().pitch,
            tr.peak_accelerations().pitch / 25.0,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            a.peak_jerks().roll,
            tr.peak_jerks().roll / 125.0,
            epsilon = 1e-15
        );
        assert_eq!(a.peak_jerks().yaw, 0.0);
        let mid = a.sample(2.5);
        assert_relative_eq!(mid.path.position, 0.5, epsilon = 1e-15);
        assert_relative_eq!(mid.rate.pitch, 0.3 * mid.path.velocity, epsilon = 1e-15);
        assert!(a.with_period(0.0).is_err());
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_rebuilds_through_the_checks() {
        let tr = AttitudeTrajectory::new(
            Attitude::zero(),
            Attitude::new(0.0f64, 0.2, 0.0),
            Quintic::new(2.0).unwrap(),
        )
        .unwrap();
        let json = serde_json::to_string(&tr).unwrap();
        let back: AttitudeTrajectory<f64, Quintic<f64>> = serde_json::from_str(&json).unwrap();
        assert_eq!(back, tr);
        // A path whose change overflows is refused, not loaded.
        let bad = r#"{"path":{"start":{"yaw":-1.7e308,"pitch":0.0,"roll":0.0},"target":{"yaw":1.7e308,"pitch":0.0,"roll":0.0}},"profile":{"period":2.0}}"#;
        assert!(serde_json::from_str::<AttitudeTrajectory<f64, Quintic<f64>>>(bad).is_err());
    }

    #[test]
    fn all_axes_finish_together() {
        let e_f = Attitude::new(0.1f64, -0.2, 0.3);
        let e_a = Attitude::new(-0.4, 0.5, 0.3);
        let tr = AttitudeTrajectory::new(e_f, e_a, Quintic::new(2.0).unwrap()).unwrap();
        assert_eq!(tr.sample(-1.0).attitude, e_f);
        assert_eq!(tr.sample(f64::NAN).attitude, e_f);
        assert_eq!(tr.sample(2.0).attitude, e_a);
        let mid = tr.sample(1.0);
        assert_relative_eq!(
            mid.attitude.to_vector(),
            ((e_f + e_a) * 0.5).to_vector(),
            epsilon = 1e-15
        );
        // The rates point along the path.
        let d = (e_a - e_f).to_vector();
        assert_relative_eq!(mid.rate.to_vector(), d * (15.0 / 16.0), epsilon = 1e-15);
        assert_eq!(mid.rate.roll, 0.0);
        assert_relative_eq!(tr.peak_rates().pitch, 0.7 * 15.0 / 16.0, epsilon = 1e-15);
    }

    #[test]
    fn euler_rates_match_finite_differences() {
        let e_f = Attitude::new(0.0f64, 0.05, 0.0);
        let e_a = Attitude::new(0.09, 0.31, 0.17);
        let tr = AttitudeTrajectory::new(e_f, e_a, Quintic::new(1.5).unwrap()).unwrap();
        let h = 1e-6;
        for i in 1..30 {
            let t = 1.5 * i as f64 / 30.0;
            let fd = (tr.attitude(t + h) - tr.attitude(t - h)) * (0.5 / h);
            assert_relative_eq!(
                fd.to_vector(),
                tr.sample(t).rate.to_vector(),
                epsilon = 1e-8
            );
        }
    }

    #[test]
    fn non_finite_attitudes_are_errors() {
        let q = Quintic::new(1.0f64).unwrap();
        let bad = Attitude::new(f64::NAN, 0.0, 0.0);
        assert!(matches!(
            AttitudeTrajectory::new(bad, Attitude::zero(), q),
            Err(Error::NonFinite { .. })
        ));
        assert!(AttitudeTrajectory::new(Attitude::zero(), bad, q).is_err());
        let big = Attitude::new(f64::MAX, 0.0, 0.0);
        let neg = Attitude::new(-f64::MAX, 0.0, 0.0);
        assert!(AttitudeTrajectory::new(neg, big, q).is_err());
    }

    #[test]
    fn still_axes_have_zero_peak_acceleration_even_for_linear() {
        let tr = AttitudeTrajectory::new(
            Attitude::zero(),
            Attitude::new(0.0f64, 0.2, 0.0),
            Linear::new(1.0).unwrap(),
        )
        .unwrap();
        let a = tr.peak_accelerations();
        assert_eq!(a.yaw, 0.0);
        assert!(a.pitch.is_infinite());
    }
}
