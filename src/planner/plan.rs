//! The finished plan: roles, period, footholds, the validation report, and allocation-free
//! sampling (Eq. 12, 22, 26 at any instant).

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::{f64_of, Error, Joint, LimitKind};
use crate::mapping::{leg_motion, swing_motion, BodyPose, LegMotion, PoseFrame, Stance};
use crate::planner::extrema::Troughs;
use crate::planner::foothold::{footholds, Swing};
use crate::planner::roles::judge;
use crate::planner::timing::shortest_period;
use crate::planner::{Ground, LegRole, PeriodChoice, PlanRequest, PlannerConfig};
use crate::profile::{representable, Profile};
use crate::robot::Robot;
use crate::scalar::{c, Real};
use crate::stability::{pressure_centre, BodyMotion, MassProperties, Plane, SupportPolygon};

/// The relative slack allowed on a rate or acceleration limit at validation: 1 ppm, which
/// covers the golden-section peak search and nothing more. The shortest period is rounded up by
/// the same amount.
pub const LIMIT_SLACK: f64 = 1e-6;

/// Everything about the plan at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned")
)]
pub struct PlanSample<T: Real, const N: usize> {
    /// The time (s), clamped to `[0, period]`.
    pub time: T,
    /// The profile value s(t) ∈ [0, 1].
    pub s: T,
    /// The attitude E(t).
    pub attitude: Attitude<T>,
    /// The Euler rates Ė(t) (rad/s).
    pub attitude_rates: Attitude<T>,
    /// The Euler accelerations Ë(t) (rad/s²).
    pub attitude_accelerations: Attitude<T>,
    /// Every leg's joint angles and rates.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub legs: [LegMotion<T>; N],
    /// Every foot in W (m): fixed for support legs, on its swing for followers, and where the
    /// held joints put it for legs in the air.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub feet: [Vector3<T>; N],
    /// The centre-of-pressure stability margin (m), inertial term included.
    pub margin: T,
}

/// A follower foot's position, velocity and acceleration in W.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FootState<T: Real> {
    /// Position (m).
    pub position: Vector3<T>,
    /// Velocity (m/s).
    pub velocity: Vector3<T>,
    /// Acceleration (m/s²).
    pub acceleration: Vector3<T>,
}

/// What validation measured on the finished plan.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned")
)]
pub struct ValidationReport<T: Real, const N: usize> {
    /// The static margin at the start, at rest (m): MODEL §8's definition of S_cop.
    pub static_margin: T,
    /// The smallest margin over the plan, inertial term included (m).
    pub min_margin: T,
    /// When it occurs (s).
    pub min_margin_time: T,
    /// The smallest joint-limit clearance of any support or follower joint (rad).
    pub min_clearance: T,
    /// The leg (1-based) where it occurs.
    pub min_clearance_leg: usize,
    /// The joint where it occurs.
    pub min_clearance_joint: Joint,
    /// When it occurs (s).
    pub min_clearance_time: T,
    /// The peak |θ̇| of each joint (rad/s).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub peak_rates: [[T; 3]; N],
    /// When each peak occurs (s).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub peak_rate_times: [[T; 3]; N],
    /// Each joint's rate limit (rad/s), for comparison.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub rate_limits: [[T; 3]; N],
    /// The peak |θ̈| of each joint (rad/s²), from the normalised-time analysis. It is `+∞` for
    /// every moving joint when the profile's velocity steps (the linear baseline), which is the
    /// true value; such a plan is refused only where a joint has an acceleration limit.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub peak_accelerations: [[T; 3]; N],
    /// The shortest period the rate and acceleration limits allow (s).
    pub shortest_period: T,
    /// How many instants were checked.
    pub checked_instants: usize,
}

