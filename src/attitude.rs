//! Body attitude E = [α, β, γ] (yaw, pitch, roll) and its rotation R = Rz(α)·Rx(β)·Ry(γ)
//! (Eq. 5 as the paper states the composition, [model: attitude](crate::model#attitude)), and the world angular velocity from
//! Euler rates ([model: joint rates](crate::model#joint-rates), replacing Eq. 19).

use core::ops::{Add, Mul, Sub};

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::error::{f64_of, Error};
use crate::scalar::{is_finite, Real};

/// A body attitude, or a triple of Euler rates or accelerations in the same order (rad, rad/s,
/// rad/s²).
///
/// The rotation from the body frame B to the world frame W is `R = Rz(yaw)·Rx(pitch)·Ry(roll)`:
/// yaw about z (up), pitch about x (right), roll about y (forward).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Attitude<T> {
    /// α: yaw about z (rad).
    pub yaw: T,
    /// β: pitch about x (rad); positive lifts the front.
    pub pitch: T,
    /// γ: roll about y (rad); positive lowers the right side.
    pub roll: T,
}

/// The largest angle an attitude given to the planner or read from an IMU may have, either way
/// (°): two turns. A turn and a half is a plan; a hundred turns is a unit mistake.
pub const MAX_ATTITUDE_DEG: f64 = 720.0;

impl<T: Real> Attitude<T> {
    /// An attitude from yaw, pitch and roll in radians.
    ///
    /// # Example
    /// ```
    /// let e = hexapose::Attitude::new(0.1, 0.2, 0.3);
    /// assert_eq!(e.pitch, 0.2);
    /// ```
    pub fn new(yaw: T, pitch: T, roll: T) -> Self {
        Attitude { yaw, pitch, roll }
    }

    /// The level attitude (all angles zero).
    pub fn zero() -> Self {
        Attitude::new(T::zero(), T::zero(), T::zero())
    }

    /// An attitude from `[yaw, pitch, roll]` in degrees, the paper's unit.
    ///
    /// # Example
    /// ```
    /// let e = hexapose::Attitude::<f64>::from_degrees([5.0, 18.0, 10.0]);
    /// hexapose::approx::assert_relative_eq!(e.roll, 10f64.to_radians());
    /// ```
    pub fn from_degrees(deg: [f64; 3]) -> Self {
        let d = |x: f64| -> T { nalgebra::convert(x.to_radians()) };
        Attitude::new(d(deg[0]), d(deg[1]), d(deg[2]))
    }

    /// `[yaw, pitch, roll]` in degrees.
    pub fn to_degrees(&self) -> [f64; 3] {
        let d = |x: T| f64_of(x).to_degrees();
        [d(self.yaw), d(self.pitch), d(self.roll)]
    }

    /// The components as a vector `(yaw, pitch, roll)`.
    pub fn to_vector(&self) -> Vector3<T> {
        Vector3::new(self.yaw, self.pitch, self.roll)
    }

    /// The attitude with components `(yaw, pitch, roll)` of a vector.
    pub fn from_vector(v: &Vector3<T>) -> Self {
        Attitude::new(v.x, v.y, v.z)
    }

    /// `true` when all three components are finite.
    pub fn is_finite(&self) -> bool {
        is_finite(self.yaw) && is_finite(self.pitch) && is_finite(self.roll)
    }

    /// `Ok(self)` when finite, [`Error::NonFinite`] naming `what` otherwise.
    pub fn check_finite(self, what: &'static str) -> Result<Self, Error> {
        if self.is_finite() {
            Ok(self)
        } else {
            Err(Error::NonFinite { what, leg: None })
        }
    }

