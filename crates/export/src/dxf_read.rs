//! Reading 2-D contours back from DXF (R12 and R2000 ASCII): the ENTITIES section's LINE, ARC,
//! CIRCLE and LWPOLYLINE (with bulges), as hvvt writes them or another CAM tool does.
//!
//! A DXF file is pairs of lines, a group code then its value. Only the ENTITIES section is read;
//! every other section (header, tables, blocks, objects) is skipped. Entities of other kinds
//! (TEXT, POINT, …) are kept as [`DxfEntity`] but give no [`Piece`]. Errors name the file line.
//!
//! A contour is chosen as the CONTOUR layer (hvvt's own drawings) when there is one, else the
//! closed chain of pieces enclosing the largest area (the outline of a part; bores and keyways
//! lie inside it). The chain is oriented counter-clockwise.

use crate::ExportError;
use hvvt_geometry::{Point, Vec2};
use std::f64::consts::TAU;

/// Largest DXF text accepted, bytes (a disc at 0.2 µm holds a few thousand arcs: well below).
pub const MAX_DXF_BYTES: usize = 64 << 20;

/// Most contour pieces read from one drawing (the chaining is quadratic in them; hvvt's discs
/// are far fewer: one arc per few degrees of contour).
pub const MAX_PIECES: usize = 20_000;

/// Largest distance between the end of one piece and the start of the next that still joins
/// them into a chain, mm. hvvt writes shared points to within 1e-14 mm; other writers round
/// coordinates to 6 or more decimals.
pub const JOIN_TOLERANCE: f64 = 1e-5;

/// One entity of the ENTITIES section: its type, its group pairs in file order and the line
/// of the file it starts on (1-based).
#[derive(Clone, Debug, PartialEq)]
pub struct DxfEntity {
    /// Entity type, e.g. `ARC`.
    pub kind: String,
    /// Group codes and values in file order.
    pub codes: Vec<(i32, String)>,
    /// Line of the file where the entity's `0` pair starts.
    pub line: usize,
}

impl DxfEntity {
    /// The first value of group `code`.
    pub fn get(&self, code: i32) -> Option<&str> {
        self.codes
            .iter()
            .find(|(c, _)| *c == code)
            .map(|(_, v)| v.as_str())
    }

    /// The layer (group 8; `0` when absent).
    pub fn layer(&self) -> &str {
        self.get(8).unwrap_or("0")
    }

    /// The first value of group `code` as a finite number.
    ///
    /// # Errors
    ///
    /// A missing group or a value that is not a finite number, naming the entity's line.
    pub fn number(&self, code: i32) -> Result<f64, ExportError> {
        let v = self.get(code).ok_or_else(|| {
            ExportError::InvalidArgument(format!(
                "line {}: {} has no group {code}",
                self.line, self.kind
            ))
        })?;
        parse_number(v).ok_or_else(|| {
            ExportError::InvalidArgument(format!(
                "line {}: {} group {code} {:?} is not a finite number",
                self.line,
                self.kind,
                crate::quote::short(v)
            ))
        })
    }

    /// The pieces this entity contributes to a contour, oriented as the file has them (an
    /// ARC counter-clockwise from start to end angle, an LWPOLYLINE vertex by vertex); none
    /// for entities that are not LINE, ARC, CIRCLE or LWPOLYLINE.
    ///
    /// # Errors
    ///
    /// A missing or non-numeric coordinate, a non-positive radius, a mirrored (−z extrusion)
    /// entity; each names the line.
    pub fn pieces(&self) -> Result<Vec<Piece>, ExportError> {
        if let Some(z) = self.get(230) {
            if parse_number(z) != Some(1.0) {
                return Err(self.bad("an extrusion direction other than +z (mirrored)"));
            }
        }
        let radius = |e: &DxfEntity| -> Result<f64, ExportError> {
            let r = e.number(40)?;
            if r > 0.0 {
                Ok(r)
            } else {
                Err(e.bad("a radius that is not positive"))
            }
        };
        match self.kind.as_str() {
            "LINE" => {
                let start = Point::new(self.number(10)?, self.number(20)?);
                let end = Point::new(self.number(11)?, self.number(21)?);
                Ok(vec![Piece::Line { start, end }])
            }
            "ARC" => {
                let center = Point::new(self.number(10)?, self.number(20)?);
                let radius = radius(self)?;
                let (a0, a1) = (self.number(50)?.to_radians(), self.number(51)?.to_radians());
                let mut sweep = (a1 - a0).rem_euclid(TAU);
                if sweep == 0.0 {
                    sweep = TAU;
                }
                Ok(vec![Piece::Arc {
                    center,
                    radius,
                    from: a0,
                    sweep,
                }])
            }
            "CIRCLE" => Ok(vec![Piece::Arc {
                center: Point::new(self.number(10)?, self.number(20)?),
                radius: radius(self)?,
                from: 0.0,
                sweep: TAU,
            }]),
            "LWPOLYLINE" => self.polyline(),
            _ => Ok(Vec::new()),
        }
    }

