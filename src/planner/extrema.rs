//! Extrema of a sampled function: every local minimum of the samples, bracketed by its
//! neighbours and refined by golden-section search.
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

/// Golden-section search for the minimum of `f` on `[lo, hi]`: returns `(x, f(x))` of the best
/// point visited, ends included.
pub(crate) fn golden_min<T: Real>(f: impl Fn(T) -> T, lo: T, hi: T, iterations: usize) -> (T, T) {
    let inv_phi: T = c(0.618_033_988_749_894_8);
    let (mut a, mut b) = (lo, hi);
    let mut best = (lo, f(lo));
    let fh = f(hi);
    if fh < best.1 {
        best = (hi, fh);
    }
    let mut x1 = b - (b - a) * inv_phi;
    let mut x2 = a + (b - a) * inv_phi;
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    for _ in 0..iterations {
        if f1 < best.1 {
            best = (x1, f1);
        }
        if f2 < best.1 {
            best = (x2, f2);
        }
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - (b - a) * inv_phi;
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + (b - a) * inv_phi;
            f2 = f(x2);
        }
    }
    if f1 < best.1 {
        best = (x1, f1);
    }
    if f2 < best.1 {
        best = (x2, f2);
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
    /// `(lo, hi, sample value)`, sorted by sample value, the first `len` in use.
    brackets: [(T, T, T); K],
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
            brackets: [(T::zero(), T::zero(), T::zero()); K],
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
                let lo = self.before.map_or(x1, |(x0, _)| x0);
                self.keep(lo, x, v1);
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

    /// The lowest value of `f` found by golden-section search (`iterations` steps) in every
    /// kept bracket, counting the samples themselves and the last sample as a candidate. Returns
    /// `(x, f(x))`, or `None` when nothing was pushed.
    pub(crate) fn refine(&self, f: impl Fn(T) -> T, iterations: usize) -> Option<(T, T)> {
        let mut all = *self;
        if let (Some((x0, v0)), Some((x1, v1))) = (self.before, self.last) {
            if v1 < v0 {
                all.keep(x0, x1, v1);
            }
        }
        let mut best = self.lowest?;
        for &(lo, hi, _) in &all.brackets[..all.len] {
            let (x, v) = golden_min(&f, lo, hi, iterations);
            if v < best.1 {
                best = (x, v);
            }
        }
        Some(best)
    }

    fn keep(&mut self, lo: T, hi: T, value: T) {
        // Insertion into the sorted, fixed-size list; a value no lower than K kept ones drops.
        let mut at = self.len;
        while at > 0 && value < self.brackets[at - 1].2 {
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
        self.brackets[at] = (lo, hi, value);
        self.len = (self.len + 1).min(K);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_parabola_minimum() {
        let (x, fx) = golden_min(|x: f64| (x - 0.3) * (x - 0.3) + 1.0, 0.0, 1.0, 60);
        assert!((x - 0.3).abs() < 1e-7, "{x}");
        assert!((fx - 1.0).abs() < 1e-12);
    }

    /// The search returns the best point it visited, ends included: on functions whose minimum
    /// is at either end, inside, or where the bracket's probes mislead it, the returned value is
    /// the lowest of every evaluation, and the returned `x` was evaluated to it.
    #[test]
    fn golden_section_returns_the_best_point_it_visited() {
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
            for iterations in [0, 1, 2, 5, 30] {
                let seen = RefCell::new(Vec::new());
                let logged = |x: f64| {
                    let v = f(x);
                    seen.borrow_mut().push((x, v));
                    v
                };
                let (x, v) = golden_min(logged, 0.0, 1.0, iterations);
                let seen = seen.into_inner();
                let lowest = seen.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
                assert_eq!(v, lowest, "{iterations} iterations: {seen:?}");
                assert!(seen.contains(&(x, v)));
            }
        }
    }

    #[test]
    fn golden_section_keeps_the_ends() {
        let (x, _) = golden_min(|x: f64| x, 0.2, 1.0, 30);
        assert_eq!(x, 0.2);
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
        let (_, near_lowest) = golden_min(two_troughs, x_low - step, x_low + step, 40);
        assert!(near_lowest > -1.0001 + 1e-5);
        // … and the tracker still finds the deeper one.
        let (x, v) = t.refine(two_troughs, 40).unwrap();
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
        let (x, v) = t.refine(|x| -x, 20).unwrap();
        assert_eq!((x, v), (1.0, -1.0));
        // A constant counts once, at its left end, and the answer is that constant.
        let mut t = Troughs::<f64, 2>::new();
        for k in 0..=10 {
            t.push(k as f64, 3.0);
        }
        assert_eq!(t.len, 1);
        assert_eq!(t.refine(|_| 3.0, 10), Some((0.0, 3.0)));
        // Nothing pushed, nothing found.
        assert_eq!(Troughs::<f64, 2>::new().refine(|x| x, 10), None);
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
        assert_eq!(t.refine(|_| f64::NAN, 5), None);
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
        assert_eq!(
            t.brackets,
            [
                (1.0, 2.0, -5.0),
                (3.0, 4.0, -4.0),
                (4.0, 5.0, -3.0),
                (2.0, 3.0, -2.0)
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
        let (x, v) = t.refine(f, 40).unwrap();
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
        assert_eq!(t.brackets[0].2, -5.0);
        assert_eq!(t.brackets[1].2, -4.0);
    }
}
