//! A small DXF writer for part drawings sent to a wire-EDM shop (docs/conventions.md: Drawings).
//!
//! Two flavours:
//! - **R12** (`AC1009`, the default): HEADER, TABLES (LTYPE, LAYER, STYLE), an empty BLOCKS
//!   section, ENTITIES with LINE, ARC, CIRCLE and TEXT; no handles and no group-100 subclass
//!   markers, as R12 has neither. The header states millimetres all the same:
//!   `$MEASUREMENT = 1` (metric), which Inkscape's DXF import reads when it scales "from file"
//!   (without it, it takes inches and draws everything 25.4 times too large), and
//!   `$INSUNITS = 4` (mm), which FreeCAD's and LibreCAD's importers read whatever the version
//!   (measured: FreeCAD 0.20 scales an R12 file with `$INSUNITS = 1` by 25.4). Both variables
//!   postdate R12; the strict ezdxf gate and R12 readers that do not know them skip them.
//! - **R2000** (`AC1015`) on request: handles on every object, owner handles (330), subclass
//!   markers (100), the block records and blocks of model and paper space, the layouts they
//!   point to in OBJECTS, and `$INSUNITS = 4` (mm), `$MEASUREMENT = 1` (metric). Paths may be
//!   written as LWPOLYLINEs with bulges ([`DxfOptions::polylines`]).
//!
//! Why not the `dxf` crate (0.6): it writes group-100 subclass markers into R12 files and
//! leaves table handles that a strict reader has to repair, so its output does not pass the
//! acceptance gate `tools/check_dxf.py` untouched (strict ezdxf reader, audit must find nothing
//! to fix). The subset needed here is small enough to write directly, and the tests read every
//! file back with an independent group-code reader and run the gate.
//!
//! Numbers are written with Rust's shortest round-trip formatting (never in exponent form), so
//! every coordinate is the exact `f64` the geometry produced; magnitudes below 1e-12 mm are
//! written as 0. Arc angles are in degrees, counter-clockwise from start to end: a clockwise
//! arc is written with its ends swapped. The arc's angles are computed from its exact end
//! points, so a reader recomputing the ends from centre, radius and angles lands within
//! rounding (about 1e-14 mm) of the neighbour's shared point.

use crate::ExportError;
use hvvt_geometry::arcfit::{ArcPath, Segment};
use hvvt_geometry::Point;
use std::fmt::Write as _;
use std::path::Path;

/// The DXF version to write.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DxfVersion {
    /// AutoCAD R12 (`AC1009`): LINE, ARC, CIRCLE and TEXT; the default, read best by shops.
    #[default]
    R12,
    /// AutoCAD 2000 (`AC1015`): handles, subclass markers and optional LWPOLYLINEs.
    R2000,
}

/// How to write a [`Drawing`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DxfOptions {
    /// The version.
    pub version: DxfVersion,
    /// Write each [`Entity::Path`] as one LWPOLYLINE with bulges (R2000 only; ignored for R12,
    /// which always writes LINEs and ARCs). The file then carries [`POLYLINE_WARNING`] as a
    /// note; [`POLYLINES_HELP`] is the text for the option that sets this.
    pub polylines: bool,
}

/// A layer of a drawing.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// Name (ASCII letters, digits, `_`, `-`; upper case by convention).
    pub name: String,
    /// AutoCAD colour index 1–255 (1 red, 2 yellow, 3 green, 4 cyan, 5 blue, 6 magenta,
    /// 7 white/black, 8 grey).
    pub color: u8,
}

/// One drawing element.
#[derive(Clone, Debug, PartialEq)]
pub enum Entity {
    /// A single line or arc.
    Segment {
        /// Layer name.
        layer: String,
        /// The line or arc.
        segment: Segment,
    },
    /// A chain of lines and arcs (written as LINE/ARC entities, or one LWPOLYLINE).
    Path {
        /// Layer name.
        layer: String,
        /// The chain.
        path: ArcPath,
    },
    /// A full circle.
    Circle {
        /// Layer name.
        layer: String,
        /// Centre.
        center: Point,
        /// Radius, mm.
        radius: f64,
    },
    /// A single line of text, left-aligned at its baseline.
    Text {
        /// Layer name.
        layer: String,
        /// Insertion point (left end of the baseline).
        at: Point,
        /// Text height, mm.
        height: f64,
        /// The text (non-ASCII characters are written as `?`).
        text: String,
    },
}

impl Entity {
    /// A line entity.
    pub fn line(layer: &str, start: Point, end: Point) -> Entity {
        Entity::Segment {
            layer: layer.to_string(),
            segment: Segment::Line { start, end },
        }
    }

    /// The layer the entity is on.
    pub fn layer(&self) -> &str {
        match self {
            Entity::Segment { layer, .. }
            | Entity::Path { layer, .. }
            | Entity::Circle { layer, .. }
            | Entity::Text { layer, .. } => layer,
        }
    }
}

/// A drawing: layers and the entities on them, in millimetres, y up.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Drawing {
    /// The layers (layer `0` is always written as well).
    pub layers: Vec<Layer>,
    /// The entities.
    pub entities: Vec<Entity>,
}

/// Axis-aligned bounds `(min, max)` of a drawing.
pub type Bounds = (Point, Point);

impl Drawing {
    /// An empty drawing.
    pub fn new() -> Drawing {
        Drawing::default()
    }

    /// Adds a layer (replacing the colour of one with the same name).
    pub fn add_layer(&mut self, name: &str, color: u8) {
        if let Some(l) = self.layers.iter_mut().find(|l| l.name == name) {
            l.color = color;
        } else {
            self.layers.push(Layer {
                name: name.to_string(),
                color,
            });
        }
    }

    /// Adds an entity.
    pub fn push(&mut self, e: Entity) {
        self.entities.push(e);
    }

