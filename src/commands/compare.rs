//! `hvvt compare A.toml B.toml`: the families of two designs on the same axes (the paper's
//! Figure 13) — maximum lift against opening duration, closing acceleration against maximum
//! lift — and the durations at equal partial lift with their ratio.
//!
//! Each design sweeps its own family: the phase range (`simulation.phase`) of an HVVT design,
//! the control-angle range (`eccentric.control`) of a static eccentric (UniValve). Durations
//! are at each design's `simulation.threshold` (0.3 mm by default); the closing acceleration is
//! the largest acceleration from the maximum lift until the valve seats.

use crate::error::{commit, AppError};
use crate::settings::SimSettings;
use crate::spec::Loaded;
use hvvt_export::comparison::{charts, csv_table, json_text, table_text};
use hvvt_export::plot::render_svg;
use hvvt_export::table::Outputs;
use hvvt_kinematics::{simulate_family, Comparison, Family, Mechanism, Swept};
use std::path::Path;
use std::process::ExitCode;

/// Synthesises and simulates a spec over its own range (the phase range of an HVVT design, the
/// control-angle range of a static eccentric).
///
/// # Errors
///
/// Bad input or a failed synthesis or solve, located in the spec.
fn family(loaded: &Loaded) -> Result<Family, AppError> {
    let settings = SimSettings::resolve(loaded, None, None, None)?;
    let design = loaded.synthesize()?;
    let mech = Mechanism::from_design(&design);
    let runs = simulate_family(&design, &mech, &settings.phases_deg, &settings.options)?;
    Ok(Family::from_runs(
        loaded.path.display().to_string(),
        loaded.design_id(),
        Swept::of(&mech),
        settings.options.threshold,
        &runs,
    ))
}

/// Runs `hvvt compare`.
///
/// # Errors
///
/// Bad input (a spec, `--at-lift`), a failed synthesis or solve, or a write failure; nothing is
/// written then.
pub fn run(
    a: &Path,
    b: &Path,
    output: &Path,
    json: bool,
    at_lift: f64,
) -> Result<ExitCode, AppError> {
    if !(at_lift.is_finite() && at_lift > 0.0) {
        return Err(AppError(format!(
            "--at-lift: {at_lift} mm must be a positive lift"
        )));
    }
    let la = Loaded::read(a)?;
    let lb = Loaded::read(b)?;
    let c = Comparison::new(family(&la)?, family(&lb)?, at_lift);
    let [ca, cb] = charts(&c, Some(la.spec.limits.acc_max));
    let mut out = Outputs::new();
    for (name, ch) in [
        ("compare_lift_duration.svg", &ca),
        ("compare_closing_acceleration.svg", &cb),
    ] {
        let svg = render_svg(ch, 900, 560).map_err(|e| AppError(format!("{name}: plot: {e}")))?;
        out.add(output.join(name), svg);
    }
    out.add(output.join("compare.csv"), csv_table(&c).to_csv());
    let text = table_text(&c);
    out.add(output.join("compare.txt"), text.clone());
    out.add(output.join("compare.json"), json_text(&c));
    let written = commit(out)?;
    if json {
        println!("{}", json_text(&c));
    } else {
        print!("{text}");
        println!("wrote {} files to {}", written, output.display());
    }
    Ok(ExitCode::SUCCESS)
}