/// A planned posture adjustment. Build it with
/// [`PosturePlanner`](crate::PosturePlanner); sample it with [`PosturePlan::sample`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned, \
                   P: serde::Serialize + serde::de::DeserializeOwned")
)]
pub struct PosturePlan<T: Real, const N: usize, P> {
    robot: Robot<T, N>,
    stance: Stance<T, N>,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    roles: [LegRole; N],
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    swings: [Option<Swing<T>>; N],
    /// The body-frame feet of the legs in the air (their joints are held), computed once.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    held_feet: [Vector3<T>; N],
    profile: P,
    natural: T,
    period: T,
    from: Attitude<T>,
    to: Attitude<T>,
    polygon: SupportPolygon<T, N>,
    mass: MassProperties<T>,
    gravity: T,
    threshold: T,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    rate_peaks: [[T; 3]; N],
    /// Where each rate peak is, in normalised time.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    rate_peak_taus: [[T; 3]; N],
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    acc_peaks: [[T; 3]; N],
    report: ValidationReport<T, N>,
}

impl<T: Real, const N: usize, P: Profile<T>> PosturePlan<T, N, P> {
    /// The role of each leg.
    pub fn roles(&self) -> &[LegRole; N] {
        &self.roles
    }

    /// The period T (s).
    pub fn period(&self) -> T {
        self.period
    }

    /// The start and target attitudes (E_f, E_a).
    pub fn attitudes(&self) -> (Attitude<T>, Attitude<T>) {
        (self.from, self.to)
    }

    /// The new foothold of each follower leg in W (m); `None` for the other legs.
    pub fn footholds(&self) -> [Option<Vector3<T>>; N] {
        self.swings.map(|s| s.map(|s| s.to))
    }

    /// The swing of each follower leg; `None` for the other legs.
    pub fn swings(&self) -> &[Option<Swing<T>>; N] {
        &self.swings
    }

    /// The fixed feet and held joints the plan started from.
    pub fn stance(&self) -> &Stance<T, N> {
        &self.stance
    }

    /// The support polygon (support feet on the ground plane).
    pub fn support_polygon(&self) -> &SupportPolygon<T, N> {
        &self.polygon
    }

    /// The ground plane.
    pub fn ground(&self) -> &Plane<T> {
        self.polygon.plane()
    }

    /// The profile that shapes s(t), at its natural duration.
    pub fn profile(&self) -> &P {
        &self.profile
    }

    /// The robot.
    pub fn robot(&self) -> &Robot<T, N> {
        &self.robot
    }

    /// What validation measured.
    pub fn report(&self) -> &ValidationReport<T, N> {
        &self.report
    }

