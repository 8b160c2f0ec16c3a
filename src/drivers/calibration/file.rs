//! Calibration files: TOML or JSON beside the robot file (features `toml` and `json`).
//!
//! One entry per leg, in the robot's leg order, each with its three joints; a slope is given in
//! either unit:
//!
//! ```toml
//! [[legs]]  # leg 1
//! coxa  = { board = 0, channel = 0, zero_us = 1500, us_per_deg = 10.5, min_us = 600, max_us = 2400 }
//! femur = { board = 0, channel = 1, zero_us = 1480, us_per_deg = -10.4, min_us = 600, max_us = 2400 }
//! tibia = { board = 0, channel = 2, zero_us = 2450, us_per_rad = 600.0, min_us = 600, max_us = 2400 }
//! ```

use std::io;
use std::path::{Path, PathBuf};
use std::string::{String, ToString};
use std::vec::Vec;

use serde::Deserialize;

use super::{Channel, ServoCalibration, ServoJoint};
use crate::error::{Error, Joint};
use crate::scalar::{c, Real};

/// Why a calibration file could not be loaded.
#[derive(Debug)]
#[non_exhaustive]
pub enum CalibrationLoadError {
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: io::Error,
    },
    /// The extension is neither `.json` nor `.toml`, or the matching feature is off.
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The text is not valid JSON or TOML, or not shaped like a calibration (a missing or
    /// unknown field, a string for a number): the parser's message, with its position.
    Parse {
        /// `"JSON"` or `"TOML"`.
        format: &'static str,
        /// The parser's message.
        message: String,
    },
    /// The file has another number of legs than the robot.
    LegCount {
        /// The robot's legs.
        expected: usize,
        /// The file's legs.
        found: usize,
    },
    /// A value is invalid ([`Error::InvalidCalibration`]).
    Invalid(Error),
}

