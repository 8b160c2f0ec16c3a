//! Targets computed from what the robot measures: levelling the body, laying it parallel to
//! the ground, and shifting it before a leg lifts. Each returns the request with its target
//! pose filled in, to be planned like any other.

use nalgebra::Vector3;

use crate::attitude::Attitude;
use crate::error::{f64_of, Error};
use crate::mapping::Stance;
use crate::planner::{Ground, PlanRequest, PlannerConfig};
use crate::robot::Robot;
use crate::scalar::{c, Real};
use crate::stability::{pressure_centre, BodyMotion, Plane, SupportPolygon};

/// How far inside its limits (rad) every grounded joint must stay at the end of a shift
/// before a lift, so that the planner's proof, which needs some room, can pass: 10⁻³ rad.
pub const SHIFT_LIMIT_CLEARANCE: f64 = 1e-3;

impl<T: Real, const N: usize> PlanRequest<T, N> {
    /// The target that makes the body horizontal: the measured attitude [`from`](Self::from)
    /// (the IMU's, so its pitch and roll are the body's tilt against gravity) with pitch and roll
    /// set to zero and the yaw kept; the body origin moved along gravity to `height` (m) above the
    /// plane fitted through the grounded feet, straight above (or below) where it stands.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for a height that is not between 0 and the longest leg's reach;
    /// [`Error::TooFewSupportLegs`] or [`Error::Degenerate`] when fewer than three grounded feet
    /// span a plane; the measurement's own errors ([`Stance::measure`]).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// use hexapose::{paper_prototype, Attitude, HexapodPlanner, PlanRequest};
    /// let robot = paper_prototype::<f64>();
    /// // Standing tilted by 4° of pitch and 3° of roll.
    /// let tilted = Attitude::from_degrees([10.0, 4.0, 3.0]);
    /// let req = PlanRequest::attitude([Vector3::new(0.0, 0.3, -1.6); 6], [true; 6], tilted, tilted)
    ///     .level(&robot, 0.09)?;
    /// assert_eq!(req.to.to_degrees()[1..], [0.0, 0.0]);
    /// assert_relative_eq!(req.to.yaw, tilted.yaw);
    /// let plan = HexapodPlanner::paper().plan(&req)?;
    /// assert_eq!(plan.sample(plan.period())?.attitude, req.to);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn level(self, robot: &Robot<T, N>, height: T) -> Result<Self, Error> {
        check_height(robot, height)?;
        let plane = self.support_plane(robot)?;
        let mut out = self;
        out.to = Attitude::new(self.from.yaw, T::zero(), T::zero());
        let below = plane.project_vertically(&self.from_position);
        out.to_position = below + Vector3::z() * height;
        Ok(out)
    }

    /// The target that lays the body parallel to the plane fitted through the grounded feet:
    /// its z axis along the plane's normal, the measured yaw kept, and the body origin moved
    /// along the normal to `height` (m) above the plane.
    ///
    /// # Errors
    /// As [`level`](Self::level).
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// use hexapose::{paper_prototype, Attitude, PlanRequest, Plane};
    /// let robot = paper_prototype::<f64>();
    /// let req = PlanRequest::attitude([Vector3::new(0.0, 0.3, -1.6); 6], [true; 6],
    ///     Attitude::from_degrees([0.0, 3.0, 0.0]), Attitude::zero())
    ///     .parallel_to_ground(&robot, 0.1)?;
    /// // Level feet in the body frame tilted by 3°: the ground is tilted by 3° in the world,
    /// // and the body turns back parallel to it (here, to where it already is).
    /// assert_relative_eq!(req.to.pitch, 3f64.to_radians(), epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn parallel_to_ground(self, robot: &Robot<T, N>, height: T) -> Result<Self, Error> {
        check_height(robot, height)?;
        let plane = self.support_plane(robot)?;
        let n = plane.normal;
        // Rz(α)·Rx(β)·Ry(γ)·ẑ = n with the yaw α kept: in the yawed frame n' = Rz(−α)·n,
        // Rx(β)·Ry(γ)·ẑ = (sin γ, −sin β·cos γ, cos β·cos γ).
        let (sa, ca) = self.from.yaw.sin_cos();
        let nx = ca * n.x + sa * n.y;
        let ny = -sa * n.x + ca * n.y;
        let gamma = nx.clamp(-T::one(), T::one()).asin();
        let beta = (-ny).atan2(n.z);
        let mut out = self;
        out.to = Attitude::new(self.from.yaw, beta, gamma);
        out.to_position =
            self.from_position - n * plane.height_of(&self.from_position) + n * height;
        Ok(out)
    }

    /// The target that moves the body, at its measured attitude and in the plane of the ground,
    /// toward the deepest point of the support polygon *without* leg `leg` (0-based), so that the
    /// leg can then be lifted with at least `margin` (m) of static margin.
    ///
    /// The centre of pressure at rest moves with the body by the same in-plane shift, so the
    /// ideal shift takes it to [`SupportPolygon::deepest_point`] of the other grounded feet.
    /// Where the grounded legs' joints would leave their limits (by less than
    /// [`SHIFT_LIMIT_CLEARANCE`]) or their reach before that, the shift stops at the last pose
    /// that keeps them (found along the straight shift at 1/64 steps, then by bisection); the
    /// planner then proves the whole path when the request is planned. The ground is the
    /// configuration's [`Ground`]; the CoM, gravity and the margin are those of `config`.
    ///
    /// # Errors
    /// [`Error::NoStableShift`] when the margin without the leg stays below `margin`;
    /// [`Error::InvalidParameter`] for a leg index past the last leg, a leg that is not
    /// grounded, or a margin that is not finite; [`Error::TooFewSupportLegs`] when fewer than
    /// three other legs are grounded; the measurement's and the configuration's own errors.
    ///
    /// # Example
    /// ```
    /// use hexapose::nalgebra::Vector3;
    /// use hexapose::{paper_prototype, Attitude, PlanRequest, PlannerConfig, PosturePlanner};
    /// let config = PlannerConfig::new(paper_prototype::<f64>());
    /// let standing = PlanRequest::attitude([Vector3::new(0.0, 0.3, -1.6); 6], [true; 6],
    ///     Attitude::zero(), Attitude::zero());
    /// // Ready to lift leg 1 (index 0) with 3 cm of margin on the other five.
    /// let req = standing.shift_for_lift(&config, 0, 0.03)?;
    /// assert!(req.to_position.norm() > 0.005);
    /// let plan = PosturePlanner::new(config).plan(&req)?;
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn shift_for_lift(
        self,
        config: &PlannerConfig<T, N>,
        leg: usize,
        margin: T,
    ) -> Result<Self, Error> {
        config.validate()?;
        self.validate()?;
        let robot = &config.robot;
        if leg >= N {
            return Err(Error::InvalidParameter {
                name: "leg to lift",
                reason: "is past the last leg (legs are indexed from 0 here)",
                value: leg as f64,
            });
        }
        if !self.grounded[leg] {
            return Err(Error::InvalidParameter {
                name: "leg to lift",
                reason: "is not grounded: it is already in the air",
                value: leg as f64,
            });
        }
        if !margin.is_finite() {
            return Err(Error::InvalidParameter {
                name: "margin",
                reason: "must be finite (m)",
                value: f64_of(margin),
            });
        }
        let start = self.start_pose();
        let stance = Stance::measure(robot, &self.joints, self.grounded, &start)?;
        let plane = match config.ground {
            Ground::Given(p) => Plane::new(p.normal, p.point)?,
            Ground::Fitted => fitted(&stance.feet, &self.grounded)?,
        };
        let mut others = self.grounded;
        others[leg] = false;
        let polygon = SupportPolygon::new(&plane, &stance.feet, &others)?;
        let rotation = start.attitude.matrix();
        let cop = pressure_centre(
            &plane,
            &config.mass,
            &BodyMotion {
                position: start.position,
                ..BodyMotion::at_rest(rotation)
            },
            config.gravity,
        )?;
        let (deepest, best) = polygon.deepest_point();
        // Already as deep as the search found (a middle leg, whose neighbours' polygon has a
        // ridge of deepest points through the body): no shift.
        let shift = if polygon.margin(&cop) >= best {
            Vector3::zeros()
        } else {
            deepest - cop
        };
        // Every grounded leg (the one to lift included: it stays down until the shift ends)
        // reaches its foot inside its limits, with room, at the shifted pose.
        let room: T = c(SHIFT_LIMIT_CLEARANCE);
        // The attitude and each leg's branch stay as measured: computed once, not per try.
        let rt = rotation.transpose();
        let branches: [_; N] = core::array::from_fn(|i| robot.legs()[i].branch(&stance.held[i]));
        let fits = |lambda: T| {
            let c = start.position + shift * lambda;
            robot.legs().iter().enumerate().all(|(i, l)| {
                !self.grounded[i]
                    || l.solve_on(&(rt * (stance.feet[i] - c) - l.mount()), &branches[i])
                        .is_ok_and(|s| l.limit_clearance(&s.joints) >= room)
            })
        };
        let steps = 64usize;
        let mut lambda = T::zero();
        let mut blocked = None;
        for k in 1..=steps {
            let next = c::<T>(k as f64) / c::<T>(steps as f64);
            if fits(next) {
                lambda = next;
            } else {
                blocked = Some(next);
                break;
            }
        }
        if let Some(mut bad) = blocked {
            for _ in 0..40 {
                let mid = (lambda + bad) / c::<T>(2.0);
                if fits(mid) {
                    lambda = mid;
                } else {
                    bad = mid;
                }
            }
        }
        let reached = polygon.margin(&(cop + shift * lambda));
        if best < margin || !best.is_finite() {
            // No shift could do it: the deepest point itself is too shallow.
            return Err(Error::NoStableShift {
                leg: leg + 1,
                margin: f64_of(best),
                required: f64_of(margin),
                limited: false,
            });
        }
        if reached < margin || !reached.is_finite() {
            return Err(Error::NoStableShift {
                leg: leg + 1,
                margin: f64_of(reached),
                required: f64_of(margin),
                limited: true,
            });
        }
        let mut out = self;
        out.to = self.from;
        out.to_position = start.position + shift * lambda;
        Ok(out)
    }

    /// The plane fitted through the grounded feet at the measured pose.
    fn support_plane(&self, robot: &Robot<T, N>) -> Result<Plane<T>, Error> {
        self.validate()?;
        let stance = Stance::measure(robot, &self.joints, self.grounded, &self.start_pose())?;
        fitted(&stance.feet, &self.grounded)
    }
}

/// The plane fitted through the feet with `grounded[i]` (in leg order).
pub(super) fn fitted<T: Real, const N: usize>(
    feet: &[Vector3<T>; N],
    grounded: &[bool; N],
) -> Result<Plane<T>, Error> {
    let mut pts = [Vector3::zeros(); N];
    let mut n = 0;
    for (f, &g) in feet.iter().zip(grounded) {
        if g {
            pts[n] = *f;
            n += 1;
        }
    }
    Plane::through_points(&pts[..n])
}

fn check_height<T: Real, const N: usize>(robot: &Robot<T, N>, height: T) -> Result<(), Error> {
    let reach = robot
        .legs()
        .iter()
        .map(|l| {
            let k = l.links();
            k.coxa + k.femur + k.tibia
        })
        .fold(T::zero(), |a, b| a.max(b));
    let h = f64_of(height);
    if !(h > 0.0 && height <= reach) {
        return Err(Error::OutOfRange {
            name: "body height",
            value: h,
            min: 0.0,
            max: f64_of(reach),
            unit: "m",
            hint: "the height of the body origin above the ground, at most the longest leg's \
                   reach (coxa + femur + tibia); heights are in metres",
        });
    }
    Ok(())
}
