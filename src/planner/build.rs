//! Building a plan: the planner's steps 1-4 (Algorithm 1 along the path, the ground and the
//! support polygon, follower footholds, peaks in normalised time and the period), ending in
//! [`validate`](super::validate::validate).

use nalgebra::Vector3;

use crate::error::{f64_of, Blocked, BlockedLegs, Cause, Error, Joint, LimitKind};
use crate::mapping::Stance;
use crate::planner::certify::{
    certify_leg, prove_rates, turn_rate_bound, FootMotion, LegCertificate, Motion, RateFailure,
    RateGoal, RateProof, SecondOrder, SwingFoot, VISIT_BUDGET,
};
use crate::planner::certify_accel::{prove_accelerations, turn_cubed, JerkMotion};
use crate::planner::extrema::Troughs;
use crate::planner::foothold::{footholds, Swing};
use crate::planner::halving::{prove_by_halving, Verdict};
use crate::planner::plan::{PosturePlan, ValidationReport, LIMIT_SLACK};
use crate::planner::profile_bounds::ProfilePeaks;
use crate::planner::roles::judge;
use crate::planner::targets::fitted;
use crate::planner::timing::bottleneck;
use crate::planner::validate::validate;
use crate::planner::{
    Ground, LegRole, PeriodChoice, PlanRequest, PlannerConfig, RATE_PROOF_TOLERANCE,
};
use crate::profile::common::infinity;
use crate::profile::{AttitudePath, AttitudeTrajectory, Profile, Scaled};
use crate::scalar::{c, Real};
use crate::stability::{Plane, SupportPolygon};

/// How many local extrema of each sampled quantity are refined between samples.
pub(super) const TROUGHS: usize = 4;

/// Each refined extremum is located to this fraction of its bracket (two sample spacings). A
/// smooth peak's value is then off by about f''·(10⁻⁴·h)²/2 for a bracket h, a relative error
/// below 10⁻¹⁰ for the planner's peaks, far inside [`LIMIT_SLACK`].
pub(super) const REFINE_TOLERANCE: f64 = 1e-4;

/// The most evaluations Brent's method spends on one extremum; a smooth one takes a handful.
pub(super) const REFINE_STEPS: usize = 56;

