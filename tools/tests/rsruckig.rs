//! The jerk-limited profile against `rsruckig`, which is proven time-optimal: single-axis
//! durations and samples, phase synchronisation on three axes, and the one problem where the two
//! disagree on purpose. Run with `cargo test -p hexapose-tools --test rsruckig`.

use approx::assert_relative_eq;
use hexapose::{JerkLimited, JerkLimits, Profile};

/// xorshift64*: a deterministic stream for the rsruckig comparison.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(lo.log10() + self.next() * (hi.log10() - lo.log10()))
    }
}

/// The jerk-limited profile is time-optimal: on thousands of random rest-to-rest problems its
/// duration equals rsruckig's (which is proven time-optimal) to 1e-9 relative, and the sampled
/// positions agree.
#[test]
fn jerk_limited_matches_rsruckig() {
    use rsruckig::prelude::*;
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut traj = Trajectory::new(None);
    let mut pos = DataArrayOrVec::new(None, 0.0);
    let mut vel = DataArrayOrVec::new(None, 0.0);
    let mut cases = [0usize; 4];
    let n = 4000;
    for case in 0..n {
        let sign = if rng.next() < 0.5 { -1.0 } else { 1.0 };
        let d = sign * rng.log_uniform(1e-2, 10.0);
        let v = rng.log_uniform(0.05, 5.0);
        let a = rng.log_uniform(0.05, 50.0);
        let j = rng.log_uniform(0.05, 500.0);
        let ours = JerkLimited::new(d, JerkLimits::new(v, a, j).unwrap()).unwrap();
        let mut input = InputParameter::new(None);
        input.current_position[0] = 0.0;
        input.target_position[0] = d;
        input.max_velocity[0] = v;
        input.max_acceleration[0] = a;
        input.max_jerk[0] = j;
        otg.calculate(&input, &mut traj).unwrap_or_else(|e| {
            panic!("rsruckig failed on case {case} ({d}, {v}, {a}, {j}): {e:?}")
        });
        let tt = traj.get_duration();
        assert!(
            (ours.duration() - tt).abs() <= 1e-9 * tt,
            "case {case}: d={d} v={v} a={a} j={j}: ours {} vs rsruckig {tt}",
            ours.duration()
        );
        let reached_v = (ours.reached_velocity() - v).abs() <= 1e-12 * v;
        let reached_a = ours.acceleration_time() > 0.0;
        cases[usize::from(reached_v) * 2 + usize::from(reached_a)] += 1;
        for i in 0..=16 {
            let t = tt * i as f64 / 16.0;
            traj.at_time(
                t,
                &mut Some(&mut pos),
                &mut Some(&mut vel),
                &mut None,
                &mut None,
                &mut None,
            );
            let s = ours.sample_real(t);
            assert!(
                (s.position - pos[0]).abs() <= 1e-8 * d.abs(),
                "case {case} t={t}: {} vs {}",
                s.position,
                pos[0]
            );
            assert!((s.velocity - vel[0]).abs() <= 1e-7 * v, "case {case} t={t}");
        }
    }
    // Every closed-form case was exercised.
    assert!(
        cases.iter().all(|&c| c > n / 50),
        "cases (neither, a, v, both): {cases:?}"
    );
}

