//! A ball of foot positions in a leg's heel frame, and what holds for the joints while the foot
//! stays inside it: the bounds the interval proofs rest on
//! ([model: certified limits](crate::model#certified-limits)).
//!
//! The horizontal distance ρ from the coxa axis and the femur-to-foot distance `d` are both
//! 1-Lipschitz in the foot's position, so over a ball of radius δ they stay within `ρ ± δ`
//! and `d ± δ`. Where those ranges keep clear of the coxa axis and of the edges of the reach,
//! the leg's branch is smooth over the whole ball, `|sin θ3|` is at least its smaller value at
//! the two ends of the `d` range (it is unimodal in `d`), and the closed forms of the joint
//! rates (Eq. 3, `J⁻¹`) and accelerations (its derivative, as in `Leg::accelerations_at`)
//! bound each joint.

use nalgebra::Vector3;

use crate::kinematics::Family;
use crate::robot::LinkLengths;
use crate::scalar::{c, Real};

/// A ball of foot positions (heel frame) whose every point the leg's branch reaches regularly,
/// described by the ranges the joint bounds need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FootBall<T> {
    /// The least and the greatest distance from the coxa axis (m).
    rho: (T, T),
    /// The greatest distance from the femur joint (m).
    d_hi: T,
    /// The least `|sin θ3|` over the ball.
    s3_min: T,
    /// The most the velocity-squared terms of the planar acceleration reach per squared foot
    /// speed over the ball: `max(1/ρ, λ/s3²)` ([`FootBall::acceleration_bounds`]).
    velocity_gain: T,
}

impl<T: Real> FootBall<T> {
    /// The ball of radius `radius` (m) around the heel-frame foot `p` on a branch of `family`,
    /// widened by `64 ε·(|p| + l1 + l2 + l3)` for the rounding of `p` itself; `None` unless
    /// it keeps `ρ` and `|sin θ3|` at least √ε (relative to the leg's length for ρ, the
    /// margins `Leg::rates_at` needs, so every point maps) and `d` strictly inside the reach.
    pub(crate) fn around(
        links: &LinkLengths<T>,
        family: Family,
        p: &Vector3<T>,
        radius: T,
    ) -> Option<Self> {
        let (l1, l2, l3) = (links.coxa, links.femur, links.tibia);
        let eps = T::default_epsilon();
        let knee_tol = eps.sqrt();
        let (reach_lo, reach_hi) = ((l2 - l3).abs(), l2 + l3);
        let delta = radius + c::<T>(64.0) * eps * (p.norm() + l1 + reach_hi);
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        // The signed distance along the leg's plane: behind the coxa axis the femur joint is
        // on the far side.
        let r = match family {
            Family::Ahead => rho,
            Family::Behind => -rho,
        };
        let d = ((r - l1) * (r - l1) + p.z * p.z).sqrt();
        let (d_lo, d_hi) = (d - delta, d + delta);
        if !(rho - delta > knee_tol * (l1 + reach_hi) && d_lo > reach_lo && d_hi < reach_hi) {
            return None;
        }
        let s3 = |e: T| {
            let c3 = (e * e - l2 * l2 - l3 * l3) / (c::<T>(2.0) * l2 * l3);
            (T::one() - c3 * c3).max(T::zero()).sqrt()
        };
        let s3_min = s3(d_lo).min(s3(d_hi));
        (s3_min > knee_tol).then_some(Self {
            rho: (rho - delta, rho + delta),
            d_hi,
            s3_min,
            velocity_gain: (T::one() / (rho - delta))
                .max(planar_gain(l2, l3, s3_min) / (s3_min * s3_min)),
        })
    }

    /// Bounds on `|θ̇1|`, `|θ̇2|`, `|θ̇3|` anywhere in the ball for any foot speed up to
    /// `speed`: `V/ρ`, `V/(l2·|s3|)` and `d·V/(l2·l3·|s3|)`, the norms of `J⁻¹`'s rows, at the
    /// ball's smallest ρ and `|s3|` and largest `d`. Each is attained where those meet, by a
    /// velocity along its row.
    pub(crate) fn rate_bounds(&self, links: &LinkLengths<T>, speed: T) -> [T; 3] {
        let (l2, l3) = (links.femur, links.tibia);
        [
            speed / self.rho.0,
            speed / (l2 * self.s3_min),
            self.d_hi * speed / (l2 * l3 * self.s3_min),
        ]
    }