    /// The shortest period this plan's shape would allow if every leg's joints had the rate
    /// limits `limits` (rad/s, for θ1, θ2, θ3) and no acceleration limit: `max_ij P_ij / V_j`
    /// (MODEL §6). Use it to ask what Table 2's V_e would have allowed.
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest, PAPER_TABLE2_RATE_LIMITS_DEG_S};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let ve = PAPER_TABLE2_RATE_LIMITS_DEG_S.map(f64::to_radians);
    /// // V_e is far slower than the servos: the maneuver would need several seconds.
    /// assert!(plan.shortest_period_with_rate_limits(ve) > plan.period());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn shortest_period_with_rate_limits(&self, limits: [T; 3]) -> T {
        let mut t = T::zero();
        for (i, role) in self.roles.iter().enumerate() {
            if *role == LegRole::Air {
                continue;
            }
            for j in 0..3 {
                t = t.max(self.rate_peaks[i][j] / limits[j]);
            }
        }
        t
    }

    /// The plan at time `t` (s), clamped to `[0, T]`: the attitude with its rates and
    /// accelerations, all joint angles and rates, the feet and the margin. Allocation-free.
    ///
    /// # Errors
    /// Only for a `t` that is NaN ([`Error::NonFinite`]); the plan was validated at
    /// construction, so every instant of it maps.
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let end = plan.sample(plan.period())?;
    /// approx::assert_relative_eq!(end.attitude.to_degrees()[1], 18.0, epsilon = 1e-9);
    /// assert!(end.margin > 0.04);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn sample(&self, t: T) -> Result<PlanSample<T, N>, Error> {
        if !t.is_finite() {
            return Err(Error::NonFinite {
                what: "sample time",
                leg: None,
            });
        }
        self.eval(t, self.period)
    }

    /// Samples at `rate` Hz from t = 0 to t = T inclusive (the last sample is at exactly T).
    ///
    /// # Example
    /// ```
    /// use hexapose::{HexapodPlanner, PlanRequest};
    /// let plan = HexapodPlanner::<f64>::paper().plan(&PlanRequest::paper_section5())?;
    /// let n = plan.samples(100.0).count();
    /// assert_eq!(n, 200); // 0, 0.01, ..., 1.98, then T = 1.98889
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn samples(&self, rate: T) -> Samples<'_, T, N, P> {
        let steps = if rate.is_finite() && rate > T::zero() {
            let n = (self.period * rate).floor();
            f64_of(n).min(1e9) as usize
        } else {
            0
        };
        Samples {
            plan: self,
            rate,
            k: 0,
            steps,
            last_done: false,
        }
    }

    /// A follower's foot position, velocity and acceleration at `t` (s), or `None` for a leg
    /// that is not a follower (or a NaN `t`).
    pub fn follower_foot(&self, leg: usize, t: T) -> Option<FootState<T>> {
        let swing = self.swings.get(leg)?.as_ref()?;
        if !t.is_finite() {
            return None;
        }
        let tau = (t / self.period).clamp(T::zero(), T::one());
        let (p, v, a) = swing.at(tau);
        Some(FootState {
            position: p,
            velocity: v / self.period,
            acceleration: a / (self.period * self.period),
        })
    }

    /// The profile state (s, ṡ, s̈, s⃛) at time `t` for a period.
    fn profile_at(&self, t: T, period: T) -> (T, T, T, T) {
        let k = self.natural / period;
        let u = t.clamp(T::zero(), period) * k;
        let ps = self.profile.sample(u);
        (
            ps.position,
            ps.velocity * k,
            ps.acceleration * k * k,
            ps.jerk * k * k * k,
        )
    }

    fn eval(&self, t: T, period: T) -> Result<PlanSample<T, N>, Error> {
        let t = t.clamp(T::zero(), period);
        let (s, sd, sdd, _) = self.profile_at(t, period);
        let delta = self.to - self.from;
        let attitude = self.from + delta * s;
        let rates = delta * sd;
        let accelerations = delta * sdd;
        let (rotation, omega, omega_dot) = attitude.motion(&rates, &accelerations);
        let frame =
            PoseFrame::from_rotation(&rotation, &Vector3::zeros(), &omega, &Vector3::zeros());
        let tau = t / period;
        let mut legs = [LegMotion::default(); N];
        let mut feet = self.stance.feet;
        let time = f64_of(t);
        for (i, (out, leg)) in legs.iter_mut().zip(self.robot.legs()).enumerate() {
            *out = match self.roles[i] {
                LegRole::Support => leg_motion(leg, &frame, &self.stance.feet[i])
                    .map_err(|e| e.with_leg(i + 1).at_time(time))?,
                LegRole::Follower => {
                    let (p, v) = match &self.swings[i] {
                        Some(sw) => {
                            let (p, v, _) = sw.at(tau);
                            (p, v / period)
                        }
                        None => (self.stance.feet[i], Vector3::zeros()),
                    };
                    feet[i] = p;
                    swing_motion(leg, &frame, &p, &v)
                        .map_err(|e| e.with_leg(i + 1).at_time(time))?
                }
                LegRole::Air => {
                    feet[i] = rotation * self.held_feet[i];
                    LegMotion {
                        joints: self.stance.held[i],
                        rates: Vector3::zeros(),
                    }
                }
            };
        }
        let motion = BodyMotion {
            rotation,
            position: Vector3::zeros(),
            omega,
            omega_dot,
            acceleration: Vector3::zeros(),
        };
        let p = pressure_centre(self.polygon.plane(), &self.mass, &motion, self.gravity)?;
        Ok(PlanSample {
            time: t,
            s,
            attitude,
            attitude_rates: rates,
            attitude_accelerations: accelerations,
            legs,
            feet,
            margin: self.polygon.margin(&p),
        })
    }

    /// The static margin (at rest) at attitude `e`.
    fn static_margin(&self, e: &Attitude<T>) -> Result<T, Error> {
        let p = pressure_centre(
            self.polygon.plane(),
            &self.mass,
            &BodyMotion::at_rest(e.matrix()),
            self.gravity,
        )?;
        Ok(self.polygon.margin(&p))
    }

    /// The joint rates of leg `i` at normalised time τ for period 1, i.e. dq/dτ.
    fn leg_rate_tau(&self, i: usize, tau: T) -> Result<Vector3<T>, Error> {
        Ok(self.eval(tau, T::one())?.legs[i].rates)
    }

    /// The normalised-time instants to analyse, in increasing order: a uniform grid of
    /// `samples + 1` instants with the profile's interior knots merged in (where a profile
    /// changes phase, a rate can have a corner).
    fn analysis_instants(&self, samples: usize, mut f: impl FnMut(T)) {
        let n: T = c(samples as f64);
        let knots = self.profile.knots();
        let mut knots = knots
            .as_slice()
            .iter()
            .map(|&k| k / self.natural)
            .peekable();
        let mut last: Option<T> = None;
        let mut emit = |tau: T, f: &mut dyn FnMut(T)| {
            if last.is_none_or(|l| tau > l) {
                last = Some(tau);
                f(tau);
            }
        };
        for k in 0..=samples {
            let tau = c::<T>(k as f64) / n;
            while let Some(kt) = knots.next_if(|&kt| kt < tau) {
                if kt > T::zero() {
                    emit(kt, &mut f);
                }
            }
            emit(tau, &mut f);
        }
    }
}

