//! The files a design is made of: contour and input-curve tables, `layout.json`, and the EDM
//! drawings (DXF and SVG) with the optional contour point lists. Each function returns file
//! contents; writing them (all or nothing) is [`crate::table::Outputs`]'s.

use crate::dxf::DxfOptions;
use crate::part::{cam_disc, lever, lift_note, Keyway, PartNotes, Rotation};
use crate::svg::to_svg;
use crate::table::{to_json, Table};
use crate::ExportError;
use hvvt_geometry::arcfit::{fit_arcs_with_breaks, fit_closed, ArcPath, Segment};
use hvvt_geometry::{chord_points, GeometryError, Offset, ParamCurve, Point, Vec2};
use hvvt_synthesis::lift::LiftCurve;
use hvvt_synthesis::{Design, Disk, DiskProfile, PitchSample, Sense, Which};
use serde_json::json;

/// What the drawings need besides the design.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawingSettings {
    /// The design id written into every drawing's notes.
    pub design_id: String,
    /// DXF version and entity choice.
    pub dxf: DxfOptions,
    /// Arc-fit tolerance, mm: the largest distance of the fitted arcs from the exact contour.
    pub tolerance: f64,
    /// Chord spacing of the contour point lists (`<part>_points.csv`), mm; `None`: none.
    pub point_spacing: Option<f64>,
    /// Bore of the cam disc, mm (`cam.bore_diameter`; required).
    pub cam_bore: Option<f64>,
    /// Bore of the eccentric disc, mm (`eccentric.bore_diameter`; required).
    pub eccentric_bore: Option<f64>,
    /// Hub keyway of the cam disc.
    pub cam_keyway: Keyway,
    /// Hub keyway of the eccentric disc.
    pub eccentric_keyway: Keyway,
    /// Bore of the lever's roller axles, mm.
    pub lever_bore: f64,
    /// The lever body (`[lever]` wall, fillet, runout; the bore is `lever_bore`): `Some`
    /// draws the whole part (`part::lever_part`), `None` only the working curve and bores.
    pub lever_body: Option<hvvt_synthesis::lever_body::BodyInput>,
    /// Further notes per part (`cam_disc`, `eccentric_disc`, `lever`), e.g. the profile
    /// tolerances of a tolerance allocation (`tolerance::drawing_notes`).
    pub part_notes: Vec<(&'static str, String)>,
}

/// The notes of `opts.part_notes` for `part`.
fn notes_for(opts: &DrawingSettings, part: &str) -> Vec<String> {
    opts.part_notes
        .iter()
        .filter(|(p, _)| *p == part)
        .map(|(_, n)| n.clone())
        .collect()
}

/// The drawings of a design: the files (name, contents) and one line per part with its arc
/// count and measured fit deviation.
#[derive(Clone, Debug, PartialEq)]
pub struct Drawings {
    /// File name and contents, in writing order.
    pub files: Vec<(String, Vec<u8>)>,
    /// "cam disc: 72 arcs, 0 lines, fit deviation 1.998e-4 mm (tolerance 0.0002 mm)", one per
    /// part.
    pub fits: Vec<String>,
}

/// The tables and `layout.json` of a synthesised design (the `synth` set without the
/// drawings): `cam_contour.csv`, `eccentric_contour.csv`, `working_curve.csv`,
/// `cam_input.csv`, `eccentric_input.csv` (not for a static eccentric) and `layout.json`.
/// `step` is the input curves' sampling step, radians.
///
/// # Errors
///
/// The working curve's zero-lift arc cannot be spanned.
pub fn design_tables(
    design: &Design,
    design_id: &str,
    design_name: &str,
    step: f64,
) -> Result<Vec<(String, Vec<u8>)>, ExportError> {
    let mut files: Vec<(String, Vec<u8>)> = vec![
        (
            "cam_contour.csv".into(),
            disk_table(&design.cam).to_csv().into(),
        ),
        (
            "eccentric_contour.csv".into(),
            disk_table(&design.eccentric).to_csv().into(),
        ),
        (
            "working_curve.csv".into(),
            working_table(design)?.to_csv().into(),
        ),
        (
            "cam_input.csv".into(),
            input_table(&design.cam_lift, step).to_csv().into(),
        ),
    ];
    if design.layout.static_eccentric.is_none() {
        files.push((
            "eccentric_input.csv".into(),
            input_table(&design.eccentric_lift, step).to_csv().into(),
        ));
    }
    files.push((
        "layout.json".into(),
        layout_json(design_id, design_name, design).into(),
    ));
    Ok(files)
}