/// Builds and validates a plan (the planner's steps 1-4).
pub(crate) fn build<T: Real, const N: usize, P: Profile<T> + Clone>(
    config: &PlannerConfig<T, N>,
    request: &PlanRequest<T, N>,
    profile: P,
) -> Result<PosturePlan<T, N, P>, Error> {
    let robot = &config.robot;
    let start = request.start_pose();
    let stance = Stance::measure(robot, &request.joints, request.grounded, &start)?;

    // Every leg starts from its measured joints: legs in the air hold them, grounded legs
    // continue from them, so they must be inside the limits (to rounding).
    for (i, leg) in robot.legs().iter().enumerate() {
        leg.check_limits(&request.joints[i])
            .map_err(|e| e.with_leg(i + 1).at_time(0.0))?;
    }

    // Step 1: Algorithm 1 along the whole path.
    let target = request.target_pose();
    let path = AttitudePath::between(start, target)?;
    let judgement = judge(robot, &stance, &path, config.path_samples);
    let roles = judgement.map(|j| j.role);
    let support = roles.map(|r| r == LegRole::Support);
    let count = support.iter().filter(|&&s| s).count();
    if count < 3 {
        let mut blocked = BlockedLegs::NONE;
        for (i, j) in judgement.iter().enumerate() {
            if let (LegRole::Follower, Some(reason)) = (j.role, &j.reason) {
                let e = path.at(j.at_s);
                blocked.push(Blocked {
                    leg: i + 1,
                    at_s: f64_of(j.at_s),
                    attitude: [f64_of(e.yaw), f64_of(e.pitch), f64_of(e.roll)],
                    cause: Cause::from(reason),
                });
            }
        }
        return Err(Error::TooFewSupportLegs {
            count,
            required: 3,
            blocked,
        });
    }

    // The ground plane and the support polygon.
    let plane = match config.ground {
        Ground::Given(p) => {
            let plane = Plane::new(p.normal, p.point)?;
            for (i, foot) in stance.feet.iter().enumerate() {
                let d = plane.height_of(foot);
                if request.grounded[i] && (d.abs() > config.ground_tolerance || !d.is_finite()) {
                    return Err(Error::OffGround {
                        leg: i + 1,
                        distance: f64_of(d),
                        tolerance: f64_of(config.ground_tolerance),
                    });
                }
            }
            plane
        }
        Ground::Fitted => fitted(&stance.feet, &support)?,
    };
    let polygon = SupportPolygon::new(&plane, &stance.feet, &support)?;

    let natural = profile.duration();
    let trajectory = AttitudeTrajectory::along(path, Scaled::new(profile, natural)?)?;
    let mut plan = PosturePlan {
        config: *config,
        request: *request,
        stance,
        roles,
        swings: [None; N],
        held_feet: {
            let mut f = [Vector3::zeros(); N];
            for (i, leg) in robot.legs().iter().enumerate() {
                f[i] = leg.foot_in_body(&stance.held[i]);
            }
            f
        },
        trajectory,
        polygon,
        rate_peaks: [[T::zero(); 3]; N],
        rate_peak_taus: [[T::zero(); 3]; N],
        min_clearance_tau: T::zero(),
        rate_bounds: [[T::zero(); 3]; N],
        acc_bounds: [[infinity(); 3]; N],
        acc_peaks: [[T::zero(); 3]; N],
        report: ValidationReport {
            static_margin: T::zero(),
            min_margin: T::zero(),
            min_margin_time: T::zero(),
            min_margin_bound: T::zero(),
            min_clearance: T::zero(),
            min_clearance_leg: 0,
            min_clearance_joint: Joint::Coxa,
            min_clearance_time: T::zero(),
            peak_rates: [[T::zero(); 3]; N],
            peak_rate_times: [[T::zero(); 3]; N],
            rate_bounds: [[T::zero(); 3]; N],
            acceleration_bounds: [[infinity(); 3]; N],
            rate_limits: robot.legs().map(|l| {
                let lim = l.limits();
                [lim.coxa.max_rate, lim.femur.max_rate, lim.tibia.max_rate]
            }),
            peak_accelerations: [[T::zero(); 3]; N],
            shortest_period: T::zero(),
            checked_instants: 0,
            min_air_height: None,
            certificates: judgement.map(|j| j.certificate),
        },
        branches: core::array::from_fn(|i| robot.legs()[i].branch(&stance.held[i])),
    };

    // Feet in the air stay above the ground along the whole path.
    for i in 0..N {
        if roles[i] == LegRole::Air {
            let low = prove_air_height(
                &plan.held_feet[i],
                i + 1,
                &plane,
                plan.trajectory.path(),
                config.air_clearance,
                config.path_samples,
            )?;
            if plan.report.min_air_height.is_none_or(|(h, _)| low < h) {
                plan.report.min_air_height = Some((low, i + 1));
            }
        }
    }

    // The analysis runs in normalised time τ = t/T: the same path at period 1.
    let unit = plan.trajectory.with_period(T::one())?;

    // Step 3: follower footholds and swings, each checked along the normalised path.
    for i in 0..N {
        if roles[i] != LegRole::Follower {
            continue;
        }
        let leg = &robot.legs()[i];
        let (cands, n) = footholds(leg, i + 1, &plane, &target, &plan.branches[i])?;
        let mut chosen = None;
        for &(target, _) in cands.iter().take(n) {
            plan.swings[i] = Some(Swing {
                from: stance.feet[i],
                to: target,
                up: plane.normal,
                height: config.swing_height,
                shape: config.swing_shape,
            });
            if let Some(cert) = follower_fits(&plan, &unit, i, config.path_samples) {
                chosen = plan.swings[i];
                plan.report.certificates[i] = Some(cert);
                break;
            }
        }
        if chosen.is_none() {
            return Err(Error::NoFoothold { leg: i + 1 });
        }
    }

    // Step 4: peaks in normalised time, then the period.
    analyse_peaks(&mut plan, &unit, config.path_samples)?;
    let acc_limits = robot.legs().map(|l| {
        let lim = l.limits();
        [
            lim.coxa.max_acceleration,
            lim.femur.max_acceleration,
            lim.tibia.max_acceleration,
        ]
    });
    let moving = roles.map(|r| r != LegRole::Air);
    let slack = T::one() + c::<T>(LIMIT_SLACK);
    let bottleneck = bottleneck(
        &plan.rate_peaks,
        &plan.acc_peaks,
        &plan.report.rate_limits,
        &acc_limits,
        &moving,
    );
    if let Some(b) = bottleneck {
        if !b.period.is_finite() {
            // Only an acceleration that the profile makes infinite (a velocity step) gets here.
            return Err(Error::JointLimit {
                leg: Some(b.leg),
                joint: b.joint,
                kind: LimitKind::Acceleration,
                value: f64::INFINITY,
                bound: acc_limits[b.leg - 1][b.joint.index()].map_or(f64::NAN, f64_of),
                time: Some(0.0),
            });
        }
    }
    let t_min = bottleneck.map_or(T::zero(), |b| b.period * slack);
    plan.report.shortest_period = t_min;
    let mut period = match config.period {
        PeriodChoice::Natural => natural,
        PeriodChoice::Fixed(p) => p,
        PeriodChoice::Shortest => {
            if t_min > T::zero() {
                t_min
            } else {
                natural
            }
        }
    };
    // The time scaling k = T0/T must keep the profile's rates representable (found by fuzzing:
    // a 1e-32 s period in f32 gave NaN accelerations in the samples).
    let at_period = |plan: &PosturePlan<T, N, P>, period: T| {
        plan.trajectory
            .with_period(period)
            .map_err(|_| Error::InvalidParameter {
                name: "period",
                reason: "too far from the profile's own duration for the scalar type",
                value: f64_of(period),
            })
    };
    at_period(&plan, period)?;
    if let (Some(b), false) = (bottleneck, matches!(config.period, PeriodChoice::Shortest)) {
        if period * slack < b.period {
            return Err(limit_refusal(
                &plan,
                &unit,
                b.leg - 1,
                b.joint,
                b.acceleration,
                period,
            ));
        }
    }

    // The rates proven between the instants: below the limits at a natural or fixed period;
    // for the shortest period, bounds within RATE_PROOF_TOLERANCE of the sampled rule's.
    let tight = matches!(config.period, PeriodChoice::Shortest);
    let mut t_proof = T::zero();
    for i in 0..N {
        if roles[i] == LegRole::Air {
            continue;
        }
        let limits = plan.report.rate_limits[i];
        let goal = if tight {
            // Every joint may move as fast as the sampled shortest period lets its limit: only
            // the joints that set that period need a tight proof.
            RateGoal::Tight {
                start: limits.map(|l| l * t_min),
                rtol: c(RATE_PROOF_TOLERANCE),
            }
        } else {
            RateGoal::Below(limits.map(|l| l * period * slack))
        };
        let proof = prove_leg_rates(&plan, &unit, i, goal).map_err(|(tau, f)| {
            proof_refusal(i, tau, period, f, LimitKind::Rate, |j| f64_of(limits[j]))
        })?;
        for j in 0..3 {
            t_proof = t_proof.max(proof.bounds[j] / limits[j]);
        }
        plan.rate_bounds[i] = proof.bounds;
    }
    if tight && t_proof > period {
        period = t_proof;
        plan.report.shortest_period = t_proof;
    }

    // The accelerations proven between the instants, for every joint with an acceleration
    // limit: below it at a natural or fixed period; for the shortest period, bounds within
    // RATE_PROOF_TOLERANCE of the largest found, which lengthen the period if they need to.
    let mut t_acc = T::zero();
    for i in 0..N {
        let limits = acc_limits[i];
        if roles[i] == LegRole::Air {
            // Held joints do not move.
            plan.acc_bounds[i] = [T::zero(); 3];
            continue;
        }
        if limits.iter().all(Option::is_none) {
            continue;
        }
        let unlimited = infinity::<T>();
        let goal = if tight {
            RateGoal::Tight {
                start: limits.map(|l| l.map_or(unlimited, |l| l * period * period)),
                rtol: c(RATE_PROOF_TOLERANCE),
            }
        } else {
            RateGoal::Below(limits.map(|l| l.map_or(unlimited, |l| l * period * period * slack)))
        };
        let proof = prove_leg_accelerations(&plan, &unit, i, goal).map_err(|(tau, f)| {
            proof_refusal(i, tau, period, f, LimitKind::Acceleration, |j| {
                limits[j].map_or(f64::INFINITY, f64_of)
            })
        })?;
        for j in 0..3 {
            if let Some(l) = limits[j] {
                plan.acc_bounds[i][j] = proof.bounds[j];
                t_acc = t_acc.max((proof.bounds[j] / l).sqrt());
            }
        }
    }
    if tight && t_acc > period {
        period = t_acc;
        plan.report.shortest_period = t_acc;
    }

    // Validation, lengthening the shortest period while only the inertial term breaks the
    // margin, or lifts the feet off the ground.
    let mut attempts = 0;
    loop {
        plan.trajectory = at_period(&plan, period)?;
        match validate(&mut plan, config.validation_samples) {
            Ok(()) => break,
            Err(e @ (Error::Unstable { .. } | Error::LiftOff { .. })) => {
                let inertial = match e {
                    Error::Unstable { time, .. } => {
                        let s = plan.trajectory.sample(c(time)).path.position;
                        let pose = plan.trajectory.path().pose_at(s);
                        plan.static_margin(&pose)
                            .is_ok_and(|m| m >= plan.config.stability_threshold)
                    }
                    _ => true,
                };
                if matches!(config.period, PeriodChoice::Shortest) && inertial && attempts < 16 {
                    period *= c(1.25);
                    attempts += 1;
                    continue;
                }
                return Err(e);
            }
            Err(e) => return Err(e),
        }
    }
    Ok(plan)
}

