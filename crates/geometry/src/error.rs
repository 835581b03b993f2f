//! The one error type of the geometry crate.

use std::fmt;

/// What went wrong in a geometric construction or an iterative solve.
#[derive(Clone, Debug, PartialEq)]
pub enum GeometryError {
    /// Two circles that were required to meet do not.
    CirclesDoNotMeet {
        /// Distance between the centres, mm.
        distance: f64,
        /// First radius, mm.
        r1: f64,
        /// Second radius, mm.
        r2: f64,
    },
    /// An iterative solver did not reach its tolerance.
    NoConvergence {
        /// The hint the solve started from.
        hint: f64,
        /// The last iterate.
        last: f64,
        /// The residual at the last iterate (units of the solved function).
        residual: f64,
        /// Iterations spent.
        iterations: usize,
    },
    /// A bracketing solver was given an interval whose ends have the same sign.
    NotBracketed {
        /// Lower end.
        a: f64,
        /// Upper end.
        b: f64,
        /// Function value at `a`.
        fa: f64,
        /// Function value at `b`.
        fb: f64,
    },
    /// Knots of a spline that must increase strictly do not.
    KnotsNotIncreasing {
        /// Index of the first offending knot.
        index: usize,
    },
    /// Too few points for the construction.
    TooFewPoints {
        /// Points given.
        got: usize,
        /// Points needed.
        need: usize,
    },
    /// An input that must be finite and positive is not.
    InvalidArgument(&'static str),
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeometryError::CirclesDoNotMeet { distance, r1, r2 } => write!(
                f,
                "circles of radius {r1:.6} mm and {r2:.6} mm with centres {distance:.6} mm apart do not meet"
            ),
            GeometryError::NoConvergence { hint, last, residual, iterations } => write!(
                f,
                "solver did not converge from hint {hint:.9} after {iterations} iterations (last {last:.9}, residual {residual:.3e})"
            ),
            GeometryError::NotBracketed { a, b, fa, fb } => write!(
                f,
                "no sign change on [{a:.9}, {b:.9}] (f = {fa:.3e}, {fb:.3e})"
            ),
            GeometryError::KnotsNotIncreasing { index } => {
                write!(f, "knots do not increase strictly at index {index}")
            }
            GeometryError::TooFewPoints { got, need } => {
                write!(f, "{got} points given, at least {need} needed")
            }
            GeometryError::InvalidArgument(what) => write!(f, "invalid argument: {what}"),
        }
    }
}

impl std::error::Error for GeometryError {}
