//! `hvvt engine`: the gas exchange of one cylinder driven by the designed lift, per phase
//! (docs/engine.md): trapped mass, residual gas, volumetric efficiency, mean effective
//! pressures, with the load target met by the intake pressure; a CSV of each periodic cycle,
//! JSON, and the charts.

use crate::error::{commit, AppError};
use crate::settings::SimSettings;
use crate::spec::Loaded;
use hvvt_engine::{run_all, window, LiftCurve};
use hvvt_export::engine::{
    charts, report_section, summary_json, summary_text, trace_file_name, trace_table,
    RESIDUAL_WINDOW_FROM,
};
use hvvt_export::report::Report;
use hvvt_export::table::{to_json, Outputs};
use hvvt_kinematics::lift_table::LiftTable;
use hvvt_kinematics::{simulate_family, Mechanism};
use std::path::Path;
use std::process::ExitCode;

/// The gas exchange at every phase of the sweep, the residual-gas window along it and the
/// engine's description for the text.
pub(crate) struct Study {
    pub results: Vec<hvvt_engine::OperatingPoint>,
    pub window: Option<hvvt_engine::Window>,
    pub note: String,
}

/// Runs the engine loop of `loaded` over `phase` (the spec's sweep by default).
///
/// # Errors
///
/// As [`run`], before anything is written.
pub(crate) fn study(loaded: &Loaded, phase: Option<&str>) -> Result<Study, AppError> {
    let setup = loaded.engine_setup()?;
    let timing = loaded
        .engine()
        .ok_or_else(|| AppError("engine: missing [engine]".into()))?;
    let settings = SimSettings::resolve(loaded, phase, None, None)?;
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
        AppError(format!(
            "{}: phase {label:.2}°: {e}",
            loaded.locate("engine")
        ))
    })?;
    let labels: Vec<f64> = results.iter().map(|p| p.label).collect();
    let residual: Vec<f64> = results.iter().map(|p| p.cycle.residual_fraction).collect();
    let window = window(&labels, &residual, RESIDUAL_WINDOW_FROM);
    let e = &setup.engine;
    let note = format!(
        "bore {:.1} mm, stroke {:.1} mm, con-rod {:.1} mm, compression ratio {}, {} rpm, exhaust \
         plenum {:.3} bar / {:.0} K, intake {:.0} K{}; the {} valves driven by this design.",
        e.cylinder.bore * 1e3,
        e.cylinder.stroke * 1e3,
        e.cylinder.con_rod * 1e3,
        e.cylinder.compression_ratio,
        e.rpm,
        e.exhaust_plenum.pressure / 1e5,
        e.exhaust_plenum.temperature,
        e.intake_plenum.temperature,
        match setup.load {
            Some((hvvt_engine::Load::Bmep(b), ..)) =>
                format!(", BMEP {} bar met by the intake pressure", b / 1e5),
            Some((hvvt_engine::Load::Imep(i), ..)) =>
                format!(", IMEP {} bar met by the intake pressure", i / 1e5),
            None => String::new(),
        },
        side
    );
    Ok(Study {
        results,
        window,
        note,
    })
}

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
    let Study {
        results,
        window: win,
        note,
    } = study(&loaded, phase)?;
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
    let section =
        report_section(&results, win.as_ref(), &note).map_err(|e| AppError(e.to_string()))?;
    let report = Report {
        title: format!("{}: engine loop", loaded.design_id()),
        sections: vec![section],
    };
    out.add(output.join("engine_report.html"), report.to_html());
    commit(out)?;
    if json {
        outln!("{text}");
    } else {
        out!("{}", summary_text(&results, win.as_ref()));
    }
    Ok(ExitCode::SUCCESS)
}
