//! Plots: a small chart data model and its rendering to SVG with plotters.
//!
//! The model ([`Chart`], [`Series`], [`LimitLine`]) knows nothing about kinematics: the caller
//! computes the curves (a lift family over phase, curvature against contour angle, …) and hands
//! over plain `(x, y)` points with axis labels that carry their units.
//!
//! # Structure of the SVG
//!
//! [`render_svg`] draws the frame, mesh, axes, tick labels and axis descriptions with plotters'
//! SVG backend and then wraps the elements that belong to one curve in a group, so that a browser
//! test (or a human reading the file) can find every curve by name:
//!
//! * the root element is `<svg class="hvvt-plot" data-series-count="N" data-limit-count="M" …>`
//!   and its first child is a `<title>` with the chart title;
//! * every series is one `<g class="series" data-index="i" data-name="NAME">` whose first child
//!   is `<title>NAME</title>`, followed by one `<polyline>` per visible stretch of the curve
//!   ([`SeriesStyle::Line`]; the curve is clipped to the plot area and split at non-finite
//!   points) or one `<circle>` per visible point ([`SeriesStyle::Markers`]);
//! * every limit line is one `<g class="limit" data-index="j" data-name="NAME"
//!   data-axis="horizontal|vertical" data-value="V" stroke-dasharray="…">` with a red
//!   `<polyline>`; the dash pattern is set on the group and inherited by the line;
//! * the legend is `<g class="legend">` to the right of the plot area, holding one
//!   `<g class="legend-entry" data-kind="series|limit" data-name="NAME">` per series and per
//!   limit line (a line, marker or dashed red sample and the name as `<text>`).
//!
//! The number of `g.series` elements therefore equals `chart.series.len()`, and a series was drawn
//! when its group contains a `polyline` with at least two points or a `circle`.
//!
//! # PNG
//!
//! There is no PNG renderer here: plotters' bitmap backend needs a font engine (FreeType and
//! fontconfig through `font-kit`, or a font file bundled with `ab_glyph`) to draw text, and the
//! workspace enables only the SVG backend. A PNG of a plot can be produced from the SVG with
//! headless Chromium (`chromium --headless --screenshot=plot.png --window-size=W,H plot.svg`),
//! as `tests/browser/check_report.py` does for the whole report.

use std::fmt;

use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Rectangle, Text};
use plotters::prelude::{
    ChartBuilder, DrawingArea, IntoDrawingArea, IntoFont, RGBColor, SVGBackend, ShapeStyle,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, TextStyle};

/// A chart: a titled x–y plot with any number of curves and limit lines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// Caption drawn above the plot area.
    pub title: String,
    /// Description of the x axis with its unit, e.g. `"cam angle [deg]"`.
    pub x_label: String,
    /// Description of the y axis with its unit, e.g. `"valve lift [mm]"`.
    pub y_label: String,
    /// The curves, drawn in order with the colours of [`PALETTE`].
    pub series: Vec<Series>,
    /// Limit lines, drawn dashed in red on top of the curves.
    pub limits: Vec<LimitLine>,
    /// Visible x range `(min, max)`; `None` fits the data and the vertical limit lines.
    pub x_range: Option<(f64, f64)>,
    /// Visible y range `(min, max)`; `None` fits the data and the horizontal limit lines with a
    /// 5 % margin.
    pub y_range: Option<(f64, f64)>,
}

/// One named curve of a [`Chart`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text, e.g. `"φ = 60°"`; also the `data-name` of the series group in the SVG.
    pub name: String,
    /// Points `(x, y)` in data units, in drawing order. Non-finite points break a line.
    pub points: Vec<(f64, f64)>,
    /// Whether the points are joined by a line or drawn as markers.
    pub style: SeriesStyle,
}

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// A polyline through the points.
    #[default]
    Line,
    /// A filled circle at each point, no line.
    Markers,
}

