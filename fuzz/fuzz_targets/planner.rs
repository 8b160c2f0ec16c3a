//! The whole planner on arbitrary joint angles, ground flags, attitudes and configuration values,
//! in f64 and f32, half the robots with acceleration limits, then its samples: every `Ok` is
//! finite, every sampled joint inside its limits, every proven acceleration bound within its limit.
//!
//! `path_samples` and `validation_samples` come from the input but are capped at 24 and 40 so
//! that one run stays around a millisecond.
#![no_main]

use hexapose::{
    corner_hexapod, paper_prototype, AnyProfile, Attitude, Ground, Joint, MassProperties,
    PaperSCurve, PeriodChoice, PlanRequest, Plane, PlannerConfig, PosturePlanner, Profile, Robot,
    SwingShape, Trapezoidal,
};
use hexapose_fuzz::{finite, finite3, note, oracle, printable, within_limits, Float, Input};
use libfuzzer_sys::fuzz_target;
use nalgebra::{Matrix3, Vector3};

fuzz_target!(|data: &[u8]| {
    let mut u = Input::new(data);
    let robot_choice = u.byte();
    // The byte's upper bits give half the robots acceleration limits (1 to 16 rad/s² on every
    // joint), without reading more of the input.
    let limit = (robot_choice & 0x80 != 0).then(|| 1.0 + f64::from((robot_choice >> 3) & 0x0f));
    if robot_choice % 4 == 3 {
        run::<f32>(&mut u, limited(paper_prototype(), limit));
    } else if robot_choice % 2 == 0 {
        run::<f64>(&mut u, limited(paper_prototype(), limit));
    } else {
        run::<f64>(&mut u, limited(corner_hexapod(), limit));
    }
});

/// `robot` with every joint's acceleration limited to `limit` (rad/s²), or as it is.
fn limited<T: Float>(robot: Robot<T, 6>, limit: Option<f64>) -> Robot<T, 6> {
    let Some(limit) = limit else {
        return robot;
    };
    let mut specs = robot.specs();
    for s in &mut specs {
        for l in [&mut s.limits.coxa, &mut s.limits.femur, &mut s.limits.tibia] {
            l.max_acceleration = Some(T::of(limit));
        }
    }
    Robot::new(specs).expect("a preset with acceleration limits is valid")
}

fn attitude<T: Float>(u: &mut Input<'_>, deg: f64) -> Attitude<T> {
    let r = deg.to_radians();
    Attitude::new(u.value(-r, r), u.value(-r, r), u.value(-r, r))
}

/// A profile from the input; `Err` for parameters its constructor refuses (the profiles
/// target checks those refusals).
fn profile<T: Float>(u: &mut Input<'_>) -> Result<AnyProfile<T>, hexapose::Error> {
    Ok(match u.byte() % 7 {
        0 => PaperSCurve::new(u.value(0.5, 50.0), u.value(0.01, 0.6))?.into(),
        1 => AnyProfile::jerk_limited(u.value(0.1, 5.0), u.value(0.1, 20.0), u.value(0.1, 100.0))?,
        2 => Trapezoidal::new(u.value(0.1, 5.0), u.value(0.0, 0.6))?.into(),
        3 => AnyProfile::linear(u.value(0.1, 5.0))?,
        4 => AnyProfile::quintic(u.value(0.1, 5.0))?,
        5 => AnyProfile::septic(u.value(0.1, 5.0))?,
        _ => AnyProfile::paper(),
    })
}

fn config<T: Float>(u: &mut Input<'_>, robot: Robot<T, 6>) -> PlannerConfig<T, 6> {
    let mut c = PlannerConfig::new(robot);
    let flags = u.byte();
    if flags & 1 != 0 {
        if let Ok(p) = profile(u) {
            c.profile = p;
        }
    }
    if flags & 2 != 0 {
        c.period = match u.byte() % 3 {
            0 => PeriodChoice::Natural,
            1 => PeriodChoice::Fixed(u.value(0.05, 10.0)),
            _ => PeriodChoice::Shortest,
        };
    }
    if flags & 4 != 0 {
        c.stability_threshold = u.value(-0.05, 0.05);
        c.gravity = u.value(0.0, 20.0);
    }
    if flags & 8 != 0 {
        c.mass = if u.byte() % 2 == 0 {
            MassProperties::uniform_box(
                u.value(0.0, 10.0),
                [u.value(0.0, 0.5), u.value(0.0, 0.5), u.value(0.0, 0.2)],
            )
        } else {
            MassProperties {
                mass: u.value(0.0, 10.0),
                inertia: Matrix3::from_diagonal(&u.vec3(-0.01, 0.1)),
                com_offset: u.vec3(-0.05, 0.05),
            }
        };
    }
    if flags & 16 != 0 {
        let normal = Vector3::new(u.value(-0.3, 0.3), u.value(-0.3, 0.3), u.value(0.5, 1.0));
        let point = Vector3::new(u.value(-0.1, 0.1), u.value(-0.1, 0.1), u.value(-0.3, 0.0));
        match Plane::new(normal, point) {
            Ok(p) => c.ground = Ground::Given(p),
            Err(e) => printable(&e),
        }
    }
    if flags & 32 != 0 {
        c.swing_height = u.value(0.0, 0.08);
    }
    c.swing_shape = if flags & 64 != 0 {
        SwingShape::Septic
    } else {
        SwingShape::Quintic
    };
    // Small on purpose (see the file's doc); the lower bound of 8 is the planner's own.
    c.path_samples = 4 + (u.byte() % 21) as usize;
    c.validation_samples = 4 + (u.byte() % 37) as usize;
    c
}

