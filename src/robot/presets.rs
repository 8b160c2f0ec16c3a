//! Ready-made robots: the paper's prototype (Table 2, Eq. 7) and two other real layouts.

use super::{Hexapod, JointLimits, LegLimits, LegSpec, LegZeros, LinkLengths, Robot, Side};
use crate::scalar::{c, Real};

/// Table 2's "joint angular velocity range" V_e = (5, 20, 15)°/s for (θ1, θ2, θ3).
///
/// It is kept for reference only. The paper's own Section 5 maneuver at T = 1.98889 s needs up to
/// 38.9°/s on leg 6's hip ([model: profiles](crate::model#profiles)), so V_e cannot be the limits behind that period. The presets
/// use [`PRESET_SERVO_RATE_DEG_S`] instead.
pub const PAPER_TABLE2_RATE_LIMITS_DEG_S: [f64; 3] = [5.0, 20.0, 15.0];

/// The rate limit every preset gives every joint: 300°/s.
///
/// A conservative figure for the hobby servos such robots carry (a typical 4.8 V standard servo
/// turns 60° in about 0.15-0.2 s, that is 300-400°/s, unloaded).
pub const PRESET_SERVO_RATE_DEG_S: f64 = 300.0;

fn leg<T: Real>(
    mount_m: [f64; 3],
    mount_yaw_deg: f64,
    side: Side,
    links_m: [f64; 3],
    limits_deg: [[f64; 2]; 3],
) -> LegSpec<T> {
    let lim = |l: [f64; 2]| {
        JointLimits::from_degrees(super::DegreeLimits {
            min_deg: l[0],
            max_deg: l[1],
            max_rate_deg_s: PRESET_SERVO_RATE_DEG_S,
        })
    };
    LegSpec {
        mount: mount_m.map(c),
        mount_yaw: c(mount_yaw_deg.to_radians()),
        side,
        links: LinkLengths {
            coxa: c(links_m[0]),
            femur: c(links_m[1]),
            tibia: c(links_m[2]),
        },
        limits: LegLimits {
            coxa: lim(limits_deg[0]),
            femur: lim(limits_deg[1]),
            tibia: lim(limits_deg[2]),
        },
        zeros: LegZeros::identity(),
    }
}

/// Builds a robot from preset data that is valid by construction.
fn preset<T: Real, const N: usize>(specs: [LegSpec<T>; N]) -> Robot<T, N> {
    // The preset numbers are fixed constants that pass validation (tested below), so the
    // unchecked constructor is sound here and keeps the presets infallible.
    Robot::from_legs(specs.map(super::Leg::from_valid))
}

/// The paper's hexapod prototype (Table 2), laid out by Eq. 7, in SI units.
///
/// - links l1 = 6 cm, l2 = 7 cm, l3 = 13 cm;
/// - body pitch L = 10 cm, widths λ1 = 4 cm (front and rear heels), λ2 = 3 cm (middle heels);
/// - legs 1, 3, 5 on the left (mount yaw π), legs 2, 4, 6 on the right (mount yaw 0);
/// - θ1 ∈ [-30°, 30°], θ2 ∈ [-90°, 90°], θ3 ∈ [-150°, 0°];
/// - every joint limited to [`PRESET_SERVO_RATE_DEG_S`] = 300°/s, not Table 2's V_e (see
///   [`PAPER_TABLE2_RATE_LIMITS_DEG_S`]); no acceleration limit.
///
/// # Example
/// ```
/// use hexapose::approx::assert_relative_eq;
/// let robot = hexapose::paper_prototype::<f64>();
/// let leg2 = &robot.legs()[1];
/// assert_relative_eq!(leg2.mount().x, 0.02);
/// assert_relative_eq!(leg2.mount().y, 0.10);
/// assert_relative_eq!(leg2.links().tibia, 0.13);
/// ```
pub fn paper_prototype<T: Real>() -> Hexapod<T> {
    const LINKS: [f64; 3] = [0.06, 0.07, 0.13];
    const LIMITS: [[f64; 2]; 3] = [[-30.0, 30.0], [-90.0, 90.0], [-150.0, 0.0]];
    const L: f64 = 0.10;
    const LAMBDA1: f64 = 0.04;
    const LAMBDA2: f64 = 0.03;
    let l = |x: f64, y: f64| {
        leg(
            [x, y, 0.0],
            if x < 0.0 { 180.0 } else { 0.0 },
            if x < 0.0 { Side::Left } else { Side::Right },
            LINKS,
            LIMITS,
        )
    };
    preset([
        l(-LAMBDA1 / 2.0, L),
        l(LAMBDA1 / 2.0, L),
        l(-LAMBDA2 / 2.0, 0.0),
        l(LAMBDA2 / 2.0, 0.0),
        l(-LAMBDA1 / 2.0, -L),
        l(LAMBDA1 / 2.0, -L),
    ])
}

