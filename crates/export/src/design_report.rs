//! The design report's content: every section and figure of `hvvt report`, from an
//! [`Evaluation`] — the check table, the layout drawn to scale, the contours with curvature
//! combs, the lift, velocity and acceleration families over the phase range, the paper's
//! Figure 13, pressure angles and zero-lift integrity.

use crate::checks;
use crate::plot::{label_number, render_svg, Chart, LimitLine, Series};
use crate::report::{Block, Report, Section};
use crate::summary::{events_table, summary_table};
use crate::ExportError;
use hvvt_geometry::{Point, Rot, Vec2};
use hvvt_kinematics::analysis::{self, ContourCurvature};
use hvvt_kinematics::family::duration_at_lift;
use hvvt_kinematics::{EngineTiming, Evaluation, Family, LimitRow, Limits, Run, Swept};
use hvvt_synthesis::DiskProfile;
use std::fmt::Write as _;

const W: u32 = 900;
const H: u32 = 420;

/// A named figure of the report: its SVG and the pixel size to render it at (the name is also
/// the file name of `report --png`).
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File stem, e.g. `lift` or `comb-cam`.
    pub name: String,
    /// The SVG document.
    pub svg: String,
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
}

/// What the report says about the design besides the evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportMeta {
    /// The design id.
    pub id: String,
    /// The design's name.
    pub name: String,
    /// Where the design came from (the spec path), for the text.
    pub source: String,
    /// The limits the evaluation checked (drawn as limit lines).
    pub limits: Limits,
    /// The engine timing (`[engine]`): with it the lift families are drawn against the crank
    /// angle from gas-exchange TDC and the events table says which stroke holds each event.
    pub engine: Option<EngineTiming>,
    /// Sections computed elsewhere, appended after the design's own (the engine loop's gas
    /// exchange when the spec describes the engine).
    pub extra_sections: Vec<Section>,
}

/// The report: the HTML page and its figures.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignReport {
    /// The self-contained HTML document.
    pub html: String,
    /// Every figure of the page, in page order.
    pub figures: Vec<Figure>,
}

fn plot(name: &str, chart: &Chart) -> Result<Figure, ExportError> {
    let svg = render_svg(chart, W, H).map_err(|source| ExportError::Plot {
        name: name.into(),
        source,
    })?;
    Ok(Figure {
        name: name.into(),
        svg,
        width: W,
        height: H,
    })
}

/// A legend label from the angle as the user typed it (105, not 105.00000000000001).
fn phase_name(phase_deg: f64) -> String {
    format!("φ = {}°", label_number(phase_deg))
}