/// A named limit drawn as a dashed red line across the whole plot area.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitLine {
    /// Legend text, e.g. `"a_max = +70 mm/rad²"`.
    pub name: String,
    /// Orientation of the line.
    pub axis: LimitAxis,
    /// Position of the line in data units: the y value of a horizontal line, the x value of a
    /// vertical one.
    pub value: f64,
}

/// Orientation of a [`LimitLine`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitAxis {
    /// The line y = value.
    Horizontal,
    /// The line x = value.
    Vertical,
}

impl Chart {
    /// A chart with title and axis descriptions, no series, no limits and automatic ranges.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }
}

impl Series {
    /// A series drawn as a line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            style: SeriesStyle::Line,
        }
    }

    /// A series drawn as markers.
    pub fn markers(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            style: SeriesStyle::Markers,
        }
    }
}

impl LimitLine {
    /// The horizontal limit line y = `value`.
    pub fn horizontal(name: impl Into<String>, value: f64) -> Self {
        Self {
            name: name.into(),
            axis: LimitAxis::Horizontal,
            value,
        }
    }

    /// The vertical limit line x = `value`.
    pub fn vertical(name: impl Into<String>, value: f64) -> Self {
        Self {
            name: name.into(),
            axis: LimitAxis::Vertical,
            value,
        }
    }
}

/// Series colours as `(r, g, b)`: twelve distinct colours, none of them red (red is reserved for
/// limit lines). Series `i` gets `PALETTE[i % 12]`.
pub const PALETTE: [(u8, u8, u8); 12] = [
    (0x1f, 0x77, 0xb4), // blue
    (0xff, 0x7f, 0x0e), // orange
    (0x2c, 0xa0, 0x2c), // green
    (0x94, 0x67, 0xbd), // purple
    (0x8c, 0x56, 0x4b), // brown
    (0xe3, 0x77, 0xc2), // pink
    (0x17, 0xbe, 0xcf), // cyan
    (0xbc, 0xbd, 0x22), // olive
    (0x7f, 0x7f, 0x7f), // grey
    (0x39, 0x3b, 0x79), // indigo
    (0x63, 0x79, 0x39), // dark olive
    (0xe7, 0xba, 0x52), // gold
];

/// Colour of limit lines.
pub const LIMIT_COLOR: (u8, u8, u8) = (0xd6, 0x27, 0x28);

/// Dash pattern of limit lines (SVG `stroke-dasharray`).
const LIMIT_DASH: &str = "8 5";

/// Why a chart could not be rendered.
#[derive(Debug, Clone, PartialEq)]
pub enum PlotError {
    /// Width or height is too small to hold the plot area and its labels.
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// An explicit axis range is not finite or not increasing.
    InvalidRange {
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// The offending range.
        range: (f64, f64),
    },
    /// plotters reported an error while drawing.
    Drawing(String),
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidSize { width, height } => {
                write!(
                    f,
                    "plot size {width}×{height} px is too small (minimum 200×150)"
                )
            }
            Self::InvalidRange { axis, range } => write!(
                f,
                "{axis} range ({}, {}) must be finite and increasing",
                range.0, range.1
            ),
            Self::Drawing(msg) => write!(f, "drawing the plot failed: {msg}"),
        }
    }
}

impl std::error::Error for PlotError {}

fn drawing_err(e: impl fmt::Display) -> PlotError {
    PlotError::Drawing(e.to_string())
}

