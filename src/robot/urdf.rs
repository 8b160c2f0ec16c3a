//! Robots from URDF (feature `urdf`): the legs found in a URDF's kinematic tree, each turned
//! into a [`LegSpec`] with the joint zeros and directions that make the URDF's joint values the
//! crate's joint values.
//!
//! # What is read
//!
//! Only the kinematic tree: links, joints, their origins (`xyz`, `rpy`), axes, types and limits
//! (`lower`, `upper`, `velocity`), and, with [`BodyOrigin::BaseInertial`], the base link's
//! inertial origin. Meshes, visuals, collisions, masses, inertias, efforts, dynamics, mimic and
//! safety tags are ignored.
//!
//! # Legs
//!
//! A leg is a chain from the base link (the one link that is no joint's child, or the one
//! named in [`UrdfOptions::base_link`]) through exactly three `revolute` joints, with any
//! number of `fixed` joints before, between and after them, to its foot: the one end link below
//! the third joint, or the link of [`UrdfOptions::foot_links`] on the chain. At the URDF's zero
//! pose, in the body frame:
//!
//! - the first joint's axis must be vertical (the coxa yaw), the second's and third's
//!   horizontal and parallel (femur and tibia pitch), within [`AXIS_TOLERANCE`];
//! - the foot must lie in the plane through the coxa axis at right angles to the pitch axes
//!   (the femur-tibia plane), within [`PLANE_TOLERANCE`].
//!
//! The leg's mount is the point of the coxa axis at the height of the femur axis, its mount
//! yaw the direction of that plane from the coxa axis towards the femur axis (towards the foot
//! when the femur axis is on the coxa axis), its links the distances coxa axis to femur axis,
//! femur axis to tibia axis and tibia axis to foot. The zeros make `q = direction·θ + offset`
//! hold for the URDF's joint values q: the coxa's offset is 0 (the mount yaw is the URDF's
//! zero), the femur's and tibia's offsets are minus their model angles at the URDF's zero pose
//! (times the direction), and each direction is +1 when the URDF axis turns the way the model
//! angle does. The limits are the URDF's `lower` and `upper`, in joint values, and its
//! `velocity` is the rate limit.
//!
//! # The body frame
//!
//! The crate's body frame has x to the right, y forward and z up ([model](crate::model)). A URDF
//! written to ROS's convention has x forward, y left and z up; [`UrdfAxes::RosXForward`] maps
//! it by the rotation Rz(+90°): body = (−y, x, z) of the base frame. [`UrdfAxes::XRightYForward`]
//! takes the base frame's axes as they are. The body origin (the centre of mass the attitude
//! turns about) is the base link's origin or its inertial origin ([`BodyOrigin`]).
//!
//! # Leg order
//!
//! Legs are numbered as the crate numbers them: front to back by the heel's y (heels within
//! 1 mm of the same y are one row), and in a row left to right by x. A hexapod with three rows
//! of two is then 1 front-left, 2 front-right, 3 middle-left, ... as in the paper.
//! [`UrdfRobot::legs`] keeps the URDF names of each leg's joints and foot link.

use std::collections::BTreeMap;
use std::fmt;
use std::format;
use std::string::{String, ToString};
use std::vec::Vec;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::{
    JointLimits, JointZero, LegLimits, LegSpec, LegZeros, LinkLengths, Robot, RobotSpec, Side,
};
use crate::error::Joint;
use crate::scalar::{c, Real};

/// How far (rad, as the sine of the angle) a joint axis may be from the direction the leg
/// pattern needs: 1e-6.
pub const AXIS_TOLERANCE: f64 = 1e-6;

/// How far (m) a foot may be from its leg's femur-tibia plane: 1e-6 m.
pub const PLANE_TOLERANCE: f64 = 1e-6;

/// Heels whose y differ by less than this (m) are one row in the leg order.
const ROW_TOLERANCE: f64 = 1e-3;

/// How the URDF's base frame is turned into the crate's body frame (x right, y forward, z up).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum UrdfAxes {
    /// ROS's convention (x forward, y left, z up): body = Rz(+90°)·base = (−y, x, z).
    RosXForward,
    /// The base frame already has the crate's axes (x right, y forward, z up).
    XRightYForward,
}

