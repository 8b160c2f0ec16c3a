//! Support plane, support polygon and the centre-of-pressure stability margin ([model: stability margin](crate::model#stability-margin)). This
//! replaces the paper's Eq. 11, which multiplies a mass by an angular acceleration.
//!
//! The gravito-inertial force on the body is `F = m·(g − a)`. On a support plane with unit normal
//! `n` through `o`, with the CoM `c` at height `h = n·(c − o)`, the pressure centre is
//!
//! ```text
//! p = c − (h·F + n × Ḣ) / (n·F),      Ḣ = I_w·ω̇ + ω × I_w·ω,   I_w = R·I_B·Rᵀ
//! ```
//!
//! and the margin is the signed distance from `p` to the nearest edge of the support polygon
//! (the support feet projected on the plane), positive inside.

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::error::{f64_of, Error};
use crate::scalar::{all_finite, c, is_finite, Real};

/// A plane: a unit normal pointing up (against gravity) and a point on it.
///
/// With the `serde` feature it deserialises through [`Plane::new`]: a non-finite value, a zero
/// or horizontal normal is refused, and a normal that is not of unit length or points down is
/// normalised and flipped as `new` does (one that already is unit length and up, to rounding,
/// is kept bit for bit, so a serialised plane loads back equal).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "PlaneParams<T>",
        into = "PlaneParams<T>",
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct Plane<T: Real> {
    /// Unit normal, pointing away from the ground (z ≥ 0 in W).
    pub normal: Vector3<T>,
    /// A point on the plane (m).
    pub point: Vector3<T>,
}

/// The serialised form of a [`Plane`], rebuilt through [`Plane::new`].
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    bound(
        serialize = "T: Real + serde::Serialize",
        deserialize = "T: Real + serde::Deserialize<'de>"
    )
)]
struct PlaneParams<T: Real> {
    normal: Vector3<T>,
    point: Vector3<T>,
}

#[cfg(feature = "serde")]
impl<T: Real> From<Plane<T>> for PlaneParams<T> {
    fn from(p: Plane<T>) -> Self {
        PlaneParams {
            normal: p.normal,
            point: p.point,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real> TryFrom<PlaneParams<T>> for Plane<T> {
    type Error = Error;
    fn try_from(p: PlaneParams<T>) -> Result<Self, Error> {
        let checked = Plane::new(p.normal, p.point)?;
        // Normalising a unit normal again can move its last bits: keep the given one then.
        if (checked.normal - p.normal).amax() <= rounding::<T>() {
            Ok(Plane {
                normal: p.normal,
                point: p.point,
            })
        } else {
            Ok(checked)
        }
    }
}

/// What a deserialised unit vector may differ by from the one the constructor computes: 64 ε.
#[cfg(feature = "serde")]
fn rounding<T: Real>() -> T {
    T::default_epsilon() * c::<T>(64.0)
}

impl<T: Real> Plane<T> {
    /// A plane from a normal (normalised here, and flipped to point up) and a point.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite input, [`Error::Degenerate`] for a zero or horizontal
    /// normal (a vertical plane cannot carry a robot).
    ///
    /// # Example
    /// ```
    /// use hexapose::nalgebra::Vector3;
    /// let ground = hexapose::Plane::new(Vector3::new(0.0, 0.0, -2.0), Vector3::new(0.0, 0.0, -0.1))?;
    /// assert_eq!(ground.normal, Vector3::z());
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(normal: Vector3<T>, point: Vector3<T>) -> Result<Self, Error> {
        if !all_finite(&normal) || !all_finite(&point) {
            return Err(Error::NonFinite {
                what: "plane",
                leg: None,
            });
        }
        let len = normal.norm();
        if len <= T::default_epsilon() {
            return Err(Error::Degenerate {
                what: "plane normal has zero length",
            });
        }
        let mut n = normal / len;
        if n.z < T::zero() {
            n = -n;
        }
        if n.z <= c(1e-6) {
            return Err(Error::Degenerate {
                what: "support plane is vertical",
            });
        }
        Ok(Plane { normal: n, point })
    }

    /// `Ok` for a finite plane with a unit normal, as [`Plane::new`] builds one. The fields are
    /// public, so a plane built by hand is checked where it is used.
    pub(crate) fn check(&self) -> Result<(), Error> {
        if !all_finite(&self.normal) || !all_finite(&self.point) {
            return Err(Error::NonFinite {
                what: "support plane",
                leg: None,
            });
        }
        let len = self.normal.norm();
        if (len - T::one()).abs() > c(1e-6) {
            return Err(Error::InvalidParameter {
                name: "support plane normal",
                reason: "must be a unit vector (the value is its length): build the plane with \
                         Plane::new, which normalises the normal",
                value: f64_of(len),
            });
        }
        Ok(())
    }

    /// The horizontal plane at height `z` (m). A NaN or infinite `z` gives a plane that the
    /// polygon, the margin and the centre of pressure refuse.
    pub fn horizontal(z: T) -> Self {
        Plane {
            normal: Vector3::z(),
            point: Vector3::new(T::zero(), T::zero(), z),
        }
    }

    /// The plane through the given points: exact for three, least squares for more (the normal
    /// is the direction of least spread of the points about their centroid).
    ///
    /// # Errors
    /// [`Error::TooFewSupportLegs`] for fewer than three points, [`Error::Degenerate`] when they
    /// are (nearly) collinear or span a vertical plane, [`Error::NonFinite`] for NaN input.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// let pts = [Vector3::new(0.0, 0.0, -0.1), Vector3::new(1.0, 0.0, -0.1), Vector3::new(0.0, 1.0, -0.1)];
    /// let p = hexapose::Plane::through_points(&pts)?;
    /// assert_relative_eq!(p.normal, Vector3::z(), epsilon = 1e-12);
    /// assert_relative_eq!(p.height_of(&Vector3::zeros()), 0.1, epsilon = 1e-12);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn through_points(points: &[Vector3<T>]) -> Result<Self, Error> {
        if points.len() < 3 {
            return Err(Error::TooFewSupportLegs {
                count: points.len(),
                required: 3,
                blocked: crate::error::BlockedLegs::NONE,
            });
        }
        if !points.iter().all(all_finite) {
            return Err(Error::NonFinite {
                what: "support foot",
                leg: None,
            });
        }
        let count: T = c(points.len() as f64);
        let centroid = points.iter().fold(Vector3::zeros(), |a, p| a + p) / count;
        let scale = points
            .iter()
            .map(|p| (p - centroid).norm())
            .fold(T::zero(), |a, b| a.max(b));
        if scale <= T::default_epsilon() {
            return Err(Error::Degenerate {
                what: "support feet coincide",
            });
        }
        let normal = if points.len() == 3 {
            (points[1] - points[0]).cross(&(points[2] - points[0]))
        } else {
            let mut cov = Matrix3::zeros();
            for p in points {
                let d = (p - centroid) / scale;
                cov += d * d.transpose();
            }
            let eig = cov.symmetric_eigen();
            let mut k = 0;
            for i in 1..3 {
                if eig.eigenvalues[i] < eig.eigenvalues[k] {
                    k = i;
                }
            }
            // Collinear points have two vanishing eigenvalues.
            let mut sorted = [eig.eigenvalues[0], eig.eigenvalues[1], eig.eigenvalues[2]];
            sorted.sort_unstable_by(|a, b| a.partial_cmp(b).unwrap_or(core::cmp::Ordering::Equal));
            if sorted[1] <= c::<T>(1e-12) * sorted[2] {
                return Err(Error::Degenerate {
                    what: "support feet are collinear",
                });
            }
            eig.eigenvectors.column(k).into_owned()
        };
        if normal.norm() <= c::<T>(1e-9) * scale * scale {
            return Err(Error::Degenerate {
                what: "support feet are collinear",
            });
        }
        Plane::new(normal, centroid)
    }

    /// The signed height of `x` above the plane (m).
    pub fn height_of(&self, x: &Vector3<T>) -> T {
        self.normal.dot(&(x - self.point))
    }

    /// `x` projected onto the plane along its normal.
    pub fn project(&self, x: &Vector3<T>) -> Vector3<T> {
        x - self.normal * self.height_of(x)
    }

    /// `x` projected onto the plane along the world vertical.
    pub fn project_vertically(&self, x: &Vector3<T>) -> Vector3<T> {
        x - Vector3::z() * (self.height_of(x) / self.normal.z)
    }

    /// Two unit vectors spanning the plane, `(u, v)` with `u × v = n`.
    fn basis(&self) -> (Vector3<T>, Vector3<T>) {
        let n = self.normal;
        // n.z > 0 always, so x̂ is never parallel to n unless the plane is vertical.
        let u = (Vector3::x() - n * n.x).normalize();
        (u, n.cross(&u))
    }
}

/// The mass properties the stability margin needs. The legs are neglected, as in the paper.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MassProperties<T: Real> {
    /// Body plus load mass (kg).
    pub mass: T,
    /// The inertia tensor about the CoM in the body frame (kg·m²).
    pub inertia: Matrix3<T>,
    /// The CoM's offset from the body origin (the rotation centre), in the body frame (m). A load
    /// placed off-centre moves it.
    pub com_offset: Vector3<T>,
}

impl<T: Real> MassProperties<T> {
    /// A uniform solid box of the given mass and size (x, y, z extents in m), with the CoM at
    /// the body origin.
    ///
    /// # Example
    /// ```
    /// let m = hexapose::MassProperties::<f64>::uniform_box(1.2, [0.1, 0.2, 0.05]);
    /// hexapose::approx::assert_relative_eq!(m.inertia[(2, 2)], 1.2 / 12.0 * (0.01 + 0.04));
    /// ```
    pub fn uniform_box(mass: T, size: [T; 3]) -> Self {
        let k = mass / c(12.0);
        let [x, y, z] = size;
        MassProperties {
            mass,
            inertia: Matrix3::from_diagonal(&Vector3::new(
                k * (y * y + z * z),
                k * (x * x + z * z),
                k * (x * x + y * y),
            )),
            com_offset: Vector3::zeros(),
        }
    }

