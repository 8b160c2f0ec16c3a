//! Property tests of every smooth profile (Eq. 10), the paper S-curve's closed forms, the
//! baselines and error handling. The jerk-limited profile against `rsruckig` is in the
//! `hexapose-tools` member (`tools/tests/rsruckig.rs`).

use approx::assert_relative_eq;
use hexapose::profile::{shortest_period, PeakAtReference, ProfileSample};
use hexapose::{
    AnyProfile, Attitude, AttitudeTrajectory, Error, JerkLimited, JerkLimits, Linear, PaperSCurve,
    Profile, Quintic, Real, Septic, Trapezoidal,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

fn f<T: Real>(x: T) -> f64 {
    x.to_subset().unwrap()
}

fn t_of<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// A sample in f64.
fn sample64<T: Real, P: Profile<T>>(p: &P, t: f64) -> [f64; 4] {
    let s: ProfileSample<T> = p.sample(t_of(t));
    [f(s.position), f(s.velocity), f(s.acceleration), f(s.jerk)]
}

/// The limits a smooth profile is checked against: its own claimed peaks, or tighter ones.
struct Bounds {
    velocity: f64,
    acceleration: f64,
    jerk: f64,
}

/// Checks Eq. 10 and the peak claims of a smooth profile (s' and s'' continuous, zero at the
/// ends), sampling densely and on both sides of every knot.
fn check_smooth<T: Real, P: Profile<T>>(
    p: &P,
    bounds: Option<Bounds>,
) -> Result<(), TestCaseError> {
    let eps = f(T::default_epsilon());
    let tt = f(p.duration());
    let vp = f(p.peak_velocity());
    let ap = f(p.peak_acceleration());
    let jp = f(p.peak_jerk());
    prop_assert!(tt > 0.0 && tt.is_finite());
    prop_assert!(vp.is_finite() && ap.is_finite() && jp.is_finite());
    if let Some(b) = &bounds {
        prop_assert!(
            vp <= b.velocity * (1.0 + 1e3 * eps),
            "{vp} > {}",
            b.velocity
        );
        prop_assert!(
            ap <= b.acceleration * (1.0 + 1e3 * eps),
            "{ap} > {}",
            b.acceleration
        );
        prop_assert!(jp <= b.jerk * (1.0 + 1e3 * eps), "{jp} > {}", b.jerk);
    }
    // Ends: exactly 0 and 1, at rest.
    let s0 = sample64(p, 0.0);
    prop_assert_eq!(s0[0], 0.0);
    prop_assert_eq!(s0[1], 0.0);
    prop_assert_eq!(s0[2], 0.0);
    let s1: ProfileSample<T> = p.sample(p.duration());
    prop_assert_eq!(f(s1.position), 1.0);
    prop_assert_eq!(f(s1.velocity), 0.0);
    prop_assert_eq!(f(s1.acceleration), 0.0);
    // Approaching the end: |1 − s| ≤ V·ε, |s'| ≤ A·ε, |s''| ≤ J·ε, up to rounding.
    let e = 1e-3 * tt;
    let near = sample64(p, tt - e);
    let round = 64.0 * eps;
    prop_assert!((1.0 - near[0]).abs() <= vp * e * (1.0 + 1e-6) + round);
    prop_assert!(near[1].abs() <= ap * e * (1.0 + 1e-6) + round * (vp + ap * tt));
    prop_assert!(near[2].abs() <= jp * e * (1.0 + 1e-6) + round * (ap + jp * tt));

    // Dense samples plus the knots: monotone, within the peaks, and the peaks attained.
    let knots = p.knots();
    let knots: Vec<f64> = knots.as_slice().iter().map(|&k| f(k)).collect();
    prop_assert_eq!(knots[0], 0.0);
    prop_assert_eq!(*knots.last().unwrap(), tt);
    prop_assert!(knots.windows(2).all(|w| w[0] < w[1]), "knots {:?}", knots);
    let n = 400;
    let mut times: Vec<f64> = (0..=n).map(|i| tt * i as f64 / n as f64).collect();
    times.extend(knots.iter().copied());
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let (mut mv, mut ma, mut mj) = (0.0f64, 0.0f64, 0.0f64);
    let mut last = 0.0;
    for &t in &times {
        let s = sample64(p, t);
        prop_assert!(s.iter().all(|x| x.is_finite()));
        prop_assert!(
            s[0] >= last - 8.0 * eps,
            "s not monotone at t = {t}: {} < {last}",
            s[0]
        );
        prop_assert!(s[0] >= -8.0 * eps && s[0] <= 1.0 + 8.0 * eps);
        prop_assert!(s[1] >= -round * vp, "s' < 0 at t = {t}");
        last = s[0];
        mv = mv.max(s[1].abs());
        ma = ma.max(s[2].abs());
        mj = mj.max(s[3].abs());
    }
    // Up to rounding, including that of t itself (an ulp of T times the next derivative).
    let tol = 1.0 + 1e3 * eps;
    let ut = 8.0 * eps * tt;
    prop_assert!(mv <= vp * tol + ap * ut, "sampled |s'| {mv} > peak {vp}");
    prop_assert!(ma <= ap * tol + jp * ut, "sampled |s''| {ma} > peak {ap}");
    prop_assert!(mj <= jp * tol, "sampled |s'''| {mj} > peak {jp}");
    // The claimed peaks are attained, not only upper bounds: every peak of these profiles is at
    // a knot, on a constant phase, or at a smooth interior maximum, where 400 samples fall
    // within (T/800)² of it; 1e-3 is far above that and far below a wrong claim.
    for (name, sampled, claimed) in [("s'", mv, vp), ("s''", ma, ap), ("s'''", mj, jp)] {
        if claimed.is_finite() {
            prop_assert!(
                sampled >= claimed * (1.0 - 1e-3),
                "sampled |{name}| {sampled} is below the claimed peak {claimed}"
            );
        }
    }

    // Continuity of s, s' and s'' at every knot, from both sides.
    let d = 1e-9f64.max(1e3 * eps) * tt;
    for &k in &knots {
        let (l, r) = (sample64(p, k - d), sample64(p, k + d));
        let h = 2.0 * d * (1.0 + 1e-6);
        prop_assert!((r[0] - l[0]).abs() <= h * vp + round, "s jumps at {k}");
        prop_assert!(
            (r[1] - l[1]).abs() <= h * ap + round * (vp + ap * tt),
            "s' jumps at {k}: {} vs {}",
            l[1],
            r[1]
        );
        prop_assert!(
            (r[2] - l[2]).abs() <= h * jp + round * (ap + jp * tt),
            "s'' jumps at {k}: {} vs {}",
            l[2],
            r[2]
        );
    }
    // NaN time: the start state, no NaN.
    let nan: ProfileSample<T> = p.sample(t_of(f64::NAN));
    prop_assert_eq!(f(nan.position), 0.0);
    prop_assert_eq!(f(nan.velocity), 0.0);
    Ok(())
}

/// Central differences of s, s', s'' agree with s', s'', s''' away from the knots (f64 only).
fn check_derivatives<P: Profile<f64>>(p: &P) -> Result<(), TestCaseError> {
    let tt = p.duration();
    let h = 1e-6 * tt;
    let knots = p.knots();
    for i in 1..50 {
        let t = tt * (i as f64 + 0.37) / 50.5;
        if knots.as_slice().iter().any(|&k| (k - t).abs() < 2.0 * h) {
            continue;
        }
        let (m, s, q) = (p.sample(t - h), p.sample(t), p.sample(t + h));
        let dv = (q.position - m.position) / (2.0 * h);
        let da = (q.velocity - m.velocity) / (2.0 * h);
        let dj = (q.acceleration - m.acceleration) / (2.0 * h);
        prop_assert!((dv - s.velocity).abs() <= 1e-6 * p.peak_velocity() + 1e-9);
        prop_assert!((da - s.acceleration).abs() <= 1e-6 * p.peak_acceleration() + 1e-9);
        prop_assert!((dj - s.jerk).abs() <= 1e-5 * p.peak_jerk() + 1e-9);
    }
    Ok(())
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..hi.log10()).prop_map(|e| 10f64.powf(e))
}