/// Which point of the base link is the body origin, the centre of mass the body turns about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum BodyOrigin {
    /// The base link's frame origin.
    BaseLink,
    /// The base link's `<inertial><origin xyz>` (its orientation is not used).
    BaseInertial,
}

/// How to read a URDF.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UrdfOptions<'a> {
    /// The base frame's axes.
    pub axes: UrdfAxes,
    /// The body origin.
    pub origin: BodyOrigin,
    /// The base link, or `None` for the tree's root.
    pub base_link: Option<&'a str>,
    /// Links that are feet: on each leg the one of these below its third joint is the foot.
    /// Empty: each leg's foot is the one end link below its third joint.
    pub foot_links: &'a [&'a str],
}

impl UrdfOptions<'_> {
    /// ROS's axes, the base link's origin, the tree's root, the end links as feet: what
    /// [`Robot::from_urdf_str`] and `Robot::load` use.
    pub fn ros() -> Self {
        UrdfOptions {
            axes: UrdfAxes::RosXForward,
            origin: BodyOrigin::BaseLink,
            base_link: None,
            foot_links: &[],
        }
    }
}

/// The URDF names of one leg.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UrdfLeg {
    /// The coxa, femur and tibia joints.
    pub joints: [String; 3],
    /// The foot link.
    pub foot: String,
}

/// A robot read from a URDF, with the URDF names of its legs (in the robot's leg order).
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfRobot<T: Real, const N: usize> {
    /// The robot.
    pub robot: Robot<T, N>,
    /// Each leg's URDF joint and foot link names; `legs[0]` is leg 1.
    pub legs: [UrdfLeg; N],
}

impl<T: Real, const N: usize> fmt::Display for UrdfRobot<T, N> {
    /// One block per leg: its joints' URDF names, mount, mount yaw, side, links, and per
    /// joint the zero offset, direction and limits (degrees for angles).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (leg, names)) in self.robot.legs().iter().zip(&self.legs).enumerate() {
            let s = leg.spec();
            let m = s.mount.map(crate::error::f64_of);
            writeln!(
                f,
                "leg {} ({:?}, foot `{}`): mount ({:.4}, {:.4}, {:.4}) m, yaw {:.2}°, links {:.4} {:.4} {:.4} m",
                i + 1,
                s.side,
                names.foot,
                m[0],
                m[1],
                m[2],
                crate::error::f64_of(s.mount_yaw).to_degrees(),
                crate::error::f64_of(s.links.coxa),
                crate::error::f64_of(s.links.femur),
                crate::error::f64_of(s.links.tibia),
            )?;
            for joint in Joint::ALL {
                let z = s.zeros.get(joint);
                let l = s.limits.get(joint);
                let d = |x: T| crate::error::f64_of(x).to_degrees();
                writeln!(
                    f,
                    "  {joint} `{}`: q = {:+}·θ {:+.3}°, limits [{:.2}°, {:.2}°], rate {:.1}°/s",
                    names.joints[joint.index()],
                    crate::error::f64_of(z.direction),
                    d(z.offset),
                    d(l.min),
                    d(l.max),
                    d(l.max_rate),
                )?;
            }
        }
        Ok(())
    }
}