    /// The entities on `layer`.
    pub fn on_layer<'a>(&'a self, layer: &'a str) -> impl Iterator<Item = &'a Entity> + 'a {
        self.entities.iter().filter(move |e| e.layer() == layer)
    }

    /// Bounds of all geometry, text by its box ([`text_box`]: height × characters ×
    /// [`TEXT_WIDTH_FACTOR`], descenders included); `None` for an empty drawing. Written as
    /// `$EXTMIN`/`$EXTMAX`, which readers such as LibreOffice Draw use as the page, so the box
    /// must hold everything that is drawn.
    pub fn bounds(&self) -> Option<Bounds> {
        let mut pts: Vec<Point> = Vec::new();
        for e in &self.entities {
            match e {
                Entity::Segment { segment, .. } => seg_extent(segment, &mut pts),
                Entity::Path { path, .. } => {
                    for s in &path.segments {
                        seg_extent(s, &mut pts);
                    }
                }
                Entity::Circle { center, radius, .. } => {
                    pts.push(Point::new(center.x - radius, center.y - radius));
                    pts.push(Point::new(center.x + radius, center.y + radius));
                }
                Entity::Text {
                    at, height, text, ..
                } => {
                    let (lo, hi) = text_box(*at, *height, text);
                    pts.push(lo);
                    pts.push(hi);
                }
            }
        }
        let mut it = pts.into_iter().filter(|p| p.is_finite());
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), p| {
            (
                Point::new(lo.x.min(p.x), lo.y.min(p.y)),
                Point::new(hi.x.max(p.x), hi.y.max(p.y)),
            )
        }))
    }

    /// Checks that every entity's layer is declared, layer names are plain, colours are 1–255
    /// and all numbers are finite (radii and text heights positive).
    ///
    /// # Errors
    ///
    /// [`ExportError::InvalidDrawing`] naming the first problem.
    pub fn validate(&self) -> Result<(), ExportError> {
        let bad = |m: String| Err(ExportError::InvalidDrawing(m));
        for l in &self.layers {
            if l.name.is_empty()
                || !l
                    .name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return bad(format!("layer name {:?} is not plain ASCII", l.name));
            }
            if l.color == 0 {
                return bad(format!("layer {}: colour 0 is not a layer colour", l.name));
            }
        }
        for e in &self.entities {
            let layer = e.layer();
            if layer != "0" && !self.layers.iter().any(|l| l.name == layer) {
                return bad(format!("entity on undeclared layer {layer:?}"));
            }
            let ok = match e {
                Entity::Segment { segment, .. } => seg_ok(segment),
                Entity::Path { path, .. } => {
                    !path.segments.is_empty() && path.segments.iter().all(seg_ok)
                }
                Entity::Circle { center, radius, .. } => {
                    center.is_finite() && *radius > 0.0 && radius.is_finite()
                }
                Entity::Text { at, height, .. } => {
                    at.is_finite() && *height > 0.0 && height.is_finite()
                }
            };
            if !ok {
                return bad(format!(
                    "an entity on layer {layer} has non-finite or degenerate geometry"
                ));
            }
        }
        Ok(())
    }

    /// The drawing as DXF text of the given version (paths as LINE/ARC entities).
    ///
    /// Call [`Drawing::validate`] first (or use [`Drawing::write_dxf`]): non-finite numbers are
    /// not rejected here.
    pub fn to_dxf(&self, version: DxfVersion) -> String {
        self.to_dxf_with(DxfOptions {
            version,
            polylines: false,
        })
    }

    /// The drawing as DXF text with the given options.
    ///
    /// With [`DxfOptions::polylines`] (R2000) and at least one path, the lines of
    /// [`POLYLINE_WARNING`] are added as TEXT below everything else, on layer `NOTES` when the
    /// drawing declares it (else on layer `0`), at the height of the drawing's tallest text.
    pub fn to_dxf_with(&self, opts: DxfOptions) -> String {
        let r2000 = opts.version == DxfVersion::R2000;
        let polylines = opts.polylines && r2000;
        if polylines
            && self
                .entities
                .iter()
                .any(|e| matches!(e, Entity::Path { .. }))
        {
            let mut warned = self.clone();
            warned.add_polyline_warning();
            warned.dxf_text(r2000, true)
        } else {
            self.dxf_text(r2000, polylines)
        }
    }

    /// Adds [`POLYLINE_WARNING`] below the drawing (see [`Drawing::to_dxf_with`]).
    fn add_polyline_warning(&mut self) {
        let layer = if self.layers.iter().any(|l| l.name == "NOTES") {
            "NOTES"
        } else {
            "0"
        };
        let h = self
            .entities
            .iter()
            .filter_map(|e| match e {
                Entity::Text { height, .. } => Some(*height),
                _ => None,
            })
            .fold(f64::NAN, f64::max);
        let h = if h.is_finite() { h } else { 2.5 };
        let (lo, _) = self
            .bounds()
            .unwrap_or((Point::ORIGIN, Point::new(1.0, 1.0)));
        for (i, line) in POLYLINE_WARNING.iter().enumerate() {
            self.push(Entity::Text {
                layer: layer.to_string(),
                at: Point::new(lo.x, lo.y - (TEXT_ASCENT_FACTOR + 1.0 + 1.6 * i as f64) * h),
                height: h,
                text: (*line).to_string(),
            });
        }
    }

    fn dxf_text(&self, r2000: bool, polylines: bool) -> String {
        let mut w = Writer {
            out: String::new(),
            r2000,
            next: FIRST_ENTITY_HANDLE,
        };
        // Entities first (into a separate buffer) so that $HANDSEED is known for the header.
        let mut ents = Writer {
            out: String::new(),
            r2000: w.r2000,
            next: FIRST_ENTITY_HANDLE,
        };
        for e in &self.entities {
            ents.entity(e, polylines);
        }
        w.next = ents.next;
        let bounds = self
            .bounds()
            .unwrap_or((Point::ORIGIN, Point::new(1.0, 1.0)));
        w.header(bounds);
        w.tables(&self.layers);
        w.blocks();
        w.pair(0, "SECTION");
        w.pair(2, "ENTITIES");
        w.out.push_str(&ents.out);
        w.pair(0, "ENDSEC");
        if w.r2000 {
            w.objects();
        }
        w.pair(0, "EOF");
        w.out
    }

    /// Validates the drawing and writes it to `path`.
    ///
    /// # Errors
    ///
    /// [`ExportError::InvalidDrawing`] from [`Drawing::validate`] (nothing is written);
    /// [`ExportError::Io`] when the file cannot be written.
    pub fn write_dxf(&self, path: &Path, opts: DxfOptions) -> Result<(), ExportError> {
        self.validate()?;
        let text = self.to_dxf_with(opts);
        std::fs::write(path, text).map_err(|e| ExportError::Io(path.display().to_string(), e))
    }
}

