//! One module per command. Each takes what the user gave (the spec, the flags), calls the
//! libraries and writes the outputs; none imports another command or the dispatcher. What two
//! commands share (the synthesis output set of `synth` and `demo`, the evaluation of `check`
//! and `report`) stands here.

/// `print!` to stdout through [`crate::error::write_stdout`]: a reader that went away
/// (`hvvt check … | head`) ends the output quietly instead of panicking; any other write error
/// is an error of the command.
macro_rules! out {
    ($($arg:tt)*) => {
        crate::error::write_stdout(format_args!($($arg)*))?
    };
}

/// [`out!`] with a newline.
macro_rules! outln {
    () => {
        crate::error::write_stdout(format_args!("\n"))?
    };
    ($($arg:tt)*) => {
        crate::error::write_stdout(format_args!("{}\n", format_args!($($arg)*)))?
    };
}

pub mod check;
pub mod compare;
pub mod compare_measured;
pub mod demo;
pub mod dynamics;
pub mod engine;
pub mod export;
pub mod inspect;
pub mod lift_table;
pub mod loads;
pub mod optimise;
pub mod pair;
pub mod report;
pub mod simulate;
pub mod synth;
pub mod tolerance;
pub mod windows;

use crate::error::AppError;
use crate::settings::{drawing_settings, SimSettings};
use crate::spec::Loaded;
use hvvt_export::design_files::{design_tables, drawings};
use hvvt_export::summary::synthesis_notes;
use hvvt_export::table::Outputs;
use hvvt_export::ExportError;
use hvvt_kinematics::{Evaluation, KinematicsError};
use hvvt_synthesis::Design;
use std::path::Path;

/// A kinematics error of an optimiser's candidate or of the spec's design, as a message: a
/// synthesis failure located in the spec.
pub(crate) fn kin_error(loaded: &Loaded, e: KinematicsError) -> AppError {
    match e {
        KinematicsError::Synthesis { source, .. } => {
            AppError::from(loaded.synthesis_error(&source))
        }
        e => AppError::from(e),
    }
}

/// An export error as a message: located in the spec where it names a field.
pub(crate) fn export_error(loaded: &Loaded, e: ExportError) -> AppError {
    match e {
        ExportError::Field { field, reason } => AppError::from(loaded.error(field, reason)),
        ExportError::Part {
            what: "lever drawing",
            source,
        } => AppError::from(loaded.error(
            "lever.axle_bore_diameter",
            format!("lever drawing: {source}"),
        )),
        // The contours were checked for undercut before the fit: what is left is a contour too
        // small or too sharp for the arc fit at this tolerance.
        ExportError::Step { what, source } if what.contains("arc fit") => {
            AppError::from(loaded.error(
                "export.tolerance",
                format!(
                    "{what}: {source} (the contour cannot be fitted with tangent arcs at {} mm: \
                     check the contour's size and curvature in `hvvt check`)",
                    loaded.spec.export.tolerance
                ),
            ))
        }
        ExportError::Step { what, source } if what.contains("points") => {
            AppError(format!("--point-spacing: {what}: {source}"))
        }
        e => AppError(format!("{}: {e}", loaded.path.display())),
    }
}

/// Adds the synthesis outputs of `design` (tables, `layout.json`, drawings at the spec's
/// export settings) under `dir`; returns the drawings' fit lines.
///
/// # Errors
///
/// As [`design_tables`] and [`drawings`], located in the spec.
pub(crate) fn add_design_outputs(
    loaded: &Loaded,
    design: &Design,
    dir: &Path,
    out: &mut Outputs,
) -> Result<Vec<String>, AppError> {
    refuse_undercut(loaded, design)?;
    let step = loaded.spec.synthesis.step.to_radians();
    let tables = design_tables(design, &loaded.design_id(), &loaded.spec.design.name, step)
        .map_err(|e| export_error(loaded, e))?;
    let opts = drawing_settings(loaded, None, None, false, None)?;
    let parts = drawings(design, &opts).map_err(|e| export_error(loaded, e))?;
    for (name, data) in tables.into_iter().chain(parts.files) {
        out.add(dir.join(name), data);
    }
    Ok(parts.fits)
}

/// Prints where the lever's mass properties come from, and their values, to stderr.
pub(crate) fn print_lever_source(loads: &crate::spec_loads::ResolvedLoads) {
    let b = &loads.input.lever;
    eprintln!(
        "lever mass {:.6} kg, centroid ({:.4}, {:.4}) mm, inertia {:.4} kg·mm² about it: from {}",
        b.mass, b.centroid.x, b.centroid.y, b.inertia, loads.lever_source
    );
}