/// The report of an evaluated design: the check table, the layout drawn to scale, the contours
/// with curvature combs, the lift, velocity and acceleration families, the paper's Figure 13,
/// pressure angles and zero-lift integrity.
///
/// The layout is drawn at the middle phase of the range, at the cam angle of its maximum lift.
///
/// # Errors
///
/// A plot that cannot be drawn.
pub fn design_report(ev: &Evaluation, meta: &ReportMeta) -> Result<DesignReport, ExportError> {
    let lim = &meta.limits;
    let mut report = Report::new(format!("hvvt report — {} {}", meta.id, meta.name));
    let mut figures: Vec<Figure> = Vec::new();
    let failed: Vec<&LimitRow> = ev.rows.iter().filter(|r| !r.pass()).collect();

    // 1. Check table.
    let (header, rows) = checks::table_cells(&ev.rows);
    let row_class = ev
        .rows
        .iter()
        .map(|r| Some(if r.pass() { "pass" } else { "fail" }.to_string()))
        .collect();
    report.sections.push(Section {
        heading: "Limits".into(),
        blocks: vec![
            Block::Paragraph(format!(
                "Spec {}; phases {:?}° at a cam-angle step of {}°. {}",
                meta.source,
                ev.phases_deg,
                ev.options.step.to_degrees(),
                if failed.is_empty() {
                    format!("All {} limits hold.", ev.rows.len())
                } else {
                    format!(
                        "{} of {} limits are exceeded: {}.",
                        failed.len(),
                        ev.rows.len(),
                        failed
                            .iter()
                            .map(|r| r.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
            )),
            Block::Table {
                header,
                rows,
                row_class,
            },
        ],
    });

    // 2. Layout drawing.
    let mid = ev.runs.len() / 2;
    let (draw_phase, draw_theta) = ev.runs.get(mid).map_or((0.0, 0.0), |r| {
        (r.phase, r.summary.max_lift_at_deg.to_radians())
    });
    let (layout_svg, layout_state) = layout_drawing(ev, draw_phase, draw_theta);
    figures.push(Figure {
        name: "layout".into(),
        svg: layout_svg.clone(),
        width: 800,
        height: 800,
    });
    report.sections.push(Section {
        heading: "Layout".into(),
        blocks: vec![
            Block::Paragraph(format!(
                "To scale (millimetres, head frame, y up) at {} {:.1}° and cam angle {:.1}° (maximum lift of that {}){}: cam (blue) and eccentric (orange) contours, rollers, the lever (grey: its drawn body, or a sketch through the two roller axles and along its working curve), the rocker (green) with roller and pad, the guide circle of G (dashed).",
                ev.swept().noun(),
                draw_phase.to_degrees(),
                draw_theta.to_degrees(),
                ev.swept().noun(),
                layout_state
            )),
            Block::Svg(layout_svg),
        ],
    });

    // 3. Contours and curvature.
    let mut blocks = vec![Block::Paragraph(format!(
        "Curvature combs: teeth along the outward normal, length proportional to the contour curvature (outward convex, inward concave). Signed radii, convex positive; undercut where 0 < ρ_pitch < roller radius; concave contour radii must exceed wire radius + spark gap = {} mm.{}",
        lim.wire_radius + lim.spark_gap,
        if ev.design.working.corner > 1e-9 {
            format!(
                " The working curve has a {:.3}° corner at the transition from the zero-lift arc to the lift area ({} transfer law).",
                ev.design.working.corner.to_degrees(),
                ev.design.layout.transfer.name()
            )
        } else {
            String::new()
        }
    ))];
    for c in &ev.curvature {
        let svg = comb_drawing(c);
        figures.push(Figure {
            name: format!("comb-{}", c.part.replace(' ', "-")),
            svg: svg.clone(),
            width: 600,
            height: 600,
        });
        blocks.push(Block::Svg(svg));
    }
    let mut by_angle = Chart::new(
        "Contour radius of curvature against disk angle",
        "disk angle [deg]",
        "contour radius of curvature [mm] (convex +)",
    );
    let mut by_length = Chart::new(
        "Contour radius of curvature against arc length",
        "arc length along the contour [mm]",
        "contour radius of curvature [mm] (convex +)",
    );
    for c in &ev.curvature {
        let clip = |v: f64| if v.abs() < 1e3 { v } else { f64::NAN };
        if c.part != "working curve" {
            by_angle.series.push(Series::line(
                c.part,
                c.samples
                    .iter()
                    .map(|s| (s.param.to_degrees(), clip(s.contour_radius)))
                    .collect(),
            ));
        }
        by_length.series.push(Series::line(
            c.part,
            c.samples
                .iter()
                .map(|s| (s.arc_length, clip(s.contour_radius)))
                .collect(),
        ));
    }
    for ch in [&mut by_angle, &mut by_length] {
        ch.y_range = Some((-60.0, 120.0));
        ch.limits.push(LimitLine::horizontal(
            format!("undercut margin {} mm", lim.undercut_margin),
            lim.undercut_margin,
        ));
        ch.limits.push(LimitLine::horizontal(
            format!("concave: −{} mm", lim.wire_radius + lim.spark_gap),
            -(lim.wire_radius + lim.spark_gap),
        ));
    }
    for (name, ch) in [
        ("curvature-angle", &by_angle),
        ("curvature-length", &by_length),
    ] {
        let f = plot(name, ch)?;
        blocks.push(Block::Svg(f.svg.clone()));
        figures.push(f);
    }
    report.sections.push(Section {
        heading: "Contours and curvature".into(),
        blocks,
    });

    // 4. Lift families.
    let mut blocks = Vec::new();
    let timing = meta.engine.as_ref();
    let x_axis = if timing.is_some() {
        "crank angle from gas-exchange TDC [degCA]"
    } else {
        "cam angle [deg]"
    };
    let fam = |title: &str, y: &str, f: &dyn Fn(&Run, usize) -> f64| {
        let mut ch = Chart::new(title, x_axis, y);
        for r in &ev.runs {
            let mut pts: Vec<(f64, f64)> = (0..r.lift.len())
                .map(|i| {
                    let cam = r.cam_angle[i].to_degrees();
                    (timing.map_or(cam, |t| t.crank_deg(cam)), f(r, i))
                })
                .collect();
            // Crank angles wrap at firing TDC: sorted, the revolution reads as one curve.
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            ch.series
                .push(Series::line(phase_name(r.summary.phase_deg), pts));
        }
        if timing.is_some() {
            ch.limits
                .push(LimitLine::vertical("gas-exchange TDC (0 degCA)", 0.0));
        }
        ch
    };
    let lift = fam(
        "Valve lift over the phase range",
        "valve lift [mm]",
        &|r, i| r.lift[i],
    );
    let vel = fam(
        "Valve velocity over the phase range",
        "valve velocity [mm/rad]",
        &|r, i| r.velocity[i],
    );
    let mut acc = fam(
        "Valve acceleration over the phase range",
        "valve acceleration [mm/rad²]",
        &|r, i| r.acceleration[i],
    );
    acc.limits.push(LimitLine::horizontal(
        format!("a_max = {} mm/rad²", lim.acc_max),
        lim.acc_max,
    ));
    acc.limits.push(LimitLine::horizontal(
        format!("a_min = {} mm/rad²", lim.acc_min),
        lim.acc_min,
    ));
    let mut lift = lift;
    lift.limits.push(LimitLine::horizontal(
        format!("threshold {} mm", ev.options.threshold),
        ev.options.threshold,
    ));
    for (name, ch) in [("lift", &lift), ("velocity", &vel), ("acceleration", &acc)] {
        let f = plot(name, ch)?;
        blocks.push(Block::Svg(f.svg.clone()));
        figures.push(f);
    }
    blocks.push(Block::Pre(summary_table(
        &ev.runs.iter().map(|r| r.summary).collect::<Vec<_>>(),
        ev.options.threshold,
        Swept::Phase,
    )));
    blocks.push(Block::Paragraph(
        "Each event of each run (lift above the threshold, separated by closed intervals): \
         event 1 is the main event; durations never span a closed interval."
            .into(),
    ));
    blocks.push(Block::Pre(events_table(
        &ev.runs,
        ev.options.threshold,
        ev.swept(),
        timing,
    )));
    report.sections.push(Section {
        heading: "Lift, velocity and acceleration families".into(),
        blocks,
    });

    // 5. Figure 13.
    let mut f13a = Chart::new(
        format!(
            "Maximum lift against duration at {} mm",
            ev.options.threshold
        ),
        format!("duration at {} mm [degCA]", ev.options.threshold),
        "maximum valve lift [mm]",
    );
    f13a.series.push(Series::line(
        "HVVT over phase",
        ev.runs
            .iter()
            .map(|r| (r.summary.duration_degca, r.summary.max_lift))
            .collect(),
    ));
    let mut f13b = Chart::new(
        "Closing acceleration against maximum lift",
        "maximum valve lift [mm]",
        "closing acceleration [mm/rad²]",
    );
    f13b.series.push(Series::markers(
        "HVVT over phase",
        ev.runs
            .iter()
            .filter_map(|r| analysis::closing_acceleration(r).map(|(a, _)| (r.summary.max_lift, a)))
            .collect(),
    ));
    f13b.limits.push(LimitLine::horizontal(
        format!("a_max = {} mm/rad²", lim.acc_max),
        lim.acc_max,
    ));
    let mut blocks = vec![Block::Paragraph(
        "The paper's Figure 13: how the phase trades maximum lift, duration and closing acceleration (the largest acceleration from the maximum lift until the valve seats).".into(),
    )];
    if ev.swept() == Swept::Phase {
        blocks.push(Block::Paragraph(figure13_against_paper(ev, lim.acc_max)));
    }
    for (name, ch) in [
        ("fig13-lift-duration", &f13a),
        ("fig13-closing-acceleration", &f13b),
    ] {
        let f = plot(name, ch)?;
        blocks.push(Block::Svg(f.svg.clone()));
        figures.push(f);
    }
    report.sections.push(Section {
        heading: "Maximum lift, duration and closing acceleration (Figure 13)".into(),
        blocks,
    });

    // 6. Pressure angles.
    let [cam_ref, ecc_ref] = hvvt_kinematics::limits::pressure_references(ev.design.layout.guided)
        .map(|r| {
            r.replace("P1", "the cam-roller axle")
                .replace("P2", "the eccentric-roller axle")
        });
    let mut blocks = vec![Block::Paragraph(format!(
        "Angle between the contact normal and the direction the roller centre can move: cam roller against {cam_ref}, eccentric roller against {ecc_ref}, rocker roller against its circle about the rocker pivot."
    ))];
    type Pick = fn(&analysis::PressureAngles) -> f64;
    let contacts: [(&str, &str, Pick, f64); 3] = [
        (
            "cam roller",
            "pressure-cam",
            |p| p.cam,
            lim.pressure_angle_cam,
        ),
        (
            "eccentric roller",
            "pressure-eccentric",
            |p| p.eccentric,
            lim.pressure_angle_eccentric,
        ),
        (
            "rocker roller",
            "pressure-rocker",
            |p| p.rocker,
            lim.pressure_angle_rocker,
        ),
    ];
    for (what, name, pick, limit) in contacts {
        let mut ch = Chart::new(
            format!("Pressure angle at the {what}"),
            "cam angle [deg]",
            "pressure angle [deg]",
        );
        for s in &ev.sweeps {
            ch.series.push(Series::line(
                phase_name(s.phase.to_degrees()),
                s.cam_angle
                    .iter()
                    .zip(&s.pressure)
                    .map(|(&t, p)| (t.to_degrees(), pick(p).to_degrees()))
                    .collect(),
            ));
        }
        ch.limits
            .push(LimitLine::horizontal(format!("limit {limit}°"), limit));
        let f = plot(name, &ch)?;
        blocks.push(Block::Svg(f.svg.clone()));
        figures.push(f);
    }
    report.sections.push(Section {
        heading: "Pressure angles".into(),
        blocks,
    });

    // 7. Zero-lift integrity.
    let mut ch = Chart::new(
        "Unwanted lift outside the intended event",
        "phase [deg]",
        "largest unwanted lift [mm]",
    );
    ch.series.push(Series::markers(
        "unwanted lift",
        ev.runs
            .iter()
            .map(|r| {
                (
                    r.summary.phase_deg,
                    r.summary.unwanted_lift.unwrap_or(f64::NAN),
                )
            })
            .collect(),
    ));
    ch.limits.push(LimitLine::horizontal(
        format!("limit {} mm", lim.unwanted_lift),
        lim.unwanted_lift,
    ));
    let f = plot("zero-lift", &ch)?;
    report.sections.push(Section {
        heading: "Zero-lift integrity".into(),
        blocks: vec![
            Block::Paragraph("Lift outside the event window (from the cam's opening flank to the eccentric's closing flank shifted by the phase): where the flanks overlap both disks can be half up and the valve lifts when it should not.".into()),
            Block::Svg(f.svg.clone()),
        ],
    });
    figures.push(f);
    if let Some(fam) = &ev.loads {
        let (blocks, figs) = loads_section(ev, fam)?;
        report.sections.push(Section {
            heading: "Loads: forces, contact stress and drive torque".into(),
            blocks,
        });
        figures.extend(figs);
    }
    if let Some(fam) = &ev.dynamics {
        let (blocks, figs) = dynamics_section(ev, fam)?;
        report.sections.push(Section {
            heading: "Dynamics at speed".into(),
            blocks,
        });
        figures.extend(figs);
    }
    let cleared: Vec<&str> = ev
        .rows
        .iter()
        .filter_map(|r| r.name.strip_prefix("clearance."))
        .collect();
    let not_checked = match (
        cleared.iter().any(|c| c.ends_with("_lever")),
        cleared.iter().any(|c| c.ends_with("_rocker")),
    ) {
        (true, true) => None,
        (true, false) => Some("the rocker body: the spec gives no rocker.outline"),
        (false, true) => Some("the lever body: the spec gives no lever.outline"),
        (false, false) => Some("the lever and rocker bodies: the spec gives no part outlines"),
    };
    report.sections.extend(meta.extra_sections.iter().cloned());
    if let Some(what) = not_checked {
        report.sections.push(Section {
            heading: "Not checked".into(),
            blocks: vec![Block::Paragraph(format!(
                "Clearance between the disks and {what}."
            ))],
        });
    }
    Ok(DesignReport {
        html: report.to_html(),
        figures,
    })
}

/// The loads section (docs/loads.md): forces, Hertz stress and torques against cam angle at the
/// middle phase and the top speed of the range, and (the bench's Figure 20b) the mean and peak
/// drive torque against phase at that speed.
fn loads_section(
    ev: &Evaluation,
    fam: &hvvt_kinematics::loads::LoadsFamily,
) -> Result<(Vec<Block>, Vec<Figure>), ExportError> {
    let mut blocks = Vec::new();
    let mut figures = Vec::new();
    let (Some(&rpm), Some(run)) = (fam.speeds_rpm.last(), fam.runs.get(fam.runs.len() / 2)) else {
        return Ok((blocks, figures));
    };
    let swept = ev.swept();
    let angle = fam.phases_deg[fam.runs.len() / 2];
    let sweep = run.at_speed(rpm);
    let th: Vec<f64> = run.cam_angle.iter().map(|t| t.to_degrees()).collect();
    let series =
        |name: &str, v: Vec<f64>| Series::line(name, th.iter().copied().zip(v).collect::<Vec<_>>());
    blocks.push(Block::Paragraph(format!(
        "Rigid kinetostatics at {} {angle}° and {rpm} cam rpm ({} engine rpm), the top of the speed range: contact forces (compressive positive; below the margin the contact separates), Hertz p_max at each line contact, and the drive torque of each shaft in its own sense ({}). The limits are those of the check table.",
        swept.noun(),
        2.0 * rpm,
        if fam.eccentric_rotates {
            "positive: the shaft must be driven"
        } else {
            "the static eccentric's torque is a holding torque"
        }
    )));
    let f = &sweep.forces;
    let mut forces = Chart::new(
        format!("Contact forces at {} {angle}°, {rpm} rpm", swept.noun()),
        "cam angle [deg]",
        "force [N]",
    );
    forces.series = vec![
        series("pad on valve tip", f.iter().map(|x| x.pad).collect()),
        series("cam roller N1", f.iter().map(|x| x.cam).collect()),
        series(
            "eccentric roller N2",
            f.iter().map(|x| x.eccentric).collect(),
        ),
        series("rocker roller N3", f.iter().map(|x| x.rocker).collect()),
        series("guide N_G", f.iter().map(|x| x.guide).collect()),
    ];
    let margin = ev.rows.iter().find(|r| r.name == "min_force.cam");
    if let Some(m) = margin {
        forces.limits.push(LimitLine::horizontal(
            format!("margin {} N", m.limit),
            m.limit,
        ));
    }
    let st = &sweep.stress;
    let mut stress = Chart::new(
        format!(
            "Hertz contact stress at {} {angle}°, {rpm} rpm",
            swept.noun()
        ),
        "cam angle [deg]",
        "p_max [MPa]",
    );
    stress.series = vec![
        series("cam", st.iter().map(|x| x.cam).collect()),
        series("eccentric", st.iter().map(|x| x.eccentric).collect()),
        series("working curve", st.iter().map(|x| x.rocker).collect()),
        series("pad", st.iter().map(|x| x.pad).collect()),
    ];
    if let Some(l) = ev
        .rows
        .iter()
        .filter(|r| r.name.starts_with("stress."))
        .map(|r| r.limit)
        .reduce(f64::min)
    {
        stress
            .limits
            .push(LimitLine::horizontal(format!("limit {l} MPa"), l));
    }
    let mut torque = Chart::new(
        format!("Drive torque at {} {angle}°, {rpm} rpm", swept.noun()),
        "cam angle [deg]",
        "torque [N·m]",
    );
    torque.series = vec![
        series("camshaft", f.iter().map(|x| x.cam_torque).collect()),
        series(
            if fam.eccentric_rotates {
                "eccentric shaft"
            } else {
                "eccentric (holding)"
            },
            f.iter().map(|x| x.eccentric_torque).collect(),
        ),
        series("total (with friction)", sweep.total_torque.clone()),
    ];
    let pts = fam.torques(rpm);
    let mut fig20 = Chart::new(
        format!(
            "Drive torque against {} at {rpm} rpm (Figure 20b)",
            swept.noun()
        ),
        format!("{} [deg]", swept.noun()),
        "drive torque [N·m]",
    );
    fig20.series = vec![
        Series::markers(
            "mean (friction)",
            pts.iter().map(|p| (p.angle_deg, p.mean)).collect(),
        ),
        Series::markers(
            "mean |T|",
            pts.iter().map(|p| (p.angle_deg, p.mean_abs)).collect(),
        ),
        Series::markers("peak", pts.iter().map(|p| (p.angle_deg, p.peak)).collect()),
    ];
    for (name, ch) in [
        ("loads-forces", &forces),
        ("loads-stress", &stress),
        ("loads-torque", &torque),
        ("loads-torque-phase", &fig20),
    ] {
        let f = plot(name, ch)?;
        blocks.push(Block::Svg(f.svg.clone()));
        figures.push(f);
    }
    blocks.push(Block::Pre(crate::loads::summary_text(fam, swept)));
    Ok((blocks, figures))
}

/// The dynamics section (docs/dynamics.md): dynamic over kinematic lift at the middle phase
/// and up to four speeds of the range, and the lift loss and seating velocity against speed at
/// up to five phases spread over the range.
fn dynamics_section(
    ev: &Evaluation,
    fam: &hvvt_kinematics::dynamics::DynamicsFamily,
) -> Result<(Vec<Block>, Vec<Figure>), ExportError> {
    let mut blocks = Vec::new();
    let mut figures = Vec::new();
    let mid = fam.runs.len() / 2;
    let (Some(runs), Some(&angle)) = (fam.runs.get(mid), fam.phases_deg.get(mid)) else {
        return Ok((blocks, figures));
    };
    let swept = ev.swept();
    blocks.push(Block::Paragraph(format!(
        "The lumped-mass valve train (docs/dynamics.md) driven by the kinematic lift, one periodic revolution per speed: the valve's lift against the kinematic one at {} {angle}°, and over the speed range, at up to five phases spread over the range, the lift loss at maximum (kinematic minus dynamic) and the speed at which the valve meets its seat. The limits are those of the check table, which covers every phase.",
        swept.noun()
    )));
    let mut lift = Chart::new(
        format!("Dynamic and kinematic lift at {} {angle}°", swept.noun()),
        "cam angle [deg]",
        "valve lift [mm]",
    );
    // Four speeds at most, spread over the range, the top one always shown.
    let n = runs.len();
    let m = n.min(4);
    let picks: Vec<usize> = if m > 1 {
        (0..m).map(|k| k * (n - 1) / (m - 1)).collect()
    } else {
        vec![n.saturating_sub(1)]
    };
    if let Some(r) = runs.first() {
        lift.series.push(Series::line(
            "kinematic",
            r.cam_angle
                .iter()
                .map(|t| t.to_degrees())
                .zip(r.kinematic_lift.iter().copied())
                .collect::<Vec<_>>(),
        ));
    }
    for &k in &picks {
        let r = &runs[k];
        lift.series.push(Series::line(
            format!("{} rpm", r.rpm),
            r.cam_angle
                .iter()
                .map(|t| t.to_degrees())
                .zip(r.lift.iter().copied())
                .collect::<Vec<_>>(),
        ));
    }
    let mut loss = Chart::new(
        "Lift loss at maximum against cam speed",
        "cam speed [rpm]",
        "lift loss [mm]",
    );
    let mut seat = Chart::new(
        "Seating velocity against cam speed",
        "cam speed [rpm]",
        "seating velocity [m/s]",
    );
    // Five phases at most, spread over the range with both ends: sixteen marker colours are
    // not readable, and the check table covers every phase.
    let np = fam.runs.len();
    let mp = np.min(5);
    let mut shown: Vec<usize> = if mp > 1 {
        (0..mp).map(|k| k * (np - 1) / (mp - 1)).collect()
    } else {
        vec![0]
    };
    shown.dedup();
    for (p, runs) in shown.iter().map(|&i| (&fam.phases_deg[i], &fam.runs[i])) {
        let name = format!("{} {p}°", swept.noun());
        loss.series.push(Series::markers(
            name.clone(),
            runs.iter().map(|r| (r.rpm, r.summary.lift_loss)).collect(),
        ));
        seat.series.push(Series::markers(
            name,
            runs.iter()
                .filter_map(|r| r.summary.seating_velocity.map(|v| (r.rpm, v.value)))
                .collect(),
        ));
    }
    for (chart, row) in [(&mut loss, "lift_loss"), (&mut seat, "seating_velocity")] {
        if let Some(r) = ev.rows.iter().find(|r| r.name == format!("dynamics.{row}")) {
            chart
                .limits
                .push(LimitLine::horizontal(format!("limit {}", r.limit), r.limit));
        }
    }
    for (name, ch) in [
        ("dynamics-lift", &lift),
        ("dynamics-lift-loss", &loss),
        ("dynamics-seating", &seat),
    ] {
        let f = plot(name, ch)?;
        blocks.push(Block::Svg(f.svg.clone()));
        figures.push(f);
    }
    Ok((blocks, figures))
}

/// An SVG in millimetres with y up: a `viewBox` around `pts` and a flipped group.
fn svg_frame(pts: &[Point], class: &str, width: u32, body: &str, labels: &str) -> String {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in pts.iter().filter(|p| p.is_finite()) {
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
    }
    if !(x1 > x0 && y1 > y0) {
        (x0, y0, x1, y1) = (-1.0, -1.0, 1.0, 1.0);
    }
    let m = 0.06 * (x1 - x0).max(y1 - y0);
    let (w, h) = (x1 - x0 + 2.0 * m, y1 - y0 + 2.0 * m);
    let height = (f64::from(width) * h / w).round() as u32;
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"{class}\" width=\"{width}\" height=\"{height}\" viewBox=\"{:.3} {:.3} {:.3} {:.3}\" font-family=\"sans-serif\">\n<rect x=\"{:.3}\" y=\"{:.3}\" width=\"{w:.3}\" height=\"{h:.3}\" fill=\"white\"/>\n<g transform=\"scale(1,-1)\" fill=\"none\" stroke-linejoin=\"round\">\n{body}</g>\n{labels}</svg>\n",
        x0 - m,
        -(y1 + m),
        w,
        h,
        x0 - m,
        -(y1 + m)
    )
}

fn polyline(pts: &[Point], attrs: &str, closed: bool) -> String {
    let mut s = String::new();
    for p in pts.iter().filter(|p| p.is_finite()) {
        let _ = write!(s, "{:.4},{:.4} ", p.x, p.y);
    }
    let tag = if closed { "polygon" } else { "polyline" };
    format!("<{tag} points=\"{}\" {attrs}/>\n", s.trim_end())
}

fn circle(c: Point, r: f64, attrs: &str) -> String {
    format!(
        "<circle cx=\"{:.4}\" cy=\"{:.4}\" r=\"{:.4}\" {attrs}/>\n",
        c.x, c.y, r
    )
}

fn label(p: Point, text: &str, size: f64) -> String {
    format!(
        "<text x=\"{:.3}\" y=\"{:.3}\" font-size=\"{size:.2}\" fill=\"#333\">{text}</text>\n",
        p.x, -p.y
    )
}

/// The mechanism to scale at cam angle `theta` and phase `phase` (radians), and the state shown
/// in words for the caption (kept off the drawing, where it would cross the parts).
fn layout_drawing(ev: &Evaluation, phase: f64, theta: f64) -> (String, String) {
    let mut caption = String::new();
    let mech = &ev.mech;
    let l = &mech.layout;
    let d = &ev.design;
    let state = mech.solve_from_reference(theta, phase).ok();
    let disk = |p: &DiskProfile, center: Point, turn: f64| -> Vec<Point> {
        let mut pts: Vec<_> = p.samples.iter().map(|s| s.psi).collect();
        pts.sort_by(f64::total_cmp);
        pts.iter()
            .map(|&psi| center + p.contour_point(psi).to_vec2().rotate(turn))
            .collect()
    };
    let turn_c = l.cam.sense.sign() * theta;
    // A rotating eccentric turns with the cam (θ_e = θ + φ); a static one only by its
    // control angle.
    let turn_e = if l.static_eccentric.is_some() {
        l.eccentric.sense.sign() * phase
    } else {
        l.eccentric.sense.sign() * (theta + phase)
    };
    let cam = disk(&d.cam, l.cam.center, turn_c);
    let ecc = disk(&d.eccentric, l.eccentric.center, turn_e);
    let mut body = String::new();
    let mut labels = String::new();
    let mut all: Vec<Point> = cam.iter().chain(ecc.iter()).copied().collect();
    body += &circle(
        l.guide.center,
        l.guide.radius,
        "stroke=\"#999\" stroke-width=\"0.25\" stroke-dasharray=\"2 1.5\"",
    );
    body += &polyline(
        &cam,
        "fill=\"#dbe9f6\" stroke=\"#1f77b4\" stroke-width=\"0.4\"",
        true,
    );
    body += &polyline(
        &ecc,
        "fill=\"#fde4cc\" stroke=\"#ff7f0e\" stroke-width=\"0.4\"",
        true,
    );
    for c in [l.cam.center, l.eccentric.center, l.rocker.pivot] {
        body += &circle(c, 0.8, "fill=\"#333\" stroke=\"none\"");
    }
    labels += &label(l.cam.center + Vec2::new(1.5, 1.5), "C", 3.0);
    labels += &label(l.eccentric.center + Vec2::new(1.5, 1.5), "E", 3.0);
    labels += &label(l.rocker.pivot + Vec2::new(1.5, -4.0), "A", 3.0);
    match state {
        Some(s) => {
            let wc: Vec<Point> = ev.curvature[2]
                .samples
                .iter()
                .map(|x| s.pose.apply(x.contour))
                .collect();
            // The drawn body where the evaluation has it, else the triangle-like sketch through
            // the two axles and along the working curve.
            let lever: Vec<Point> = match &ev.body {
                Some(b) => b
                    .outline
                    .sample(0.25)
                    .into_iter()
                    .map(|p| s.pose.apply(p))
                    .collect(),
                None => {
                    let mut v = vec![s.p1, s.p2];
                    v.extend(wc.iter().rev().copied());
                    v
                }
            };
            body += &polyline(
                &lever,
                "fill=\"#e6e6e6\" fill-opacity=\"0.8\" stroke=\"#555\" stroke-width=\"0.4\"",
                true,
            );
            body += &polyline(&wc, "stroke=\"#111\" stroke-width=\"0.6\"", false);
            all.extend(wc);
            let rot = s.contact.rot;
            let p3 = l.rocker_roller_at(rot);
            let q = l.rocker.pivot + rot.apply(l.rocker.pad_center - l.rocker.pivot);
            body += &polyline(
                &[l.rocker.pivot, p3, q, l.rocker.pivot],
                "fill=\"#d8f0d8\" stroke=\"#2ca02c\" stroke-width=\"0.5\"",
                true,
            );
            body += &circle(
                q,
                l.rocker.pad_radius,
                "stroke=\"#2ca02c\" stroke-width=\"0.3\"",
            );
            for (c, r) in [
                (s.p1, l.cam.roller_radius),
                (s.p2, l.eccentric.roller_radius),
                (p3, l.rocker.roller_radius),
            ] {
                body += &circle(
                    c,
                    r,
                    "fill=\"#fff\" fill-opacity=\"0.6\" stroke=\"#222\" stroke-width=\"0.35\"",
                );
                body += &circle(c, 0.6, "fill=\"#222\" stroke=\"none\"");
            }
            // Valve: its tip below the pad, opening along u.
            let u = l.valve_direction;
            let tip = q + u * l.rocker.pad_radius;
            body += &polyline(
                &[tip, tip + u * 25.0],
                "stroke=\"#8c564b\" stroke-width=\"2\"",
                false,
            );
            let (n1, n2) = match l.guided {
                hvvt_synthesis::Guided::CamRoller => ("P1 = G", "P2"),
                hvvt_synthesis::Guided::EccentricRoller => ("P1", "P2 = G"),
                hvvt_synthesis::Guided::Separate => {
                    let g = s.pose.apply(l.guide_point);
                    labels += &label(g + Vec2::new(1.5, 1.5), "G", 3.0);
                    ("P1", "P2")
                }
            };
            labels += &label(s.p1 + Vec2::new(1.5, 1.5), n1, 3.0);
            labels += &label(s.p2 + Vec2::new(1.5, 1.5), n2, 3.0);
            labels += &label(p3 + Vec2::new(1.5, 1.5), "P3", 3.0);
            caption = format!(
                ", valve lift {:.3} mm, rocker turned {:.2}°",
                s.contact.lift,
                Rot::angle(rot).to_degrees()
            );
            all.extend([q + Vec2::new(0.0, -l.rocker.pad_radius), tip + u * 25.0]);
        }
        None => {
            labels += &label(l.cam.center, "the mechanism could not be solved here", 3.0);
        }
    }
    all.extend([
        l.guide.center + Vec2::new(l.guide.radius, l.guide.radius),
        l.guide.center - Vec2::new(l.guide.radius, l.guide.radius),
        l.rocker.pivot,
    ]);
    (svg_frame(&all, "hvvt-layout", 800, &body, &labels), caption)
}

/// A part's contour with its curvature comb, in the part frame.
fn comb_drawing(c: &ContourCurvature) -> String {
    let pts: Vec<Point> = c.samples.iter().map(|s| s.contour).collect();
    let size = {
        let (mut lo, mut hi) = (
            Point::new(f64::MAX, f64::MAX),
            Point::new(f64::MIN, f64::MIN),
        );
        for p in &pts {
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        (hi.x - lo.x).max(hi.y - lo.y)
    };
    // Scale by the 95th percentile of |κ|, so one sharp spot does not flatten the comb.
    let mut k: Vec<f64> = c
        .samples
        .iter()
        .map(|s| s.contour_curvature().abs())
        .filter(|x| x.is_finite())
        .collect();
    k.sort_by(f64::total_cmp);
    let k95 = k
        .get((k.len() as f64 * 0.95) as usize)
        .copied()
        .unwrap_or(0.0);
    let scale = if k95 > 0.0 { 0.2 * size / k95 } else { 0.0 };
    let stride = (c.samples.len() / 240).max(1);
    let mut body = String::new();
    let mut tips = Vec::new();
    let mut teeth = String::new();
    for s in c.samples.iter().step_by(stride) {
        let len = (s.contour_curvature() * scale).clamp(-0.5 * size, 0.5 * size);
        let tip = s.contour + s.normal * len;
        tips.push(tip);
        teeth += &format!(
            "M{:.3},{:.3}L{:.3},{:.3}",
            s.contour.x, s.contour.y, tip.x, tip.y
        );
    }
    body += &format!("<path d=\"{teeth}\" stroke=\"#9467bd\" stroke-width=\"0.15\"/>\n");
    body += &polyline(&tips, "stroke=\"#9467bd\" stroke-width=\"0.25\"", false);
    body += &polyline(&pts, "stroke=\"#111\" stroke-width=\"0.4\"", false);
    let min_convex = c.min_convex_pitch_radius().map_or("-".into(), |(v, _)| {
        format!("{:.3} mm", v - c.roller_radius)
    });
    let min_concave = c
        .min_concave_contour_radius()
        .map_or("none".into(), |(v, _)| format!("{v:.3} mm"));
    let mut all = pts.clone();
    all.extend(tips);
    let top = all.iter().fold(f64::MIN, |m, p| m.max(p.y));
    let left = all.iter().fold(f64::MAX, |m, p| m.min(p.x));
    // About 14 px in the 600 px figure, as the plots' tick labels; two lines so that the
    // longest (the working curve's) fits the width.
    let fs = 0.025 * size;
    let labels = label(Point::new(left, top + 2.0 * fs), c.part, fs)
        + &label(
            Point::new(left, top + 0.7 * fs),
            &format!("min convex contour radius {min_convex}, min concave {min_concave}"),
            fs,
        );
    all.push(Point::new(left, top + 3.0 * fs));
    svg_frame(&all, "hvvt-comb", 600, &body, &labels)
}

/// The paper's Figure 13 numbers for lift reduction against this design's: the duration at
/// 2 mm partial lift (interpolated between the phases, as `hvvt compare` does) and the smallest
/// closing acceleration of the members at 3 mm and above.
fn figure13_against_paper(ev: &Evaluation, acc_max: f64) -> String {
    let fam = Family::from_runs("", "", Swept::Phase, ev.options.threshold, &ev.runs);
    let d2 = match duration_at_lift(&fam.points, 2.0) {
        Some(d) => format!("opens for {d:.1} degCA at 2 mm partial lift"),
        None => "does not pass 2 mm partial lift over these phases".into(),
    };
    let floor = fam
        .points
        .iter()
        .filter(|p| p.max_lift >= 3.0)
        .filter_map(|p| p.closing_acc.map(|a| (a, p.max_lift)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let acc = match floor {
        Some((a, lift)) => format!(
            "its smallest closing acceleration at 3 mm of lift and above is {a:.1} mm/rad² ({:.0} % of a_max = {acc_max}, at {lift:.2} mm)",
            100.0 * a / acc_max
        ),
        None => "no member reaches 3 mm".into(),
    };
    format!(
        "Against the paper (lift reduction, Figure 13: HVVT opens for 104 degCA at 2 mm partial lift where UniValve needs 160, and closes at the 70 mm/rad² limit already from 3 mm): over the phases shown this design {d2}; {acc}."
    )
}