/// The proof that follower `i`'s swing stays reachable, regular and inside the limits along
/// the whole normalised path (period 1), started from `samples` intervals, or `None` when it
/// does not.
fn follower_fits<T: Real, const N: usize, P: Profile<T>>(
    plan: &PosturePlan<T, N, P>,
    unit: &AttitudeTrajectory<T, Scaled<T, P>>,
    i: usize,
    samples: usize,
) -> Option<LegCertificate<T>> {
    let leg = &plan.config.robot.legs()[i];
    let foot = SwingFoot {
        mount: *leg.mount(),
        swing: plan.swings[i].as_ref()?,
        unit,
    };
    certify_leg(leg, i + 1, &plan.branches[i], &foot, samples).ok()
}

/// Fills `rate_peaks` (max |dq/dτ|) and `acc_peaks` (max |d²q/dτ²|) for every support and
/// follower joint.
fn analyse_peaks<T: Real, const N: usize, P: Profile<T>>(
    plan: &mut PosturePlan<T, N, P>,
    unit: &AttitudeTrajectory<T, Scaled<T, P>>,
    samples: usize,
) -> Result<(), Error> {
    // Peaks of |dq/dτ| are the troughs of −|dq/dτ|; each leg's clearance has its own troughs.
    let mut troughs = [[Troughs::<T, TROUGHS>::new(); 3]; N];
    let mut clearances = [Troughs::<T, TROUGHS>::new(); N];
    let mut acc_troughs = [[Troughs::<T, TROUGHS>::new(); 3]; N];
    let mut rate_peaks = [[T::zero(); 3]; N];
    let mut acc_peaks = [[T::zero(); 3]; N];
    let mut failure = None;
    plan.analysis_instants(samples, |tau| {
        if failure.is_some() {
            return;
        }
        let at = plan.instant(unit, tau);
        for i in 0..N {
            if plan.roles[i] == LegRole::Air {
                continue;
            }
            let (m, acc) = match plan.leg_with_acceleration(&at, i) {
                Ok(x) => x,
                Err(e) => {
                    failure = Some(e);
                    return;
                }
            };
            for j in 0..3 {
                troughs[i][j].push(tau, -m.rates[j].abs());
                acc_troughs[i][j].push(tau, -acc[j].abs());
                acc_peaks[i][j] = acc_peaks[i][j].max(acc[j].abs());
            }
            clearances[i].push(tau, plan.config.robot.legs()[i].limit_clearance(&m.joints));
        }
    });
    if let Some(e) = failure {
        return Err(e);
    }
    // Refine every local peak between its neighbouring instants.
    for i in 0..N {
        if plan.roles[i] == LegRole::Air {
            continue;
        }
        for j in 0..3 {
            let f = |tau: T| match plan.eval_leg(unit, tau, i) {
                Ok(m) => -m.rates[j].abs(),
                Err(_) => T::zero(),
            };
            if let Some((tau, neg)) = troughs[i][j].refine(f, c(REFINE_TOLERANCE), REFINE_STEPS) {
                rate_peaks[i][j] = -neg;
                plan.rate_peak_taus[i][j] = tau;
            }
            // The acceleration peaks too: every local one where the joint has an acceleration
            // limit (the period rule uses it), only the highest sampled one where it has none
            // (for the report).
            let g = |tau: T| {
                let at = plan.instant(unit, tau);
                plan.leg_with_acceleration(&at, i)
                    .map_or(T::zero(), |(_, a)| -a[j].abs())
            };
            let limited = plan.config.robot.legs()[i]
                .limits()
                .get(Joint::ALL[j])
                .max_acceleration
                .is_some();
            let count = if limited { TROUGHS } else { 1 };
            if let Some((_, neg)) =
                acc_troughs[i][j].refine_first(count, g, c(REFINE_TOLERANCE), REFINE_STEPS)
            {
                acc_peaks[i][j] = acc_peaks[i][j].max(-neg);
            }
        }
    }
    // The smallest joint-limit clearance, each leg's troughs refined on that leg alone.
    let mut lowest = (
        T::max_value().unwrap_or(T::one()),
        0,
        Joint::Coxa,
        T::zero(),
    );
    for (i, leg) in plan.config.robot.legs().iter().enumerate() {
        if plan.roles[i] == LegRole::Air {
            continue;
        }
        let f = |tau: T| match plan.eval_leg(unit, tau, i) {
            Ok(m) => leg.limit_clearance(&m.joints),
            Err(_) => T::max_value().unwrap_or(T::one()),
        };
        if let Some((tau, cl)) = clearances[i].refine(f, c(REFINE_TOLERANCE), REFINE_STEPS) {
            if cl < lowest.0 {
                let q = plan
                    .eval_leg(unit, tau, i)
                    .map_or(Vector3::zeros(), |m| m.joints);
                let lim = leg.limits();
                let joint = Joint::ALL
                    .into_iter()
                    .find(|j| lim.get(*j).clearance(q[j.index()]) <= cl)
                    .unwrap_or(Joint::Coxa);
                lowest = (cl, i + 1, joint, tau);
            }
        }
    }
    plan.report.min_clearance = lowest.0;
    plan.report.min_clearance_leg = lowest.1;
    plan.report.min_clearance_joint = lowest.2;
    plan.min_clearance_tau = lowest.3;
    // A profile whose velocity steps has infinite acceleration at the steps.
    if !unit.profile().peak_acceleration().is_finite() {
        for i in 0..N {
            for j in 0..3 {
                if rate_peaks[i][j] > T::zero() {
                    acc_peaks[i][j] = T::max_value().unwrap_or(T::one()) * c::<T>(2.0);
                }
            }
        }
    }
    plan.rate_peaks = rate_peaks;
    plan.acc_peaks = acc_peaks;
    Ok(())
}

