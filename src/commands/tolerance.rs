//! `hvvt tolerance`: the tolerance study of a design (docs/tolerances.md) — per phase the
//! sensitivities, the worst-case and RSS stacks and a seeded Monte Carlo population; the
//! smallest lift of the range called out; the tolerances that hold the requested spread there.

use super::kin_error;
use crate::error::{commit, AppError};
use crate::settings::SimSettings;
use crate::spec::Loaded;
use crate::spec_tolerance::{MAX_SAMPLES, MAX_SAMPLE_RUNS};
use hvvt_export::design_files::drawings;
use hvvt_export::table::Outputs;
use hvvt_export::tolerance::{
    drawing_notes, sensitivity_csv, spread_svg, stacks_csv, tolerance_json, tolerance_text,
};
use hvvt_kinematics::Mechanism;
use hvvt_tolerance::{FigureOptions, Nominal, StudyOptions, ToleranceError};
use std::path::Path;
use std::process::ExitCode;

/// The flags of `hvvt tolerance`.
pub struct Flags<'a> {
    /// `--phase` / `--control`.
    pub phase: Option<&'a str>,
    /// `--samples`.
    pub samples: Option<usize>,
    /// `--seed`.
    pub seed: Option<u64>,
    /// `--spread`, ± percent.
    pub spread: Option<f64>,
    /// `--dxf DIR`: also the drawings, with the allocation's profile tolerances in their notes.
    pub dxf: Option<&'a Path>,
    /// `--json`.
    pub json: bool,
}

/// Runs `hvvt tolerance SPEC [--phase …] [--samples N] [--seed S] [--spread PCT] -o DIR`.
///
/// # Errors
///
/// Bad input (a flag, the spec, located), a failed synthesis, a nominal or allocated assembly
/// that cannot be solved, a write failure (nothing is written then).
pub fn run(spec: &Path, output: &Path, flags: &Flags) -> Result<ExitCode, AppError> {
    let loaded = Loaded::read(spec)?;
    let tol = loaded.tolerances()?;
    let samples = flags.samples.unwrap_or(tol.samples);
    if samples == 1 || samples > MAX_SAMPLES {
        return Err(AppError(format!(
            "--samples {samples}: must be 0 (no Monte Carlo) or lie in 2..={MAX_SAMPLES}"
        )));
    }
    let spread = flags.spread.unwrap_or(tol.spread_percent);
    if !(spread.is_finite() && spread > 0.0 && spread < 100.0) {
        return Err(AppError(format!(
            "--spread {spread}: must be a ± percent of the lift in (0, 100)"
        )));
    }
    let settings = SimSettings::resolve(&loaded, flags.phase, None, None)?;
    let phases = &settings.phases_deg;
    // Every phase samples once for its population and the smallest once more for the check.
    if samples * (phases.len() + 1) > MAX_SAMPLE_RUNS {
        return Err(AppError(format!(
            "{samples} samples × {} phases (+1 for the allocation's check): more than \
             {MAX_SAMPLE_RUNS} assembly runs; fewer phases (--phase) or samples (--samples)",
            phases.len()
        )));
    }
    let design = loaded.synthesize()?;
    let nominal = Nominal {
        mechanism: Mechanism::from_design(&design),
        lash: tol.nominal_lash,
    };
    let opts = StudyOptions {
        figures: FigureOptions::default(),
        samples,
        seed: flags.seed.unwrap_or(tol.seed),
    };
    let report = hvvt_tolerance::study(&nominal, &tol.tolerances, phases, spread / 100.0, &opts)
        .map_err(|e| match e {
            ToleranceError::Kinematics(k) => kin_error(&loaded, k),
            e => AppError(format!("{}: {e}", loaded.path.display())),
        })?;
    let id = loaded.design_id();
    let text = tolerance_text(&id, &report, &tol.given);
    let json = tolerance_json(&id, &report);
    let svg = spread_svg(&id, &report).map_err(|e| AppError(e.to_string()))?;
    let mut out = Outputs::new();
    out.add(output.join("tolerance.txt"), text.clone());
    out.add(output.join("tolerance.json"), json.clone());
    out.add(
        output.join("tolerance_sensitivity.csv"),
        sensitivity_csv(&report),
    );
    out.add(output.join("tolerance_stacks.csv"), stacks_csv(&report));
    out.add(output.join("tolerance_spread.svg"), svg);
    if let Some(dir) = flags.dxf {
        super::refuse_undercut(&loaded, &design)?;
        let mut opts = crate::settings::drawing_settings(&loaded, None, None, false, None)?;
        opts.part_notes = drawing_notes(&report).to_vec();
        let parts = drawings(&design, &opts).map_err(|e| super::export_error(&loaded, e))?;
        for (name, data) in parts.files {
            out.add(dir.join(name), data);
        }
    }
    let written = commit(out)?;
    if flags.json {
        outln!("{json}");
    } else {
        out!("{text}");
        outln!("wrote {written} files to {}", output.display());
    }
    Ok(ExitCode::SUCCESS)
}
