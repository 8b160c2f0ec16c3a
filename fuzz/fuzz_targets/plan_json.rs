//! Plans deserialised from arbitrary bytes as JSON, in f64 and f32: never a panic, every refusal
//! printable, and a plan that loads is one the planner made: it samples only finite joints
//! inside their angle limits and, to the proof's tolerance, their rate limits, and it
//! serialises and loads back equal.
//!
//! Loading a plan plans its stored request again, so one input costs a planning run (about a
//! millisecond from the seeds; more when a mutation raises the stored sample counts).
#![no_main]

use hexapose::{AnyProfile, PosturePlan};
use hexapose_fuzz::{finite, finite3, note, oracle, printable, within_limits, Float};
use libfuzzer_sys::fuzz_target;
use serde::de::DeserializeOwned;
use serde::Serialize;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    check::<f64>(text);
    check::<f32>(text);
});

/// A sampled rate may pass its limit by the proof's tolerance (1e-3 relative at the shortest
/// period) and f32 rounding, no more.
const RATE_TOLERANCE: f64 = 2e-3;

fn check<T: Float + Serialize + DeserializeOwned>(text: &str) {
    let plan = match serde_json::from_str::<PosturePlan<T, 6, AnyProfile<T>>>(text) {
        Ok(plan) => plan,
        Err(e) => return printable(&e),
    };
    note!(
        "loaded: roles {:?}, period {:?}",
        plan.roles(),
        plan.period()
    );
    let period = plan.period();
    finite("period", period);
    assert!(period > T::zero(), "RANGE: period {period:?}");
    for k in 0..=16 {
        let t = period * T::of(k as f64 / 16.0);
        oracle(plan.sample(t), |s| {
            finite("margin", s.margin);
            for (i, leg) in plan.robot().legs().iter().enumerate() {
                finite3("joints", &s.legs[i].joints);
                finite3("joint rates", &s.legs[i].rates);
                finite3("foot", &s.feet[i]);
                within_limits("loaded plan's joints", leg, &s.legs[i].joints);
                let lim = leg.limits();
                for (j, max) in [lim.coxa.max_rate, lim.femur.max_rate, lim.tibia.max_rate]
                    .into_iter()
                    .enumerate()
                {
                    let rate = s.legs[i].rates[j].abs().to64();
                    assert!(
                        rate <= max.to64() * (1.0 + RATE_TOLERANCE),
                        "LIMIT: leg {} joint {j} rate {rate} above its limit {max:?} at t = {t:?}",
                        i + 1
                    );
                }
            }
        });
    }
    // What loads serialises and loads back to the same plan.
    let json = serde_json::to_string(&plan).expect("a loaded plan serialises");
    let back: PosturePlan<T, 6, AnyProfile<T>> =
        serde_json::from_str(&json).expect("and loads back");
    assert_eq!(back, plan, "JSON round trip");
}