    /// Bounds on `|θ̈1|`, `|θ̈2|`, `|θ̈3|` anywhere in the ball for foot speeds up to `speed`
    /// and accelerations up to `accel`, given bounds `k` on the joint rates there (those of
    /// [`FootBall::rate_bounds`], or tighter).
    ///
    /// In the leg's cylindrical coordinates (Eq. 1 twice differentiated): the coxa's
    /// `ρ·θ̈1 = a_v − 2·ρ̇·θ̇1`, where `2·|ρ̇|·|ρ·θ̇1| ≤ V²` (the two are orthogonal parts of
    /// the foot's velocity); in the leg's plane, `J₂·(θ̈2, θ̈3) = w`, with
    /// `|w| ≤ A + ρ·θ̇1² + l2·θ̇2² + l3·(θ̇2 + θ̇3)²` (the radial, centripetal and the links'
    /// own velocity-squared terms), and `J₂⁻¹`'s rows have norms `1/(l2·|s3|)` and
    /// `d/(l2·l3·|s3|)`. The velocity terms are bounded twice, taking the smaller: by `k`, and
    /// by the foot's speed split between the tangential part (`V_t²/ρ`) and the planar part
    /// (`V_p²·λ/s3²`, λ the largest eigenvalue of `e23·e23ᵀ/l2 + e2·e2ᵀ/l3` over the ball),
    /// with `V_t² + V_p² ≤ V²`. `|θ̇2 + θ̇3| ≤ V/(l3·|s3|)`: the tibia's direction turns at the
    /// foot's planar velocity along the femur, over `l3·|s3|`.
    pub(crate) fn acceleration_bounds(
        &self,
        links: &LinkLengths<T>,
        k: &[T; 3],
        speed: T,
        accel: T,
    ) -> [T; 3] {
        let (l2, l3) = (links.femur, links.tibia);
        let (rho_lo, rho_hi) = self.rho;
        let s3 = self.s3_min;
        let vv = speed * speed;
        // |θ̇2 + θ̇3|, and |ρ̇| from the joint rates or from the foot's speed.
        let k23 = (k[1] + k[2]).min(speed / (l3 * s3));
        let rho_dot = (l2 * k[1] + l3 * k23).min(speed);
        let coriolis = (c::<T>(2.0) * rho_dot * k[0]).min(vv / rho_lo);
        let velocity =
            (rho_hi * k[0] * k[0] + l2 * k[1] * k[1] + l3 * k23 * k23).min(vv * self.velocity_gain);
        let w = accel + velocity;
        [
            (accel + coriolis) / rho_lo,
            w / (l2 * s3),
            self.d_hi * w / (l2 * l3 * s3),
        ]
    }

    /// Bounds on `|θ⃛1|`, `|θ⃛2|`, `|θ⃛3|` anywhere in the ball for foot speeds up to `speed`,
    /// accelerations up to `accel` and jerks up to `jerk`, given bounds `k` on the joint rates
    /// and `m` on the joint accelerations there (those of [`FootBall::rate_bounds`] and
    /// [`FootBall::acceleration_bounds`], or tighter).
    ///
    /// Eq. 1 three times differentiated, in the leg's cylindrical coordinates. The coxa: from
    /// `ρ·θ̈1 + 2·ρ̇·θ̇1 = a_t` (the acceleration across the leg's plane) and
    /// `ρ̈ = a_r + ρ·θ̇1²`, `ρ·θ⃛1 = j_t − 3·θ̇1·a_r − 3·ρ̇·θ̈1 − 2·ρ·θ̇1³`. The plane: with
    /// `w = l2·u(θ2) + l3·u(θ2 + θ3)` the femur-to-foot vector, `J₂·(θ⃛2, θ⃛3) = w⃛ +
    /// l2·(3·θ̇2·θ̈2·u2 + θ̇2³·u2⊥) + l3·(3·θ̇23·θ̈23·u23 + θ̇23³·u23⊥)`, where
    /// `w⃛ = (±ρ⃛, z⃛)` and `ρ⃛ = j_r + θ̇1·a_t + ρ̇·θ̇1² + 2·ρ·θ̇1·θ̈1`; `J₂⁻¹`'s rows have
    /// norms `1/(l2·|s3|)` and `d/(l2·l3·|s3|)` as for the rates.
    pub(crate) fn jerk_bounds(
        &self,
        links: &LinkLengths<T>,
        k: &[T; 3],
        m: &[T; 3],
        motion: [T; 3],
    ) -> [T; 3] {
        let [speed, accel, jerk] = motion;
        let (l2, l3) = (links.femur, links.tibia);
        let (rho_lo, rho_hi) = self.rho;
        let s3 = self.s3_min;
        let (two, three): (T, T) = (c(2.0), c(3.0));
        let k23 = (k[1] + k[2]).min(speed / (l3 * s3));
        let m23 = m[1] + m[2];
        let rho_dot = (l2 * k[1] + l3 * k23).min(speed);
        let coxa = jerk
            + three * k[0] * accel
            + three * rho_dot * m[0]
            + two * rho_hi * k[0] * k[0] * k[0];
        let w = jerk
            + k[0] * accel
            + rho_dot * k[0] * k[0]
            + two * rho_hi * k[0] * m[0]
            + l2 * k[1] * (three * m[1] + k[1] * k[1])
            + l3 * k23 * (three * m23 + k23 * k23);
        [coxa / rho_lo, w / (l2 * s3), self.d_hi * w / (l2 * l3 * s3)]
    }
}