    /// The default for the paper's prototype, which gives no mass or inertia: 2 kg spread as a
    /// uniform box of 12 × 26 × 6 cm, the size of its body. The inertial shift of the pressure
    /// centre is `Ḣ/(m·g)`, so it depends on the radius of gyration, not on the mass.
    pub fn paper_default() -> Self {
        Self::uniform_box(c(2.0), [c(0.12), c(0.26), c(0.06)])
    }

    /// Checks that the values are those of a real body, each refusal an
    /// [`Error::InvalidParameter`] naming the field (`mass`, `inertia`, `CoM offset`):
    ///
    /// - every value is finite and the mass positive (kg);
    /// - the inertia is symmetric (within 1e-9 of its largest entry) with a non-negative
    ///   diagonal, positive semi-definite, and its principal moments meet the triangle
    ///   inequality I1 + I2 ≥ I3 that every mass distribution meets (a flat plate is its
    ///   equality), each within rounding of its largest principal moment;
    /// - the radius of gyration `sqrt(I_max / m)` is at most [`MAX_LENGTH`](crate::robot::MAX_LENGTH)
    ///   (5 m): beyond it the inertia is too large for the mass, as it is when the tensor is in
    ///   g·cm² or kg·mm² rather than kg·m²;
    /// - each CoM offset coordinate is within 5 m of the body origin.
    ///
    /// The principal moments come from nalgebra's `SymmetricEigen` on the 3 × 3 matrix, which
    /// does not allocate.
    ///
    /// # Example
    /// ```
    /// use hexapose::nalgebra::Matrix3;
    /// let mut m = hexapose::MassProperties::<f64>::paper_default();
    /// assert!(m.validate().is_ok());
    /// // Positive diagonal, but a principal moment of −1 kg·m².
    /// m.inertia = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    /// assert!(m.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |name: &'static str, reason: &'static str, value: T| Error::InvalidParameter {
            name,
            reason,
            value: crate::error::f64_of(value),
        };
        if !is_finite(self.mass) || self.mass <= T::zero() {
            return Err(bad("mass", "mass must be positive and finite", self.mass));
        }
        if !self.inertia.iter().all(|x| x.is_finite()) || !all_finite(&self.com_offset) {
            return Err(bad(
                "mass properties",
                "inertia and CoM offset must be finite",
                T::zero(),
            ));
        }
        let asym = (self.inertia - self.inertia.transpose()).amax();
        if asym > c::<T>(1e-9) * (T::one() + self.inertia.amax()) {
            return Err(bad("inertia", "inertia must be symmetric", asym));
        }
        for i in 0..3 {
            if self.inertia[(i, i)] < T::zero() {
                return Err(bad(
                    "inertia",
                    "inertia diagonal must not be negative",
                    self.inertia[(i, i)],
                ));
            }
        }
        let [small, middle, large] = principal_moments(&self.inertia).ok_or(bad(
            "inertia",
            "has no principal moments that could be found (kg·m²): give a symmetric tensor \
             about the CoM",
            self.inertia.amax(),
        ))?;
        // Rounding of the eigenvalues, relative to the largest: 1e-9, or 64 ulps in f32.
        let tol = c::<T>(1e-9).max(T::default_epsilon() * c(64.0)) * large.abs();
        if small < -tol {
            return Err(bad(
                "inertia",
                "is not positive semi-definite: a principal moment (the value, kg·m²) is \
                 negative, which no body has; give the tensor about the CoM in kg·m²",
                small,
            ));
        }
        if small + middle < large - tol {
            return Err(bad(
                "inertia",
                "breaks the triangle inequality of principal moments, I1 + I2 ≥ I3 (the value \
                 is I1 + I2 − I3, kg·m²), which every body meets: check the tensor's entries \
                 and its axes",
                small + middle - large,
            ));
        }
        let max_length = c::<T>(crate::robot::MAX_LENGTH);
        if large > max_length * max_length * self.mass {
            return Err(bad(
                "inertia",
                "is too large for the mass: its radius of gyration sqrt(I_max / m) (the value, \
                 m) is beyond 5 m, more than any legged robot's size; give the mass in kg and \
                 the inertia in kg·m² (not g·cm² or kg·mm²)",
                (large / self.mass).sqrt(),
            ));
        }
        for x in self.com_offset.iter() {
            if x.abs() > max_length {
                return Err(bad(
                    "CoM offset",
                    "is farther than 5 m from the body origin (m), which no robot's CoM is: is \
                     it in millimetres? lengths are in metres",
                    *x,
                ));
            }
        }
        Ok(())
    }
}

