//! `hvvt loads`: the kinetostatics of docs/loads.md at every phase and speed asked for — a summary
//! per phase and speed, and one CSV per run (cam angle; every force, stress and torque).

use crate::error::{commit, AppError};
use crate::settings::SimSettings;
use crate::spec::Loaded;
use crate::spec_loads::speed_range;
use hvvt_export::loads::{run_file_name, run_table, summary_json, summary_text};
use hvvt_export::table::Outputs;
use hvvt_kinematics::loads::LoadsFamily;
use hvvt_kinematics::{Mechanism, Swept};
use std::path::Path;
use std::process::ExitCode;

/// The flags of `hvvt loads`.
pub struct Flags<'a> {
    /// `--rpm`: `N` or `A:B:S` (cam rpm).
    pub rpm: Option<&'a str>,
    /// `--phase` / `--control`.
    pub phase: Option<&'a str>,
    /// `--json`.
    pub json: bool,
}

/// `3000`, `1000:3000` (step 250) or `1000:3000:500`, cam rpm.
fn parse_rpm(s: &str) -> Result<Vec<f64>, String> {
    let nums: Result<Vec<f64>, _> = s.split(':').map(|x| x.trim().parse::<f64>()).collect();
    let nums = nums.map_err(|_| "expected cam rpm as N, FROM:TO or FROM:TO:STEP".to_string())?;
    match nums.as_slice() {
        [n] => speed_range(*n, *n, 1.0),
        [a, b] => speed_range(*a, *b, crate::spec_loads::DEFAULT_SPEED_STEP),
        [a, b, st] => speed_range(*a, *b, *st),
        _ => Err("expected cam rpm as N, FROM:TO or FROM:TO:STEP".into()),
    }
}

/// Runs `hvvt loads SPEC [--rpm …] [--phase …] -o DIR [--json]`.
///
/// # Errors
///
/// A spec without `[loads]`, bad input (located), a failed synthesis or solve, a write failure
/// (nothing is written then).
pub fn run(spec: &Path, output: &Path, flags: &Flags) -> Result<ExitCode, AppError> {
    let loaded = Loaded::read(spec)?;
    let Some(loads) = loaded.loads()? else {
        return Err(AppError(format!(
            "{}: loads: the spec has no [loads] section (masses, springs, widths; docs/spec.md)",
            loaded.path.display()
        )));
    };
    super::print_lever_source(&loads);
    let speeds = match flags.rpm {
        Some(r) => parse_rpm(r).map_err(|e| AppError(format!("--rpm {r}: {e}")))?,
        None => vec![loads.top_speed()],
    };
    let settings = SimSettings::resolve(&loaded, flags.phase, None, None)?;
    let design = loaded.synthesize()?;
    // An undercut contour has a cusp where the Hertz stress is infinite: refused here as at
    // synth and export (located, with the smallest radius), not written into the run CSVs.
    super::refuse_undercut(&loaded, &design)?;
    let mech = Mechanism::from_design(&design);
    let fam = LoadsFamily::compute(
        &mech,
        &loads.input,
        &settings.phases_deg,
        settings.options.step,
        &speeds,
    )
    .map_err(|e| match e {
        hvvt_kinematics::KinematicsError::Option {
            field: "rpm",
            reason,
        } => AppError(format!("--rpm: {reason}")),
        e @ hvvt_kinematics::KinematicsError::Loads { .. } => AppError::from(loaded.loads_error(e)),
        e => AppError::from(e),
    })?;
    let swept = Swept::of(&mech);
    let mut out = Outputs::new();
    for (run, p) in fam.runs.iter().zip(&fam.phases_deg) {
        for &rpm in &fam.speeds_rpm {
            let sweep = run.at_speed(rpm);
            out.add(
                output.join(run_file_name(swept, *p, rpm)),
                run_table(run, &sweep).to_csv(),
            );
        }
    }
    let text = summary_text(&fam, swept);
    let json = summary_json(&fam, swept);
    out.add(output.join("loads.txt"), text.clone());
    out.add(output.join("loads.json"), json.clone());
    let written = commit(out)?;
    if flags.json {
        outln!("{json}");
    } else {
        out!("{text}");
        outln!("wrote {written} files to {}", output.display());
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpm_parses() {
        assert_eq!(parse_rpm("3000").unwrap(), vec![3000.0]);
        assert_eq!(
            parse_rpm("1000:3000:1000").unwrap(),
            vec![1000.0, 2000.0, 3000.0]
        );
        assert!(parse_rpm("fast").is_err());
        assert!(parse_rpm("-5").is_err());
    }
}