/// A PhantomX-style hexapod: corner legs mounted at ±45°, middle legs straight out.
///
/// Dimensions are representative of that class of robot, not a vendor's drawing:
/// coxa 5.2 cm, femur 6.6 cm, tibia 13.3 cm; front and rear heels at (±6, ±12) cm, middle heels
/// at (±10, 0) cm. Limits: θ1 ∈ [-60°, 60°], θ2 ∈ [-100°, 100°], θ3 ∈ [-150°, 0°], 300°/s.
/// Leg order and sides follow the paper: 1 front-left, 2 front-right, ..., 6 rear-right.
///
/// # Example
/// ```
/// use hexapose::approx::assert_relative_eq;
/// let robot = hexapose::corner_hexapod::<f64>();
/// // Leg 2 (front-right) points 45° from +x.
/// assert_relative_eq!(robot.legs()[1].spec().mount_yaw, 45f64.to_radians());
/// ```
pub fn corner_hexapod<T: Real>() -> Hexapod<T> {
    const LINKS: [f64; 3] = [0.052, 0.066, 0.133];
    const LIMITS: [[f64; 2]; 3] = [[-60.0, 60.0], [-100.0, 100.0], [-150.0, 0.0]];
    preset([
        leg([-0.06, 0.12, 0.0], 135.0, Side::Left, LINKS, LIMITS),
        leg([0.06, 0.12, 0.0], 45.0, Side::Right, LINKS, LIMITS),
        leg([-0.10, 0.0, 0.0], 180.0, Side::Left, LINKS, LIMITS),
        leg([0.10, 0.0, 0.0], 0.0, Side::Right, LINKS, LIMITS),
        leg([-0.06, -0.12, 0.0], -135.0, Side::Left, LINKS, LIMITS),
        leg([0.06, -0.12, 0.0], -45.0, Side::Right, LINKS, LIMITS),
    ])
}

/// A four-legged robot with corner legs at ±45°: 1 front-left, 2 front-right, 3 rear-left,
/// 4 rear-right. Coxa 4 cm, femur 8 cm, tibia 12 cm; heels at (±7, ±10) cm; limits
/// θ1 ∈ [-60°, 60°], θ2 ∈ [-100°, 100°], θ3 ∈ [-150°, 0°], 300°/s.
///
/// # Example
/// ```
/// let robot = hexapose::quadruped::<f32>();
/// assert_eq!(robot.leg_count(), 4);
/// ```
pub fn quadruped<T: Real>() -> Robot<T, 4> {
    const LINKS: [f64; 3] = [0.04, 0.08, 0.12];
    const LIMITS: [[f64; 2]; 3] = [[-60.0, 60.0], [-100.0, 100.0], [-150.0, 0.0]];
    preset([
        leg([-0.07, 0.10, 0.0], 135.0, Side::Left, LINKS, LIMITS),
        leg([0.07, 0.10, 0.0], 45.0, Side::Right, LINKS, LIMITS),
        leg([-0.07, -0.10, 0.0], -135.0, Side::Left, LINKS, LIMITS),
        leg([0.07, -0.10, 0.0], -45.0, Side::Right, LINKS, LIMITS),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_pass_validation() {
        assert!(Robot::new(paper_prototype::<f64>().specs()).is_ok());
        assert!(Robot::new(corner_hexapod::<f64>().specs()).is_ok());
        assert!(Robot::new(quadruped::<f64>().specs()).is_ok());
        assert!(Robot::new(paper_prototype::<f32>().specs()).is_ok());
    }

    #[test]
    fn paper_layout_follows_eq7() {
        let r = paper_prototype::<f64>();
        let expect = [
            (-0.02, 0.10),
            (0.02, 0.10),
            (-0.015, 0.0),
            (0.015, 0.0),
            (-0.02, -0.10),
            (0.02, -0.10),
        ];
        for (leg, (x, y)) in r.legs().iter().zip(expect) {
            approx::assert_relative_eq!(leg.mount().x, x, epsilon = 1e-15);
            approx::assert_relative_eq!(leg.mount().y, y, epsilon = 1e-15);
            let left = x < 0.0;
            assert_eq!(leg.spec().side == Side::Left, left);
        }
    }
}