/// The principal moments of a symmetric 3 × 3 inertia, smallest first, without allocating;
/// `None` if the iteration does not converge (not expected for a finite symmetric matrix).
fn principal_moments<T: Real>(inertia: &Matrix3<T>) -> Option<[T; 3]> {
    let eigen = nalgebra::SymmetricEigen::try_new(*inertia, T::default_epsilon(), 1000)?;
    let mut m = [
        eigen.eigenvalues[0],
        eigen.eigenvalues[1],
        eigen.eigenvalues[2],
    ];
    // Three values: sort by hand (`sort_by` on floats needs a total order).
    for i in 0..2 {
        for j in 0..2 - i {
            if m[j] > m[j + 1] {
                m.swap(j, j + 1);
            }
        }
    }
    Some(m)
}

/// The body's motion at one instant, as the stability margin needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion<T: Real> {
    /// The rotation body → world.
    pub rotation: Matrix3<T>,
    /// The body origin in W (m).
    pub position: Vector3<T>,
    /// The world angular velocity (rad/s).
    pub omega: Vector3<T>,
    /// The world angular acceleration (rad/s²).
    pub omega_dot: Vector3<T>,
    /// The body origin's acceleration in W (m/s²).
    pub acceleration: Vector3<T>,
}

impl<T: Real> BodyMotion<T> {
    /// A body at rest at a rotation.
    pub fn at_rest(rotation: Matrix3<T>) -> Self {
        BodyMotion {
            rotation,
            position: Vector3::zeros(),
            omega: Vector3::zeros(),
            omega_dot: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        }
    }
}

/// The pressure centre on `plane` for a body with `mass` in `motion`, under gravity `g` (m/s²,
/// the magnitude; gravity points along −z of W). Returns the point on the plane.
///
/// # Errors
/// [`Error::Degenerate`] when the gravito-inertial force is parallel to the plane or zero;
/// [`Error::NonFinite`] for a NaN or infinite plane, motion or gravity, and
/// [`Error::InvalidParameter`] for a plane whose normal is not a unit vector (build it
/// with [`Plane::new`]).
///
/// # Example
/// ```
/// use hexapose::approx::assert_relative_eq;
/// use hexapose::{MassProperties, Plane};
/// use hexapose::stability::{pressure_centre, BodyMotion};
/// use hexapose::nalgebra::{Matrix3, Vector3};
/// let mass = MassProperties::<f64>::paper_default();
/// let ground = Plane::horizontal(-0.1);
/// let p = pressure_centre(&ground, &mass, &BodyMotion::at_rest(Matrix3::identity()), 9.81)?;
/// assert_relative_eq!(p, Vector3::new(0.0, 0.0, -0.1), epsilon = 1e-15);
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn pressure_centre<T: Real>(
    plane: &Plane<T>,
    mass: &MassProperties<T>,
    motion: &BodyMotion<T>,
    g: T,
) -> Result<Vector3<T>, Error> {
    pressure_parts(plane, mass, motion, g).map(|parts| parts.point)
}

/// The terms of the pressure-centre formula at one instant: `p = com − N/D` with
/// `N = f·h + n × ḣ` and `D = n·f`. The margin proof bounds how far each can move.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PressureParts<T: Real> {
    /// The centre of mass in W (m).
    pub(crate) com: Vector3<T>,
    /// The gravito-inertial force `f = m·(g − a)` (N).
    pub(crate) force: Vector3<T>,
    /// The CoM's height `h` above the plane (m).
    pub(crate) height: T,
    /// `N = f·h + n × ḣ` (N·m).
    pub(crate) numerator: Vector3<T>,
    /// `D = n·f` (N).
    pub(crate) normal_force: T,
    /// The pressure centre `p` (m).
    pub(crate) point: Vector3<T>,
}

/// [`pressure_centre`] with its terms, for the margin proof; the same checks and errors.
pub(crate) fn pressure_parts<T: Real>(
    plane: &Plane<T>,
    mass: &MassProperties<T>,
    motion: &BodyMotion<T>,
    g: T,
) -> Result<PressureParts<T>, Error> {
    plane.check()?;
    let finite = motion.rotation.iter().all(|x| x.is_finite())
        && all_finite(&motion.position)
        && all_finite(&motion.omega)
        && all_finite(&motion.omega_dot)
        && all_finite(&motion.acceleration)
        && g.is_finite();
    if !finite {
        return Err(Error::NonFinite {
            what: "body motion or gravity",
            leg: None,
        });
    }
    let r = motion.rotation;
    let b = r * mass.com_offset;
    let com = motion.position + b;
    // CoM acceleration: body origin acceleration plus the rotation of the offset.
    let a = motion.acceleration
        + motion.omega_dot.cross(&b)
        + motion.omega.cross(&motion.omega.cross(&b));
    let f = (Vector3::new(T::zero(), T::zero(), -g) - a) * mass.mass;
    let iw = r * mass.inertia * r.transpose();
    let h_dot = iw * motion.omega_dot + motion.omega.cross(&(iw * motion.omega));
    let nf = plane.normal.dot(&f);
    if nf.abs() <= T::default_epsilon() * (T::one() + f.norm()) {
        return Err(Error::Degenerate {
            what: "gravito-inertial force is parallel to the support plane",
        });
    }
    let h = plane.height_of(&com);
    let numerator = f * h + plane.normal.cross(&h_dot);
    let p = com - numerator / nf;
    // Finite inputs can still overflow (a huge spin): never a NaN inside an Ok.
    if !all_finite(&p) {
        return Err(Error::NonFinite {
            what: "centre of pressure",
            leg: None,
        });
    }
    Ok(PressureParts {
        com,
        force: f,
        height: h,
        numerator,
        normal_force: nf,
        point: p,
    })
}

/// The signed distance (m) from `point` (on or near `plane`) to the boundary of the convex hull
/// of `feet` projected on the plane: positive inside, negative outside. Only feet with
/// `used[i]` count.
///
/// # Errors
/// [`Error::TooFewSupportLegs`] for fewer than three used feet; [`Error::Degenerate`] when their
/// projections are collinear; [`Error::NonFinite`] for a NaN or infinite point (it has no
/// margin: it used to come out as the largest one, "maximally stable"); those of
/// [`SupportPolygon::new`] for the plane.
///
/// # Example
/// ```
/// use hexapose::approx::assert_relative_eq;
/// use hexapose::Plane;
/// use hexapose::stability::support_margin;
/// use hexapose::nalgebra::Vector3;
/// let feet = [Vector3::new(-1.0, -1.0, 0.0), Vector3::new(1.0, -1.0, 0.0), Vector3::new(0.0, 1.0, 0.0)];
/// let m = support_margin(&Plane::horizontal(0.0), &feet, &[true; 3], &Vector3::new(0.0, -0.5, 0.0))?;
/// assert_relative_eq!(m, 0.5, epsilon = 1e-12);
/// # Ok::<(), hexapose::Error>(())
/// ```
pub fn support_margin<T: Real, const N: usize>(
    plane: &Plane<T>,
    feet: &[Vector3<T>; N],
    used: &[bool; N],
    point: &Vector3<T>,
) -> Result<T, Error> {
    if !all_finite(point) {
        return Err(Error::NonFinite {
            what: "point",
            leg: None,
        });
    }
    Ok(SupportPolygon::new(plane, feet, used)?.margin(point))
}

