//! Extrema of a sampled function: every local minimum of the samples, bracketed by its
//! neighbours and refined by Brent's method (parabolic steps, golden-section steps as fallback).
//!
//! The planner finds peaks (joint rates, as minima of `−|q̇|`) and troughs (joint-limit
//! clearances) along a path by sampling it, and the true extremum can lie between two samples.
//! Refining only around the *lowest sample* is not enough: when a function has two troughs of
//! nearly equal depth, the deeper one can be the one whose samples happened to land higher. (CI
//! found one: a femur rate with two humps, at τ ≈ 0.30 and τ ≈ 0.70, whose true peaks differ by
//! 2.5·10⁻⁵; the grid favoured the lower hump, and the shortest period came out that much too
//! short.) So [`Troughs`] keeps every local minimum of the samples, the `K` deepest by sample
//! value, and [`Troughs::refine`] searches each bracket.

use crate::scalar::{c, Real};

/// A bracket of a minimum: three points `(x, f(x))` with `lo.0 ≤ mid.0 ≤ hi.0` and `mid` the
/// lowest of the three, so that a minimum of `f` lies in `[lo.0, hi.0]`. `mid` may coincide with
/// an end when the lowest sample is at the end of the range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bracket<T> {
    pub(crate) lo: (T, T),
    pub(crate) mid: (T, T),
    pub(crate) hi: (T, T),
}

/// Brent's method for the minimum of `f` in a bracket: parabolic steps through the three best
/// points where they stay inside the bracket and shrink it fast enough, golden-section steps
/// otherwise. It starts from the bracket's three points (no evaluation spent on them), stops
/// when the best point is known to within `rel·(hi − lo)` or after `max_steps` evaluations, and
/// returns `(x, f(x))` of the best point seen, the bracket's own points included.
///
/// On a smooth minimum it converges superlinearly (the parabola through the three samples is
/// already close), a handful of evaluations where golden-section search needs 28 to shrink a
/// bracket by 10⁻⁶; elsewhere it falls back to golden-section steps.
pub(crate) fn brent_min<T: Real>(
    f: impl Fn(T) -> T,
    bracket: Bracket<T>,
    rel: T,
    max_steps: usize,
) -> (T, T) {
    let golden: T = c(0.381_966_011_250_105_2); // (3 − √5)/2
    let half: T = c(0.5);
    let two: T = c(2.0);
    let Bracket { lo, mid, hi } = bracket;
    let mut best = lo;
    for p in [mid, hi] {
        if p.1 < best.1 {
            best = p;
        }
    }
    let (mut a, mut b) = (lo.0, hi.0);
    if b.partial_cmp(&a) != Some(core::cmp::Ordering::Greater) {
        return best;
    }
    let tol = (b - a) * rel;
    // x: the best point of the search; w: the second best; v: the previous w. e: the step
    // before last (a parabolic step must be shorter than half of it); d: the last step.
    let (mut x, mut fx, mut w, mut fw, mut v, mut fv, mut e, d0);
    if mid.0 > a && mid.0 < b {
        // Start from the samples: the parabola through them is the first step.
        (x, fx) = mid;
        let (near, far) = if lo.1 <= hi.1 { (lo, hi) } else { (hi, lo) };
        (w, fw, v, fv) = (near.0, near.1, far.0, far.1);
        e = b - a;
        // As if a step of half the bracket had led here, so that the second step may be
        // parabolic too.
        d0 = (b - a) * half;
    } else {
        // The lowest sample is an end. One probe a tolerance inside it says whether the
        // function still falls toward that end (then the end is the minimum, to the tolerance)
        // or rises from it, and the probe is the search's first interior point.
        let (end, other, inward) = if mid.0 >= b {
            (hi, lo, -tol)
        } else {
            (lo, hi, tol)
        };
        x = end.0 + inward;
        fx = f(x);
        if fx < best.1 {
            best = (x, fx);
        }
        if fx >= end.1 {
            return best;
        }
        (w, fw, v, fv) = (end.0, end.1, other.0, other.1);
        e = b - a;
        d0 = (b - a) * half;
    }
    let mut d = d0;
    for _ in 0..max_steps {
        let m = (a + b) * half;
        if (x - m).abs() <= two * tol - (b - a) * half {
            break;
        }
        let mut parabolic = false;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = two * (q - r);
            if q > T::zero() {
                p = -p;
            } else {
                q = -q;
            }
            if p.abs() < (half * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                if d.abs() < tol {
                    // The parabola's vertex is within the tolerance of the best point: on a
                    // smooth minimum its value is then within f''·tol² of the best, so stop
                    // rather than spend steps closing the bracket around it.
                    break;
                }
                let u = x + d;
                if u - a < two * tol || b - u < two * tol {
                    d = if m >= x { tol } else { -tol };
                }
                parabolic = true;
            }
        }
        if !parabolic {
            e = if x >= m { a - x } else { b - x };
            d = golden * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else if d >= T::zero() {
            x + tol
        } else {
            x - tol
        };
        let fu = f(u);
        if fu < best.1 {
            best = (u, fu);
        }
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    best
}

/// The local minima of a sequence of samples `(x, f(x))` pushed in increasing `x`.
///
/// A sample is a local minimum when it is strictly below the sample before it (or is the first)
/// and not above the sample after it (or is the last); a flat run so counts once, at its left
/// end. The `K` minima with the lowest sample values are kept, each with the bracket
/// `[x_prev, x_next]` its true minimum lies in. Fixed size: no allocation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Troughs<T, const K: usize> {
    before: Option<(T, T)>,
    last: Option<(T, T)>,
    /// The brackets, sorted by their middle sample's value, the first `len` in use.
    brackets: [Bracket<T>; K],
    len: usize,
    /// The lowest sample pushed, `(x, value)`.
    lowest: Option<(T, T)>,
}

