//! The halving driver shared by the proofs over `x ∈ [0, 1]` whose intervals are each
//! decided on their own (the air feet's height, the stability margin): equal starting
//! intervals, each halved depth first, left half first, until it is proven, its check finds a
//! violation, or it can no longer be halved. Nothing is allocated: the pending halves live on
//! an array as deep as the halving can go.

use crate::planner::certify::MIN_WIDTH;
use crate::scalar::{c, Real};

/// How deep the pending halves can stack: an interval of width at most 1 is halved below
/// [`MIN_WIDTH`] (10⁻⁹ > 2⁻³⁰) in 30 steps, and the stack holds at most one more than the depth.
const STACK: usize = 48;

/// What a check decides about one interval.
pub(crate) enum Verdict<E> {
    /// The claim holds everywhere on the interval.
    Proven,
    /// The claim could not be shown on the whole interval: it is halved, or, when it cannot be
    /// halved any more, the proof fails with this error.
    Unproven(E),
}

/// Runs `check(a, b)` on `start` equal intervals of `[0, 1]` and on the halves of every
/// interval it does not prove. A check's `Err` (a violation found) ends the proof at once;
/// an unproven interval narrower than [`MIN_WIDTH`], or one found after `start + budget`
/// intervals have been looked at, ends it with the check's error. Returns how many intervals
/// were looked at.
pub(crate) fn prove_by_halving<T: Real, E>(
    start: usize,
    budget: usize,
    mut check: impl FnMut(T, T) -> Result<Verdict<E>, E>,
) -> Result<usize, E> {
    let n: T = c(start as f64);
    let two: T = c(2.0);
    let min_width: T = c(MIN_WIDTH);
    let mut stack = [(T::zero(), T::zero()); STACK];
    let mut visits = 0usize;
    for k in 0..start {
        let mut depth = 1;
        stack[0] = (c::<T>(k as f64) / n, c::<T>((k + 1) as f64) / n);
        while depth > 0 {
            depth -= 1;
            visits += 1;
            let (a, b) = stack[depth];
            if let Verdict::Unproven(e) = check(a, b)? {
                if b - a < min_width || depth + 2 > STACK || visits > start + budget {
                    return Err(e);
                }
                let m = (a + b) / two;
                stack[depth] = (m, b);
                stack[depth + 1] = (a, m);
                depth += 2;
            }
        }
    }
    Ok(visits)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Proves `f(x) > 0` on `[0, 1]` from `f`'s values at the midpoints and a Lipschitz bound.
    fn positive(f: impl Fn(f64) -> f64, lip: f64, start: usize) -> Result<usize, f64> {
        prove_by_halving(start, 1 << 12, |a: f64, b: f64| {
            let m = (a + b) / 2.0;
            let v = f(m);
            if v <= 0.0 {
                return Err(m);
            }
            Ok(if v - lip * (b - a) / 2.0 > 0.0 {
                Verdict::Proven
            } else {
                Verdict::Unproven(m)
            })
        })
    }

    #[test]
    fn intervals_are_visited_left_to_right_and_halved_only_where_unproven() {
        let mut seen = Vec::new();
        let visits = prove_by_halving(2, 16, |a: f64, b: f64| {
            seen.push((a, b));
            // Only the interval [0, 0.5] is unproven, once.
            Ok::<_, ()>(if (a, b) == (0.0, 0.5) {
                Verdict::Unproven(())
            } else {
                Verdict::Proven
            })
        });
        assert_eq!(visits, Ok(4));
        assert_eq!(seen, [(0.0, 0.5), (0.0, 0.25), (0.25, 0.5), (0.5, 1.0)]);
    }

    #[test]
    fn a_proof_needs_as_many_intervals_as_its_bound_asks() {
        // f(x) = x + 0.1 with the (loose) Lipschitz bound 2: an interval of half-width h is
        // proven where f at its midpoint exceeds 2h, so only the first interval is halved.
        let visits = positive(|x| x + 0.1, 2.0, 4).unwrap();
        // [0, 1/4] is not proven (0.225 − 0.25 < 0), its halves are: 4 + 2.
        assert_eq!(visits, 6);
    }

    #[test]
    fn a_violation_ends_the_proof_where_it_is_found() {
        assert_eq!(positive(|x| x - 0.5, 1.0, 4), Err(0.125));
    }

    #[test]
    fn a_claim_that_holds_only_to_rounding_is_refused_at_the_width_floor() {
        // f touches 0 at 1/3 (not a dyadic point, so no midpoint lands on it): every interval
        // around it stays unproven until it is narrower than MIN_WIDTH.
        let r = positive(|x| (x - 1.0 / 3.0).abs() + 1e-12, 1.0, 1);
        let m = r.unwrap_err();
        assert!((m - 1.0 / 3.0).abs() < 1e-8, "{m}");
    }

    #[test]
    fn the_budget_bounds_the_intervals_looked_at() {
        let mut visits = 0;
        let r = prove_by_halving(1, 8, |_: f64, _: f64| {
            visits += 1;
            Ok::<_, usize>(Verdict::Unproven(visits))
        });
        // Past 1 + 8 intervals the next unproven one ends the proof.
        assert_eq!(r, Err(10));
    }
}