impl core::fmt::Display for CalibrationLoadError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CalibrationLoadError::Read { path, source } => {
                write!(f, "cannot read {}: {source}", path.display())
            }
            CalibrationLoadError::UnknownFormat { path } => write!(
                f,
                "{}: a calibration file ends in .toml or .json (with the feature of that name)",
                path.display()
            ),
            CalibrationLoadError::Parse { format, message } => {
                write!(f, "not a {format} calibration: {message}")
            }
            CalibrationLoadError::LegCount { expected, found } => write!(
                f,
                "the calibration has {found} legs, the robot {expected}: one [[legs]] entry per \
                 leg, in the robot's order"
            ),
            CalibrationLoadError::Invalid(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CalibrationLoadError {}

impl From<Error> for CalibrationLoadError {
    fn from(e: Error) -> Self {
        CalibrationLoadError::Invalid(e)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointFile {
    #[serde(default)]
    board: u8,
    channel: u8,
    zero_us: f64,
    #[serde(default)]
    us_per_rad: Option<f64>,
    #[serde(default)]
    us_per_deg: Option<f64>,
    min_us: f64,
    max_us: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LegFile {
    coxa: JointFile,
    femur: JointFile,
    tibia: JointFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CalibrationFile {
    legs: Vec<LegFile>,
}

impl JointFile {
    fn joint<T: Real>(&self, leg: usize, joint: Joint) -> Result<ServoJoint<T>, Error> {
        let us_per_rad = match (self.us_per_rad, self.us_per_deg) {
            (Some(r), None) => r,
            // µs per degree × degrees per radian.
            (None, Some(d)) => d.to_degrees(),
            (r, d) => {
                return Err(Error::InvalidCalibration {
                    leg,
                    joint,
                    field: "us_per_deg",
                    reason: "give exactly one of us_per_rad and us_per_deg",
                    value: d.or(r).unwrap_or(f64::NAN),
                })
            }
        };
        Ok(ServoJoint {
            channel: Channel::new(self.board, self.channel),
            zero_us: c(self.zero_us),
            us_per_rad: c(us_per_rad),
            min_us: c(self.min_us),
            max_us: c(self.max_us),
        })
    }
}

impl<T: Real, const N: usize> ServoCalibration<T, N> {
    fn from_file(file: CalibrationFile) -> Result<Self, CalibrationLoadError> {
        if file.legs.len() != N {
            return Err(CalibrationLoadError::LegCount {
                expected: N,
                found: file.legs.len(),
            });
        }
        let mut joints = [[ServoJoint {
            channel: Channel::default(),
            zero_us: T::zero(),
            us_per_rad: T::zero(),
            min_us: T::zero(),
            max_us: T::zero(),
        }; 3]; N];
        for (i, leg) in file.legs.iter().enumerate() {
            for (j, f) in [&leg.coxa, &leg.femur, &leg.tibia].into_iter().enumerate() {
                joints[i][j] = f.joint(i + 1, Joint::ALL[j])?;
            }
        }
        Ok(Self::new(joints)?)
    }

    /// A calibration from TOML text (the shape is in the
    /// [module docs](crate::drivers#calibration-files)).
    ///
    /// # Example
    /// ```
    /// use hexapose::drivers::ServoCalibration;
    /// let text = r#"
    /// [[legs]]
    /// coxa  = { channel = 0, zero_us = 1500, us_per_deg = 10.0, min_us = 600, max_us = 2400 }
    /// femur = { channel = 1, zero_us = 1500, us_per_deg = -10.0, min_us = 600, max_us = 2400 }
    /// tibia = { channel = 2, zero_us = 2400, us_per_deg = 10.0, min_us = 600, max_us = 2400 }
    /// "#;
    /// let cal = ServoCalibration::<f64, 1>::from_toml_str(text)?;
    /// let femur = cal.pulse_us(0, hexapose::Joint::Femur, 30f64.to_radians())?;
    /// hexapose::approx::assert_relative_eq!(femur, 1200.0, epsilon = 1e-9);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`CalibrationLoadError::Parse`] for text that is not TOML or not shaped like a
    /// calibration, [`CalibrationLoadError::LegCount`] for a leg count other than `N`, and
    /// [`CalibrationLoadError::Invalid`] for an invalid value.
    #[cfg(feature = "toml")]
    pub fn from_toml_str(text: &str) -> Result<Self, CalibrationLoadError> {
        let file = toml::from_str(text).map_err(|e| CalibrationLoadError::Parse {
            format: "TOML",
            message: e.to_string(),
        })?;
        Self::from_file(file)
    }

    /// A calibration from JSON text, shaped as the TOML of
    /// [`from_toml_str`](Self::from_toml_str): `{"legs": [{"coxa": {...}, ...}]}`.
    ///
    /// # Errors
    /// As [`from_toml_str`](Self::from_toml_str).
    #[cfg(feature = "json")]
    pub fn from_json_str(text: &str) -> Result<Self, CalibrationLoadError> {
        let file = serde_json::from_str(text).map_err(|e| CalibrationLoadError::Parse {
            format: "JSON",
            message: e.to_string(),
        })?;
        Self::from_file(file)
    }

    /// Loads a `.toml` or `.json` calibration file.
    ///
    /// # Errors
    /// [`CalibrationLoadError::Read`] when the file cannot be read,
    /// [`CalibrationLoadError::UnknownFormat`] for another extension, and otherwise as
    /// [`from_toml_str`](Self::from_toml_str).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, CalibrationLoadError> {
        let path = path.as_ref();
        let read = || {
            std::fs::read_to_string(path).map_err(|source| CalibrationLoadError::Read {
                path: path.to_path_buf(),
                source,
            })
        };
        match path.extension().and_then(|e| e.to_str()) {
            #[cfg(feature = "toml")]
            Some("toml") => Self::from_toml_str(&read()?),
            #[cfg(feature = "json")]
            Some("json") => Self::from_json_str(&read()?),
            _ => {
                let _ = read;
                Err(CalibrationLoadError::UnknownFormat {
                    path: path.to_path_buf(),
                })
            }
        }
    }
}

#[cfg(all(test, feature = "toml", feature = "json"))]
mod tests {
    use super::*;

    const LEG: &str =
        "coxa = { channel = 0, zero_us = 1500, us_per_deg = 10, min_us = 600, max_us = 2400 }
femur = { board = 1, channel = 0, zero_us = 1500, us_per_rad = -600, min_us = 600, max_us = 2400 }
tibia = { channel = 2, zero_us = 2450, us_per_deg = 10.5, min_us = 600, max_us = 2400 }";

    #[test]
    fn degrees_and_radians_load_to_the_same_slope() {
        let cal =
            ServoCalibration::<f64, 1>::from_toml_str(&std::format!("[[legs]]\n{LEG}")).unwrap();
        let coxa = cal.joint(0, Joint::Coxa);
        assert!((coxa.us_per_rad - 10.0 * 180.0 / core::f64::consts::PI).abs() < 1e-9);
        assert_eq!(cal.joint(0, Joint::Femur).us_per_rad, -600.0);
        assert_eq!(cal.joint(0, Joint::Femur).channel, Channel::new(1, 0));
        let json = r#"{"legs": [{"coxa": {"channel": 0, "zero_us": 1500, "us_per_deg": 10, "min_us": 600, "max_us": 2400},
            "femur": {"board": 1, "channel": 0, "zero_us": 1500, "us_per_rad": -600, "min_us": 600, "max_us": 2400},
            "tibia": {"channel": 2, "zero_us": 2450, "us_per_deg": 10.5, "min_us": 600, "max_us": 2400}}]}"#;
        assert_eq!(
            ServoCalibration::<f64, 1>::from_json_str(json).unwrap(),
            cal
        );
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        let two = std::format!("[[legs]]\n{LEG}\n[[legs]]\n{LEG}");
        assert!(matches!(
            ServoCalibration::<f64, 1>::from_toml_str(&two),
            Err(CalibrationLoadError::LegCount {
                expected: 1,
                found: 2
            })
        ));
        let both = std::format!(
            "[[legs]]\n{}",
            LEG.replace("us_per_rad = -600", "us_per_rad = -600, us_per_deg = 10")
        );
        assert!(matches!(
            ServoCalibration::<f64, 1>::from_toml_str(&both),
            Err(CalibrationLoadError::Invalid(Error::InvalidCalibration {
                leg: 1,
                joint: Joint::Femur,
                field: "us_per_deg",
                ..
            }))
        ));
        let typo = std::format!(
            "[[legs]]\n{}",
            LEG.replace("zero_us = 2450", "centre_us = 2450")
        );
        let e = ServoCalibration::<f64, 1>::from_toml_str(&typo).unwrap_err();
        assert!(
            matches!(e, CalibrationLoadError::Parse { format: "TOML", .. }),
            "{e}"
        );
        assert!(e.to_string().contains("centre_us"), "{e}");
        assert!(matches!(
            ServoCalibration::<f64, 1>::load("servos.yaml"),
            Err(CalibrationLoadError::UnknownFormat { .. })
        ));
    }
}