    fn bad(&self, what: &str) -> ExportError {
        ExportError::InvalidArgument(format!("line {}: {} has {what}", self.line, self.kind))
    }

    /// An LWPOLYLINE's vertices (10/20, each optionally followed by its bulge 42) as lines
    /// and arcs; closed when flag 70 has bit 1.
    fn polyline(&self) -> Result<Vec<Piece>, ExportError> {
        let closed = self
            .get(70)
            .and_then(|v| v.trim().parse::<i64>().ok())
            .is_some_and(|f| f & 1 == 1);
        let mut verts: Vec<(Point, f64)> = Vec::new();
        let mut x: Option<f64> = None;
        for (c, v) in &self.codes {
            let num = || parse_number(v).ok_or_else(|| self.bad("a non-numeric vertex"));
            match c {
                10 => x = Some(num()?),
                20 => {
                    let px = x.take().ok_or_else(|| self.bad("a y without an x"))?;
                    verts.push((Point::new(px, num()?), 0.0));
                }
                42 => {
                    let b = num()?;
                    let last = verts
                        .last_mut()
                        .ok_or_else(|| self.bad("a bulge before any vertex"))?;
                    last.1 = b;
                }
                _ => {}
            }
        }
        if verts.len() < 2 {
            return Err(self.bad("fewer than two vertices"));
        }
        let n = verts.len();
        let count = if closed { n } else { n - 1 };
        let mut out = Vec::with_capacity(count);
        for i in 0..count {
            let (p, b) = verts[i];
            let q = verts[(i + 1) % n].0;
            out.push(Piece::from_bulge(p, q, b));
        }
        Ok(out)
    }
}

fn parse_number(v: &str) -> Option<f64> {
    v.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

/// The entities of a DXF file's ENTITIES section.
///
/// # Errors
///
/// An odd number of lines, a group code that is not an integer (with its line), or no
/// ENTITIES section.
pub fn entities(text: &str) -> Result<Vec<DxfEntity>, ExportError> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut in_entities = false;
    let mut seen = false;
    let mut section_start = false;
    let mut current: Option<DxfEntity> = None;
    for (k, pair) in lines.chunks(2).enumerate() {
        let line = 2 * k + 1;
        if pair.len() < 2 {
            return Err(ExportError::InvalidArgument(format!(
                "line {line}: a group code without a value (the file ends inside a pair)"
            )));
        }
        let code: i32 = pair[0].trim().parse().map_err(|_| {
            ExportError::InvalidArgument(format!(
                "line {line}: {:?} is not a DXF group code (an ASCII DXF alternates code and value lines)",
                crate::quote::short(pair[0].trim())
            ))
        })?;
        let value = pair[1].trim();
        if code == 0 {
            if let Some(e) = current.take() {
                out.push(e);
            }
            section_start = value == "SECTION";
            if value == "ENDSEC" {
                in_entities = false;
            } else if in_entities {
                current = Some(DxfEntity {
                    kind: value.to_string(),
                    codes: Vec::new(),
                    line,
                });
            }
            continue;
        }
        if section_start && code == 2 {
            in_entities = value == "ENTITIES";
            seen |= in_entities;
            section_start = false;
            continue;
        }
        if let Some(e) = current.as_mut() {
            e.codes.push((code, value.to_string()));
        }
    }
    if let Some(e) = current.take() {
        out.push(e);
    }
    if !seen {
        return Err(ExportError::InvalidArgument(
            "no ENTITIES section (not an ASCII DXF drawing)".into(),
        ));
    }
    Ok(out)
}

/// One piece of a contour: an arc about `center` from polar angle `from` (radians) sweeping
/// `sweep` (positive counter-clockwise), or a line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// A circular arc.
    Arc {
        /// Centre, mm.
        center: Point,
        /// Radius, mm.
        radius: f64,
        /// Angle of the start point about the centre, radians.
        from: f64,
        /// Signed sweep, radians (negative: clockwise).
        sweep: f64,
    },
    /// A straight line.
    Line {
        /// Start, mm.
        start: Point,
        /// End, mm.
        end: Point,
    },
}

