//! `hvvt engine`: the gas exchange of one cylinder driven by the designed lift, per phase
//! (docs/engine.md): trapped mass, residual gas, volumetric efficiency, mean effective
//! pressures, with the load target met by the intake pressure; a CSV of each periodic cycle,
//! JSON, and the charts.

use crate::error::{commit, AppError};
use crate::settings::SimSettings;
use crate::spec::Loaded;
use hvvt_engine::{run_all, window, LiftCurve};
use hvvt_export::engine::{
    charts, summary_json, summary_text, trace_file_name, trace_table, RESIDUAL_WINDOW_FROM,
};
use hvvt_export::table::{to_json, Outputs};
use hvvt_kinematics::lift_table::LiftTable;
use hvvt_kinematics::{simulate_family, Mechanism};
use std::path::Path;
use std::process::ExitCode;

/// Runs `hvvt engine SPEC [--phase P] [-o DIR] [--json]`.
///
/// # Errors
///
/// Bad input (the spec, `[engine]`, the other side's lift table, `--phase`), a design that
/// cannot trap a charge, a load target out of reach, a failed cycle, a write failure (nothing
/// is written then).
pub fn run(
    spec: &Path,
    phase: Option<&str>,
    output: &Path,
    json: bool,
) -> Result<ExitCode, AppError> {
    let loaded = Loaded::read(spec)?;
    let setup = loaded.engine_setup()?;
    let timing = loaded
        .engine()
        .ok_or_else(|| AppError("engine: missing [engine]".into()))?;
    let settings = SimSettings::resolve(&loaded, phase, None, None)?;
    let design = loaded.synthesize()?;
    let mech = Mechanism::from_design(&design);
    let runs = simulate_family(&design, &mech, &settings.phases_deg, &settings.options)?;
    let side = if setup.drives_intake {
        "intake"
    } else {
        "exhaust"
    };
    let mut points = Vec::with_capacity(runs.len());
    for r in &runs {
        let table = LiftTable::from_run(r, &[], Some(&timing))?;
        let lift = LiftCurve::new(
            &format!("engine.{side} lift at phase {}°", table.phase_deg),
            table.crank_deg,
            table.lift.iter().map(|l| l * 1e-3).collect(),
        )
        .map_err(|e| AppError(e.to_string()))?;
        points.push((table.phase_deg, setup.with_lift(lift)));
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let results = run_all(&points, &setup.solver, setup.load, threads).map_err(|(label, e)| {
        AppError(format!("{}: phase {label}°: {e}", loaded.locate("engine")))
    })?;
    let labels: Vec<f64> = results.iter().map(|p| p.label).collect();
    let residual: Vec<f64> = results.iter().map(|p| p.cycle.residual_fraction).collect();
    let win = window(&labels, &residual, RESIDUAL_WINDOW_FROM);
    let mut out = Outputs::new();
    for p in &results {
        out.add(
            output.join(trace_file_name(p.label)),
            trace_table(p).to_csv(),
        );
    }
    let doc = summary_json(&results, win.as_ref());
    let text = to_json(&doc).map_err(|e| AppError(format!("engine.json: {e}")))?;
    out.add(output.join("engine.json"), format!("{text}\n"));
    for (name, svg) in charts(&results, win.as_ref()).map_err(|e| AppError(e.to_string()))? {
        out.add(output.join(name), svg);
    }
    commit(out)?;
    if json {
        outln!("{text}");
    } else {
        out!("{}", summary_text(&results, win.as_ref()));
    }
    Ok(ExitCode::SUCCESS)
}
