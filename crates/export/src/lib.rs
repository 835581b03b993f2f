//! File formats of hvvt: CSV tables, DXF and SVG part drawings, plots and the HTML report.
//!
//! Architecture invariant: only this crate knows file formats; it computes no kinematics.

pub mod dxf;
mod error;
pub use error::ExportError;
pub mod part;
pub mod plot;
pub mod report;
pub mod svg;
pub mod table;