/// Renders `chart` as a standalone SVG document of `width` × `height` pixels (no XML prolog, so
/// it can be inlined in HTML as is).
///
/// The plot area is on the left, the legend naming every series and limit line on the right. See
/// the [module documentation](self) for the group structure that identifies each series.
///
/// # Errors
///
/// [`PlotError::InvalidSize`] below 200 × 150 px, [`PlotError::InvalidRange`] for a non-finite or
/// empty explicit range, [`PlotError::Drawing`] if plotters fails.
pub fn render_svg(chart: &Chart, width: u32, height: u32) -> Result<String, PlotError> {
    if width < 200 || height < 150 {
        return Err(PlotError::InvalidSize { width, height });
    }
    let x_range = match chart.x_range {
        Some(r) => checked_range("x", r)?,
        None => auto_range(
            chart
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
            limit_values(chart, LimitAxis::Vertical),
            // Lines span the x range edge to edge; markers need room for their radius.
            if chart.series.iter().any(|s| s.style == SeriesStyle::Markers) {
                0.05
            } else {
                0.0
            },
        ),
    };
    let y_range = match chart.y_range {
        Some(r) => checked_range("y", r)?,
        None => auto_range(
            chart
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
            limit_values(chart, LimitAxis::Horizontal),
            0.05,
        ),
    };

    let mut markers = Markers::default();
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (width, height)).into_drawing_area();
        root.fill(&RGBColor(255, 255, 255)).map_err(drawing_err)?;
        draw_chart(chart, &root, x_range, y_range, &mut markers)?;
        root.present().map_err(drawing_err)?;
    }
    let svg = markers.apply(buf)?;
    Ok(decorate_root(chart, svg))
}

/// Draws everything onto `root`, inserting group markers through `markers`.
fn draw_chart(
    chart: &Chart,
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    x_range: (f64, f64),
    y_range: (f64, f64),
    markers: &mut Markers,
) -> Result<(), PlotError> {
    let (width, _) = root.dim_in_pixel();
    let legend_width = legend_width(chart, width);
    let (plot_area, legend_area) = root.split_horizontally(width - legend_width);

    let mut builder = ChartBuilder::on(&plot_area);
    builder
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(68);
    if !chart.title.is_empty() {
        builder.caption(clean(&chart.title), ("sans-serif", 20).into_font());
    }
    let mut ctx = builder
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(drawing_err)?;

    let x_decimals = tick_decimals(x_range, X_LABELS);
    let y_decimals = tick_decimals(y_range, Y_LABELS);
    let x_fmt = move |v: &f64| format_tick(*v, x_decimals);
    let y_fmt = move |v: &f64| format_tick(*v, y_decimals);
    ctx.configure_mesh()
        .x_desc(clean(&chart.x_label))
        .y_desc(clean(&chart.y_label))
        .x_labels(X_LABELS)
        .y_labels(Y_LABELS)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", 14).into_font())
        .axis_desc_style(("sans-serif", 16).into_font())
        .bold_line_style(RGBColor(0, 0, 0).mix(0.12))
        .light_line_style(RGBColor(0, 0, 0).mix(0.04))
        .axis_style(RGBColor(0, 0, 0))
        .draw()
        .map_err(drawing_err)?;

    // The series and limits are drawn on the plotting area in data coordinates.
    let area = ctx.plotting_area();
    for (i, series) in chart.series.iter().enumerate() {
        let color = series_color(i);
        let name = clean(&series.name);
        markers.open(
            root,
            format!(
                "<g class=\"series\" data-index=\"{i}\" data-name=\"{}\">\n<title>{}</title>\n",
                escape_xml(&name),
                escape_xml(&name)
            ),
        )?;
        match series.style {
            SeriesStyle::Line => {
                let style = ShapeStyle::from(&color).stroke_width(2);
                for run in clip_polyline(&series.points, x_range, y_range) {
                    area.draw(&PathElement::new(run, style))
                        .map_err(drawing_err)?;
                }
            }
            SeriesStyle::Markers => {
                let style = color.filled();
                for &p in series
                    .points
                    .iter()
                    .filter(|p| inside(**p, x_range, y_range))
                {
                    area.draw(&Circle::new(p, 3, style)).map_err(drawing_err)?;
                }
            }
        }
        markers.close(root)?;
    }

    let limit_color = RGBColor(LIMIT_COLOR.0, LIMIT_COLOR.1, LIMIT_COLOR.2);
    for (j, limit) in chart.limits.iter().enumerate() {
        let name = clean(&limit.name);
        let axis = match limit.axis {
            LimitAxis::Horizontal => "horizontal",
            LimitAxis::Vertical => "vertical",
        };
        markers.open(
            root,
            format!(
                "<g class=\"limit\" data-index=\"{j}\" data-name=\"{}\" data-axis=\"{axis}\" \
                 data-value=\"{}\" stroke-dasharray=\"{LIMIT_DASH}\">\n<title>{}</title>\n",
                escape_xml(&name),
                limit.value,
                escape_xml(&name)
            ),
        )?;
        let line = match limit.axis {
            LimitAxis::Horizontal => [(x_range.0, limit.value), (x_range.1, limit.value)],
            LimitAxis::Vertical => [(limit.value, y_range.0), (limit.value, y_range.1)],
        };
        let style = ShapeStyle::from(&limit_color).stroke_width(2);
        for run in clip_polyline(&line, x_range, y_range) {
            area.draw(&PathElement::new(run, style))
                .map_err(drawing_err)?;
        }
        markers.close(root)?;
    }

    draw_legend(chart, &legend_area, root, markers)
}

