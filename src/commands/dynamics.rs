//! `hvvt dynamics`: the lumped-mass valve-train dynamics (docs/dynamics.md) at every phase and
//! speed asked for — a summary per phase and speed, and one CSV per run.

use crate::error::{commit, AppError};
use crate::settings::SimSettings;
use crate::spec::Loaded;
use crate::spec_loads::speed_range;
use hvvt_export::dynamics::{run_file_name, run_table, summary_json, summary_text};
use hvvt_export::table::Outputs;
use hvvt_kinematics::dynamics::{Dynamics, DynamicsFamily};
use hvvt_kinematics::loads::Kinetostatics;
use hvvt_kinematics::{KinematicsError, Mechanism, Swept};
use std::path::Path;
use std::process::ExitCode;

/// The flags of `hvvt dynamics`.
pub struct Flags<'a> {
    /// `--rpm`: `N`, `A:B` or `A:B:S` (cam rpm).
    pub rpm: Option<&'a str>,
    /// `--phase` / `--control`.
    pub phase: Option<&'a str>,
    /// `--json`.
    pub json: bool,
}

/// `2500`, `500:2500` (step 250) or `500:2500:500`, cam rpm, every speed positive and at most
/// [`crate::spec_dynamics::MAX_DYNAMICS_SPEEDS`] of them.
fn parse_rpm(s: &str) -> Result<Vec<f64>, String> {
    let nums: Result<Vec<f64>, _> = s.split(':').map(|x| x.trim().parse::<f64>()).collect();
    let form = "expected cam rpm as N, FROM:TO or FROM:TO:STEP";
    let nums = nums.map_err(|_| form.to_string())?;
    let v = match nums.as_slice() {
        [n] => speed_range(*n, *n, 1.0),
        [a, b] => speed_range(*a, *b, crate::spec_loads::DEFAULT_SPEED_STEP),
        [a, b, st] => speed_range(*a, *b, *st),
        _ => Err(form.into()),
    }?;
    if v.iter()
        .any(|&x| !(x > 0.0 && x <= crate::spec_dynamics::MAX_DYNAMICS_RPM))
    {
        return Err(format!(
            "the dynamics needs cam speeds in (0, {}] rpm",
            crate::spec_dynamics::MAX_DYNAMICS_RPM
        ));
    }
    if v.len() > crate::spec_dynamics::MAX_DYNAMICS_SPEEDS {
        return Err(format!(
            "{} speeds: at most {} (each is a periodic integration)",
            v.len(),
            crate::spec_dynamics::MAX_DYNAMICS_SPEEDS
        ));
    }
    Ok(v)
}

/// Runs `hvvt dynamics SPEC [--rpm …] [--phase …] -o DIR [--json]`.
///
/// # Errors
///
/// A spec without `[loads]`, bad input (located), a failed synthesis, solve or run, a write
/// failure (nothing is written then).
pub fn run(spec: &Path, output: &Path, flags: &Flags) -> Result<ExitCode, AppError> {
    let loaded = Loaded::read(spec)?;
    let Some(loads) = loaded.loads()? else {
        return Err(AppError(format!(
            "{}: loads.valve: missing: the dynamics needs the spec's [loads] section (masses, \
             spring, contact widths; docs/spec.md)",
            loaded.path.display()
        )));
    };
    super::print_lever_source(&loads);
    let dynamics = loaded.dynamics(&loads.limits.speeds_rpm)?;
    let speeds = match flags.rpm {
        Some(r) => parse_rpm(r).map_err(|e| AppError(format!("--rpm {r}: {e}")))?,
        None => dynamics.limits.speeds_rpm.clone(),
    };
    let settings = SimSettings::resolve(&loaded, flags.phase, None, None)?;
    let design = loaded.synthesize()?;
    let mech = Mechanism::from_design(&design);
    let located = |e: KinematicsError| match e {
        KinematicsError::Option {
            field: "rpm",
            reason,
        } => AppError(format!("--rpm: {reason}")),
        e @ KinematicsError::Loads { .. } => AppError::from(loaded.loads_error(e)),
        e @ KinematicsError::Dynamics { .. } => AppError::from(loaded.dynamics_error(e)),
        e => AppError::from(e),
    };
    let ks = Kinetostatics::new(&mech, &loads.input).map_err(located)?;
    let dyn_model = Dynamics::new(ks, dynamics.input).map_err(located)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let fam = DynamicsFamily::compute(
        &dyn_model,
        &settings.phases_deg,
        &speeds,
        settings.options.threshold,
        threads,
    )
    .map_err(located)?;
    let swept = Swept::of(&mech);
    let mut out = Outputs::new();
    for (p, runs) in fam.phases_deg.iter().zip(&fam.runs) {
        for r in runs {
            out.add(
                output.join(run_file_name(swept, *p, r.rpm)),
                run_table(r).to_csv(),
            );
        }
    }
    let surge = dyn_model.surge_frequencies().first().copied();
    let text = summary_text(&fam, swept, surge);
    let json = summary_json(&fam, swept, surge);
    out.add(output.join("dynamics.txt"), text.clone());
    out.add(output.join("dynamics.json"), json.clone());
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
        assert_eq!(parse_rpm("2500").unwrap(), vec![2500.0]);
        assert_eq!(
            parse_rpm("500:1500:500").unwrap(),
            vec![500.0, 1000.0, 1500.0]
        );
        assert!(parse_rpm("0").is_err());
        assert!(parse_rpm("1:100000:1").is_err());
        assert!(parse_rpm("fast").is_err());
    }
}
