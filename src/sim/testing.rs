//! What the simulator's unit tests share: the Section 5 stance and a noise-free IMU.

use super::{ImuConfig, SimConfig, SimRobot};
use crate::planner::PlanRequest;
use crate::robot::paper_prototype;

/// The Section 5 stance (legs 1, 2, 3, 6 grounded; 4 and 5 in the air) at E_f.
pub(super) fn section5(config: SimConfig) -> SimRobot<6> {
    let req = PlanRequest::<f64, 6>::paper_section5();
    SimRobot::new(
        paper_prototype(),
        config,
        req.joints,
        req.grounded,
        req.from,
    )
    .unwrap()
}

/// The default configuration with a noise-free, unbiased IMU.
pub(super) fn quiet() -> SimConfig {
    SimConfig {
        imu: ImuConfig {
            attitude_noise: 0.0,
            rate_noise: 0.0,
            attitude_bias: [0.0; 3],
            rate_bias: [0.0; 3],
            ..ImuConfig::default()
        },
        ..SimConfig::default()
    }
}