impl Piece {
    /// The piece from `p` to `q` with bulge `b` (tan of a quarter of the signed sweep; 0: a
    /// line).
    pub fn from_bulge(p: Point, q: Point, b: f64) -> Piece {
        if b == 0.0 || p == q {
            return Piece::Line { start: p, end: q };
        }
        let chord = q - p;
        let d = chord.length();
        let sweep = 4.0 * b.atan();
        // The centre lies on the chord's left normal (for b > 0) at (d/2)·cot(sweep/2).
        let h = 0.5 * d * (1.0 - b * b) / (2.0 * b);
        let mid = p.lerp(q, 0.5);
        let center = (mid.to_vec2() + chord.normalize().perp() * h).to_point();
        Piece::Arc {
            center,
            radius: center.distance(p),
            from: (p - center).angle(),
            sweep,
        }
    }

    /// The start point.
    pub fn start(&self) -> Point {
        match *self {
            Piece::Arc {
                center,
                radius,
                from,
                ..
            } => center + Vec2::from_angle(from) * radius,
            Piece::Line { start, .. } => start,
        }
    }

    /// The end point.
    pub fn end(&self) -> Point {
        match *self {
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => center + Vec2::from_angle(from + sweep) * radius,
            Piece::Line { end, .. } => end,
        }
    }

    /// The same piece run backwards.
    pub fn reversed(&self) -> Piece {
        match *self {
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => Piece::Arc {
                center,
                radius,
                from: from + sweep,
                sweep: -sweep,
            },
            Piece::Line { start, end } => Piece::Line {
                start: end,
                end: start,
            },
        }
    }

    /// Length, mm.
    pub fn length(&self) -> f64 {
        match *self {
            Piece::Arc { radius, sweep, .. } => radius * sweep.abs(),
            Piece::Line { start, end } => start.distance(end),
        }
    }

    /// The point at fraction `t` ∈ [0, 1] of the piece (by length).
    pub fn at(&self, t: f64) -> Point {
        match *self {
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => center + Vec2::from_angle(from + t * sweep) * radius,
            Piece::Line { start, end } => start.lerp(end, t),
        }
    }

    /// Twice the signed area the piece sweeps about the origin (∮ x dy − y dx), exactly.
    fn area2(&self) -> f64 {
        match *self {
            Piece::Arc {
                center,
                radius,
                sweep,
                ..
            } => {
                // About the centre the sector gives r²·sweep; the centre's own term is the
                // cross product with the chord.
                let c = center.to_vec2();
                radius * radius * sweep + c.cross(self.end() - self.start())
            }
            Piece::Line { start, end } => start.to_vec2().cross(end.to_vec2()),
        }
    }
}

/// A closed chain of pieces, counter-clockwise.
#[derive(Clone, Debug, PartialEq)]
pub struct Contour {
    /// The pieces in order, each starting where the previous one ends.
    pub pieces: Vec<Piece>,
    /// The layer the pieces were read from (the first piece's).
    pub layer: String,
}

impl Contour {
    /// Enclosed area, mm² (positive: the chain is counter-clockwise).
    pub fn area(&self) -> f64 {
        0.5 * self.pieces.iter().map(Piece::area2).sum::<f64>()
    }

    /// Points along the contour no farther apart than `spacing` (mm), in order, each piece's
    /// start included and the closing point left out.
    ///
    /// # Errors
    ///
    /// A spacing that is not positive or that would give more than `max_points` points.
    pub fn points(&self, spacing: f64, max_points: usize) -> Result<Vec<Point>, ExportError> {
        let total: f64 = self.pieces.iter().map(Piece::length).sum();
        if !(spacing > 0.0) || total / spacing > max_points as f64 {
            return Err(ExportError::InvalidArgument(format!(
                "contour of {total:.3} mm at {spacing} mm spacing: more than {max_points} points"
            )));
        }
        let mut out = Vec::new();
        for p in &self.pieces {
            let k = ((p.length() / spacing).ceil() as usize).max(1);
            for i in 0..k {
                out.push(p.at(i as f64 / k as f64));
            }
        }
        Ok(out)
    }
}