/// The refusal for a period that breaks joint `(i, joint)`'s rate or acceleration limit.
fn limit_refusal<T: Real, const N: usize, P: Profile<T>>(
    plan: &PosturePlan<T, N, P>,
    unit: &AttitudeTrajectory<T, Scaled<T, P>>,
    i: usize,
    joint: Joint,
    acceleration: bool,
    period: T,
) -> Error {
    let j = joint.index();
    let lim = plan.config.robot.legs()[i].limits().get(joint);
    let (value, bound, kind) = if acceleration {
        (
            plan.acc_peaks[i][j] / period / period,
            lim.max_acceleration.unwrap_or(T::zero()),
            LimitKind::Acceleration,
        )
    } else {
        (
            plan.rate_peaks[i][j] / period,
            lim.max_rate,
            LimitKind::Rate,
        )
    };
    // When does the peak happen? Search the normalised grid once more for this joint.
    let mut when = T::zero();
    let mut best = T::zero();
    let n = 512usize;
    for k in 0..=n {
        let tau = c::<T>(k as f64) / c::<T>(n as f64);
        if let Ok(m) = plan.eval_leg(unit, tau, i) {
            let r = m.rates[j].abs();
            if r > best {
                best = r;
                when = tau;
            }
        }
    }
    Error::JointLimit {
        leg: Some(i + 1),
        joint,
        kind,
        value: f64_of(value),
        bound: f64_of(bound),
        time: Some(f64_of(when * period)),
    }
}

/// The refusal for leg `i`'s failed rate or acceleration proof at normalised time `tau`: the
/// mapping's own error, or the limit broken, its value per unit τ (or τ²) brought to `period`
/// and the joint's limit from `bound`.
fn proof_refusal<T: Real>(
    i: usize,
    tau: T,
    period: T,
    failure: RateFailure<T>,
    kind: LimitKind,
    bound: impl Fn(usize) -> f64,
) -> Error {
    match failure {
        RateFailure::Mapping(e) => e.with_leg(i + 1).at_time(f64_of(tau * period)),
        RateFailure::Exceeds { joint, value } => Error::JointLimit {
            leg: Some(i + 1),
            joint,
            kind,
            value: f64_of(match kind {
                LimitKind::Acceleration => value / period / period,
                _ => value / period,
            }),
            bound: bound(joint.index()),
            time: Some(f64_of(tau * period)),
        },
    }
}

/// How support or follower leg `i`'s foot moves in W: its swing, or held where it stands.
fn foot_motion<T: Real, const N: usize, P>(
    plan: &PosturePlan<T, N, P>,
    i: usize,
) -> FootMotion<'_, T> {
    match (plan.roles[i], &plan.swings[i]) {
        (LegRole::Follower, Some(sw)) => FootMotion::Swing(sw),
        _ => FootMotion::Fixed(&plan.stance.feet[i]),
    }
}

/// Runs the rate proof for support or follower leg `i` along `unit`.
fn prove_leg_rates<T: Real, const N: usize, P: Profile<T>>(
    plan: &PosturePlan<T, N, P>,
    unit: &AttitudeTrajectory<T, Scaled<T, P>>,
    i: usize,
    goal: RateGoal<T>,
) -> Result<RateProof<T>, (T, RateFailure<T>)> {
    leg_rate_proof(plan, unit, i, goal, true)
}

/// [`prove_leg_rates`], with the second-order bound or without it (first order alone, for the
/// tests that need the proof to run long).
fn leg_rate_proof<T: Real, const N: usize, P: Profile<T>>(
    plan: &PosturePlan<T, N, P>,
    unit: &AttitudeTrajectory<T, Scaled<T, P>>,
    i: usize,
    goal: RateGoal<T>,
    second_order: bool,
) -> Result<RateProof<T>, (T, RateFailure<T>)> {
    let leg = &plan.config.robot.legs()[i];
    let profile = unit.profile();
    let motion = Motion::new(unit.path(), ProfilePeaks::of(profile), foot_motion(plan, i));
    let knots = profile.knots();
    let jerk = jerk_motion(unit, motion, knots.as_slice());
    prove_rates(
        leg,
        &plan.branches[i],
        &motion,
        |tau| {
            let x = profile.sample(tau);
            (x.velocity, x.acceleration)
        },
        |tau| plan.heel_point(unit, tau, i),
        second_order.then_some(SecondOrder {
            jerk: &jerk,
            accelerations: |tau| plan.heel_acceleration(unit, tau, i).map(|[_, _, g]| g),
        }),
        goal,
    )
}

