//! Part drawings for the wire-EDM shop, built from fitted geometry (DESIGN §9): the cam (or
//! eccentric) disc with its bore and DIN 6885 hub keyway, and the intermediate lever with its
//! working curve and axle bores.
//!
//! This module knows parts but no kinematics: it gets the contour as an
//! [`ArcPath`] already fitted in the disc's frame (origin on the shaft axis, y up) and the
//! angles of the keyway datum and of the lift curve's zero in that frame.
//!
//! Layers:
//! - `CONTOUR` — the disc's outer contour, one closed counter-clockwise tangent-continuous
//!   chain of ARCs (LINEs only where straight);
//! - `BORE` — bore and keyway as one closed contour, drawn clockwise (an inner contour);
//! - `REFERENCE` — centre mark, keyway datum line, mark at the lift curve's angle zero;
//! - `WORKING` — the lever's working curve, one tangent-continuous open path;
//! - `AXLES` — the lever's roller-axle bores (CIRCLEs) and its guide point (a cross);
//! - `NOTES` — TEXT: part, design id, units, fit tolerance, sense of rotation, keyway, timing.

use crate::dxf::{Drawing, Entity};
use crate::ExportError;
use hvvt_geometry::arcfit::{ArcPath, Segment};
use hvvt_geometry::{wrap_angle, Point, Vec2};

/// Layer of the cam disc's outer contour.
pub const LAYER_CONTOUR: &str = "CONTOUR";
/// Layer of the bore and keyway.
pub const LAYER_BORE: &str = "BORE";
/// Layer of reference geometry (not cut).
pub const LAYER_REFERENCE: &str = "REFERENCE";
/// Layer of the notes (not cut).
pub const LAYER_NOTES: &str = "NOTES";
/// Layer of the lever's working curve.
pub const LAYER_WORKING: &str = "WORKING";
/// Layer of the lever's axle bores and guide point.
pub const LAYER_AXLES: &str = "AXLES";

/// Default smallest wall between the bore or keyway and the contour, mm.
pub const MIN_WALL_MM: f64 = 2.0;

/// Largest angle between neighbouring segments' tangents accepted as tangent-continuous, rad.
const MAX_JOINT_ANGLE: f64 = 1e-9;

/// Text height of the notes, mm.
const TEXT_HEIGHT: f64 = 2.5;

/// Sense of rotation of a part, seen on the drawing (looking at the x-y plane from +z).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rotation {
    /// Counter-clockwise.
    Ccw,
    /// Clockwise.
    Cw,
}

/// The text of a part's notes layer.
#[derive(Clone, Debug, PartialEq)]
pub struct PartNotes {
    /// Part name, e.g. `cam disc`.
    pub part: String,
    /// Design identity shared by the parts exchanged together.
    pub design_id: String,
    /// The tolerance the contour was fitted to, mm.
    pub fit_tolerance_mm: f64,
    /// Sense of rotation in operation (`None` for a part that does not rotate continuously).
    pub rotation: Option<Rotation>,
    /// Further lines, written as given (ASCII).
    pub extra: Vec<String>,
}

/// The hub keyway of a cam disc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Keyway {
    /// DIN 6885 hub keyway from the standard's table by bore diameter (see
    /// [`din6885_hub_keyway`]).
    Din6885,
    /// A keyway of the given width and hub depth, mm (overrides the table).
    Custom {
        /// Width, mm.
        width_mm: f64,
        /// Hub depth `t2`, mm: the keyway bottom lies `bore/2 + t2` from the axis.
        depth_mm: f64,
    },
}

impl Keyway {
    /// Width and hub depth, mm, for a bore of `bore_diameter_mm`.
    ///
    /// # Errors
    ///
    /// [`ExportError::KeywayNotInTable`] for [`Keyway::Din6885`] outside the table;
    /// [`ExportError::InvalidArgument`] for custom dimensions that are not positive, or a keyway
    /// at least as wide as the bore.
    pub fn dimensions(&self, bore_diameter_mm: f64) -> Result<(f64, f64), ExportError> {
        let (w, t2) = match *self {
            Keyway::Din6885 => din6885_hub_keyway(bore_diameter_mm)?,
            Keyway::Custom { width_mm, depth_mm } => (width_mm, depth_mm),
        };
        if !(w > 0.0 && t2 > 0.0 && w.is_finite() && t2.is_finite()) {
            return Err(ExportError::InvalidArgument(format!(
                "keyway {w} x {t2} mm: width and depth must be positive"
            )));
        }
        if w >= bore_diameter_mm {
            return Err(ExportError::InvalidArgument(format!(
                "keyway width {w} mm is not smaller than the bore {bore_diameter_mm} mm"
            )));
        }
        Ok((w, t2))
    }
}