/// Prints the synthesis notes (derived values, warnings) to stderr.
pub(crate) fn print_notes(design: &Design) {
    for line in synthesis_notes(design) {
        eprintln!("{line}");
    }
}

/// Synthesises, simulates and checks the design at `phase` (a `--phase` argument) or over the
/// limits' phase range (`limits.phase`, else `simulation.phase`); with `[loads]` also the
/// loads over `loads.speed` and their rows.
///
/// # Errors
///
/// Bad settings, a failed synthesis or solve.
pub(crate) fn evaluate(loaded: &Loaded, phase: Option<&str>) -> Result<Evaluation, AppError> {
    let settings = SimSettings::resolve_for_limits(loaded, phase)?;
    let loads = loaded.loads()?;
    let design = loaded.synthesize()?;
    let mut ev = Evaluation::evaluate(
        design,
        settings.phases_deg,
        settings.options,
        &loaded.limits(),
        &loaded.outlines(),
    )?;
    // The drawn lever body's rows (docs/lever.md).
    let body = loaded.lever_body_of(&ev.design)?;
    let shafts: Vec<(&str, f64)> = [
        ("cam", loaded.spec.cam.bore_diameter),
        ("eccentric", loaded.spec.eccentric.bore_diameter),
    ]
    .into_iter()
    .filter_map(|(n, d)| d.map(|d| (n, d)))
    .collect();
    ev.add_body(&body, &shafts, loaded.limits().clearance);
    if let Some(l) = loads {
        ev.add_loads(&l.input, &l.limits).map_err(|e| match e {
            e @ hvvt_kinematics::KinematicsError::Loads { .. } => {
                AppError::from(loaded.loads_error(e))
            }
            e => AppError::from(e),
        })?;
        // The dynamics rows only when the spec asks for them (a `[dynamics]` section).
        if loaded.spec.dynamics.is_some() {
            let d = loaded.dynamics(&l.limits.speeds_rpm)?;
            let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
            ev.add_dynamics(&l.input, &d.input, &d.limits, threads)
                .map_err(|e| match e {
                    e @ hvvt_kinematics::KinematicsError::Loads { .. } => {
                        AppError::from(loaded.loads_error(e))
                    }
                    e @ hvvt_kinematics::KinematicsError::Dynamics { .. } => {
                        AppError::from(loaded.dynamics_error(e))
                    }
                    e => AppError::from(e),
                })?;
        }
    }
    Ok(ev)
}

/// Refuses a design whose roller cannot follow its pitch curve (undercut: a convex pitch radius
/// of curvature smaller than the roller radius), before the contours are fitted: the contour
/// would loop, and the arc fit would fail with a solver's message instead of the cause.
///
/// # Errors
///
/// The roller radius field, located, with the smallest convex pitch radius and where it is.
pub(crate) fn refuse_undercut(loaded: &Loaded, design: &Design) -> Result<(), AppError> {
    use hvvt_kinematics::analysis::{disk_curvature, working_curvature};
    let mut parts = vec![
        ("cam", "cam.roller_radius", disk_curvature(&design.cam)),
        (
            "eccentric",
            "eccentric.roller_radius",
            disk_curvature(&design.eccentric),
        ),
    ];
    if let Ok(wc) = working_curvature(&design.working, &design.layout, 200, 1000) {
        parts.push(("working curve", "rocker.roller_radius", wc));
    }
    for (part, field, c) in parts {
        let Some((rho, i)) = c.min_convex_pitch_radius() else {
            continue;
        };
        if rho < c.roller_radius {
            let s = &c.samples[i];
            let at = if part == "working curve" {
                if s.param < 0.0 {
                    format!(
                        "on the zero-lift arc {:.3}° from the transition",
                        s.param.to_degrees()
                    )
                } else {
                    format!("at u = {:.3} of the lift area", s.param)
                }
            } else {
                format!("at {part} angle {:.3}°", s.param.to_degrees())
            };
            return Err(AppError::from(loaded.error(
                field,
                format!(
                    "{} mm exceeds the smallest convex pitch radius of curvature of the {part}, \
                     {rho:.4} mm {at}: undercut (a smaller roller, a larger base radius or \
                     longer flanks)",
                    c.roller_radius
                ),
            )));
        }
    }
    Ok(())
}
