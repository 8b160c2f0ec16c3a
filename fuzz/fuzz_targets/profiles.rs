//! Every profile constructor and its `sample` on arbitrary parameters and times, in f64 and f32:
//! the paper's S-curve (both constructors), the jerk-limited profile (single and synchronised),
//! the baselines, the polynomials, time scaling, the attitude trajectory, the shortest-period rule
//! and the validating deserialisation of `AnyProfile`.
#![no_main]

use hexapose::profile::{shortest_period, PeakAtReference};
use hexapose::{
    AnyProfile, Attitude, AttitudeTrajectory, Error, JerkLimited, JerkLimits, Linear, PaperSCurve,
    Profile, Quintic, Septic, Trapezoidal,
};
use hexapose_fuzz::{finite, note, oracle, printable, Float, Input};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut u = Input::new(data);
    match u.byte() % 3 {
        0 => run::<f64>(&mut u),
        1 => run::<f32>(&mut u),
        _ => {
            // The rest of the input as a serialised profile.
            let text = String::from_utf8_lossy(u.rest());
            match serde_json::from_str::<AnyProfile<f64>>(&text) {
                Ok(p) => check(&p, &mut u),
                Err(e) => printable(&e),
            }
        }
    }
});

fn limits<T: Float>(u: &mut Input<'_>) -> JerkLimits<T> {
    JerkLimits {
        velocity: u.value(0.0, 10.0),
        acceleration: u.value(0.0, 100.0),
        jerk: u.value(0.0, 1000.0),
    }
}

fn run<T: Float>(u: &mut Input<'_>) {
    let built: Result<AnyProfile<T>, Error> = match u.byte() % 10 {
        0 => PaperSCurve::new(u.value(0.0, 50.0), u.value(0.0, 1.0)).map(Into::into),
        1 => PaperSCurve::from_period(u.value(0.0, 10.0), u.value(0.0, 0.3)).map(Into::into),
        2 => JerkLimits::new(
            u.value(0.0, 10.0),
            u.value(0.0, 100.0),
            u.value(0.0, 1000.0),
        )
        .and_then(|l| JerkLimited::new(u.value(-10.0, 10.0), l))
        .map(Into::into),
        3 => {
            let n = (u.byte() % 4) as usize;
            let d: Vec<T> = (0..n).map(|_| u.value(-10.0, 10.0)).collect();
            let m = if u.byte() % 8 == 0 { n + 1 } else { n };
            let l: Vec<JerkLimits<T>> = (0..m).map(|_| limits(u)).collect();
            JerkLimited::synchronized(&d, &l).map(Into::into)
        }
        4 => Trapezoidal::new(u.value(0.0, 10.0), u.value(0.0, 0.6)).map(Into::into),
        5 => Linear::new(u.value(0.0, 10.0)).map(Into::into),
        6 => Quintic::new(u.value(0.0, 10.0)).map(Into::into),
        7 => Septic::new(u.value(0.0, 10.0)).map(Into::into),
        8 => {
            let d = u.value(-10.0, 10.0);
            oracle(limits::<T>(u).min_duration(d), |t| {
                finite("min_duration", t)
            });
            return;
        }
        _ => {
            let n = (u.byte() % 4) as usize;
            let items: Vec<PeakAtReference<T>> = (0..n)
                .map(|_| {
                    let r = PeakAtReference::rate(u.value(0.0, 5.0), u.value(0.0, 5.0));
                    if u.byte() % 2 == 0 {
                        r
                    } else {
                        r.with_acceleration(u.value(0.0, 50.0), u.value(0.0, 50.0))
                    }
                })
                .collect();
            oracle(shortest_period(u.value(0.0, 5.0), items), |t| {
                finite("shortest_period", t);
                assert!(t > T::zero(), "RANGE: shortest period {t:?} not positive");
            });
            return;
        }
    };
    let Ok(p) = built.map_err(|e| printable(&e)) else {
        return;
    };
    note!("{p:?}");
    check(&p, u);
    // Time scaling, then the attitude trajectory on top.
    let period = u.value(0.0, 20.0);
    note!("scaled_to({period:?})");
    oracle(p.scaled_to(period), |s| check(&s, u));
    let start = Attitude::new(u.value(-1.0, 1.0), u.value(-1.0, 1.0), u.value(-1.0, 1.0));
    let target = Attitude::new(u.value(-1.0, 1.0), u.value(-1.0, 1.0), u.value(-1.0, 1.0));
    oracle(AttitudeTrajectory::new(start, target, p), |traj| {
        for t in times(&p, u) {
            let s = traj.sample(t);
            for (what, e) in [
                ("attitude", s.attitude),
                ("attitude rate", s.rate),
                ("attitude acceleration", s.acceleration),
                ("attitude jerk", s.jerk),
            ] {
                finite(what, e.yaw);
                finite(what, e.pitch);
                finite(what, e.roll);
            }
        }
        let r = traj.peak_rates();
        finite("peak attitude rate", r.yaw);
        finite("peak attitude rate", r.pitch);
        finite("peak attitude rate", r.roll);
    });
}

/// The instants to sample: both ends, every knot, a few fractions of T and arbitrary times.
fn times<T: Float>(p: &impl Profile<T>, u: &mut Input<'_>) -> Vec<T> {
    let d = p.duration();
    let mut ts = vec![T::zero(), d, -d, d + d];
    ts.extend_from_slice(p.knots().as_slice());
    for _ in 0..4 {
        ts.push(d * T::of(u.unit()));
        ts.push(u.value(-1.0, 20.0));
    }
    ts
}

fn check<T: Float>(p: &impl Profile<T>, u: &mut Input<'_>) {
    let d = p.duration();
    finite("duration", d);
    assert!(d > T::zero(), "RANGE: duration {d:?} not positive");
    finite("peak velocity", p.peak_velocity());
    // A velocity step has an infinite acceleration, an acceleration step an infinite jerk.
    let pa = p.peak_acceleration();
    assert!(pa == pa, "NON-FINITE: peak acceleration NaN");
    let pj = p.peak_jerk();
    assert!(pj == pj, "NON-FINITE: peak jerk NaN");
    let knots = p.knots();
    let k = knots.as_slice();
    for w in k.windows(2) {
        assert!(w[0] <= w[1], "RANGE: knots out of order {k:?}");
    }
    for &t in k {
        finite("knot", t);
    }
    let tol = T::of(1e-6);
    for t in times(p, u) {
        let s = p.sample(t);
        note!("sample({t:?}) = {s:?}");
        finite("position", s.position);
        finite("velocity", s.velocity);
        finite("acceleration", s.acceleration);
        finite("jerk", s.jerk);
        assert!(
            s.position >= -tol && s.position <= T::one() + tol,
            "RANGE: s({t:?}) = {:?} outside [0, 1]",
            s.position
        );
    }
}
