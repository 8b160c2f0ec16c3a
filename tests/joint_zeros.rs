//! Joint zero offsets and directions (`LegZeros`): with the identity (offset 0, direction +1,
//! written out or left out) every plan is bit for bit what the crate planned before zeros
//! existed, and with any offsets and directions a plan is the identity robot's plan seen through
//! `q = direction·θ + offset`, with the same roles and period.

use hexapose::nalgebra::Vector3;
use hexapose::{
    paper_prototype, Attitude, Hexapod, JointLimits, JointZero, LegZeros, PeriodChoice,
    PlanRequest, PlannerConfig, PosturePlanner, Robot,
};
use proptest::prelude::*;

/// FNV-1a over the bits of every number a plan gives out: the samples at 257 instants (time,
/// s, attitude and its rates, every leg's joints and rates, every foot, the margin), the
/// period, the roles and the validation report's clearance and peak rates.
trait Bits: Copy {
    fn bits(self) -> u64;
}
impl Bits for f32 {
    fn bits(self) -> u64 {
        u64::from(self.to_bits())
    }
}
impl Bits for f64 {
    fn bits(self) -> u64 {
        self.to_bits()
    }
}

struct Fnv(u64);
impl Fnv {
    fn eat(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x100_0000_01b3);
        }
    }
}

fn plan_digest<T: hexapose::Real + Bits, P: hexapose::Profile<T> + Clone>(
    plan: &hexapose::PosturePlan<T, 6, P>,
) -> u64 {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    h.eat(plan.period().bits());
    for r in plan.roles() {
        h.eat(*r as u64);
    }
    let rep = plan.report();
    h.eat(rep.min_clearance.bits());
    for leg in &rep.peak_rates {
        for v in leg {
            h.eat(v.bits());
        }
    }
    let n = 256;
    for k in 0..=n {
        let t = plan.period() * T::from_subset(&(k as f64 / n as f64));
        let s = plan.sample(t).expect("sample");
        for v in [s.time, s.s, s.margin] {
            h.eat(v.bits());
        }
        for a in [s.attitude, s.attitude_rates, s.attitude_accelerations] {
            for v in [a.yaw, a.pitch, a.roll] {
                h.eat(v.bits());
            }
        }
        for m in &s.legs {
            for v in m.joints.iter().chain(m.rates.iter()) {
                h.eat(v.bits());
            }
        }
        for f in &s.feet {
            for v in f.iter() {
                h.eat(v.bits());
            }
        }
    }
    h.0
}

/// The digests of the Section 5 plan computed by this crate at the commit before joint zeros
/// were added (9e5cd0d), with this same `plan_digest`. The report's smallest margin is not
/// hashed: since the margin is proven between instants it is refined from the proof's grid and
/// changed in its last digits; the digests were taken again then, once every other hashed value
/// was checked unchanged against that commit's code. The shortest period is set from the rate
/// proof's bounds (within its tolerance of the largest rate found), so it moved by 1.6e-5 of
/// itself when those bounds were tightened (second-order profile bounds, the turn's products),
/// and by 1.1e-6 more when the joint acceleration bounds over a ball were (the foot's speed
/// split between its tangential and planar parts), and it shortened by 2.4e-4 of itself
/// (0.408597 to 0.408498 s) when the rate proof gained its second-order bound, whose bounds
/// close in on the largest rate found instead of stopping anywhere within the tolerance above
/// it; that digest was taken again each time, with the natural ones unchanged.
const BEFORE_ZEROS_F64_NATURAL: u64 = 0x97b2_caa7_279c_b1ce;
const BEFORE_ZEROS_F64_SHORTEST: u64 = 0x5e3a_46bb_95c5_bfd6;
const BEFORE_ZEROS_F32_NATURAL: u64 = 0xc78c_c48f_c848_8c3f;

/// The paper's robot, each leg with every joint's zero written out as offset 0, direction 1.
fn explicit_identity<T: hexapose::Real + serde::de::DeserializeOwned + serde::Serialize>(
) -> Hexapod<T> {
    let mut value = serde_json::to_value(paper_prototype::<T>()).expect("json");
    for leg in value["legs"].as_array_mut().expect("legs") {
        leg["zeros"] = serde_json::json!({
            "coxa": { "offset": 0.0, "direction": 1 },
            "femur": { "offset": 0.0, "direction": 1.0 },
            "tibia": { "offset_deg": 0.0, "direction": 1 },
        });
    }
    serde_json::from_value(value).expect("a robot with explicit identity zeros")
}

