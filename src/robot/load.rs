//! Loading and saving robot descriptions as JSON or TOML text and files (features `json` and
//! `toml`).
//!
//! These need `std` for the parsers' error messages and for reading and writing files; the
//! checks themselves ([`RobotSpec::validate_all`]) are `no_std` and allocation-free, and any
//! serde format can feed them.
//!
//! The units of a robot file are in the [robot module docs](crate::robot#robot-files).

#[cfg(feature = "toml")]
use std::format;
use std::io;
use std::path::{Path, PathBuf};
use std::string::String;
#[cfg(any(feature = "json", feature = "toml"))]
use std::string::ToString;

use serde::de::DeserializeOwned;
#[cfg(any(feature = "json", feature = "toml"))]
use serde::Serialize;

use super::shape::ShapeProblem;
#[cfg(any(feature = "json", feature = "toml"))]
use super::shape::{shape_problems, Node};
#[cfg(any(feature = "json", feature = "toml"))]
use super::RobotSpec;
use super::{Robot, RobotReport};
use crate::scalar::Real;

/// Why a robot description could not be loaded.
///
/// Each kind reports everything it can: text that is not JSON or TOML at all is a
/// [`LoadError::Parse`] (the parser's message, with line and column); a description of the wrong
/// shape (a missing or unknown field, the wrong number of legs, a string where a number belongs)
/// is a [`LoadError::Shape`] listing **every** such problem with its path; and a description of
/// the right shape with invalid values is a [`LoadError::Invalid`] listing every invalid value
/// with its path. What the serde form of [`RobotSpec`] accepts is exactly what loads.
#[derive(Debug)]
#[non_exhaustive]
pub enum LoadError<T, const N: usize> {
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: io::Error,
    },
    /// The file's extension is not `.json`, `.toml` or `.urdf`, or the matching feature is off.
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The text is not valid JSON or TOML, or serde refused it for a reason the shape check
    /// cannot name (a duplicate key): the parser's message, with its position.
    Parse {
        /// `"JSON"` or `"TOML"`.
        format: &'static str,
        /// The parser's message.
        message: String,
    },
    /// The text parses, but is not shaped like a robot description: every missing, unknown or
    /// mistyped field, in file order, each with its path.
    Shape {
        /// `"JSON"` or `"TOML"`.
        format: &'static str,
        /// The problems (at least one).
        problems: Vec<ShapeProblem>,
    },
    /// The text parsed, but some values are invalid: all of them.
    Invalid(RobotReport<T, N>),
    /// A `.urdf` file that could not be made into the robot (feature `urdf`).
    #[cfg(feature = "urdf")]
    #[cfg_attr(docsrs, doc(cfg(feature = "urdf")))]
    Urdf(super::urdf::UrdfError),
}

impl<T: Real, const N: usize> core::fmt::Display for LoadError<T, N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LoadError::Read { path, source } => {
                write!(f, "cannot read {}: {source}", path.display())
            }
            LoadError::UnknownFormat { path } => write!(
                f,
                "{}: a robot description must be a .json file (feature `json`) or a .toml file \
                 (feature `toml`)",
                path.display()
            ),
            LoadError::Parse { format, message } => {
                write!(f, "not a valid {format} robot description: {message}")
            }
            LoadError::Shape { format, problems } => {
                match problems.len() {
                    1 => write!(
                        f,
                        "1 problem with the shape of the {format} robot description:"
                    )?,
                    n => write!(
                        f,
                        "{n} problems with the shape of the {format} robot description:"
                    )?,
                }
                for p in problems {
                    write!(f, "\n  {p}")?;
                }
                Ok(())
            }
            LoadError::Invalid(report) => report.fmt(f),
            #[cfg(feature = "urdf")]
            LoadError::Urdf(e) => e.fmt(f),
        }
    }
}