/// The part outline of a drawing: the CONTOUR layer's pieces when there are any, else every
/// LINE/ARC/CIRCLE/LWPOLYLINE; chained end to start (within [`JOIN_TOLERANCE`]) and the closed
/// chain of largest area taken, oriented counter-clockwise.
///
/// # Errors
///
/// As [`entities`] and [`DxfEntity::pieces`]; no pieces; no closed chain.
pub fn outline(text: &str) -> Result<Contour, ExportError> {
    let ents = entities(text)?;
    let has_contour = ents.iter().any(|e| e.layer() == "CONTOUR");
    let mut pieces: Vec<(Piece, String)> = Vec::new();
    for e in &ents {
        if has_contour && e.layer() != "CONTOUR" {
            continue;
        }
        for p in e.pieces()? {
            if pieces.len() >= MAX_PIECES {
                return Err(ExportError::InvalidArgument(format!(
                    "line {}: more than {MAX_PIECES} contour pieces",
                    e.line
                )));
            }
            pieces.push((p, e.layer().to_string()));
        }
    }
    if pieces.is_empty() {
        return Err(ExportError::InvalidArgument(
            "no LINE, ARC, CIRCLE or LWPOLYLINE entity in the drawing".into(),
        ));
    }
    let chains = chain(pieces);
    let best = chains
        .into_iter()
        .filter(|c| !c.pieces.is_empty())
        .max_by(|a, b| a.area().abs().total_cmp(&b.area().abs()))
        .ok_or_else(|| {
            ExportError::InvalidArgument(format!(
                "the pieces form no closed chain (ends more than {JOIN_TOLERANCE} mm apart)"
            ))
        })?;
    if best.area() < 0.0 {
        let pieces = best.pieces.iter().rev().map(Piece::reversed).collect();
        return Ok(Contour {
            pieces,
            layer: best.layer,
        });
    }
    Ok(best)
}

/// A chain of pieces, open or closed, as read from a drawing.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The pieces in order, each starting where the previous one ends.
    pub pieces: Vec<Piece>,
    /// The layer the pieces were read from (the first piece's).
    pub layer: String,
    /// Whether the last piece ends where the first starts.
    pub closed: bool,
}

impl Path {
    /// Length, mm.
    pub fn length(&self) -> f64 {
        self.pieces.iter().map(Piece::length).sum()
    }

    /// Points along the path no farther apart than `spacing` (mm), in order, both ends
    /// included (an open path) or the closing point left out (a closed one).
    ///
    /// # Errors
    ///
    /// As [`Contour::points`].
    pub fn points(&self, spacing: f64, max_points: usize) -> Result<Vec<Point>, ExportError> {
        let contour = Contour {
            pieces: self.pieces.clone(),
            layer: self.layer.clone(),
        };
        let mut out = contour.points(spacing, max_points)?;
        if !self.closed {
            if let Some(p) = self.pieces.last() {
                out.push(p.end());
            }
        }
        Ok(out)
    }
}

/// Layer of hvvt's lever drawing that holds the working curve (`part::LAYER_WORKING`).
const WORKING_LAYER: &str = "WORKING";

/// The working curve of a lever drawing: the longest of [`working_paths`].
///
/// # Errors
///
/// As [`working_paths`].
pub fn working_path(text: &str) -> Result<Path, ExportError> {
    working_paths(text)?
        .into_iter()
        .next()
        .ok_or_else(|| ExportError::InvalidArgument("no pieces".into()))
}

