//! Plane geometry for hvvt: points and rigid motions, circles, splines, polar and parametric
//! curves, curvature, offsets and envelopes, and root finders.
//!
//! Architecture invariant: this crate knows nothing about cams, levers or valves. Lengths are
//! in millimetres, angles in radians, counter-clockwise positive, y up.

pub mod arcfit;
mod circle;
mod curve;
mod error;
mod point;
pub mod roots;
pub mod section;
mod spline;

pub use circle::{Circle, CircleMeet};
pub use curve::{
    chord_points, curvature_polar, ChordPoint, Offset, ParamCurve, PolarCurve, SplineCurve,
};
pub use error::GeometryError;
pub use point::{wrap_angle, Point, Rigid, Rot, Vec2};
pub use roots::Root;
pub use section::{MassProperties, Moments};
pub use spline::{CubicSpline, Ends, Jet};