/// A foot's `motion` along `unit` made ready for the bounds on its jerk: the profile's jerk
/// between its knots bounds `s'''`, and where its acceleration jumps (no finite peak jerk) the
/// inner `knots` are where a bound must not reach across.
fn jerk_motion<'a, T: Real, P: Profile<T>>(
    unit: &AttitudeTrajectory<T, Scaled<T, P>>,
    motion: Motion<T>,
    knots: &'a [T],
) -> JerkMotion<'a, T> {
    let profile = unit.profile();
    let peaks = ProfilePeaks {
        s3: profile.peak_jerk_between_knots(),
        ..motion.profile
    };
    let jumps = !profile.peak_jerk().is_finite();
    let inner = if jumps && knots.len() > 2 {
        &knots[1..knots.len() - 1]
    } else {
        &[]
    };
    JerkMotion {
        // Only the profile's peaks differ from the rate proof's motion.
        motion: Motion {
            profile: peaks,
            ..motion
        },
        turn_cubed: turn_cubed(&unit.path().delta()),
        knots: inner,
    }
}

/// Runs the acceleration proof for support or follower leg `i` along `unit`: the profile's
/// jerk between its knots bounds `s'''`, and where its acceleration jumps (no finite peak
/// jerk) the proof splits its intervals at the inner knots.
fn prove_leg_accelerations<T: Real, const N: usize, P: Profile<T>>(
    plan: &PosturePlan<T, N, P>,
    unit: &AttitudeTrajectory<T, Scaled<T, P>>,
    i: usize,
    goal: RateGoal<T>,
) -> Result<RateProof<T>, (T, RateFailure<T>)> {
    let leg = &plan.config.robot.legs()[i];
    let profile = unit.profile();
    let knots = profile.knots();
    let motion = Motion::new(unit.path(), ProfilePeaks::of(profile), foot_motion(plan, i));
    let motion = jerk_motion(unit, motion, knots.as_slice());
    prove_accelerations(
        leg,
        &plan.branches[i],
        &motion,
        |tau| {
            let x = profile.sample(tau);
            (x.velocity, x.acceleration)
        },
        |tau| plan.heel_acceleration(unit, tau, i),
        goal,
    )
}

/// Proves that a foot held at `foot` in the body frame stays more than `clearance` above
/// `plane` while the body moves along `path`: its height `h(s) = n·(R(E(s))·f + c(s) − p₀)`
/// changes at most `L = (|Δα| + |Δβ| + |Δγ|)·|f| + |Δc|` per unit of s, so on an interval of
/// half-width `h` around `m` it is at least `h(m) − h·L`. Intervals are halved
/// until that bound clears, or a midpoint does not (the refusal names it). Returns the proven
/// lower bound of the height.
fn prove_air_height<T: Real>(
    foot: &Vector3<T>,
    leg: usize,
    plane: &Plane<T>,
    path: &AttitudePath<T>,
    clearance: T,
    start: usize,
) -> Result<T, Error> {
    let delta = path.delta();
    let eps = T::default_epsilon();
    let grow = T::one() + c::<T>(64.0) * eps;
    let slope = turn_rate_bound(&delta) * foot.norm() * grow + path.translation().norm() * grow;
    let far = path
        .start_position()
        .norm()
        .max(path.target_position().norm());
    let round = c::<T>(64.0) * eps * (foot.norm() + plane.point.norm() + far);
    let height = |s: T| plane.height_of(&(path.at(s).matrix() * foot + path.position_at(s)));
    let mut lowest = T::max_value().unwrap_or(T::one());
    let two: T = c(2.0);
    prove_by_halving(start.clamp(1, 4096), VISIT_BUDGET, |a: T, b: T| {
        let m = (a + b) / two;
        let h_m = height(m);
        let refuse = Error::GroundContact {
            leg,
            height: f64_of(h_m),
            clearance: f64_of(clearance),
            at_s: f64_of(m),
        };
        if h_m <= clearance || !h_m.is_finite() {
            return Err(refuse);
        }
        let low = h_m - (b - a) / two * slope - round;
        if low > clearance {
            lowest = lowest.min(low);
            Ok(Verdict::Proven)
        } else {
            Ok(Verdict::Unproven(refuse))
        }
    })?;
    Ok(lowest)
}

#[cfg(test)]
mod tests {
    //! The rate proof run on its own against the Section 5 plan's legs, with goals the planner
    //! does not ask for: past its budget, above a fixed goal, and how much work it takes.
    use super::*;
    use crate::planner::certify::RATE_INTERVAL_BUDGET;
    use crate::{HexapodPlanner, PlanRequest};

    type Paper = PosturePlan<f64, 6, crate::AnyProfile<f64>>;

    fn section5(period: PeriodChoice<f64>) -> Paper {
        let planner = HexapodPlanner::new(PlannerConfig {
            period,
            ..PlannerConfig::new(crate::paper_prototype::<f64>())
        });
        planner.plan(&PlanRequest::paper_section5()).unwrap()
    }

    /// Each component's largest `|f(τ)|` at 20 001 instants, and when.
    pub(super) fn peaks_of(f: impl Fn(f64) -> Vector3<f64>) -> [(f64, f64); 3] {
        let mut peaks = [(0.0f64, 0.0f64); 3];
        for k in 0..=20_000 {
            let tau = f64::from(k) / 20_000.0;
            let f = f(tau);
            for j in 0..3 {
                if f[j].abs() > peaks[j].0 {
                    peaks[j] = (f[j].abs(), tau);
                }
            }
        }
        peaks
    }