/// The support polygon: the convex hull of the support feet projected on the support plane,
/// built once so that each margin evaluation is a few multiplications per edge.
///
/// With the `serde` feature it deserialises only what [`SupportPolygon::new`] could have built:
/// a valid [`Plane`], the plane's own basis `u`, `v`, between 3 and `N` finite vertices that
/// are their own convex hull in counter-clockwise order, and zeros in the unused slots. Anything
/// else is refused, so a loaded polygon's [`margin`](SupportPolygon::margin) never indexes past
/// its vertices or divides by a zero-length edge.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "PolygonParams<T, N>",
        into = "PolygonParams<T, N>",
        bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned"
    )
)]
pub struct SupportPolygon<T: Real, const N: usize> {
    plane: Plane<T>,
    u: Vector3<T>,
    v: Vector3<T>,
    hull: [Vector2<T>; N],
    len: usize,
}

/// The serialised form of a [`SupportPolygon`]: its fields, checked on the way in.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned"
)]
struct PolygonParams<T: Real, const N: usize> {
    plane: Plane<T>,
    u: Vector3<T>,
    v: Vector3<T>,
    #[serde(with = "crate::serde_array")]
    hull: [Vector2<T>; N],
    len: usize,
}

#[cfg(feature = "serde")]
impl<T: Real, const N: usize> From<SupportPolygon<T, N>> for PolygonParams<T, N> {
    fn from(p: SupportPolygon<T, N>) -> Self {
        PolygonParams {
            plane: p.plane,
            u: p.u,
            v: p.v,
            hull: p.hull,
            len: p.len,
        }
    }
}

#[cfg(feature = "serde")]
impl<T: Real, const N: usize> TryFrom<PolygonParams<T, N>> for SupportPolygon<T, N> {
    type Error = Error;
    fn try_from(p: PolygonParams<T, N>) -> Result<Self, Error> {
        let bad = |reason: &'static str, value: f64| Error::InvalidParameter {
            name: "support polygon",
            reason,
            value,
        };
        if p.len < 3 || p.len > N {
            return Err(bad(
                "must have between 3 and N vertices, N the number of legs (its `len`)",
                p.len as f64,
            ));
        }
        let (u, v) = p.plane.basis();
        let off = (p.u - u).amax().max((p.v - v).amax());
        if off > rounding::<T>() || !off.is_finite() {
            return Err(bad(
                "`u` and `v` must be its plane's basis (differ by)",
                crate::error::f64_of(off),
            ));
        }
        let used = &p.hull[..p.len];
        if !used.iter().all(|x| x.iter().all(|c| c.is_finite())) {
            return Err(Error::NonFinite {
                what: "support polygon vertex",
                leg: None,
            });
        }
        if let Some(k) = p.hull[p.len..].iter().position(|x| *x != Vector2::zeros()) {
            return Err(bad(
                "must hold zeros past its `len` vertices (slot)",
                (p.len + k) as f64,
            ));
        }
        // The vertices must be their own hull, in the order the constructor gives: convex,
        // counter-clockwise, from the lowest point, none repeated or collinear.
        let (hull, len) = convex_hull::<T, N>(used);
        if len != p.len || hull != p.hull {
            return Err(Error::Degenerate {
                what: "support polygon vertices are not a convex hull in counter-clockwise \
                       order from the lowest vertex",
            });
        }
        Ok(SupportPolygon {
            plane: p.plane,
            u,
            v,
            hull,
            len,
        })
    }
}

