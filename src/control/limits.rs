//! The last guard before the servos: one joint's command held to its angle, rate and
//! acceleration limits, whatever the mapping asked for.
//!
//! Without an acceleration limit a joint may move to any angle within `max_rate · dt` of its last
//! command. With one (`max_acceleration = Some(a)`), the commanded motion is second order: the
//! joint's commanded velocity `v` changes by at most `a · dt` per step, and it is chosen to
//! follow the target without overshooting a step in it,
//!
//! ```text
//! g      = q* − q₀ − v* · dt                   the gap left if the joint moved at the target's rate v*
//! v_want = v* + sign(g) · max(b(|g|), min(|g| / dt, a·dt))
//! v      = clamp(v_want, v₀ − a·dt, v₀ + a·dt), then clamp(±max_rate),
//!          and no faster towards an angle limit d away than b(d)
//! q      = clamp(q₀ + v · dt, min, max)
//! ```
//!
//! where `b(d) = 2d / (dt + √(dt² + 2d/a))` is the highest speed from which a joint that moves
//! `b·dt` this step can still stop within `d`, however long the following steps are (the
//! step-size-robust form of `√(2ad)`).
//! On a plan whose own accelerations respect `a` the gap stays at rounding level, so the plan is
//! followed exactly; a jump in the target (a correction, a fallback, a bad reading) is turned into
//! a ramp. The priority is angle limits, then the rate limit, then the acceleration limit: when
//! they conflict (only possible from a state the limits did not produce), the angle limit wins.

use crate::robot::JointLimits;
use crate::scalar::{c, Real};

/// One joint's limited command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Limited<T> {
    /// The commanded angle (rad).
    pub angle: T,
    /// The commanded rate (rad/s): the feed-forward rate, or with an acceleration limit the
    /// velocity the command actually moves at.
    pub rate: T,
    /// `true` when a limit changed what was asked for.
    pub clamped: bool,
}

/// Limits joint `l`'s command `want` (angle, feed-forward rate) against its last command
/// `(q0, v0)` written `dt` seconds ago. Non-finite wants hold the last angle at zero rate.
pub(crate) fn limit_joint<T: Real>(
    l: &JointLimits<T>,
    (q0, v0): (T, T),
    (want, want_rate): (T, T),
    dt: T,
) -> Limited<T> {
    let target = if want.is_finite() { want } else { q0 };
    let target = target.clamp(l.min, l.max);
    let rate = if want_rate.is_finite() {
        want_rate.clamp(-l.max_rate, l.max_rate)
    } else {
        T::zero()
    };
    match l.max_acceleration {
        Some(a) if dt > T::zero() => second_order(l, a, (q0, v0), (target, rate), dt, want),
        // No time has passed: neither the angle nor the velocity can change.
        Some(_) => Limited {
            angle: q0,
            rate: v0,
            clamped: q0 != want || v0 != want_rate,
        },
        None => {
            let reach = l.max_rate * dt;
            let angle = target.clamp(q0 - reach, q0 + reach).clamp(l.min, l.max);
            Limited {
                angle,
                rate,
                clamped: angle != want || rate != want_rate,
            }
        }
    }
}

fn second_order<T: Real>(
    l: &JointLimits<T>,
    a: T,
    (q0, v0): (T, T),
    (target, target_rate): (T, T),
    dt: T,
    want: T,
) -> Limited<T> {
    let gap = target - q0 - target_rate * dt;
    // A gap that one step can close and the next can stop from is closed at once; a larger one
    // is approached no faster than it can be braked for.
    let close = approach_speed(gap.abs(), a, dt).max((gap.abs() / dt).min(a * dt));
    let v_want = target_rate + if gap < T::zero() { -close } else { close };
    // Brake ahead of the angle limits.
    let up = approach_speed((l.max - q0).max(T::zero()), a, dt);
    let down = approach_speed((q0 - l.min).max(T::zero()), a, dt);
    let v = v_want
        .clamp(-down, up)
        .clamp(v0 - a * dt, v0 + a * dt)
        .clamp(-l.max_rate, l.max_rate);
    let free = q0 + v * dt;
    let angle = free.clamp(l.min, l.max);
    // The velocity carried to the next step is the one chosen, not (angle − q0)/dt: in f32 at a
    // high loop rate a·dt² can be below one ulp of the angle, and a velocity rebuilt from the
    // rounded step could then never change (found in review: a joint frozen at 10 kHz). Only a
    // step the angle limits cut short moves slower.
    let rate = if angle == free { v } else { (angle - q0) / dt };
    let rate = rate.clamp(-l.max_rate, l.max_rate);
    // Rounding aside, an unclamped step lands on the target.
    let tol = c::<T>(64.0) * T::default_epsilon() * (T::one() + want.abs());
    let on_target = (angle - want).abs() <= tol; // false for a NaN want
    Limited {
        angle,
        rate,
        clamped: !on_target,
    }
}

