//! Resolved settings and the commands.

use crate::args::{Args, Command};
use crate::spec::{Loaded, SpecError};
use clap::Parser;
use hvvt_export::dxf::{DxfOptions, DxfVersion};
use hvvt_export::part::{cam_disc, lever, Keyway, PartNotes, Rotation};
use hvvt_export::svg::to_svg;
use hvvt_export::table::{to_json, Outputs, Table};
use hvvt_geometry::arcfit::{fit_arcs_with_breaks, fit_closed};
use hvvt_geometry::{chord_points, GeometryError, Offset, ParamCurve};
use hvvt_kinematics::{Mechanism, Run, RunOptions, Summary};
use hvvt_synthesis::{Design, DiskProfile};
use serde_json::json;
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit code for bad input, an infeasible layout, a failed solve or an I/O failure.
pub const EXIT_ERROR: u8 = 2;

/// The reference design run by `hvvt demo`.
pub const REFERENCE_SPEC: &str = include_str!("../profiles/opening-duration.toml");

/// An error of a command: one message, exit code 2.
#[derive(Debug)]
pub struct AppError(pub String);

impl fmt::Display for AppError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<SpecError> for AppError {
    fn from(e: SpecError) -> AppError {
        AppError(e.message)
    }
}

/// Parses the arguments and runs the command.
pub fn run() -> Result<ExitCode, AppError> {
    let args = Args::parse();
    match args.command {
        Command::Synth { spec, output } => {
            let loaded = Loaded::read(&spec)?;
            let design = synthesize(&loaded)?;
            let mut out = Outputs::new();
            synth_outputs(&loaded, &design, &output, &mut out)?;
            let written = commit(out)?;
            report_synthesis(&design);
            println!("wrote {} files to {}", written, output.display());
        }
        Command::Simulate {
            spec,
            phase,
            output,
            step,
            threshold,
            json,
        } => {
            let loaded = Loaded::read(&spec)?;
            let settings = SimSettings::resolve(&loaded, phase.as_deref(), step, threshold)?;
            let design = synthesize(&loaded)?;
            let mech = Mechanism::from_design(&design);
            let runs = simulate(&design, &mech, &settings)?;
            let mut out = Outputs::new();
            let sweep = Sweep::of(&loaded);
            for r in &runs {
                out.add(
                    output.join(sweep.file_name(r.summary.phase_deg)),
                    run_table(r).to_csv(),
                );
            }
            commit(out)?;
            let summaries: Vec<Summary> = runs.iter().map(|r| r.summary).collect();
            if json {
                println!("{}", summary_json_for(&summaries, sweep));
            } else {
                print!(
                    "{}",
                    summary_table_for(&summaries, settings.options.threshold, sweep)
                );
            }
        }
        Command::Export {
            spec,
            dxf,
            format,
            tolerance,
            polylines,
            point_spacing,
        } => {
            let loaded = Loaded::read(&spec)?;
            let opts = ExportSettings::resolve(
                &loaded,
                format.as_deref(),
                tolerance,
                polylines,
                point_spacing,
            )?;
            let design = synthesize(&loaded)?;
            let mut out = Outputs::new();
            let fits = export_outputs(&loaded, &design, &dxf, &opts, &mut out)?;
            let written = commit(out)?;
            for f in fits {
                println!("{f}");
            }
            println!("wrote {} files to {}", written, dxf.display());
        }
        Command::Check { spec, json } => {
            let loaded = Loaded::read(&spec)?;
            return crate::check::run(&loaded, json);
        }
        Command::Report {
            spec,
            phase,
            output,
            png,
        } => {
            let loaded = Loaded::read(&spec)?;
            return crate::report::run(&loaded, phase.as_deref(), &output, png.as_deref());
        }
        Command::Compare {
            a,
            b,
            output,
            json,
            at_lift,
        } => {
            return crate::compare::run(&a, &b, &output, json, at_lift);
        }
        Command::Optimise {
            spec,
            curve,
            event,
            law,
            json,
        } => {
            let loaded = Loaded::read(&spec)?;
            let flags = crate::optimise::Flags {
                curve,
                event,
                law,
                json,
            };
            return crate::optimise::run(&loaded, &flags);
        }
        Command::Demo { output } => {
            let loaded = Loaded::parse(
                Path::new("profiles/opening-duration.toml (embedded)"),
                REFERENCE_SPEC.to_string(),
            )?;
            let settings = SimSettings::resolve(&loaded, None, None, None)?;
            let design = synthesize(&loaded)?;
            let mech = Mechanism::from_design(&design);
            let runs = simulate(&design, &mech, &settings)?;
            let mut out = Outputs::new();
            synth_outputs(&loaded, &design, &output, &mut out)?;
            out.add(output.join("design.toml"), REFERENCE_SPEC);
            for r in &runs {
                out.add(
                    output.join(phase_file_name(r.summary.phase_deg)),
                    run_table(r).to_csv(),
                );
            }
            let summaries: Vec<Summary> = runs.iter().map(|r| r.summary).collect();
            let table = summary_table(&summaries, settings.options.threshold);
            out.add(output.join("summary.txt"), table.clone());
            out.add(output.join("summary.json"), summary_json(&summaries));
            let written = commit(out)?;
            report_synthesis(&design);
            print!("{table}");
            println!("wrote {} files to {}", written, output.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn commit(out: Outputs) -> Result<usize, AppError> {
    out.commit().map(|v| v.len()).map_err(|(p, e)| {
        AppError(format!(
            "{}: cannot write: {e} (nothing was written)",
            p.display()
        ))
    })
}

/// Synthesises the design a spec describes; errors are located in the spec.
pub fn synthesize(loaded: &Loaded) -> Result<Design, AppError> {
    let input = loaded.design_input()?;
    Design::synthesize(&input).map_err(|e| AppError::from(loaded.synthesis_error(&e)))
}

fn report_synthesis(design: &Design) {
    for d in &design.derivations {
        match d.given {
            Some(g) => eprintln!(
                "{} = {:.6} {u} (given {:.6}, checked within {:e} {u})",
                d.field,
                d.value,
                g,
                d.tolerance,
                u = d.unit
            ),
            None => eprintln!("{} = {:.6} {} (derived)", d.field, d.value, d.unit),
        }
    }
    if let Some(se) = &design.layout.static_eccentric {
        eprintln!(
            "static eccentric: circle radius {:.6} mm, eccentricity {:.6} mm, control range {:.3}°..{:.3}° (0° = full lift)",
            se.radius,
            se.eccentricity(),
            se.control.0.to_degrees(),
            se.control.1.to_degrees()
        );
    }
    if design.working.corner > 1e-9 {
        eprintln!(
            "note: the working curve has a {:.3}° corner at the transition point (linear transfer law; set working_curve.transfer = \"ramp\" to blend it)",
            design.working.corner.to_degrees()
        );
    }
    for p in [&design.cam, &design.eccentric] {
        for (a, b) in &p.undercut {
            eprintln!(
                "warning: {} undercut from {:.1}° to {:.1}°: pitch radius of curvature below the roller radius {} mm (minimum {:.3} mm)",
                p.which.name(),
                a.to_degrees(),
                b.to_degrees(),
                p.roller_radius,
                p.min_convex_pitch_radius.0
            );
        }
    }
}

/// Resolved simulation settings.
pub struct SimSettings {
    /// Phases, degrees, as the user wrote them (summaries and file names keep them exact).
    pub phases_deg: Vec<f64>,
    /// Run options.
    pub options: RunOptions,
}

impl SimSettings {
    /// Resolves CLI options over the spec's `[simulation]` table.
    pub fn resolve(
        loaded: &Loaded,
        phase: Option<&str>,
        step: Option<f64>,
        threshold: Option<f64>,
    ) -> Result<SimSettings, AppError> {
        let sim = &loaded.spec.simulation;
        let step = step.unwrap_or(sim.step);
        let threshold = threshold.unwrap_or(sim.threshold);
        if !(step > 0.0 && step <= 10.0) || ((360.0 / step) - (360.0 / step).round()).abs() > 1e-9 {
            return Err(AppError(format!(
                "--step / simulation.step: {step}° must divide 360° and lie in (0°, 10°]"
            )));
        }
        if !(threshold > 0.0) || !threshold.is_finite() {
            return Err(AppError(format!(
                "--threshold / simulation.threshold: {threshold} mm must be a positive lift"
            )));
        }
        let control = loaded.control_range();
        let phases_deg = match phase {
            Some(p) => parse_phases(p).map_err(|e| {
                AppError(if loaded.is_static() {
                    format!("--control {p}: {e}")
                } else {
                    format!("--phase {p}: {e}")
                })
            })?,
            None if loaded.is_static() => match control {
                Some(([a, b], st)) => range(a, b, st)
                    .map_err(|e| AppError::from(loaded.error("eccentric.control", e)))?,
                None => {
                    return Err(AppError::from(loaded.error(
                        "eccentric.control",
                        "missing: the control-angle range [from, to], degrees",
                    )))
                }
            },
            None => match sim.phase {
                Some([a, b]) => range(a, b, sim.phase_step)
                    .map_err(|e| AppError::from(loaded.error("simulation.phase", e)))?,
                None => {
                    return Err(AppError::from(loaded.error(
                        "simulation.phase",
                        "no usable phase range in the spec; give --phase",
                    )))
                }
            },
        };
        Ok(SimSettings {
            phases_deg,
            options: RunOptions {
                step: step.to_radians(),
                threshold,
                event: None,
            },
        })
    }
}

fn range(a: f64, b: f64, step: f64) -> Result<Vec<f64>, String> {
    if !a.is_finite() || !b.is_finite() || !(step > 0.0) {
        return Err("phase range needs finite ends and a positive step".into());
    }
    if b < a {
        return Err(format!("range {a}:{b} runs backwards"));
    }
    let n = ((b - a) / step + 1e-9).floor() as usize;
    if n > 10_000 {
        return Err(format!("{} phases are too many", n + 1));
    }
    Ok((0..=n).map(|k| a + k as f64 * step).collect())
}

/// `60`, `60:140` (step 1°) or `60:140:10`.
fn parse_phases(s: &str) -> Result<Vec<f64>, String> {
    let nums: Result<Vec<f64>, _> = s.split(':').map(|x| x.trim().parse::<f64>()).collect();
    let nums =
        nums.map_err(|_| "expected degrees as PHASE, FROM:TO or FROM:TO:STEP".to_string())?;
    match nums.as_slice() {
        [p] if p.is_finite() => Ok(vec![*p]),
        [a, b] => range(*a, *b, 1.0),
        [a, b, st] => range(*a, *b, *st),
        _ => Err("expected degrees as PHASE, FROM:TO or FROM:TO:STEP".into()),
    }
}

/// Simulates every phase of the settings, with the design's event window.
pub fn simulate(
    design: &Design,
    mech: &Mechanism,
    settings: &SimSettings,
) -> Result<Vec<Run>, AppError> {
    let options = RunOptions {
        event: design.event_window(),
        ..settings.options
    };
    settings
        .phases_deg
        .iter()
        .map(|&p| {
            let mut run = Run::simulate(mech, p.to_radians(), &options)
                .map_err(|e| AppError(e.to_string()))?;
            run.summary.phase_deg = p;
            Ok(run)
        })
        .collect()
}

fn phase_file_name(phase_deg: f64) -> String {
    format!("lift_phase_{phase_deg:.1}.csv")
}

/// What a design's family sweeps: the phase between the shafts (HVVT) or the control angle
/// of a static eccentric (UniValve).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    /// The phase φ (θ_e = θ + φ).
    Phase,
    /// The control angle of a static eccentric (0 = full lift).
    Control,
}

impl Sweep {
    /// The sweep of a spec.
    pub fn of(loaded: &Loaded) -> Sweep {
        if loaded.is_static() {
            Sweep::Control
        } else {
            Sweep::Phase
        }
    }

    /// `"phase"` or `"control"`.
    pub fn name(self) -> &'static str {
        match self {
            Sweep::Phase => "phase",
            Sweep::Control => "control",
        }
    }

    fn file_name(self, deg: f64) -> String {
        match self {
            Sweep::Phase => phase_file_name(deg),
            Sweep::Control => format!("lift_control_{deg:.1}.csv"),
        }
    }
}

fn run_table(r: &Run) -> Table {
    let mut t = Table::new(&[
        "cam_angle_deg",
        "crank_angle_deg",
        "lift_mm",
        "velocity_mm_per_rad",
        "acceleration_mm_per_rad2",
        "jerk_mm_per_rad3",
    ]);
    for i in 0..r.lift.len() {
        t.push(vec![
            r.cam_angle[i].to_degrees(),
            r.crank_angle_deg(i),
            r.lift[i],
            r.velocity[i],
            r.acceleration[i],
            r.jerk[i],
        ]);
    }
    t
}

fn summary_json(s: &[Summary]) -> String {
    summary_json_for(s, Sweep::Phase)
}

/// The summary as JSON: `{"phases": [{"phase_deg": …, …}]}`, for a static eccentric
/// `{"control_angles": [{"control_deg": …, …}]}`.
fn summary_json_for(s: &[Summary], sweep: Sweep) -> String {
    let (key, angle) = match sweep {
        Sweep::Phase => ("phases", "phase_deg"),
        Sweep::Control => ("control_angles", "control_deg"),
    };
    let phases: Vec<_> = s
        .iter()
        .map(|x| {
            json!({
                angle: x.phase_deg,
                "max_lift_mm": x.max_lift,
                "duration_degca": x.duration_degca,
                "acc_max_mm_per_rad2": x.acc_max,
                "acc_min_mm_per_rad2": x.acc_min,
                "unwanted_lift_mm": x.unwanted_lift,
            })
        })
        .collect();
    to_json(&json!({ key: phases })).unwrap_or_default()
}

pub(crate) fn summary_table(s: &[Summary], threshold: f64) -> String {
    summary_table_for(s, threshold, Sweep::Phase)
}

/// The summary table; the first column is the phase or, for a static eccentric, the control
/// angle.
pub(crate) fn summary_table_for(s: &[Summary], threshold: f64, sweep: Sweep) -> String {
    let mut out = format!(
        "{:>9} {:>12} {:>16} {:>14} {:>14} {:>14}\n",
        match sweep {
            Sweep::Phase => "phase°",
            Sweep::Control => "control°",
        },
        "max lift mm",
        format!("dur@{threshold}mm degCA"),
        "a_max mm/rad²",
        "a_min mm/rad²",
        "unwanted mm"
    );
    for x in s {
        let unwanted = x
            .unwanted_lift
            .map_or("-".to_string(), |u| format!("{u:.6}"));
        out += &format!(
            "{:>9.2} {:>12.6} {:>16.3} {:>14.3} {:>14.3} {:>14}\n",
            x.phase_deg, x.max_lift, x.duration_degca, x.acc_max, x.acc_min, unwanted
        );
    }
    out
}

fn disk_table(p: &DiskProfile) -> Table {
    let mut t = Table::new(&[
        "x",
        "y",
        "disk_angle_deg",
        "roller_lift_mm",
        "pitch_x",
        "pitch_y",
        "normal_x",
        "normal_y",
        "radius_of_curvature_mm",
        "pitch_radius_of_curvature_mm",
    ]);
    // In the order of increasing polar angle: the contour runs counter-clockwise.
    let mut samples: Vec<_> = p.samples.iter().collect();
    let unwrap = |s: &hvvt_synthesis::PitchSample| s.psi;
    samples.sort_by(|a, b| unwrap(a).total_cmp(&unwrap(b)));
    for s in samples {
        let psi = s.psi;
        let pitch = p.pitch.point(psi);
        let c = p.contour_point(psi);
        let n = -p.pitch.left_normal(psi);
        let rho_p = 1.0 / p.pitch.curvature_at(psi);
        t.push(vec![
            c.x,
            c.y,
            s.angle.to_degrees(),
            s.lift,
            pitch.x,
            pitch.y,
            n.x,
            n.y,
            rho_p - p.roller_radius,
            rho_p,
        ]);
    }
    t
}

fn working_table(design: &Design) -> Result<Table, AppError> {
    let wc = &design.working;
    let l = &design.layout;
    let mut t = Table::new(&[
        "x",
        "y",
        "region",
        "u",
        "pitch_x",
        "pitch_y",
        "normal_x",
        "normal_y",
        "radius_of_curvature_mm",
    ]);
    let span = wc
        .zero_lift_span(l)
        .map_err(|e| AppError(format!("working curve zero-lift arc: {e}")))?;
    let r = wc.arc_contour_radius();
    let n_arc = 400;
    for k in 0..n_arc {
        // From the far end of the arc up to (not including) the transition point.
        let a = wc.transition_angle - wc.direction * span * (1.0 - k as f64 / n_arc as f64);
        let e = hvvt_geometry::Vec2::from_angle(a);
        let c = wc.center + e * r;
        let p = wc.center + e * wc.arc_pitch_radius;
        t.push(vec![c.x, c.y, 0.0, f64::NAN, p.x, p.y, e.x, e.y, r]);
    }
    let n = 1000;
    for k in 0..=n {
        let u = k as f64 / n as f64;
        let c = wc.contour_point(u);
        let p = wc.pitch.eval(u);
        let normal = wc.pitch.left_normal(u) * (-wc.toward_center);
        let k_p = wc.pitch.curvature(u);
        // Contour curvature radius, signed convex positive as seen from the roller side.
        let rho = 1.0 / (k_p / (1.0 - wc.toward_center * wc.roller_radius * k_p));
        t.push(vec![c.x, c.y, 1.0, u, p.x, p.y, normal.x, normal.y, rho]);
    }
    Ok(t)
}

fn input_table(curve: &hvvt_synthesis::lift::LiftCurve, step: f64) -> Table {
    let mut t = Table::new(&[
        "angle_deg",
        "lift_mm",
        "velocity_mm_per_rad",
        "acceleration_mm_per_rad2",
        "jerk_mm_per_rad3",
    ]);
    let n = (std::f64::consts::TAU / step).round() as usize;
    for k in 0..n {
        let a = k as f64 * std::f64::consts::TAU / n as f64;
        let j = curve.eval(a);
        t.push(vec![a.to_degrees(), j.v, j.d1, j.d2, j.d3]);
    }
    t
}

fn pt(p: hvvt_geometry::Point) -> serde_json::Value {
    json!([p.x, p.y])
}

fn layout_json(loaded: &Loaded, design: &Design) -> Result<String, AppError> {
    let l = &design.layout;
    let wc = &design.working;
    let disk = |d: &hvvt_synthesis::Disk, p: &DiskProfile| {
        json!({
            "center": pt(d.center),
            "sense": d.sense.name(),
            "base_radius_mm": d.base_radius,
            "max_lift_mm": d.max_lift,
            "roller_radius_mm": d.roller_radius,
            "base_pitch_radius_mm": d.base_pitch_radius(),
            "min_convex_pitch_radius_of_curvature_mm": p.min_convex_pitch_radius.0,
            "undercut_deg": p.undercut.iter().map(|(a, b)| [a.to_degrees(), b.to_degrees()]).collect::<Vec<_>>(),
        })
    };
    let v = json!({
        "design": { "id": loaded.design_id(), "name": loaded.spec.design.name },
        "conventions": {
            "frame": "head frame, millimetres, y up; all points in the reference configuration (both rollers on their base circles, valve closed); the lever frame is the head frame there",
            "angles": "radians in the API, degrees in files; counter-clockwise positive",
            "disk_angles": "each disk's angle is measured in its own sense of rotation from the zero of its lift curve",
            "phase": "theta_e = theta + phase",
            "crank_angle": "2 x cam angle",
            "part_frames": "disk contours: origin at the shaft centre, axes of the head frame at disk angle 0",
            "valve_lift": "v = (Q(alpha) - Q(0)) . u",
        },
        "cam": disk(&l.cam, &design.cam),
        "eccentric": eccentric_json(design, disk(&l.eccentric, &design.eccentric)),
        "lever": {
            "cam_roller": pt(l.p1),
            "eccentric_roller": pt(l.p2),
            "guide_point": pt(l.p1),
            "axle_distance_mm": l.axle_distance(),
        },
        "guide": { "center": pt(l.guide.center), "radius_mm": l.guide.radius },
        "rocker": {
            "pivot": pt(l.rocker.pivot),
            "roller_center": pt(l.rocker.roller_center),
            "roller_radius_mm": l.rocker.roller_radius,
            "pad_center": pt(l.rocker.pad_center),
            "pad_radius_mm": l.rocker.pad_radius,
        },
        "valve": { "direction": [l.valve_direction.x, l.valve_direction.y], "max_lift_mm": l.valve_max_lift },
        "working_curve": {
            "transfer": format!("{:?}", l.transfer),
            "zero_lift_arc": { "center": pt(wc.center), "radius_mm": wc.arc_contour_radius(), "pitch_radius_mm": wc.arc_pitch_radius },
            "transition_point_pitch": pt(wc.transition),
            "transition_point": pt(wc.contour_point(0.0)),
            "corner_deg": wc.corner.to_degrees(),
            "lift_area_direction": if wc.direction > 0.0 { "ccw about G" } else { "cw about G" },
        },
        "derived": design.derivations.iter().map(|d| {
            let (v, g, t) = if d.unit == "deg" {
                ("value_deg", "given_deg", "tolerance_deg")
            } else {
                ("value_mm", "given_mm", "tolerance_mm")
            };
            json!({"field": d.field, v: d.value, g: d.given, t: d.tolerance})
        }).collect::<Vec<_>>(),
    });
    to_json(&v).map_err(|e| AppError(format!("layout.json: {e}")))
}

/// The `eccentric` entry of layout.json: the disk, and for a static eccentric its circle,
/// offset and control range (`base_radius_mm` is then the circle's lowest point about the
/// shaft centre, `max_lift_mm` twice the eccentricity).
fn eccentric_json(design: &Design, mut disk: serde_json::Value) -> serde_json::Value {
    let l = &design.layout;
    if let (Some(se), Some(obj)) = (&l.static_eccentric, disk.as_object_mut()) {
        let m0 = l.eccentric.center + se.offset;
        obj.insert("kind".into(), json!("static"));
        obj.insert("circle_radius_mm".into(), json!(se.radius));
        obj.insert(
            "pitch_radius_mm".into(),
            json!(se.radius + l.eccentric.roller_radius),
        );
        obj.insert("offset".into(), json!([se.offset.x, se.offset.y]));
        obj.insert("eccentricity_mm".into(), json!(se.eccentricity()));
        obj.insert("circle_center_at_control_0".into(), pt(m0));
        obj.insert(
            "control_deg".into(),
            json!([se.control.0.to_degrees(), se.control.1.to_degrees()]),
        );
        obj.insert(
            "control_angle".into(),
            json!("measured in the eccentric's sense from the full-lift setting (0); the working curve is synthesised there"),
        );
    } else if let Some(obj) = disk.as_object_mut() {
        obj.insert("kind".into(), json!("rotating"));
    }
    disk
}

fn synth_outputs(
    loaded: &Loaded,
    design: &Design,
    dir: &Path,
    out: &mut Outputs,
) -> Result<(), AppError> {
    let step = loaded.spec.synthesis.step.to_radians();
    let f = |n: &str| -> PathBuf { dir.join(n) };
    out.add(f("cam_contour.csv"), disk_table(&design.cam).to_csv());
    out.add(
        f("eccentric_contour.csv"),
        disk_table(&design.eccentric).to_csv(),
    );
    out.add(f("working_curve.csv"), working_table(design)?.to_csv());
    out.add(
        f("cam_input.csv"),
        input_table(&design.cam_lift, step).to_csv(),
    );
    if design.layout.static_eccentric.is_none() {
        out.add(
            f("eccentric_input.csv"),
            input_table(&design.eccentric_lift, step).to_csv(),
        );
    }
    out.add(f("layout.json"), layout_json(loaded, design)?);
    let opts = ExportSettings::resolve(loaded, None, None, false, None)?;
    for line in export_outputs(loaded, design, dir, &opts, out)? {
        eprintln!("{line}");
    }
    Ok(())
}

/// Resolved export settings.
pub struct ExportSettings {
    /// DXF options.
    pub dxf: DxfOptions,
    /// Arc-fit tolerance, mm.
    pub tolerance: f64,
    /// Chord spacing of the contour point lists (`<part>_points.csv`), mm; `None`: none.
    pub point_spacing: Option<f64>,
}

impl ExportSettings {
    /// Resolves CLI options over the spec's `[export]` table.
    pub fn resolve(
        loaded: &Loaded,
        format: Option<&str>,
        tolerance: Option<f64>,
        polylines: bool,
        point_spacing: Option<f64>,
    ) -> Result<ExportSettings, AppError> {
        let spec = &loaded.spec.export;
        if let Some(d) = point_spacing {
            if !(d.is_finite() && d > 0.0) {
                return Err(AppError(format!(
                    "--point-spacing: {d} mm must be a positive length"
                )));
            }
        }
        let tolerance = tolerance.unwrap_or(spec.tolerance);
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(AppError(format!(
                "--tolerance / export.tolerance: {tolerance} mm must be a positive length"
            )));
        }
        let version = match format.unwrap_or(&spec.format).to_ascii_lowercase().as_str() {
            "r12" => DxfVersion::R12,
            "r2000" => DxfVersion::R2000,
            other => {
                return Err(AppError(format!(
                    "--format / export.format: unknown DXF version \"{other}\" (use r12 or r2000)"
                )))
            }
        };
        if polylines && version != DxfVersion::R2000 {
            return Err(AppError("--polylines needs --format r2000 (R12 has no bulge polylines the shops read reliably)".into()));
        }
        Ok(ExportSettings {
            dxf: DxfOptions { version, polylines },
            tolerance,
            point_spacing,
        })
    }
}

/// Adds the drawings (DXF and SVG) of cam disc, eccentric disc and lever; returns one line per
/// part with its arc count and measured fit deviation.
fn export_outputs(
    loaded: &Loaded,
    design: &Design,
    dir: &Path,
    opts: &ExportSettings,
    out: &mut Outputs,
) -> Result<Vec<String>, AppError> {
    let id = loaded.design_id();
    let mut lines = Vec::new();
    let tol = opts.tolerance;
    for (p, bore, field, name) in [
        (
            &design.cam,
            loaded.spec.cam.bore_diameter,
            "cam.bore_diameter",
            "cam",
        ),
        (
            &design.eccentric,
            loaded.spec.eccentric.bore_diameter,
            "eccentric.bore_diameter",
            "eccentric",
        ),
    ] {
        let bore = bore.ok_or_else(|| {
            AppError::from(loaded.error(field, "missing: the bore of the disc drawing, mm"))
        })?;
        let stat = match p.which {
            hvvt_synthesis::Which::Eccentric => design.layout.static_eccentric,
            hvvt_synthesis::Which::Cam => None,
        };
        let path = match &stat {
            // A static eccentric is a plain circle: two exact half-circle arcs.
            Some(se) => circle_path(
                hvvt_geometry::Point::new(se.offset.x, se.offset.y),
                se.radius,
            ),
            None => {
                let contour = Offset {
                    curve: &p.pitch,
                    distance: p.roller_radius,
                };
                fit_closed(&contour, tol)
                    .map_err(|e| AppError(format!("{name} contour arc fit: {e}")))?
            }
        };
        // Angle zero of the lift curve: where the roller sits at disk angle 0, seen from the shaft
        // (a static eccentric: its high point, the offset direction at control angle 0).
        let zero = p.samples[0].psi;
        let keyway_to_zero = (zero - std::f64::consts::FRAC_PI_2)
            .to_degrees()
            .rem_euclid(360.0);
        let extra = match &stat {
            Some(se) => vec![
                format!(
                    "STATIC ECCENTRIC: CIRCLE R {:.6} MM, ECCENTRICITY {:.6} MM",
                    se.radius,
                    se.eccentricity()
                ),
                format!(
                    "HIGH POINT (CONTROL ANGLE 0 = FULL LIFT) AT {keyway_to_zero:.4} DEG CCW FROM THE KEYWAY CENTRELINE"
                ),
                format!("ROLLER RADIUS {} MM", p.roller_radius),
            ],
            None => vec![
                format!("LIFT CURVE ZERO AT {keyway_to_zero:.4} DEG CCW FROM THE KEYWAY CENTRELINE"),
                format!(
                    "ROLLER RADIUS {} MM, MAX LIFT {:.6} MM",
                    p.roller_radius,
                    p.samples.iter().map(|s| s.lift).fold(0.0, f64::max)
                ),
            ],
        };
        let notes = PartNotes {
            part: format!("{name} disc"),
            design_id: id.clone(),
            fit_tolerance_mm: tol,
            rotation: Some(match p.sense {
                hvvt_synthesis::Sense::Ccw => Rotation::Ccw,
                hvvt_synthesis::Sense::Cw => Rotation::Cw,
            }),
            extra,
        };
        let drawing = cam_disc(
            &path,
            bore,
            Keyway::Din6885,
            std::f64::consts::FRAC_PI_2,
            zero,
            &notes,
        )
        .map_err(|e| AppError::from(loaded.error(field, e)))?;
        lines.push(format!(
            "{name} disc: {} arcs, {} lines, fit deviation {:.3e} mm (tolerance {tol} mm)",
            path.arc_count(),
            path.line_count(),
            path.max_deviation
        ));
        out.add(
            dir.join(format!("{name}_disc.dxf")),
            drawing.to_dxf_with(opts.dxf),
        );
        out.add(dir.join(format!("{name}_disc.svg")), to_svg(&drawing));
        if let Some(d) = opts.point_spacing {
            let contour = Offset {
                curve: &p.pitch,
                distance: p.roller_radius,
            };
            let csv = point_list(&contour, d, true)
                .map_err(|e| AppError(format!("{name} contour points: {e}")))?;
            out.add(dir.join(format!("{name}_points.csv")), csv);
        }
    }
    let wc = &design.working;
    let span = wc
        .zero_lift_span(&design.layout)
        .map_err(|e| AppError(format!("working curve zero-lift arc: {e}")))?;
    let contour = wc.contour(span, 1.0);
    let path = fit_arcs_with_breaks(&contour, -1.0, 1.0, &[0.0], false, tol)
        .map_err(|e| AppError(format!("working curve arc fit: {e}")))?;
    let l = &design.layout;
    let bore = loaded.spec.lever.axle_bore_diameter;
    let notes = PartNotes {
        part: "intermediate lever".into(),
        design_id: id,
        fit_tolerance_mm: tol,
        rotation: None,
        extra: vec![
            "LEVER FRAME = HEAD FRAME IN THE REFERENCE CONFIGURATION".into(),
            format!(
                "ZERO-LIFT ARC R {:.6} MM ABOUT THE GUIDE POINT; TRANSITION CORNER {:.4} DEG",
                wc.arc_contour_radius(),
                wc.corner.to_degrees()
            ),
        ],
    };
    let drawing = lever(&path, &[(l.p1, bore), (l.p2, bore)], l.p1, &notes)
        .map_err(|e| AppError(format!("lever drawing: {e}")))?;
    lines.push(format!(
        "lever working curve: {} arcs, {} lines, fit deviation {:.3e} mm (tolerance {tol} mm)",
        path.arc_count(),
        path.line_count(),
        path.max_deviation
    ));
    out.add(dir.join("lever.dxf"), drawing.to_dxf_with(opts.dxf));
    out.add(dir.join("lever.svg"), to_svg(&drawing));
    if let Some(d) = opts.point_spacing {
        let csv = point_list(&contour, d, false)
            .map_err(|e| AppError(format!("working curve points: {e}")))?;
        out.add(dir.join("working_curve_points.csv"), csv);
    }
    Ok(lines)
}

/// The contour as points exactly on it at chord `spacing` (the last chord may be shorter):
/// `x_mm, y_mm` in the part frame, the curve parameter (a disk: the pitch point's polar angle
/// in degrees; the working curve: −1..0 on the zero-lift arc, 0..1 over the lift area) and the
/// chord from the previous point. The points are evaluations of the exact contour; the chords
/// hold the spacing to 1e-9 mm.
fn point_list<C: ParamCurve>(
    curve: &C,
    spacing: f64,
    param_in_degrees: bool,
) -> Result<String, GeometryError> {
    let pts = chord_points(curve, spacing, 1e-9)?;
    let mut t = Table::new(&["x_mm", "y_mm", "param", "chord_mm"]);
    for (k, q) in pts.iter().enumerate() {
        let chord = if k == 0 {
            0.0
        } else {
            q.point.distance(pts[k - 1].point)
        };
        let param = if param_in_degrees {
            q.t.to_degrees()
        } else {
            q.t
        };
        t.push(vec![q.point.x, q.point.y, param, chord]);
    }
    Ok(t.to_csv())
}

/// A full circle as a closed path of two counter-clockwise half-circle arcs (exact, deviation 0).
fn circle_path(center: hvvt_geometry::Point, radius: f64) -> hvvt_geometry::arcfit::ArcPath {
    use hvvt_geometry::arcfit::{ArcPath, Segment};
    let a = center + hvvt_geometry::Vec2::new(radius, 0.0);
    let b = center + hvvt_geometry::Vec2::new(-radius, 0.0);
    ArcPath {
        segments: vec![
            Segment::Arc {
                center,
                radius,
                start: a,
                end: b,
                ccw: true,
            },
            Segment::Arc {
                center,
                radius,
                start: b,
                end: a,
                ccw: true,
            },
        ],
        closed: true,
        max_deviation: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_parse() {
        assert_eq!(parse_phases("60").unwrap(), vec![60.0]);
        assert_eq!(parse_phases("60:140:40").unwrap(), vec![60.0, 100.0, 140.0]);
        assert_eq!(parse_phases("-10:-8").unwrap(), vec![-10.0, -9.0, -8.0]);
        assert!(parse_phases("60:50").is_err());
        assert!(parse_phases("sixty").is_err());
    }
}
