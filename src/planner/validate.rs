//! Validating a built plan at its period: joint, rate and margin checks at dense instants and
//! profile knots, the peaks between them, and the report.

use crate::error::{f64_of, Error, Joint, LimitKind};
use nalgebra::Vector3;

use crate::planner::build::{jumps, TROUGHS};
use crate::planner::extrema::Troughs;
use crate::planner::plan::{PosturePlan, LIMIT_SLACK};
use crate::planner::roles::turn_error;
use crate::planner::LegRole;
use crate::profile::Profile;
use crate::scalar::{c, Real};

/// Checks the plan at its period at dense instants plus the profile knots, and fills the
/// report.
pub(super) fn validate<T: Real, const N: usize, P: Profile<T>>(
    plan: &mut PosturePlan<T, N, P>,
    samples: usize,
) -> Result<(), Error> {
    let period = plan.period();
    let mut report = plan.report;
    report.static_margin = plan.static_margin(&plan.trajectory.start())?;
    report.min_margin = T::max_value().unwrap_or(T::one());
    report.min_clearance = T::max_value().unwrap_or(T::one());
    report.peak_rates = [[T::zero(); 3]; N];
    report.peak_rate_times = [[T::zero(); 3]; N];
    report.checked_instants = 0;
    for i in 0..N {
        for j in 0..3 {
            // Divided twice: period² can underflow, and 0/0 was NaN (found by fuzzing).
            report.peak_accelerations[i][j] = plan.acc_peaks[i][j] / period / period;
        }
    }
    let slack = T::one() + c::<T>(LIMIT_SLACK);
    let mut failure = None;
    let mut margins = Troughs::<T, TROUGHS>::new();
    let mut last: Option<[Vector3<T>; N]> = None;
    let snapshot = &*plan;
    snapshot.analysis_instants(samples, |tau| {
        if failure.is_some() {
            return;
        }
        let t = tau * period;
        let s = match snapshot.eval(&snapshot.trajectory, t) {
            Ok(s) => s,
            Err(e) => {
                failure = Some(e);
                return;
            }
        };
        report.checked_instants += 1;
        let joints = s.legs.map(|m| m.joints);
        if let Some(prev) = &last {
            for i in 0..N {
                if jumps(&prev[i], &joints[i]) && failure.is_none() {
                    failure = Some(turn_error(i, &prev[i], &joints[i], &snapshot.branches[i]));
                }
            }
        }
        last = Some(joints);
        margins.push(tau, s.margin);
        if s.margin < report.min_margin {
            report.min_margin = s.margin;
            report.min_margin_time = t;
        }
        for (i, leg) in snapshot.robot.legs().iter().enumerate() {
            if snapshot.roles[i] == LegRole::Air {
                continue;
            }
            let q = s.legs[i].joints;
            let lim = leg.limits();
            for joint in Joint::ALL {
                let j = joint.index();
                let cl = lim.get(joint).clearance(q[j]);
                if cl < report.min_clearance {
                    report.min_clearance = cl;
                    report.min_clearance_leg = i + 1;
                    report.min_clearance_joint = joint;
                    report.min_clearance_time = t;
                }
                let r = s.legs[i].rates[j].abs();
                if r > report.peak_rates[i][j] {
                    report.peak_rates[i][j] = r;
                    report.peak_rate_times[i][j] = t;
                }
                if r > report.rate_limits[i][j] * slack && failure.is_none() {
                    failure = Some(Error::JointLimit {
                        leg: Some(i + 1),
                        joint,
                        kind: LimitKind::Rate,
                        value: f64_of(r),
                        bound: f64_of(report.rate_limits[i][j]),
                        time: Some(f64_of(t)),
                    });
                }
            }
        }
        if s.margin < snapshot.threshold && failure.is_none() {
            failure = Some(Error::Unstable {
                time: f64_of(t),
                margin: f64_of(s.margin),
                threshold: f64_of(snapshot.threshold),
            });
        }
    });
    if let Some(e) = failure {
        return Err(e);
    }
    // The rate peaks between the instants, from the analysis (the period does not move them
    // in normalised time).
    for i in 0..N {
        for j in 0..3 {
            let r = snapshot.rate_peaks[i][j] / period;
            if snapshot.roles[i] != LegRole::Air && r > report.peak_rates[i][j] {
                report.peak_rates[i][j] = r;
                report.peak_rate_times[i][j] = snapshot.rate_peak_taus[i][j] * period;
            }
        }
    }
    // The margin between the instants: refine each of its troughs.
    let margin_at = |tau: T| {
        snapshot
            .eval(&snapshot.trajectory, tau * period)
            .map_or(T::max_value().unwrap_or(T::one()), |s| s.margin)
    };
    if let Some((tau, m)) = margins.refine(margin_at, 40) {
        if m < report.min_margin {
            report.min_margin = m;
            report.min_margin_time = tau * period;
        }
        if m < snapshot.threshold {
            return Err(Error::Unstable {
                time: f64_of(tau * period),
                margin: f64_of(m),
                threshold: f64_of(snapshot.threshold),
            });
        }
    }
    plan.report = report;
    Ok(())
}