/// Why a URDF could not be loaded as a robot.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum UrdfError {
    /// The text is not a URDF: the parser's message.
    Parse(String),
    /// The URDF parsed, but its legs could not be made into the robot: every problem, each
    /// naming the URDF joints and links.
    Refused(Vec<String>),
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UrdfError::Parse(m) => write!(f, "not a valid URDF: {m}"),
            UrdfError::Refused(problems) => {
                match problems.len() {
                    1 => write!(f, "1 problem with the URDF's legs:")?,
                    n => write!(f, "{n} problems with the URDF's legs:")?,
                }
                for p in problems {
                    write!(f, "\n  {p}")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for UrdfError {}

impl<T: Real, const N: usize> Robot<T, N> {
    /// A robot from URDF text, read with [`UrdfOptions::ros`]; see the
    /// [`urdf` module](crate::robot::urdf) for what is read and how.
    ///
    /// # Errors
    /// [`UrdfError::Parse`] for text that is not a URDF, [`UrdfError::Refused`] listing every
    /// problem with the legs.
    ///
    /// # Example
    /// ```
    /// use hexapose::Hexapod;
    /// let text = std::fs::read_to_string("robots/kraby_hexapod.urdf")?;
    /// let robot = Hexapod::<f64>::from_urdf_str(&text)?;
    /// // ROS axes: Kraby's legs on its x axis point forward and back.
    /// hexapose::approx::assert_relative_eq!(robot.legs()[0].spec().mount_yaw, 90f64.to_radians(), epsilon = 1e-5);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_urdf_str(text: &str) -> Result<Self, UrdfError> {
        Self::from_urdf_str_with(text, &UrdfOptions::ros()).map(|r| r.robot)
    }

    /// A robot from URDF text read with `options`, with the URDF names of its legs.
    ///
    /// # Errors
    /// Those of [`Robot::from_urdf_str`].
    ///
    /// # Example
    /// ```
    /// use hexapose::robot::urdf::{BodyOrigin, UrdfAxes, UrdfOptions};
    /// use hexapose::Hexapod;
    /// let text = std::fs::read_to_string("robots/kraby_hexapod.urdf")?;
    /// let options = UrdfOptions {
    ///     axes: UrdfAxes::XRightYForward,
    ///     origin: BodyOrigin::BaseInertial,
    ///     ..UrdfOptions::ros()
    /// };
    /// let kraby = Hexapod::<f64>::from_urdf_str_with(&text, &options)?;
    /// // Leg 1, front-left, is the URDF's fourth leg.
    /// assert_eq!(kraby.legs[0].joints[0], "servomotor_9");
    /// println!("{kraby}");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_urdf_str_with(
        text: &str,
        options: &UrdfOptions<'_>,
    ) -> Result<UrdfRobot<T, N>, UrdfError> {
        let urdf = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Parse(e.to_string()))?;
        let (legs, problems) = find_legs(&urdf, options);
        if !problems.is_empty() {
            return Err(UrdfError::Refused(problems));
        }
        if legs.len() != N {
            let found: Vec<String> = legs.iter().map(|l| l.names.joints.join("-")).collect();
            return Err(UrdfError::Refused(std::vec![format!(
                "found {} legs of three revolute joints ({}), but the robot has {N}",
                legs.len(),
                if found.is_empty() {
                    "none".to_string()
                } else {
                    found.join(", ")
                }
            )]));
        }
        let names: Vec<UrdfLeg> = legs.iter().map(|l| l.names.clone()).collect();
        let specs: Vec<LegSpec<T>> = legs.iter().map(|l| l.spec::<T>()).collect();
        let specs: [LegSpec<T>; N] = match specs.try_into() {
            Ok(s) => s,
            Err(_) => return Err(UrdfError::Refused(std::vec!["leg count".into()])),
        };
        let report = RobotSpec::new(specs).validate_all();
        if !report.is_empty() {
            let problems = report
                .problems()
                .map(|p| {
                    let leg = &names[p.leg_index()];
                    let field = p.path().field;
                    let which = Joint::ALL
                        .into_iter()
                        .find(|j| field.contains(j.name()))
                        .filter(|_| field.starts_with("limits") || field.starts_with("zeros"));
                    let what = match which {
                        Some(j) => format!("joint `{}`", leg.joints[j.index()]),
                        None => format!("the leg of joints `{}`", leg.joints.join("`, `")),
                    };
                    format!("{what} (leg {}): {p}", p.leg_number())
                })
                .collect();
            return Err(UrdfError::Refused(problems));
        }
        let robot = Robot::new(specs).map_err(|e| UrdfError::Refused(std::vec![e.to_string()]))?;
        let legs: [UrdfLeg; N] = match names.try_into() {
            Ok(n) => n,
            Err(_) => return Err(UrdfError::Refused(std::vec!["leg count".into()])),
        };
        Ok(UrdfRobot { robot, legs })
    }
}

/// A leg found in the tree, in the body frame, in f64.
struct FoundLeg {
    names: UrdfLeg,
    mount: Vector3<f64>,
    yaw: f64,
    side: Side,
    links: [f64; 3],
    zeros: [(f64, f64); 3],
    limits: [(f64, f64, f64); 3],
}

