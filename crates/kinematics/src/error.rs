//! The one error type of the kinematics crate.

use hvvt_geometry::GeometryError;
use hvvt_synthesis::SynthesisError;
use std::fmt;

/// What went wrong in a simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum KinematicsError {
    /// A contact solve failed.
    Solve {
        /// Which solve: "cam roller on the guide", "eccentric roller", "rocker contact".
        stage: &'static str,
        /// Cam angle, degrees.
        cam_angle_deg: f64,
        /// Phase (or control angle), degrees.
        phase_deg: f64,
        /// Whether `phase_deg` is a static eccentric's control angle.
        control: bool,
        /// The solver's diagnostics.
        source: GeometryError,
    },
    /// A geometric construction an analysis needs failed.
    Geometry {
        /// What was being built, e.g. "working curve zero-lift arc".
        what: &'static str,
        /// The geometry error.
        source: GeometryError,
    },
    /// A run option is out of range.
    Option {
        /// The option, as the CLI names it.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A candidate of an optimisation could not be synthesised (e.g. a flank law that does not
    /// close, durations that overfill the revolution).
    Synthesis {
        /// What was being built, e.g. "pair candidate".
        what: &'static str,
        /// The synthesis error.
        source: SynthesisError,
    },
    /// A loads input (docs/loads.md) is out of range.
    Loads {
        /// The field, as a dotted path from the loads input, e.g. `loads.valve.valve_mass`.
        field: String,
        /// Why.
        reason: String,
    },
    /// A dynamics input (docs/dynamics.md) is out of range, or a run cannot reach its accuracy
    /// within the work bound.
    Dynamics {
        /// The field, as a dotted path, e.g. `dynamics.seat_stiffness`.
        field: String,
        /// Why.
        reason: String,
    },
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KinematicsError::Solve {
                stage,
                cam_angle_deg,
                phase_deg,
                control,
                source,
            } => {
                let swept = if *control { "control angle" } else { "phase" };
                write!(
                    f,
                    "{stage} solve failed at cam angle {cam_angle_deg:.3}°, {swept} {phase_deg:.3}°: {source}"
                )
            }
            KinematicsError::Geometry { what, source } => write!(f, "{what}: {source}"),
            KinematicsError::Option { field, reason } => write!(f, "{field}: {reason}"),
            KinematicsError::Loads { field, reason } => write!(f, "{field}: {reason}"),
            KinematicsError::Dynamics { field, reason } => write!(f, "{field}: {reason}"),
            KinematicsError::Synthesis { what, source } => write!(f, "{what}: {source}"),
        }
    }
}

impl std::error::Error for KinematicsError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            KinematicsError::Solve { source, .. } | KinematicsError::Geometry { source, .. } => {
                Some(source)
            }
            KinematicsError::Synthesis { source, .. } => Some(source),
            KinematicsError::Option { .. }
            | KinematicsError::Loads { .. }
            | KinematicsError::Dynamics { .. } => None,
        }
    }
}