impl<T: Real, const N: usize> SupportPolygon<T, N> {
    /// The polygon of the feet with `used[i]`, projected on `plane`.
    ///
    /// # Errors
    /// [`Error::TooFewSupportLegs`] for fewer than three used feet, [`Error::Degenerate`] when
    /// their projections are collinear, [`Error::NonFinite`] for NaN feet or a NaN or
    /// infinite plane, [`Error::InvalidParameter`] for a plane whose normal is not a unit vector
    /// (build it with [`Plane::new`]).
    ///
    /// # Example
    /// ```
    /// use hexapose::Plane;
    /// use hexapose::stability::SupportPolygon;
    /// use hexapose::nalgebra::Vector3;
    /// let feet = [Vector3::new(-1.0, -1.0, 0.0), Vector3::new(1.0, -1.0, 0.0), Vector3::new(0.0, 1.0, 0.0)];
    /// let poly = SupportPolygon::new(&Plane::horizontal(0.0), &feet, &[true; 3])?;
    /// assert_eq!(poly.vertices().len(), 3);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn new(plane: &Plane<T>, feet: &[Vector3<T>; N], used: &[bool; N]) -> Result<Self, Error> {
        plane.check()?;
        let (u, v) = plane.basis();
        let mut pts = [Vector2::zeros(); N];
        let mut n = 0;
        for (f, &on) in feet.iter().zip(used) {
            if on {
                if !all_finite(f) {
                    return Err(Error::NonFinite {
                        what: "support foot",
                        leg: None,
                    });
                }
                let d = f - plane.point;
                pts[n] = Vector2::new(d.dot(&u), d.dot(&v));
                n += 1;
            }
        }
        if n < 3 {
            return Err(Error::TooFewSupportLegs {
                count: n,
                required: 3,
                blocked: crate::error::BlockedLegs::NONE,
            });
        }
        let (hull, len) = convex_hull::<T, N>(&pts[..n]);
        if len < 3 {
            return Err(Error::Degenerate {
                what: "support feet are collinear",
            });
        }
        Ok(SupportPolygon {
            plane: *plane,
            u,
            v,
            hull,
            len,
        })
    }

    /// The plane the polygon lies in.
    pub fn plane(&self) -> &Plane<T> {
        &self.plane
    }

    /// The hull's vertices in plane coordinates, counter-clockwise.
    pub fn vertices(&self) -> &[Vector2<T>] {
        &self.hull[..self.len]
    }

    /// A world point in the plane's 2-D coordinates (after projecting it on the plane).
    pub fn to_plane(&self, x: &Vector3<T>) -> Vector2<T> {
        let d = x - self.plane.point;
        Vector2::new(d.dot(&self.u), d.dot(&self.v))
    }

    /// The world point of the plane at 2-D plane coordinates `p` (the inverse of
    /// [`to_plane`](Self::to_plane) on the plane).
    pub fn from_plane(&self, p: &Vector2<T>) -> Vector3<T> {
        self.plane.point + self.u * p.x + self.v * p.y
    }

    /// The polygon's deepest point, the centre of its largest inscribed circle, with its margin
    /// (that circle's radius, m): the point of the plane where [`margin`](Self::margin) is
    /// largest. The margin is a concave function of the point (the negated signed distance of a
    /// convex set), so it is found by nested golden-section searches over the polygon's
    /// bounding box, each narrowed to 10⁻¹² of its width: the point is within about
    /// 10⁻¹²·(the polygon's size) of a deepest one. No allocation.
    ///
    /// # Example
    /// ```
    /// use hexapose::approx::assert_relative_eq;
    /// use hexapose::nalgebra::Vector3;
    /// use hexapose::stability::SupportPolygon;
    /// use hexapose::Plane;
    /// // A 3-4-5 right triangle: its incircle has radius (3 + 4 − 5)/2 = 1, centred at (1, 1).
    /// let feet = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(4.0, 0.0, 0.0), Vector3::new(0.0, 3.0, 0.0)];
    /// let poly = SupportPolygon::new(&Plane::horizontal(0.0), &feet, &[true; 3])?;
    /// let (centre, radius) = poly.deepest_point();
    /// assert_relative_eq!(radius, 1.0, epsilon = 1e-9);
    /// assert_relative_eq!(centre, Vector3::new(1.0, 1.0, 0.0), epsilon = 1e-6);
    /// # Ok::<(), hexapose::Error>(())
    /// ```
    pub fn deepest_point(&self) -> (Vector3<T>, T) {
        let verts = self.vertices();
        let (mut lo, mut hi) = (verts[0], verts[0]);
        for p in verts {
            lo = Vector2::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Vector2::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let margin = |x: T, y: T| self.margin(&self.from_plane(&Vector2::new(x, y)));
        let best_y = |x: T| golden_max(|y| margin(x, y), lo.y, hi.y);
        let (x, _) = golden_max(|x| best_y(x).1, lo.x, hi.x);
        let (y, m) = best_y(x);
        (self.from_plane(&Vector2::new(x, y)), m)
    }

    /// The signed distance from `point` (projected on the plane) to the polygon's boundary:
    /// positive inside, negative outside (m); NaN for a NaN or infinite point.
    pub fn margin(&self, point: &Vector3<T>) -> T {
        if !all_finite(point) {
            // No margin: NaN, which every check treats as a failure (never the largest margin).
            return T::zero() / T::zero();
        }
        let p = self.to_plane(point);
        let h = self.len;
        let mut inside = true;
        let mut min_line = T::max_value().unwrap_or(T::one() / T::default_epsilon());
        let mut min_seg = min_line;
        for i in 0..h {
            let a = self.hull[i];
            let b = self.hull[(i + 1) % h];
            let e = b - a;
            let len = e.norm();
            // Counter-clockwise hull: the inside is to the left of every edge.
            let d = (e.x * (p.y - a.y) - e.y * (p.x - a.x)) / len;
            if d < T::zero() {
                inside = false;
            }
            min_line = min_line.min(d);
            let t = ((p - a).dot(&e) / (len * len)).clamp(T::zero(), T::one());
            min_seg = min_seg.min((p - (a + e * t)).norm());
        }
        if inside {
            min_line
        } else {
            -min_seg
        }
    }
}

/// The maximum of a concave (or unimodal) `f` on `[a, b]` by golden-section search, narrowed
/// to 10⁻¹² of the width (58 steps): `(x, f(x))`.
fn golden_max<T: Real>(f: impl Fn(T) -> T, a: T, b: T) -> (T, T) {
    let r: T = c(0.618_033_988_749_894_9);
    let (mut a, mut b) = (a, b);
    let mut x1 = b - (b - a) * r;
    let mut x2 = a + (b - a) * r;
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..58 {
        if f1 < f2 {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + (b - a) * r;
            f2 = f(x2);
        } else {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - (b - a) * r;
            f1 = f(x1);
        }
    }
    if f1 < f2 {
        (x2, f2)
    } else {
        (x1, f1)
    }
}

/// The convex hull (counter-clockwise, no collinear points) of up to `N` points, by gift
/// wrapping. Returns the hull points and their count.
fn convex_hull<T: Real, const N: usize>(pts: &[Vector2<T>]) -> ([Vector2<T>; N], usize) {
    let mut hull = [Vector2::zeros(); N];
    let n = pts.len().min(N);
    if n == 0 {
        return (hull, 0);
    }
    let scale = pts[..n]
        .iter()
        .map(|p| p.amax())
        .fold(T::zero(), |a, b| a.max(b))
        .max(T::default_epsilon());
    let eps = c::<T>(1e-12) * scale * scale;
    // Start from the lowest-leftmost point, which is on the hull.
    let mut start = 0;
    for i in 1..n {
        if pts[i].y < pts[start].y || (pts[i].y == pts[start].y && pts[i].x < pts[start].x) {
            start = i;
        }
    }
    let mut h = 0;
    let mut current = start;
    loop {
        if h == N {
            break;
        }
        hull[h] = pts[current];
        h += 1;
        let mut next = (current + 1) % n;
        for (j, pj) in pts[..n].iter().enumerate() {
            if j == current {
                continue;
            }
            let a = pts[next] - pts[current];
            let b = pj - pts[current];
            let cross = a.x * b.y - a.y * b.x;
            // Take j if it is to the right of current→next, or collinear and farther.
            if cross < -eps || (cross.abs() <= eps && b.norm_squared() > a.norm_squared()) {
                next = j;
            }
        }
        current = next;
        if current == start {
            break;
        }
    }
    (hull, h)
}