impl FoundLeg {
    fn spec<T: Real>(&self) -> LegSpec<T> {
        let lim = |k: usize| JointLimits {
            min: c(self.limits[k].0),
            max: c(self.limits[k].1),
            max_rate: c(self.limits[k].2),
            max_acceleration: None,
        };
        let zero = |k: usize| JointZero {
            offset: c(self.zeros[k].0),
            direction: c(self.zeros[k].1),
        };
        LegSpec {
            mount: [c(self.mount.x), c(self.mount.y), c(self.mount.z)],
            mount_yaw: c(self.yaw),
            side: self.side,
            links: LinkLengths {
                coxa: c(self.links[0]),
                femur: c(self.links[1]),
                tibia: c(self.links[2]),
            },
            limits: LegLimits {
                coxa: lim(0),
                femur: lim(1),
                tibia: lim(2),
            },
            zeros: LegZeros {
                coxa: zero(0),
                femur: zero(1),
                tibia: zero(2),
            },
        }
    }
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

/// One revolute joint on a chain: the URDF joint and its frame in the body frame at the
/// URDF's zero pose.
struct Actuated<'a> {
    joint: &'a urdf_rs::Joint,
    frame: Isometry3<f64>,
}

/// A walk down from the base link.
struct Walk<'a> {
    children: BTreeMap<&'a str, Vec<&'a urdf_rs::Joint>>,
    options: &'a UrdfOptions<'a>,
    chains: Vec<(Vec<Actuated<'a>>, &'a str, Isometry3<f64>)>,
    problems: Vec<String>,
}

impl<'a> Walk<'a> {
    /// Walks below `link` (at `frame` in the body frame), having passed the revolute joints
    /// `path`, recording each complete chain and each problem met.
    fn down(&mut self, link: &'a str, frame: Isometry3<f64>, path: &mut Vec<Actuated<'a>>) {
        let is_foot = path.len() == 3 && self.options.foot_links.contains(&link);
        if is_foot {
            self.chains.push((copy_path(path), link, frame));
            return;
        }
        let kids = self.children.get(link).cloned().unwrap_or_default();
        if kids.is_empty() {
            if path.len() == 3 && self.options.foot_links.is_empty() {
                self.chains.push((copy_path(path), link, frame));
            }
            return;
        }
        if path.len() == 3 && self.options.foot_links.is_empty() && kids.len() > 1 {
            let names: Vec<&str> = kids.iter().map(|j| j.child.link.as_str()).collect();
            self.problems.push(format!(
                "link `{link}` below joint `{}` has several children ({}): name the foot in \
                 `foot_links`",
                path[2].joint.name,
                names.join(", ")
            ));
            return;
        }
        for j in kids {
            let at = frame * pose(&j.origin);
            match j.joint_type {
                urdf_rs::JointType::Fixed => self.down(&j.child.link, at, path),
                urdf_rs::JointType::Revolute => {
                    if path.len() == 3 {
                        self.problems.push(format!(
                            "joint `{}` is a fourth revolute joint on the chain `{}`, `{}`, \
                             `{}`: a leg has three",
                            j.name, path[0].joint.name, path[1].joint.name, path[2].joint.name
                        ));
                        continue;
                    }
                    path.push(Actuated {
                        joint: j,
                        frame: at,
                    });
                    self.down(&j.child.link, at, path);
                    path.pop();
                }
                urdf_rs::JointType::Continuous => self.problems.push(format!(
                    "joint `{}` is continuous: a leg joint needs limits (make it revolute with \
                     lower and upper)",
                    j.name
                )),
                ref other => self.problems.push(format!(
                    "joint `{}` is {other:?}: a leg has only revolute and fixed joints",
                    j.name
                )),
            }
        }
    }
}

fn copy_path<'a>(path: &[Actuated<'a>]) -> Vec<Actuated<'a>> {
    path.iter()
        .map(|a| Actuated {
            joint: a.joint,
            frame: a.frame,
        })
        .collect()
}

