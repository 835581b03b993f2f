//! The error type of the export crate.

use hvvt_geometry::GeometryError;
use std::fmt;

/// What went wrong building or writing a part drawing. Nothing is written when one occurs.
#[derive(Debug)]
pub enum ExportError {
    /// A geometric construction failed.
    Geometry(GeometryError),
    /// The bore leaves too thin a wall below the contour.
    BoreTooLarge {
        /// Bore diameter, mm.
        bore_diameter: f64,
        /// Smallest distance of the contour from the bore axis, mm.
        min_contour_radius: f64,
        /// Required wall thickness, mm.
        min_wall: f64,
    },
    /// The keyway reaches the contour or leaves too thin a wall below it.
    KeywayCutsContour {
        /// Keyway width, mm.
        width: f64,
        /// Keyway depth into the hub, mm.
        depth: f64,
        /// Smallest distance between the keyway and the contour, mm (0 where they cross).
        wall: f64,
        /// Required wall thickness, mm.
        min_wall: f64,
    },
    /// No DIN 6885-1 keyway is tabulated for the bore diameter (and no explicit keyway was
    /// given). The message names what to give instead: an explicit width and hub depth
    /// (`Keyway::Explicit`, spec fields `keyway_width`/`keyway_depth`) or no keyway
    /// (`Keyway::None`, `keyway = "none"`).
    KeywayNotInTable {
        /// Bore diameter, mm.
        bore_diameter: f64,
    },
    /// A step of building a file failed on a geometric construction (e.g. "cam contour arc
    /// fit"); shown as "what: cause".
    Step {
        /// What was being built.
        what: String,
        /// The geometry error.
        source: GeometryError,
    },
    /// A value the drawing takes from a spec field is missing or unusable; the caller locates
    /// the field.
    Field {
        /// The spec field, e.g. `cam.bore_diameter`.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// Building a part failed (e.g. "lever drawing"); shown as "what: cause".
    Part {
        /// The part.
        what: &'static str,
        /// The cause.
        source: Box<ExportError>,
    },
    /// A chart could not be rendered; shown as "plot name: cause".
    Plot {
        /// The figure's name.
        name: String,
        /// The cause.
        source: crate::plot::PlotError,
    },
    /// An argument is out of range (the message says which).
    InvalidArgument(String),
    /// The drawing is not writable as it stands (the message says why).
    InvalidDrawing(String),
    /// A file could not be written.
    Io(String, std::io::Error),
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::Geometry(e) => write!(f, "geometry: {e}"),
            ExportError::BoreTooLarge {
                bore_diameter,
                min_contour_radius,
                min_wall,
            } => write!(
                f,
                "bore of {bore_diameter:.3} mm is too large for the contour: the contour comes within \
                 {min_contour_radius:.3} mm of the axis, leaving {:.3} mm of wall (at least {min_wall:.3} mm needed)",
                min_contour_radius - bore_diameter / 2.0
            ),
            ExportError::KeywayCutsContour {
                width,
                depth,
                wall,
                min_wall,
            } => write!(
                f,
                "keyway {width:.2} x {depth:.2} mm cuts the contour or leaves too thin a wall: \
                 {wall:.3} mm between keyway and contour (at least {min_wall:.3} mm needed)"
            ),
            ExportError::KeywayNotInTable { bore_diameter } => write!(
                f,
                "no DIN 6885-1 hub keyway tabulated for a bore of {} mm (the table covers shafts \
                 over 6 up to 500 mm); give the keyway explicitly as keyway_width and \
                 keyway_depth (hub depth t2), mm, or keyway = \"none\" for a plain bore",
                crate::plot::label_number(*bore_diameter)
            ),
            ExportError::Step { what, source } => write!(f, "{what}: {source}"),
            ExportError::Field { field, reason } => write!(f, "{field}: {reason}"),
            ExportError::Part { what, source } => write!(f, "{what}: {source}"),
            ExportError::Plot { name, source } => write!(f, "plot {name}: {source}"),
            ExportError::InvalidArgument(m) => write!(f, "invalid argument: {m}"),
            ExportError::InvalidDrawing(m) => write!(f, "invalid drawing: {m}"),
            ExportError::Io(path, e) => write!(f, "cannot write {path}: {e}"),
        }
    }
}

impl std::error::Error for ExportError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ExportError::Geometry(e) | ExportError::Step { source: e, .. } => Some(e),
            ExportError::Part { source, .. } => Some(source.as_ref()),
            ExportError::Plot { source, .. } => Some(source),
            ExportError::Io(_, e) => Some(e),
            _ => None,
        }
    }
}

impl From<GeometryError> for ExportError {
    fn from(e: GeometryError) -> Self {
        ExportError::Geometry(e)
    }
}
