//! `hvvt windows`: the phase windows of a design, found from the design itself
//! ([`phase_windows`]): where the main event stays unchanged, where each other event runs from
//! full lift to zero, where unwanted lift appears; with the `simulation.phase` ranges a
//! profile can take from them.

use super::kin_error;
use crate::error::AppError;
use crate::settings::SimSettings;
use crate::spec::Loaded;
use hvvt_export::windows::{windows_json, windows_text};
use hvvt_kinematics::{phase_windows, KinematicsError, Mechanism, RunOptions, WindowOptions};
use std::path::Path;
use std::process::ExitCode;

/// Edge tolerance of every window, degrees of phase: 10 bisections per 10° coarse step.
pub const EDGE_TOLERANCE_DEG: f64 = 0.01;

/// Default `--tolerance`, mm: the main event unchanged within 1 µm; another event full within
/// 1 µm of its largest lift, zero below 1 µm.
pub const DEFAULT_TOLERANCE_MM: f64 = 0.001;

/// The flags of `hvvt windows`.
pub struct Flags<'a> {
    /// `--phase FROM:TO[:STEP]`: the range searched and its coarse step.
    pub phase: Option<&'a str>,
    /// `--tolerance`, mm.
    pub tolerance: Option<f64>,
    /// `--reference`, degrees.
    pub reference: Option<f64>,
    /// `--json`.
    pub json: bool,
}

/// Runs `hvvt windows SPEC`.
///
/// # Errors
///
/// Bad input (a flag, the spec), a static eccentric, a range of one phase, a failed solve.
pub fn run(spec: &Path, flags: &Flags) -> Result<ExitCode, AppError> {
    let loaded = Loaded::read(spec)?;
    let tol = flags.tolerance.unwrap_or(DEFAULT_TOLERANCE_MM);
    if !(tol.is_finite() && tol > 0.0 && tol <= 1.0) {
        return Err(AppError(format!(
            "--tolerance {tol:?}: must be a lift tolerance in (0, 1] mm"
        )));
    }
    if loaded.is_static() {
        return Err(AppError::from(loaded.error(
            "eccentric.control",
            "a static eccentric has no phase: `hvvt windows` finds phase windows of a rotating eccentric",
        )));
    }
    let settings = SimSettings::resolve(&loaded, flags.phase, None, None)?;
    let phases = &settings.phases_deg;
    let (Some(&a), Some(&b)) = (phases.first(), phases.last()) else {
        return Err(AppError("no phase to search".into()));
    };
    if phases.len() < 2 || !(b > a) {
        let what = "the windows need a phase range FROM:TO[:STEP] with FROM < TO";
        return Err(match flags.phase {
            Some(p) => AppError(format!("--phase {p}: {what}")),
            None => AppError::from(loaded.error("simulation.phase", what)),
        });
    }
    let reference = flags.reference.unwrap_or(a);
    if !(reference >= a && reference <= b) {
        return Err(AppError(format!(
            "--reference {reference:?}: must be a phase within the range searched, {a}°..{b}°"
        )));
    }
    let design = loaded.synthesize()?;
    let mech = Mechanism::from_design(&design);
    let options = WindowOptions {
        range_deg: (a, b),
        coarse_step_deg: phases[1] - phases[0],
        tolerance_deg: EDGE_TOLERANCE_DEG,
        reference_deg: reference,
        main_tolerance_mm: tol,
        lift_tolerance_mm: tol,
        unwanted_limit_mm: loaded.spec.limits.unwanted_lift,
        run: RunOptions {
            event: design.event_window(),
            ..settings.options
        },
    };
    let w = phase_windows(&mech, &options).map_err(|e| match e {
        // The one option a user sets that the design itself can make unusable: say which
        // flag or field chose the reference and what to do.
        KinematicsError::Option {
            field: "reference_deg",
            reason,
        } => {
            let hint = "take a phase where the main event opens";
            match (flags.reference, flags.phase) {
                (Some(r), _) => AppError(format!("--reference {r}: {reason}; {hint}")),
                (None, Some(p)) => AppError(format!(
                    "--phase {p}: its first phase {a}° is the default reference, and {reason}; \
                     {hint} with --reference"
                )),
                (None, None) => AppError::from(loaded.error(
                    "simulation.phase",
                    format!(
                        "its first phase {a}° is `hvvt windows`' default reference, and {reason}; \
                         {hint} with --reference"
                    ),
                )),
            }
        }
        e => kin_error(&loaded, e),
    })?;
    let id = loaded.design_id();
    if flags.json {
        outln!("{}", windows_json(&id, &w, &options));
    } else {
        out!("{}", windows_text(&id, &w, &options));
    }
    Ok(ExitCode::SUCCESS)
}
