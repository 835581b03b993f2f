//! `hvvt report`: the self-contained HTML report.

use crate::app::AppError;
use crate::spec::Loaded;
use std::path::Path;
use std::process::ExitCode;

/// Writes the report.
pub fn run(
    _loaded: &Loaded,
    _phase: Option<&str>,
    _output: &Path,
    _png: Option<&Path>,
) -> Result<ExitCode, AppError> {
    Err(AppError("hvvt report is not implemented yet".into()))
}
