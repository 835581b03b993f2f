//! The one error type of the synthesis crate.

use hvvt_geometry::GeometryError;
use std::fmt;

/// What went wrong while resolving a layout or synthesising its contours.
#[derive(Clone, Debug, PartialEq)]
pub enum SynthesisError {
    /// A layout quantity is missing, out of range or inconsistent. `field` names it as the spec
    /// does (e.g. `cam.base_radius`).
    Layout {
        /// The spec field.
        field: String,
        /// Why it is wrong.
        reason: String,
    },
    /// An input lift curve is malformed. `curve` is `cam` or `eccentric` (or another name the
    /// caller gives); `segment` is the 0-based segment index where it applies.
    InputCurve {
        /// Which curve.
        curve: String,
        /// Which segment, if one is at fault.
        segment: Option<usize>,
        /// Why it is wrong.
        reason: String,
    },
    /// A geometric construction failed at a known place of the synthesis (e.g. at a cam angle).
    Geometry {
        /// Where: e.g. "cam synthesis at cam angle 123.4°".
        context: String,
        /// The underlying failure.
        source: GeometryError,
    },
}

impl SynthesisError {
    /// A [`SynthesisError::Layout`].
    pub fn layout(field: impl Into<String>, reason: impl Into<String>) -> SynthesisError {
        SynthesisError::Layout {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The same error placed at a curve and segment: an [`SynthesisError::InputCurve`] gets
    /// `curve` and `segment` (e.g. an [`crate::accel::AccelerationLaw`] error, built for the
    /// curve `input`, placed where the spec wrote the law); other errors are returned as they
    /// are.
    pub fn located(self, curve: &str, segment: Option<usize>) -> SynthesisError {
        match self {
            SynthesisError::InputCurve { reason, .. } => SynthesisError::InputCurve {
                curve: curve.to_string(),
                segment,
                reason,
            },
            other => other,
        }
    }

    /// A [`SynthesisError::Geometry`] with its context.
    pub fn geometry(context: impl Into<String>, source: GeometryError) -> SynthesisError {
        SynthesisError::Geometry {
            context: context.into(),
            source,
        }
    }
}

impl fmt::Display for SynthesisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SynthesisError::Layout { field, reason } => write!(f, "{field}: {reason}"),
            SynthesisError::InputCurve {
                curve,
                segment: Some(i),
                reason,
            } => {
                write!(f, "{curve} lift curve, segment {}: {reason}", i + 1)
            }
            SynthesisError::InputCurve {
                curve,
                segment: None,
                reason,
            } => {
                write!(f, "{curve} lift curve: {reason}")
            }
            SynthesisError::Geometry { context, source } => write!(f, "{context}: {source}"),
        }
    }
}

impl std::error::Error for SynthesisError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SynthesisError::Geometry { source, .. } => Some(source),
            _ => None,
        }
    }
}