/// The highest speed at which a joint can head for a point `d` away (`d ≥ 0`) this step and
/// still stop at it: moving `v·dt` now and braking at `a` afterwards needs
/// `v·dt + v²/(2a) ≤ d`, so `v = 2d / (dt + √(dt² + 2d/a))`.
///
/// This condition holds again at the next step whatever its length `dt'`, by slowing to
/// `v − a·dt'` (`v'·dt' + v'²/(2a) = v²/(2a) − a·dt'²/2 ≤ d − v·dt`), so an irregular control
/// loop never meets an angle limit it can no longer brake for. The form has no power of `dt` that
/// could overflow, and it tends to the continuous `√(2ad)` as `dt → 0`.
fn approach_speed<T: Real>(d: T, a: T, dt: T) -> T {
    c::<T>(2.0) * d / (dt + (dt * dt + c::<T>(2.0) * d / a).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(a: Option<f64>) -> JointLimits<f64> {
        JointLimits {
            min: -1.0,
            max: 1.0,
            max_rate: 2.0,
            max_acceleration: a,
        }
    }

    #[test]
    fn rate_only_limits_the_step() {
        let l = limits(None);
        let r = limit_joint(&l, (0.0, 0.0), (0.5, 9.0), 0.01);
        assert_eq!(r.angle, 0.02);
        assert_eq!(r.rate, 2.0);
        assert!(r.clamped);
        let r = limit_joint(&l, (0.0, 0.0), (0.01, 1.0), 0.01);
        assert_eq!((r.angle, r.rate, r.clamped), (0.01, 1.0, false));
        let r = limit_joint(&l, (0.3, 0.0), (f64::NAN, f64::NAN), 0.01);
        assert_eq!((r.angle, r.rate), (0.3, 0.0));
    }

    #[test]
    fn a_step_in_the_target_becomes_a_ramp_without_overshoot() {
        let (a, dt) = (5.0, 0.002);
        let l = limits(Some(a));
        let (mut q, mut v) = (0.0, 0.0);
        let mut peak = 0.0f64;
        for _ in 0..2000 {
            let r = limit_joint(&l, (q, v), (0.5, 0.0), dt);
            assert!(
                (r.rate - v).abs() <= a * dt * (1.0 + 1e-9),
                "{} -> {}",
                v,
                r.rate
            );
            assert!(r.rate.abs() <= 2.0 + 1e-12);
            (q, v) = (r.angle, r.rate);
            peak = peak.max(q);
        }
        assert!((q - 0.5).abs() < 1e-9, "{q}");
        assert!(v.abs() < 1e-9);
        assert!(peak <= 0.5 + 1e-12, "overshoot {}", peak - 0.5);
    }

    #[test]
    fn a_smooth_target_is_followed_exactly() {
        let (a, dt) = (5.0, 0.001);
        let l = limits(Some(a));
        // q*(t) = 0.4 sin t: acceleration at most 0.4, well inside a.
        let (mut q, mut v) = (0.0, 0.4);
        for k in 1..3000 {
            let t = k as f64 * dt;
            let r = limit_joint(&l, (q, v), (0.4 * t.sin(), 0.4 * t.cos()), dt);
            assert!(!r.clamped, "clamped at {t}");
            assert!((r.angle - 0.4 * t.sin()).abs() < 1e-12);
            (q, v) = (r.angle, r.rate);
        }
    }

    /// f32 at 10 kHz: a·dt² = 4e-8 is below one ulp of the angle (1.2e-7 near 1.5 rad), yet the
    /// joint ramps to its target, and its velocity never changes faster than the limit.
    #[test]
    fn f32_at_a_high_loop_rate_still_moves() {
        let (a, dt) = (4.0f32, 1e-4f32);
        let l = JointLimits {
            min: -2.5f32,
            max: 2.5,
            max_rate: 5.0,
            max_acceleration: Some(a),
        };
        let (mut q, mut v) = (1.5f32, 0.0f32);
        for _ in 0..30_000 {
            let r = limit_joint(&l, (q, v), (2.0, 0.0), dt);
            assert!((r.rate - v).abs() <= a * dt * 1.001, "{} -> {}", v, r.rate);
            (q, v) = (r.angle, r.rate);
        }
        assert!((q - 2.0).abs() < 1e-4, "stuck at {q}");
        // Following a slow sine from its own velocity stays on it.
        let (mut q, mut v) = (1.5f32, 0.2f32);
        let mut worst = 0.0f32;
        for k in 1..30_000 {
            let t = k as f32 * dt;
            let r = limit_joint(&l, (q, v), (1.5 + 0.2 * t.sin(), 0.2 * t.cos()), dt);
            (q, v) = (r.angle, r.rate);
            worst = worst.max((q - (1.5 + 0.2 * t.sin())).abs());
        }
        assert!(worst < 1e-4, "drifted {worst} rad");
    }

    #[test]
    fn the_rate_limit_holds_to_the_last_bit() {
        let l = limits(Some(5.0));
        for k in 0..10_000 {
            let dt = 1e-7 * (1.0 + k as f64 * 1e-3);
            let r = limit_joint(&l, (0.3, 2.0), (0.9, 2.0), dt);
            assert!(r.rate.abs() <= l.max_rate, "{} at dt = {dt}", r.rate);
        }
    }

    #[test]
    fn it_brakes_before_an_angle_limit() {
        let (a, dt) = (5.0, 0.001);
        let l = limits(Some(a));
        // Asked to go past the upper limit at full rate: it stops at the limit, and never
        // decelerates harder than a.
        let (mut q, mut v) = (0.0, 0.0);
        for _ in 0..3000 {
            let r = limit_joint(&l, (q, v), (5.0, 2.0), dt);
            assert!((r.rate - v).abs() <= a * dt * (1.0 + 1e-9));
            assert!(r.angle <= 1.0);
            (q, v) = (r.angle, r.rate);
        }
        assert!((q - 1.0).abs() < 1e-6, "{q}");
    }

    /// With no time passed an acceleration-limited joint holds its last command; that is a
    /// clamp only when the command asked for something else (another angle or another rate).
    #[test]
    fn no_time_holds_the_last_command() {
        let l = limits(Some(5.0));
        let held = limit_joint(&l, (0.3, 0.5), (0.3, 0.5), 0.0);
        assert_eq!(
            held,
            Limited {
                angle: 0.3,
                rate: 0.5,
                clamped: false
            }
        );
        for want in [(0.4, 0.5), (0.3, 0.6)] {
            let r = limit_joint(&l, (0.3, 0.5), want, 0.0);
            assert_eq!((r.angle, r.rate, r.clamped), (0.3, 0.5, true), "{want:?}");
        }
    }

    /// A joint found just past its angle limit (a state the limits did not produce) and still
    /// moving outwards is put back on the limit, and its rate is the step it took back: inwards.
    #[test]
    fn a_joint_past_its_limit_steps_back_onto_it() {
        let (a, dt) = (1.0, 0.01);
        let l = limits(Some(a));
        let r = limit_joint(&l, (1.001, 1.0), (1.5, 1.0), dt);
        assert_eq!(r.angle, 1.0);
        approx::assert_relative_eq!(r.rate, -0.1, epsilon = 1e-9);
        assert!(r.clamped);
    }
}
