//! Validating a built plan at its period. The joints were settled in normalised time, once for
//! every period: their angles, reach and regularity proven between instants (`certify.rs`),
//! their rate and acceleration peaks found by the analysis (`build.rs`). What the period
//! changes is the inertial term of the stability margin, so that is what is checked here, at
//! dense instants plus every profile knot, with each trough of the margin refined between them;
//! then the report is filled.

use crate::error::{f64_of, Error, LegSet};
use crate::planner::build::{REFINE_STEPS, REFINE_TOLERANCE, TROUGHS};
use crate::planner::extrema::Troughs;
use crate::planner::plan::PosturePlan;
use crate::planner::LegRole;
use crate::profile::Profile;
use crate::scalar::{c, Real};

/// Checks the plan's margin at its period at dense instants plus the profile knots, and fills
/// the report.
pub(super) fn validate<T: Real, const N: usize, P: Profile<T>>(
    plan: &mut PosturePlan<T, N, P>,
    samples: usize,
) -> Result<(), Error> {
    let period = plan.period();
    let mut report = plan.report;
    report.static_margin = plan.static_margin(&plan.trajectory.path().pose_at(T::zero()))?;
    report.min_margin = T::max_value().unwrap_or(T::one());
    report.min_clearance_time = plan.min_clearance_tau * period;
    report.checked_instants = 0;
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
        }
    }
    let mut failure = None;
    let mut margins = Troughs::<T, TROUGHS>::new();
    let snapshot = &*plan;
    snapshot.analysis_instants(samples, |tau| {
        if failure.is_some() {
            return;
        }
        let t = tau * period;
        let margin = match snapshot.margin_at(&snapshot.trajectory, t) {
            Ok(m) => m,
            Err(e) => {
                failure = Some(e);
                return;
            }
        };
        report.checked_instants += 1;
        margins.push(tau, margin);
        // A NaN margin is the lowest and a failure, never a pass.
        if margin < report.min_margin || !margin.is_finite() {
            report.min_margin = margin;
            report.min_margin_time = t;
        }
        if margin < snapshot.config.stability_threshold || !margin.is_finite() {
            failure = Some(Error::Unstable {
                time: f64_of(t),
                margin: f64_of(margin),
                threshold: f64_of(snapshot.config.stability_threshold),
                support: support_legs(snapshot),
            });
        }
    });
    if let Some(e) = failure {
        return Err(e);
    }
    // The margin between the instants: refine each of its troughs.
    let margin_at = |tau: T| {
        snapshot
            .margin_at(&snapshot.trajectory, tau * period)
            .unwrap_or(T::max_value().unwrap_or(T::one()))
    };
    if let Some((tau, m)) = margins.refine(margin_at, c(REFINE_TOLERANCE), REFINE_STEPS) {
        if m < report.min_margin {
            report.min_margin = m;
            report.min_margin_time = tau * period;
        }
        if m < snapshot.config.stability_threshold || !m.is_finite() {
            return Err(Error::Unstable {
                time: f64_of(tau * period),
                margin: f64_of(m),
                threshold: f64_of(snapshot.config.stability_threshold),
                support: support_legs(snapshot),
            });
        }
    }
    plan.report = report;
    Ok(())
}

/// The plan's support legs, whose feet span its support polygon.
fn support_legs<T: Real, const N: usize, P>(plan: &PosturePlan<T, N, P>) -> LegSet {
    let support = plan.roles.map(|r| r == LegRole::Support);
    LegSet::from_flags(&support)
}