/// Advance per character of a TEXT entity as a multiple of its height: an upper bound over the
/// fonts readers put in for the STANDARD style's `txt` (LibreCAD's stroke font measured 0.75
/// on the demo's notes; Arial capitals and digits average about 0.9 of the cap height, with
/// `M`/`W` near 1.2), so a box of `height × characters × 1.0` holds a line in any of them.
pub const TEXT_WIDTH_FACTOR: f64 = 1.0;

/// Depth of descenders (`g`, `p`, `y`, `(`, `,`) below the baseline, as a multiple of the text
/// height (Arial's reach 0.21 em, 0.29 of the cap height; rounded up).
pub const TEXT_DESCENT_FACTOR: f64 = 0.35;

/// Height of the tallest glyphs above the baseline (brackets, `|`, accents), as a multiple of
/// the text height (which DXF gives as the cap height).
pub const TEXT_ASCENT_FACTOR: f64 = 1.1;

/// The box `(min, max)` a left-aligned, unrotated TEXT of `height` mm at the baseline point
/// `at` covers: `height × characters × TEXT_WIDTH_FACTOR` wide, from `TEXT_DESCENT_FACTOR ×
/// height` below the baseline to `TEXT_ASCENT_FACTOR × height` above it.
pub fn text_box(at: Point, height: f64, text: &str) -> Bounds {
    let w = TEXT_WIDTH_FACTOR * height * text.chars().count() as f64;
    (
        Point::new(at.x, at.y - TEXT_DESCENT_FACTOR * height),
        Point::new(at.x + w, at.y + TEXT_ASCENT_FACTOR * height),
    )
}

/// The note [`Drawing::to_dxf_with`] adds to a file whose paths are LWPOLYLINEs
/// ([`DxfOptions::polylines`]), one line per TEXT: some readers ignore the bulges and cut
/// chords instead of arcs.
pub const POLYLINE_WARNING: [&str; 3] = [
    "WARNING: CONTOURS ARE LWPOLYLINES WITH BULGE ARCS. OPENSCAD AND LIBREOFFICE DRAW",
    "IGNORE BULGES (STRAIGHT CHORDS), DXF2GCODE MISAPPLIES THEM: CHECK THE IMPORT, OR",
    "USE THE R12 FILE (--format r12, LINE/ARC/CIRCLE ONLY) FOR THOSE READERS.",
];

/// The help text of the CLI option that sets [`DxfOptions::polylines`].
pub const POLYLINES_HELP: &str =
    "R2000 only: write each contour as one LWPOLYLINE with bulge arcs. \
Some readers drop bulges and draw straight chords (OpenSCAD, LibreOffice Draw) or misapply them \
(dxf2gcode); the default LINE/ARC output reads everywhere. The file carries a warning note.";

fn seg_ok(s: &Segment) -> bool {
    match *s {
        Segment::Line { start, end } => start.is_finite() && end.is_finite() && start != end,
        Segment::Arc {
            center,
            radius,
            start,
            end,
            ..
        } => {
            center.is_finite()
                && radius > 0.0
                && radius.is_finite()
                && start.is_finite()
                && end.is_finite()
        }
    }
}

fn seg_extent(s: &Segment, pts: &mut Vec<Point>) {
    match *s {
        Segment::Line { start, end } => {
            pts.push(start);
            pts.push(end);
        }
        Segment::Arc { .. } => {
            for k in 0..=16 {
                pts.push(s.point_at(k as f64 / 16.0));
            }
        }
    }
}

/// Formats a number exactly (shortest round trip, no exponent); tiny magnitudes as 0.
pub fn fmt_num(x: f64) -> String {
    if x.abs() < 1e-12 || !x.is_finite() {
        "0.0".to_string()
    } else {
        let s = format!("{x}");
        if s.contains('.') {
            s
        } else {
            s + ".0"
        }
    }
}

/// Angle of `p` about `c` in degrees, in `[0, 360)`.
fn angle_deg(c: Point, p: Point) -> f64 {
    let a = (p - c).angle().to_degrees();
    if a < 0.0 {
        let b = a + 360.0;
        if b >= 360.0 {
            0.0
        } else {
            b
        }
    } else {
        a
    }
}

