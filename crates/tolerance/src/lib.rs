//! Tolerance analysis of an HVVT valve train (docs/tolerances.md): the parts are cut to the
//! nominal synthesised contours; a tolerance moves an assembled dimension (a shaft, pivot or
//! guide centre, the guide radius, the assembly angle between the shafts, the lash) or offsets
//! a contour along its normal (a profile or a roller radius) while the contours stay as cut;
//! the valve lift then comes from the forward solve of that assembly.
//!
//! Per phase: the sensitivities of maximum lift, opening, closing and duration at 0.3 and 1 mm
//! to every dimension, the worst-case and RSS stacks, a seeded Monte Carlo population on every
//! core, and the inverse — the tolerances, scaled together, that hold a requested lift spread.
//!
//! It sits in its own crate above `hvvt-kinematics` because it needs the forward solve
//! (kinematics) and the synthesised parts (synthesis) together, and because its Monte Carlo
//! brings rayon and a portable random stream that the solver crates do not need.
//!
//! Architecture invariant: computes, never formats; no I/O.

pub mod assembly;
pub mod dims;
mod error;
pub mod study;

pub use assembly::{Assembly, FigureOptions, Figures, Nominal, Output, Phase, OUTPUTS, THRESHOLDS};
pub use dims::{Deviation, Dim, Tolerances, DIMS};
pub use error::ToleranceError;
pub use study::{
    allocate, figures, monte_carlo, sensitivity, slope, stacks, study, study_phase, Allocation,
    PhaseStudy, Population, Report, Sensitivity, Spread, Stack, StudyOptions,
};

#[cfg(test)]
mod tests;