/// The largest eigenvalue of `e23·e23ᵀ/l2 + e2·e2ᵀ/l3` for unit vectors `e2`, `e23` at an
/// angle whose sine is `s3` (so `cos² = 1 − s3²`): the most `l2·θ̇2² + l3·(θ̇2 + θ̇3)²` reaches
/// per squared planar foot speed, times `s3²`. For `aI + bJ` with rank-one `I`, `J` whose
/// directions meet at cosine `c`: `(a + b)/2 + √(((a − b)/2)² + a·b·c²)`; it grows with `c²`,
/// so the ball's smallest `|s3|` gives its largest value.
fn planar_gain<T: Real>(l2: T, l3: T, s3: T) -> T {
    let two: T = c(2.0);
    let (a, b) = (T::one() / l2, T::one() / l3);
    let cc = (T::one() - s3 * s3).max(T::zero());
    (a + b) / two + (((a - b) / two) * ((a - b) / two) + a * b * cc).sqrt()
}

#[cfg(test)]
mod tests {
    //! The ball's ranges and bounds held against the joints' exact rates and accelerations
    //! (`Leg::rates_at`, `Leg::accelerations_at`) at points of the ball: never below them, for
    //! random legs, balls, velocities and accelerations, and equal to them where the bound is
    //! attained.
    use super::*;
    use crate::kinematics::Branch;
    use crate::planner::certify::tests::uniform;
    use crate::robot::Leg;

    /// A leg pointing along +x with links `l` and every joint free over ±3.1 rad.
    fn leg(l: [f64; 3]) -> Leg<f64> {
        let mut spec = *crate::paper_prototype::<f64>().legs()[1].spec();
        spec.links = LinkLengths {
            coxa: l[0],
            femur: l[1],
            tibia: l[2],
        };
        for lim in [
            &mut spec.limits.coxa,
            &mut spec.limits.femur,
            &mut spec.limits.tibia,
        ] {
            (lim.min, lim.max) = (-3.1, 3.1);
        }
        Leg::new(spec).unwrap()
    }

    /// A uniform draw from the ball of radius `r`.
    fn in_ball(draw: &mut impl FnMut(f64, f64) -> f64, r: f64) -> Vector3<f64> {
        loop {
            let v = Vector3::new(draw(-1.0, 1.0), draw(-1.0, 1.0), draw(-1.0, 1.0));
            if v.norm() <= 1.0 {
                return v * r;
            }
        }
    }

    /// The femur joint of the leg's plane through `p`, on the branch's side of the coxa axis.
    fn femur_joint(leg: &Leg<f64>, family: Family, p: &Vector3<f64>) -> Vector3<f64> {
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let side = match family {
            Family::Ahead => 1.0,
            Family::Behind => -1.0,
        };
        Vector3::new(p.x, p.y, 0.0) * (side * leg.links().coxa / rho)
    }

    /// `|sin θ3|` at femur-to-foot distance `d`.
    fn knee_sine(leg: &Leg<f64>, d: f64) -> f64 {
        let l = leg.links();
        let c3 = (d * d - l.femur * l.femur - l.tibia * l.tibia) / (2.0 * l.femur * l.tibia);
        (1.0 - c3 * c3).max(0.0).sqrt()
    }

    /// A random leg, a random foot on it (a random branch, clear of the edges) and a random
    /// ball around the foot, regular; with the branch. Most draws are regular: a hundred in a
    /// row that are not fail the test.
    fn random_ball(
        draw: &mut impl FnMut(f64, f64) -> f64,
    ) -> (Leg<f64>, Branch<f64>, Vector3<f64>, f64, FootBall<f64>) {
        for _ in 0..100 {
            let leg = leg([draw(0.001, 0.08), draw(0.04, 0.15), draw(0.04, 0.2)]);
            let knee = draw(0.05, 3.05) * if draw(0.0, 1.0) < 0.7 { -1.0 } else { 1.0 };
            let q = Vector3::new(draw(-1.5, 1.5), draw(-2.5, 2.5), knee);
            let p = leg.forward(&q);
            let branch = leg.branch(&q);
            let radius = 10f64.powf(draw(-6.0, -2.0));
            if let Some(ball) = FootBall::around(leg.links(), branch.family(), &p, radius) {
                return (leg, branch, p, radius, ball);
            }
        }
        panic!("no regular ball in a hundred draws");
    }