const H_BLOCK_RECORD_TABLE: u32 = 0x1;
const H_LAYER_TABLE: u32 = 0x2;
const H_STYLE_TABLE: u32 = 0x3;
const H_LTYPE_TABLE: u32 = 0x5;
const H_VIEW_TABLE: u32 = 0x6;
const H_UCS_TABLE: u32 = 0x7;
const H_VPORT_TABLE: u32 = 0x8;
const H_APPID_TABLE: u32 = 0x9;
const H_DIMSTYLE_TABLE: u32 = 0xA;
const H_ROOT_DICT: u32 = 0xC;
const H_GROUP_DICT: u32 = 0xD;
const H_LAYOUT_DICT: u32 = 0x1A;
const H_MODEL_BR: u32 = 0x1F;
const H_PAPER_BR: u32 = 0x1B;
const H_MODEL_BLOCK: u32 = 0x20;
const H_MODEL_ENDBLK: u32 = 0x21;
const H_PAPER_BLOCK: u32 = 0x1C;
const H_PAPER_ENDBLK: u32 = 0x1D;
const H_MODEL_LAYOUT: u32 = 0x22;
const H_PAPER_LAYOUT: u32 = 0x1E;
const H_VPORT_ACTIVE: u32 = 0x29;
const H_LTYPE_BYBLOCK: u32 = 0x14;
const H_LTYPE_BYLAYER: u32 = 0x15;
const H_LTYPE_CONT: u32 = 0x16;
const H_STYLE_STANDARD: u32 = 0x11;
const H_APPID_ACAD: u32 = 0x12;
const H_DIMSTYLE_STANDARD: u32 = 0x27;
/// Layer table records get handles from here up.
const H_LAYER_BASE: u32 = 0x100;
/// Entities get handles from here up.
const FIRST_ENTITY_HANDLE: u32 = 0x1000;

struct Writer {
    out: String,
    r2000: bool,
    next: u32,
}

impl Writer {
    fn pair(&mut self, code: u16, value: &str) {
        // Writing to a String cannot fail.
        let _ = write!(self.out, "{code:>3}\n{value}\n");
    }
    fn num(&mut self, code: u16, x: f64) {
        let s = fmt_num(x);
        self.pair(code, &s);
    }
    fn int(&mut self, code: u16, i: i64) {
        self.pair(code, &i.to_string());
    }
    fn handle(&mut self, code: u16, h: u32) {
        self.pair(code, &format!("{h:X}"));
    }
    fn point(&mut self, code: u16, p: Point) {
        self.num(code, p.x);
        self.num(code + 10, p.y);
        self.num(code + 20, 0.0);
    }
    fn sub(&mut self, marker: &str) {
        if self.r2000 {
            self.pair(100, marker);
        }
    }

    fn header(&mut self, (lo, hi): Bounds) {
        self.pair(0, "SECTION");
        self.pair(2, "HEADER");
        self.pair(9, "$ACADVER");
        self.pair(1, if self.r2000 { "AC1015" } else { "AC1009" });
        self.pair(9, "$INSBASE");
        self.point(10, Point::ORIGIN);
        self.pair(9, "$EXTMIN");
        self.point(10, lo);
        self.pair(9, "$EXTMAX");
        self.point(10, hi);
        if self.r2000 {
            self.pair(9, "$HANDSEED");
            let seed = self.next;
            self.handle(5, seed);
        }
        // Millimetres, in R12 too (see the module documentation for which reader reads which).
        self.pair(9, "$INSUNITS");
        self.int(70, 4);
        self.pair(9, "$MEASUREMENT");
        self.int(70, 1);
        self.pair(0, "ENDSEC");
    }

    fn table_start(&mut self, name: &str, handle: u32, count: usize) {
        self.pair(0, "TABLE");
        self.pair(2, name);
        if self.r2000 {
            self.handle(5, handle);
            self.handle(330, 0);
            self.pair(100, "AcDbSymbolTable");
        }
        self.int(70, count as i64);
    }

    fn record_start(&mut self, kind: &str, handle: u32, owner: u32, marker: &str) {
        self.pair(0, kind);
        if self.r2000 {
            self.handle(if kind == "DIMSTYLE" { 105 } else { 5 }, handle);
            self.handle(330, owner);
            self.pair(100, "AcDbSymbolTableRecord");
            self.pair(100, marker);
        }
    }