/// Every leg of the tree in the body frame, sorted into the crate's order, and every problem.
fn find_legs(urdf: &urdf_rs::Robot, options: &UrdfOptions<'_>) -> (Vec<FoundLeg>, Vec<String>) {
    let mut problems = Vec::new();
    let links: BTreeMap<&str, &urdf_rs::Link> =
        urdf.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let mut children: BTreeMap<&str, Vec<&urdf_rs::Joint>> = BTreeMap::new();
    let mut is_child: BTreeMap<&str, ()> = BTreeMap::new();
    for j in &urdf.joints {
        for (role, l) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !links.contains_key(l.as_str()) {
                problems.push(format!(
                    "joint `{}` names the {role} link `{l}`, which the URDF does not have",
                    j.name
                ));
            }
        }
        children.entry(j.parent.link.as_str()).or_default().push(j);
        is_child.insert(j.child.link.as_str(), ());
    }
    let base = match options.base_link {
        Some(b) if links.contains_key(b) => b,
        Some(b) => {
            problems.push(format!("the base link `{b}` is not in the URDF"));
            return (Vec::new(), problems);
        }
        None => {
            let roots: Vec<&str> = urdf
                .links
                .iter()
                .map(|l| l.name.as_str())
                .filter(|l| !is_child.contains_key(l))
                .collect();
            match roots.as_slice() {
                [one] => *one,
                _ => {
                    problems.push(format!(
                        "the URDF has {} root links ({}): name the base link in `base_link`",
                        roots.len(),
                        roots.join(", ")
                    ));
                    return (Vec::new(), problems);
                }
            }
        }
    };
    for f in options.foot_links {
        if !links.contains_key(f) {
            problems.push(format!("the foot link `{f}` is not in the URDF"));
        }
    }
    // The base frame to the body frame.
    let origin = match options.origin {
        BodyOrigin::BaseLink => Vector3::zeros(),
        BodyOrigin::BaseInertial => {
            let o = &links[base].inertial.origin.xyz;
            Vector3::new(o[0], o[1], o[2])
        }
    };
    let turn = match options.axes {
        UrdfAxes::RosXForward => {
            UnitQuaternion::from_euler_angles(0.0, 0.0, core::f64::consts::FRAC_PI_2)
        }
        UrdfAxes::XRightYForward => UnitQuaternion::identity(),
    };
    let to_body = Isometry3::from_parts(Translation3::identity(), turn)
        * Isometry3::from_parts(Translation3::from(-origin), UnitQuaternion::identity());
    let mut walk = Walk {
        children,
        options,
        chains: Vec::new(),
        problems,
    };
    walk.down(base, to_body, &mut Vec::new());
    let mut problems = walk.problems;
    let mut legs = Vec::new();
    for (path, foot, frame) in &walk.chains {
        match derive_leg(path, foot, frame) {
            Ok(l) => legs.push(l),
            Err(mut p) => problems.append(&mut p),
        }
    }
    legs.sort_by(|a, b| {
        let row = |l: &FoundLeg| (-l.mount.y / ROW_TOLERANCE).round();
        row(a)
            .partial_cmp(&row(b))
            .unwrap_or(core::cmp::Ordering::Equal)
            .then(
                a.mount
                    .x
                    .partial_cmp(&b.mount.x)
                    .unwrap_or(core::cmp::Ordering::Equal),
            )
    });
    (legs, problems)
}

/// The angle of `v` in the leg plane spanned by `u` (horizontal) and z.
fn plane_angle(v: &Vector3<f64>, u: &Vector3<f64>) -> f64 {
    v.z.atan2(v.dot(u))
}

fn wrap(a: f64) -> f64 {
    let t = core::f64::consts::TAU;
    let w = a - t * (a / t).round();
    if w <= -core::f64::consts::PI {
        w + t
    } else {
        w
    }
}