    /// The ball's ranges hold every point of it (2000 random balls, 50 points each, and the
    /// points that reach each range's ends, where they are attained).
    #[test]
    fn a_balls_ranges_hold_its_points_and_are_attained() {
        let mut draw = uniform(11);
        for case in 0..2000 {
            let (leg, branch, p, radius, ball) = random_ball(&mut draw);
            let family = branch.family();
            let f = femur_joint(&leg, family, &p);
            let rho = |x: &Vector3<f64>| (x.x * x.x + x.y * x.y).sqrt();
            for _ in 0..50 {
                let x = p + in_ball(&mut draw, radius);
                let (r, d) = (rho(&x), (x - femur_joint(&leg, family, &x)).norm());
                assert!(r >= ball.rho.0 && r <= ball.rho.1, "case {case}");
                assert!(d <= ball.d_hi, "case {case}");
                assert!(knee_sine(&leg, d) >= ball.s3_min, "case {case}");
            }
            // The ends: along the radial direction, and along the femur-to-foot line.
            let out = Vector3::new(p.x, p.y, 0.0) / rho(&p);
            let along = (p - f).normalize();
            let tol = 1e-12 * (1.0 + rho(&p));
            assert!(
                (rho(&(p - out * radius)) - ball.rho.0).abs() < tol,
                "case {case}"
            );
            assert!(
                (rho(&(p + out * radius)) - ball.rho.1).abs() < tol,
                "case {case}"
            );
            let d = (p - f).norm();
            assert!((d + radius - ball.d_hi).abs() < tol, "case {case}");
            let ends = knee_sine(&leg, d - radius).min(knee_sine(&leg, d + radius));
            assert!((ends - ball.s3_min).abs() < 1e-9, "case {case}");
            assert!(((p + along * radius - f).norm() - ball.d_hi).abs() < tol);
        }
    }

    /// A ball is regular only clear of the coxa axis (by √ε of the leg's length), inside the
    /// reach on both sides and with the knee's sine above √ε; the reach is measured from the
    /// femur joint on the branch's side of the axis.
    #[test]
    fn a_ball_is_regular_only_clear_of_the_axis_and_of_the_edges_of_the_reach() {
        let leg = leg([0.05, 0.1, 0.12]);
        let l = *leg.links();
        let (lo, hi) = ((l.femur - l.tibia).abs(), l.femur + l.tibia);
        let tol = f64::EPSILON.sqrt() * (l.coxa + hi);
        let r = 1e-6;
        let regular = |p: Vector3<f64>, family| FootBall::around(&l, family, &p, r).is_some();
        // The coxa axis: a foot at height −0.15, its ball within half or 1.5 of the margin.
        for (gap, ok) in [(0.5, false), (1.5, true)] {
            let p = Vector3::new(r + gap * tol, 0.0, -0.15);
            assert_eq!(regular(p, Family::Ahead), ok, "{gap}");
        }
        // The reach: a foot along a line from the femur joint, its ball 1e-9 m short of each
        // edge or past it.
        let u = Vector3::new(0.6, 0.0, -0.8);
        let at = |d: f64| Vector3::new(l.coxa, 0.0, 0.0) + u * d;
        for (d, ok) in [
            (hi - r - 1e-9, true),
            (hi - r + 1e-9, false),
            (lo + r + 1e-9, true),
            (lo + r - 1e-9, false),
        ] {
            assert_eq!(regular(at(d), Family::Ahead), ok, "{d}");
        }
        // Behind the axis, the same foot is farther from the femur joint on the far side.
        let p = Vector3::new(-0.1, 0.0, -0.17);
        assert!(regular(p, Family::Ahead));
        assert!(!regular(p, Family::Behind));
        let p = Vector3::new(0.06, 0.0, -0.005);
        assert!(regular(p, Family::Behind));
        assert!(!regular(p, Family::Ahead));
        // Equal links folded all but shut: the femur-to-foot distance is inside the reach,
        // which starts at zero, but the knee's sine is below √ε at 1e-13 m and above it at 1e-6.
        let folded = leg_links_equal();
        for (d, ok) in [(1e-13, false), (1e-6, true)] {
            let p = Vector3::new(folded.coxa, 0.0, 0.0) + u * d;
            assert_eq!(
                FootBall::around(&folded, Family::Ahead, &p, 0.0).is_some(),
                ok
            );
        }
    }

