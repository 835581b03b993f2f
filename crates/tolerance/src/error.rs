//! The one error of the tolerance crate.

use hvvt_geometry::GeometryError;
use hvvt_kinematics::KinematicsError;
use std::fmt;

/// What can go wrong in a tolerance study.
#[derive(Debug, Clone, PartialEq)]
pub enum ToleranceError {
    /// An option or a tolerance is out of range.
    Option {
        /// The option or the `[tolerances]` key.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A geometric construction failed (an offset curve, a threshold crossing).
    Geometry {
        /// What was being built.
        what: &'static str,
        /// The geometry error.
        source: GeometryError,
    },
    /// The assembly cannot be solved (it jams) at some cam angle.
    Kinematics(KinematicsError),
}

impl fmt::Display for ToleranceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ToleranceError::Option { field, reason } => write!(f, "{field}: {reason}"),
            ToleranceError::Geometry { what, source } => write!(f, "{what}: {source}"),
            ToleranceError::Kinematics(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ToleranceError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ToleranceError::Geometry { source, .. } => Some(source),
            ToleranceError::Kinematics(e) => Some(e),
            ToleranceError::Option { .. } => None,
        }
    }
}