/// The candidate working curves of a lever drawing: the `WORKING` layer's pieces when there
/// are any (hvvt's own `lever.dxf`), else every LINE/ARC/CIRCLE/LWPOLYLINE (another CAM tool's
/// drawing, perhaps the whole lever outline with its bores); chained end to start (within
/// [`JOIN_TOLERANCE`]) into open or closed chains, longest first. Which chain and which of its
/// points lie on the working curve is the inspection's to decide (against the nominal curve).
///
/// # Errors
///
/// As [`entities`] and [`DxfEntity::pieces`]; no pieces.
pub fn working_paths(text: &str) -> Result<Vec<Path>, ExportError> {
    let ents = entities(text)?;
    let has_working = ents.iter().any(|e| e.layer() == WORKING_LAYER);
    let mut pieces: Vec<(Piece, String)> = Vec::new();
    for e in &ents {
        if has_working && e.layer() != WORKING_LAYER {
            continue;
        }
        for p in e.pieces()? {
            if pieces.len() >= MAX_PIECES {
                return Err(ExportError::InvalidArgument(format!(
                    "line {}: more than {MAX_PIECES} pieces",
                    e.line
                )));
            }
            pieces.push((p, e.layer().to_string()));
        }
    }
    if pieces.is_empty() {
        return Err(ExportError::InvalidArgument(
            "no LINE, ARC, CIRCLE or LWPOLYLINE entity in the drawing".into(),
        ));
    }
    let n = pieces.len();
    let mut used = vec![false; n];
    let mut out: Vec<Path> = Vec::new();
    // The first unused piece with an end at `at`, oriented to start there (`forward`) or to
    // end there.
    let find = |used: &[bool], at: Point, forward: bool| {
        (0..n).find_map(|j| {
            let p = pieces[j].0;
            let (own, other) = if forward {
                (p.start(), p.end())
            } else {
                (p.end(), p.start())
            };
            if used[j] {
                None
            } else if own.distance(at) <= JOIN_TOLERANCE {
                Some((j, p))
            } else if other.distance(at) <= JOIN_TOLERANCE {
                Some((j, p.reversed()))
            } else {
                None
            }
        })
    };
    for s in 0..n {
        if used[s] {
            continue;
        }
        used[s] = true;
        let mut run = std::collections::VecDeque::from([pieces[s].0]);
        let closes = |run: &std::collections::VecDeque<Piece>| {
            run.len() > 1 && run[run.len() - 1].end().distance(run[0].start()) <= JOIN_TOLERANCE
                || matches!(run[0], Piece::Arc { sweep, .. } if run.len() == 1 && sweep.abs() >= std::f64::consts::TAU - 1e-12)
        };
        while !closes(&run) {
            match find(&used, run[run.len() - 1].end(), true) {
                Some((j, p)) => {
                    used[j] = true;
                    run.push_back(p);
                }
                None => break,
            }
        }
        while !closes(&run) {
            match find(&used, run[0].start(), false) {
                Some((j, p)) => {
                    used[j] = true;
                    run.push_front(p);
                }
                None => break,
            }
        }
        let path = Path {
            closed: closes(&run),
            pieces: run.into_iter().collect(),
            layer: pieces[s].1.clone(),
        };
        out.push(path);
    }
    out.sort_by(|a, b| b.length().total_cmp(&a.length()));
    Ok(out)
}