/// A paper S-curve from A and a fraction of the largest admissible T_a.
fn paper_params() -> impl Strategy<Value = (f64, f64)> {
    (log_uniform(0.1, 100.0), 0.02f64..=1.0).prop_map(|(a, u)| (a, u * (1.0 / (2.0 * a)).cbrt()))
}

fn jerk_params() -> impl Strategy<Value = (f64, f64, f64, f64)> {
    (
        log_uniform(1e-3, 10.0),
        any::<bool>(),
        log_uniform(0.01, 10.0),
        log_uniform(0.01, 100.0),
        log_uniform(0.01, 1000.0),
    )
        .prop_map(|(d, neg, v, a, j)| (if neg { -d } else { d }, v, a, j))
}

proptest! {
    // Explicit, like the other law tests: PROPTEST_CASES sets the count (see
    // scripts/proptest-volume.sh); 256 by default.
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(256)
    ))]

    #[test]
    fn paper_scurve_is_smooth_and_matches_closed_forms((a, ta) in paper_params(), k in log_uniform(0.1, 10.0)) {
        let p = PaperSCurve::new(a, ta).unwrap();
        check_smooth(&p, Some(Bounds { velocity: a * ta * ta, acceleration: a * ta, jerk: a }))?;
        check_derivatives(&p)?;
        // Closed forms of docs/model.md#profiles (peaks, period, knot values).
        prop_assert_eq!(p.peak_velocity(), a * ta * ta);
        prop_assert_eq!(p.peak_acceleration(), a * ta);
        let tt = 4.0 * ta + (1.0 - 2.0 * a * ta.powi(3)) / (a * ta * ta);
        assert_relative_eq!(p.duration(), tt, max_relative = 1e-14);
        assert_relative_eq!(p.sample(ta).position, a * ta.powi(3) / 6.0, max_relative = 1e-12);
        assert_relative_eq!(p.sample(2.0 * ta).position, a * ta.powi(3), max_relative = 1e-12);
        assert_relative_eq!(p.sample(ta).acceleration, a * ta, max_relative = 1e-12);
        assert_relative_eq!(p.sample(2.0 * ta).velocity, a * ta * ta, max_relative = 1e-12);
        // The sampled maxima are the closed forms.
        let vmax = (0..=200).map(|i| p.sample(tt * i as f64 / 200.0).velocity).fold(0.0, f64::max);
        assert_relative_eq!(vmax.max(p.sample(2.0 * ta).velocity), a * ta * ta, max_relative = 1e-12);
        let s = p.scaled_to(k * p.duration()).unwrap();
        check_smooth(&s, None)?;
        check_derivatives(&s)?;
        // Same in f32.
        let p32 = PaperSCurve::new(a as f32, ta as f32).unwrap();
        check_smooth(&p32, None)?;
        check_smooth(&p32.scaled_to(k as f32 * p32.duration()).unwrap(), None)?;
    }

    #[test]
    fn paper_scurve_from_period_is_smooth(tt in log_uniform(0.05, 50.0), frac in 0.01f64..=0.25) {
        let p = PaperSCurve::from_period(tt, frac).unwrap();
        prop_assert_eq!(p.duration(), tt);
        // It is the curve of its own A and T_a.
        let q = PaperSCurve::new(p.jerk(), p.jerk_time()).unwrap();
        assert_relative_eq!(q.duration(), tt, max_relative = 1e-12);
        check_smooth(&p, None)?;
        check_smooth(&PaperSCurve::from_period(tt as f32, frac as f32).unwrap(), None)?;
    }

    #[test]
    fn jerk_limited_is_smooth_and_within_limits((d, v, a, j) in jerk_params(), k in log_uniform(0.1, 10.0)) {
        let lim = JerkLimits::new(v, a, j).unwrap();
        let p = JerkLimited::new(d, lim).unwrap();
        let m = d.abs();
        check_smooth(&p, Some(Bounds { velocity: v / m, acceleration: a / m, jerk: j / m }))?;
        check_derivatives(&p)?;
        // Real units: |x'| ≤ v, |x''| ≤ a, |x'''| ≤ j, ending at d.
        prop_assert!(p.reached_velocity() <= v * (1.0 + 1e-12));
        prop_assert!(p.reached_acceleration() <= a * (1.0 + 1e-12));
        prop_assert_eq!(p.sample_real(p.duration()).position, d);
        let mid = p.sample_real(0.5 * p.duration());
        assert_relative_eq!(mid.position, 0.5 * d, max_relative = 1e-9);
        prop_assert!(mid.velocity.abs() <= v * (1.0 + 1e-12));
        // Time optimal: some limit is active (the profile is as fast as the limits allow).
        let active = (p.reached_velocity() - v).abs() <= 1e-9 * v
            || (p.jerk_time() > 0.0 && p.cruise_time() == 0.0);
        prop_assert!(active);
        let s = p.scaled_to(k * p.duration()).unwrap();
        check_smooth(&s, None)?;
        // f32.
        let lim32 = JerkLimits::new(v as f32, a as f32, j as f32).unwrap();
        let p32 = JerkLimited::new(d as f32, lim32).unwrap();
        let m = m as f32;
        check_smooth(&p32, Some(Bounds {
            velocity: (v as f32 / m) as f64,
            acceleration: (a as f32 / m) as f64,
            jerk: (j as f32 / m) as f64,
        }))?;
        assert_relative_eq!(p32.duration() as f64, p.duration(), max_relative = 1e-5);
    }

    #[test]
    fn synchronized_respects_every_axis(
        axes in proptest::collection::vec(jerk_params(), 1..6),
    ) {
        let d: Vec<f64> = axes.iter().map(|x| x.0).collect();
        let lim: Vec<JerkLimits<f64>> =
            axes.iter().map(|x| JerkLimits::new(x.1, x.2, x.3).unwrap()).collect();
        let s = JerkLimited::synchronized(&d, &lim).unwrap();
        check_smooth(&s, None)?;
        let mut slowest = 0.0f64;
        for (di, li) in d.iter().zip(&lim) {
            let m = di.abs();
            prop_assert!(m * s.peak_velocity() <= li.velocity * (1.0 + 1e-12));
            prop_assert!(m * s.peak_acceleration() <= li.acceleration * (1.0 + 1e-12));
            prop_assert!(m * s.peak_jerk() <= li.jerk * (1.0 + 1e-12));
            slowest = slowest.max(li.min_duration(*di).unwrap());
        }
        // Never faster than the slowest axis alone.
        prop_assert!(s.duration() >= slowest * (1.0 - 1e-12));
    }

    #[test]
    fn polynomials_are_smooth(tt in log_uniform(0.01, 100.0), k in log_uniform(0.1, 10.0)) {
        let q = Quintic::new(tt).unwrap();
        check_smooth(&q, None)?;
        check_derivatives(&q)?;
        check_smooth(&q.scaled_to(k * tt).unwrap(), None)?;
        let s = Septic::new(tt).unwrap();
        check_smooth(&s, None)?;
        check_derivatives(&s)?;
        check_smooth(&s.scaled_to(k * tt).unwrap(), None)?;
        // Septic: zero jerk at both ends too.
        prop_assert_eq!(s.sample(0.0).jerk, 0.0);
        prop_assert!(s.sample(tt * (1.0 - 1e-9)).jerk.abs() <= 1e-6 * s.peak_jerk());
        check_smooth(&Quintic::new(tt as f32).unwrap(), None)?;
        check_smooth(&Septic::new(tt as f32).unwrap(), None)?;
        check_smooth(&Septic::new(tt as f32).unwrap().scaled_to((k * tt) as f32).unwrap(), None)?;
    }

    #[test]
    fn any_profile_dispatches_like_its_inner(tt in log_uniform(0.1, 10.0), t in 0.0f64..1.0) {
        let q = Quintic::new(tt).unwrap();
        let a: AnyProfile<f64> = q.into();
        prop_assert_eq!(a.sample(t * tt), q.sample(t * tt));
        check_smooth(&a, None)?;
    }

    #[test]
    fn shortest_period_is_exact(
        peaks in proptest::collection::vec((log_uniform(1e-3, 10.0), log_uniform(1e-2, 10.0)), 1..8),
        acc in log_uniform(1e-3, 100.0),
        acc_limit in log_uniform(1e-2, 100.0),
        t0 in log_uniform(0.1, 10.0),
    ) {
        let mut items: Vec<PeakAtReference<f64>> =
            peaks.iter().map(|&(p, l)| PeakAtReference::rate(p, l)).collect();
        items[0] = items[0].with_acceleration(acc, acc_limit);
        let t = shortest_period(t0, items.iter().copied()).unwrap();
        // At T every peak scales by k = T0/T (k² for accelerations): every joint is within its
        // limit and the binding one is exactly on it.
        let k = t0 / t;
        let mut worst = 0.0f64;
        for it in &items {
            worst = worst.max(it.peak_rate * k / it.rate_limit);
            if let Some(al) = it.acceleration_limit {
                worst = worst.max(it.peak_acceleration * k * k / al);
            }
        }
        assert_relative_eq!(worst, 1.0, max_relative = 1e-12);
    }
}