/// Draws the legend into `area` (the strip right of the plot).
fn draw_legend(
    chart: &Chart,
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    markers: &mut Markers,
) -> Result<(), PlotError> {
    let entries = chart.series.len() + chart.limits.len();
    if entries == 0 {
        return Ok(());
    }
    let (w, h) = area.dim_in_pixel();
    let w = i32::try_from(w).unwrap_or(i32::MAX);
    let h = i32::try_from(h).unwrap_or(i32::MAX);
    let top = 44;
    // Shrink the line pitch when many entries must fit the height.
    let count = i32::try_from(entries).unwrap_or(i32::MAX);
    let pitch = ((h - top - 20) / count.max(1)).clamp(8, 20);
    let font_size = f64::from(pitch.min(16)).max(8.0);
    let text_style = TextStyle::from(("sans-serif", font_size).into_font())
        .pos(Pos::new(HPos::Left, VPos::Center));

    markers.open(root, "<g class=\"legend\">\n".to_string())?;
    let frame_bottom = top + pitch * count + 6;
    area.draw(&Rectangle::new(
        [(2, top - 8), (w - 8, frame_bottom.min(h - 2))],
        ShapeStyle::from(&RGBColor(0, 0, 0).mix(0.35)).stroke_width(1),
    ))
    .map_err(drawing_err)?;

    let limit_color = RGBColor(LIMIT_COLOR.0, LIMIT_COLOR.1, LIMIT_COLOR.2);
    let mut y = top + pitch / 2;
    for (i, series) in chart.series.iter().enumerate() {
        let name = clean(&series.name);
        markers.open(
            root,
            format!(
                "<g class=\"legend-entry\" data-kind=\"series\" data-name=\"{}\">\n",
                escape_xml(&name)
            ),
        )?;
        let color = series_color(i);
        match series.style {
            SeriesStyle::Line => area
                .draw(&PathElement::new(
                    vec![(10, y), (36, y)],
                    ShapeStyle::from(&color).stroke_width(2),
                ))
                .map_err(drawing_err)?,
            SeriesStyle::Markers => area
                .draw(&Circle::new((23, y), 3, color.filled()))
                .map_err(drawing_err)?,
        }
        area.draw(&Text::new(name, (44, y), text_style.clone()))
            .map_err(drawing_err)?;
        markers.close(root)?;
        y += pitch;
    }
    for limit in &chart.limits {
        let name = clean(&limit.name);
        markers.open(
            root,
            format!(
                "<g class=\"legend-entry\" data-kind=\"limit\" data-name=\"{}\" \
                 stroke-dasharray=\"{LIMIT_DASH}\">\n",
                escape_xml(&name)
            ),
        )?;
        area.draw(&PathElement::new(
            vec![(10, y), (36, y)],
            ShapeStyle::from(&limit_color).stroke_width(2),
        ))
        .map_err(drawing_err)?;
        area.draw(&Text::new(name, (44, y), text_style.clone()))
            .map_err(drawing_err)?;
        markers.close(root)?;
        y += pitch;
    }
    markers.close(root)
}