impl<T: Real, const N: usize> std::error::Error for LoadError<T, N> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            LoadError::Read { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl<T: Real, const N: usize> From<RobotReport<T, N>> for LoadError<T, N> {
    fn from(report: RobotReport<T, N>) -> Self {
        LoadError::Invalid(report)
    }
}

impl<T: Real + DeserializeOwned, const N: usize> Robot<T, N> {
    /// A robot from a JSON description `{ "legs": [ ... ] }` (the form [`RobotSpec`] and
    /// [`Robot`] serialise to), validated with every problem reported. Any angle may be given
    /// in degrees instead of radians (`"min_deg": -30` for `"min": -0.5235987755982988`); see
    /// the [units](crate::robot#robot-files). A byte-order mark at the start is skipped, as
    /// the TOML loader skips one.
    ///
    /// # Errors
    /// [`LoadError::Parse`] for text that is not JSON, [`LoadError::Shape`] listing every
    /// missing, unknown or mistyped field, [`LoadError::Invalid`] listing every invalid value.
    ///
    /// # Example
    /// ```
    /// use hexapose::{paper_prototype, Hexapod};
    /// use hexapose::robot::LoadError;
    /// let json = serde_json::to_string(&paper_prototype::<f64>()).unwrap();
    /// assert_eq!(Hexapod::<f64>::from_json_str(&json)?, paper_prototype());
    ///
    /// let bad = json.replace("\"femur\":0.07", "\"femur\":-0.07");
    /// match Hexapod::<f64>::from_json_str(&bad) {
    ///     Err(LoadError::Invalid(report)) => assert_eq!(report.len(), 6), // one per leg
    ///     other => panic!("{other:?}"),
    /// }
    /// # Ok::<(), LoadError<f64, 6>>(())
    /// ```
    #[cfg(feature = "json")]
    #[cfg_attr(docsrs, doc(cfg(feature = "json")))]
    pub fn from_json_str(text: &str) -> Result<Self, LoadError<T, N>> {
        // A byte-order mark at the start is skipped, as the TOML parser skips one: editors
        // that write one make files that must load in either format.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        match serde_json::from_str::<RobotSpec<T, N>>(text) {
            Ok(spec) => Ok(spec.into_robot()?),
            // Explain the refusal: every shape problem, or serde's message when the text is
            // not JSON or the problem is one the shape check cannot see (a duplicate key).
            Err(e) => Err(match serde_json::from_str::<serde_json::Value>(text) {
                Ok(value) => shape_or_parse("JSON", &Node::from(&value), e),
                Err(_) => parse("JSON", e),
            }),
        }
    }

    /// A robot from a TOML description: a `[[legs]]` table per leg, with the fields of
    /// [`LegSpec`](crate::LegSpec); see `robots/paper_prototype.toml` in the repository, and
    /// `robots/paper_prototype_deg.toml` for the same robot with its angles in degrees
    /// (`min_deg = -30`, `max_rate_deg_s = 300`, `mount_yaw_deg = 180`). Lengths are metres.
    /// TOML allows `nan` and `inf`, which are reported as invalid values like any other.
    ///
    /// # Errors
    /// As [`Robot::from_json_str`].
    ///
    /// # Example
    /// ```
    /// use hexapose::{Hexapod, JointLimits};
    /// let leg = r#"
    ///     mount = [0.02, 0.1, 0.0]
    ///     mount_yaw_deg = 0
    ///     side = "right"
    ///     links = { coxa = 0.06, femur = 0.07, tibia = 0.13 }
    ///     [legs.limits]
    ///     coxa = { min_deg = -30, max_deg = 30, max_rate_deg_s = 300 }
    ///     femur = { min_deg = -90, max_deg = 90, max_rate_deg_s = 300, max_acceleration_deg_s2 = 3000 }
    ///     tibia = { min = -2.6179938779914944, max_deg = 0, max_rate_deg_s = 300 }
    /// "#;
    /// let text = format!("[[legs]]{leg}").repeat(6);
    /// let robot = Hexapod::<f64>::from_toml_str(&text)?;
    /// let limits = robot.legs()[0].limits();
    /// assert_eq!(limits.coxa, JointLimits::from_degrees(hexapose::DegreeLimits { min_deg: -30.0, max_deg: 30.0, max_rate_deg_s: 300.0 }));
    /// assert_eq!(limits.femur.max_acceleration, Some(3000f64.to_radians()));
    /// assert_eq!(limits.tibia.min, (-150f64).to_radians());
    ///
    /// // Both forms of one angle: a shape problem naming its path and both keys.
    /// let both = text.replacen("max_deg = 30,", "max_deg = 30, max = 0.5,", 1);
    /// let err = Hexapod::<f64>::from_toml_str(&both).unwrap_err().to_string();
    /// assert!(err.contains(
    ///     "legs[0].limits.coxa.max: given twice, as `max` (radians) and `max_deg` (degrees)"
    /// ), "{err}");
    /// # Ok::<(), hexapose::robot::LoadError<f64, 6>>(())
    /// ```
    #[cfg(feature = "toml")]
    #[cfg_attr(docsrs, doc(cfg(feature = "toml")))]
    pub fn from_toml_str(text: &str) -> Result<Self, LoadError<T, N>> {
        match toml::from_str::<RobotSpec<T, N>>(text) {
            Ok(spec) => Ok(spec.into_robot()?),
            Err(e) => Err(match toml::from_str::<toml::Table>(text) {
                Ok(table) => shape_or_parse("TOML", &Node::from(&table), e),
                Err(_) => parse("TOML", e),
            }),
        }
    }