    fn tables(&mut self, layers: &[Layer]) {
        let r2000 = self.r2000;
        self.pair(0, "SECTION");
        self.pair(2, "TABLES");
        if r2000 {
            self.table_start("VPORT", H_VPORT_TABLE, 1);
            self.record_start(
                "VPORT",
                H_VPORT_ACTIVE,
                H_VPORT_TABLE,
                "AcDbViewportTableRecord",
            );
            self.pair(2, "*Active");
            self.int(70, 0);
            self.num(10, 0.0);
            self.num(20, 0.0);
            self.num(11, 1.0);
            self.num(21, 1.0);
            self.num(12, 0.0);
            self.num(22, 0.0);
            self.num(40, 100.0);
            self.num(41, 1.5);
            self.pair(0, "ENDTAB");
        }
        // Line types.
        let cont = if r2000 { "Continuous" } else { "CONTINUOUS" };
        self.table_start("LTYPE", H_LTYPE_TABLE, if r2000 { 3 } else { 1 });
        if r2000 {
            for (h, name) in [(H_LTYPE_BYBLOCK, "ByBlock"), (H_LTYPE_BYLAYER, "ByLayer")] {
                self.record_start("LTYPE", h, H_LTYPE_TABLE, "AcDbLinetypeTableRecord");
                self.pair(2, name);
                self.int(70, 0);
                self.pair(3, "");
                self.int(72, 65);
                self.int(73, 0);
                self.num(40, 0.0);
            }
        }
        self.record_start(
            "LTYPE",
            H_LTYPE_CONT,
            H_LTYPE_TABLE,
            "AcDbLinetypeTableRecord",
        );
        self.pair(2, cont);
        self.int(70, 0);
        self.pair(3, "Solid line");
        self.int(72, 65);
        self.int(73, 0);
        self.num(40, 0.0);
        self.pair(0, "ENDTAB");
        // Layers: 0 first, then the drawing's.
        let mut all: Vec<(String, u8)> = vec![("0".to_string(), 7)];
        for l in layers {
            if l.name != "0" {
                all.push((l.name.clone(), l.color));
            }
        }
        self.table_start("LAYER", H_LAYER_TABLE, all.len());
        for (i, (name, color)) in all.iter().enumerate() {
            self.record_start(
                "LAYER",
                H_LAYER_BASE + i as u32,
                H_LAYER_TABLE,
                "AcDbLayerTableRecord",
            );
            // R12 records start with their name, except here: FreeCAD 0.20's importer skips the
            // pair after `0 LAYER` (in R2000 the handle) and then finds no name ("Failed to read
            // layer"). Group order within a record is free; the flags first keep every reader.
            if r2000 {
                self.pair(2, name);
                self.int(70, 0);
            } else {
                self.int(70, 0);
                self.pair(2, name);
            }
            self.int(62, i64::from(*color));
            self.pair(6, cont);
            if r2000 {
                self.int(370, -3);
            }
        }
        self.pair(0, "ENDTAB");
        // Text styles.
        self.table_start("STYLE", H_STYLE_TABLE, 1);
        self.record_start(
            "STYLE",
            H_STYLE_STANDARD,
            H_STYLE_TABLE,
            "AcDbTextStyleTableRecord",
        );
        self.pair(2, if r2000 { "Standard" } else { "STANDARD" });
        self.int(70, 0);
        self.num(40, 0.0);
        self.num(41, 1.0);
        self.num(50, 0.0);
        self.int(71, 0);
        self.num(42, 2.5);
        self.pair(3, "txt");
        self.pair(4, "");
        self.pair(0, "ENDTAB");
        if r2000 {
            self.table_start("VIEW", H_VIEW_TABLE, 0);
            self.pair(0, "ENDTAB");
            self.table_start("UCS", H_UCS_TABLE, 0);
            self.pair(0, "ENDTAB");
            self.table_start("APPID", H_APPID_TABLE, 1);
            self.record_start(
                "APPID",
                H_APPID_ACAD,
                H_APPID_TABLE,
                "AcDbRegAppTableRecord",
            );
            self.pair(2, "ACAD");
            self.int(70, 0);
            self.pair(0, "ENDTAB");
            self.table_start("DIMSTYLE", H_DIMSTYLE_TABLE, 1);
            self.pair(100, "AcDbDimStyleTable");
            self.record_start(
                "DIMSTYLE",
                H_DIMSTYLE_STANDARD,
                H_DIMSTYLE_TABLE,
                "AcDbDimStyleTableRecord",
            );
            self.pair(2, "Standard");
            self.int(70, 0);
            self.pair(0, "ENDTAB");
            self.table_start("BLOCK_RECORD", H_BLOCK_RECORD_TABLE, 2);
            for (h, name, layout) in [
                (H_MODEL_BR, "*Model_Space", H_MODEL_LAYOUT),
                (H_PAPER_BR, "*Paper_Space", H_PAPER_LAYOUT),
            ] {
                self.record_start(
                    "BLOCK_RECORD",
                    h,
                    H_BLOCK_RECORD_TABLE,
                    "AcDbBlockTableRecord",
                );
                self.pair(2, name);
                self.handle(340, layout);
            }
            self.pair(0, "ENDTAB");
        }
        self.pair(0, "ENDSEC");
    }

    fn blocks(&mut self) {
        self.pair(0, "SECTION");
        self.pair(2, "BLOCKS");
        if self.r2000 {
            for (br, b, e, name) in [
                (H_MODEL_BR, H_MODEL_BLOCK, H_MODEL_ENDBLK, "*Model_Space"),
                (H_PAPER_BR, H_PAPER_BLOCK, H_PAPER_ENDBLK, "*Paper_Space"),
            ] {
                self.pair(0, "BLOCK");
                self.handle(5, b);
                self.handle(330, br);
                self.pair(100, "AcDbEntity");
                self.pair(8, "0");
                self.pair(100, "AcDbBlockBegin");
                self.pair(2, name);
                self.int(70, 0);
                self.point(10, Point::ORIGIN);
                self.pair(3, name);
                self.pair(1, "");
                self.pair(0, "ENDBLK");
                self.handle(5, e);
                self.handle(330, br);
                self.pair(100, "AcDbEntity");
                self.pair(8, "0");
                self.pair(100, "AcDbBlockEnd");
            }
        }
        self.pair(0, "ENDSEC");
    }

