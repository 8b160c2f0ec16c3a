//! Leg FK, IK, the Jacobian and joint rates on arbitrary f64 and f32 bit patterns, for the
//! presets' legs and for arbitrary (validated) leg descriptions.
#![no_main]

use hexapose::{
    corner_hexapod, paper_prototype, quadruped, JointLimits, JointZero, Leg, LegLimits, LegSpec,
    LegZeros, LinkLengths, Side,
};
use hexapose_fuzz::{
    finite, finite3, finite33, note, oracle, printable, within_limits, Float, Input,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut u = Input::new(data);
    if u.byte() % 2 == 0 {
        run::<f64>(&mut u);
    } else {
        run::<f32>(&mut u);
    }
});

fn limits<T: Float>(u: &mut Input<'_>) -> JointLimits<T> {
    JointLimits {
        min: u.value(-4.0, 1.0),
        max: u.value(-1.0, 4.0),
        max_rate: u.value(0.0, 20.0),
        max_acceleration: if u.byte() % 2 == 0 {
            None
        } else {
            Some(u.value(0.0, 100.0))
        },
    }
}

fn leg<T: Float>(u: &mut Input<'_>) -> Option<Leg<T>> {
    let i = (u.byte() % 6) as usize;
    Some(match u.byte() % 4 {
        0 => paper_prototype().legs()[i],
        1 => corner_hexapod().legs()[i],
        2 => quadruped().legs()[i % 4],
        _ => {
            let spec = LegSpec {
                mount: [u.value(-0.3, 0.3), u.value(-0.3, 0.3), u.value(-0.1, 0.1)],
                mount_yaw: u.value(-7.0, 7.0),
                side: if u.byte() % 2 == 0 {
                    Side::Left
                } else {
                    Side::Right
                },
                links: LinkLengths {
                    coxa: u.value(0.0, 0.2),
                    femur: u.value(0.0, 0.3),
                    tibia: u.value(0.0, 0.3),
                },
                limits: LegLimits {
                    coxa: limits(u),
                    femur: limits(u),
                    tibia: limits(u),
                },
                // Joint zeros too: any offset, either direction (and the identity often).
                zeros: {
                    let mut zero = || JointZero {
                        offset: if u.byte() % 2 == 0 {
                            T::of(0.0)
                        } else {
                            u.value(-7.0, 7.0)
                        },
                        direction: T::of(if u.byte() % 2 == 0 { 1.0 } else { -1.0 }),
                    };
                    LegZeros {
                        coxa: zero(),
                        femur: zero(),
                        tibia: zero(),
                    }
                },
            };
            match Leg::new(spec) {
                Ok(leg) => leg,
                Err(e) => {
                    printable(&e);
                    return None;
                }
            }
        }
    })
}

fn run<T: Float>(u: &mut Input<'_>) {
    let Some(leg) = leg::<T>(u) else { return };
    note!("{} leg {:?}", core::any::type_name::<T>(), leg.spec());
    for _ in 0..4 {
        match u.byte() % 5 {
            0 => {
                // FK and the Jacobian: finite angles give finite results.
                let q = u.joints(&leg);
                note!("forward({q:?})");
                let finite_q = q.iter().all(|x| x.is_finite());
                let p = leg.forward(&q);
                let j = leg.jacobian(&q);
                let b = leg.foot_in_body(&q);
                if finite_q {
                    finite3("forward", &p);
                    finite33("jacobian", &j);
                    finite3("foot_in_body", &b);
                }
                oracle(leg.try_forward(&q), |p| finite3("try_forward", &p));
            }
            1 => {
                // IK of an arbitrary point: any answer is finite and inside the limits.
                let p = u.vec3(-0.6, 0.6);
                ik(&leg, &p, u);
            }
            2 => {
                // IK of a point the leg reaches (FK of an in-box pose).
                let q = u.joints(&leg);
                let p = leg.forward(&q);
                ik(&leg, &p, u);
            }
            3 => {
                let q = u.joints(&leg);
                let v = u.vec3(-1.0, 1.0);
                note!("joint_rates({q:?}, {v:?})");
                oracle(leg.joint_rates(&q, &v), |r| finite3("joint_rates", &r));
            }
            _ => {
                let q = u.joints(&leg);
                oracle(leg.check_limits(&q), |q2| {
                    finite3("check_limits", &q2);
                    within_limits("check_limits output", &leg, &q2);
                });
                let _ = leg.limit_clearance(&q);
            }
        }
    }
}

fn ik<T: Float>(leg: &Leg<T>, p: &nalgebra::Vector3<T>, u: &mut Input<'_>) {
    note!("inverse({p:?})");
    oracle(leg.inverse(p), |q| {
        finite3("inverse", &q);
        within_limits("inverse", leg, &q);
    });
    oracle(leg.solve(p), |sol| {
        finite3("solve", &sol.joints);
        within_limits("solve", leg, &sol.joints);
        finite("reach", sol.reach());
        finite33("solution jacobian", &sol.jacobian(leg));
        let v = u.vec3(-1.0, 1.0);
        note!("rates_at({p:?} -> {:?}, {v:?})", sol.joints);
        oracle(leg.rates_at(&sol, &v), |r| finite3("rates_at", &r));
    });
}
