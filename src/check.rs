//! `hvvt check`: every limit of the spec, with value, limit, margin and where.

use crate::app::AppError;
use crate::spec::Loaded;
use serde::Deserialize;
use std::process::ExitCode;

/// The `[limits]` table of the spec.
#[derive(Debug, Default, Deserialize)]
pub struct LimitsSpec {}

/// Runs the check.
pub fn run(_loaded: &Loaded, _json: bool) -> Result<ExitCode, AppError> {
    Err(AppError("hvvt check is not implemented yet".into()))
}