/// One leg from its chain: checks the pattern and derives the description.
fn derive_leg(
    path: &[Actuated<'_>],
    foot: &str,
    foot_frame: &Isometry3<f64>,
) -> Result<FoundLeg, Vec<String>> {
    let names = UrdfLeg {
        joints: [0, 1, 2].map(|k| path[k].joint.name.clone()),
        foot: foot.to_string(),
    };
    let mut problems = Vec::new();
    let axis = |k: usize| {
        let a = &path[k].joint.axis.xyz;
        let v = Vector3::new(a[0], a[1], a[2]);
        let n = v.norm();
        if n > 0.0 && n.is_finite() {
            Some(path[k].frame.rotation * (v / n))
        } else {
            None
        }
    };
    let (a1, a2, a3) = match (axis(0), axis(1), axis(2)) {
        (Some(a), Some(b), Some(c)) => (a, b, c),
        _ => {
            return Err(std::vec![format!(
                "the leg of joints `{}` has a joint axis of zero length",
                names.joints.join("`, `")
            )])
        }
    };
    let z = Vector3::z();
    let role = ["coxa", "femur", "tibia"];
    if a1.cross(&z).norm() > AXIS_TOLERANCE {
        problems.push(format!(
            "joint `{}` ({} of a leg): its axis {:.4?} is not vertical, as a coxa's yaw axis must \
             be (within {AXIS_TOLERANCE:e})",
            names.joints[0],
            role[0],
            a1.as_slice()
        ));
    }
    if a2.dot(&z).abs() > AXIS_TOLERANCE {
        problems.push(format!(
            "joint `{}` ({} of a leg): its axis {:.4?} is not horizontal, as a femur's pitch axis \
             must be (within {AXIS_TOLERANCE:e})",
            names.joints[1],
            role[1],
            a2.as_slice()
        ));
    }
    if a3.cross(&a2).norm() > AXIS_TOLERANCE {
        problems.push(format!(
            "joint `{}` ({} of a leg): its axis {:.4?} is not parallel to the femur joint `{}`'s \
             axis {:.4?}, as a tibia's pitch axis must be (within {AXIS_TOLERANCE:e})",
            names.joints[2],
            role[2],
            a3.as_slice(),
            names.joints[1],
            a2.as_slice()
        ));
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let p1 = path[0].frame.translation.vector;
    let p2 = path[1].frame.translation.vector;
    let p3 = path[2].frame.translation.vector;
    let pf = foot_frame.translation.vector;
    // The leg plane: through the coxa axis, at right angles to the pitch axes.
    let off = (pf - p1).dot(&a2);
    if off.abs() > PLANE_TOLERANCE {
        problems.push(format!(
            "link `{foot}` (the foot below joint `{}`) is {off:.6} m off the femur-tibia plane \
             through the coxa joint `{}`'s axis (allowed {PLANE_TOLERANCE:e} m)",
            names.joints[2], names.joints[0]
        ));
        return Err(problems);
    }
    let h2 = p2 - a2 * (p2 - p1).dot(&a2);
    let h3 = p3 - a2 * (p3 - p1).dot(&a2);
    let mut u = a2.cross(&z);
    u /= u.norm();
    let hip = h2 - p1;
    let reach = hip - z * hip.dot(&z);
    let toward = if reach.norm() > 1e-9 {
        reach
    } else {
        let f = pf - p1;
        f - z * f.dot(&z)
    };
    if toward.dot(&u) < 0.0 {
        u = -u;
    }
    let n = u.cross(&z);
    let mount = p1 + a1 * ((h2.z - p1.z) / a1.z);
    let femur = h3 - h2;
    let tibia = pf - h3;
    let tibia = tibia - a2 * tibia.dot(&a2);
    let e2 = plane_angle(&femur, &u);
    let e3 = wrap(plane_angle(&tibia, &u) - e2);
    let yaw = u.y.atan2(u.x);
    let side = if yaw.cos() < 0.0 || (yaw.cos() == 0.0 && mount.x < 0.0) {
        Side::Left
    } else {
        Side::Right
    };
    let sign = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
    let s1 = sign(a1.dot(&z));
    let s2 = sign(a2.dot(&n));
    let s3 = sign(a3.dot(&n));
    let sigma: f64 = side.sign();
    let limit = |k: usize| {
        let l = &path[k].joint.limit;
        (l.lower, l.upper, l.velocity)
    };
    Ok(FoundLeg {
        names,
        mount,
        yaw,
        side,
        links: [reach.dot(&u).max(0.0), femur.norm(), tibia.norm()],
        zeros: [(0.0, sigma * s1), (-s2 * e2, s2), (-s3 * e3, s3)],
        limits: [limit(0), limit(1), limit(2)],
    })
}