impl<T: Real, const K: usize> Troughs<T, K> {
    /// No samples yet.
    pub(crate) fn new() -> Self {
        Self {
            before: None,
            last: None,
            brackets: [Bracket {
                lo: (T::zero(), T::zero()),
                mid: (T::zero(), T::zero()),
                hi: (T::zero(), T::zero()),
            }; K],
            len: 0,
            lowest: None,
        }
    }

    /// Adds the next sample; `x` must exceed every `x` pushed before.
    pub(crate) fn push(&mut self, x: T, value: T) {
        // A NaN sample is never the lowest (nor, by the comparisons below, a trough).
        #[allow(clippy::eq_op)]
        let is_number = value == value;
        if is_number && self.lowest.is_none_or(|(_, v)| value < v) {
            self.lowest = Some((x, value));
        }
        if let Some((x1, v1)) = self.last {
            let fell = self.before.is_none_or(|(_, v0)| v1 < v0);
            if fell && v1 <= value {
                let mid = (x1, v1);
                self.keep(Bracket {
                    lo: self.before.unwrap_or(mid),
                    mid,
                    hi: (x, value),
                });
            }
        }
        self.before = self.last;
        self.last = Some((x, value));
    }

    /// The lowest sample pushed, `(x, value)`.
    #[cfg(test)]
    pub(crate) fn lowest(&self) -> Option<(T, T)> {
        self.lowest
    }

    /// The lowest value of `f` found by Brent's method ([`brent_min`], to `rel` of each bracket,
    /// at most `max_steps` evaluations each) in every kept bracket, counting the samples
    /// themselves and the last sample as a candidate. Returns `(x, f(x))`, or `None` when
    /// nothing was pushed.
    pub(crate) fn refine(&self, f: impl Fn(T) -> T, rel: T, max_steps: usize) -> Option<(T, T)> {
        self.refine_first(usize::MAX, f, rel, max_steps)
    }

