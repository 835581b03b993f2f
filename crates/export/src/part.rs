//! Part drawings for the wire-EDM shop, built from fitted geometry (docs/conventions.md: Drawings): the cam (or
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
use crate::plot::label_number;
use crate::ExportError;
use hvvt_geometry::arcfit::{ArcPath, Segment};
use hvvt_geometry::{Point, Vec2};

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
    /// DIN 6885-1 hub keyway from the standard's table by bore diameter (see
    /// [`din6885_hub_keyway`] and [`DIN6885_1`]).
    Din6885,
    /// A keyway of the given width and hub depth (for a bore the table does not cover, or a
    /// key that is not DIN 6885-1).
    Explicit {
        /// Keyway width `b`, mm.
        width_mm: f64,
        /// Hub depth `t2`, mm: the keyway bottom lies `bore/2 + t2` from the axis.
        depth_mm: f64,
    },
    /// No keyway: a plain bore (the disc is located some other way; the datum line on
    /// `REFERENCE` stays the angular datum).
    None,
}

impl Keyway {
    /// Width and hub depth, mm, for a bore of `bore_diameter_mm`; `None` for [`Keyway::None`].
    ///
    /// # Errors
    ///
    /// [`ExportError::KeywayNotInTable`] for [`Keyway::Din6885`] outside the table;
    /// [`ExportError::InvalidArgument`] for explicit dimensions that are not positive, or a
    /// keyway at least as wide as the bore.
    pub fn dimensions(&self, bore_diameter_mm: f64) -> Result<Option<(f64, f64)>, ExportError> {
        let (w, t2) = match *self {
            Keyway::None => return Ok(None),
            Keyway::Din6885 => din6885_hub_keyway(bore_diameter_mm)?,
            Keyway::Explicit { width_mm, depth_mm } => (width_mm, depth_mm),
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
        Ok(Some((w, t2)))
    }
}

/// One row of the DIN 6885-1 table (parallel keys, deep pattern; DIN 6885 Blatt 1, August
/// 1968): the key and its grooves for shafts of diameter `over_mm < d ≤ up_to_mm`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Din6885Row {
    /// The range starts above this shaft diameter ("über"), mm (exclusive).
    pub over_mm: f64,
    /// The range ends at this shaft diameter ("bis"), mm (inclusive).
    pub up_to_mm: f64,
    /// Key and keyway width `b`, mm.
    pub width_mm: f64,
    /// Key height `h`, mm.
    pub height_mm: f64,
    /// Shaft keyway depth `t1`, mm.
    pub shaft_depth_mm: f64,
    /// Hub keyway depth `t2` (with back clearance, "bei Rückenspiel"), mm: the keyway bottom
    /// lies `d/2 + t2` from the axis.
    pub hub_depth_mm: f64,
}

const fn row(over: f64, up_to: f64, b: f64, h: f64, t1: f64, t2: f64) -> Din6885Row {
    Din6885Row {
        over_mm: over,
        up_to_mm: up_to,
        width_mm: b,
        height_mm: h,
        shaft_depth_mm: t1,
        hub_depth_mm: t2,
    }
}

/// DIN 6885-1:1968-08 "Mitnehmerverbindungen ohne Anzug; Passfedern, Nuten, hohe Form", the
/// whole table of shaft diameters (over 6 up to 500 mm): width `b`, height `h`, shaft depth
/// `t1` and hub depth `t2` with back clearance, all mm. Each range is "über … bis …": the lower
/// bound exclusive, the upper inclusive, so a 17 mm shaft takes 5 × 2.3 and a 22 mm shaft
/// 6 × 2.8 (docs/conventions.md: Drawings). The table starts above 6 mm: a 6 mm shaft is not covered.
pub const DIN6885_1: [Din6885Row; 26] = [
    row(6.0, 8.0, 2.0, 2.0, 1.2, 1.0),
    row(8.0, 10.0, 3.0, 3.0, 1.8, 1.4),
    row(10.0, 12.0, 4.0, 4.0, 2.5, 1.8),
    row(12.0, 17.0, 5.0, 5.0, 3.0, 2.3),
    row(17.0, 22.0, 6.0, 6.0, 3.5, 2.8),
    row(22.0, 30.0, 8.0, 7.0, 4.0, 3.3),
    row(30.0, 38.0, 10.0, 8.0, 5.0, 3.3),
    row(38.0, 44.0, 12.0, 8.0, 5.0, 3.3),
    row(44.0, 50.0, 14.0, 9.0, 5.5, 3.8),
    row(50.0, 58.0, 16.0, 10.0, 6.0, 4.3),
    row(58.0, 65.0, 18.0, 11.0, 7.0, 4.4),
    row(65.0, 75.0, 20.0, 12.0, 7.5, 4.9),
    row(75.0, 85.0, 22.0, 14.0, 9.0, 5.4),
    row(85.0, 95.0, 25.0, 14.0, 9.0, 5.4),
    row(95.0, 110.0, 28.0, 16.0, 10.0, 6.4),
    row(110.0, 130.0, 32.0, 18.0, 11.0, 7.4),
    row(130.0, 150.0, 36.0, 20.0, 12.0, 8.4),
    row(150.0, 170.0, 40.0, 22.0, 13.0, 9.4),
    row(170.0, 200.0, 45.0, 25.0, 15.0, 10.4),
    row(200.0, 230.0, 50.0, 28.0, 17.0, 11.4),
    row(230.0, 260.0, 56.0, 32.0, 20.0, 12.4),
    row(260.0, 290.0, 63.0, 32.0, 20.0, 12.4),
    row(290.0, 330.0, 70.0, 36.0, 22.0, 14.4),
    row(330.0, 380.0, 80.0, 40.0, 25.0, 15.4),
    row(380.0, 440.0, 90.0, 45.0, 28.0, 17.4),
    row(440.0, 500.0, 100.0, 50.0, 31.0, 19.5),
];