    /// Leg `i`'s largest `|dq_j/dτ|` at 20 001 instants, and when.
    fn sampled_peaks(
        plan: &Paper,
        unit: &AttitudeTrajectory<f64, Scaled<f64, crate::AnyProfile<f64>>>,
        i: usize,
    ) -> [(f64, f64); 3] {
        peaks_of(|tau| plan.heel_point(unit, tau, i).unwrap().1)
    }

    /// A tight proof started low: inside the budget, never below the values found, and within
    /// the tolerance of them (or of the floor, the tolerance times the largest).
    pub(super) fn assert_risen_to(proof: &RateProof<f64>, peaks: &[(f64, f64); 3], what: &str) {
        assert!(proof.intervals < RATE_INTERVAL_BUDGET, "{what}: {proof:?}");
        let largest = peaks.iter().fold(0.0f64, |a, p| a.max(p.0));
        for j in 0..3 {
            let want = peaks[j].0.max(largest * RATE_PROOF_TOLERANCE / 2.0);
            assert!(proof.bounds[j] >= peaks[j].0, "{what}: {proof:?}");
            assert!(
                proof.bounds[j] <= want * (1.0 + 3.0 * RATE_PROOF_TOLERANCE),
                "{what}, joint {j}: {proof:?} against {peaks:?}"
            );
        }
    }

    /// A goal ten times the peaks but just under the largest one's, and that joint.
    pub(super) fn under_the_peak(peaks: &[(f64, f64); 3]) -> ([f64; 3], usize) {
        let j = (0..3)
            .max_by(|&a, &b| peaks[a].0.total_cmp(&peaks[b].0))
            .unwrap();
        let mut goal = peaks.map(|p| p.0 * 10.0);
        goal[j] = peaks[j].0 * (1.0 - 1e-3);
        (goal, j)
    }

    /// A proof against [`under_the_peak`]'s goal must be refused at a midpoint where `at` (the
    /// value the proof looks at) is above the goal, with that value, naming the joint. Returns
    /// where it was refused.
    pub(super) fn assert_refused_with_found(
        proved: Result<RateProof<f64>, (f64, RateFailure<f64>)>,
        (goal, j): ([f64; 3], usize),
        at: impl Fn(f64) -> Vector3<f64>,
        what: &str,
    ) -> f64 {
        let (tau, failure) = proved.unwrap_err();
        let RateFailure::Exceeds { joint, value } = failure else {
            panic!("{what}: {failure:?}");
        };
        assert_eq!(joint.index(), j, "{what}");
        assert_eq!(value, at(tau)[j].abs(), "{what}");
        assert!(value > goal[j], "{what}");
        tau
    }

    /// Asked for bounds within 10⁻¹² of the rates found, the first-order proof cannot get
    /// there within its budget: it stops halving there and keeps the bounds it proved, which
    /// still hold.
    #[test]
    fn a_tight_rate_proof_past_its_budget_keeps_what_it_proved() {
        let plan = section5(PeriodChoice::Natural);
        let unit = plan.trajectory.with_period(1.0).unwrap();
        for i in [0, 1] {
            let peaks = sampled_peaks(&plan, &unit, i);
            let goal = RateGoal::Tight {
                start: peaks.map(|p| p.0),
                rtol: 1e-12,
            };
            let proof = leg_rate_proof(&plan, &unit, i, goal, false).unwrap();
            assert!(proof.intervals >= RATE_INTERVAL_BUDGET, "{proof:?}");
            assert!(
                proof.intervals < RATE_INTERVAL_BUDGET + 32 * 64,
                "{proof:?}"
            );
            for j in 0..3 {
                assert!(proof.bounds[j] >= peaks[j].0, "leg {}: {proof:?}", i + 1);
            }
        }
    }

    /// The second-order bound closes in on a smooth peak with the square of the width: the
    /// same goal within 10⁻¹² of the rates found is met in a few hundred intervals. Within
    /// 10⁻¹⁵, less than the rounding margin of 64 ε every bound carries, it cannot be met, and
    /// the proof stops halving at the narrowest width, before the budget, keeping what it
    /// proved.
    #[test]
    fn a_second_order_rate_proof_meets_a_tight_goal_in_few_intervals() {
        let plan = section5(PeriodChoice::Natural);
        let unit = plan.trajectory.with_period(1.0).unwrap();
        for i in [0, 1] {
            let peaks = sampled_peaks(&plan, &unit, i);
            let goal = |rtol| RateGoal::Tight {
                start: peaks.map(|p| p.0),
                rtol,
            };
            let proof = prove_leg_rates(&plan, &unit, i, goal(1e-12)).unwrap();
            assert!(proof.intervals < 2000, "{proof:?}");
            assert_risen_to(&proof, &peaks, &format!("leg {}", i + 1));
            let proof = prove_leg_rates(&plan, &unit, i, goal(1e-15)).unwrap();
            assert!(proof.intervals < RATE_INTERVAL_BUDGET, "{proof:?}");
            for j in 0..3 {
                assert!(proof.bounds[j] >= peaks[j].0, "leg {}: {proof:?}", i + 1);
            }
        }
    }

    /// A tight goal started at half the rates found rises to what the proof finds, and ends
    /// within the tolerance of the largest rates, inside the budget.
    #[test]
    fn a_tight_goal_started_low_rises_to_the_rates_found() {
        let plan = section5(PeriodChoice::Natural);
        let unit = plan.trajectory.with_period(1.0).unwrap();
        for i in [0, 1, 2, 5] {
            let peaks = sampled_peaks(&plan, &unit, i);
            let goal = RateGoal::Tight {
                start: peaks.map(|p| p.0 / 2.0),
                rtol: RATE_PROOF_TOLERANCE,
            };
            let proof = prove_leg_rates(&plan, &unit, i, goal).unwrap();
            assert_risen_to(&proof, &peaks, &format!("leg {}", i + 1));
        }
    }

