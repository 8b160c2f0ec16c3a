//! A plan loaded from a file is the plan its own configuration and request give: a round trip
//! is equal, and a file whose period, roles, report or plane was edited is refused with a
//! message naming the value and both numbers. Loading plans the request again, so nothing
//! loads that the planner would refuse.
#![cfg(feature = "serde")]

use hexapose::{
    AnyProfile, Error, HexapodPlanner, PeriodChoice, PlanRequest, PlannerConfig, PosturePlan,
    PosturePlanner, Quintic,
};
use serde_json::{json, Value};

type Plan = PosturePlan<f64, 6, AnyProfile<f64>>;

fn paper_plan() -> Plan {
    HexapodPlanner::<f64>::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("the paper's plan")
}

/// The plan's JSON with `edit` applied, loaded.
fn load_edited(plan: &Plan, edit: impl FnOnce(&mut Value)) -> Result<Plan, String> {
    let mut value = serde_json::to_value(plan).expect("serialises");
    edit(&mut value);
    serde_json::from_value::<Plan>(value).map_err(|e| e.to_string())
}

/// The refusal of an edited file, which must name `field` and say it was planned again.
fn refusal(plan: &Plan, edit: impl FnOnce(&mut Value), field: &str) -> String {
    let err = load_edited(plan, edit).expect_err("an edited plan must be refused");
    assert!(
        err.contains(&format!("the plan file's {field} is ")),
        "{err:?} should name {field}"
    );
    assert!(err.contains("planning its config and request"), "{err}");
    err
}

