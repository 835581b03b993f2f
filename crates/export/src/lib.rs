//! File formats of hvvt: CSV tables, DXF and SVG part drawings, plots and the HTML report.
//!
//! Architecture invariant: only this crate knows file formats; it renders what the libraries
//! computed (designs, runs, evaluations, comparisons) and solves nothing itself.

pub mod checks;
pub mod comparison;
pub mod design_files;
pub mod design_report;
pub mod dxf;
pub mod dxf_read;
pub mod dynamics;
pub mod engine;
mod error;
pub mod lift_tables;
pub mod loads;
pub mod number;
pub use error::ExportError;
pub mod part;
pub mod plot;
pub mod png;
pub mod quote;
pub mod report;
pub mod shop;
pub mod summary;
pub mod svg;
pub mod table;
pub mod tolerance;
pub mod windows;