    /// A goal just under a joint's largest rate is refused at the first midpoint found above
    /// it, with the rate found there (not a bound), near when the rate peaks.
    #[test]
    fn a_rate_found_above_a_fixed_goal_is_refused_with_that_rate() {
        let plan = section5(PeriodChoice::Natural);
        let unit = plan.trajectory.with_period(1.0).unwrap();
        for i in [0, 1, 5] {
            let peaks = sampled_peaks(&plan, &unit, i);
            let (goal, j) = under_the_peak(&peaks);
            let tau = assert_refused_with_found(
                prove_leg_rates(&plan, &unit, i, RateGoal::Below(goal)),
                (goal, j),
                |tau| plan.heel_point(&unit, tau, i).unwrap().1,
                &format!("leg {}", i + 1),
            );
            assert!(
                (tau - peaks[j].1).abs() < 0.05,
                "leg {}: {tau} {:?}",
                i + 1,
                peaks[j]
            );
        }
    }

    /// How many intervals the Section 5 rate proofs take, at the natural period and asked for
    /// bounds within the planner's tolerance of the sampled peaks: a regression pin on the
    /// proof's work (it is planning time) and on how tight its bounds are, each held within 2%
    /// either way of what it took when the pin was set (natural: the 32 starting intervals;
    /// tight: 134, 124, 130, 88 for legs 1, 2, 3, 6). With the first-order bound alone the
    /// tight proofs took 1900, 2152, 1838 and 1412, and the follower's natural one 46.
    #[test]
    fn the_section5_rate_proofs_take_few_intervals() {
        let plan = section5(PeriodChoice::Natural);
        let unit = plan.trajectory.with_period(1.0).unwrap();
        let period = plan.period();
        for (i, natural_then, tight_then) in [(0, 32, 134), (1, 32, 124), (2, 32, 130), (5, 32, 88)]
        {
            let limits = plan.report.rate_limits[i];
            let natural =
                prove_leg_rates(&plan, &unit, i, RateGoal::Below(limits.map(|l| l * period)))
                    .unwrap();
            let peaks = sampled_peaks(&plan, &unit, i);
            let tight = prove_leg_rates(
                &plan,
                &unit,
                i,
                RateGoal::Tight {
                    start: peaks.map(|p| p.0),
                    rtol: RATE_PROOF_TOLERANCE,
                },
            )
            .unwrap();
            let within = |now: usize, then: usize| now * 50 <= then * 51 && now * 51 >= then * 50;
            assert!(
                within(natural.intervals, natural_then),
                "leg {}: {natural:?}",
                i + 1
            );
            assert!(
                within(tight.intervals, tight_then),
                "leg {}: {tight:?}",
                i + 1
            );
            for j in 0..3 {
                assert!(tight.bounds[j] >= peaks[j].0, "leg {}: {tight:?}", i + 1);
                assert!(
                    tight.bounds[j]
                        <= peaks[j].0.max(
                            tight.bounds.iter().fold(0.0, |a: f64, &b| a.max(b))
                                * RATE_PROOF_TOLERANCE
                        ) * (1.0 + 2.0 * RATE_PROOF_TOLERANCE),
                    "leg {}: {tight:?} against {peaks:?}",
                    i + 1
                );
            }
        }
    }
}

#[cfg(test)]
mod acceleration_tests {
    //! The acceleration proof run on its own against the Section 5 plan's legs, with the paper's
    //! S-curve and with the trapezoid, whose acceleration jumps at its knots.
    use super::tests::{assert_refused_with_found, assert_risen_to, peaks_of, under_the_peak};
    use super::*;
    use crate::planner::certify::{RATE_INTERVAL_BUDGET, START_INTERVALS};
    use crate::{AnyProfile, PlanRequest, PosturePlanner};

    type Paper = PosturePlan<f64, 6, AnyProfile<f64>>;
    type Unit = AttitudeTrajectory<f64, Scaled<f64, AnyProfile<f64>>>;

    fn section5(profile: AnyProfile<f64>) -> (Paper, Unit) {
        let planner = PosturePlanner::new(PlannerConfig {
            profile,
            ..PlannerConfig::new(crate::paper_prototype::<f64>())
        });
        let plan = planner.plan(&PlanRequest::paper_section5()).unwrap();
        let unit = plan.trajectory.with_period(1.0).unwrap();
        (plan, unit)
    }

    /// Leg `i`'s largest `|d²q_j/dτ²|` at 20 001 instants, and when.
    fn sampled_peaks(plan: &Paper, unit: &Unit, i: usize) -> [(f64, f64); 3] {
        peaks_of(|tau| plan.heel_acceleration(unit, tau, i).unwrap()[2])
    }

    /// The trapezoid with knots at 0.29 and 0.71: inside a starting interval (dyadic knots
    /// would never be), on the far side of its midpoint from the accelerating segment, so
    /// that the midpoint sees the cruise.
    fn trapezoid() -> AnyProfile<f64> {
        AnyProfile::from(crate::Trapezoidal::new(1.0, 0.29).unwrap())
    }

    fn profiles() -> [AnyProfile<f64>; 2] {
        [AnyProfile::paper(), trapezoid()]
    }

    /// A tight goal started at half the accelerations found rises to what the proof finds and
    /// ends within the tolerance of the largest accelerations found (or of the floor), inside
    /// the budget, for support legs and the follower, with either profile.
    #[test]
    fn a_tight_acceleration_proof_rises_to_the_accelerations_found() {
        for profile in profiles() {
            let (plan, unit) = section5(profile);
            for i in [0, 1, 2, 5] {
                let peaks = sampled_peaks(&plan, &unit, i);
                let goal = RateGoal::Tight {
                    start: peaks.map(|p| p.0 / 2.0),
                    rtol: RATE_PROOF_TOLERANCE,
                };
                let proof = prove_leg_accelerations(&plan, &unit, i, goal).unwrap();
                assert_risen_to(&proof, &peaks, &format!("{profile:?} leg {}", i + 1));
            }
        }
    }