    /// [`refine`](Self::refine) in only the `count` brackets with the lowest samples (the
    /// others keep their sampled value).
    pub(crate) fn refine_first(
        &self,
        count: usize,
        f: impl Fn(T) -> T,
        rel: T,
        max_steps: usize,
    ) -> Option<(T, T)> {
        let mut all = *self;
        if let (Some(before), Some(last)) = (self.before, self.last) {
            if last.1 < before.1 {
                all.keep(Bracket {
                    lo: before,
                    mid: last,
                    hi: last,
                });
            }
        }
        let mut best = self.lowest?;
        for bracket in &all.brackets[..all.len.min(count)] {
            let (x, v) = brent_min(&f, *bracket, rel, max_steps);
            if v < best.1 {
                best = (x, v);
            }
        }
        Some(best)
    }

    fn keep(&mut self, bracket: Bracket<T>) {
        // Insertion into the sorted, fixed-size list; a value no lower than K kept ones drops.
        let value = bracket.mid.1;
        let mut at = self.len;
        while at > 0 && value < self.brackets[at - 1].mid.1 {
            at -= 1;
        }
        if at >= K {
            return;
        }
        let end = self.len.min(K - 1);
        let mut k = end;
        while k > at {
            self.brackets[k] = self.brackets[k - 1];
            k -= 1;
        }
        self.brackets[at] = bracket;
        self.len = (self.len + 1).min(K);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bracket of `f` on `[lo, hi]` around `mid`.
    fn bracket(f: impl Fn(f64) -> f64, lo: f64, mid: f64, hi: f64) -> Bracket<f64> {
        Bracket {
            lo: (lo, f(lo)),
            mid: (mid, f(mid)),
            hi: (hi, f(hi)),
        }
    }

    #[test]
    fn refining_the_first_brackets_leaves_the_others_at_their_samples() {
        // Two troughs: the deeper one's sample at x = 0.5 is the higher of the two sampled
        // minima, so refining only the first bracket misses it, and refining both finds it.
        let f = |x: f64| {
            let a = (x - 0.2) * (x - 0.2) * 40.0 - 1.0;
            let b = (x - 0.56) * (x - 0.56) * 400.0 - 1.5;
            a.min(b)
        };
        let mut t = Troughs::<f64, 4>::new();
        for k in 0..=10 {
            let x = f64::from(k) / 10.0;
            t.push(x, f(x));
        }
        let (_, lowest_sample) = t.lowest().unwrap();
        let (_, first) = t.refine_first(1, f, 1e-6, 100).unwrap();
        let (x, all) = t.refine(f, 1e-6, 100).unwrap();
        assert!(first <= lowest_sample && first > -1.2, "{first}");
        assert!(
            (x - 0.56).abs() < 1e-4 && (all + 1.5).abs() < 1e-9,
            "{x} {all}"
        );
        assert_eq!(t.refine_first(0, f, 1e-6, 100), Some(t.lowest().unwrap()));
    }

    #[test]
    fn brent_finds_a_smooth_minimum_in_few_steps() {
        use core::cell::Cell;
        type Case = (fn(f64) -> f64, f64);
        let smooth: [Case; 3] = [
            (|x| (x - 0.3) * (x - 0.3) + 1.0, 0.3),
            (
                |x| -(3.0 * x + 0.2).sin(),
                (core::f64::consts::FRAC_PI_2 - 0.2) / 3.0,
            ),
            (|x| (x - 0.55).powi(4) + (x - 0.55).powi(2), 0.55),
        ];
        for (f, at) in smooth {
            let n = Cell::new(0);
            let counted = |x: f64| {
                n.set(n.get() + 1);
                f(x)
            };
            let (x, fx) = brent_min(counted, bracket(f, 0.0, 0.5, 1.0), 1.4e-6, 100);
            assert!((x - at).abs() < 3e-6, "{x} against {at}");
            assert!((fx - f(at)).abs() < 1e-11);
            // Golden-section search needs 28 steps for 1.4·10⁻⁶ of the bracket.
            assert!(n.get() <= 10, "{} evaluations", n.get());
        }
    }

    /// The search returns the best point it saw, the bracket's own included: on functions whose
    /// minimum is at either end, inside, or where the parabola misleads it, the returned value is
    /// the lowest of every evaluation and of the bracket, and the returned `x` was one of them.
    #[test]
    fn brent_returns_the_best_point_it_saw() {
        use core::cell::RefCell;
        let fs: [fn(f64) -> f64; 6] = [
            |x| x,
            |x| -x,
            |x| (x - 0.3) * (x - 0.3),
            |x| (x - 0.9) * (x - 0.9) - 0.1 * (13.0 * x).sin(),
            |x| (17.0 * x).sin().abs() + 0.2 * x,
            |x| if x < 0.61 { 1.0 - x } else { 0.2 + x },
        ];
        for f in fs {
            for mid in [0.0, 0.4, 1.0] {
                for steps in [0, 1, 2, 5, 30] {
                    let b = bracket(f, 0.0, mid, 1.0);
                    let seen = RefCell::new(std::vec![b.lo, b.mid, b.hi]);
                    let logged = |x: f64| {
                        let v = f(x);
                        seen.borrow_mut().push((x, v));
                        v
                    };
                    let (x, v) = brent_min(logged, b, 1e-6, steps);
                    let seen = seen.into_inner();
                    let lowest = seen.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
                    assert_eq!(v, lowest, "mid {mid}, {steps} steps: {seen:?}");
                    assert!(seen.contains(&(x, v)));
                    assert!(
                        seen.len() <= 3 + steps + 1,
                        "at most one evaluation per step"
                    );
                }
            }
        }
    }

    /// A bracket whose lowest sample is an end, with the function still falling there, costs
    /// one probe: the end is the minimum.
    #[test]
    fn an_end_minimum_costs_one_probe() {
        use core::cell::Cell;
        let n = Cell::new(0);
        let counted = |x: f64| {
            n.set(n.get() + 1);
            -x
        };
        let (x, v) = brent_min(counted, bracket(|x| -x, 0.9, 1.0, 1.0), 1e-4, 30);
        assert_eq!((x, v), (1.0, -1.0));
        assert_eq!(n.get(), 1);
        // Rising into the bracket from its end, the search goes on and finds the dip.
        let dip = |x: f64| (x - 0.97) * (x - 0.97);
        let (x, _) = brent_min(dip, bracket(dip, 0.9, 1.0, 1.0), 1e-6, 60);
        assert!((x - 0.97).abs() < 1e-6, "{x}");
    }

    #[test]
    fn brent_keeps_the_ends() {
        let (x, _) = brent_min(|x: f64| x, bracket(|x| x, 0.2, 0.2, 1.0), 1e-6, 30);
        assert_eq!(x, 0.2);
        let (x, _) = brent_min(|x: f64| -x, bracket(|x| -x, 0.2, 1.0, 1.0), 1e-6, 30);
        assert_eq!(x, 1.0);
    }

    /// Two troughs whose true depths differ by 1e-4, with the grid favouring the shallower one:
    /// refining around the lowest sample alone finds the wrong trough.
    fn two_troughs(x: f64) -> f64 {
        let a = (x - 0.3125) * (x - 0.3125) * 40.0 - 1.0;
        let b = (x - 0.695_312_5) * (x - 0.695_312_5) * 40.0 - 1.0001;
        a.min(b)
    }

    #[test]
    fn every_trough_is_refined() {
        let n = 64;
        let mut t = Troughs::<f64, 4>::new();
        for k in 0..=n {
            let x = k as f64 / n as f64;
            t.push(x, two_troughs(x));
        }
        // The grid's lowest sample is in the shallower trough …
        let (x_low, _) = t.lowest().unwrap();
        assert!((x_low - 0.3125).abs() < 1e-12, "{x_low}");
        let step = 1.0 / n as f64;
        let near = bracket(two_troughs, x_low - step, x_low, x_low + step);
        let (_, near_lowest) = brent_min(two_troughs, near, 1e-9, 40);
        assert!(near_lowest > -1.0001 + 1e-5);
        // … and the tracker still finds the deeper one.
        let (x, v) = t.refine(two_troughs, 1e-9, 40).unwrap();
        assert!((x - 0.695_312_5).abs() < 1e-6, "{x}");
        assert!((v + 1.0001).abs() < 1e-10);
    }

    #[test]
    fn ends_and_flat_runs() {
        // Falling to the last sample: the last bracket is searched.
        let mut t = Troughs::<f64, 2>::new();
        for k in 0..=10 {
            let x = k as f64 / 10.0;
            t.push(x, -x);
        }
        let (x, v) = t.refine(|x| -x, 1e-9, 20).unwrap();
        assert_eq!((x, v), (1.0, -1.0));
        // A constant counts once, at its left end, and the answer is that constant.
        let mut t = Troughs::<f64, 2>::new();
        for k in 0..=10 {
            t.push(k as f64, 3.0);
        }
        assert_eq!(t.len, 1);
        assert_eq!(t.refine(|_| 3.0, 1e-9, 10), Some((0.0, 3.0)));
        // Nothing pushed, nothing found.
        assert_eq!(Troughs::<f64, 2>::new().refine(|x| x, 1e-9, 10), None);
    }

    #[test]
    fn a_nan_sample_is_never_the_lowest() {
        let mut t = Troughs::<f64, 2>::new();
        t.push(0.0, f64::NAN);
        t.push(0.5, 1.0);
        t.push(1.0, 2.0);
        assert_eq!(t.lowest(), Some((0.5, 1.0)));
        let mut t = Troughs::<f64, 2>::new();
        t.push(0.0, f64::NAN);
        assert_eq!(t.refine(|_| f64::NAN, 1e-9, 5), None);
    }

    /// The kept brackets are sorted by depth, each with its own trough's bracket, however the
    /// troughs arrive: a deeper one shifts the shallower ones down, and the shallowest drops
    /// when the list is full.
    #[test]
    fn the_kept_brackets_are_the_deepest_troughs_in_order() {
        let mut t = Troughs::<f64, 4>::new();
        let mut x = 0.0;
        for depth in [1.0, 5.0, 2.0, 4.0, 3.0] {
            t.push(x, 0.0);
            t.push(x + 0.5, -depth);
            x += 1.0;
        }
        t.push(x, 0.0);
        assert_eq!(t.len, 4);
        // Trough k (depth d_k) is at k + 0.5, bracketed by [k, k + 1].
        let kept = t.brackets.map(|b| (b.lo.0, b.mid.0, b.hi.0, b.mid.1));
        assert_eq!(
            kept,
            [
                (1.0, 1.5, 2.0, -5.0),
                (3.0, 3.5, 4.0, -4.0),
                (4.0, 4.5, 5.0, -3.0),
                (2.0, 2.5, 3.0, -2.0)
            ]
        );
    }

    /// A function still falling at the last sample has its minimum searched between the last
    /// two samples, not taken at the last one.
    #[test]
    fn a_minimum_between_the_last_two_samples_is_found() {
        let f = |x: f64| (x - 0.97) * (x - 0.97);
        let mut t = Troughs::<f64, 2>::new();
        for k in 0..=10 {
            let x = k as f64 / 10.0;
            t.push(x, f(x));
        }
        let (x, v) = t.refine(f, 1e-9, 40).unwrap();
        assert!((x - 0.97).abs() < 1e-6, "{x}");
        assert!(v < 1e-12);
    }

    #[test]
    fn only_the_deepest_k_are_kept() {
        // Five troughs of depths -1 … -5 (samples at the trough bottoms): K = 2 keeps -5, -4.
        let mut t = Troughs::<f64, 2>::new();
        let mut x = 0.0;
        for depth in [1.0, 5.0, 2.0, 4.0, 3.0] {
            t.push(x, 0.0);
            t.push(x + 0.5, -depth);
            x += 1.0;
        }
        t.push(x, 0.0);
        assert_eq!(t.len, 2);
        assert_eq!(t.brackets[0].mid.1, -5.0);
        assert_eq!(t.brackets[1].mid.1, -4.0);
    }
}