    fn objects(&mut self) {
        self.pair(0, "SECTION");
        self.pair(2, "OBJECTS");
        self.pair(0, "DICTIONARY");
        self.handle(5, H_ROOT_DICT);
        self.handle(330, 0);
        self.pair(100, "AcDbDictionary");
        self.int(281, 1);
        self.pair(3, "ACAD_GROUP");
        self.handle(350, H_GROUP_DICT);
        self.pair(3, "ACAD_LAYOUT");
        self.handle(350, H_LAYOUT_DICT);
        self.pair(0, "DICTIONARY");
        self.handle(5, H_GROUP_DICT);
        self.handle(330, H_ROOT_DICT);
        self.pair(100, "AcDbDictionary");
        self.int(281, 1);
        self.pair(0, "DICTIONARY");
        self.handle(5, H_LAYOUT_DICT);
        self.handle(330, H_ROOT_DICT);
        self.pair(100, "AcDbDictionary");
        self.int(281, 1);
        self.pair(3, "Model");
        self.handle(350, H_MODEL_LAYOUT);
        self.pair(3, "Layout1");
        self.handle(350, H_PAPER_LAYOUT);
        for (h, name, flag, order, br) in [
            (H_MODEL_LAYOUT, "Model", 1, 0, H_MODEL_BR),
            (H_PAPER_LAYOUT, "Layout1", 1, 1, H_PAPER_BR),
        ] {
            self.pair(0, "LAYOUT");
            self.handle(5, h);
            self.handle(330, H_LAYOUT_DICT);
            self.pair(100, "AcDbPlotSettings");
            self.pair(1, "");
            self.pair(4, "A3");
            self.pair(6, "");
            for (c, v) in [
                (40, 7.5),
                (41, 20.0),
                (42, 7.5),
                (43, 20.0),
                (44, 420.0),
                (45, 297.0),
            ] {
                self.num(c, v);
            }
            for c in [46, 47, 48, 49, 140, 141] {
                self.num(c, 0.0);
            }
            self.num(142, 1.0);
            self.num(143, 1.0);
            self.int(70, if name == "Model" { 1024 } else { 0 });
            self.int(72, 1);
            self.int(73, 0);
            self.int(74, 5);
            self.pair(7, "");
            self.int(75, 16);
            self.int(76, 0);
            self.int(77, 2);
            self.int(78, 300);
            self.num(147, 1.0);
            self.num(148, 0.0);
            self.num(149, 0.0);
            self.pair(100, "AcDbLayout");
            self.pair(1, name);
            self.int(70, flag);
            self.int(71, order);
            self.num(10, 0.0);
            self.num(20, 0.0);
            self.num(11, 420.0);
            self.num(21, 297.0);
            self.point(12, Point::ORIGIN);
            self.point(14, Point::ORIGIN);
            self.point(15, Point::ORIGIN);
            self.num(146, 0.0);
            self.point(13, Point::ORIGIN);
            self.num(16, 1.0);
            self.num(26, 0.0);
            self.num(36, 0.0);
            self.num(17, 0.0);
            self.num(27, 1.0);
            self.num(37, 0.0);
            self.int(76, 1);
            self.handle(330, br);
        }
        self.pair(0, "ENDSEC");
    }

    fn entity_start(&mut self, kind: &str, layer: &str) {
        self.pair(0, kind);
        if self.r2000 {
            let h = self.next;
            self.next += 1;
            self.handle(5, h);
            self.handle(330, H_MODEL_BR);
            self.pair(100, "AcDbEntity");
        }
        self.pair(8, layer);
    }

    fn segment(&mut self, layer: &str, s: &Segment) {
        match *s {
            Segment::Line { start, end } => {
                self.entity_start("LINE", layer);
                self.sub("AcDbLine");
                self.point(10, start);
                self.point(11, end);
            }
            Segment::Arc {
                center,
                radius,
                start,
                end,
                ccw,
            } => {
                let (a, b) = if ccw { (start, end) } else { (end, start) };
                self.entity_start("ARC", layer);
                self.sub("AcDbCircle");
                self.point(10, center);
                self.num(40, radius);
                self.sub("AcDbArc");
                self.num(50, angle_deg(center, a));
                self.num(51, angle_deg(center, b));
            }
        }
    }

    fn entity(&mut self, e: &Entity, polylines: bool) {
        match e {
            Entity::Segment { layer, segment } => self.segment(layer, segment),
            Entity::Path { layer, path } => {
                if polylines {
                    self.lwpolyline(layer, path);
                } else {
                    for s in &path.segments {
                        self.segment(layer, s);
                    }
                }
            }
            Entity::Circle {
                layer,
                center,
                radius,
            } => {
                self.entity_start("CIRCLE", layer);
                self.sub("AcDbCircle");
                self.point(10, *center);
                self.num(40, *radius);
            }
            Entity::Text {
                layer,
                at,
                height,
                text,
            } => {
                self.entity_start("TEXT", layer);
                self.sub("AcDbText");
                self.point(10, *at);
                self.num(40, *height);
                let clean: String = text
                    .chars()
                    .map(|c| {
                        if c.is_ascii() && !c.is_ascii_control() {
                            c
                        } else {
                            '?'
                        }
                    })
                    .collect();
                self.pair(1, &clean);
                self.sub("AcDbText");
            }
        }
    }

    fn lwpolyline(&mut self, layer: &str, path: &ArcPath) {
        let n = path.segments.len();
        let verts = if path.closed { n } else { n + 1 };
        self.entity_start("LWPOLYLINE", layer);
        self.sub("AcDbPolyline");
        self.int(90, verts as i64);
        self.int(70, if path.closed { 1 } else { 0 });
        for (i, s) in path.segments.iter().enumerate() {
            let p = s.start();
            self.num(10, p.x);
            self.num(20, p.y);
            let b = s.bulge();
            if b != 0.0 {
                self.num(42, b);
            }
            if !path.closed && i + 1 == n {
                let e = s.end();
                self.num(10, e.x);
                self.num(20, e.y);
            }
        }
    }
}

/// A minimal group-code reader for the tests: independent of the writer, it knows only the
/// DXF pair syntax and reads back the ENTITIES section.
#[cfg(test)]
pub(crate) mod read {
    /// One entity: its type and its group pairs.
    #[derive(Debug, Clone)]
    pub struct Ent {
        pub kind: String,
        pub pairs: Vec<(i32, String)>,
    }

    impl Ent {
        pub fn get(&self, code: i32) -> Option<&str> {
            self.pairs
                .iter()
                .find(|(c, _)| *c == code)
                .map(|(_, v)| v.as_str())
        }
        pub fn f(&self, code: i32) -> f64 {
            self.get(code)
                .and_then(|v| v.trim().parse().ok())
                .unwrap_or(f64::NAN)
        }
        pub fn layer(&self) -> &str {
            self.get(8).unwrap_or("")
        }
        /// Start and end of a LINE or ARC (ARC counter-clockwise from 50 to 51).
        pub fn ends(&self) -> ((f64, f64), (f64, f64)) {
            match self.kind.as_str() {
                "LINE" => ((self.f(10), self.f(20)), (self.f(11), self.f(21))),
                _ => {
                    let (cx, cy, r) = (self.f(10), self.f(20), self.f(40));
                    let (a0, a1) = (self.f(50).to_radians(), self.f(51).to_radians());
                    (
                        (cx + r * a0.cos(), cy + r * a0.sin()),
                        (cx + r * a1.cos(), cy + r * a1.sin()),
                    )
                }
            }
        }
    }

