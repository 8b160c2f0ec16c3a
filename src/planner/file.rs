//! A plan's serialised form, and loading one: a plan is never taken from a file as it stands.
//! Deserialising reads what the plan was planned from (its configuration, robot included, and
//! its request) and what planning found, plans the request again with the stored profile, and
//! refuses the file unless every stored value agrees with the new plan to rounding
//! ([`first_difference`]); the new plan is the one returned.

use core::fmt;

use nalgebra::Vector3;
use serde::de::{self, DeserializeOwned};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::Error;
use crate::kinematics::Branch;
use crate::mapping::Stance;
use crate::planner::foothold::Swing;
use crate::planner::plan::{PosturePlan, ValidationReport};
use crate::planner::{LegRole, PlanRequest, PlannerConfig, PosturePlanner};
use crate::profile::{AttitudeTrajectory, Profile, Scaled};
use crate::scalar::Real;
use crate::serde_agree::{first_difference, Difference};
use crate::stability::SupportPolygon;

/// The serialised form of a [`PosturePlan`]: what it was planned from, then what planning
/// found, field for field.
#[derive(Serialize, Deserialize)]
#[serde(
    deny_unknown_fields,
    bound = "T: Real + Serialize + DeserializeOwned, \
             P: Profile<T> + Clone + Serialize + DeserializeOwned"
)]
struct PlanFile<T: Real, const N: usize, P> {
    config: PlannerConfig<T, N>,
    request: PlanRequest<T, N>,
    stance: Stance<T, N>,
    #[serde(with = "crate::serde_array")]
    roles: [LegRole; N],
    #[serde(with = "crate::serde_array")]
    swings: [Option<Swing<T>>; N],
    #[serde(with = "crate::serde_array")]
    held_feet: [Vector3<T>; N],
    trajectory: AttitudeTrajectory<T, Scaled<T, P>>,
    polygon: SupportPolygon<T, N>,
    #[serde(with = "crate::serde_array")]
    rate_peaks: [[T; 3]; N],
    #[serde(with = "crate::serde_array")]
    rate_peak_taus: [[T; 3]; N],
    #[serde(with = "crate::serde_array::unbounded")]
    acc_peaks: [[T; 3]; N],
    min_clearance_tau: T,
    #[serde(with = "crate::serde_array")]
    rate_bounds: [[T; 3]; N],
    #[serde(with = "crate::serde_array::unbounded")]
    acc_bounds: [[T; 3]; N],
    report: ValidationReport<T, N>,
    #[serde(with = "crate::serde_array")]
    branches: [Branch<T>; N],
}

impl<T: Real, const N: usize, P: Profile<T> + Clone> PlanFile<T, N, P> {
    fn of(plan: &PosturePlan<T, N, P>) -> Self {
        PlanFile {
            config: plan.config,
            request: plan.request,
            stance: plan.stance,
            roles: plan.roles,
            swings: plan.swings,
            held_feet: plan.held_feet,
            trajectory: plan.trajectory.clone(),
            polygon: plan.polygon,
            rate_peaks: plan.rate_peaks,
            rate_peak_taus: plan.rate_peak_taus,
            acc_peaks: plan.acc_peaks,
            min_clearance_tau: plan.min_clearance_tau,
            rate_bounds: plan.rate_bounds,
            acc_bounds: plan.acc_bounds,
            report: plan.report,
            branches: plan.branches,
        }
    }
}

impl<T, const N: usize, P> Serialize for PosturePlan<T, N, P>
where
    T: Real + Serialize + DeserializeOwned,
    P: Profile<T> + Clone + Serialize + DeserializeOwned,
{
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        PlanFile::of(self).serialize(s)
    }
}

/// Why a plan file was refused.
enum Refusal {
    /// Planning the stored configuration and request again failed.
    Replan(Error),
    /// A stored value disagrees with the new plan: where, the file's value, the new plan's.
    Mismatch(Difference),
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::Replan(e) => write!(
                f,
                "a plan file is checked by planning its config and request again, which \
                 refuses them: {e}"
            ),
            Refusal::Mismatch(d) => write!(
                f,
                "the plan file's {} is {}, but planning its config and request again gives \
                 {}: the file was edited or comes from another version; plan the request again",
                d.path, d.first, d.second
            ),
        }
    }
}

/// The plan a file describes: its request planned again with its configuration and profile,
/// once every stored value agrees with that plan to rounding.
fn replan<T, const N: usize, P, E>(file: PlanFile<T, N, P>) -> Result<PosturePlan<T, N, P>, E>
where
    T: Real + Serialize + DeserializeOwned,
    P: Profile<T> + Clone + Serialize + DeserializeOwned,
    E: de::Error,
{
    let profile = file.trajectory.profile().inner().clone();
    let planned = PosturePlanner::new(file.config)
        .plan_with_profile(&file.request, profile)
        .map_err(|e| E::custom(Refusal::Replan(e)))?;
    match first_difference(&file, &PlanFile::of(&planned)) {
        None => Ok(planned),
        Some(d) => Err(E::custom(Refusal::Mismatch(d))),
    }
}

impl<'de, T, const N: usize, P> Deserialize<'de> for PosturePlan<T, N, P>
where
    T: Real + Serialize + DeserializeOwned,
    P: Profile<T> + Clone + Serialize + DeserializeOwned,
{
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        replan(PlanFile::deserialize(d)?)
    }
}