    /// `Ok(self)` when each angle is within [`MAX_ATTITUDE_DEG`] (two turns) of zero,
    /// [`Error::OutOfRange`] naming the angle (`names` = yaw, pitch, roll) in degrees otherwise:
    /// no body's attitude is further, so such a value is in the wrong unit (degrees given as
    /// radians) or garbage.
    pub(crate) fn check_within_two_turns(self, names: [&'static str; 3]) -> Result<Self, Error> {
        let angles = [self.yaw, self.pitch, self.roll];
        for (name, x) in names.into_iter().zip(angles) {
            let deg = f64_of(x).to_degrees();
            if deg.abs() > MAX_ATTITUDE_DEG {
                return Err(Error::OutOfRange {
                    name,
                    value: deg,
                    min: -MAX_ATTITUDE_DEG,
                    max: MAX_ATTITUDE_DEG,
                    unit: "°",
                    hint: "no attitude is more than two turns from zero: angles are in radians \
                           (is it in degrees?)",
                });
            }
        }
        Ok(self)
    }

    /// The rotation matrix `W_R_B = Rz(α)·Rx(β)·Ry(γ)` ([model: attitude](crate::model#attitude)).
    ///
    /// The matrix printed in the paper's Eq. 5 is the Z-Y-X matrix instead, which contradicts the
    /// composition stated on the same line; this is the stated composition.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::{Rotation3, Vector3};
    /// let e = hexapose::Attitude::new(0.3, -0.2, 0.5);
    /// let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3)
    ///     * Rotation3::from_axis_angle(&Vector3::x_axis(), -0.2)
    ///     * Rotation3::from_axis_angle(&Vector3::y_axis(), 0.5);
    /// assert_relative_eq!(e.matrix(), *r.matrix(), epsilon = 1e-15);
    /// ```
    pub fn matrix(&self) -> Matrix3<T> {
        Trig::of(self).matrix()
    }

    /// The rotation as an nalgebra [`Rotation3`].
    pub fn rotation(&self) -> Rotation3<T> {
        Rotation3::from_matrix_unchecked(self.matrix())
    }

    /// The rotation as a unit quaternion.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// let e = hexapose::Attitude::new(0.3, -0.2, 0.5);
    /// let back = hexapose::Attitude::from_quaternion(&e.quaternion());
    /// assert_relative_eq!(back.to_vector(), e.to_vector(), epsilon = 1e-12);
    /// ```
    pub fn quaternion(&self) -> UnitQuaternion<T> {
        UnitQuaternion::from_rotation_matrix(&self.rotation())
    }

    /// The attitude of a rotation matrix, with pitch in [-π/2, π/2]. At pitch ±90° (gimbal
    /// lock) yaw and roll are not separable; roll is then set to zero.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// let e = hexapose::Attitude::new(-1.0, 0.4, 2.0);
    /// let back = hexapose::Attitude::from_rotation(&e.rotation());
    /// assert_relative_eq!(back.to_vector(), e.to_vector(), epsilon = 1e-12);
    /// ```
    pub fn from_rotation(r: &Rotation3<T>) -> Self {
        let m = r.matrix();
        let sb = m[(2, 1)].clamp(-T::one(), T::one());
        let pitch = sb.asin();
        let cb2 = m[(2, 0)] * m[(2, 0)] + m[(2, 2)] * m[(2, 2)];
        if cb2 > T::default_epsilon() * T::default_epsilon() {
            Attitude::new(
                (-m[(0, 1)]).atan2(m[(1, 1)]),
                pitch,
                (-m[(2, 0)]).atan2(m[(2, 2)]),
            )
        } else {
            // Gimbal lock: R = Rz(α ± γ)·Rx(±π/2); put it all in yaw.
            Attitude::new(m[(1, 0)].atan2(m[(0, 0)]), pitch, T::zero())
        }
    }

    /// The attitude of a unit quaternion (see [`Attitude::from_rotation`]).
    pub fn from_quaternion(q: &UnitQuaternion<T>) -> Self {
        Attitude::from_rotation(&q.to_rotation_matrix())
    }

    /// The world-frame angular velocity ω of the body for Euler rates `rates` at this attitude
    /// ([model: joint rates](crate::model#joint-rates)): `ω = α̇·ẑ + β̇·Rz(α)·x̂ + γ̇·Rz(α)·Rx(β)·ŷ`.
    ///
    /// The paper's Eq. 19 puts the Euler rates straight into the skew matrix, which is only right
    /// at zero attitude.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::Attitude;
    /// let e = Attitude::new(0.3, -0.2, 0.5);
    /// let rates = Attitude::new(0.1, 0.2, -0.3);
    /// // Ṙ·Rᵀ = [ω]×, checked by a central difference.
    /// let h = 1e-6;
    /// let plus = Attitude::from_vector(&(e.to_vector() + rates.to_vector() * h)).matrix();
    /// let minus = Attitude::from_vector(&(e.to_vector() - rates.to_vector() * h)).matrix();
    /// let w = (plus - minus) / (2.0 * h) * e.matrix().transpose();
    /// let omega = e.angular_velocity(&rates);
    /// assert_relative_eq!(omega.x, w[(2, 1)], epsilon = 1e-8);
    /// assert_relative_eq!(omega.y, w[(0, 2)], epsilon = 1e-8);
    /// assert_relative_eq!(omega.z, w[(1, 0)], epsilon = 1e-8);
    /// ```
    pub fn angular_velocity(&self, rates: &Attitude<T>) -> Vector3<T> {
        self.euler_rate_matrix() * rates.to_vector()
    }

    /// The matrix `E(α, β)` with `ω = E·(α̇, β̇, γ̇)`.
    pub fn euler_rate_matrix(&self) -> Matrix3<T> {
        Trig::of(self).euler_rate_matrix()
    }

    /// The world-frame angular acceleration ω̇ for Euler rates and accelerations at this attitude:
    /// the time derivative of [`Attitude::angular_velocity`].
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::Attitude;
    /// let (e, rates, acc) = (Attitude::new(0.3, -0.2, 0.5), Attitude::new(0.1, 0.2, -0.3), Attitude::new(1.0, -2.0, 0.5));
    /// let h = 1e-6;
    /// let at = |t: f64| {
    ///     let p = Attitude::from_vector(&(e.to_vector() + rates.to_vector() * t + acc.to_vector() * (t * t / 2.0)));
    ///     let v = Attitude::from_vector(&(rates.to_vector() + acc.to_vector() * t));
    ///     p.angular_velocity(&v)
    /// };
    /// let fd = (at(h) - at(-h)) / (2.0 * h);
    /// assert_relative_eq!(e.angular_acceleration(&rates, &acc), fd, epsilon = 1e-7);
    /// ```
    pub fn angular_acceleration(
        &self,
        rates: &Attitude<T>,
        accelerations: &Attitude<T>,
    ) -> Vector3<T> {
        Trig::of(self).angular_acceleration(rates, accelerations)
    }

    /// The rotation matrix, the angular velocity and the angular acceleration together, with
    /// each sine and cosine evaluated once: what a sampler needs at every instant.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::Attitude;
    /// let (e, r, a) = (Attitude::new(0.3, -0.2, 0.5), Attitude::new(0.1, 0.2, -0.3), Attitude::new(1.0, -2.0, 0.5));
    /// let (m, w, wd) = e.motion(&r, &a);
    /// assert_relative_eq!(m, e.matrix());
    /// assert_relative_eq!(w, e.angular_velocity(&r));
    /// assert_relative_eq!(wd, e.angular_acceleration(&r, &a));
    /// ```
    pub fn motion(
        &self,
        rates: &Attitude<T>,
        accelerations: &Attitude<T>,
    ) -> (Matrix3<T>, Vector3<T>, Vector3<T>) {
        let t = Trig::of(self);
        (
            t.matrix(),
            t.euler_rate_matrix() * rates.to_vector(),
            t.angular_acceleration(rates, accelerations),
        )
    }
}

/// The sines and cosines of an attitude, computed once and shared by every matrix built from it.
#[derive(Clone, Copy, Debug)]
struct Trig<T> {
    sa: T,
    ca: T,
    sb: T,
    cb: T,
    sg: T,
    cg: T,
}

impl<T: Real> Trig<T> {
    #[inline(always)]
    fn of(e: &Attitude<T>) -> Self {
        let (sa, ca) = e.yaw.sin_cos();
        let (sb, cb) = e.pitch.sin_cos();
        let (sg, cg) = e.roll.sin_cos();
        Trig {
            sa,
            ca,
            sb,
            cb,
            sg,
            cg,
        }
    }