/// Joins pieces into closed chains greedily: from a piece, repeatedly the first unused piece
/// whose start (or end, then reversed) meets the chain's end. Open chains are dropped.
fn chain(pieces: Vec<(Piece, String)>) -> Vec<Contour> {
    let n = pieces.len();
    let mut used = vec![false; n];
    let mut out = Vec::new();
    for s in 0..n {
        if used[s] {
            continue;
        }
        used[s] = true;
        let start = pieces[s].0.start();
        let mut run = vec![pieces[s].0];
        loop {
            let end = run[run.len() - 1].end();
            if end.distance(start) <= JOIN_TOLERANCE {
                break;
            }
            let next = (0..n).find_map(|j| {
                if used[j] {
                    None
                } else if pieces[j].0.start().distance(end) <= JOIN_TOLERANCE {
                    Some((j, pieces[j].0))
                } else if pieces[j].0.end().distance(end) <= JOIN_TOLERANCE {
                    Some((j, pieces[j].0.reversed()))
                } else {
                    None
                }
            });
            match next {
                Some((j, p)) => {
                    used[j] = true;
                    run.push(p);
                }
                None => {
                    run.clear();
                    break;
                }
            }
        }
        if !run.is_empty() {
            out.push(Contour {
                pieces: run,
                layer: pieces[s].1.clone(),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dxf::{Drawing, DxfOptions, DxfVersion, Entity};
    use hvvt_geometry::arcfit::{ArcPath, Segment};

    /// A rounded square: four lines and four quarter arcs of radius 2 about (±3, ±3), area
    /// 10² − (4 − π)·2², as a path for the writer.
    fn square() -> ArcPath {
        let (a, r) = (3.0, 2.0);
        let q = std::f64::consts::FRAC_PI_2;
        let corners = [(a, a), (-a, a), (-a, -a), (a, -a)];
        let on = |k: usize, ang: f64| {
            let (cx, cy) = corners[k % 4];
            Point::new(cx, cy) + Vec2::from_angle(ang) * r
        };
        let mut segments = Vec::new();
        for (k, &(cx, cy)) in corners.iter().enumerate() {
            let from = k as f64 * q;
            segments.push(Segment::Arc {
                center: Point::new(cx, cy),
                radius: r,
                start: on(k, from),
                end: on(k, from + q),
                ccw: true,
            });
            segments.push(Segment::Line {
                start: on(k, from + q),
                end: on(k + 1, from + q),
            });
        }
        ArcPath {
            segments,
            closed: true,
            max_deviation: 0.0,
        }
    }

    fn drawing(layer: &str) -> Drawing {
        let mut d = Drawing::new();
        d.add_layer(layer, 1);
        d.push(Entity::Path {
            layer: layer.into(),
            path: square(),
        });
        d
    }

    #[test]
    fn every_writer_variant_reads_back_as_the_same_outline() {
        let exact = 100.0 - (4.0 - std::f64::consts::PI) * 4.0;
        for opts in [
            DxfOptions {
                version: DxfVersion::R12,
                polylines: false,
            },
            DxfOptions {
                version: DxfVersion::R2000,
                polylines: false,
            },
            DxfOptions {
                version: DxfVersion::R2000,
                polylines: true,
            },
        ] {
            for layer in ["CONTOUR", "CUT"] {
                let text = drawing(layer).to_dxf_with(opts);
                let c = outline(&text).unwrap();
                assert_eq!(c.pieces.len(), 8, "{opts:?} {layer}");
                assert!((c.area() - exact).abs() < 1e-12, "{opts:?}: {}", c.area());
                for (i, p) in c.pieces.iter().enumerate() {
                    let q = c.pieces[(i + 1) % 8];
                    assert!(p.end().distance(q.start()) < 1e-12);
                }
                // Every point lies on the rounded square: |max(|x|,|y|)| = 5 on a flat side or
                // 2 from a corner centre.
                for p in c.points(0.05, 10_000).unwrap() {
                    let (x, y) = (p.x.abs(), p.y.abs());
                    let d = if x <= 3.0 || y <= 3.0 {
                        x.max(y) - 5.0
                    } else {
                        Point::new(x, y).distance(Point::new(3.0, 3.0)) - 2.0
                    };
                    assert!(d.abs() < 1e-12, "{p:?} off the square by {d}");
                }
            }
        }
    }

    #[test]
    fn a_clockwise_drawing_is_turned_counter_clockwise() {
        let path = square().reversed();
        let mut d = Drawing::new();
        d.add_layer("CUT", 1);
        d.push(Entity::Path {
            layer: "CUT".into(),
            path,
        });
        let c = outline(&d.to_dxf(DxfVersion::R12)).unwrap();
        assert!(c.area() > 99.0 - 4.0 * (4.0 - std::f64::consts::PI));
    }

    #[test]
    fn bulges_are_quarter_tangents() {
        // A half circle of radius 1 from (1, 0) to (−1, 0) counter-clockwise: bulge 1.
        let p = Piece::from_bulge(Point::new(1.0, 0.0), Point::new(-1.0, 0.0), 1.0);
        let Piece::Arc {
            center,
            radius,
            sweep,
            ..
        } = p
        else {
            panic!("an arc");
        };
        assert!(center.distance(Point::ORIGIN) < 1e-15 && (radius - 1.0).abs() < 1e-15);
        assert!((sweep - std::f64::consts::PI).abs() < 1e-15);
        assert!(p.at(0.5).distance(Point::new(0.0, 1.0)) < 1e-15);
        // Clockwise: the other half.
        let q = Piece::from_bulge(Point::new(1.0, 0.0), Point::new(-1.0, 0.0), -1.0);
        assert!(q.at(0.5).distance(Point::new(0.0, -1.0)) < 1e-15);
    }

    #[test]
    fn bad_files_name_the_line() {
        let e = entities("0\nSECTION\n2\nENTITIES\nx\nLINE\n").unwrap_err();
        assert!(e.to_string().contains("line 5"), "{e}");
        let text = "0\nSECTION\n2\nENTITIES\n0\nLINE\n8\nCUT\n10\nnan\n20\n0\n11\n1\n21\n0\n0\nENDSEC\n0\nEOF\n";
        let e = outline(text).unwrap_err();
        assert!(
            e.to_string().contains("line 5") && e.to_string().contains("group 10"),
            "{e}"
        );
        let e = outline("0\nSECTION\n2\nENTITIES\n0\nLINE\n8\nCUT\n10\n0\n20\n0\n11\n1\n21\n0\n0\nENDSEC\n0\nEOF\n").unwrap_err();
        assert!(e.to_string().contains("no closed chain"), "{e}");
        assert!(entities("0\nEOF\n").is_err());
    }
}