/// The synchronised profile agrees with rsruckig's phase synchronisation when one axis is
/// binding in every derivative (here: equal limits on every axis). When different axes bind
/// different derivatives, the straight-line optimum is slower than the time-synchronised one
/// (see `JerkLimited::synchronized`), and rsruckig's phase synchronisation may fall back to
/// time synchronisation, which bends the path; those problems are not compared.
#[test]
fn synchronized_matches_rsruckig_phase_sync() {
    use rsruckig::prelude::*;
    let mut otg = Ruckig::<3, ThrowErrorHandler>::new(None, 0.001);
    let mut rng = Rng(12345);
    let mut traj = Trajectory::new(None);
    let mut pos = DataArrayOrVec::new(None, 0.0);
    for case in 0..1000 {
        let v = rng.log_uniform(0.05, 5.0);
        let a = rng.log_uniform(0.05, 50.0);
        let j = rng.log_uniform(0.05, 500.0);
        let lim = JerkLimits::new(v, a, j).unwrap();
        let d = [
            rng.log_uniform(1e-2, 10.0),
            -rng.log_uniform(1e-2, 10.0),
            rng.log_uniform(1e-2, 10.0),
        ];
        let ours = JerkLimited::synchronized(&d, &[lim; 3]).unwrap();
        let mut input = InputParameter::new(None);
        input.synchronization = Synchronization::Phase;
        for (k, &dk) in d.iter().enumerate() {
            input.target_position[k] = dk;
            input.max_velocity[k] = v;
            input.max_acceleration[k] = a;
            input.max_jerk[k] = j;
        }
        otg.calculate(&input, &mut traj).unwrap();
        let tt = traj.get_duration();
        assert!(
            (ours.duration() - tt).abs() <= 1e-9 * tt,
            "case {case}: ours {} vs rsruckig {tt}",
            ours.duration()
        );
        for i in 0..=8 {
            let t = tt * i as f64 / 8.0;
            traj.at_time(
                t,
                &mut Some(&mut pos),
                &mut None,
                &mut None,
                &mut None,
                &mut None,
            );
            let s = ours.sample(t).position;
            for k in 0..3 {
                assert!(
                    (d[k] * s - pos[k]).abs() <= 1e-8 * d[k].abs(),
                    "case {case} t={t} axis {k}"
                );
            }
        }
    }
}

/// Where the two disagree on purpose: axis 0 alone is speed bound (10.2 s), axis 1 alone jerk
/// bound (4 s). rsruckig finishes both in 10.2 s, but only by giving the axes different time
/// laws, so the path in joint space bends. No single time law can do it (it would need
/// |s'| ≤ 0.1 and |s'''| ≤ 0.5 at once), and the straight-line optimum takes 10 + 2·√0.2 s.
#[test]
fn synchronized_keeps_the_path_straight_where_rsruckig_bends_it() {
    use rsruckig::prelude::*;
    let lim = [
        JerkLimits::new(0.1, 10.0, 10.0).unwrap(),
        JerkLimits::new(100.0, 100.0, 0.5).unwrap(),
    ];
    let ours = JerkLimited::synchronized(&[1.0, 1.0], &lim).unwrap();
    assert_relative_eq!(ours.duration(), 10.0 + 2.0 * 0.2f64.sqrt(), epsilon = 1e-12);
    let mut otg = Ruckig::<2, ThrowErrorHandler>::new(None, 0.001);
    let mut input = InputParameter::new(None);
    input.synchronization = Synchronization::Phase;
    for (k, l) in lim.iter().enumerate() {
        input.target_position[k] = 1.0;
        input.max_velocity[k] = l.velocity;
        input.max_acceleration[k] = l.acceleration;
        input.max_jerk[k] = l.jerk;
    }
    let mut traj = Trajectory::new(None);
    otg.calculate(&input, &mut traj).unwrap();
    assert_relative_eq!(traj.get_duration(), 10.2, epsilon = 1e-9);
    let mut pos = DataArrayOrVec::new(None, 0.0);
    let bend = (1..20)
        .map(|i| {
            let t = 10.2 * i as f64 / 20.0;
            traj.at_time(
                t,
                &mut Some(&mut pos),
                &mut None,
                &mut None,
                &mut None,
                &mut None,
            );
            (pos[0] - pos[1]).abs()
        })
        .fold(0.0, f64::max);
    assert!(
        bend > 1e-3,
        "rsruckig kept the axes proportional (bend {bend})"
    );
    // Our profile is within both axes' limits.
    for l in &lim {
        assert!(ours.peak_velocity() <= l.velocity * (1.0 + 1e-12));
        assert!(ours.peak_acceleration() <= l.acceleration * (1.0 + 1e-12));
        assert!(ours.peak_jerk() <= l.jerk * (1.0 + 1e-12));
    }
}