    fn leg_links_equal() -> LinkLengths<f64> {
        LinkLengths {
            coxa: 0.05,
            femur: 0.1,
            tibia: 0.1,
        }
    }

    /// The rate bounds are never below the joint rates at any point of the ball for any
    /// velocity up to the speed (2000 random balls, 50 points and velocities each).
    #[test]
    fn rate_bounds_hold_over_the_ball() {
        let mut draw = uniform(12);
        for case in 0..2000 {
            let (leg, branch, p, radius, ball) = random_ball(&mut draw);
            let speed = draw(0.01, 1.0);
            let k = ball.rate_bounds(leg.links(), speed);
            for _ in 0..50 {
                let x = p + in_ball(&mut draw, radius);
                let sol = leg.solve_on(&x, &branch).unwrap();
                let v = in_ball(&mut draw, speed);
                let rates = leg.rates_at(&sol, &v).unwrap();
                for j in 0..3 {
                    assert!(rates[j].abs() <= k[j] * (1.0 + 1e-12), "case {case}");
                }
            }
        }
    }

    /// A ball of radius 1e-4 around the foot of a leg at (0.3, −0.4, −0.5) rad (the knee near
    /// straight, where `|sin θ3|` falls with `d`), and where its bounds are attained: its point
    /// nearest the coxa axis with the unit direction across the leg's plane there, and its
    /// point farthest from the femur joint with `J⁻¹` there.
    struct Attaining {
        leg: Leg<f64>,
        branch: Branch<f64>,
        ball: FootBall<f64>,
        near: Vector3<f64>,
        across: Vector3<f64>,
        far: Vector3<f64>,
        inverse: nalgebra::Matrix3<f64>,
    }

    fn attaining() -> Attaining {
        let leg = leg([0.05, 0.1, 0.12]);
        let q = Vector3::new(0.3, -0.4, -0.5);
        let (p, branch) = (leg.forward(&q), leg.branch(&q));
        let ball = FootBall::around(leg.links(), branch.family(), &p, 1e-4).unwrap();
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let near = Vector3::new(p.x, p.y, 0.0) * (ball.rho.0 / rho) + Vector3::z() * p.z;
        let f = femur_joint(&leg, branch.family(), &p);
        let far = f + (p - f) * (ball.d_hi / (p - f).norm());
        let inverse = leg.jacobian(&leg.solve_on(&far, &branch).unwrap().joints);
        Attaining {
            across: Vector3::new(-p.y, p.x, 0.0) / rho,
            inverse: inverse.try_inverse().unwrap(),
            leg,
            branch,
            ball,
            near,
            far,
        }
    }

