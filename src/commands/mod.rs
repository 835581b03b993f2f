//! One module per command. Each takes what the user gave (the spec, the flags), calls the
//! libraries and writes the outputs; none imports another command or the dispatcher. What two
//! commands share (the synthesis output set of `synth` and `demo`, the evaluation of `check`
//! and `report`) stands here.

pub mod check;
pub mod compare;
pub mod demo;
pub mod export;
pub mod loads;
pub mod optimise;
pub mod report;
pub mod simulate;
pub mod synth;

use crate::error::AppError;
use crate::settings::{drawing_settings, limits_phase_arg, SimSettings};
use crate::spec::Loaded;
use hvvt_export::design_files::{design_tables, drawings};
use hvvt_export::summary::synthesis_notes;
use hvvt_export::table::Outputs;
use hvvt_export::ExportError;
use hvvt_kinematics::Evaluation;
use hvvt_synthesis::Design;
use std::path::Path;

/// An export error as a message: located in the spec where it names a field.
pub(crate) fn export_error(loaded: &Loaded, e: ExportError) -> AppError {
    match e {
        ExportError::Field { field, reason } => AppError::from(loaded.error(field, reason)),
        e => AppError(e.to_string()),
    }
}

/// Adds the synthesis outputs of `design` (tables, `layout.json`, drawings at the spec's
/// export settings) under `dir`; returns the drawings' fit lines.
///
/// # Errors
///
/// As [`design_tables`] and [`drawings`], located in the spec.
pub(crate) fn add_design_outputs(
    loaded: &Loaded,
    design: &Design,
    dir: &Path,
    out: &mut Outputs,
) -> Result<Vec<String>, AppError> {
    let step = loaded.spec.synthesis.step.to_radians();
    let tables = design_tables(design, &loaded.design_id(), &loaded.spec.design.name, step)
        .map_err(|e| export_error(loaded, e))?;
    let opts = drawing_settings(loaded, None, None, false, None)?;
    let parts = drawings(design, &opts).map_err(|e| export_error(loaded, e))?;
    for (name, data) in tables.into_iter().chain(parts.files) {
        out.add(dir.join(name), data);
    }
    Ok(parts.fits)
}

/// Prints the synthesis notes (derived values, warnings) to stderr.
pub(crate) fn print_notes(design: &Design) {
    for line in synthesis_notes(design) {
        eprintln!("{line}");
    }
}

/// Synthesises, simulates and checks the design at `phase` (a `--phase` argument) or over the
/// limits' phase range (`limits.phase`, else `simulation.phase`); with `[loads]` also the
/// loads over `loads.speed` and their rows.
///
/// # Errors
///
/// Bad settings, a failed synthesis or solve.
pub(crate) fn evaluate(loaded: &Loaded, phase: Option<&str>) -> Result<Evaluation, AppError> {
    let phase = phase
        .map(str::to_string)
        .or_else(|| limits_phase_arg(loaded));
    let settings = SimSettings::resolve(loaded, phase.as_deref(), None, None)?;
    let loads = loaded.loads()?;
    let design = loaded.synthesize()?;
    let mut ev = Evaluation::evaluate(
        design,
        settings.phases_deg,
        settings.options,
        &loaded.limits(),
        &loaded.outlines(),
    )?;
    if let Some(l) = loads {
        ev.add_loads(&l.input, &l.limits).map_err(|e| match e {
            e @ hvvt_kinematics::KinematicsError::Loads { .. } => {
                AppError::from(loaded.loads_error(e))
            }
            e => AppError::from(e),
        })?;
    }
    Ok(ev)
}