    #[inline(always)]
    fn matrix(&self) -> Matrix3<T> {
        let Trig {
            sa,
            ca,
            sb,
            cb,
            sg,
            cg,
        } = *self;
        Matrix3::new(
            ca * cg - sa * sb * sg,
            -sa * cb,
            ca * sg + sa * sb * cg,
            sa * cg + ca * sb * sg,
            ca * cb,
            sa * sg - ca * sb * cg,
            -cb * sg,
            sb,
            cb * cg,
        )
    }

    #[inline(always)]
    fn euler_rate_matrix(&self) -> Matrix3<T> {
        let Trig { sa, ca, sb, cb, .. } = *self;
        Matrix3::new(
            T::zero(),
            ca,
            -sa * cb,
            T::zero(),
            sa,
            ca * cb,
            T::one(),
            T::zero(),
            sb,
        )
    }

    #[inline(always)]
    fn angular_acceleration(&self, rates: &Attitude<T>, accelerations: &Attitude<T>) -> Vector3<T> {
        let Trig { sa, ca, sb, cb, .. } = *self;
        let (ad, bd, gd) = (rates.yaw, rates.pitch, rates.roll);
        // d/dt of E(α, β): columns 2 and 3 change with α and β.
        let col2_dot = Vector3::new(-sa, ca, T::zero()) * ad;
        let col3_dot = Vector3::new(-ca * cb, -sa * cb, T::zero()) * ad
            + Vector3::new(sa * sb, -ca * sb, cb) * bd;
        self.euler_rate_matrix() * accelerations.to_vector() + col2_dot * bd + col3_dot * gd
    }
}

impl<T: Real> Default for Attitude<T> {
    /// Level: all angles zero.
    fn default() -> Self {
        Attitude::zero()
    }
}

impl<T: Real> Add for Attitude<T> {
    type Output = Attitude<T>;
    fn add(self, o: Self) -> Self {
        Attitude::new(self.yaw + o.yaw, self.pitch + o.pitch, self.roll + o.roll)
    }
}

impl<T: Real> Sub for Attitude<T> {
    type Output = Attitude<T>;
    fn sub(self, o: Self) -> Self {
        Attitude::new(self.yaw - o.yaw, self.pitch - o.pitch, self.roll - o.roll)
    }
}

impl<T: Real> Mul<T> for Attitude<T> {
    type Output = Attitude<T>;
    fn mul(self, k: T) -> Self {
        Attitude::new(self.yaw * k, self.pitch * k, self.roll * k)
    }
}

impl<T: Real> From<Attitude<T>> for Rotation3<T> {
    fn from(e: Attitude<T>) -> Self {
        e.rotation()
    }
}

impl<T: Real> From<Attitude<T>> for UnitQuaternion<T> {
    fn from(e: Attitude<T>) -> Self {
        e.quaternion()
    }
}

impl<T: Real> From<Rotation3<T>> for Attitude<T> {
    fn from(r: Rotation3<T>) -> Self {
        Attitude::from_rotation(&r)
    }
}

impl<T: Real> From<UnitQuaternion<T>> for Attitude<T> {
    fn from(q: UnitQuaternion<T>) -> Self {
        Attitude::from_quaternion(&q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Every attitude with |pitch| < 90° comes back from its rotation (also through `From`),
    /// large rolls and pitches within a thousandth of a degree of the lock included; at the lock
    /// the rotation itself comes back, with the whole turn about z in the yaw.
    #[test]
    fn every_attitude_comes_back_from_its_rotation() {
        for yaw in [-170.0, -30.0, 0.0, 45.0, 179.0] {
            for pitch in [-89.999, -60.0, -5.0, 0.0, 20.0, 75.0, 89.999] {
                for roll in [-179.0, -150.0, -60.0, 0.0, 10.0, 90.0, 160.0] {
                    let e = Attitude::<f64>::from_degrees([yaw, pitch, roll]);
                    let back = Attitude::from_rotation(&e.rotation());
                    // Near the lock yaw and roll are ill-conditioned: compare the rotations too.
                    let tol = if pitch.abs() > 89.0 { 1e-6 } else { 1e-12 };
                    assert_relative_eq!(back.to_vector(), e.to_vector(), epsilon = tol);
                    assert_eq!(Attitude::from(e.rotation()), back);
                    assert_relative_eq!(back.rotation(), e.rotation(), epsilon = 1e-12);
                }
            }
        }
        for pitch in [-90.0, 90.0] {
            let e = Attitude::<f64>::from_degrees([30.0, pitch, 20.0]);
            let back = Attitude::from_rotation(&e.rotation());
            assert_eq!(back.roll, 0.0);
            assert_relative_eq!(back.pitch, e.pitch, epsilon = 1e-12);
            assert_relative_eq!(back.rotation(), e.rotation(), epsilon = 1e-12);
        }
    }

    #[test]
    fn printed_eq5_matrix_is_zyx_not_the_stated_composition() {
        // docs/model.md#attitude: the printed matrix has -sβ at (3,1), the Z-Y-X form; ours has sβ at (3,2).
        let e = Attitude::new(0.0, 0.3, 0.0);
        let m = e.matrix();
        assert_relative_eq!(m[(2, 1)], 0.3f64.sin());
        assert_relative_eq!(m[(2, 0)], 0.0);
    }

    #[test]
    fn pitch_about_x_raises_the_front() {
        let e = Attitude::new(0.0, 0.2, 0.0);
        let front = e.matrix() * Vector3::new(0.0, 1.0, 0.0);
        assert!(front.z > 0.0);
        let e = Attitude::new(0.0, 0.0, 0.2);
        let right = e.matrix() * Vector3::new(1.0, 0.0, 0.0);
        assert!(right.z < 0.0);
    }

    /// The angular acceleration (the inertial term of the pressure centre) is the time
    /// derivative of the angular velocity along a path with those rates and accelerations,
    /// checked by a central difference at several attitudes, each Euler rate and acceleration
    /// non-zero so that every term counts.
    #[test]
    fn angular_acceleration_is_the_derivative_of_angular_velocity() {
        let cases = [
            ([0.3, -0.2, 0.5], [0.1, 0.2, -0.3], [1.0, -2.0, 0.5]),
            ([-1.1, 0.7, -0.4], [-0.6, 0.35, 0.8], [-0.3, 0.9, -1.4]),
            ([2.5, -1.0, 1.2], [0.9, -0.7, 0.45], [0.6, 0.2, 1.1]),
        ];
        for (e, r, a) in cases {
            let (e, r, a) = (
                Vector3::from(e),
                Vector3::<f64>::from(r),
                Vector3::<f64>::from(a),
            );
            let omega = |t: f64| {
                let p = Attitude::from_vector(&(e + r * t + a * (t * t / 2.0)));
                p.angular_velocity(&Attitude::from_vector(&(r + a * t)))
            };
            let h = 1e-5;
            let fd = (omega(h) - omega(-h)) / (2.0 * h);
            let at = Attitude::from_vector(&e);
            let (rates, acc) = (Attitude::from_vector(&r), Attitude::from_vector(&a));
            assert_relative_eq!(at.angular_acceleration(&rates, &acc), fd, epsilon = 1e-8);
            assert_relative_eq!(at.motion(&rates, &acc).2, fd, epsilon = 1e-8);
        }
    }

    #[test]
    fn gimbal_lock_is_handled() {
        let e = Attitude::new(0.4, core::f64::consts::FRAC_PI_2, 0.0);
        let back = Attitude::from_rotation(&e.rotation());
        assert_relative_eq!(back.matrix(), e.matrix(), epsilon = 1e-12);
    }
}