fn request<T: Float>(u: &mut Input<'_>, robot: &Robot<T, 6>) -> PlanRequest<T, 6> {
    let mut req = if u.byte() % 2 == 0 {
        let r = PlanRequest::<f64, 6>::paper_section5();
        PlanRequest::attitude(
            r.joints.map(|q| q.map(T::of)),
            r.grounded,
            Attitude::new(T::of(r.from.yaw), T::of(r.from.pitch), T::of(r.from.roll)),
            Attitude::new(T::of(r.to.yaw), T::of(r.to.pitch), T::of(r.to.roll)),
        )
    } else {
        let mut joints = [Vector3::zeros(); 6];
        for (q, leg) in joints.iter_mut().zip(robot.legs()) {
            *q = u.joints(leg);
        }
        let g = u.byte();
        let from = attitude(u, 10.0);
        let to = attitude(u, 25.0);
        PlanRequest::attitude(
            joints,
            core::array::from_fn(|i| g & (1 << i) == 0),
            from,
            to,
        )
    };
    // Perturb one thing more.
    match u.byte() % 5 {
        0 => req.to = attitude(u, 30.0),
        4 => {
            // A body translation of up to 5 cm on each axis.
            let d = Vector3::new(
                u.value(-0.05, 0.05),
                u.value(-0.05, 0.05),
                u.value(-0.05, 0.05),
            );
            req = req.translated(d);
        }
        1 => {
            let i = (u.byte() % 6) as usize;
            req.joints[i] = u.joints(&robot.legs()[i]);
        }
        2 => req.grounded[(u.byte() % 6) as usize] ^= true,
        _ => {}
    }
    req
}

fn run<T: Float>(u: &mut Input<'_>, robot: Robot<T, 6>) {
    let config = config(u, robot);
    let req = request(u, &config.robot);
    note!("{config:?}\n{req:?}");
    let planner = PosturePlanner::new(config);
    oracle(planner.plan(&req), |plan| {
        let period = plan.period();
        note!(
            "period {period:?}, roles {:?}, report {:?}",
            plan.roles(),
            plan.report()
        );
        finite("period", period);
        assert!(period > T::zero(), "RANGE: period {period:?}");
        let rep = plan.report();
        finite("static margin", rep.static_margin);
        finite("min margin", rep.min_margin);
        finite("min clearance", rep.min_clearance);
        finite("shortest period", rep.shortest_period);
        for i in 0..6 {
            for j in 0..3 {
                finite("peak rate", rep.peak_rates[i][j]);
                // +inf is the documented value when the profile's velocity steps.
                let a = rep.peak_accelerations[i][j];
                let step = !plan.profile().peak_acceleration().is_finite();
                assert!(
                    a.is_finite() || (step && a > T::zero()),
                    "NON-FINITE: peak acceleration = {a:?}"
                );
                // Proven where a joint has an acceleration limit, and within it; +∞ elsewhere.
                let bound = rep.acceleration_bounds[i][j];
                match plan.robot().legs()[i]
                    .limits()
                    .get(Joint::ALL[j])
                    .max_acceleration
                {
                    Some(l) => assert!(
                        bound >= T::zero() && bound <= l * T::of(1.0 + 1e-5),
                        "RANGE: acceleration bound {bound:?} against the limit {l:?}"
                    ),
                    None => assert!(
                        bound == T::zero() || (!bound.is_finite() && bound > T::zero()),
                        "RANGE: acceleration bound {bound:?} without a limit"
                    ),
                }
            }
        }
        finite("profile duration", plan.profile().duration());
        let mut ts = vec![T::zero(), period];
        for k in 1..8 {
            ts.push(period * T::of(k as f64 / 8.0));
        }
        ts.push(period * T::of(u.unit()));
        ts.push(u.value(-1.0, 10.0));
        for t in ts {
            oracle(plan.sample(t), |s| {
                finite("sample time", s.time);
                finite("s", s.s);
                finite("margin", s.margin);
                note!("sample({t:?}) = {s:?}");
                for e in [s.attitude, s.attitude_rates, s.attitude_accelerations] {
                    finite("attitude", e.yaw);
                    finite("attitude", e.pitch);
                    finite("attitude", e.roll);
                }
                for (i, leg) in plan.robot().legs().iter().enumerate() {
                    finite3("joints", &s.legs[i].joints);
                    finite3("joint rates", &s.legs[i].rates);
                    finite3("foot", &s.feet[i]);
                    within_limits("sampled joints", leg, &s.legs[i].joints);
                }
            });
            for i in 0..6 {
                if let Some(f) = plan.follower_foot(i, t) {
                    finite3("follower foot", &f.position);
                    finite3("follower velocity", &f.velocity);
                    finite3("follower acceleration", &f.acceleration);
                }
            }
        }
        // The fixed-rate iterator at a modest rate (at most a few hundred samples).
        let rate = T::of(8.0) / period;
        // A positive finite rate is accepted (a rate of 8 per period is far under the cap).
        let samples = plan.samples(rate).expect("a positive rate is accepted");
        for s in samples.take(64) {
            oracle(s, |s| finite("iterated s", s.s));
        }
    });
}