#[test]
fn identity_zeros_plan_bit_for_bit_as_before() {
    let req = PlanRequest::paper_section5();
    let robot = explicit_identity::<f64>();
    assert!(robot.legs().iter().all(|l| l.spec().zeros.is_identity()));
    let natural = PosturePlanner::new(PlannerConfig::new(robot))
        .plan(&req)
        .expect("Section 5 plan");
    assert_eq!(plan_digest(&natural), BEFORE_ZEROS_F64_NATURAL);
    // And the same plan as the robot without zeros, its report included.
    let plain = PosturePlanner::new(PlannerConfig::new(paper_prototype::<f64>()))
        .plan(&req)
        .expect("Section 5 plan");
    assert_eq!(natural.report(), plain.report());
    let shortest = PosturePlanner::new(PlannerConfig {
        period: PeriodChoice::Shortest,
        ..PlannerConfig::new(robot)
    })
    .plan(&req)
    .expect("Section 5 plan at the shortest period");
    assert_eq!(plan_digest(&shortest), BEFORE_ZEROS_F64_SHORTEST);
    let f32_plan = PosturePlanner::new(PlannerConfig::new(explicit_identity::<f32>()))
        .plan(&PlanRequest::paper_section5())
        .expect("Section 5 plan in f32");
    assert_eq!(plan_digest(&f32_plan), BEFORE_ZEROS_F32_NATURAL);
}

/// A robot saved without zeros writes no `zeros` field, so its files are as before.
#[test]
fn identity_zeros_are_not_written() {
    let json = serde_json::to_string(&paper_prototype::<f64>()).expect("json");
    assert!(!json.contains("zeros"), "{json}");
    let mut specs = paper_prototype::<f64>().specs();
    specs[2].zeros.femur = JointZero {
        offset: 0.25,
        direction: -1.0,
    };
    let robot = Robot::new(specs).expect("valid zeros");
    let json = serde_json::to_string(&robot).expect("json");
    assert!(json.contains("\"zeros\""), "{json}");
    let back: Hexapod<f64> = serde_json::from_str(&json).expect("round trip");
    assert_eq!(back, robot);
}

/// Joint limits of the model angles `lim`, seen through `z`: a direction of −1 swaps and
/// negates the interval.
fn joint_limits(lim: JointLimits<f64>, z: JointZero<f64>) -> JointLimits<f64> {
    let (a, b) = (z.to_joint(lim.min), z.to_joint(lim.max));
    JointLimits {
        min: a.min(b),
        max: a.max(b),
        ..lim
    }
}