/// DIN 6885 sheet 1 hub keyway `(width b, hub depth t2)`, mm, for a shaft of `d` mm: over 12 up
/// to 17 mm 5 × 2.3; over 17 up to 22 mm 6 × 2.8; over 22 up to 30 mm 8 × 3.3 (DESIGN §9).
///
/// # Errors
///
/// [`ExportError::KeywayNotInTable`] outside 12 < d ≤ 30 mm.
pub fn din6885_hub_keyway(d: f64) -> Result<(f64, f64), ExportError> {
    if d > 12.0 && d <= 17.0 {
        Ok((5.0, 2.3))
    } else if d > 17.0 && d <= 22.0 {
        Ok((6.0, 2.8))
    } else if d > 22.0 && d <= 30.0 {
        Ok((8.0, 3.3))
    } else {
        Err(ExportError::KeywayNotInTable { bore_diameter: d })
    }
}

fn check_chain(path: &ArcPath, what: &str) -> Result<(), ExportError> {
    if path.segments.is_empty() {
        return Err(ExportError::InvalidArgument(format!(
            "{what} has no segments"
        )));
    }
    let gap = path.max_joint_gap();
    if gap != 0.0 {
        return Err(ExportError::InvalidArgument(format!(
            "{what} does not share its joints exactly (gap {gap:.3e} mm)"
        )));
    }
    let angle = path.max_joint_angle();
    if !(angle <= MAX_JOINT_ANGLE) {
        return Err(ExportError::InvalidArgument(format!(
            "{what} is not tangent-continuous (joint angle {angle:.3e} rad)"
        )));
    }
    Ok(())
}

fn finite(x: f64, what: &str) -> Result<(), ExportError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(ExportError::InvalidArgument(format!(
            "{what} is not finite"
        )))
    }
}

/// Winding number of the closed polygon `poly` about `p` (non-zero: inside).
fn winding(poly: &[Point], p: Point) -> i32 {
    let n = poly.len();
    let mut w = 0;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let side = (b - a).cross(p - a);
        if a.y <= p.y {
            if b.y > p.y && side > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && side < 0.0 {
            w -= 1;
        }
    }
    w
}

/// The bore with its hub keyway as one closed clockwise chain: keyway centreline at
/// `datum` rad, bore radius `r`, keyway width `w`, bottom at `r + t2` from the axis.
fn bore_outline(r: f64, w: f64, t2: f64, datum: f64) -> ArcPath {
    let xs = (r * r - 0.25 * w * w).sqrt();
    let rot = |x: f64, y: f64| (Vec2::new(x, y).rotate(datum)).to_point();
    let a = rot(xs, 0.5 * w);
    let b = rot(r + t2, 0.5 * w);
    let c = rot(r + t2, -0.5 * w);
    let d = rot(xs, -0.5 * w);
    // Counter-clockwise: bore arc A → D the long way, then D → C → B → A; reversed below.
    let ccw = ArcPath {
        segments: vec![
            Segment::Arc {
                center: Point::ORIGIN,
                radius: r,
                start: a,
                end: d,
                ccw: true,
            },
            Segment::Line { start: d, end: c },
            Segment::Line { start: c, end: b },
            Segment::Line { start: b, end: a },
        ],
        closed: true,
        max_deviation: 0.0,
    };
    ccw.reversed()
}

fn note_lines(notes: &PartNotes, path: Option<&ArcPath>) -> Vec<String> {
    let mut lines = vec![
        format!("PART: {}", notes.part),
        format!("DESIGN: {}", notes.design_id),
        "UNITS: mm".to_string(),
    ];
    match path {
        Some(p) => lines.push(format!(
            "FIT TOLERANCE: {} mm ({} arcs, {} lines, max deviation {:.6} mm)",
            notes.fit_tolerance_mm,
            p.arc_count(),
            p.line_count(),
            p.max_deviation
        )),
        None => lines.push(format!("FIT TOLERANCE: {} mm", notes.fit_tolerance_mm)),
    }
    if let Some(r) = notes.rotation {
        lines.push(format!(
            "ROTATION: {} (viewed on this drawing)",
            match r {
                Rotation::Ccw => "counter-clockwise",
                Rotation::Cw => "clockwise",
            }
        ));
    }
    lines.extend(notes.extra.iter().cloned());
    lines
}

fn push_notes(d: &mut Drawing, lines: &[String]) {
    let (lo, _) = d.bounds().unwrap_or((Point::ORIGIN, Point::new(1.0, 1.0)));
    for (i, text) in lines.iter().enumerate() {
        d.push(Entity::Text {
            layer: LAYER_NOTES.to_string(),
            at: Point::new(lo.x, lo.y - 6.0 - 1.6 * TEXT_HEIGHT * i as f64),
            height: TEXT_HEIGHT,
            text: text.clone(),
        });
    }
}