#[test]
fn paper_case_numbers() {
    let p = PaperSCurve::new(8.0f64, 0.3).unwrap();
    assert!((p.duration() - 1.98889).abs() < 1e-5);
    assert_relative_eq!(p.peak_velocity(), 0.72, epsilon = 1e-15);
    assert_relative_eq!(p.peak_acceleration(), 2.4, epsilon = 1e-15);
    let p = PaperSCurve::new(8.0f32, 0.3).unwrap();
    assert!((p.duration() - 1.98889).abs() < 1e-5);
}

#[test]
fn trapezoid_acceleration_jump_equals_its_parameters() {
    for (tt, frac) in [(1.98889f64, 0.2), (2.0, 0.5), (0.5, 0.01)] {
        let p = Trapezoidal::new(tt, frac).unwrap();
        let a = 1.0 / (frac * (1.0 - frac) * tt * tt);
        let d = 1e-9 * tt;
        let jump_start = p.sample(d).acceleration - p.sample(-d).acceleration;
        let jump_end = p.sample(tt + d).acceleration - p.sample(tt - d).acceleration;
        assert_relative_eq!(jump_start, a, max_relative = 1e-12);
        assert_relative_eq!(jump_end, a, max_relative = 1e-12);
        assert!(p.peak_jerk().is_infinite());
        assert_relative_eq!(p.peak_acceleration(), a, max_relative = 1e-12);
        assert_relative_eq!(
            p.peak_velocity(),
            1.0 / ((1.0 - frac) * tt),
            max_relative = 1e-12
        );
        // Rises 0 → 1 monotonically.
        assert_eq!(p.sample(tt).position, 1.0);
        assert_relative_eq!(p.sample(tt - d).position, 1.0, epsilon = 1e-9);
        let ok = (0..1000).all(|i| {
            p.sample(tt * (i + 1) as f64 / 1000.0).position
                >= p.sample(tt * i as f64 / 1000.0).position
        });
        assert!(ok);
    }
    let p32 = Trapezoidal::new(2.0f32, 0.25).unwrap();
    assert_relative_eq!(p32.acceleration(), 1.0 / (0.25 * 0.75 * 4.0));
}