/// The largest joint rate of any sample (rad/s).
fn fastest_joint(plan: &Plan) -> f64 {
    plan.samples(500.0)
        .expect("a positive rate")
        .map(|s| {
            let s = s.expect("samples");
            s.legs.iter().map(|l| l.rates.amax()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_plan_round_trips_equal_through_every_json_reader() {
    let plan = paper_plan();
    let text = serde_json::to_string(&plan).expect("serialises");
    let from_str: Plan = serde_json::from_str(&text).expect("from_str");
    assert_eq!(from_str, plan);
    let from_reader: Plan = serde_json::from_reader(text.as_bytes()).expect("from_reader");
    assert_eq!(from_reader, plan);
    let value = serde_json::to_value(plan).expect("value");
    let from_value: Plan = serde_json::from_value(value).expect("from_value");
    assert_eq!(from_value, plan);
    // What it was planned from travels with it.
    assert_eq!(from_str.request(), &PlanRequest::paper_section5());
    assert_eq!(from_str.config(), &PlannerConfig::paper());
}

/// Plans of other kinds round-trip too: in f32, with another profile type, and with the
/// linear baseline, whose infinite peak accelerations JSON writes as `null`.
#[test]
fn other_plans_round_trip_equal() {
    let plan = HexapodPlanner::<f32>::paper()
        .plan(&PlanRequest::paper_section5())
        .expect("f32");
    let text = serde_json::to_string(&plan).expect("serialises");
    let back: PosturePlan<f32, 6, AnyProfile<f32>> = serde_json::from_str(&text).expect("f32");
    assert_eq!(back, plan);

    let planner = HexapodPlanner::<f64>::paper();
    let quintic = planner
        .plan_with_profile(
            &PlanRequest::paper_section5(),
            Quintic::new(2.5).expect("q"),
        )
        .expect("a quintic plan");
    let text = serde_json::to_string(&quintic).expect("serialises");
    let back: PosturePlan<f64, 6, Quintic<f64>> = serde_json::from_str(&text).expect("quintic");
    assert_eq!(back, quintic);

    let linear = PosturePlanner::new(PlannerConfig {
        profile: AnyProfile::<f64>::linear(3.0).expect("linear"),
        ..PlannerConfig::paper()
    })
    .plan(&PlanRequest::paper_section5())
    .expect("a linear plan");
    assert!(linear.report().peak_accelerations[0][0].is_infinite());
    let text = serde_json::to_string(&linear).expect("serialises");
    let back: Plan = serde_json::from_str(&text).expect("linear");
    assert_eq!(back, linear);
}

/// Before, a period edited from 1.989 s to 0.2 s loaded, and the plan drove a joint at about
/// 600°/s against its 300°/s limit; the planner refuses that period.
#[test]
fn an_edited_period_is_refused() {
    let plan = paper_plan();
    let limit = plan.robot().legs()[0].limits().femur.max_rate;
    assert!(fastest_joint(&plan) <= limit);
    let fast = PosturePlanner::new(PlannerConfig {
        period: PeriodChoice::Fixed(0.2),
        ..PlannerConfig::paper()
    })
    .plan(&PlanRequest::paper_section5());
    assert!(matches!(fast, Err(Error::JointLimit { .. })), "{fast:?}");
    let err = refusal(
        &plan,
        |v| v["trajectory"]["profile"]["period"] = json!(0.2),
        "trajectory.profile.period",
    );
    assert!(
        err.contains("is 0.2, but planning its config and request again gives 1.98888"),
        "{err}"
    );
    // A negative or zero period is no period at all.
    for bad in [-0.2, 0.0] {
        let err = load_edited(&plan, |v| v["trajectory"]["profile"]["period"] = json!(bad))
            .expect_err("refused");
        assert!(err.contains("period T: must be positive"), "{err}");
    }
    // The period the configuration asks for is planned again and checked like any other.
    let err =
        load_edited(&plan, |v| v["config"]["period"] = json!({"fixed": 0.2})).expect_err("refused");
    assert!(err.contains("which refuses them"), "{err}");
    assert!(err.contains("rate"), "{err}");
}

#[test]
fn forged_roles_report_and_plane_are_refused() {
    let plan = paper_plan();
    assert_eq!(plan.roles()[0], hexapose::LegRole::Follower);
    let err = refusal(&plan, |v| v["roles"][0] = json!("support"), "roles[0]");
    assert!(err.contains("is `support`"), "{err}");
    assert!(err.contains("gives `follower`"), "{err}");
    refusal(&plan, |v| v["roles"][3] = json!("support"), "roles[3]");
    // The report: a better margin, a negative shortest period, a lower peak rate.
    refusal(
        &plan,
        |v| v["report"]["min_margin"] = json!(0.5),
        "report.min_margin",
    );
    refusal(
        &plan,
        |v| v["report"]["shortest_period"] = json!(-1.0),
        "report.shortest_period",
    );
    refusal(
        &plan,
        |v| v["report"]["peak_rates"][0][1] = json!(0.001),
        "report.peak_rates[0][1]",
    );
    refusal(
        &plan,
        |v| v["report"]["certificates"][3] = v["report"]["certificates"][0].clone(),
        "report.certificates[3]",
    );
    // The plane moved by a centimetre, and a swing's landing point.
    refusal(
        &plan,
        |v| {
            let z = v["polygon"]["plane"]["point"][2].as_f64().expect("z");
            v["polygon"]["plane"]["point"][2] = json!(z + 0.01);
        },
        "polygon.plane.point[2]",
    );
    refusal(
        &plan,
        |v| v["swings"][0]["to"][0] = json!(0.0),
        "swings[0].to[0]",
    );
    // Edits below rounding are not refusals; the plan returned is the one planned again.
    let nudged = load_edited(&plan, |v| {
        let m = v["report"]["min_margin"].as_f64().expect("margin");
        v["report"]["min_margin"] = json!(m * (1.0 + 1e-12));
    })
    .expect("rounding is not an edit");
    assert_eq!(nudged, plan);
}

/// What the plan was planned from is checked by planning it: a request or configuration
/// edited on its own disagrees with the rest of the file, or is refused by the planner.
#[test]
fn edited_inputs_are_planned_again() {
    let plan = paper_plan();
    // Another target: the first value that disagrees is wherever the new plan first differs.
    let err = load_edited(&plan, |v| v["request"]["to"]["pitch"] = json!(0.3))
        .expect_err("another target");
    assert!(err.starts_with("the plan file's "), "{err}");
    let err = load_edited(&plan, |v| {
        for leg in v["config"]["robot"]["legs"].as_array_mut().expect("legs") {
            leg["limits"]["femur"]["max_rate"] = json!(0.1);
        }
    })
    .expect_err("slower servos");
    assert!(err.contains("which refuses them"), "{err}");
    assert!(err.contains("femur rate"), "{err}");
    let err = load_edited(&plan, |v| v["config"]["gravity"] = json!(0.0)).expect_err("gravity");
    assert!(err.contains("gravity"), "{err}");
    let err = load_edited(&plan, |v| v["request"]["grounded"][3] = json!(true))
        .expect_err("a leg put down");
    assert!(err.contains("planning"), "{err}");
    // A configuration value the plan does not depend on beyond passing its checks.
    let relaxed =
        load_edited(&plan, |v| v["config"]["stability_threshold"] = json!(0.02)).expect("loads");
    assert_eq!(relaxed.config().stability_threshold, 0.02);
    assert_eq!(relaxed.period(), plan.period());
}

/// A file without what the plan was planned from, or with fields the form does not have,
/// is refused by its shape.
#[test]
fn a_file_must_carry_its_inputs() {
    let plan = paper_plan();
    let err = load_edited(&plan, |v| {
        v.as_object_mut().expect("object").remove("request");
    })
    .expect_err("no request");
    assert!(err.contains("missing field `request`"), "{err}");
    let err = load_edited(&plan, |v| v["extra"] = json!(1)).expect_err("unknown");
    assert!(err.contains("unknown field `extra`"), "{err}");
}

/// The error itself: the path, both values, and what to do.
#[test]
fn the_mismatch_error_says_where_and_what() {
    let plan = paper_plan();
    let mut value = serde_json::to_value(plan).expect("value");
    value["report"]["checked_instants"] = json!(3);
    let err = serde_json::from_value::<Plan>(value).expect_err("refused");
    let text = err.to_string();
    let planned = plan.report().checked_instants;
    assert!(
        text.starts_with(&format!(
            "the plan file's report.checked_instants is 3, but planning its config and request \
             again gives {planned}: the file was edited or comes from another version; plan the \
             request again"
        )),
        "{text}"
    );
}