    /// A robot from a `.json` or `.toml` file, chosen by the extension, or with the `urdf`
    /// feature a `.urdf` file read by `Robot::from_urdf_str` (ROS's axes; use
    /// `Robot::from_urdf_str_with` for others).
    ///
    /// # Errors
    /// [`LoadError::Read`], [`LoadError::UnknownFormat`], and those of
    /// [`Robot::from_json_str`].
    #[cfg_attr(docsrs, doc(cfg(any(feature = "json", feature = "toml"))))]
    pub fn load(path: impl AsRef<Path>) -> Result<Self, LoadError<T, N>> {
        let path = path.as_ref();
        let ext = extension(path);
        let read = || {
            std::fs::read_to_string(path).map_err(|source| LoadError::Read {
                path: path.to_path_buf(),
                source,
            })
        };
        match ext.as_deref() {
            #[cfg(feature = "json")]
            Some("json") => Self::from_json_str(&read()?),
            #[cfg(feature = "toml")]
            Some("toml") => Self::from_toml_str(&read()?),
            #[cfg(feature = "urdf")]
            Some("urdf") => Self::from_urdf_str(&read()?).map_err(LoadError::Urdf),
            _ => Err(LoadError::UnknownFormat {
                path: path.to_path_buf(),
            }),
        }
    }
}

/// Why a robot description could not be saved.
#[derive(Debug)]
#[non_exhaustive]
pub enum SaveError {
    /// The file could not be written.
    Write {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: io::Error,
    },
    /// The file's extension is neither `.json` nor `.toml`, or the matching feature is off.
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The serialiser refused the description (not expected for a validated robot): its
    /// message.
    Serialize {
        /// `"JSON"` or `"TOML"`.
        format: &'static str,
        /// The serialiser's message.
        message: String,
    },
}

impl core::fmt::Display for SaveError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SaveError::Write { path, source } => {
                write!(f, "cannot write {}: {source}", path.display())
            }
            SaveError::UnknownFormat { path } => write!(
                f,
                "{}: cannot save a robot description there; name the file .json (feature \
                 `json`) or .toml (feature `toml`)",
                path.display()
            ),
            SaveError::Serialize { format, message } => {
                write!(
                    f,
                    "cannot write the robot description as {format}: {message}"
                )
            }
        }
    }
}

impl std::error::Error for SaveError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SaveError::Write { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// The first line of every TOML file [`Robot::to_toml_string`] writes.
#[cfg(feature = "toml")]
const TOML_HEADER: &str =
    "# A hexapose robot description. Lengths in metres, angles in radians, rates in rad/s.\n";

#[cfg(any(feature = "json", feature = "toml"))]
impl<T: Real + Serialize, const N: usize> Robot<T, N> {
    /// The robot as a pretty-printed JSON description, which [`Robot::from_json_str`] loads
    /// back to an equal robot (exactly: every float is written with as many digits as it
    /// needs to be read back bit for bit). Angles are written in radians.
    ///
    /// # Errors
    /// [`SaveError::Serialize`] if the serialiser refuses (not expected: a valid robot's
    /// numbers are all finite).
    ///
    /// # Example
    /// ```
    /// use hexapose::{paper_prototype, Hexapod};
    /// let robot = paper_prototype::<f64>();
    /// let json = robot.to_json_string()?;
    /// assert!(json.contains("\"mount_yaw\": 3.141592653589793"));
    /// assert_eq!(Hexapod::<f64>::from_json_str(&json)?, robot);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[cfg(feature = "json")]
    #[cfg_attr(docsrs, doc(cfg(feature = "json")))]
    pub fn to_json_string(&self) -> Result<String, SaveError> {
        serde_json::to_string_pretty(self).map_err(|e| SaveError::Serialize {
            format: "JSON",
            message: e.to_string(),
        })
    }