#[test]
fn linear_has_velocity_steps_at_both_ends() {
    for tt in [0.5f64, 1.98889, 7.0] {
        let p = Linear::new(tt).unwrap();
        let d = 1e-9 * tt;
        assert_eq!(p.sample(-d).velocity, 0.0);
        assert_relative_eq!(p.sample(d).velocity, 1.0 / tt);
        assert_relative_eq!(p.sample(tt - d).velocity, 1.0 / tt);
        assert_eq!(p.sample(tt + d).velocity, 0.0);
        assert!(p.peak_acceleration().is_infinite() && p.peak_jerk().is_infinite());
        let any: AnyProfile<f64> = p.into();
        assert!(!any.satisfies_eq10());
    }
    let p = Linear::new(2.0f32).unwrap();
    assert_eq!(p.sample(1.0).velocity, 0.5);
}

#[test]
fn bad_parameters_never_panic_or_give_nan() {
    let bads = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for b in bads {
        assert!(matches!(
            PaperSCurve::new(b, 0.3),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            PaperSCurve::new(8.0, b),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            PaperSCurve::from_period(b, 0.1),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            PaperSCurve::from_period(2.0, b),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            JerkLimits::new(b, 1.0, 1.0),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            JerkLimits::new(1.0, b, 1.0),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            JerkLimits::new(1.0, 1.0, b),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            Trapezoidal::new(b, 0.2),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            Trapezoidal::new(1.0, b),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            Linear::new(b),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            Quintic::new(b),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            Septic::new(b),
            Err(Error::InvalidParameter { .. })
        ));
        let q = Quintic::new(1.0).unwrap();
        assert!(matches!(
            q.scaled_to(b),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            AnyProfile::from(q).scaled_to(b),
            Err(Error::InvalidParameter { .. })
        ));
    }
    let lim = JerkLimits::new(1.0, 1.0, 1.0).unwrap();
    for d in [0.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            JerkLimited::new(d, lim),
            Err(Error::InvalidParameter { .. })
        ));
    }
    // Infeasible: the paper S-curve's jerk phases overshoot.
    assert!(matches!(
        PaperSCurve::new(8.0, 0.4),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        PaperSCurve::from_period(2.0, 0.3),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        Trapezoidal::new(2.0, 0.51),
        Err(Error::InvalidParameter { .. })
    ));
    // Extreme but finite parameters: an error or a finite profile, never a NaN sample.
    for (d, v, a, j) in [
        (1e-300, 1e300, 1e300, 1e300),
        (1e300, 1e-300, 1e-300, 1e-300),
        (1.0, 1e-300, 1e300, 1e300),
        (1.0, 1e300, 1e-300, 1e300),
        (1.0, 1e300, 1e300, 1e-300),
    ] {
        if let Ok(p) = JerkLimits::new(v, a, j).and_then(|l| JerkLimited::new(d, l)) {
            for i in 0..=10 {
                let s = p.sample(p.duration() * i as f64 / 10.0);
                assert!(
                    s.position.is_finite() && s.velocity.is_finite(),
                    "{d} {v} {a} {j}"
                );
                assert!(s.acceleration.is_finite() && s.jerk.is_finite());
            }
        }
    }
    for (a, ta) in [(1e-300, 1e-300), (1e300, 1e-100), (1e-300, 1.0)] {
        if let Ok(p) = PaperSCurve::<f64>::new(a, ta) {
            let s = p.sample(p.duration() * 0.5);
            assert!(s.position.is_finite() && s.velocity.is_finite());
        }
    }
    assert!(PaperSCurve::from_period(1e-300, 0.1).is_err());
}