    /// All group pairs of a file.
    pub fn pairs(text: &str) -> Vec<(i32, String)> {
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines.len() % 2 == 0, "odd number of lines");
        lines
            .chunks(2)
            .map(|c| {
                (
                    c[0].trim().parse::<i32>().expect("group code"),
                    c[1].to_string(),
                )
            })
            .collect()
    }

    /// The header variables `(name, first value)`.
    pub fn header(text: &str) -> Vec<(String, String)> {
        let p = pairs(text);
        let mut out = Vec::new();
        for i in 0..p.len() {
            if p[i].0 == 9 && i + 1 < p.len() {
                out.push((p[i].1.clone(), p[i + 1].1.trim().to_string()));
            }
        }
        out
    }

    /// The header's point variables (`$EXTMIN`, …) as `(x, y)`.
    pub fn header_points(text: &str) -> std::collections::HashMap<String, (f64, f64)> {
        let p = pairs(text);
        let mut out = std::collections::HashMap::new();
        for i in 0..p.len().saturating_sub(4) {
            if p[i].0 == 9 && p[i + 1].0 == 10 && p[i + 2].0 == 20 {
                let f = |k: usize| p[k].1.trim().parse::<f64>().unwrap_or(f64::NAN);
                out.insert(p[i].1.clone(), (f(i + 1), f(i + 2)));
            }
        }
        out
    }

    /// The entities of the ENTITIES section.
    pub fn entities(text: &str) -> Vec<Ent> {
        let p = pairs(text);
        let start = p
            .windows(2)
            .position(|w| w[0] == (0, "SECTION".into()) && w[1] == (2, "ENTITIES".into()))
            .expect("ENTITIES section");
        let mut out: Vec<Ent> = Vec::new();
        for (c, v) in &p[start + 2..] {
            if *c == 0 {
                if v == "ENDSEC" {
                    break;
                }
                out.push(Ent {
                    kind: v.clone(),
                    pairs: Vec::new(),
                });
            } else if let Some(e) = out.last_mut() {
                e.pairs.push((*c, v.clone()));
            }
        }
        assert!(p.last().map(|x| x.1.as_str()) == Some("EOF"), "no EOF");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Drawing {
        let mut d = Drawing::new();
        d.add_layer("CUT", 1);
        d.add_layer("NOTES", 7);
        let a = Point::new(10.0, 0.0);
        let b = Point::new(0.0, 10.0);
        let path = ArcPath {
            segments: vec![
                Segment::Arc {
                    center: Point::ORIGIN,
                    radius: 10.0,
                    start: a,
                    end: b,
                    ccw: true,
                },
                Segment::Line {
                    start: b,
                    end: Point::ORIGIN,
                },
                Segment::Line {
                    start: Point::ORIGIN,
                    end: a,
                },
            ],
            closed: true,
            max_deviation: 0.0,
        };
        d.push(Entity::Path {
            layer: "CUT".into(),
            path,
        });
        d.push(Entity::Circle {
            layer: "CUT".into(),
            center: Point::new(3.0, 3.0),
            radius: 1.0,
        });
        d.push(Entity::Text {
            layer: "NOTES".into(),
            at: Point::new(0.0, -5.0),
            height: 2.5,
            text: "UNITS: mm – 0.5 µm".into(),
        });
        d
    }

    #[test]
    fn numbers_round_trip_without_exponent() {
        for x in [0.1, 1e-9, 123456.789, -2.5e-7, 1.0 / 3.0, 1e7] {
            let s = fmt_num(x);
            assert!(!s.contains('e') && !s.contains('E'), "{s}");
            assert_eq!(s.parse::<f64>().ok(), Some(x));
        }
        assert_eq!(fmt_num(1e-15), "0.0");
        assert_eq!(fmt_num(-0.0), "0.0");
    }

    #[test]
    fn r12_has_no_handles_or_subclass_markers() {
        let text = sample().to_dxf(DxfVersion::R12);
        let p = read::pairs(&text);
        assert!(p
            .iter()
            .all(|(c, _)| *c != 100 && *c != 5 && *c != 330 && *c != 105));
        let h = read::header(&text);
        assert!(h.contains(&("$ACADVER".into(), "AC1009".into())));
        let ents = read::entities(&text);
        let kinds: Vec<&str> = ents.iter().map(|e| e.kind.as_str()).collect();
        assert_eq!(kinds, ["ARC", "LINE", "LINE", "CIRCLE", "TEXT"]);
        let ((sx, sy), (ex, ey)) = ents[0].ends();
        assert!((sx - 10.0).abs() < 1e-12 && sy.abs() < 1e-12);
        assert!(ex.abs() < 1e-12 && (ey - 10.0).abs() < 1e-12);
        assert_eq!(ents[4].get(1), Some("UNITS: mm ? 0.5 ?m"));
    }

    #[test]
    fn r2000_declares_mm_and_has_handles() {
        let text = sample().to_dxf(DxfVersion::R2000);
        let h = read::header(&text);
        assert!(h.contains(&("$ACADVER".into(), "AC1015".into())));
        assert!(h.contains(&("$INSUNITS".into(), "4".into())));
        assert!(h.contains(&("$MEASUREMENT".into(), "1".into())));
        let ents = read::entities(&text);
        let mut handles: Vec<&str> = ents.iter().filter_map(|e| e.get(5)).collect();
        assert_eq!(handles.len(), ents.len());
        handles.sort();
        handles.dedup();
        assert_eq!(handles.len(), ents.len());
        let poly = sample().to_dxf_with(DxfOptions {
            version: DxfVersion::R2000,
            polylines: true,
        });
        let ents = read::entities(&poly);
        assert_eq!(ents[0].kind, "LWPOLYLINE");
        assert_eq!(ents[0].get(90), Some("3"));
        // Quarter circle: bulge tan(π/8).
        assert!((ents[0].f(42) - (std::f64::consts::PI / 8.0).tan()).abs() < 1e-15);
    }

    #[test]
    fn clockwise_arcs_are_written_counter_clockwise() {
        let mut d = Drawing::new();
        d.add_layer("CUT", 1);
        d.push(Entity::Segment {
            layer: "CUT".into(),
            segment: Segment::Arc {
                center: Point::ORIGIN,
                radius: 2.0,
                start: Point::new(0.0, 2.0),
                end: Point::new(2.0, 0.0),
                ccw: false,
            },
        });
        let ents = read::entities(&d.to_dxf(DxfVersion::R12));
        assert_eq!(ents[0].f(50), 0.0);
        assert_eq!(ents[0].f(51), 90.0);
    }

    #[test]
    fn every_version_states_millimetres() {
        for version in [DxfVersion::R12, DxfVersion::R2000] {
            let h = read::header(&sample().to_dxf(version));
            assert!(h.contains(&("$INSUNITS".into(), "4".into())), "{version:?}");
            assert!(
                h.contains(&("$MEASUREMENT".into(), "1".into())),
                "{version:?}"
            );
        }
    }

    #[test]
    fn r12_layer_records_put_the_flags_before_the_name() {
        // FreeCAD 0.20 skips the pair after `0 LAYER`: it must not be the name.
        let p = read::pairs(&sample().to_dxf(DxfVersion::R12));
        let records: Vec<usize> = (0..p.len())
            .filter(|&i| p[i] == (0, "LAYER".to_string()))
            .collect();
        assert_eq!(records.len(), 3, "0, CUT, NOTES");
        for i in records {
            assert_eq!(p[i + 1].0, 70);
            assert_eq!(p[i + 2].0, 2);
        }
        let names: Vec<&str> = p
            .windows(3)
            .filter(|w| w[0] == (0, "LAYER".to_string()))
            .map(|w| w[2].1.as_str())
            .collect();
        assert_eq!(names, ["0", "CUT", "NOTES"]);
    }

    #[test]
    fn polylines_carry_the_bulge_warning() {
        let texts = |t: &str| -> Vec<(String, String)> {
            read::entities(t)
                .into_iter()
                .filter(|e| e.kind == "TEXT")
                .map(|e| (e.layer().to_string(), e.get(1).unwrap_or("").to_string()))
                .collect()
        };
        let poly = DxfOptions {
            version: DxfVersion::R2000,
            polylines: true,
        };
        let t = texts(&sample().to_dxf_with(poly));
        for line in POLYLINE_WARNING {
            assert!(
                t.contains(&("NOTES".to_string(), line.to_string())),
                "{t:?}"
            );
        }
        assert!(t.iter().any(|(_, s)| s.contains("OPENSCAD")));
        // Not in LINE/ARC output, nor in a drawing without paths.
        for version in [DxfVersion::R12, DxfVersion::R2000] {
            let t = texts(&sample().to_dxf(version));
            assert!(!t.iter().any(|(_, s)| s.contains("BULGE")), "{version:?}");
        }
        let mut no_paths = sample();
        no_paths
            .entities
            .retain(|e| !matches!(e, Entity::Path { .. }));
        assert!(!texts(&no_paths.to_dxf_with(poly))
            .iter()
            .any(|(_, s)| s.contains("BULGE")));
        // The warning lies below everything else and inside the extents.
        let text = sample().to_dxf_with(poly);
        let ext = read::header_points(&text);
        let ents = read::entities(&text);
        let warn_y: Vec<f64> = ents
            .iter()
            .filter(|e| e.kind == "TEXT" && e.get(1).is_some_and(|s| s.starts_with("WARNING")))
            .map(|e| e.f(20))
            .collect();
        assert!(warn_y[0] < -5.0 - 2.5, "{warn_y:?}");
        let last = ents
            .iter()
            .filter(|e| e.kind == "TEXT")
            .map(|e| e.f(20))
            .fold(f64::INFINITY, f64::min);
        assert!(ext["$EXTMIN"].1 <= last - TEXT_DESCENT_FACTOR * 2.5 + 1e-12);
        assert!(POLYLINES_HELP.contains("OpenSCAD") && POLYLINES_HELP.contains("LibreOffice"));
    }

    #[test]
    fn text_boxes() {
        let (lo, hi) = text_box(Point::new(1.0, 2.0), 2.0, "ABCD");
        assert_eq!(lo, Point::new(1.0, 2.0 - 0.7));
        assert_eq!(hi, Point::new(1.0 + 8.0, 2.0 + 2.2));
        let mut d = Drawing::new();
        d.push(Entity::Text {
            layer: "0".into(),
            at: Point::ORIGIN,
            height: 2.5,
            text: "gjpqy".into(),
        });
        let (lo, hi) = d.bounds().expect("bounds");
        assert_eq!((lo.y, hi.x), (-0.875, 12.5));
    }

    #[test]
    fn validate_catches_undeclared_layers() {
        let mut d = sample();
        d.push(Entity::line("NOPE", Point::ORIGIN, Point::new(1.0, 0.0)));
        assert!(matches!(d.validate(), Err(ExportError::InvalidDrawing(_))));
    }
}
