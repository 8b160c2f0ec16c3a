//! Validating a built plan at its period. The joints were settled in normalised time, once for
//! every period: their angles, reach and regularity proven between instants (`certify.rs`),
//! their rates proven and their acceleration peaks found by the analysis (`build.rs`). What
//! the period changes is the inertial term of the stability margin, so that is what is proven
//! here, between instants (`certify_margin.rs`); the smallest margin found is refined at its
//! troughs for the report, which is then filled.

use crate::error::{f64_of, Error, LegSet};
use crate::planner::build::{REFINE_STEPS, REFINE_TOLERANCE, TROUGHS};
use crate::planner::certify::VISIT_BUDGET;
use crate::planner::certify_margin::{MidState, MotionBounds};
use crate::planner::extrema::Troughs;
use crate::planner::halving::{prove_by_halving, Verdict};
use crate::planner::plan::PosturePlan;
use crate::planner::LegRole;
use crate::profile::Profile;
use crate::scalar::{c, Real};

/// The rounding margin on a computed margin, in units of the scalar's epsilon times the
/// magnitudes it is computed from (`4096 ε` m per metre, about 9e-13 in f64 and 5e-4 in f32).
const MARGIN_ROUNDING_EPS: f64 = 4096.0;

/// Proves the plan's margin at or above the threshold everywhere, from `samples` equal
/// intervals of the plan halved where needed, and fills the report.
pub(super) fn validate<T: Real, const N: usize, P: Profile<T>>(
    plan: &mut PosturePlan<T, N, P>,
    samples: usize,
) -> Result<(), Error> {
    let period = plan.period();
    let mut report = plan.report;
    report.static_margin = plan.static_margin(&plan.trajectory.path().pose_at(T::zero()))?;
    report.min_clearance_time = plan.min_clearance_tau * period;
    for i in 0..N {
        for j in 0..3 {
            // Divided twice: period² can underflow, and 0/0 was NaN (found by fuzzing).
            report.peak_accelerations[i][j] = plan.acc_peaks[i][j] / period / period;
            let moving = plan.roles[i] != LegRole::Air;
            report.peak_rates[i][j] = if moving {
                plan.rate_peaks[i][j] / period
            } else {
                T::zero()
            };
            report.peak_rate_times[i][j] = plan.rate_peak_taus[i][j] * period;
            report.rate_bounds[i][j] = plan.rate_bounds[i][j] / period;
            report.acceleration_bounds[i][j] = plan.acc_bounds[i][j] / period / period;
        }
    }
    let snapshot = &*plan;
    let threshold = snapshot.config.stability_threshold;
    let unstable = |tau: T, margin: T| Error::Unstable {
        time: f64_of(tau * period),
        margin: f64_of(margin),
        threshold: f64_of(threshold),
        support: support_legs(snapshot),
    };
    // The smallest margin found, where, and how many instants were evaluated.
    let mut found = (T::max_value().unwrap_or(T::one()), T::zero());
    let mut evaluated = 0usize;
    let mut note = |tau: T, margin: T| -> Result<(), Error> {
        evaluated += 1;
        // A NaN margin is the lowest and a failure, never a pass.
        if margin < found.0 || !margin.is_finite() {
            found = (margin, tau);
        }
        if margin < threshold || !margin.is_finite() {
            return Err(unstable(tau, margin));
        }
        Ok(())
    };
    let lift_off = |tau: T, pressing: T| Error::LiftOff {
        time: f64_of(tau * period),
        normal_force: f64_of(pressing),
    };
    // The margin and the body's state at τ; the feet must press on the ground there.
    let state_at = |tau: T| -> Result<(T, MidState<T>), Error> {
        let (margin, mid) = snapshot.margin_state(&snapshot.trajectory, tau * period)?;
        let pressing = -mid.parts.normal_force;
        if pressing <= T::zero() || !pressing.is_finite() {
            return Err(lift_off(tau, pressing));
        }
        Ok((margin, mid))
    };
    let mut troughs = Troughs::<T, TROUGHS>::new();
    let (start_margin, _) = state_at(T::zero())?;
    note(T::zero(), start_margin)?;
    troughs.push(T::zero(), start_margin);
    let bounds = MotionBounds::of(&snapshot.trajectory, &snapshot.config.mass);
    let polygon = &snapshot.polygon;
    let extent = polygon.plane().point.norm()
        + polygon
            .vertices()
            .iter()
            .fold(T::zero(), |a, v| a.max(v.norm()));
    let eps = T::default_epsilon() * c::<T>(MARGIN_ROUNDING_EPS);
    let start_width = T::one() / c::<T>(samples as f64);
    let mut lowest_bound = T::max_value().unwrap_or(T::one());
    let two: T = c(2.0);
    prove_by_halving(samples, VISIT_BUDGET, |a: T, b: T| {
        let tau = (a + b) / two;
        let (margin, mid) = state_at(tau)?;
        note(tau, margin)?;
        // The starting intervals' midpoints come in order: the grid whose troughs are refined
        // (a starting width computed as (k + 1)/n − k/n may be an ulp short of 1/n; a half is
        // half as wide).
        if b - a > start_width * c::<T>(0.75) {
            troughs.push(tau, margin);
        }
        let parts = &mid.parts;
        let drift = bounds.pressure_drift(&mid, (b - a) / two * period);
        if !drift.is_finite() {
            // The normal force could reach zero on this interval.
            return Ok(Verdict::Unproven(lift_off(tau, -parts.normal_force)));
        }
        let round = eps
            * (T::one()
                + extent
                + parts.point.norm()
                + parts.com.norm()
                + parts.numerator.norm() / parts.normal_force.abs());
        let low = margin - drift - round;
        if low >= threshold {
            lowest_bound = lowest_bound.min(low);
            Ok(Verdict::Proven)
        } else {
            // Not proven here: halved, or refused with the bound it reached.
            Ok(Verdict::Unproven(unstable(tau, low)))
        }
    })?;
    let (end_margin, _) = state_at(T::one())?;
    note(T::one(), end_margin)?;
    troughs.push(T::one(), end_margin);
    // The smallest margin between the grid's instants: refine each of its troughs.
    let margin_at = |tau: T| {
        snapshot
            .margin_at(&snapshot.trajectory, tau * period)
            .unwrap_or(T::max_value().unwrap_or(T::one()))
    };
    let refined = core::cell::Cell::new(0usize);
    let counted = |tau: T| {
        refined.set(refined.get() + 1);
        margin_at(tau)
    };
    if let Some((tau, m)) = troughs.refine(counted, c(REFINE_TOLERANCE), REFINE_STEPS) {
        // The proof holds everywhere, so a refined trough is never below its bound.
        if m < found.0 {
            found = (m, tau);
        }
    }
    report.min_margin = found.0;
    report.min_margin_time = found.1 * period;
    report.min_margin_bound = lowest_bound;
    report.checked_instants = evaluated + refined.get();
    plan.report = report;
    Ok(())
}

/// The plan's support legs, whose feet span its support polygon.
fn support_legs<T: Real, const N: usize, P>(plan: &PosturePlan<T, N, P>) -> LegSet {
    let support = plan.roles.map(|r| r == LegRole::Support);
    LegSet::from_flags(&support)
}