#[test]
fn nan_time_samples_are_the_start_state() {
    let lim = JerkLimits::new(1.0, 1.0, 1.0).unwrap();
    let all: [AnyProfile<f64>; 6] = [
        PaperSCurve::new(8.0, 0.3).unwrap().into(),
        JerkLimited::new(1.0, lim).unwrap().into(),
        Trapezoidal::new(1.0, 0.2).unwrap().into(),
        Linear::new(1.0).unwrap().into(),
        Quintic::new(1.0).unwrap().into(),
        Septic::new(1.0).unwrap().into(),
    ];
    let rest = ProfileSample {
        position: 0.0,
        velocity: 0.0,
        acceleration: 0.0,
        jerk: 0.0,
    };
    for p in all {
        assert_eq!(p.sample(f64::NAN), rest);
        assert_eq!(p.scaled_to(2.0).unwrap().sample(f64::NAN), rest);
        let tr =
            AttitudeTrajectory::new(Attitude::zero(), Attitude::new(0.1, 0.2, 0.3), p).unwrap();
        assert_eq!(tr.sample(f64::NAN).attitude, Attitude::zero());
        assert_eq!(tr.sample(f64::NAN).rate, Attitude::zero());
    }
}

#[test]
fn attitude_trajectory_f32_and_f64() {
    let e_f = Attitude::<f64>::from_degrees([0.0, 5.0, 0.0]);
    let e_a = Attitude::<f64>::from_degrees([5.0, 18.0, 10.0]);
    let tr = AttitudeTrajectory::new(e_f, e_a, PaperSCurve::new(8.0, 0.3).unwrap()).unwrap();
    let mid = tr.sample(0.5 * tr.duration());
    assert_relative_eq!(
        mid.attitude.to_vector(),
        ((e_f + e_a) * 0.5).to_vector(),
        epsilon = 1e-14
    );
    assert_eq!(tr.sample(tr.duration()).attitude, e_a);
    let e_f = Attitude::<f32>::from_degrees([0.0, 5.0, 0.0]);
    let e_a = Attitude::<f32>::from_degrees([5.0, 18.0, 10.0]);
    let tr = AttitudeTrajectory::new(e_f, e_a, PaperSCurve::new(8.0f32, 0.3).unwrap()).unwrap();
    assert_eq!(tr.sample(tr.duration()).attitude, e_a);
    assert_relative_eq!(
        tr.peak_rates().roll,
        10f32.to_radians() * 0.72,
        epsilon = 1e-6
    );
}