    /// The robot as a TOML description (a `[[legs]]` table per leg, after a comment line
    /// naming the units), which [`Robot::from_toml_str`] loads back to an equal robot
    /// (exactly, as [`Robot::to_json_string`]). Angles are written in radians.
    ///
    /// # Errors
    /// [`SaveError::Serialize`] if the serialiser refuses (not expected for a valid robot).
    ///
    /// # Example
    /// ```
    /// use hexapose::{corner_hexapod, Hexapod};
    /// let robot = corner_hexapod::<f32>();
    /// let text = robot.to_toml_string()?;
    /// assert!(text.starts_with("# A hexapose robot description."));
    /// assert_eq!(Hexapod::<f32>::from_toml_str(&text)?, robot);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[cfg(feature = "toml")]
    #[cfg_attr(docsrs, doc(cfg(feature = "toml")))]
    pub fn to_toml_string(&self) -> Result<String, SaveError> {
        let body = toml::to_string(self).map_err(|e| SaveError::Serialize {
            format: "TOML",
            message: e.to_string(),
        })?;
        Ok(format!("{TOML_HEADER}{body}"))
    }

    /// Writes the robot to a `.json` or `.toml` file, chosen by the extension as in
    /// [`Robot::load`], replacing the file if it exists. [`Robot::load`] reads it back to an
    /// equal robot.
    ///
    /// # Errors
    /// [`SaveError::UnknownFormat`] for another extension (or when the matching feature is
    /// off), [`SaveError::Write`] when the file cannot be written, and those of
    /// [`Robot::to_json_string`] and [`Robot::to_toml_string`].
    ///
    /// # Example
    /// ```
    /// use hexapose::{paper_prototype, Hexapod};
    /// let path = std::env::temp_dir().join(format!("hexapose-doc-{}.toml", std::process::id()));
    /// let robot = paper_prototype::<f64>();
    /// robot.save(&path)?;
    /// assert_eq!(Hexapod::<f64>::load(&path)?, robot);
    /// std::fs::remove_file(&path)?;
    ///
    /// let err = robot.save("robot.yaml").unwrap_err();
    /// assert!(err.to_string().starts_with("robot.yaml: cannot save"), "{err}");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[cfg_attr(docsrs, doc(cfg(any(feature = "json", feature = "toml"))))]
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), SaveError> {
        let path = path.as_ref();
        let text = match extension(path).as_deref() {
            #[cfg(feature = "json")]
            Some("json") => self.to_json_string()?,
            #[cfg(feature = "toml")]
            Some("toml") => self.to_toml_string()?,
            _ => {
                return Err(SaveError::UnknownFormat {
                    path: path.to_path_buf(),
                })
            }
        };
        std::fs::write(path, text).map_err(|source| SaveError::Write {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// The extension of `path`, lower-cased, which picks the format.
fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

#[cfg(any(feature = "json", feature = "toml"))]
fn parse<T, const N: usize>(format: &'static str, e: impl ToString) -> LoadError<T, N> {
    LoadError::Parse {
        format,
        message: e.to_string(),
    }
}

/// The error for a description serde refused: every shape problem found, or serde's own
/// message when the shape check finds none.
#[cfg(any(feature = "json", feature = "toml"))]
fn shape_or_parse<T, const N: usize>(
    format: &'static str,
    root: &Node<'_>,
    serde_error: impl ToString,
) -> LoadError<T, N> {
    let problems = shape_problems(root, N);
    if problems.is_empty() {
        parse(format, serde_error)
    } else {
        LoadError::Shape { format, problems }
    }
}

#[cfg(all(test, any(feature = "json", feature = "toml")))]
mod tests {
    use super::*;
    use crate::robot::paper_prototype;

    #[test]
    fn save_errors_name_the_file() {
        let robot = paper_prototype::<f64>();
        match robot.save("robot.yml") {
            Err(SaveError::UnknownFormat { path }) => assert_eq!(path, Path::new("robot.yml")),
            other => panic!("{other:?}"),
        }
        let dir = std::env::temp_dir().join(format!("hexapose-unit-{}", std::process::id()));
        let path = dir.join("missing").join("robot.json");
        match robot.save(&path) {
            Err(SaveError::Write { path: p, source }) => {
                assert_eq!(p, path);
                assert_eq!(source.kind(), io::ErrorKind::NotFound);
            }
            other => panic!("{other:?}"),
        }
    }
}