/// An iterator over a plan's samples at a fixed rate; see [`PosturePlan::samples`].
#[derive(Debug)]
pub struct Samples<'a, T: Real, const N: usize, P> {
    plan: &'a PosturePlan<T, N, P>,
    rate: T,
    k: usize,
    steps: usize,
    last_done: bool,
}

impl<T: Real, const N: usize, P: Profile<T>> Iterator for Samples<'_, T, N, P> {
    type Item = Result<PlanSample<T, N>, Error>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.last_done {
            return None;
        }
        if self.k <= self.steps {
            let t = c::<T>(self.k as f64) / self.rate;
            self.k += 1;
            // Skip a grid point that lands within rounding of T: the final sample is T itself.
            let eps = self.plan.period * c::<T>(1e-12);
            if t < self.plan.period - eps {
                return Some(self.plan.sample(t));
            }
        }
        self.last_done = true;
        Some(self.plan.sample(self.plan.period))
    }
}

/// Builds and validates a plan (the planner's steps 1-4).
pub(crate) fn build<T: Real, const N: usize, P: Profile<T> + Clone>(
    config: &PlannerConfig<T, N>,
    request: &PlanRequest<T, N>,
    profile: P,
) -> Result<PosturePlan<T, N, P>, Error> {
    let robot = &config.robot;
    let start = BodyPose::from_attitude(request.from);
    let stance = Stance::measure(robot, &request.joints, request.grounded, &start)?;

    // Legs in the air hold their joints: those must be inside the limits.
    for (i, leg) in robot.legs().iter().enumerate() {
        if !request.grounded[i] {
            leg.check_limits(&request.joints[i])
                .map_err(|e| e.with_leg(i + 1).at_time(0.0))?;
        }
    }

    // Step 1: Algorithm 1 along the whole path.
    let judgement = judge(
        robot,
        &stance,
        &request.from,
        &request.to,
        config.path_samples,
    );
    let roles = judgement.map(|j| j.role);
    let support = roles.map(|r| r == LegRole::Support);
    let count = support.iter().filter(|&&s| s).count();
    if count < 3 {
        return Err(Error::TooFewSupportLegs { count, required: 3 });
    }

    // The ground plane and the support polygon.
    let plane = match config.ground {
        Ground::Given(p) => Plane::new(p.normal, p.point)?,
        Ground::Fitted => {
            let mut pts = [Vector3::zeros(); N];
            let mut n = 0;
            for (i, &s) in support.iter().enumerate() {
                if s {
                    pts[n] = stance.feet[i];
                    n += 1;
                }
            }
            Plane::through_points(&pts[..n])?
        }
    };
    let polygon = SupportPolygon::new(&plane, &stance.feet, &support)?;

    let natural = profile.duration();
    let mut plan = PosturePlan {
        robot: *robot,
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
        profile,
        natural,
        period: natural,
        from: request.from,
        to: request.to,
        polygon,
        mass: config.mass,
        gravity: config.gravity,
        threshold: config.stability_threshold,
        rate_peaks: [[T::zero(); 3]; N],
        rate_peak_taus: [[T::zero(); 3]; N],
        acc_peaks: [[T::zero(); 3]; N],
        report: ValidationReport {
            static_margin: T::zero(),
            min_margin: T::zero(),
            min_margin_time: T::zero(),
            min_clearance: T::zero(),
            min_clearance_leg: 0,
            min_clearance_joint: Joint::Coxa,
            min_clearance_time: T::zero(),
            peak_rates: [[T::zero(); 3]; N],
            peak_rate_times: [[T::zero(); 3]; N],
            rate_limits: robot.legs().map(|l| {
                let lim = l.limits();
                [lim.coxa.max_rate, lim.femur.max_rate, lim.tibia.max_rate]
            }),
            peak_accelerations: [[T::zero(); 3]; N],
            shortest_period: T::zero(),
            checked_instants: 0,
        },
    };

    // Step 3: follower footholds and swings, each checked along the normalised path.
    for i in 0..N {
        if roles[i] != LegRole::Follower {
            continue;
        }
        let leg = &robot.legs()[i];
        let (cands, n) = footholds(leg, i + 1, &plane, &request.to)?;
        let mut chosen = None;
        for &(target, _) in cands.iter().take(n) {
            plan.swings[i] = Some(Swing {
                from: stance.feet[i],
                to: target,
                up: plane.normal,
                height: config.swing_height,
                shape: config.swing_shape,
            });
            if follower_fits(&plan, i, config.path_samples) {
                chosen = plan.swings[i];
                break;
            }
        }
        if chosen.is_none() {
            return Err(Error::NoFoothold { leg: i + 1 });
        }
    }

    // Step 4: peaks in normalised time, then the period.
    analyse_peaks(&mut plan, config.path_samples)?;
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
    let bottleneck = shortest_period(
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
    let k = natural / period;
    if !(k.is_finite()
        && representable(plan.profile.peak_velocity(), k, 1)
        && representable(plan.profile.peak_acceleration(), k, 2)
        && representable(plan.profile.peak_jerk(), k, 3))
    {
        return Err(Error::InvalidParameter {
            name: "period",
            reason: "too far from the profile's own duration for the scalar type",
            value: f64_of(period),
        });
    }
    if let (Some(b), false) = (bottleneck, matches!(config.period, PeriodChoice::Shortest)) {
        if period * slack < b.period {
            return Err(limit_refusal(
                &plan,
                b.leg - 1,
                b.joint,
                b.acceleration,
                period,
            ));
        }
    }

    // Validation, lengthening the shortest period while only the inertial term breaks the margin.
    let mut attempts = 0;
    loop {
        plan.period = period;
        match validate(&mut plan, config.validation_samples) {
            Ok(()) => break,
            Err(Error::Unstable {
                time,
                margin,
                threshold,
            }) => {
                let e = plan.from + (plan.to - plan.from) * plan.profile_at(c(time), period).0;
                let static_ok = plan.static_margin(&e).is_ok_and(|m| m >= plan.threshold);
                if matches!(config.period, PeriodChoice::Shortest) && static_ok && attempts < 16 {
                    period *= c(1.25);
                    attempts += 1;
                    continue;
                }
                return Err(Error::Unstable {
                    time,
                    margin,
                    threshold,
                });
            }
            Err(e) => return Err(e),
        }
    }
    Ok(plan)
}

/// How many local extrema of each sampled quantity are refined between samples.
const TROUGHS: usize = 4;

/// `true` when follower `i`'s swing stays reachable and inside the limits along the whole
/// normalised path (period 1).
fn follower_fits<T: Real, const N: usize, P: Profile<T>>(
    plan: &PosturePlan<T, N, P>,
    i: usize,
    samples: usize,
) -> bool {
    let leg = &plan.robot.legs()[i];
    let clearance = |tau: T| match plan.eval(tau, T::one()) {
        Ok(s) => leg.limit_clearance(&s.legs[i].joints),
        Err(_) => -T::one(),
    };
    let mut troughs = Troughs::<T, TROUGHS>::new();
    let n: T = c(samples as f64);
    for k in 0..=samples {
        let tau = c::<T>(k as f64) / n;
        let cl = clearance(tau);
        if cl < T::zero() {
            return false;
        }
        troughs.push(tau, cl);
    }
    troughs
        .refine(clearance, 40)
        .is_some_and(|(_, cl)| cl >= T::zero())
}

/// Fills `rate_peaks` (max |dq/dτ|) and `acc_peaks` (max |d²q/dτ²|) for every support and
/// follower joint.
fn analyse_peaks<T: Real, const N: usize, P: Profile<T>>(
    plan: &mut PosturePlan<T, N, P>,
    samples: usize,
) -> Result<(), Error> {
    // Peaks of |dq/dτ| are the troughs of −|dq/dτ|.
    let mut troughs = [[Troughs::<T, TROUGHS>::new(); 3]; N];
    let mut rate_peaks = [[T::zero(); 3]; N];
    let mut acc_peaks = [[T::zero(); 3]; N];
    let h: T = c(1e-5);
    let mut failure = None;
    plan.analysis_instants(samples, |tau| {
        if failure.is_some() {
            return;
        }
        let mid = match plan.eval(tau, T::one()) {
            Ok(s) => s,
            Err(e) => {
                failure = Some(e);
                return;
            }
        };
        // d²q/dτ² by a central difference of dq/dτ (one-sided at the ends).
        let lo = (tau - h).max(T::zero());
        let hi = (tau + h).min(T::one());
        let (a, b) = (plan.eval(lo, T::one()), plan.eval(hi, T::one()));
        for i in 0..N {
            if plan.roles[i] == LegRole::Air {
                continue;
            }
            let r = mid.legs[i].rates;
            for j in 0..3 {
                troughs[i][j].push(tau, -r[j].abs());
            }
            if let (Ok(a), Ok(b)) = (&a, &b) {
                let acc = (b.legs[i].rates - a.legs[i].rates) / (hi - lo);
                for j in 0..3 {
                    acc_peaks[i][j] = acc_peaks[i][j].max(acc[j].abs());
                }
            }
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
            let f = |tau: T| match plan.leg_rate_tau(i, tau) {
                Ok(r) => -r[j].abs(),
                Err(_) => T::zero(),
            };
            if let Some((tau, neg)) = troughs[i][j].refine(f, 40) {
                rate_peaks[i][j] = -neg;
                plan.rate_peak_taus[i][j] = tau;
            }
        }
    }
    // A profile whose velocity steps has infinite acceleration at the steps.
    if !plan.profile.peak_acceleration().is_finite() {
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
    i: usize,
    joint: Joint,
    acceleration: bool,
    period: T,
) -> Error {
    let j = joint.index();
    let lim = plan.robot.legs()[i].limits().get(joint);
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
        if let Ok(r) = plan.leg_rate_tau(i, tau) {
            if r[j].abs() > best {
                best = r[j].abs();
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

/// Checks the plan at its period at dense instants plus the profile knots, and fills the
/// report.
fn validate<T: Real, const N: usize, P: Profile<T>>(
    plan: &mut PosturePlan<T, N, P>,
    samples: usize,
) -> Result<(), Error> {
    let period = plan.period;
    let mut report = plan.report;
    report.static_margin = plan.static_margin(&plan.from)?;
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
    let snapshot = &*plan;
    snapshot.analysis_instants(samples, |tau| {
        if failure.is_some() {
            return;
        }
        let t = tau * period;
        let s = match snapshot.eval(t, period) {
            Ok(s) => s,
            Err(e) => {
                failure = Some(e);
                return;
            }
        };
        report.checked_instants += 1;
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
            .eval(tau * period, period)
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
