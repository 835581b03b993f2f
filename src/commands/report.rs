//! `hvvt report`: the self-contained HTML report, and with `--png` its figures.

use super::evaluate;
use crate::error::{commit, AppError};
use crate::spec::Loaded;
use hvvt_export::design_report::{design_report, Figure, ReportMeta};
use hvvt_export::table::Outputs;
use std::path::Path;
use std::process::{Command, ExitCode};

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
    };
    let report = design_report(&ev, &meta).map_err(|e| AppError(e.to_string()))?;
    let mut out = Outputs::new();
    out.add(output, report.html);
    if let Some(dir) = png {
        for f in &report.figures {
            out.add(dir.join(format!("{}.svg", f.name)), f.svg.clone());
        }
    }
    commit(out)?;
    println!("wrote {}", output.display());
    if let Some(dir) = png {
        write_pngs(dir, &report.figures)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Screenshots each figure's SVG (already written to `dir`) with headless Chromium.
fn write_pngs(dir: &Path, figures: &[Figure]) -> Result<(), AppError> {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    if !Path::new(&chromium).exists() {
        eprintln!(
            "note: no PNGs: {chromium} not found (install Debian's chromium, or set CHROMIUM); the SVGs are in {}",
            dir.display()
        );
        return Ok(());
    }
    let profile = tempfile::tempdir().map_err(|e| AppError(format!("temporary profile: {e}")))?;
    let abs =
        std::fs::canonicalize(dir).map_err(|e| AppError(format!("{}: {e}", dir.display())))?;
    for f in figures {
        let svg = abs.join(format!("{}.svg", f.name));
        let png = abs.join(format!("{}.png", f.name));
        let status = Command::new(&chromium)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--hide-scrollbars",
                "--no-first-run",
                "--disable-background-networking",
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg(format!("--window-size={},{}", f.width, f.height))
            .arg(format!("--screenshot={}", png.display()))
            .arg(format!("file://{}", svg.display()))
            .output()
            .map_err(|e| AppError(format!("{chromium}: {e}")))?;
        if !status.status.success() || !png.exists() {
            return Err(AppError(format!(
                "{chromium} could not render {}: {}",
                svg.display(),
                String::from_utf8_lossy(&status.stderr)
                    .lines()
                    .last()
                    .unwrap_or("")
            )));
        }
    }
    println!("wrote {} PNGs to {}", figures.len(), dir.display());
    Ok(())
}