    impl Attaining {
        /// Asserts that `bounds` are attained by `joint(x, u)`, the joints' rates or
        /// accelerations at `x` for a foot velocity or acceleration `u` of size `size`: the
        /// coxa's at the nearest point with `u` across the plane, the femur's and the knee's at
        /// the farthest point with `u` along their rows of `J⁻¹`.
        fn assert_attained(
            &self,
            bounds: [f64; 3],
            size: f64,
            joint: impl Fn(&Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
        ) {
            self.assert_attained_within(bounds, size, 1e-9, joint);
        }

        /// [`Attaining::assert_attained`] to a relative `tol`.
        fn assert_attained_within(
            &self,
            bounds: [f64; 3],
            size: f64,
            tol: f64,
            joint: impl Fn(&Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
        ) {
            let coxa = joint(&self.near, &(self.across * size)).x.abs();
            assert!(
                (coxa - bounds[0]).abs() < tol * bounds[0],
                "{coxa} {bounds:?}"
            );
            for j in [1, 2] {
                let row = self.inverse.row(j).transpose();
                let got = joint(&self.far, &(row * (size / row.norm())))[j].abs();
                assert!(
                    (got - bounds[j]).abs() < tol * bounds[j],
                    "{j}: {got} {bounds:?}"
                );
            }
        }
    }

    /// Each rate bound is attained: the coxa's at the ball's point nearest the axis with the
    /// velocity across the leg's plane, the femur's and the knee's at its point farthest from
    /// the femur joint with the velocity along their row of `J⁻¹`.
    #[test]
    fn rate_bounds_are_attained() {
        let at = attaining();
        let k = at.ball.rate_bounds(at.leg.links(), 0.3);
        at.assert_attained(k, 0.3, |x, v| {
            let sol = at.leg.solve_on(x, &at.branch).unwrap();
            at.leg.rates_at(&sol, v).unwrap()
        });
    }

    /// The acceleration bounds are never below the joint accelerations at any point of the
    /// ball, for any velocity up to the speed and acceleration up to its bound (2000 random
    /// balls, 50 points, velocities and accelerations each): with the ball's own rate bounds,
    /// and with each point's own rates as the bounds, as the proof's feedback makes them.
    #[test]
    fn acceleration_bounds_hold_over_the_ball() {
        let mut draw = uniform(13);
        for case in 0..2000 {
            let (leg, branch, p, radius, ball) = random_ball(&mut draw);
            let (speed, accel) = (draw(0.01, 1.0), draw(0.0, 10.0));
            let links = leg.links();
            let m = ball.acceleration_bounds(links, &ball.rate_bounds(links, speed), speed, accel);
            for _ in 0..50 {
                let x = p + in_ball(&mut draw, radius);
                let sol = leg.solve_on(&x, &branch).unwrap();
                let v = in_ball(&mut draw, speed);
                let a = in_ball(&mut draw, accel);
                let rates = leg.rates_at(&sol, &v).unwrap();
                let acc = leg.accelerations_at(&sol, &rates, &a).unwrap();
                let own = ball.acceleration_bounds(links, &rates.abs().into(), speed, accel);
                for j in 0..3 {
                    let tol = 1e-9 * (1.0 + m[j]);
                    assert!(acc[j].abs() <= m[j] + tol, "case {case}: {j}");
                    assert!(acc[j].abs() <= own[j] + tol, "case {case}: {j}, own rates");
                }
            }
        }
    }

    /// The acceleration bounds are attained by the foot's acceleration alone (at rest): the
    /// coxa's at the point nearest the axis, across the leg's plane; the femur's and the
    /// knee's at the point farthest from the femur joint, along their rows of `J⁻¹`.
    #[test]
    fn acceleration_bounds_are_attained_at_rest() {
        let at = attaining();
        let m = at
            .ball
            .acceleration_bounds(at.leg.links(), &[0.0; 3], 0.0, 2.0);
        at.assert_attained(m, 2.0, |x, a| {
            let sol = at.leg.solve_on(x, &at.branch).unwrap();
            at.leg.accelerations_at(&sol, &Vector3::zeros(), a).unwrap()
        });
    }

    /// The joints' jerk at `x` on `branch` for a foot moving with velocity `v`, acceleration
    /// `a` and jerk `j` there: the accelerations (`Leg::accelerations_at`, exact) along the
    /// cubic foot path `x + v·t + a·t²/2 + j·t³/6` differenced centrally over a time short
    /// against the ball's own scale (the foot moves 1e-5 of its smallest length `g`).
    fn joint_jerk(
        leg: &Leg<f64>,
        branch: &Branch<f64>,
        g: f64,
        [x, v, a, j]: [Vector3<f64>; 4],
    ) -> Vector3<f64> {
        let move_by = 1e-5 * g;
        let dt = [
            move_by / v.norm(),
            (2.0 * move_by / a.norm()).sqrt(),
            (6.0 * move_by / j.norm()).cbrt(),
        ]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
        let acc = |t: f64| {
            let p = x + v * t + a * (t * t / 2.0) + j * (t * t * t / 6.0);
            let sol = leg.solve_on(&p, branch).unwrap();
            let rates = leg
                .rates_at(&sol, &(v + a * t + j * (t * t / 2.0)))
                .unwrap();
            leg.accelerations_at(&sol, &rates, &(a + j * t)).unwrap()
        };
        (acc(dt) - acc(-dt)) / (2.0 * dt)
    }

    /// The jerk bounds are never below the joints' jerk at any point of the ball, for any
    /// velocity, acceleration and jerk of the foot up to their bounds (1000 random balls, 20
    /// points each): with the ball's own rate and acceleration bounds, and with each point's
    /// own rates and accelerations as the bounds, as the proof's feedback makes them.
    #[test]
    fn jerk_bounds_hold_over_the_ball() {
        let mut draw = uniform(15);
        for case in 0..1000 {
            let (leg, branch, p, radius, ball) = random_ball(&mut draw);
            let motion = [draw(0.01, 1.0), draw(0.0, 10.0), draw(0.0, 100.0)];
            let links = leg.links();
            let k = ball.rate_bounds(links, motion[0]);
            let m = ball.acceleration_bounds(links, &k, motion[0], motion[1]);
            let bounds = ball.jerk_bounds(links, &k, &m, motion);
            let g = ball.rho.0.min(links.femur.min(links.tibia) * ball.s3_min);
            for _ in 0..20 {
                let x = p + in_ball(&mut draw, radius);
                let sol = leg.solve_on(&x, &branch).unwrap();
                let [v, a, j] = motion.map(|size| in_ball(&mut draw, size));
                let rates = leg.rates_at(&sol, &v).unwrap();
                let acc = leg.accelerations_at(&sol, &rates, &a).unwrap();
                let own = ball.jerk_bounds(links, &rates.abs().into(), &acc.abs().into(), motion);
                let jerk = joint_jerk(&leg, &branch, g, [x, v, a, j]);
                for i in 0..3 {
                    let tol = 1e-6 * bounds[i];
                    assert!(jerk[i].abs() <= bounds[i] + tol, "case {case}: {i}");
                    assert!(
                        jerk[i].abs() <= own[i] + 1e-6 * own[i] + 1e-9,
                        "case {case}: {i}, own: {jerk} {own:?}"
                    );
                }
            }
        }
    }

    /// The jerk bounds are attained by the foot's jerk alone (at rest, neither moving nor
    /// accelerating): the coxa's at the point nearest the axis, across the leg's plane; the
    /// femur's and the knee's at the point farthest from the femur joint, along their rows of
    /// `J⁻¹`.
    #[test]
    fn jerk_bounds_are_attained_at_rest() {
        let at = attaining();
        let links = at.leg.links();
        let j = at
            .ball
            .jerk_bounds(links, &[0.0; 3], &[0.0; 3], [0.0, 0.0, 5.0]);
        let g = at
            .ball
            .rho
            .0
            .min(links.femur.min(links.tibia) * at.ball.s3_min);
        at.assert_attained_within(j, 5.0, 1e-7, |x, u| {
            let zero = Vector3::zeros();
            joint_jerk(&at.leg, &at.branch, g, [*x, zero, zero, *u])
        });
    }

    /// The coxa's velocity-cubed term is attained by a foot moving straight across the leg's
    /// plane at the ball's point nearest the axis, neither accelerating nor jerking: there
    /// `ρ̇ = 0` and `θ̈1 = 0`, so `ρ·θ⃛1 = −2·ρ·θ̇1³` alone, with each joint's own rates and
    /// accelerations as the bounds.
    #[test]
    fn the_coxas_velocity_cubed_term_is_attained() {
        let at = attaining();
        let links = at.leg.links();
        let speed = 0.3;
        let v = at.across * speed;
        let sol = at.leg.solve_on(&at.near, &at.branch).unwrap();
        let rates = at.leg.rates_at(&sol, &v).unwrap();
        let zero = Vector3::zeros();
        let acc = at.leg.accelerations_at(&sol, &rates, &zero).unwrap();
        let bounds = at.ball.jerk_bounds(
            links,
            &rates.abs().into(),
            &acc.abs().into(),
            [speed, 0.0, 0.0],
        );
        let g = at
            .ball
            .rho
            .0
            .min(links.femur.min(links.tibia) * at.ball.s3_min);
        let jerk = joint_jerk(&at.leg, &at.branch, g, [at.near, v, zero, zero]);
        assert!(jerk.x.abs() <= bounds[0], "{jerk} {bounds:?}");
        assert!(
            bounds[0] <= jerk.x.abs() * (1.0 + 2e-3),
            "{jerk} {bounds:?}"
        );
    }

    /// The velocity terms are attained where the foot moves fast across the leg's plane close
    /// to the coxa axis, with no acceleration of its own: the Coriolis term of the coxa (the
    /// velocity half along the radius, half across, the acceleration across against it), and
    /// the centripetal term `V²/ρ` that the femur feels fully where the tibia is horizontal
    /// and the knee where the foot is level with the femur joint (both with the knee at a right
    /// angle, so the planar terms, which the foot's speed split bounds, are smaller).
    #[test]
    fn the_velocity_terms_are_attained_near_the_coxa_axis() {
        let (speed, radius) = (0.2, 1e-9);
        let half_pi = core::f64::consts::FRAC_PI_2;
        // Femur straight down, tibia horizontal pointing back at the coxa axis: the foot is
        // 5 mm from it. Then links of equal length, femur 45° below the horizontal backwards
        // and the knee at a right angle: the foot level with the femur joint, 6.9 mm out.
        for (l, q, joint) in [
            ([0.06, 0.1, 0.055], [0.0, -half_pi, -half_pi], 1),
            (
                [0.12, 0.08, 0.08],
                [0.0, -0.75 * core::f64::consts::PI, -half_pi],
                2,
            ),
        ] {
            let leg = leg(l);
            let q = Vector3::from(q);
            let (p, branch) = (leg.forward(&q), leg.branch(&q));
            let rho = (p.x * p.x + p.y * p.y).sqrt();
            assert!(rho > 0.004 && rho < 0.008, "{rho}");
            let links = leg.links();
            let ball = FootBall::around(links, branch.family(), &p, radius).unwrap();
            let k = ball.rate_bounds(links, speed);
            let m = ball.acceleration_bounds(links, &k, speed, 0.0);
            let sol = leg.solve_on(&p, &branch).unwrap();
            let across = Vector3::new(-p.y, p.x, 0.0) / rho;
            let rates = leg.rates_at(&sol, &(across * speed)).unwrap();
            let acc = leg
                .accelerations_at(&sol, &rates, &Vector3::zeros())
                .unwrap();
            assert!(
                (acc[joint].abs() - m[joint]).abs() < 1e-6 * m[joint],
                "{joint}: {acc} {m:?}"
            );
            // The Coriolis term, with an acceleration against it.
            let out = Vector3::new(p.x, p.y, 0.0) / rho;
            let accel = 3.0;
            let m = ball.acceleration_bounds(links, &k, speed, accel);
            for sign in [1.0, -1.0] {
                let v = (out + across * sign) * (speed / 2f64.sqrt());
                let rates = leg.rates_at(&sol, &v).unwrap();
                let a = across * (-sign * accel);
                let acc = leg.accelerations_at(&sol, &rates, &a).unwrap();
                assert!(
                    (acc.x.abs() - m[0]).abs() < 1e-6 * m[0],
                    "{sign}: {acc} {m:?}"
                );
            }
            // With each joint's own rate as its bound, as the proof's feedback makes them, and
            // the velocity all but along the radius: the Coriolis term's bound from the rates,
            // 2·V·|θ̇1|, below V²/ρ, attained to within the cosine of the small angle.
            let v = (out + across * 1e-3) * speed;
            let rates = leg.rates_at(&sol, &v).unwrap();
            let own = ball.acceleration_bounds(links, &rates.abs().into(), speed, 0.0);
            let acc = leg
                .accelerations_at(&sol, &rates, &Vector3::zeros())
                .unwrap();
            assert!(
                (acc.x.abs() - own[0]).abs() < 1e-5 * own[0],
                "{acc} {own:?}"
            );
            if joint == 1 {
                // The femur vertical and the tibia horizontal, the velocity mostly across: the
                // Coriolis term's bound from the rates (below V²/ρ) takes |ρ̇| ≤ l2·|θ̇2| +
                // l3·(|θ̇2| + |θ̇3|), here 0.042 m/s where |ρ̇| = l2·|θ̇2| = 0.02 m/s (the tibia
                // only translates, so θ̇2 + θ̇3 = 0, which the bounds cannot see): within 40% of
                // the acceleration.
                let v = (out * 0.1 + across * 0.99) * speed;
                let rates = leg.rates_at(&sol, &v).unwrap();
                let own = ball.acceleration_bounds(links, &rates.abs().into(), speed, accel);
                let acc = leg
                    .accelerations_at(&sol, &rates, &(across * -accel))
                    .unwrap();
                assert!(
                    own[0] >= acc.x.abs() && own[0] < 1.4 * acc.x.abs(),
                    "{acc} {own:?}"
                );
            }
        }
    }

    /// The planar gain is the largest eigenvalue it names, found by brute force over the
    /// directions, for link ratios and knee angles across the range (and either sign of the
    /// knee's cosine, which it sees only squared).
    #[test]
    fn the_planar_gain_is_the_largest_eigenvalue() {
        let mut draw = uniform(14);
        for _ in 0..200 {
            let (l2, l3, t3) = (draw(0.02, 0.3), draw(0.02, 0.3), draw(0.01, 3.13));
            let (e2, e23) = ([1.0, 0.0], [t3.cos(), t3.sin()]);
            let best = (0..20_000)
                .map(|k| {
                    let t = core::f64::consts::PI * f64::from(k) / 20_000.0;
                    let v = [t.cos(), t.sin()];
                    let dot = |e: [f64; 2]| e[0] * v[0] + e[1] * v[1];
                    dot(e23).powi(2) / l2 + dot(e2).powi(2) / l3
                })
                .fold(0.0, f64::max);
            let gain = planar_gain(l2, l3, t3.sin());
            assert!(
                gain >= best && gain <= best * (1.0 + 1e-7),
                "{l2} {l3} {t3}: {gain} {best}"
            );
        }
    }
}
