//! The body pose from its stance feet: a least-squares rigid fit (Kabsch) and the matching
//! least-squares twist.

use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};

/// The rigid motion `w ≈ c + R·b` that best maps body-frame points `body` onto world points
/// `world` in the least-squares sense (Kabsch, via nalgebra's SVD of the 3×3 cross-covariance),
/// as `(R, c)`. With equal, isotropic foot springs this is also the pose of least spring energy.
///
/// Returns `None` with fewer than three pairs, unequal lengths, or collinear points.
///
/// # Example
/// ```
/// use hexapose::approx::assert_relative_eq;
/// use hexapose::{sim::rigid_fit, Attitude};
/// use hexapose::nalgebra::Vector3;
/// let r = Attitude::new(0.1, 0.2, -0.3).rotation();
/// let c = Vector3::new(0.01, -0.02, 0.03);
/// let body = [Vector3::new(0.2, 0.3, -0.1), Vector3::new(-0.2, 0.0, -0.12), Vector3::new(0.25, -0.3, -0.09)];
/// let world = body.map(|b| c + r * b);
/// let (fit_r, fit_c) = rigid_fit(&body, &world).unwrap();
/// assert_relative_eq!(fit_r.matrix(), r.matrix(), epsilon = 1e-12);
/// assert_relative_eq!(fit_c, c, epsilon = 1e-12);
/// ```
pub fn rigid_fit(
    body: &[Vector3<f64>],
    world: &[Vector3<f64>],
) -> Option<(Rotation3<f64>, Vector3<f64>)> {
    let n = body.len();
    if n < 3 || world.len() != n {
        return None;
    }
    let k = n as f64;
    let bc = body.iter().fold(Vector3::zeros(), |a, b| a + b) / k;
    let wc = world.iter().fold(Vector3::zeros(), |a, w| a + w) / k;
    let mut h = Matrix3::zeros();
    for (b, w) in body.iter().zip(world) {
        h += (b - bc) * (w - wc).transpose();
    }
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let s = svd.singular_values;
    let (mut hi, mut lo) = (0, 0);
    for i in 1..3 {
        if s[i] > s[hi] {
            hi = i;
        }
        if s[i] < s[lo] {
            lo = i;
        }
    }
    let mid = 3 - hi - lo;
    if hi == lo || s[mid].is_nan() || s[mid] <= 1e-12 * s[hi] {
        return None; // all points on one line (or one point)
    }
    let v = v_t.transpose();
    let mut d = Matrix3::identity();
    if (v * u.transpose()).determinant() < 0.0 {
        d[(lo, lo)] = -1.0;
    }
    let r = v * d * u.transpose();
    let rot = Rotation3::from_matrix_unchecked(r);
    Some((rot, wc - rot * bc))
}

/// The body twist `(ω, ċ)` (world angular velocity, rad/s, and origin velocity, m/s) that best
/// keeps fixed feet fixed, in the least-squares sense: with `r_i = R·b_i` and `u_i = R·ḃ_i`
/// (each foot's position and velocity relative to the body, in world axes), it minimises
/// `Σ |ċ + ω × r_i + u_i|²`.
///
/// Returns `None` with fewer than three feet or collinear feet.
pub fn rigid_twist(
    rotation: &Rotation3<f64>,
    body: &[Vector3<f64>],
    body_velocity: &[Vector3<f64>],
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    if body.len() < 3 || body_velocity.len() != body.len() {
        return None;
    }
    let mut m = Matrix6::zeros();
    let mut rhs = Vector6::zeros();
    for (b, bd) in body.iter().zip(body_velocity) {
        let r = rotation * b;
        let u = rotation * bd;
        // Row block A = [−[r]×, I]: A·(ω, ċ) = ċ + ω × r.
        let rx = -r.cross_matrix();
        let mut a = nalgebra::Matrix3x6::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&rx);
        a.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&Matrix3::identity());
        m += a.transpose() * a;
        rhs += a.transpose() * (-u);
    }
    let x = m.cholesky()?.solve(&rhs);
    if !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    Some((
        x.fixed_rows::<3>(0).into_owned(),
        x.fixed_rows::<3>(3).into_owned(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Attitude;

    #[test]
    fn fit_is_exact_for_rigid_points_and_rejects_lines() {
        let r = Attitude::new(0.4, -0.2, 0.7).rotation();
        let c = Vector3::new(0.1, 0.0, -0.05);
        let body = [
            Vector3::new(0.2, 0.3, -0.1),
            Vector3::new(-0.2, 0.0, -0.12),
            Vector3::new(0.25, -0.3, -0.09),
            Vector3::new(-0.25, -0.3, -0.11),
        ];
        let world: Vec<_> = body.iter().map(|b| c + r * b).collect();
        for n in 3..=4 {
            let (fr, fc) = rigid_fit(&body[..n], &world[..n]).unwrap();
            assert!((fr.matrix() - r.matrix()).norm() < 1e-12);
            assert!((fc - c).norm() < 1e-12);
            assert!(fr.matrix().determinant() > 0.0);
        }
        let line = [Vector3::x(), Vector3::x() * 2.0, Vector3::x() * 3.0];
        assert!(rigid_fit(&line, &line).is_none());
        assert!(rigid_fit(&body[..2], &world[..2]).is_none());
    }

    #[test]
    fn twist_matches_a_rigid_motion() {
        let r = Attitude::new(0.1, 0.2, 0.3).rotation();
        let omega = Vector3::new(0.3, -0.2, 0.5);
        let cd = Vector3::new(0.01, 0.02, -0.03);
        let world = [
            Vector3::new(0.2, 0.3, -0.1),
            Vector3::new(-0.2, 0.0, -0.12),
            Vector3::new(0.25, -0.3, -0.09),
        ];
        let c = Vector3::zeros();
        // Fixed feet: R·ḃ = −ċ − ω × (w − c).
        let body: Vec<_> = world.iter().map(|w| r.inverse() * (w - c)).collect();
        let bd: Vec<_> = world
            .iter()
            .map(|w| r.inverse() * (-cd - omega.cross(&(w - c))))
            .collect();
        let (w, v) = rigid_twist(&r, &body, &bd).unwrap();
        assert!((w - omega).norm() < 1e-12);
        assert!((v - cd).norm() < 1e-12);
    }
}