#[cfg(test)]
mod tests {
    /// A plane built by hand (its fields are public) with a NaN or infinite field, or with a
    /// normal that is not a unit vector, is refused by the polygon, the margin and
    /// the centre of pressure: `Plane::horizontal(f64::NAN)` gave a polygon of NaN vertices
    /// inside an `Ok`, and a normal of length 2 scaled every margin.
    #[test]
    fn a_plane_with_a_nan_or_a_non_unit_normal_is_refused() {
        let feet = [
            Vector3::new(-1.0, -1.0, 0.0),
            Vector3::new(1.0, -1.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ];
        let mass = MassProperties::paper_default();
        let rest = BodyMotion::at_rest(nalgebra::Matrix3::identity());
        let origin = Vector3::zeros();
        for bad in [f64::NAN, f64::INFINITY] {
            for plane in [
                Plane::horizontal(bad),
                Plane {
                    normal: Vector3::new(0.0, bad, 1.0),
                    point: Vector3::zeros(),
                },
            ] {
                let refused = |r: Result<(), Error>| {
                    assert_eq!(
                        r,
                        Err(Error::NonFinite {
                            what: "support plane",
                            leg: None
                        }),
                        "{plane:?}"
                    )
                };
                refused(SupportPolygon::new(&plane, &feet, &[true; 3]).map(|_| ()));
                refused(support_margin(&plane, &feet, &[true; 3], &origin).map(|_| ()));
                refused(pressure_centre(&plane, &mass, &rest, 9.81).map(|_| ()));
            }
        }
        for normal in [Vector3::new(0.0, 0.0, 2.0), Vector3::zeros()] {
            let plane = Plane {
                normal,
                point: Vector3::zeros(),
            };
            let refused = |r: Result<(), Error>| match r {
                Err(e @ Error::InvalidParameter { name, .. }) => {
                    assert_eq!(name, "support plane normal");
                    assert!(e.to_string().contains("Plane::new"), "{e}");
                }
                other => panic!("{normal:?}: {other:?}"),
            };
            refused(SupportPolygon::new(&plane, &feet, &[true; 3]).map(|_| ()));
            refused(support_margin(&plane, &feet, &[true; 3], &origin).map(|_| ()));
            refused(pressure_centre(&plane, &mass, &rest, 9.81).map(|_| ()));
        }
        // A unit normal built by hand passes.
        let tilted = Plane {
            normal: Vector3::new(0.6, 0.0, 0.8),
            point: Vector3::zeros(),
        };
        assert!(SupportPolygon::new(&tilted, &feet, &[true; 3]).is_ok());
    }

    #[test]
    fn a_non_finite_point_or_motion_has_no_margin() {
        let feet = [
            Vector3::new(-1.0, -1.0, 0.0),
            Vector3::new(1.0, -1.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ];
        let plane = Plane::horizontal(0.0);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let p = Vector3::new(bad, 0.0, 0.0);
            assert!(matches!(
                support_margin(&plane, &feet, &[true; 3], &p),
                Err(Error::NonFinite { .. })
            ));
            let poly = SupportPolygon::new(&plane, &feet, &[true; 3]).expect("a triangle");
            assert!(poly.margin(&p).is_nan());
            let mut motion = BodyMotion::at_rest(nalgebra::Matrix3::identity());
            motion.omega.y = bad;
            let mass = MassProperties::paper_default();
            assert!(matches!(
                pressure_centre(&plane, &mass, &motion, 9.81),
                Err(Error::NonFinite { .. })
            ));
            let rest = BodyMotion::at_rest(nalgebra::Matrix3::identity());
            assert!(matches!(
                pressure_centre(&plane, &mass, &rest, bad),
                Err(Error::NonFinite { .. })
            ));
        }
    }

    use super::*;
    use approx::assert_relative_eq;

    /// Mass properties are refused for each fault on its own, with its reason: a mass that is
    /// not positive and finite, a non-finite inertia or CoM offset, an inertia asymmetric by
    /// more than 1e-9 relative (less is rounding), a negative diagonal, a zero moment that a
    /// rod has without the other two equal. A zero inertia (a point mass), a rod and the
    /// defaults pass.
    #[test]
    fn mass_properties_are_checked_fault_by_fault() {
        let good = MassProperties::<f64>::paper_default();
        assert_eq!(good.validate(), Ok(()));
        let reason = |m: MassProperties<f64>| match m.validate() {
            Err(Error::InvalidParameter { reason, .. }) => reason,
            other => panic!("{other:?}"),
        };
        for mass in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let m = MassProperties { mass, ..good };
            assert_eq!(reason(m), "mass must be positive and finite");
        }
        let mut m = good;
        m.inertia[(1, 2)] = f64::NAN;
        assert_eq!(reason(m), "inertia and CoM offset must be finite");
        let m = MassProperties {
            com_offset: Vector3::new(0.0, f64::INFINITY, 0.0),
            ..good
        };
        assert_eq!(reason(m), "inertia and CoM offset must be finite");
        // The symmetry tolerance, 1e-9·(1 + the largest entry), here 5e-9.
        let heavy = MassProperties {
            inertia: Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0)),
            ..good
        };
        assert_eq!(heavy.validate(), Ok(()));
        let mut m = heavy;
        m.inertia[(0, 1)] = 1.1 * 5e-9;
        assert_eq!(reason(m), "inertia must be symmetric");
        m.inertia[(0, 1)] = 0.9 * 5e-9;
        assert_eq!(m.validate(), Ok(()));
        for i in 0..3 {
            let mut m = good;
            m.inertia[(i, i)] = -1e-6;
            assert_eq!(reason(m), "inertia diagonal must not be negative");
            // A zero moment about one axis is a rod along it, whose other two moments are
            // equal; the box's are not.
            m.inertia[(i, i)] = 0.0;
            assert!(reason(m).starts_with("breaks the triangle inequality"));
            let mut rod = Vector3::repeat(0.02);
            rod[i] = 0.0;
            m.inertia = Matrix3::from_diagonal(&rod);
            assert_eq!(m.validate(), Ok(()));
        }
        let point = MassProperties {
            inertia: Matrix3::zeros(),
            ..good
        };
        assert_eq!(point.validate(), Ok(()));
    }

    /// The triangle inequality and positive semi-definiteness are judged within rounding of
    /// the largest principal moment (1e-9 in f64, 64 ulps in f32), not beyond it.
    #[test]
    fn the_principal_moments_are_judged_within_rounding() {
        let with = |moments: [f64; 3]| MassProperties {
            inertia: Matrix3::from_diagonal(&Vector3::from(moments)),
            ..MassProperties::<f64>::paper_default()
        };
        assert_eq!(with([0.01, 0.02, 0.03 * (1.0 + 0.5e-9)]).validate(), Ok(()));
        assert!(with([0.01, 0.02, 0.03 * (1.0 + 2e-9)]).validate().is_err());
        // The diagonal check refuses a negative diagonal entry first; a negative moment on
        // turned axes is the eigenvalue check's.
        let (c, s) = (0.6f64, 0.8f64);
        let turn = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        for (moment, ok) in [(-0.5e-9 * 0.03, true), (-2e-9 * 0.03, false)] {
            let d = Matrix3::from_diagonal(&Vector3::new(0.03, moment, 0.03));
            let t = turn * d * turn.transpose();
            let m = MassProperties {
                inertia: (t + t.transpose()) / 2.0,
                ..MassProperties::<f64>::paper_default()
            };
            assert_eq!(m.validate().is_ok(), ok, "{moment}: {:?}", m.validate());
        }
        let f32_plate = MassProperties::<f32> {
            inertia: Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.03 * (1.0 + 1e-6))),
            ..MassProperties::paper_default()
        };
        assert_eq!(f32_plate.validate(), Ok(()));
    }

    #[test]
    fn hull_drops_interior_and_collinear_points() {
        let pts = [
            Vector2::new(0.0, 0.0),
            Vector2::new(1.0, 0.0),
            Vector2::new(0.5, 0.0),
            Vector2::new(1.0, 1.0),
            Vector2::new(0.5, 0.5),
            Vector2::new(0.0, 1.0),
        ];
        let (hull, h) = convex_hull::<f64, 6>(&pts);
        assert_eq!(h, 4);
        assert_eq!(hull[0], Vector2::new(0.0, 0.0));
        assert_eq!(hull[1], Vector2::new(1.0, 0.0));
    }

    /// Feet that all stand on one point span no plane, wherever that point is, and a small
    /// triangle of feet far from the origin does: the spread is measured from their centroid,
    /// not from the origin.
    #[test]
    fn the_feet_spread_is_measured_from_their_centroid() {
        let p = Vector3::<f64>::new(1.0, -2.0, 0.5);
        assert!(matches!(
            Plane::through_points(&[p, p, p]),
            Err(Error::Degenerate {
                what: "support feet coincide"
            })
        ));
        let far = Vector3::<f64>::new(100.0, 0.0, 0.0);
        let small = [
            far,
            far + Vector3::new(0.001, 0.0, 0.0),
            far + Vector3::new(0.0, 0.001, 0.0),
        ];
        let plane = Plane::through_points(&small).expect("a 1 mm triangle is a plane");
        assert!((plane.normal.z.abs() - 1.0).abs() < 1e-9, "{plane:?}");
    }

    /// The hull starts at the lowest point (the leftmost of those tied lowest), wherever it is
    /// in the list, and runs anticlockwise through the corners only.
    #[test]
    fn hull_starts_at_the_lowest_leftmost_corner() {
        let pts = [
            Vector2::new(2.0, 2.0),
            Vector2::new(1.0, 0.0),
            Vector2::new(2.0, 0.0),
            Vector2::new(0.0, 2.0),
            Vector2::new(1.0, 1.0),
            Vector2::new(0.0, 0.0),
            Vector2::new(0.0, 1.0),
        ];
        let (hull, h) = convex_hull::<f64, 7>(&pts);
        assert_eq!(h, 4);
        assert_eq!(
            hull[..4],
            [
                Vector2::new(0.0, 0.0),
                Vector2::new(2.0, 0.0),
                Vector2::new(2.0, 2.0),
                Vector2::new(0.0, 2.0),
            ]
        );
    }

    /// A uniform box's moments are those of the solid: a cube of side a has m·a²/6 about every
    /// axis, a thin rod of length L none about its own axis and m·L²/12 about the others.
    #[test]
    fn uniform_box_has_the_moments_of_the_solid() {
        let cube = MassProperties::uniform_box(3.0, [0.2, 0.2, 0.2]);
        for k in 0..3 {
            assert_relative_eq!(cube.inertia[(k, k)], 3.0 * 0.04 / 6.0, epsilon = 1e-15);
        }
        for (axis, size) in [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]]
            .into_iter()
            .enumerate()
        {
            let rod = MassProperties::uniform_box(2.0, size);
            assert_eq!(rod.mass, 2.0);
            assert_eq!(rod.com_offset, Vector3::zeros());
            for k in 0..3 {
                let want = if k == axis { 0.0 } else { 2.0 * 0.25 / 12.0 };
                assert_relative_eq!(rod.inertia[(k, k)], want, epsilon = 1e-15);
                for l in 0..3 {
                    if l != k {
                        assert_eq!(rod.inertia[(k, l)], 0.0);
                    }
                }
            }
        }
    }

    #[test]
    fn margin_is_negative_outside() {
        let feet = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ];
        let m = support_margin(
            &Plane::horizontal(0.0),
            &feet,
            &[true; 3],
            &Vector3::new(2.0, 0.0, 0.0),
        )
        .expect("valid");
        assert_relative_eq!(m, -1.0, epsilon = 1e-12);
    }

    #[test]
    fn flat_ground_reduces_to_the_simple_form() {
        // docs/model.md#stability-margin: on flat ground with a = 0, p_x = c_x − Ḣ_y/(m·g), p_y = c_y + Ḣ_x/(m·g).
        let mass = MassProperties::<f64>::paper_default();
        let motion = BodyMotion {
            omega_dot: Vector3::new(0.5, -1.0, 0.2),
            ..BodyMotion::at_rest(Matrix3::identity())
        };
        let g = 9.81;
        let p = pressure_centre(&Plane::horizontal(-0.1), &mass, &motion, g).expect("ok");
        let h_dot = mass.inertia * motion.omega_dot;
        assert_relative_eq!(p.x, -h_dot.y / (mass.mass * g), epsilon = 1e-15);
        assert_relative_eq!(p.y, h_dot.x / (mass.mass * g), epsilon = 1e-15);
    }

    /// The pressure centre's defining law, for a general motion (rotated body, offset CoM,
    /// spin, angular and linear acceleration) on a tilted plane: it lies on the plane, and about
    /// it the gravito-inertial wrench (the force f = m·(g − a_c) at the CoM, less the rate of
    /// change of angular momentum Ḣ) has no moment along the plane.
    #[test]
    fn the_pressure_centre_carries_no_moment_along_the_plane() {
        let mass = MassProperties {
            mass: 3.2,
            inertia: Matrix3::new(0.05, 0.004, -0.002, 0.004, 0.08, 0.003, -0.002, 0.003, 0.11),
            com_offset: Vector3::new(0.03, -0.02, 0.015),
        };
        let (ay, ax) = (0.3f64, -0.2f64);
        let rotation = Matrix3::new(
            ay.cos(),
            0.0,
            ay.sin(),
            0.0,
            1.0,
            0.0,
            -ay.sin(),
            0.0,
            ay.cos(),
        ) * Matrix3::new(
            1.0,
            0.0,
            0.0,
            0.0,
            ax.cos(),
            -ax.sin(),
            0.0,
            ax.sin(),
            ax.cos(),
        );
        let motion = BodyMotion {
            rotation,
            position: Vector3::new(0.1, -0.05, 0.2),
            omega: Vector3::new(0.7, -0.4, 1.1),
            omega_dot: Vector3::new(-0.9, 1.3, 0.6),
            acceleration: Vector3::new(0.8, -0.5, 0.3),
        };
        let plane =
            Plane::new(Vector3::new(0.1, -0.2, 1.0), Vector3::new(0.0, 0.0, -0.1)).expect("valid");
        let g = 9.81;
        let p = pressure_centre(&plane, &mass, &motion, g).expect("ok");

        let b = rotation * mass.com_offset;
        let com = motion.position + b;
        let a_c = motion.acceleration
            + motion.omega_dot.cross(&b)
            + motion.omega.cross(&motion.omega.cross(&b));
        let f = (Vector3::new(0.0, 0.0, -g) - a_c) * mass.mass;
        let iw = rotation * mass.inertia * rotation.transpose();
        let h_dot = iw * motion.omega_dot + motion.omega.cross(&(iw * motion.omega));
        assert_relative_eq!(plane.height_of(&p), 0.0, epsilon = 1e-14);
        let moment = (com - p).cross(&f) - h_dot;
        let along = moment - plane.normal * plane.normal.dot(&moment);
        assert_relative_eq!(along, Vector3::zeros(), epsilon = 1e-12);
        // And the law is not met trivially: the point is away from the CoM's projection.
        assert!((p - plane.project(&com)).norm() > 1e-3);
    }

    /// A gravito-inertial force within rounding of parallel to the plane is degenerate: the
    /// test is relative to the force (|n·f| ≤ ε·(1 + |f|)), for a large force along a plane and
    /// a force that is itself within rounding of zero.
    #[test]
    fn a_force_within_rounding_of_parallel_to_the_plane_is_degenerate() {
        let mass = MassProperties {
            mass: 1.0,
            ..MassProperties::<f64>::paper_default()
        };
        let at_rest = BodyMotion::at_rest(Matrix3::identity());
        // A vertical plane (not one a robot stands on, but the law's own edge): the weight,
        // 10 N, nudged off the plane by 1e-15 N.
        let wall = Plane {
            normal: Vector3::x(),
            point: Vector3::zeros(),
        };
        let nudged = BodyMotion {
            acceleration: Vector3::new(-1e-15, 0.0, 0.0),
            ..at_rest
        };
        for motion in [at_rest, nudged] {
            assert!(matches!(
                pressure_centre(&wall, &mass, &motion, 10.0),
                Err(Error::Degenerate { .. })
            ));
        }
        // No gravity, and an acceleration of 1e-17 m/s²: a force of 1e-17 N.
        let drifting = BodyMotion {
            acceleration: Vector3::new(0.0, 0.0, -1e-17),
            ..at_rest
        };
        assert!(matches!(
            pressure_centre(&Plane::horizontal(0.0), &mass, &drifting, 0.0),
            Err(Error::Degenerate { .. })
        ));
        // While a real force, however small against the weight, is not.
        let p = pressure_centre(&Plane::horizontal(-0.1), &mass, &at_rest, 1e-3).expect("ok");
        assert_relative_eq!(p, Vector3::new(0.0, 0.0, -0.1), epsilon = 1e-12);
    }

    #[test]
    fn collinear_feet_are_degenerate() {
        let pts = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(3.0, 0.0, 0.0),
        ];
        assert!(matches!(
            Plane::through_points(&pts),
            Err(Error::Degenerate { .. })
        ));
        assert!(matches!(
            Plane::through_points(&pts[..3]),
            Err(Error::Degenerate { .. })
        ));
        assert!(matches!(
            support_margin(
                &Plane::horizontal(0.0),
                &[pts[0], pts[1], pts[2]],
                &[true; 3],
                &pts[0]
            ),
            Err(Error::Degenerate { .. })
        ));
    }

    /// A polygon loads back equal, and only what `SupportPolygon::new` could have built loads:
    /// each forgery is refused with its reason. Before, a `len` past the vertices loaded and
    /// `margin` indexed out of bounds.
    #[cfg(feature = "serde")]
    #[test]
    fn a_loaded_polygon_is_one_new_could_build() {
        use serde_json::json;
        let feet = [
            Vector3::new(-0.1, -0.12, -0.1),
            Vector3::new(0.12, -0.1, -0.1),
            Vector3::new(0.1, 0.13, -0.1),
            Vector3::new(-0.11, 0.1, -0.1),
            Vector3::new(0.0, 0.0, -0.02),
            Vector3::new(0.3, 0.3, 0.1),
        ];
        let used = [true, true, true, true, false, false];
        let plane = Plane::new(Vector3::new(0.02, -0.1, 1.0), Vector3::new(0.0, 0.0, -0.1))
            .expect("a plane");
        let poly = SupportPolygon::new(&plane, &feet, &used).expect("a quadrilateral");
        let value = serde_json::to_value(poly).expect("serialises");
        let back: SupportPolygon<f64, 6> = serde_json::from_value(value.clone()).expect("loads");
        assert_eq!(back, poly);
        let probe = Vector3::new(0.01, 0.02, -0.1);
        assert_eq!(back.margin(&probe), poly.margin(&probe));
        let load = |edit: &dyn Fn(&mut serde_json::Value)| {
            let mut v = value.clone();
            edit(&mut v);
            serde_json::from_value::<SupportPolygon<f64, 6>>(v).map_err(|e| e.to_string())
        };
        let refused = |edit: &dyn Fn(&mut serde_json::Value), why: &str| {
            let err = load(edit).expect_err(why);
            assert!(err.contains(why), "{err:?} should say {why:?}");
        };
        refused(&|v| v["len"] = json!(7), "between 3 and N vertices");
        refused(&|v| v["len"] = json!(2), "between 3 and N vertices");
        refused(
            &|v| v["len"] = json!(usize::MAX),
            "between 3 and N vertices",
        );
        // Six vertices, two of them the zero padding: not a hull.
        refused(&|v| v["len"] = json!(6), "not a convex hull");
        refused(
            &|v| v["hull"][5] = json!([0.5, 0.5]),
            "zeros past its `len`",
        );
        refused(&|v| v["u"][0] = json!(0.5), "its plane's basis");
        refused(
            &|v| {
                let hull = v["hull"].as_array_mut().expect("hull");
                hull[..4].reverse();
            },
            "counter-clockwise",
        );
        refused(
            &|v| v["hull"][1] = v["hull"][0].clone(),
            "not a convex hull",
        );
        refused(
            &|v| v["plane"]["normal"] = json!([0.0, 0.0, 0.0]),
            "zero length",
        );
        refused(
            &|v| v["plane"]["normal"] = json!([1.0, 0.0, 0.0]),
            "vertical",
        );
        refused(&|v| v["area"] = json!(1.0), "unknown field");
        // JSON has no NaN or infinity; TOML has both.
        let toml_text = toml::to_string(&poly).expect("toml");
        let back: SupportPolygon<f64, 6> = toml::from_str(&toml_text).expect("toml loads");
        assert_eq!(back, poly);
        for (field, bad) in [("hull", f64::NAN), ("plane", f64::INFINITY)] {
            let mut table: toml::Table = toml::from_str(&toml_text).expect("a table");
            let slot = match field {
                "hull" => &mut table["hull"][0][0],
                _ => &mut table["plane"]["point"][1],
            };
            *slot = toml::Value::Float(bad);
            let text = toml::to_string(&table).expect("toml");
            let err = toml::from_str::<SupportPolygon<f64, 6>>(&text).expect_err(&text);
            assert!(err.to_string().contains("not finite"), "{field}: {err}");
        }
    }

    /// A plane loads through `Plane::new`: refused when it is degenerate or not finite,
    /// normalised and turned up when it is not unit length, kept bit for bit when it is.
    #[cfg(feature = "serde")]
    #[test]
    fn a_loaded_plane_goes_through_new() {
        use serde_json::json;
        let plane = Plane::new(Vector3::new(0.3, -0.2, 1.0), Vector3::new(0.1, 0.0, -0.1))
            .expect("a plane");
        let text = serde_json::to_string(&plane).expect("serialises");
        assert_eq!(
            serde_json::from_str::<Plane<f64>>(&text).expect("loads"),
            plane
        );
        let down: Plane<f64> =
            serde_json::from_value(json!({"normal": [0.0, 0.0, -2.0], "point": [0.0, 0.0, 0.0]}))
                .expect("normalised");
        assert_eq!(down.normal, Vector3::z());
        for normal in [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            let v = json!({"normal": normal, "point": [0.0, 0.0, 0.0]});
            assert!(
                serde_json::from_value::<Plane<f64>>(v).is_err(),
                "{normal:?}"
            );
        }
        let nan = "normal = [0.0, 0.0, nan]\npoint = [0.0, 0.0, 0.0]\n";
        assert!(toml::from_str::<Plane<f64>>(nan).is_err());
    }
}