/// Width in pixels reserved for the legend: enough for the longest name, at most a third of the
/// image.
fn legend_width(chart: &Chart, width: u32) -> u32 {
    let longest = chart
        .series
        .iter()
        .map(|s| s.name.chars().count())
        .chain(chart.limits.iter().map(|l| l.name.chars().count()))
        .max();
    match longest {
        None => 0,
        Some(chars) => {
            let wanted = 60 + 8 * u32::try_from(chars).unwrap_or(u32::MAX / 16);
            wanted.clamp(100, width / 3)
        }
    }
}

/// Group markers: plotters writes elements straight into the SVG string and has no notion of
/// groups, so a unique placeholder text is drawn where a group opens or closes and
/// [`Markers::apply`] replaces each placeholder's `<text>` element with the group tag.
///
/// The placeholder contains U+0001, which [`clean`] removes from every user string, so it cannot
/// collide with a title, label or name.
#[derive(Default)]
struct Markers {
    replacements: Vec<String>,
}

impl Markers {
    fn placeholder(k: usize) -> String {
        format!("\u{1}hvvt-group-{k}\u{1}")
    }

    fn push(
        &mut self,
        root: &DrawingArea<SVGBackend<'_>, Shift>,
        tag: String,
    ) -> Result<(), PlotError> {
        let k = self.replacements.len();
        self.replacements.push(tag);
        root.draw(&Text::new(
            Self::placeholder(k),
            (0, 0),
            ("sans-serif", 1).into_font(),
        ))
        .map_err(drawing_err)
    }

    fn open(
        &mut self,
        root: &DrawingArea<SVGBackend<'_>, Shift>,
        tag: String,
    ) -> Result<(), PlotError> {
        self.push(root, tag)
    }

    fn close(&mut self, root: &DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), PlotError> {
        self.push(root, "</g>\n".to_string())
    }

    fn apply(self, mut svg: String) -> Result<String, PlotError> {
        for (k, tag) in self.replacements.iter().enumerate() {
            let needle = Self::placeholder(k);
            let missing = || PlotError::Drawing(format!("group marker {k} not found in the SVG"));
            let at = svg.find(&needle).ok_or_else(missing)?;
            let start = svg[..at].rfind("<text").ok_or_else(missing)?;
            let close = "</text>\n";
            let end = svg[at..]
                .find(close)
                .map(|e| at + e + close.len())
                .ok_or_else(missing)?;
            svg.replace_range(start..end, tag);
        }
        Ok(svg)
    }
}

/// Adds the class, counts and a `<title>` to the root `<svg>` element.
fn decorate_root(chart: &Chart, svg: String) -> String {
    let Some(open_end) = svg.find('>') else {
        return svg;
    };
    let (head, rest) = svg.split_at(open_end);
    let head = head.replacen(
        "<svg ",
        &format!(
            "<svg class=\"hvvt-plot\" data-series-count=\"{}\" data-limit-count=\"{}\" \
             font-family=\"sans-serif\" ",
            chart.series.len(),
            chart.limits.len()
        ),
        1,
    );
    // `rest` starts with the '>' of the root tag followed by a newline.
    let (gt, body) = rest.split_at(1);
    format!(
        "{head}{gt}\n<title>{}</title>{body}",
        escape_xml(&clean(&chart.title))
    )
}

/// A number for a label or legend as a user typed it, without binary floating-point noise:
/// rounded to 12 significant digits (noise from arithmetic on typed decimals sits in the 16th
/// and 17th), then printed in the shortest form that reads back as that value, never in
/// exponent form. `105.00000000000001` → `"105"`, `0.1 + 0.2` → `"0.3"`, `2.5` → `"2.5"`,
/// `-0.0` → `"0"`, `1e-7` → `"0.0000001"`; non-finite values as `"NaN"`, `"inf"`, `"-inf"`.
pub fn label_number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    let s = format!("{rounded}");
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