/// The DIN 6885-1 row for a shaft of `d` mm (`over_mm < d ≤ up_to_mm`); `None` outside
/// 6 < d ≤ 500 mm.
pub fn din6885_row(d: f64) -> Option<&'static Din6885Row> {
    DIN6885_1.iter().find(|r| d > r.over_mm && d <= r.up_to_mm)
}

/// DIN 6885-1 hub keyway `(width b, hub depth t2)`, mm, for a shaft (bore) of `d` mm, from
/// [`DIN6885_1`]: e.g. over 12 up to 17 mm 5 × 2.3; over 17 up to 22 mm 6 × 2.8; over 22 up to
/// 30 mm 8 × 3.3 (docs/conventions.md: Drawings).
///
/// # Errors
///
/// [`ExportError::KeywayNotInTable`] outside 6 < d ≤ 500 mm (the error names the explicit
/// width and depth, or no keyway, as what to give instead).
pub fn din6885_hub_keyway(d: f64) -> Result<(f64, f64), ExportError> {
    din6885_row(d)
        .map(|r| (r.width_mm, r.hub_depth_mm))
        .ok_or(ExportError::KeywayNotInTable { bore_diameter: d })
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

/// The bore without a keyway as one closed clockwise chain of two half circles, starting in the
/// datum direction (so the chain has the same first point as a keyed bore would have on its
/// centreline).
fn plain_bore(r: f64, datum: f64) -> ArcPath {
    let a = (Vec2::from_angle(datum) * r).to_point();
    let b = (Vec2::from_angle(datum) * -r).to_point();
    let half = |start, end| Segment::Arc {
        center: Point::ORIGIN,
        radius: r,
        start,
        end,
        ccw: false,
    };
    ArcPath {
        segments: vec![half(a, b), half(b, a)],
        closed: true,
        max_deviation: 0.0,
    }
}

/// Checks that the keyway's corners lie inside the contour and that its sides keep
/// `min_wall_mm` from every contour sample.
fn check_keyway_wall(
    hole: &ArcPath,
    samples: &[Point],
    kw: f64,
    kt2: f64,
    min_wall_mm: f64,
) -> Result<(), ExportError> {
    let keyway_sides: Vec<Segment> = hole
        .segments
        .iter()
        .filter(|s| matches!(s, Segment::Line { .. }))
        .copied()
        .collect();
    let corners_inside = keyway_sides
        .iter()
        .all(|s| winding(samples, s.start()) != 0 && winding(samples, s.end()) != 0);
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
    Ok(())
}

/// The one lift-zero note of a disc drawing, in the one convention the drawings use: the angle
/// from the keyway datum (centreline) to the lift curve's angle zero, counter-clockwise as seen
/// on the drawing, in `[0, 360)` degrees, e.g. `LIFT ZERO: 270.0000 deg counter-clockwise from
/// the keyway datum (0 to 360)`. Angles in radians, in the disc frame.
///
/// [`cam_disc`] writes it; callers should not add a second lift-zero line to
/// [`PartNotes::extra`].
pub fn lift_zero_note(datum_angle_rad: f64, zero_mark_angle_rad: f64) -> String {
    let mut deg = (zero_mark_angle_rad - datum_angle_rad)
        .to_degrees()
        .rem_euclid(360.0);
    // Printed to 4 decimals: 359.99996 would read "360.0000", which is 0.
    if format!("{deg:.4}") == "360.0000" {
        deg = 0.0;
    }
    format!("LIFT ZERO: {deg:.4} deg counter-clockwise from the keyway datum (0 to 360)")
}

/// The note line of a disc's roller radius and its lift, naming which lift is meant, e.g.
/// `ROLLER RADIUS 8 MM; MAX ROLLER LIFT 8.0000 MM (ON THIS DISC); MAX VALVE LIFT 9.0000 MM`.
///
/// `roller_radius_mm`, `max_roller_lift_mm` in mm; `max_valve_lift_mm` (mm) is the valve's
/// maximum lift the disc takes part in, `None` to leave it out. Numbers a user typed (the
/// radius) are printed by [`label_number`], computed lifts to 0.1 µm.
pub fn lift_note(
    roller_radius_mm: f64,
    max_roller_lift_mm: f64,
    max_valve_lift_mm: Option<f64>,
) -> String {
    let mut s = format!(
        "ROLLER RADIUS {} MM; MAX ROLLER LIFT {:.4} MM (ON THIS DISC)",
        label_number(roller_radius_mm),
        max_roller_lift_mm
    );
    if let Some(v) = max_valve_lift_mm {
        s.push_str(&format!("; MAX VALVE LIFT {v:.4} MM"));
    }
    s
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
    let key = keyway.dimensions(bore_diameter_mm)?;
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
    let hole = match key {
        Some((kw, kt2)) => {
            let hole = bore_outline(r, kw, kt2, datum_angle_rad);
            check_keyway_wall(&hole, &samples, kw, kt2, min_wall_mm)?;
            hole
        }
        None => plain_bore(r, datum_angle_rad),
    };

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
    lines.push(match (key, keyway) {
        (Some((kw, kt2)), Keyway::Din6885) => format!(
            "BORE: {} mm, HUB KEYWAY {} x {} mm DIN 6885-1 (datum = keyway centreline)",
            label_number(bore_diameter_mm),
            label_number(kw),
            label_number(kt2)
        ),
        (Some((kw, kt2)), _) => format!(
            "BORE: {} mm, HUB KEYWAY {} x {} mm (width x hub depth; datum = keyway centreline)",
            label_number(bore_diameter_mm),
            label_number(kw),
            label_number(kt2)
        ),
        (None, _) => format!(
            "BORE: {} mm, NO KEYWAY (datum = the REFERENCE line from the centre)",
            label_number(bore_diameter_mm)
        ),
    });
    lines.push(lift_zero_note(datum_angle_rad, zero_mark_angle_rad));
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

/// The drawing of the intermediate lever as a part: its closed outline (`body.outline`, the
/// working contour with runouts, fillets, bosses and waists) on layer `CONTOUR`, each axle
/// bore as a closed clockwise pair of half circles on `BORE` (noted with `fit`, e.g. `H7`),
/// the working contour alone as it was fitted (`working_curve`, the exact part of the
/// outline the rocker roller runs on, for inspection, not cut) on `WORKING`, the guide point
/// as a cross on `REFERENCE`, notes on `NOTES`.
///
/// # Errors
///
/// [`ExportError::InvalidArgument`] for an outline that is not closed and tangent-continuous,
/// a working curve that is not tangent-continuous, a bore that is not positive or a guide
/// point that is not finite.
pub fn lever_part(
    body: &hvvt_synthesis::lever_body::LeverBody,
    working_curve: &ArcPath,
    guide_point: Point,
    fit: &str,
    notes: &PartNotes,
) -> Result<Drawing, ExportError> {
    if !body.outline.closed {
        return Err(ExportError::InvalidArgument(
            "the lever outline must be a closed path".to_string(),
        ));
    }
    check_chain(&body.outline, "the lever outline")?;
    check_chain(working_curve, "the working curve")?;
    if !guide_point.is_finite() {
        return Err(ExportError::InvalidArgument(
            "the guide point is not finite".to_string(),
        ));
    }
    let mut d = Drawing::new();
    d.add_layer(LAYER_CONTOUR, 1);
    d.add_layer(LAYER_BORE, 5);
    d.add_layer(LAYER_WORKING, 4);
    d.add_layer(LAYER_REFERENCE, 3);
    d.add_layer(LAYER_NOTES, 7);
    let outline = if body.outline.signed_area() < 0.0 {
        body.outline.reversed()
    } else {
        body.outline.clone()
    };
    d.push(Entity::Path {
        layer: LAYER_CONTOUR.to_string(),
        path: outline,
    });
    for &(c, dia) in &body.bores {
        if !(c.is_finite() && dia > 0.0 && dia.is_finite()) {
            return Err(ExportError::InvalidArgument(format!(
                "axle bore at ({}, {}) with diameter {dia} mm",
                c.x, c.y
            )));
        }
        let hole = plain_bore(0.5 * dia, 0.0);
        let shift = |p: Point| Point::new(p.x + c.x, p.y + c.y);
        let segments = hole
            .segments
            .iter()
            .map(|s| match *s {
                Segment::Arc {
                    radius,
                    start,
                    end,
                    ccw,
                    ..
                } => Segment::Arc {
                    center: c,
                    radius,
                    start: shift(start),
                    end: shift(end),
                    ccw,
                },
                Segment::Line { start, end } => Segment::Line {
                    start: shift(start),
                    end: shift(end),
                },
            })
            .collect();
        d.push(Entity::Path {
            layer: LAYER_BORE.to_string(),
            path: ArcPath {
                segments,
                closed: true,
                max_deviation: 0.0,
            },
        });
    }
    d.push(Entity::Path {
        layer: LAYER_WORKING.to_string(),
        path: working_curve.clone(),
    });
    let g = guide_point;
    let s = 1.5;
    d.push(Entity::line(
        LAYER_REFERENCE,
        Point::new(g.x - s, g.y),
        Point::new(g.x + s, g.y),
    ));
    d.push(Entity::line(
        LAYER_REFERENCE,
        Point::new(g.x, g.y - s),
        Point::new(g.x, g.y + s),
    ));
    let mut lines = note_lines(notes, Some(working_curve));
    lines.push(format!(
        "OUTLINE (CONTOUR): {} arcs, {} lines; the working contour also alone on its own layer, not cut",
        body.outline.arc_count(),
        body.outline.line_count()
    ));
    let dias: Vec<String> = body
        .bores
        .iter()
        .map(|&(c, dia)| format!("D{} {fit} AT ({:.4}, {:.4})", label_number(dia), c.x, c.y))
        .collect();
    lines.push(format!("AXLE BORES (BORE): {}", dias.join("; ")));
    let m = body
        .moments()
        .map_err(|e| ExportError::InvalidArgument(format!("the lever outline's area: {e}")))?;
    if let (Some(c), Some(j)) = (m.centroid(), m.polar_about_centroid()) {
        lines.push(format!(
            "SECTION (CONTOUR MINUS BORES): AREA {:.4} MM2, CENTROID ({:.4}, {:.4}) MM, POLAR MOMENT {:.2} MM4 ABOUT IT",
            m.area, c.x, c.y, j
        ));
    }
    lines.push(format!("GUIDE POINT: ({:.4}, {:.4}) mm", g.x, g.y));
    push_notes(&mut d, &lines);
    d.validate()?;
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dxf::{read, DxfOptions, DxfVersion};
    use hvvt_geometry::arcfit::{fit_arcs_with_breaks, fit_closed};
    use hvvt_geometry::{ParamCurve, PolarCurve};
    use std::f64::consts::TAU;
    use std::path::{Path, PathBuf};
    use std::process::Command;

    const TOL: f64 = 0.0005;

    /// 3-4-5 polynomial rise 0 → 1 on u ∈ [0, 1].
    fn s345(u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
    }

    /// Test cam: base radius 20 mm, 8 mm lift rising over 0–75°, falling over 75–150°.
    fn test_cam() -> PolarCurve {
        let n = 1440;
        let rise = 75f64.to_radians();
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let r: Vec<f64> = ang
            .iter()
            .map(|&p| {
                let lift = if p <= rise {
                    s345(p / rise)
                } else {
                    s345((2.0 * rise - p) / rise)
                };
                20.0 + 8.0 * lift
            })
            .collect();
        PolarCurve::new(&ang, &r).expect("cam")
    }

    fn notes(part: &str) -> PartNotes {
        PartNotes {
            part: part.to_string(),
            design_id: "test-0001".to_string(),
            fit_tolerance_mm: TOL,
            rotation: Some(Rotation::Ccw),
            extra: vec![],
        }
    }

    fn tmp() -> tempfile::TempDir {
        tempfile::tempdir().expect("temp dir")
    }

    /// Runs the acceptance gate; `None` when the venv or the gate is missing, after one line on
    /// the terminal saying so (written past the test harness's capture, so it shows on a
    /// passing run) — and a panic instead when `CI` is set, where a skipped gate is a failure.
    fn gate(file: &Path, args: &[String]) -> Option<(bool, String)> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let py = std::env::var_os("HVVT_PYTHON")
            .map(PathBuf::from)
            .unwrap_or_else(|| root.join(".venv/bin/python"));
        let script = std::env::var_os("HVVT_DXF_GATE")
            .map(PathBuf::from)
            .unwrap_or_else(|| root.join("../shared/tools/check_dxf.py"));
        if !py.exists() || !script.exists() {
            let msg = format!(
                "DXF gate skipped: {} or {} missing; to run it: python3 -m venv .venv && \
                 .venv/bin/pip install ezdxf numpy (or set HVVT_PYTHON, HVVT_DXF_GATE)",
                py.display(),
                script.display()
            );
            assert!(std::env::var_os("CI").is_none(), "CI is set: {msg}");
            // Once per test binary, not once per drawing tested.
            static SAID: std::sync::Once = std::sync::Once::new();
            SAID.call_once(|| {
                use std::io::Write as _;
                let _ = writeln!(std::io::stderr(), "note: {msg}");
            });
            return None;
        }
        let out = Command::new(&py)
            .arg(&script)
            .arg(file)
            .args(args)
            .output()
            .expect("run gate");
        let text = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        Some((out.status.success(), text))
    }

    fn write_points_csv(dir: &Path, pts: &[Point]) -> PathBuf {
        let mut s = String::from("x,y\n");
        for p in pts {
            s.push_str(&format!("{},{}\n", p.x, p.y));
        }
        let path = dir.join("points.csv");
        std::fs::write(&path, s).expect("csv");
        path
    }

    /// Re-reads the entities of `layer` and checks them one by one against `path`: kind,
    /// centre, radius and end points recomputed from the angles within 1e-9 mm.
    fn check_layer_against(text: &str, layer: &str, path: &ArcPath) {
        let ents: Vec<read::Ent> = read::entities(text)
            .into_iter()
            .filter(|e| e.layer() == layer)
            .collect();
        assert_eq!(ents.len(), path.segments.len(), "{layer}: entity count");
        for (e, s) in ents.iter().zip(&path.segments) {
            let (a, b) = e.ends();
            let (p, q) = match *s {
                Segment::Line { start, end } => {
                    assert_eq!(e.kind, "LINE");
                    (start, end)
                }
                Segment::Arc {
                    center,
                    radius,
                    start,
                    end,
                    ccw,
                } => {
                    assert_eq!(e.kind, "ARC");
                    assert!((e.f(10) - center.x).abs() <= 1e-12);
                    assert!((e.f(20) - center.y).abs() <= 1e-12);
                    assert_eq!(e.f(40), radius);
                    if ccw {
                        (start, end)
                    } else {
                        (end, start)
                    }
                }
            };
            let tol = 1e-9 * (1.0 + e.f(40).max(0.0) * 1e-3);
            assert!(
                Point::new(a.0, a.1).distance(p) < tol,
                "{layer}: start {a:?} vs {p:?}"
            );
            assert!(
                Point::new(b.0, b.1).distance(q) < tol,
                "{layer}: end {b:?} vs {q:?}"
            );
        }
    }

    #[test]
    fn cam_disc_passes_reader_and_gate() {
        let cam = test_cam();
        let contour = fit_closed(&cam, TOL).expect("fit");
        println!(
            "test cam at {TOL} mm: {} arcs, {} lines, max deviation {:.4e} mm",
            contour.arc_count(),
            contour.line_count(),
            contour.max_deviation
        );
        let datum = 0.5;
        let d = cam_disc(
            &contour,
            17.0,
            Keyway::Din6885,
            datum,
            0.0,
            &notes("cam disc"),
        )
        .expect("drawing");
        let dir = tmp();
        let (t0, t1) = cam.domain();
        let n = 12_000;
        let pts: Vec<Point> = (0..n)
            .map(|i| cam.eval(t0 + (t1 - t0) * i as f64 / n as f64))
            .collect();
        let csv = write_points_csv(dir.path(), &pts);
        for (name, opts) in [
            ("cam_r12.dxf", DxfOptions::default()),
            (
                "cam_r2000.dxf",
                DxfOptions {
                    version: DxfVersion::R2000,
                    polylines: false,
                },
            ),
            (
                "cam_r2000_poly.dxf",
                DxfOptions {
                    version: DxfVersion::R2000,
                    polylines: true,
                },
            ),
        ] {
            let file = dir.path().join(name);
            d.write_dxf(&file, opts).expect("write");
            let text = std::fs::read_to_string(&file).expect("read");
            if !opts.polylines {
                check_layer_against(&text, LAYER_CONTOUR, &contour);
                let bore = d
                    .on_layer(LAYER_BORE)
                    .find_map(|e| match e {
                        Entity::Path { path, .. } => Some(path.clone()),
                        _ => None,
                    })
                    .expect("bore");
                check_layer_against(&text, LAYER_BORE, &bore);
                assert_eq!(bore.segments.len(), 4);
                assert!(bore.signed_area() < 0.0);
            }
            let args: Vec<String> = [
                "--smooth",
                LAYER_CONTOUR,
                "--closed",
                LAYER_BORE,
                "--against",
                &format!("{LAYER_CONTOUR}:{}", csv.display()),
                "--tol",
                "0.001",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect();
            if let Some((ok, out)) = gate(&file, &args) {
                println!("{name}: {}", out.trim());
                assert!(ok, "gate failed on {name}:\n{out}");
            }
        }
        let svg = crate::svg::to_svg(&d);
        assert!(svg.contains("<g id=\"CONTOUR\"") && svg.contains("</svg>"));
        std::fs::write(dir.path().join("cam.svg"), svg).expect("svg");
    }

    #[test]
    fn lever_passes_reader_and_gate() {
        // Working curve: a zero-lift circular arc of radius 30 about (0, 0) from -20° to 20°,
        // then a smooth lift flank (an exact curve continuing tangentially).
        struct Flank;
        impl ParamCurve for Flank {
            fn domain(&self) -> (f64, f64) {
                (-0.35, 1.2)
            }
            // Radius 30 up to t = 0.35, then growing smoothly: r(t) = 30 + 4·(t − 0.35)³.
            fn eval(&self, t: f64) -> Point {
                let r = 30.0 + 4.0 * (t - 0.35).max(0.0).powi(3);
                (Vec2::from_angle(t) * r).to_point()
            }
            fn deriv(&self, t: f64) -> Vec2 {
                let u = (t - 0.35).max(0.0);
                let (r, r1) = (30.0 + 4.0 * u.powi(3), 12.0 * u * u);
                let e = Vec2::from_angle(t);
                e * r1 + e.perp() * r
            }
            fn deriv2(&self, t: f64) -> Vec2 {
                let u = (t - 0.35).max(0.0);
                let (r, r1, r2) = (30.0 + 4.0 * u.powi(3), 12.0 * u * u, 24.0 * u);
                let e = Vec2::from_angle(t);
                e * (r2 - r) + e.perp() * (2.0 * r1)
            }
        }
        let c = Flank;
        let (t0, t1) = c.domain();
        let path = fit_arcs_with_breaks(&c, t0, t1, &[0.35], false, TOL).expect("fit");
        println!(
            "test lever at {TOL} mm: {} arcs, {} lines, max deviation {:.4e} mm",
            path.arc_count(),
            path.line_count(),
            path.max_deviation
        );
        // The zero-lift arc comes out as one arc of radius 30 (within the fit).
        assert!(path.segments.iter().any(|s| matches!(*s,
            Segment::Arc { radius, .. } if (radius - 30.0).abs() < 1e-9)));
        let bores = [(Point::new(-10.0, 5.0), 8.0), (Point::new(5.0, -12.0), 6.0)];
        let d = lever(&path, &bores, Point::new(-5.0, -5.0), &notes("lever")).expect("lever");
        let dir = tmp();
        let n = 6000;
        let pts: Vec<Point> = (0..=n)
            .map(|i| c.eval(t0 + (t1 - t0) * i as f64 / n as f64))
            .collect();
        let csv = write_points_csv(dir.path(), &pts);
        for version in [DxfVersion::R12, DxfVersion::R2000] {
            let file = dir.path().join(format!("lever_{version:?}.dxf"));
            d.write_dxf(
                &file,
                DxfOptions {
                    version,
                    polylines: false,
                },
            )
            .expect("write");
            let text = std::fs::read_to_string(&file).expect("read");
            check_layer_against(&text, LAYER_WORKING, &path);
            let circles = read::entities(&text)
                .into_iter()
                .filter(|e| e.kind == "CIRCLE" && e.layer() == LAYER_AXLES)
                .count();
            assert_eq!(circles, 2);
            let args = [
                "--path".to_string(),
                LAYER_WORKING.to_string(),
                "--against".to_string(),
                format!("{LAYER_WORKING}:{}", csv.display()),
                "--tol".to_string(),
                "0.001".to_string(),
            ];
            if let Some((ok, out)) = gate(&file, &args) {
                println!("lever {version:?}: {}", out.trim());
                assert!(ok, "gate failed:\n{out}");
            }
        }
        std::fs::write(dir.path().join("lever.svg"), crate::svg::to_svg(&d)).expect("svg");
    }

    #[test]
    fn bad_bores_and_keyways_are_rejected() {
        let contour = fit_closed(&test_cam(), 0.002).expect("fit");
        let n = notes("cam disc");
        // Base radius 20: a 38 mm bore leaves 1 mm of wall.
        let e = cam_disc(
            &contour,
            38.0,
            Keyway::Explicit {
                width_mm: 8.0,
                depth_mm: 3.3,
            },
            0.0,
            0.0,
            &n,
        )
        .expect_err("too large");
        assert!(matches!(e, ExportError::BoreTooLarge { .. }), "{e}");
        assert!(e.to_string().contains("too large"));
        // A deep keyway reaching through the base circle.
        let e = cam_disc(
            &contour,
            17.0,
            Keyway::Explicit {
                width_mm: 5.0,
                depth_mm: 12.0,
            },
            3.5,
            0.0,
            &n,
        )
        .expect_err("cuts");
        assert!(
            matches!(e, ExportError::KeywayCutsContour { wall, .. } if wall == 0.0),
            "{e}"
        );
        // Within 2 mm of the contour but not through it.
        let e = cam_disc(
            &contour,
            17.0,
            Keyway::Explicit {
                width_mm: 5.0,
                depth_mm: 10.5,
            },
            3.5,
            0.0,
            &n,
        )
        .expect_err("thin wall");
        assert!(
            matches!(e, ExportError::KeywayCutsContour { wall, .. } if wall > 0.0 && wall < 2.0),
            "{e}"
        );
        // Outside the DIN table.
        let e = cam_disc(&contour, 6.0, Keyway::Din6885, 0.0, 0.0, &n).expect_err("table");
        assert!(matches!(e, ExportError::KeywayNotInTable { .. }), "{e}");
        // Open contour.
        let mut open = contour.clone();
        open.closed = false;
        assert!(cam_disc(&open, 17.0, Keyway::Din6885, 0.0, 0.0, &n).is_err());
    }

    #[test]
    fn bad_lever_input_is_rejected() {
        let path = fit_closed(&test_cam(), 0.002).expect("fit");
        let n = notes("lever");
        assert!(lever(&path, &[(Point::ORIGIN, 0.0)], Point::ORIGIN, &n).is_err());
        assert!(lever(&path, &[], Point::new(f64::NAN, 0.0), &n).is_err());
        let mut kinked = path.clone();
        kinked.segments.truncate(3);
        kinked.segments[2] = Segment::Line {
            start: kinked.segments[2].start(),
            end: Point::new(100.0, 100.0),
        };
        kinked.closed = false;
        assert!(lever(&kinked, &[], Point::ORIGIN, &n).is_err());
    }

    #[test]
    fn din_table() {
        // docs/conventions.md: Drawings's three rows, with the standard's "over … up to and including" bounds.
        assert_eq!(din6885_hub_keyway(17.0).ok(), Some((5.0, 2.3)));
        assert_eq!(din6885_hub_keyway(12.001).ok(), Some((5.0, 2.3)));
        assert_eq!(din6885_hub_keyway(17.001).ok(), Some((6.0, 2.8)));
        assert_eq!(din6885_hub_keyway(20.0).ok(), Some((6.0, 2.8)));
        assert_eq!(din6885_hub_keyway(22.0).ok(), Some((6.0, 2.8)));
        assert_eq!(din6885_hub_keyway(22.5).ok(), Some((8.0, 3.3)));
        assert_eq!(din6885_hub_keyway(25.0).ok(), Some((8.0, 3.3)));
        assert_eq!(din6885_hub_keyway(30.0).ok(), Some((8.0, 3.3)));
        // Rows of DIN 6885-1:1968-08 below and above them, at their upper bounds.
        for (d, b, t2) in [
            (8.0, 2.0, 1.0),
            (10.0, 3.0, 1.4),
            (12.0, 4.0, 1.8),
            (38.0, 10.0, 3.3),
            (44.0, 12.0, 3.3),
            (50.0, 14.0, 3.8),
            (58.0, 16.0, 4.3),
            (65.0, 18.0, 4.4),
            (110.0, 28.0, 6.4),
            (500.0, 100.0, 19.5),
        ] {
            assert_eq!(din6885_hub_keyway(d).ok(), Some((b, t2)), "d = {d}");
        }
        assert_eq!(din6885_hub_keyway(30.5).ok(), Some((10.0, 3.3)));
        assert_eq!(din6885_hub_keyway(6.5).ok(), Some((2.0, 1.0)));
        // "Over 6": a 6 mm shaft is below the table, as is anything above 500 mm.
        for d in [6.0, 5.0, 500.5, f64::NAN] {
            assert!(din6885_hub_keyway(d).is_err(), "d = {d}");
        }
        // The table is contiguous and increasing, and every row's key fits its grooves
        // (t1 + t2 exceeds h by the back clearance of 0.2 to 0.5 mm).
        for w in DIN6885_1.windows(2) {
            assert_eq!(w[0].up_to_mm, w[1].over_mm);
            assert!(w[1].width_mm > w[0].width_mm);
        }
        for r in &DIN6885_1 {
            let clearance = r.shaft_depth_mm + r.hub_depth_mm - r.height_mm;
            assert!(
                (0.19..=0.51).contains(&clearance),
                "{r:?}: clearance {clearance}"
            );
            assert!(r.width_mm < r.over_mm, "{r:?}: key wider than the shaft");
        }
        // The error names what to give instead.
        let msg = din6885_hub_keyway(6.0).expect_err("6 mm").to_string();
        assert!(
            msg.contains("keyway_width")
                && msg.contains("keyway_depth")
                && msg.contains("\"none\"")
                && msg.contains("bore of 6 mm"),
            "{msg}"
        );
    }

    #[test]
    fn explicit_and_no_keyway() {
        let contour = fit_closed(&test_cam(), 0.002).expect("fit");
        let n = notes("cam disc");
        // A 6 mm bore (not in the table) with an explicit 2 x 1 keyway.
        let d = cam_disc(
            &contour,
            6.0,
            Keyway::Explicit {
                width_mm: 2.0,
                depth_mm: 1.0,
            },
            0.0,
            0.0,
            &n,
        )
        .expect("explicit");
        let bore = d
            .on_layer(LAYER_BORE)
            .find_map(|e| match e {
                Entity::Path { path, .. } => Some(path.clone()),
                _ => None,
            })
            .expect("bore");
        // The keyway bottom lies bore/2 + t2 from the axis, 2 mm wide.
        let bottom: Vec<Point> = bore
            .segments
            .iter()
            .map(|s| s.start())
            .filter(|p| (p.x - 4.0).abs() < 1e-12)
            .collect();
        assert_eq!(bottom.len(), 2, "{bore:?}");
        assert!((bottom[0].distance(bottom[1]) - 2.0).abs() < 1e-12);
        let texts = note_texts(&d);
        assert!(
            texts.iter().any(|t| {
                t
                == "BORE: 6 mm, HUB KEYWAY 2 x 1 mm (width x hub depth; datum = keyway centreline)"
            }),
            "{texts:?}"
        );
        // No keyway: a plain clockwise circle of two half arcs, and the note says so.
        let d = cam_disc(&contour, 6.0, Keyway::None, 0.3, 0.0, &n).expect("none");
        let bore = d
            .on_layer(LAYER_BORE)
            .find_map(|e| match e {
                Entity::Path { path, .. } => Some(path.clone()),
                _ => None,
            })
            .expect("bore");
        assert_eq!(bore.segments.len(), 2);
        assert!(bore.signed_area() < 0.0);
        assert!((bore.signed_area().abs() - std::f64::consts::PI * 9.0).abs() < 1e-9);
        assert!(bore.segments.iter().all(|s| matches!(*s,
            Segment::Arc { radius, center, .. } if radius == 3.0 && center == Point::ORIGIN)));
        let texts = note_texts(&d);
        assert!(
            texts.iter().any(|t| t.starts_with("BORE: 6 mm, NO KEYWAY")),
            "{texts:?}"
        );
        // And both pass the gate as closed bores.
        let dir = tmp();
        let file = dir.path().join("none.dxf");
        d.write_dxf(&file, DxfOptions::default()).expect("write");
        let args = ["--closed".to_string(), LAYER_BORE.to_string()];
        if let Some((ok, out)) = gate(&file, &args) {
            assert!(ok, "gate failed on the plain bore:\n{out}");
        }
        // The table's refusal is the error naming the explicit fields.
        let e = cam_disc(&contour, 6.0, Keyway::Din6885, 0.0, 0.0, &n).expect_err("table");
        assert!(matches!(e, ExportError::KeywayNotInTable { .. }), "{e}");
    }

    fn note_texts(d: &Drawing) -> Vec<String> {
        d.on_layer(LAYER_NOTES)
            .filter_map(|e| match e {
                Entity::Text { text, .. } => Some(text.clone()),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn one_lift_zero_convention() {
        // Keyway datum at +y, zero at -y... and at +x (the demo's -90 deg case).
        assert_eq!(
            lift_zero_note(std::f64::consts::FRAC_PI_2, 0.0),
            "LIFT ZERO: 270.0000 deg counter-clockwise from the keyway datum (0 to 360)"
        );
        assert!(lift_zero_note(0.0, 1.0).starts_with("LIFT ZERO: 57.2958 deg"));
        // Just below a full turn prints 0, not 360.0000.
        assert!(lift_zero_note(0.0, -1e-9).starts_with("LIFT ZERO: 0.0000 deg"));
        let contour = fit_closed(&test_cam(), 0.002).expect("fit");
        let d = cam_disc(
            &contour,
            17.0,
            Keyway::Din6885,
            std::f64::consts::FRAC_PI_2,
            0.0,
            &notes("cam"),
        )
        .expect("d");
        let texts = note_texts(&d);
        let zero: Vec<&String> = texts.iter().filter(|t| t.contains("ZERO")).collect();
        assert_eq!(zero.len(), 1, "{texts:?}");
        assert!(zero[0].contains(" 270.0000 deg"), "{zero:?}");
        assert!(
            texts.iter().any(|t| t
                == "BORE: 17 mm, HUB KEYWAY 5 x 2.3 mm DIN 6885-1 (datum = keyway centreline)"),
            "{texts:?}"
        );
        assert_eq!(
            lift_note(8.0, 8.0 + 3e-11, Some(9.0 - 6e-11)),
            "ROLLER RADIUS 8 MM; MAX ROLLER LIFT 8.0000 MM (ON THIS DISC); MAX VALVE LIFT 9.0000 MM"
        );
        assert_eq!(
            lift_note(7.5, 4.334131, None),
            "ROLLER RADIUS 7.5 MM; MAX ROLLER LIFT 4.3341 MM (ON THIS DISC)"
        );
    }

    #[test]
    fn extents_hold_every_text_box() {
        let contour = fit_closed(&test_cam(), 0.002).expect("fit");
        let d = cam_disc(&contour, 17.0, Keyway::Din6885, 0.0, 0.0, &notes("cam")).expect("d");
        for opts in [
            DxfOptions::default(),
            DxfOptions {
                version: DxfVersion::R2000,
                polylines: true,
            },
        ] {
            let text = d.to_dxf_with(opts);
            let h = read::header_points(&text);
            let (lo, hi) = (h["$EXTMIN"], h["$EXTMAX"]);
            let ents = read::entities(&text);
            let texts: Vec<&read::Ent> = ents.iter().filter(|e| e.kind == "TEXT").collect();
            assert!(texts.len() >= 8);
            for t in &texts {
                let (x, y, ht) = (t.f(10), t.f(20), t.f(40));
                let n = t.get(1).expect("text").chars().count() as f64;
                // The bottom line's descenders and the longest line's end are inside.
                assert!(y - 0.35 * ht >= lo.1 - 1e-9, "{t:?} below $EXTMIN {lo:?}");
                assert!(x + n * ht <= hi.0 + 1e-9, "{t:?} right of $EXTMAX {hi:?}");
                assert!(x >= lo.0 - 1e-9 && y + ht <= hi.1 + 1e-9);
            }
            // $EXTMIN is not a baseline: it lies a descent below the lowest one.
            let lowest = texts.iter().map(|t| t.f(20)).fold(f64::INFINITY, f64::min);
            assert!((lowest - lo.1 - 0.35 * 2.5).abs() < 1e-9, "{lowest} {lo:?}");
            // Geometry too: every ARC's ends and the contour's extreme radius.
            for e in ents.iter().filter(|e| e.kind == "ARC") {
                let (a, b) = e.ends();
                for p in [a, b] {
                    assert!(p.0 >= lo.0 && p.0 <= hi.0 && p.1 >= lo.1 && p.1 <= hi.1);
                }
            }
        }
    }

    #[test]
    fn clockwise_contour_is_written_counter_clockwise() {
        let contour = fit_closed(&test_cam(), 0.002).expect("fit").reversed();
        assert!(contour.signed_area() < 0.0);
        let d = cam_disc(&contour, 17.0, Keyway::Din6885, 0.0, 1.0, &notes("cam")).expect("d");
        let written = d
            .on_layer(LAYER_CONTOUR)
            .find_map(|e| match e {
                Entity::Path { path, .. } => Some(path.signed_area()),
                _ => None,
            })
            .expect("contour");
        assert!(written > 0.0);
    }
}