    /// A goal just under a joint's largest acceleration is refused at the first midpoint found
    /// above it, with the acceleration found there, near when it peaks; one just above it is
    /// proven.
    #[test]
    fn an_acceleration_found_above_a_fixed_goal_is_refused_with_it() {
        for profile in profiles() {
            let (plan, unit) = section5(profile);
            for i in [0, 1, 5] {
                let peaks = sampled_peaks(&plan, &unit, i);
                let (mut goal, j) = under_the_peak(&peaks);
                assert_refused_with_found(
                    prove_leg_accelerations(&plan, &unit, i, RateGoal::Below(goal)),
                    (goal, j),
                    |tau| plan.heel_acceleration(&unit, tau, i).unwrap()[2],
                    &format!("{profile:?} leg {}", i + 1),
                );
                goal[j] = peaks[j].0 * 1.01;
                let proof =
                    prove_leg_accelerations(&plan, &unit, i, RateGoal::Below(goal)).unwrap();
                assert!(proof.bounds[j] <= goal[j] && proof.bounds[j] >= peaks[j].0);
            }
        }
    }

    /// How many intervals the Section 5 acceleration proofs take, asked for bounds within the
    /// planner's tolerance of the accelerations found, with the paper's S-curve and the
    /// trapezoid: a regression pin on the proof's work (planning time, and how tight its jerk
    /// bounds are: looser ones cost more, unsound tighter ones less), each held within 2% of
    /// what it took when the pin was set (S-curve:
    /// 3528, 598, 338, 186 for legs 1, 2, 3, 6; trapezoid: 3118, 394, 1276, 474).
    #[test]
    fn the_section5_acceleration_proofs_take_few_intervals() {
        for (profile, then) in [
            (AnyProfile::paper(), [3528, 598, 338, 186]),
            (trapezoid(), [3118, 394, 1276, 474]),
        ] {
            let (plan, unit) = section5(profile);
            for (k, i) in [0, 1, 2, 5].into_iter().enumerate() {
                let peaks = sampled_peaks(&plan, &unit, i);
                let goal = RateGoal::Tight {
                    start: peaks.map(|p| p.0),
                    rtol: RATE_PROOF_TOLERANCE,
                };
                let proof = prove_leg_accelerations(&plan, &unit, i, goal).unwrap();
                assert!(
                    proof.intervals * 50 <= then[k] * 51 && proof.intervals * 50 >= then[k] * 49,
                    "{profile:?} leg {}: {proof:?}",
                    i + 1
                );
            }
        }
    }

    /// An interval that contains one of the trapezoid's knots is bounded on each side from
    /// that side's own midpoint: the proof looks at `(a + κ)/2` and `(κ + b)/2`, never at the
    /// interval's own midpoint, which may lie on the other side of the jump.
    #[test]
    fn an_interval_across_a_knot_is_bounded_from_each_side() {
        let (plan, unit) = section5(trapezoid());
        let knots = unit.profile().knots();
        let inner = &knots.as_slice()[1..3];
        let i = 1;
        let leg = &plan.config.robot.legs()[i];
        let profile = unit.profile();
        let peaks = ProfilePeaks {
            s3: profile.peak_jerk_between_knots(),
            ..ProfilePeaks::of(profile)
        };
        let motion = JerkMotion {
            motion: Motion::new(unit.path(), peaks, FootMotion::Fixed(&plan.stance.feet[i])),
            turn_cubed: turn_cubed(&unit.path().delta()),
            knots: inner,
        };
        let seen = core::cell::RefCell::new(std::vec::Vec::new());
        let found = sampled_peaks(&plan, &unit, i);
        prove_accelerations(
            leg,
            &plan.branches[i],
            &motion,
            |tau| {
                let x = profile.sample(tau);
                (x.velocity, x.acceleration)
            },
            |tau| {
                seen.borrow_mut().push(tau);
                plan.heel_acceleration(&unit, tau, i)
            },
            RateGoal::Below(found.map(|p| p.0 * 2.0)),
        )
        .unwrap();
        let seen = seen.into_inner();
        let n = START_INTERVALS as f64;
        for &kn in inner {
            let k = (kn * n).floor();
            let (a, b) = (k / n, (k + 1.0) / n);
            assert!(a < kn && kn < b);
            assert!(seen.contains(&((a + kn) / 2.0)), "{kn}: {seen:?}");
            assert!(seen.contains(&((kn + b) / 2.0)), "{kn}: {seen:?}");
            assert!(!seen.contains(&((a + b) / 2.0)), "{kn}: {seen:?}");
        }
    }

    /// Where the trapezoid's acceleration jumps, the proof bounds each side from its own
    /// segment: the bound is at least the larger side's value, and splitting at the knots is
    /// what makes it converge (without the split, the interval across a knot is never proven
    /// tight and a tight goal runs out of budget).
    #[test]
    fn the_trapezoids_jumps_are_bounded_from_either_side() {
        let (plan, unit) = section5(trapezoid());
        let knot = unit.profile().knots().as_slice()[1];
        for i in [0, 1] {
            let peaks = sampled_peaks(&plan, &unit, i);
            let sides =
                [knot - 1e-9, knot + 1e-9].map(|t| plan.heel_acceleration(&unit, t, i).unwrap()[2]);
            let jump = (sides[0] - sides[1]).abs().max();
            assert!(jump > 1e-3 * peaks[1].0, "leg {}: {sides:?}", i + 1);
            let goal = RateGoal::Tight {
                start: peaks.map(|p| p.0),
                rtol: RATE_PROOF_TOLERANCE,
            };
            let proof = prove_leg_accelerations(&plan, &unit, i, goal).unwrap();
            for j in 0..3 {
                let side = sides[0][j].abs().max(sides[1][j].abs());
                assert!(proof.bounds[j] >= side, "leg {}: {proof:?}", i + 1);
            }
            assert!(proof.intervals < RATE_INTERVAL_BUDGET, "{proof:?}");
        }
    }
}
