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
    let chromium = match png {
        Some(dir) => Some(renderer(dir)?),
        None => None,
    };
    let ev = evaluate(&loaded, phase)?;
    let meta = ReportMeta {
        id: loaded.design_id(),
        name: loaded.spec.design.name.clone(),
        source: loaded.path.display().to_string(),
        limits: loaded.limits(),
        engine: loaded.engine(),
    };
    let report = design_report(&ev, &meta).map_err(|e| AppError(e.to_string()))?;
    let mut out = Outputs::new();
    out.add(output, report.html);
    if let (Some(dir), Some(chromium)) = (png, &chromium) {
        // The PNGs are rendered before anything is written and join the one output set.
        for (name, data) in render_pngs(chromium, &report.figures)? {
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

/// The headless Chromium that renders the PNGs (`CHROMIUM`, else `/usr/bin/chromium`), checked
/// before any work is done.
fn renderer(dir: &Path) -> Result<String, AppError> {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    if !Path::new(&chromium).is_file() {
        return Err(AppError(format!(
            "--png {}: no PNG renderer: {chromium} not found (install Debian's chromium, or set CHROMIUM)",
            dir.display()
        )));
    }
    Ok(chromium)
}

/// Renders each figure's SVG to PNG with headless Chromium in a private temporary directory;
/// returns the PNG files' names and bytes, in the figures' order.
///
/// One Chromium start per figure is most of a report's time (about 1.5 s each), so the figures
/// are rendered by one worker per core, each with its own browser profile (two browsers cannot
/// share one). The first failure in figure order is the error; nothing is written either way.
fn render_pngs(chromium: &str, figures: &[Figure]) -> Result<Vec<Png>, AppError> {
    let work = tempfile::tempdir().map_err(|e| AppError(format!("temporary directory: {e}")))?;
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 4)
        .min(figures.len().max(1));
    let chunk = figures.len().div_ceil(workers).max(1);
    let results: Vec<Result<Vec<Png>, AppError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = figures
            .chunks(chunk)
            .enumerate()
            .map(|(k, part)| {
                let dir = work.path();
                scope.spawn(move || {
                    let profile = dir.join(format!("profile-{k}"));
                    part.iter()
                        .map(|f| render_png(chromium, dir, &profile, f))
                        .collect::<Result<Vec<_>, _>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(AppError("--png: a render worker panicked".into())))
            })
            .collect()
    });
    let mut pngs = Vec::with_capacity(figures.len());
    for part in results {
        pngs.extend(part?);
    }
    Ok(pngs)
}

/// A rendered figure: its PNG file name and bytes.
type Png = (String, Vec<u8>);

/// Renders one figure (see [`render_pngs`]).
fn render_png(chromium: &str, dir: &Path, profile: &Path, f: &Figure) -> Result<Png, AppError> {
    let svg = dir.join(format!("{}.svg", f.name));
    let png = dir.join(format!("{}.png", f.name));
    std::fs::write(&svg, &f.svg).map_err(|e| AppError(format!("{}: {e}", svg.display())))?;
    let status = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--no-first-run",
            "--disable-background-networking",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--window-size={},{}", f.width, f.height))
        .arg(format!("--screenshot={}", png.display()))
        .arg(format!("file://{}", svg.display()))
        .output()
        .map_err(|e| AppError(format!("{chromium}: {e}")))?;
    let data = std::fs::read(&png)
        .ok()
        .filter(|d| d.starts_with(b"\x89PNG"));
    match data {
        Some(d) if status.status.success() => Ok((format!("{}.png", f.name), d)),
        _ => Err(AppError(format!(
            "--png: {chromium} could not render figure {}: {} (nothing was written)",
            f.name,
            String::from_utf8_lossy(&status.stderr)
                .lines()
                .last()
                .unwrap_or("")
        ))),
    }
}
