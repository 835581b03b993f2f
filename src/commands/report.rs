//! `hvvt report`: the self-contained HTML report, and with `--png` its figures.

use super::evaluate;
use crate::error::{commit, AppError};
use crate::spec::Loaded;
use hvvt_export::design_report::{design_report, ReportMeta};
use hvvt_export::png::figures_to_png;
use hvvt_export::table::Outputs;
use std::path::Path;
use std::process::ExitCode;

/// Runs `hvvt report SPEC -o FILE [--png DIR]`.
///
/// # Errors
///
/// Bad settings, a failed synthesis or solve, an unwritable output.
pub fn run(
    spec: &Path,
    phase: Option<&str>,
    output: &Path,
    png: Option<&Path>,
) -> Result<ExitCode, AppError> {
    let loaded = Loaded::read(spec)?;
    let ev = evaluate(&loaded, phase)?;
    let meta = ReportMeta {
        id: loaded.design_id(),
        name: loaded.spec.design.name.clone(),
        source: loaded.path.display().to_string(),
        limits: loaded.limits(),
        engine: loaded.engine(),
        extra_sections: engine_section(&loaded, phase)?.into_iter().collect(),
    };
    let report = design_report(&ev, &meta).map_err(|e| AppError(e.to_string()))?;
    let mut out = Outputs::new();
    out.add(output, report.html);
    if let Some(dir) = png {
        // The PNGs are rendered in-process from the figures' SVG before anything is written,
        // and join the one output set.
        let pngs = figures_to_png(&report.figures).map_err(|e| {
            AppError(format!(
                "--png {}: {e} (nothing was written)",
                dir.display()
            ))
        })?;
        for (name, data) in pngs {
            out.add(dir.join(name), data);
        }
    }
    commit(out)?;
    outln!("wrote {}", output.display());
    if let Some(dir) = png {
        outln!("wrote {} PNGs to {}", report.figures.len(), dir.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The engine loop's section (docs/engine.md) when the spec describes the engine
/// (`[engine.cylinder]`), over the report's phases: the paper's Figure 15 in kind.
fn engine_section(
    loaded: &Loaded,
    phase: Option<&str>,
) -> Result<Option<hvvt_export::report::Section>, AppError> {
    if loaded
        .spec
        .engine
        .as_ref()
        .is_none_or(|e| e.cylinder.is_none())
    {
        return Ok(None);
    }
    let s = super::engine::study(loaded, phase)?;
    hvvt_export::engine::report_section(&s.results, s.window.as_ref(), &s.note)
        .map(Some)
        .map_err(|e| AppError(e.to_string()))
}