/// The drawing of a cam (or eccentric) disc, with the default wall [`MIN_WALL_MM`].
///
/// See [`cam_disc_with_wall`].
///
/// # Errors
///
/// As [`cam_disc_with_wall`].
pub fn cam_disc(
    contour: &ArcPath,
    bore_diameter_mm: f64,
    keyway: Keyway,
    datum_angle_rad: f64,
    zero_mark_angle_rad: f64,
    notes: &PartNotes,
) -> Result<Drawing, ExportError> {
    cam_disc_with_wall(
        contour,
        bore_diameter_mm,
        keyway,
        datum_angle_rad,
        zero_mark_angle_rad,
        notes,
        MIN_WALL_MM,
    )
}

/// The drawing of a cam (or eccentric) disc: `contour` (in the disc frame, origin on the shaft
/// axis) on layer `CONTOUR` as one closed counter-clockwise chain (reversed if given
/// clockwise); the bore of `bore_diameter_mm` with the hub keyway centred on the direction
/// `datum_angle_rad` on layer `BORE`; centre mark, datum line and a mark at
/// `zero_mark_angle_rad` (the lift curve's angle zero) on `REFERENCE`; notes on `NOTES`,
/// including the angle from the keyway datum to the lift zero.
///
/// The wall check samples the contour at most `min(0.05, wall/4)` mm apart and measures each
/// sample's distance to the bore and keyway outline.
///
/// # Errors
///
/// - [`ExportError::InvalidArgument`]: a contour that is open, empty, not tangent-continuous or
///   does not enclose the axis; a bore or wall that is not positive; non-finite angles;
/// - [`ExportError::KeywayNotInTable`], from [`Keyway::dimensions`];
/// - [`ExportError::BoreTooLarge`]: the contour comes closer than `bore/2 + min_wall_mm` to the
///   axis;
/// - [`ExportError::KeywayCutsContour`]: the keyway reaches outside the contour or closer than
///   `min_wall_mm` to it.
pub fn cam_disc_with_wall(
    contour: &ArcPath,
    bore_diameter_mm: f64,
    keyway: Keyway,
    datum_angle_rad: f64,
    zero_mark_angle_rad: f64,
    notes: &PartNotes,
    min_wall_mm: f64,
) -> Result<Drawing, ExportError> {
    if !contour.closed {
        return Err(ExportError::InvalidArgument(
            "the cam contour must be a closed path".to_string(),
        ));
    }
    check_chain(contour, "the cam contour")?;
    if !(bore_diameter_mm > 0.0 && bore_diameter_mm.is_finite()) {
        return Err(ExportError::InvalidArgument(format!(
            "bore diameter {bore_diameter_mm} mm must be positive"
        )));
    }
    if !(min_wall_mm > 0.0 && min_wall_mm.is_finite()) {
        return Err(ExportError::InvalidArgument(format!(
            "wall thickness {min_wall_mm} mm must be positive"
        )));
    }
    finite(datum_angle_rad, "the keyway datum angle")?;
    finite(zero_mark_angle_rad, "the lift zero angle")?;
    let contour = if contour.signed_area() < 0.0 {
        contour.reversed()
    } else {
        contour.clone()
    };
    let (kw, kt2) = keyway.dimensions(bore_diameter_mm)?;
    let r = 0.5 * bore_diameter_mm;

    // Wall checks on a dense sample of the contour.
    let spacing = (0.25 * min_wall_mm).min(0.05);
    let samples = contour.sample(spacing);
    if winding(&samples, Point::ORIGIN) == 0 {
        return Err(ExportError::InvalidArgument(
            "the cam contour does not enclose the shaft axis".to_string(),
        ));
    }
    let min_radius = samples
        .iter()
        .map(|p| p.to_vec2().length())
        .fold(f64::INFINITY, f64::min);
    if min_radius - r < min_wall_mm {
        return Err(ExportError::BoreTooLarge {
            bore_diameter: bore_diameter_mm,
            min_contour_radius: min_radius,
            min_wall: min_wall_mm,
        });
    }
    let hole = bore_outline(r, kw, kt2, datum_angle_rad);
    let keyway_sides: Vec<Segment> = hole
        .segments
        .iter()
        .filter(|s| matches!(s, Segment::Line { .. }))
        .copied()
        .collect();
    let corners_inside = keyway_sides
        .iter()
        .all(|s| winding(&samples, s.start()) != 0 && winding(&samples, s.end()) != 0);
    let key_wall = if corners_inside {
        samples
            .iter()
            .map(|&p| {
                keyway_sides
                    .iter()
                    .map(|s| s.distance_to(p))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min)
    } else {
        0.0
    };
    if key_wall < min_wall_mm {
        return Err(ExportError::KeywayCutsContour {
            width: kw,
            depth: kt2,
            wall: key_wall,
            min_wall: min_wall_mm,
        });
    }

    let r_max = samples
        .iter()
        .map(|p| p.to_vec2().length())
        .fold(0.0, f64::max);
    let mut d = Drawing::new();
    d.add_layer(LAYER_CONTOUR, 1);
    d.add_layer(LAYER_BORE, 5);
    d.add_layer(LAYER_REFERENCE, 3);
    d.add_layer(LAYER_NOTES, 7);
    d.push(Entity::Path {
        layer: LAYER_CONTOUR.to_string(),
        path: contour.clone(),
    });
    d.push(Entity::Path {
        layer: LAYER_BORE.to_string(),
        path: hole,
    });
    // Centre mark inside the bore.
    let m = 0.4 * r;
    d.push(Entity::line(
        LAYER_REFERENCE,
        Point::new(-m, 0.0),
        Point::new(m, 0.0),
    ));
    d.push(Entity::line(
        LAYER_REFERENCE,
        Point::new(0.0, -m),
        Point::new(0.0, m),
    ));
    // Keyway datum line: the keyway centreline, from the axis to beyond the contour.
    let ud = Vec2::from_angle(datum_angle_rad);
    d.push(Entity::line(
        LAYER_REFERENCE,
        Point::ORIGIN,
        (ud * (r_max + 5.0)).to_point(),
    ));
    // Mark at the lift curve's angle zero, outside the contour.
    let uz = Vec2::from_angle(zero_mark_angle_rad);
    d.push(Entity::line(
        LAYER_REFERENCE,
        (uz * (r_max + 2.0)).to_point(),
        (uz * (r_max + 7.0)).to_point(),
    ));
    d.push(Entity::Text {
        layer: LAYER_NOTES.to_string(),
        at: (uz * (r_max + 8.0)).to_point(),
        height: TEXT_HEIGHT,
        text: "LIFT 0".to_string(),
    });
    let mut lines = note_lines(notes, Some(&contour));
    lines.push(format!(
        "BORE: {bore_diameter_mm} mm, HUB KEYWAY {kw} x {kt2} mm{} (datum = keyway centreline)",
        if keyway == Keyway::Din6885 {
            " DIN 6885"
        } else {
            ""
        }
    ));
    lines.push(format!(
        "LIFT ZERO: {:.4} deg counter-clockwise from the keyway datum",
        wrap_angle(zero_mark_angle_rad - datum_angle_rad).to_degrees()
    ));
    push_notes(&mut d, &lines);
    d.validate()?;
    Ok(d)
}

/// The drawing of the intermediate lever: `working_curve` on layer `WORKING` as one
/// tangent-continuous path; the roller-axle bores `(centre, diameter mm)` as CIRCLEs and the
/// guide point as a small cross on layer `AXLES`; notes on `NOTES`.
///
/// # Errors
///
/// [`ExportError::InvalidArgument`] for an empty or not tangent-continuous working curve, a
/// bore whose diameter is not positive, or non-finite points.
pub fn lever(
    working_curve: &ArcPath,
    bores: &[(Point, f64)],
    guide_point: Point,
    notes: &PartNotes,
) -> Result<Drawing, ExportError> {
    check_chain(working_curve, "the working curve")?;
    for &(c, dia) in bores {
        if !(c.is_finite() && dia > 0.0 && dia.is_finite()) {
            return Err(ExportError::InvalidArgument(format!(
                "axle bore at ({}, {}) with diameter {dia} mm",
                c.x, c.y
            )));
        }
    }
    if !guide_point.is_finite() {
        return Err(ExportError::InvalidArgument(
            "the guide point is not finite".to_string(),
        ));
    }
    let mut d = Drawing::new();
    d.add_layer(LAYER_WORKING, 1);
    d.add_layer(LAYER_AXLES, 5);
    d.add_layer(LAYER_NOTES, 7);
    d.push(Entity::Path {
        layer: LAYER_WORKING.to_string(),
        path: working_curve.clone(),
    });
    for &(center, dia) in bores {
        d.push(Entity::Circle {
            layer: LAYER_AXLES.to_string(),
            center,
            radius: 0.5 * dia,
        });
    }
    let g = guide_point;
    let s = 1.5;
    d.push(Entity::line(
        LAYER_AXLES,
        Point::new(g.x - s, g.y),
        Point::new(g.x + s, g.y),
    ));
    d.push(Entity::line(
        LAYER_AXLES,
        Point::new(g.x, g.y - s),
        Point::new(g.x, g.y + s),
    ));
    let mut lines = note_lines(notes, Some(working_curve));
    lines.push(format!("GUIDE POINT: ({:.4}, {:.4}) mm", g.x, g.y));
    push_notes(&mut d, &lines);
    d.validate()?;
    Ok(d)
}