/// Inside every segment between the knots, the acceleration changes no faster than
/// `peak_jerk_between_knots` says (differenced at 4000 points a segment, scaled and not): zero
/// for the trapezoid and the linear baseline, whose `s''` only jumps at the knots, and the peak
/// jerk for the smooth profiles; the trapezoid's acceleration does jump at its inner knots.
#[test]
fn the_jerk_between_knots_bounds_each_segment() {
    let limits = JerkLimits::new(1.5, 4.0, 30.0).unwrap();
    let profiles = [
        AnyProfile::from(Quintic::new(1.3).unwrap()),
        AnyProfile::from(Septic::new(0.7).unwrap()),
        AnyProfile::from(PaperSCurve::new(2.0, 0.5).unwrap()),
        AnyProfile::from(JerkLimited::new(1.0, limits).unwrap()),
        AnyProfile::from(Trapezoidal::new(2.0, 0.25).unwrap()),
        AnyProfile::from(Linear::new(1.5).unwrap()),
    ];
    for profile in profiles {
        check_segments(&profile, &format!("{profile:?}"));
        check_segments(
            &profile.scaled_to(0.8).unwrap(),
            &format!("{profile:?} at 0.8 s"),
        );
    }
    let trapezoid = Trapezoidal::<f64>::new(2.0, 0.25).unwrap();
    assert_eq!(trapezoid.peak_jerk_between_knots(), 0.0);
    assert_eq!(
        Linear::<f64>::new(1.0).unwrap().peak_jerk_between_knots(),
        0.0
    );
    let k = trapezoid.knots();
    let jump = trapezoid
        .sample(k.as_slice()[1] * (1.0 + 1e-9))
        .acceleration
        - trapezoid
            .sample(k.as_slice()[1] * (1.0 - 1e-9))
            .acceleration;
    assert!(jump.abs() > 1.0, "{jump}");
    let quintic = Quintic::<f64>::new(1.3).unwrap();
    assert_eq!(quintic.peak_jerk_between_knots(), quintic.peak_jerk());
}

fn check_segments<P: Profile<f64>>(p: &P, name: &str) {
    let bound = p.peak_jerk_between_knots();
    assert!(bound.is_finite(), "{name}");
    let knots = p.knots();
    for w in knots.as_slice().windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = 4000;
        let h = (b - a) / f64::from(n);
        let mut worst = 0.0f64;
        for k in 1..n {
            let t = a + h * f64::from(k);
            let d = (p.sample(t + h / 4.0).acceleration - p.sample(t - h / 4.0).acceleration)
                / (h / 2.0);
            worst = worst.max(d.abs());
        }
        let scale = p.peak_acceleration().min(1e12) / (b - a);
        assert!(
            worst <= bound * (1.0 + 1e-6) + 1e-9 * scale,
            "{name}: {worst} above {bound} in [{a}, {b}]"
        );
    }
}
