//! Algebraic laws of the leg kinematics and the fixed-feet mapping, by proptest over the whole
//! joint-limit box (docs/model.md#one-leg and #joint-rates).

use approx::assert_relative_eq;
use hexapose::{
    corner_hexapod, paper_prototype, quadruped, Attitude, BodyPose, BodyRates, Error, Leg,
    LegMotion, Robot, Stance,
};
use nalgebra::Vector3;
use proptest::prelude::*;

/// A joint vector uniform in a leg's limit box.
fn in_box(leg: &Leg<f64>) -> impl Strategy<Value = Vector3<f64>> {
    let l = *leg.limits();
    (
        l.coxa.min..=l.coxa.max,
        l.femur.min..=l.femur.max,
        l.tibia.min..=l.tibia.max,
    )
        .prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn robots() -> [Robot<f64, 6>; 2] {
    [paper_prototype(), corner_hexapod()]
}

/// The IK error bound near a straight knee: acos loses digits as 1/sin θ3.
fn ik_tolerance(q: &Vector3<f64>, base: f64) -> f64 {
    let s3 = q.z.sin().abs();
    if s3 < 1e-3 {
        (f64::EPSILON.sqrt() * 4.0 / s3.max(1e-12))
            .max(base)
            .min(1e-3)
    } else {
        base
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(2048)
    ))]

    #[test]
    fn ik_inverts_fk_over_the_whole_box(
        (which, leg_i, q) in (0usize..2, 0usize..6)
            .prop_flat_map(|(w, i)| (Just(w), Just(i), in_box(&robots()[w].legs()[i])))
    ) {
        let robot = &robots()[which];
        let leg = &robot.legs()[leg_i];
        let p = leg.forward(&q);
        let back = leg.inverse(&p).map_err(|e| TestCaseError::fail(format!("{q:?}: {e}")))?;
        let tol = ik_tolerance(&q, 1e-9);
        for k in 0..3 {
            prop_assert!((back[k] - q[k]).abs() <= tol, "joint {k}: {back:?} vs {q:?}");
        }
        // And FK of the answer lands on the target.
        let again = leg.forward(&back);
        prop_assert!((again - p).norm() <= 1e-12, "{again:?} vs {p:?}");
    }

    #[test]
    fn jacobian_equals_central_differences(leg_i in 0usize..6, a in -0.5f64..0.5, b in -1.5f64..1.5, c in -2.6f64..-0.05) {
        for robot in robots() {
            let leg = &robot.legs()[leg_i];
            let q = Vector3::new(a, b, c);
            let j = leg.jacobian(&q);
            let h = 1e-6;
            for k in 0..3 {
                let mut dq = Vector3::zeros();
                dq[k] = h;
                let fd = (leg.forward(&(q + dq)) - leg.forward(&(q - dq))) / (2.0 * h);
                prop_assert!((j.column(k) - fd).norm() < 1e-8, "column {k}");
            }
        }
    }

    #[test]
    fn joint_rates_invert_the_jacobian(a in -0.5f64..0.5, b in -1.5f64..1.5, c in -2.6f64..-0.05,
                                        v in proptest::array::uniform3(-1.0f64..1.0)) {
        let robot = paper_prototype::<f64>();
        let leg = &robot.legs()[3];
        let q = Vector3::new(a, b, c);
        let v = Vector3::from(v);
        match leg.joint_rates(&q, &v) {
            Ok(qd) => prop_assert!((leg.jacobian(&q) * qd - v).norm() < 1e-9 * (1.0 + qd.norm())),
            Err(Error::Singular { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected {e}"),
        }
    }

    #[test]
    fn mapped_rates_equal_finite_differences(
        e0 in proptest::array::uniform3(-0.15f64..0.15),
        de in proptest::array::uniform3(-0.5f64..0.5),
        c0 in proptest::array::uniform3(-0.01f64..0.01),
        dc in proptest::array::uniform3(-0.05f64..0.05),
    ) {
        let robot = paper_prototype::<f64>();
        let q = Vector3::new(0.0, 0.3, -1.7);
        let stance = Stance::measure(&robot, &[q; 6], [true; 6], &BodyPose::default()).expect("finite");
        let pose = |t: f64| BodyPose {
            position: Vector3::from(c0) + Vector3::from(dc) * t,
            attitude: Attitude::from_vector(&(Vector3::from(e0) + Vector3::from(de) * t)),
        };
        let rates = BodyRates { velocity: Vector3::from(dc), attitude_rates: Attitude::from_vector(&Vector3::from(de)) };
        let mut out = [LegMotion::default(); 6];
        if robot.map_pose(&stance, &pose(0.0), &rates, &mut out).is_err() {
            return Ok(()); // this random pose is out of the workspace
        }
        let h = 1e-6;
        let (Ok(plus), Ok(minus)) = (robot.joints_at(&stance, &pose(h)), robot.joints_at(&stance, &pose(-h))) else {
            return Ok(());
        };
        for i in 0..6 {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            prop_assert!((out[i].rates - fd).norm() < 1e-6, "leg {}: {:?} vs {:?}", i + 1, out[i].rates, fd);
        }
    }
}

/// FK∘IK is the identity wherever the IK succeeds, and the IK refuses only what is out of reach
/// or out of the limits. Three feet in four come from the forward kinematics of angles inside the
/// limits, so most cases reach the identity; the rest are anywhere in a box around the leg, so
/// the refusals are exercised too. Seeded, and the count of cases that reached the identity is
/// checked: a generator that stops producing reachable feet fails here. (Measured with this
/// seed: 1555 reached, 493 refused. Uniform points in the box alone reached it 62 times in 2048.)
#[test]
fn fk_of_ik_is_identity_wherever_ik_succeeds() {
    use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};
    use std::cell::Cell;

    const CASES: u32 = 2048;
    let robot = paper_prototype::<f64>();
    let foot = (0usize..6).prop_flat_map(move |i| {
        let leg = robot.legs()[i];
        let reachable = in_box(&leg).prop_map(move |q| leg.forward(&q));
        let anywhere = (-0.3f64..0.3, -0.3f64..0.3, -0.25f64..0.25)
            .prop_map(|(x, y, z)| Vector3::new(x, y, z));
        (Just(i), prop_oneof![3 => reachable, 1 => anywhere])
    });
    let (reached, refused) = (Cell::new(0u32), Cell::new(0u32));
    let mut runner = TestRunner::new_with_rng(
        ProptestConfig::with_cases(CASES),
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    runner
        .run(&foot, |(leg_i, p)| {
            let leg = &robot.legs()[leg_i];
            match leg.inverse(&p) {
                Ok(q) => {
                    prop_assert!((leg.forward(&q) - p).norm() <= 1e-12);
                    prop_assert!(leg.limit_clearance(&q) >= 0.0);
                    reached.set(reached.get() + 1);
                }
                Err(Error::OutOfReach {
                    distance, min, max, ..
                }) => {
                    prop_assert!(distance < min || distance > max);
                    refused.set(refused.get() + 1);
                }
                Err(Error::JointLimit { .. }) => refused.set(refused.get() + 1),
                Err(e) => prop_assert!(false, "unexpected {e}"),
            }
            Ok(())
        })
        .unwrap();
    let (reached, refused) = (reached.get(), refused.get());
    assert_eq!(reached + refused, CASES);
    assert!(
        reached >= CASES * 2 / 3,
        "only {reached} of {CASES} cases reached FK∘IK"
    );
    assert!(
        refused >= CASES / 8,
        "only {refused} of {CASES} cases were refused"
    );
}

#[test]
fn round_trip_covers_feet_behind_the_coxa_axis() {
    // docs/model.md#one-leg: about 17% of the paper's box has r < 0; make sure the sampler reaches it.
    let robot = paper_prototype::<f64>();
    let leg = &robot.legs()[0];
    let mut behind = 0;
    let n = 20_000;
    let mut rng = rand_like::XorShift(0x9E37_79B9_7F4A_7C15);
    for _ in 0..n {
        let q = Vector3::new(
            rng.uniform(leg.limits().coxa.min, leg.limits().coxa.max),
            rng.uniform(leg.limits().femur.min, leg.limits().femur.max),
            rng.uniform(leg.limits().tibia.min, leg.limits().tibia.max),
        );
        let sol = leg.solve(&leg.forward(&q)).expect("in the box");
        if sol.reach() < 0.0 {
            behind += 1;
        }
        let tol = ik_tolerance(&q, 1e-9);
        assert!((sol.joints - q).amax() <= tol, "{q:?} -> {:?}", sol.joints);
    }
    let share = behind as f64 / n as f64;
    assert!(
        (0.12..0.22).contains(&share),
        "share behind the coxa axis: {share}"
    );
}

#[test]
fn f32_round_trip_over_the_box() {
    let robot = paper_prototype::<f32>();
    let mut rng = rand_like::XorShift(0x9E37_79B9_7F4A_7C15);
    for leg in robot.legs() {
        for _ in 0..5_000 {
            let l = leg.limits();
            let q = Vector3::new(
                rng.uniform(l.coxa.min as f64, l.coxa.max as f64) as f32,
                rng.uniform(l.femur.min as f64, l.femur.max as f64) as f32,
                rng.uniform(l.tibia.min as f64, l.tibia.max as f64) as f32,
            );
            // f32 conditioning: acos near a straight knee, and atan2 near r = 0.
            let s3 = q.z.sin().abs() as f64;
            if s3 < 2e-2 {
                continue;
            }
            let back = leg.inverse(&leg.forward(&q)).expect("in the box");
            assert!(
                (back - q).amax() <= 1e-4 / s3.min(1.0) as f32,
                "{q:?} -> {back:?}"
            );
        }
    }
}

#[test]
fn other_layouts_round_trip_too() {
    let quad = quadruped::<f64>();
    for leg in quad.legs() {
        let q = Vector3::new(0.3, 0.5, -1.4);
        assert_relative_eq!(
            leg.inverse(&leg.forward(&q)).expect("reachable"),
            q,
            epsilon = 1e-12
        );
        let q = Vector3::new(-0.5, -1.2, -2.4);
        assert_relative_eq!(
            leg.inverse(&leg.forward(&q)).expect("reachable"),
            q,
            epsilon = 1e-12
        );
    }
}

/// A tiny deterministic uniform sampler, so no extra dependency is needed.
mod rand_like {
    pub(crate) struct XorShift(pub(crate) u64);
    impl XorShift {
        pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            let u = (self.0 >> 11) as f64 / (1u64 << 53) as f64;
            lo + (hi - lo) * u
        }
    }
}