fn series_color(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

fn limit_values(chart: &Chart, axis: LimitAxis) -> impl Iterator<Item = f64> + '_ {
    chart
        .limits
        .iter()
        .filter(move |l| l.axis == axis)
        .map(|l| l.value)
}

fn checked_range(axis: &'static str, range: (f64, f64)) -> Result<(f64, f64), PlotError> {
    if range.0.is_finite() && range.1.is_finite() && range.0 < range.1 {
        Ok(range)
    } else {
        Err(PlotError::InvalidRange { axis, range })
    }
}

/// The range spanned by the finite `data` and `limits`, widened by `margin` of its span on each
/// side; a degenerate range is widened to a unit interval around its value, no values give (0, 1).
fn auto_range(
    data: impl Iterator<Item = f64>,
    limits: impl Iterator<Item = f64>,
    margin: f64,
) -> (f64, f64) {
    let (lo, hi) = data
        .chain(limits)
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1.0) {
        let half = (0.5 * lo.abs()).max(0.5);
        return (lo - half, hi + half);
    }
    (lo - margin * span, hi + margin * span)
}

/// Number of tick labels requested from plotters on the x and y axis.
const X_LABELS: usize = 10;
const Y_LABELS: usize = 8;

/// The fewest decimals (at most 9) that print every tick plotters places on `range` (asked for
/// at most `labels` ticks) exactly, so all tick labels of an axis share one format.
fn tick_decimals(range: (f64, f64), labels: usize) -> usize {
    let ticks = RangedCoordf64::from(range.0..range.1).key_points(BoldPoints(labels));
    let scale = (range.1 - range.0).abs().max(f64::MIN_POSITIVE);
    (0..9)
        .find(|&d| {
            let f = 10f64.powi(i32::try_from(d).unwrap_or(9));
            ticks
                .iter()
                .all(|t| ((t * f).round() / f - t).abs() <= 1e-9 * scale)
        })
        .unwrap_or(9)
}

fn format_tick(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    // Avoid "-0" and "-0.00".
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

fn inside(p: (f64, f64), x: (f64, f64), y: (f64, f64)) -> bool {
    p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1
}

/// Splits a polyline into the stretches that lie inside the rectangle `x` × `y`, breaking it at
/// non-finite points. Stretches with fewer than two points are dropped.
fn clip_polyline(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut flush = |current: &mut Vec<(f64, f64)>| {
        if current.len() >= 2 {
            runs.push(std::mem::take(current));
        } else {
            current.clear();
        }
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let finite = |p: (f64, f64)| p.0.is_finite() && p.1.is_finite();
        if !finite(a) || !finite(b) {
            flush(&mut current);
            continue;
        }
        match clip_segment(a, b, x, y) {
            None => flush(&mut current),
            Some((p, q, start_clipped, end_clipped)) => {
                if start_clipped || current.is_empty() {
                    flush(&mut current);
                    current.push(p);
                }
                current.push(q);
                if end_clipped {
                    flush(&mut current);
                }
            }
        }
    }
    flush(&mut current);
    runs
}

/// Liang–Barsky clipping of the segment `a`–`b` to the rectangle `x` × `y`: the visible part and
/// whether its start and end were moved.
#[allow(clippy::type_complexity)]
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64), bool, bool)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - x.0),
        (dx, x.1 - a.0),
        (-dy, a.1 - y.0),
        (dy, y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((at(t0), at(t1), t0 > 0.0, t1 < 1.0))
}

/// Removes control characters (not allowed in XML 1.0, and reserved for the group markers).
fn clean(s: &str) -> String {
    s.chars().filter(|c| !c.is_control()).collect()
}