fn zero_strategy() -> impl Strategy<Value = JointZero<f64>> {
    (-1.5f64..1.5, any::<bool>()).prop_map(|(offset, flip)| JointZero {
        offset,
        direction: if flip { -1.0 } else { 1.0 },
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The same maneuver on the robot with zeros (its limits and measured joints seen through
    /// them) has the plain robot's roles and period, and every sample's joints are
    /// direction·θ + offset, its rates direction·θ̇, its feet and margin the same.
    #[test]
    fn zeros_map_every_sample(
        zeros in proptest::collection::vec(zero_strategy(), 18),
        target in proptest::array::uniform3(-3.0f64..3.0),
        shortest in any::<bool>(),
    ) {
        let plain = paper_prototype::<f64>();
        let mut specs = plain.specs();
        for (i, s) in specs.iter_mut().enumerate() {
            s.zeros = LegZeros { coxa: zeros[3 * i], femur: zeros[3 * i + 1], tibia: zeros[3 * i + 2] };
            s.limits.coxa = joint_limits(s.limits.coxa, s.zeros.coxa);
            s.limits.femur = joint_limits(s.limits.femur, s.zeros.femur);
            s.limits.tibia = joint_limits(s.limits.tibia, s.zeros.tibia);
        }
        let zeroed = Robot::new(specs).expect("valid zeros");
        let mut req = PlanRequest::paper_section5();
        let to = req.to.to_degrees();
        req.to = Attitude::from_degrees([to[0] + target[0], to[1] + target[1], to[2] + target[2]]);
        let mut zreq = req;
        for (q, s) in zreq.joints.iter_mut().zip(&specs) {
            *q = s.zeros.to_joints(q);
        }
        let period = if shortest { PeriodChoice::Shortest } else { PeriodChoice::Natural };
        let p = PosturePlanner::new(PlannerConfig { period, ..PlannerConfig::new(plain) }).plan(&req);
        let z = PosturePlanner::new(PlannerConfig { period, ..PlannerConfig::new(zeroed) }).plan(&zreq);
        let (p, z) = match (p, z) {
            (Ok(p), Ok(z)) => (p, z),
            (Err(a), Err(b)) => {
                prop_assert_eq!(core::mem::discriminant(&a), core::mem::discriminant(&b));
                return Ok(());
            }
            (a, b) => return Err(TestCaseError::fail(format!(
                "plain {:?} but zeroed {:?}", a.map(|p| p.period()), b.map(|p| p.period())))),
        };
        prop_assert_eq!(p.roles(), z.roles());
        prop_assert!((p.period() - z.period()).abs() <= 1e-9 * p.period(), "{} {}", p.period(), z.period());
        prop_assert!((p.report().min_clearance - z.report().min_clearance).abs() < 1e-9);
        for k in 0..=64 {
            let t = p.period() * k as f64 / 64.0;
            let (a, b) = (p.sample(t).expect("plain sample"), z.sample(t).expect("zeroed sample"));
            for (i, s) in specs.iter().enumerate() {
                let want = s.zeros.to_joints(&a.legs[i].joints);
                let rates = s.zeros.rates_to_joints(&a.legs[i].rates);
                prop_assert!((want - b.legs[i].joints).amax() < 1e-9, "leg {} at {t}: {want} vs {}", i + 1, b.legs[i].joints);
                prop_assert!((rates - b.legs[i].rates).amax() < 1e-7 * (1.0 + rates.amax()), "leg {} rates at {t}", i + 1);
                prop_assert!((a.feet[i] - b.feet[i]).amax() < 1e-9);
            }
            prop_assert!((a.margin - b.margin).abs() < 1e-9);
        }
    }
}

/// Measured joints outside the zeros' limits are refused in joint values: the error prints
/// the joint's own value and bound.
#[test]
fn errors_print_joint_values() {
    let mut specs = paper_prototype::<f64>().specs();
    let z = JointZero {
        offset: 1.0,
        direction: -1.0,
    };
    specs[1].zeros.tibia = z;
    specs[1].limits.tibia = joint_limits(specs[1].limits.tibia, z);
    let robot = Robot::new(specs).expect("valid zeros");
    let leg = &robot.legs()[1];
    // The knee's joint range is [1, 1 + 150°] (model [−150°, 0°] through 1 − θ), so the model
    // angle +0.2 rad (the knee bent the wrong way) is the joint value 0.8, below its min of 1.
    let q = Vector3::new(0.0, 0.2, z.to_joint(0.2));
    match leg.check_limits(&q) {
        Err(hexapose::Error::JointLimit { value, bound, .. }) => {
            hexapose::approx::assert_relative_eq!(value, 0.8, epsilon = 1e-15);
            assert_eq!(bound, 1.0);
        }
        other => panic!("{other:?}"),
    }
}

/// A robot file's `zeros`: any joint and field may be left out, the offset may be in degrees,
/// and a misspelt key is a shape problem with its path.
#[cfg(feature = "toml")]
#[test]
fn robot_files_read_zeros() {
    assert!(!paper_prototype::<f64>()
        .to_toml_string()
        .expect("toml")
        .contains("zeros"));
    let plain = include_str!("../robots/paper_prototype.toml");
    let with = plain.replacen(
        "\n\n[[legs]] # leg 2",
        "\n[legs.zeros]\nfemur = { offset_deg = 45, direction = -1 }\ntibia = { direction = -1 }\n\n[[legs]] # leg 2",
        1,
    );
    assert_ne!(with, plain);
    let robot = Hexapod::<f64>::from_toml_str(&with).expect("zeros");
    let z = robot.legs()[0].spec().zeros;
    assert_eq!(z.coxa, JointZero::identity());
    assert_eq!(z.femur.offset, 45f64.to_radians());
    assert_eq!(z.femur.direction, -1.0);
    assert_eq!((z.tibia.offset, z.tibia.direction), (0.0, -1.0));
    assert!(robot.legs()[1].spec().zeros.is_identity());
    let back = Hexapod::<f64>::from_toml_str(&robot.to_toml_string().expect("save")).expect("load");
    assert_eq!(back, robot);
    let typo = with.replacen("direction = -1 }", "directoin = -1 }", 1);
    let err = Hexapod::<f64>::from_toml_str(&typo)
        .expect_err("misspelt")
        .to_string();
    assert!(
        err.contains("legs[0].zeros.femur.directoin: unknown field"),
        "{err}"
    );
    let bad = with.replacen("direction = -1 }", "direction = 0.5 }", 1);
    let err = Hexapod::<f64>::from_toml_str(&bad)
        .expect_err("direction 0.5")
        .to_string();
    assert!(
        err.contains("legs[0].zeros.femur.direction: direction must be exactly 1"),
        "{err}"
    );
}