fn step(what: impl Into<String>, source: GeometryError) -> ExportError {
    ExportError::Step {
        what: what.into(),
        source,
    }
}

/// Where on a disk an arc fit gave up, as the disk angle a user finds in the contour table and
/// the contour's radius of curvature there (the design-level cause: a bend too sharp for
/// tangent arcs at the tolerance); empty when the failure carries no place.
fn where_fit_failed(p: &DiskProfile, e: &GeometryError) -> String {
    let GeometryError::NoConvergence { hint: psi, .. } = *e else {
        return String::new();
    };
    let turn = std::f64::consts::TAU;
    let nearest = p.samples.iter().min_by(|a, b| {
        let da = (a.psi - psi)
            .rem_euclid(turn)
            .min((psi - a.psi).rem_euclid(turn));
        let db = (b.psi - psi)
            .rem_euclid(turn)
            .min((psi - b.psi).rem_euclid(turn));
        da.total_cmp(&db)
    });
    let Some(sample) = nearest else {
        return String::new();
    };
    let bend = format!(
        "contour radius of curvature {:.4} mm there",
        p.contour_radius_of_curvature(psi)
    );
    format!(
        " near {} angle {:.2}° ({bend})",
        p.which.name(),
        sample.angle.to_degrees()
    )
}

/// A disk's contour as a table (one row per synthesis sample, in the order of increasing polar
/// angle: the contour runs counter-clockwise): contour `x, y` in the disk frame, disk angle,
/// roller lift, pitch point, outward normal, radius of curvature of contour and pitch curve.
pub fn disk_table(p: &DiskProfile) -> Table {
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
    let unwrap = |s: &PitchSample| s.psi;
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

/// The working curve as a table in the lever frame: the zero-lift arc (`region` 0, 400
/// stations) and the lift area (`region` 1, parameter `u = h1/H1`, 1001 stations), with pitch
/// point, normal toward the roller and contour radius of curvature.
///
/// # Errors
///
/// The zero-lift arc's span cannot be found (a jam at an extreme position).
pub fn working_table(design: &Design) -> Result<Table, ExportError> {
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
        .map_err(|e| step("working curve zero-lift arc", e))?;
    let r = wc.arc_contour_radius();
    let n_arc = 400;
    for k in 0..n_arc {
        // From the far end of the arc up to (not including) the transition point.
        let a = wc.transition_angle - wc.direction * span * (1.0 - k as f64 / n_arc as f64);
        let e = Vec2::from_angle(a);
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

/// An input lift curve sampled every `step` radians over a revolution: angle, lift, velocity,
/// acceleration and jerk per radian.
pub fn input_table(curve: &LiftCurve, step: f64) -> Table {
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

fn pt(p: Point) -> serde_json::Value {
    json!([p.x, p.y])
}

/// `layout.json`: the resolved layout (every point, radius, sense, the derived H2 and guide
/// radius) and the conventions, enough to rebuild the mechanism.
pub fn layout_json(design_id: &str, design_name: &str, design: &Design) -> String {
    let l = &design.layout;
    let wc = &design.working;
    let disk = |d: &Disk, p: &DiskProfile| {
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
        "design": { "id": design_id, "name": design_name },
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
            "guide_point": pt(l.guide_point),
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
    to_json(&v).unwrap_or_default()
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

/// A lever-body error as the spec field it names.
fn body_field(e: hvvt_synthesis::SynthesisError) -> ExportError {
    let field = match &e {
        hvvt_synthesis::SynthesisError::Layout { field, .. } => [
            "lever.wall",
            "lever.fillet",
            "lever.runout",
            "lever.axle_bore_diameter",
            "cam.bore_diameter",
            "eccentric.bore_diameter",
        ]
        .into_iter()
        .find(|f| f == field)
        .unwrap_or("lever"),
        _ => "lever",
    };
    let reason = match e {
        hvvt_synthesis::SynthesisError::Layout { reason, .. } => reason,
        other => other.to_string(),
    };
    ExportError::Field { field, reason }
}

/// The fit of the lever's axle bores noted on its drawing (ISO 286 hole basis: a needle
/// bearing's or an axle's press or sliding fit is chosen on the shaft).
pub const BORE_FIT: &str = "H7";

/// The drawings (DXF and SVG) of cam disc, eccentric disc and lever, and with
/// [`DrawingSettings::point_spacing`] the contour point lists.
///
/// # Errors
///
/// A missing bore ([`ExportError::Field`] naming it), a fit or drawing that fails.
pub fn drawings(design: &Design, opts: &DrawingSettings) -> Result<Drawings, ExportError> {
    let id = opts.design_id.clone();
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut lines = Vec::new();
    let tol = opts.tolerance;
    for (p, bore, keyway, field, name) in [
        (
            &design.cam,
            opts.cam_bore,
            opts.cam_keyway,
            "cam.bore_diameter",
            "cam",
        ),
        (
            &design.eccentric,
            opts.eccentric_bore,
            opts.eccentric_keyway,
            "eccentric.bore_diameter",
            "eccentric",
        ),
    ] {
        let bore = bore.ok_or_else(|| ExportError::Field {
            field,
            reason: "missing: the bore of the disc drawing, mm".into(),
        })?;
        let stat = match p.which {
            Which::Eccentric => design.layout.static_eccentric,
            Which::Cam => None,
        };
        let path = match &stat {
            // A static eccentric is a plain circle: two exact half-circle arcs.
            Some(se) => circle_path(Point::new(se.offset.x, se.offset.y), se.radius),
            None => {
                let contour = Offset {
                    curve: &p.pitch,
                    distance: p.roller_radius,
                };
                fit_closed(&contour, tol).map_err(|e| {
                    step(
                        format!("{name} contour arc fit{}", where_fit_failed(p, &e)),
                        e,
                    )
                })?
            }
        };
        // Angle zero of the lift curve: where the roller sits at disk angle 0, seen from the shaft
        // (a static eccentric: its high point, the offset direction at control angle 0). The
        // drawing states it once, from the keyway datum (`part::lift_zero_note`).
        let zero = p.samples[0].psi;
        let extra = match &stat {
            Some(se) => vec![
                format!(
                    "STATIC ECCENTRIC: CIRCLE R {:.6} MM, ECCENTRICITY {:.6} MM",
                    se.radius,
                    se.eccentricity()
                ),
                "HIGH POINT (CONTROL ANGLE 0 = FULL LIFT) AT THE LIFT-ZERO MARK".to_string(),
                lift_note(p.roller_radius, 2.0 * se.eccentricity(), None),
            ],
            None => vec![lift_note(
                p.roller_radius,
                p.samples.iter().map(|s| s.lift).fold(0.0, f64::max),
                Some(design.layout.valve_max_lift),
            )],
        };
        let mut extra = extra;
        extra.extend(notes_for(opts, &format!("{name}_disc")));
        let notes = PartNotes {
            part: format!("{name} disc"),
            design_id: id.clone(),
            fit_tolerance_mm: tol,
            rotation: Some(match p.sense {
                Sense::Ccw => Rotation::Ccw,
                Sense::Cw => Rotation::Cw,
            }),
            extra,
        };
        let drawing = cam_disc(
            &path,
            bore,
            keyway,
            std::f64::consts::FRAC_PI_2,
            zero,
            &notes,
        )
        .map_err(|e| ExportError::Field {
            field,
            reason: e.to_string(),
        })?;
        lines.push(format!(
            "{name} disc: {} arcs, {} lines, fit deviation {:.3e} mm (tolerance {tol} mm)",
            path.arc_count(),
            path.line_count(),
            path.max_deviation
        ));
        files.push((
            format!("{name}_disc.dxf"),
            drawing.to_dxf_with(opts.dxf).into(),
        ));
        files.push((format!("{name}_disc.svg"), to_svg(&drawing).into()));
        if let Some(d) = opts.point_spacing {
            let contour = Offset {
                curve: &p.pitch,
                distance: p.roller_radius,
            };
            let csv = point_list(&contour, d, true)
                .map_err(|e| step(format!("{name} contour points"), e))?;
            files.push((format!("{name}_points.csv"), csv.into()));
        }
    }
    let wc = &design.working;
    let span = wc
        .zero_lift_span(&design.layout)
        .map_err(|e| step("working curve zero-lift arc", e))?;
    let contour = wc.contour(span, 1.0);
    let path = fit_arcs_with_breaks(&contour, -1.0, 1.0, &[0.0], false, tol)
        .map_err(|e| step("working curve arc fit", e))?;
    let l = &design.layout;
    let bore = opts.lever_bore;
    let mut notes = PartNotes {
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
        ]
        .into_iter()
        .chain(notes_for(opts, "lever"))
        .collect(),
    };
    // A gate roller (issue 13) is a third axle on the lever.
    let mut bores = vec![(l.p1, bore), (l.p2, bore)];
    if l.guided == hvvt_synthesis::Guided::Separate {
        bores.push((l.guide_point, bore));
    }
    let drawing = match &opts.lever_body {
        None => lever(&path, &bores, l.guide_point, &notes),
        Some(input) => {
            let input = hvvt_synthesis::lever_body::BodyInput {
                bore_diameter: bore,
                ..*input
            };
            let body = hvvt_synthesis::lever_body::LeverBody::build(l, wc, &input, tol)
                .map_err(body_field)?;
            lines.push(format!(
                "lever body: {} arcs, {} lines, {} bores, {} waists",
                body.outline.arc_count(),
                body.outline.line_count(),
                body.bores.len(),
                body.waists.len()
            ));
            for c in &body.conflicts {
                let note = format!(
                    "lever body: the shaft of {} comes {:.3} mm from the outline near ({:.3}, {:.3}) \
                     over the lever's motion, with no room for a waist: the lever must sit axially \
                     beside that shaft",
                    c.field, c.gap, c.center.x, c.center.y
                );
                notes.extra.push(note.to_uppercase());
                lines.push(note);
            }
            crate::part::lever_part(&body, &path, l.guide_point, BORE_FIT, &notes)
        }
    }
    .map_err(|e| ExportError::Part {
        what: "lever drawing",
        source: Box::new(e),
    })?;
    lines.push(format!(
        "lever working curve: {} arcs, {} lines, fit deviation {:.3e} mm (tolerance {tol} mm)",
        path.arc_count(),
        path.line_count(),
        path.max_deviation
    ));
    files.push(("lever.dxf".into(), drawing.to_dxf_with(opts.dxf).into()));
    files.push(("lever.svg".into(), to_svg(&drawing).into()));
    if let Some(d) = opts.point_spacing {
        let csv = point_list(&contour, d, false).map_err(|e| step("working curve points", e))?;
        files.push(("working_curve_points.csv".into(), csv.into()));
    }
    Ok(Drawings { files, fits: lines })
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
fn circle_path(center: Point, radius: f64) -> ArcPath {
    let a = center + Vec2::new(radius, 0.0);
    let b = center + Vec2::new(-radius, 0.0);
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
    use hvvt_geometry::PolarCurve;

    /// A pitch circle of radius 24 mm turned so that disk angle θ sits at polar angle θ + 30°:
    /// the place named must be the disk angle, not the polar angle the fitter reports.
    fn circle_disk() -> DiskProfile {
        let n = 72;
        let turn = std::f64::consts::TAU;
        let off = 30f64.to_radians();
        let samples: Vec<PitchSample> = (0..n)
            .map(|k| {
                let angle = k as f64 * turn / n as f64;
                PitchSample {
                    angle,
                    lift: 0.0,
                    psi: angle + off,
                    rho: 24.0,
                }
            })
            .collect();
        let psis: Vec<f64> = samples.iter().map(|s| s.psi).collect();
        let rhos = vec![24.0; n];
        DiskProfile {
            which: Which::Cam,
            pitch: PolarCurve::new(&psis, &rhos).expect("circle"),
            roller_radius: 8.0,
            sense: Sense::Ccw,
            samples,
            min_convex_pitch_radius: (24.0, 0.0),
            undercut: Vec::new(),
        }
    }

    #[test]
    fn a_failed_fit_is_placed_at_the_disk_angle_with_its_bend() {
        let e = GeometryError::NoConvergence {
            hint: 130f64.to_radians(),
            last: 131f64.to_radians(),
            residual: 1.0,
            iterations: 3,
        };
        let at = where_fit_failed(&circle_disk(), &e);
        assert_eq!(
            at, " near cam angle 100.00° (contour radius of curvature 16.0000 mm there)",
            "{at}"
        );
        // Wrapped across 2π: polar angle 25° is disk angle 355°.
        let e = GeometryError::NoConvergence {
            hint: (25f64 + 360.0).to_radians(),
            last: 0.0,
            residual: 1.0,
            iterations: 1,
        };
        assert!(where_fit_failed(&circle_disk(), &e).contains("cam angle 355.00°"));
        let e = GeometryError::InvalidArgument("x");
        assert_eq!(where_fit_failed(&circle_disk(), &e), "");
    }
}