/// Escapes text for use in XML character data and attribute values.
pub(crate) fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checks that tags are balanced and properly nested; returns the names of the elements.
    pub(crate) fn check_balanced(doc: &str) -> Vec<String> {
        let mut stack: Vec<String> = Vec::new();
        let mut seen = Vec::new();
        let mut rest = doc;
        while let Some(lt) = rest.find('<') {
            let after = &rest[lt + 1..];
            let gt = after.find('>').expect("unterminated tag");
            let tag = &after[..gt];
            rest = &after[gt + 1..];
            if tag.starts_with('!') || tag.starts_with('?') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                let open = stack.pop().expect("closing tag without opening tag");
                assert_eq!(open, name.trim(), "mismatched closing tag");
            } else {
                let name: String = tag
                    .chars()
                    .take_while(|c| !c.is_whitespace() && *c != '/')
                    .collect();
                seen.push(name.clone());
                if !tag.ends_with('/') {
                    stack.push(name);
                }
            }
        }
        assert!(stack.is_empty(), "unclosed tags: {stack:?}");
        seen
    }

    /// A phase family of lift curves with acceleration-like limits.
    pub(crate) fn family_chart() -> Chart {
        let mut chart = Chart::new(
            "Valve lift over phase <family> & limits",
            "cam angle [deg]",
            "valve lift [mm]",
        );
        for (k, phase) in (60..=140).step_by(10).enumerate() {
            let duration = 120.0 + 12.0 * k as f64;
            let lift_max = 2.0 + 0.9 * k as f64;
            let start = 200.0 - f64::from(phase);
            let points = (0..=360)
                .map(|i| {
                    let x = f64::from(i);
                    let u = (x - start) / duration;
                    let y = if (0.0..=1.0).contains(&u) {
                        lift_max * (std::f64::consts::PI * u).sin().powi(2)
                    } else {
                        0.0
                    };
                    (x, y)
                })
                .collect();
            chart
                .series
                .push(Series::line(format!("φ = {phase}°"), points));
        }
        chart
            .limits
            .push(LimitLine::horizontal("max lift 9.5 mm", 9.5));
        chart.limits.push(LimitLine::vertical("TDC", 180.0));
        chart
    }

    #[test]
    fn svg_is_balanced_and_names_everything() {
        let chart = family_chart();
        let svg = render_svg(&chart, 900, 500).expect("render");
        let tags = check_balanced(&svg);
        assert_eq!(tags.first().map(String::as_str), Some("svg"));
        assert!(!svg.contains('\u{1}'), "group marker left in the SVG");
        assert!(!svg.contains("<?xml"));
        for (i, s) in chart.series.iter().enumerate() {
            assert!(
                svg.contains(&format!(
                    "<g class=\"series\" data-index=\"{i}\" data-name=\"{}\">",
                    s.name
                )),
                "{}",
                s.name
            );
            assert!(
                svg.contains(&format!("\n{}\n</text>", s.name)),
                "legend {}",
                s.name
            );
        }
        for (j, l) in chart.limits.iter().enumerate() {
            assert!(
                svg.contains(&format!(
                    "<g class=\"limit\" data-index=\"{j}\" data-name=\"{}\"",
                    l.name
                )),
                "{}",
                l.name
            );
            assert!(
                svg.contains(&format!("\n{}\n</text>", l.name)),
                "legend {}",
                l.name
            );
        }
        assert_eq!(
            svg.matches("<g class=\"series\"").count(),
            chart.series.len()
        );
        assert_eq!(
            svg.matches("<g class=\"limit\"").count(),
            chart.limits.len()
        );
        assert_eq!(
            svg.matches("<g class=\"legend-entry\"").count(),
            chart.series.len() + chart.limits.len()
        );
        assert!(svg.contains("data-series-count=\"9\""));
        // Title is escaped, axis descriptions are present.
        assert!(svg.contains("Valve lift over phase &lt;family&gt; &amp; limits"));
        assert!(svg.contains("cam angle [deg]"));
        assert!(svg.contains("valve lift [mm]"));
        // Limit lines are dashed red.
        assert!(svg.contains(&format!("stroke-dasharray=\"{LIMIT_DASH}\"")));
        assert!(svg.contains("stroke=\"#D62728\""));
    }

    #[test]
    fn every_series_group_has_a_drawn_element() {
        let mut chart = family_chart();
        chart
            .series
            .push(Series::markers("points", vec![(10.0, 1.0), (20.0, 2.0)]));
        let svg = render_svg(&chart, 800, 450).expect("render");
        let groups: Vec<&str> = svg.split("<g class=\"series\"").skip(1).collect();
        assert_eq!(groups.len(), chart.series.len());
        for g in &groups {
            let body = &g[..g.find("</g>").expect("group closed")];
            assert!(
                body.contains("<polyline") || body.contains("<circle"),
                "empty group: {body}"
            );
        }
        let last = groups.last().expect("markers group");
        assert_eq!(
            last[..last.find("</g>").expect("closed")]
                .matches("<circle")
                .count(),
            2
        );
    }

    #[test]
    fn distinct_colours_for_twelve_series() {
        let mut set: Vec<_> = PALETTE.to_vec();
        set.sort_unstable();
        set.dedup();
        assert_eq!(set.len(), 12);
        assert!(!set.contains(&LIMIT_COLOR));
    }

    #[test]
    fn user_text_cannot_forge_groups() {
        let mut chart = Chart::new("t\u{1}hvvt-group-0\u{1}", "x [-]", "y [-]");
        chart.series.push(Series::line(
            "a\"b<c>&\u{1}hvvt-group-1\u{1}",
            vec![(0.0, 0.0), (1.0, 1.0)],
        ));
        let svg = render_svg(&chart, 400, 300).expect("render");
        check_balanced(&svg);
        assert!(svg.contains("data-name=\"a&quot;b&lt;c&gt;&amp;hvvt-group-1\""));
        assert_eq!(svg.matches("<g class=\"series\"").count(), 1);
    }

    #[test]
    fn clipping_and_ranges() {
        let runs = clip_polyline(
            &[
                (-1.0, 0.5),
                (0.5, 0.5),
                (2.0, 0.5),
                (f64::NAN, 0.0),
                (0.2, 0.2),
                (0.4, 0.4),
            ],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        assert_eq!(
            runs,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
                vec![(0.2, 0.2), (0.4, 0.4)]
            ]
        );
        assert!(clip_polyline(&[(2.0, 2.0), (3.0, 3.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());

        assert_eq!(
            auto_range(std::iter::empty(), std::iter::empty(), 0.05),
            (0.0, 1.0)
        );
        assert_eq!(
            auto_range([2.0].into_iter(), std::iter::empty(), 0.05),
            (1.0, 3.0)
        );
        let (lo, hi) = auto_range([0.0, 10.0].into_iter(), [-26.0].into_iter(), 0.0);
        assert_eq!((lo, hi), (-26.0, 10.0));

        let mut chart = Chart::new("t", "x", "y");
        chart.x_range = Some((1.0, 1.0));
        assert!(matches!(
            render_svg(&chart, 400, 300),
            Err(PlotError::InvalidRange { axis: "x", .. })
        ));
        chart.x_range = None;
        assert!(matches!(
            render_svg(&chart, 10, 300),
            Err(PlotError::InvalidSize { .. })
        ));
        // An empty chart still renders.
        let svg = render_svg(&chart, 400, 300).expect("empty chart");
        check_balanced(&svg);
        assert!(svg.contains("data-series-count=\"0\""));
    }

    #[test]
    fn tick_formatting() {
        assert_eq!(tick_decimals((0.0, 360.0), 10), 0);
        assert_eq!(tick_decimals((0.0, 1.0), 10), 1);
        assert_eq!(tick_decimals((1.0, 9.9), 8), 0);
        assert_eq!(tick_decimals((0.0, 0.5), 10), 1);
        assert_eq!(tick_decimals((0.0, 0.045), 10), 3);
        assert_eq!(format_tick(-0.0001, 2), "0.00");
        assert_eq!(format_tick(-1.5, 1), "-1.5");
    }
}
