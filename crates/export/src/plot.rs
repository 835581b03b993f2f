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
//! workspace enables only the SVG backend. A PNG of a plot is rasterised from its SVG by the
//! `png` module (resvg, in-process: `report --png`); `tests/browser/check_report.py` still
//! renders the whole report in headless Chromium, as a browser shows it.

use std::fmt;

use plotters::coord::cartesian::Cartesian2d;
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

/// Font sizes in pixels, one set for every chart: title, subtitle, tick labels, axis
/// descriptions, legend.
pub const TITLE_FONT_PX: u32 = 20;
/// Subtitle (the "constant" notes) font size, px.
pub const SUBTITLE_FONT_PX: u32 = 14;
/// Tick label font size, px.
pub const TICK_FONT_PX: u32 = 14;
/// Axis description font size, px.
pub const AXIS_FONT_PX: u32 = 16;
/// Legend font size, px.
pub const LEGEND_FONT_PX: u32 = 14;

/// Estimated advance of one character as a multiple of the nominal font size, used to wrap
/// titles and cut legend names so that they fit. plotters writes `font-size` as the nominal
/// size / 1.24, so this is 0.744 em of the size the browser uses; measured in headless Chromium
/// (Debian's fonts) on the test charts, the widest text came to 0.92 of this estimate.
pub const CHAR_WIDTH_EM: f64 = 0.6;

/// Relative resolution below which an axis's data span counts as no span: `span ≤ 1e-7 ×
/// magnitude` is below anything seven significant digits can show (9 mm ± 6e-11 mm is a
/// constant 9 mm, not a curve).
pub const RELATIVE_RESOLUTION: f64 = 1e-7;

/// Absolute resolution below which a span (and a magnitude) is no span: the charts plot mm,
/// degrees and mm per radian powers, where 1e-9 is numerical noise.
pub const ABSOLUTE_RESOLUTION: f64 = 1e-9;

/// How one axis is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AxisPlan {
    /// The visible range.
    range: (f64, f64),
    /// `Some(v)`: the data are the constant `v` (within the resolutions); the axis shows one
    /// label at `v` and the chart a "(constant …)" subtitle.
    constant: Option<f64>,
}

/// The visible range of one axis and whether its data are constant: an explicit range as
/// given; otherwise the finite `data` and `limits`, widened by `margin` of their span on each
/// side, or, when the span is below [`RELATIVE_RESOLUTION`] × magnitude or
/// [`ABSOLUTE_RESOLUTION`], a constant padded by 5 % of its magnitude (at least 1) on each side.
/// No values give (0, 1).
fn plan_axis(
    axis: &'static str,
    explicit: Option<(f64, f64)>,
    data: impl Iterator<Item = f64> + Clone,
    limits: impl Iterator<Item = f64>,
    margin: f64,
) -> Result<AxisPlan, PlotError> {
    if let Some(r) = explicit {
        return Ok(AxisPlan {
            range: checked_range(axis, r)?,
            constant: None,
        });
    }
    let has_data = data.clone().any(f64::is_finite);
    let (lo, hi) = data
        .chain(limits)
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return Ok(AxisPlan {
            range: (0.0, 1.0),
            constant: None,
        });
    }
    let span = hi - lo;
    let magnitude = lo.abs().max(hi.abs());
    if span <= RELATIVE_RESOLUTION * magnitude || span <= ABSOLUTE_RESOLUTION {
        let mid = 0.5 * (lo + hi);
        let v = if mid.abs() <= ABSOLUTE_RESOLUTION {
            0.0
        } else {
            mid
        };
        let pad = (0.05 * v.abs()).max(1.0);
        return Ok(AxisPlan {
            range: (v - pad, v + pad),
            // Only data make a constant worth a note; a lone limit line is just a range.
            constant: has_data.then_some(v),
        });
    }
    Ok(AxisPlan {
        range: (lo - margin * span, hi + margin * span),
        constant: None,
    })
}

/// The range spanned by the finite `data` and `limits` (see [`plan_axis`]).
#[cfg(test)]
fn auto_range(
    data: impl Iterator<Item = f64> + Clone,
    limits: impl Iterator<Item = f64>,
    margin: f64,
) -> (f64, f64) {
    plan_axis("x", None, data, limits, margin)
        .map(|p| p.range)
        .unwrap_or((0.0, 1.0))
}

/// A constant axis value as its one label: at least 3 decimals and 4 significant digits
/// (`9` → `9.000`, `0.000123456` → `0.0001235`, `378.178` → `378.178`), `0` as `0`.
pub fn constant_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return label_number(v);
    }
    let mag = v.abs().log10().floor();
    let decimals = (3.0 - mag).clamp(3.0, 12.0) as usize;
    format_tick(v, decimals)
}

/// The unit in an axis description's trailing brackets (`"valve lift [mm]"` → `"mm"`).
fn unit_of(label: &str) -> Option<&str> {
    let open = label.rfind('[')?;
    let close = label[open..].find(']')? + open;
    let unit = label[open + 1..close].trim();
    (!unit.is_empty()).then_some(unit)
}

/// The subtitle naming the constant axes: `(constant 9.000 mm)` for one, `(x constant … ; y
/// constant …)` for both, `None` for neither.
fn constant_subtitle(chart: &Chart, x: &AxisPlan, y: &AxisPlan) -> Option<String> {
    let part = |v: f64, label: &str| match unit_of(label) {
        Some(u) => format!("constant {} {u}", constant_label(v)),
        None => format!("constant {}", constant_label(v)),
    };
    match (x.constant, y.constant) {
        (None, None) => None,
        (Some(v), None) => Some(format!("({})", part(v, &chart.x_label))),
        (None, Some(v)) => Some(format!("({})", part(v, &chart.y_label))),
        (Some(a), Some(b)) => Some(format!(
            "(x {}; y {})",
            part(a, &chart.x_label),
            part(b, &chart.y_label)
        )),
    }
}

/// Estimated width in pixels of `text` at `font_px` (see [`CHAR_WIDTH_EM`]).
pub fn text_width_px(text: &str, font_px: u32) -> f64 {
    CHAR_WIDTH_EM * f64::from(font_px) * text.chars().count() as f64
}

/// `text` broken at spaces into lines no wider than `max_px` at `font_px`, at most `max_lines`;
/// the last line is cut with "…" when the text does not fit.
pub fn wrap_text(text: &str, font_px: u32, max_px: f64, max_lines: usize) -> Vec<String> {
    let max_chars = fit_chars(max_px, font_px);
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for word in text.split_whitespace() {
        let candidate = if current.is_empty() {
            word.to_string()
        } else {
            format!("{current} {word}")
        };
        if candidate.chars().count() <= max_chars || current.is_empty() {
            current = candidate;
        } else {
            lines.push(std::mem::take(&mut current));
            current = word.to_string();
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    if lines.len() > max_lines {
        let rest = lines.split_off(max_lines - 1).join(" ");
        lines.push(rest);
    }
    for line in &mut lines {
        *line = ellipsize(line, max_chars);
    }
    lines
}

/// How many characters fit `max_px` at `font_px` (at least 2).
fn fit_chars(max_px: f64, font_px: u32) -> usize {
    ((max_px / (CHAR_WIDTH_EM * f64::from(font_px)))
        .floor()
        .max(2.0)) as usize
}

/// `s` cut to `max_chars` characters, the last one "…", when longer.
fn ellipsize(s: &str, max_chars: usize) -> String {
    if s.chars().count() <= max_chars {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(max_chars.saturating_sub(1)).collect();
        t.push('…');
        t
    }
}

/// Renders `chart` as a standalone SVG document of `width` × `height` pixels (no XML prolog, so
/// it can be inlined in HTML as is).
///
/// The title (wrapped to two lines when it is wider than the image) and a subtitle naming
/// constant axes are at the top, the plot area on the left, the legend naming every series and
/// limit line on the right. An axis whose data do not vary (see [`RELATIVE_RESOLUTION`]) is
/// padded around the value and shows that one value as its only label. A line series with a
/// single visible point is drawn as a marker. See the [module documentation](self) for the group
/// structure that identifies each series.
///
/// # Errors
///
/// [`PlotError::InvalidSize`] below 200 × 150 px, [`PlotError::InvalidRange`] for a non-finite or
/// empty explicit range, [`PlotError::Drawing`] if plotters fails.
pub fn render_svg(chart: &Chart, width: u32, height: u32) -> Result<String, PlotError> {
    if width < 200 || height < 150 {
        return Err(PlotError::InvalidSize { width, height });
    }
    // Only points with both coordinates finite are drawn, so only they set the ranges.
    let drawable = || {
        chart.series.iter().flat_map(|s| {
            s.points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
        })
    };
    let xs = || drawable().map(|p| p.0);
    let ys = || drawable().map(|p| p.1);
    let x_plan = plan_axis(
        "x",
        chart.x_range,
        xs(),
        limit_values(chart, LimitAxis::Vertical),
        // Lines span the x range edge to edge; markers need room for their radius.
        if chart.series.iter().any(|s| s.style == SeriesStyle::Markers) {
            0.05
        } else {
            0.0
        },
    )?;
    let y_plan = plan_axis(
        "y",
        chart.y_range,
        ys(),
        limit_values(chart, LimitAxis::Horizontal),
        0.05,
    )?;

    let mut markers = Markers::default();
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (width, height)).into_drawing_area();
        root.fill(&RGBColor(255, 255, 255)).map_err(drawing_err)?;
        draw_chart(chart, &root, x_plan, y_plan, &mut markers)?;
        root.present().map_err(drawing_err)?;
    }
    let svg = markers.apply(buf)?;
    Ok(decorate_root(chart, svg))
}

/// Draws everything onto `root`, inserting group markers through `markers`.
fn draw_chart(
    chart: &Chart,
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    x_plan: AxisPlan,
    y_plan: AxisPlan,
    markers: &mut Markers,
) -> Result<(), PlotError> {
    let (x_range, y_range) = (x_plan.range, y_plan.range);
    let (width, _) = root.dim_in_pixel();
    let w = i32::try_from(width).unwrap_or(i32::MAX);

    // Title and subtitle, centred over the whole image, in a strip of their own height.
    let title_lines = if chart.title.is_empty() {
        Vec::new()
    } else {
        wrap_text(
            &clean(&chart.title),
            TITLE_FONT_PX,
            f64::from(width) - 24.0,
            2,
        )
    };
    let subtitle = constant_subtitle(chart, &x_plan, &y_plan)
        .map(|s| ellipsize(&s, fit_chars(f64::from(width) - 24.0, SUBTITLE_FONT_PX)));
    let title_px = i32::try_from(TITLE_FONT_PX).unwrap_or(20);
    let sub_px = i32::try_from(SUBTITLE_FONT_PX).unwrap_or(14);
    let mut top = 8;
    for line in &title_lines {
        root.draw(&Text::new(
            line.clone(),
            (w / 2, top),
            TextStyle::from(("sans-serif", f64::from(TITLE_FONT_PX)).into_font())
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(drawing_err)?;
        top += title_px + 4;
    }
    if let Some(sub) = &subtitle {
        root.draw(&Text::new(
            sub.clone(),
            (w / 2, top),
            TextStyle::from(("sans-serif", f64::from(SUBTITLE_FONT_PX)).into_font())
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(drawing_err)?;
        top += sub_px + 4;
    }
    let body = root.margin(u32::try_from(top).unwrap_or(0), 0, 0, 0);

    let legend_width = legend_width(chart, width);
    let (plot_area, legend_area) = body.split_horizontally(width - legend_width);

    let mut builder = ChartBuilder::on(&plot_area);
    builder
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(68);
    let mut ctx = builder
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(drawing_err)?;

    let x_decimals = tick_decimals(x_range, X_LABELS);
    let y_decimals = tick_decimals(y_range, Y_LABELS);
    let x_fmt = move |v: &f64| format_tick(*v, x_decimals);
    let y_fmt = move |v: &f64| format_tick(*v, y_decimals);
    let tick_font = ("sans-serif", f64::from(TICK_FONT_PX)).into_font();
    ctx.configure_mesh()
        .x_desc(clean(&chart.x_label))
        .y_desc(clean(&chart.y_label))
        // A constant axis gets its one label below, not plotters' ticks around it.
        .x_labels(if x_plan.constant.is_some() {
            0
        } else {
            X_LABELS
        })
        .y_labels(if y_plan.constant.is_some() {
            0
        } else {
            Y_LABELS
        })
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(tick_font.clone())
        .axis_desc_style(("sans-serif", f64::from(AXIS_FONT_PX)).into_font())
        .bold_line_style(RGBColor(0, 0, 0).mix(0.12))
        .light_line_style(RGBColor(0, 0, 0).mix(0.04))
        .axis_style(RGBColor(0, 0, 0))
        .draw()
        .map_err(drawing_err)?;
    draw_constant_ticks(root, &ctx, x_plan, y_plan)?;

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
        let runs = clip_polyline(&series.points, x_range, y_range);
        let visible: Vec<(f64, f64)> = series
            .points
            .iter()
            .copied()
            .filter(|p| inside(*p, x_range, y_range))
            .collect();
        match series.style {
            // A line of one visible point (or none drawn between visible points) would draw
            // nothing: mark the points instead, so that every series with data shows.
            SeriesStyle::Line if runs.is_empty() => {
                for &p in &visible {
                    area.draw(&Circle::new(p, 3, color.filled()))
                        .map_err(drawing_err)?;
                }
            }
            SeriesStyle::Line => {
                let style = ShapeStyle::from(&color).stroke_width(2);
                for run in runs {
                    area.draw(&PathElement::new(run, style))
                        .map_err(drawing_err)?;
                }
            }
            SeriesStyle::Markers => {
                let style = color.filled();
                for &p in &visible {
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

/// The one tick, grid line and label of each constant axis, at its value.
fn draw_constant_ticks(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    ctx: &plotters::chart::ChartContext<
        '_,
        SVGBackend<'_>,
        Cartesian2d<RangedCoordf64, RangedCoordf64>,
    >,
    x_plan: AxisPlan,
    y_plan: AxisPlan,
) -> Result<(), PlotError> {
    let (x_range, y_range) = (x_plan.range, y_plan.range);
    let font = ("sans-serif", f64::from(TICK_FONT_PX)).into_font();
    let grid = ShapeStyle::from(&RGBColor(0, 0, 0).mix(0.12)).stroke_width(1);
    let black = ShapeStyle::from(&RGBColor(0, 0, 0)).stroke_width(1);
    if let Some(v) = y_plan.constant {
        let (x0, y) = ctx.backend_coord(&(x_range.0, v));
        let (x1, _) = ctx.backend_coord(&(x_range.1, v));
        root.draw(&PathElement::new(vec![(x0, y), (x1, y)], grid))
            .map_err(drawing_err)?;
        root.draw(&PathElement::new(vec![(x0 - 5, y), (x0, y)], black))
            .map_err(drawing_err)?;
        root.draw(&Text::new(
            constant_label(v),
            (x0 - 8, y),
            TextStyle::from(font.clone()).pos(Pos::new(HPos::Right, VPos::Center)),
        ))
        .map_err(drawing_err)?;
    }
    if let Some(v) = x_plan.constant {
        let (x, y0) = ctx.backend_coord(&(v, y_range.0));
        let (_, y1) = ctx.backend_coord(&(v, y_range.1));
        root.draw(&PathElement::new(vec![(x, y0), (x, y1)], grid))
            .map_err(drawing_err)?;
        root.draw(&PathElement::new(vec![(x, y0), (x, y0 + 5)], black))
            .map_err(drawing_err)?;
        root.draw(&Text::new(
            constant_label(v),
            (x, y0 + 8),
            TextStyle::from(font).pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(drawing_err)?;
    }
    Ok(())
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
    let pitch = ((h - top - 20) / count.max(1)).clamp(8, 22);
    // One legend font for every chart; only a legend too long for the image shrinks it.
    let legend_px = i32::try_from(LEGEND_FONT_PX).unwrap_or(14);
    let font_size = f64::from(pitch.min(legend_px + 4) - 4).max(8.0);
    let max_chars = fit_chars(f64::from(w - 44 - 10), LEGEND_FONT_PX);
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
        area.draw(&Text::new(
            ellipsize(&legend_label(series), max_chars),
            (44, y),
            text_style.clone(),
        ))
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
        area.draw(&Text::new(
            ellipsize(&name, max_chars),
            (44, y),
            text_style.clone(),
        ))
        .map_err(drawing_err)?;
        markers.close(root)?;
        y += pitch;
    }
    markers.close(root)
}

/// The legend text of a series: its name, marked "(no data)" when it has no drawable point.
fn legend_label(series: &Series) -> String {
    let name = clean(&series.name);
    if series
        .points
        .iter()
        .any(|p| p.0.is_finite() && p.1.is_finite())
    {
        name
    } else {
        format!("{name} (no data)")
    }
}

/// Width in pixels reserved for the legend: enough for the longest name, at most a third of the
/// image.
fn legend_width(chart: &Chart, width: u32) -> u32 {
    let longest = chart
        .series
        .iter()
        .map(|s| legend_label(s).chars().count())
        .chain(chart.limits.iter().map(|l| clean(&l.name).chars().count()))
        .max();
    match longest {
        None => 0,
        Some(chars) => {
            // Sample line, gaps and the name at the legend font.
            let name_px = CHAR_WIDTH_EM * f64::from(LEGEND_FONT_PX) * chars as f64;
            let wanted = 56 + name_px.ceil() as u32;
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

/// Number of tick labels requested from plotters on the x and y axis.
const X_LABELS: usize = 10;
const Y_LABELS: usize = 8;

/// The fewest decimals (at most 12) that print every tick plotters places on `range` (asked for
/// at most `labels` ticks) exactly and tell every tick from its neighbours, so all tick labels
/// of an axis share one format and no two read the same. The ticks follow the span (plotters
/// steps by 1, 2 or 5 × 10^k), so the digits shown are the ones the span resolves.
fn tick_decimals(range: (f64, f64), labels: usize) -> usize {
    let ticks = RangedCoordf64::from(range.0..range.1).key_points(BoldPoints(labels));
    let scale = (range.1 - range.0).abs().max(f64::MIN_POSITIVE);
    (0..=12)
        .find(|&d| {
            let f = 10f64.powi(i32::try_from(d).unwrap_or(12));
            let exact = ticks
                .iter()
                .all(|t| ((t * f).round() / f - t).abs() <= 1e-9 * scale);
            let mut texts: Vec<String> = ticks.iter().map(|&t| format_tick(t, d)).collect();
            texts.dedup();
            exact && texts.len() == ticks.len()
        })
        .unwrap_or(12)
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

/// Degenerate data: the charts of the reference design (constant maximum lift) and of families
/// with one point, one phase, zero lift or no data, checked by the SVG's text and coordinates.
#[cfg(test)]
mod degenerate {
    use super::*;

    /// One `<text>` element: position, anchor, font size as written, rotation and content.
    #[derive(Debug, Clone)]
    struct TextEl {
        x: f64,
        y: f64,
        anchor: String,
        size: f64,
        rotated: bool,
        text: String,
    }

    /// The font size plotters writes for a nominal size (it divides by 1.24).
    fn written(nominal: u32) -> f64 {
        f64::from(nominal) / 1.24
    }

    fn is_size(t: &TextEl, nominal: u32) -> bool {
        (t.size - written(nominal)).abs() < 1e-9
    }

    fn attr(tag: &str, name: &str) -> Option<String> {
        let key = format!(" {name}=\"");
        let at = tag.find(&key)? + key.len();
        let end = tag[at..].find('"')? + at;
        Some(tag[at..end].to_string())
    }

    fn texts(svg: &str) -> Vec<TextEl> {
        let mut out = Vec::new();
        let mut rest = svg;
        while let Some(at) = rest.find("<text") {
            let open_end = rest[at..].find('>').expect("tag") + at;
            let tag = &rest[at..open_end];
            let close = rest[open_end..].find("</text>").expect("close") + open_end;
            let text = rest[open_end + 1..close]
                .trim()
                .replace("&apos;", "'")
                .replace("&#39;", "'")
                .replace("&quot;", "\"")
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&");
            let num = |n: &str| {
                attr(tag, n)
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(f64::NAN)
            };
            out.push(TextEl {
                x: num("x"),
                y: num("y"),
                anchor: attr(tag, "text-anchor").unwrap_or_else(|| "start".into()),
                size: attr(tag, "font-size")
                    .and_then(|v| v.trim_end_matches("px").parse().ok())
                    .unwrap_or(f64::NAN),
                rotated: attr(tag, "transform").is_some_and(|t| t.starts_with("rotate(")),
                text,
            });
            rest = &rest[close..];
        }
        out
    }

    /// Extent along the text's run (horizontal, or vertical for the rotated y description)
    /// by the width estimate the layout uses, at the nominal size (written × 1.24).
    fn extent(t: &TextEl) -> (f64, f64) {
        let w = CHAR_WIDTH_EM * t.size * 1.24 * t.text.chars().count() as f64;
        let at = if t.rotated { t.y } else { t.x };
        match t.anchor.as_str() {
            "middle" => (at - 0.5 * w, at + 0.5 * w),
            "end" => (at - w, at),
            _ => (at, at + w),
        }
    }

    /// Checks every text of `svg` (`width` × `height`): inside the canvas, no two tick labels
    /// of one axis alike, and returns the texts.
    fn check_texts(svg: &str, width: f64, height: f64) -> Vec<TextEl> {
        let ts = texts(svg);
        for t in &ts {
            let (a, b) = extent(t);
            let (run, across) = if t.rotated {
                (height, (t.x, width))
            } else {
                (width, (t.y, height))
            };
            assert!(
                a >= 0.0 && b <= run && across.0 >= 0.0 && across.0 <= across.1,
                "text outside the {width}x{height} canvas: {t:?}"
            );
            assert!(!t.text.is_empty(), "empty text element {t:?}");
        }
        // Tick labels: the texts at the tick font size. Rows (x axis) share y, columns
        // (y axis) share x and anchor "end".
        let ticks: Vec<&TextEl> = ts
            .iter()
            .filter(|t| is_size(t, TICK_FONT_PX) && !t.text.starts_with('('))
            .collect();
        for group in [
            ticks
                .iter()
                .filter(|t| t.anchor == "end")
                .map(|t| t.text.clone())
                .collect::<Vec<_>>(),
            ticks
                .iter()
                .filter(|t| t.anchor == "middle")
                .map(|t| t.text.clone())
                .collect::<Vec<_>>(),
        ] {
            let mut sorted = group.clone();
            sorted.sort();
            sorted.dedup();
            assert_eq!(
                sorted.len(),
                group.len(),
                "duplicate tick labels: {group:?}"
            );
        }
        ts
    }

    fn maybe_save(name: &str, svg: &str) {
        // For looking at the charts: HVVT_PLOT_DIR=/tmp/… cargo test -p hvvt-export degenerate
        if let Some(dir) = std::env::var_os("HVVT_PLOT_DIR") {
            let dir = std::path::PathBuf::from(dir);
            std::fs::create_dir_all(&dir).expect("dir");
            std::fs::write(dir.join(format!("{name}.svg")), svg).expect("write");
        }
    }

    /// Figure 13 of the reference design: maximum lift 9 mm at every phase (to 6e-11 mm)
    /// against the duration.
    fn constant_lift_chart() -> Chart {
        let mut c = Chart::new(
            "Maximum lift against duration (HVVT opening duration, 16 phases)",
            "duration at 0.3 mm [degCA]",
            "maximum valve lift [mm]",
        );
        let pts = (0..16)
            .map(|k| {
                let noise = if k % 3 == 0 { 6e-11 } else { -4e-11 };
                (378.178 - 10.0 * f64::from(k), 9.0 + noise)
            })
            .collect();
        c.series.push(Series::line("HVVT-OD-01", pts));
        c
    }

    #[test]
    fn constant_lift_shows_one_label_and_a_subtitle() {
        let svg = render_svg(&constant_lift_chart(), 900, 560).expect("render");
        maybe_save("constant_lift", &svg);
        let ts = check_texts(&svg, 900.0, 560.0);
        let nines: Vec<&TextEl> = ts.iter().filter(|t| t.text.starts_with("9.0")).collect();
        assert_eq!(nines.len(), 1, "{nines:?}");
        assert_eq!(nines[0].text, "9.000");
        assert!(
            ts.iter().any(|t| t.text == "(constant 9.000 mm)"),
            "{:?}",
            ts.iter().map(|t| &t.text).collect::<Vec<_>>()
        );
        assert!(!svg.contains("9.00000"));
        // The line does not drop: all its points lie on one pixel row.
        let body = &svg[svg.find("<g class=\"series\"").expect("series")..];
        let poly = &body[body.find("points=\"").expect("polyline") + 8..];
        let poly = &poly[..poly.find('"').expect("end")];
        let rows: Vec<&str> = poly
            .split_whitespace()
            .map(|p| p.split(',').nth(1).expect("y"))
            .collect();
        assert!(
            rows.len() >= 2 && rows.iter().all(|r| *r == rows[0]),
            "{poly}"
        );
    }

    #[test]
    fn constant_x_with_markers_and_both_constant() {
        // Closing acceleration against maximum lift: x constant, y constant too.
        let mut c = Chart::new(
            "Closing acceleration against maximum lift",
            "maximum valve lift [mm]",
            "closing acceleration [mm/rad²]",
        );
        let pts = (0..16)
            .map(|k| (9.0 + 1e-11 * f64::from(k % 2), -25.9 - 1e-12 * f64::from(k)))
            .collect();
        c.series.push(Series::markers("HVVT-OD-01", pts));
        let svg = render_svg(&c, 900, 560).expect("render");
        maybe_save("constant_both", &svg);
        let ts = check_texts(&svg, 900.0, 560.0);
        let texts: Vec<&str> = ts.iter().map(|t| t.text.as_str()).collect();
        assert!(
            texts.contains(&"(x constant 9.000 mm; y constant -25.900 mm/rad²)"),
            "{texts:?}"
        );
        assert_eq!(texts.iter().filter(|t| **t == "9.000").count(), 1);
        assert_eq!(texts.iter().filter(|t| **t == "-25.900").count(), 1);
        // All 16 markers on one spot.
        let circles: Vec<(String, String)> = svg
            .split("<circle")
            .skip(1)
            .map(|c| (attr(c, "cx").expect("cx"), attr(c, "cy").expect("cy")))
            .collect();
        assert!(circles.len() >= 16);
        assert!(circles[..16].iter().all(|c| *c == circles[0]));
    }

    #[test]
    fn zero_lift_one_point_one_phase_and_empty() {
        let cases: Vec<(&str, Chart)> = vec![
            ("zero_lift", {
                let mut c = Chart::new(
                    "Valve lift, phase 150°",
                    "cam angle [deg]",
                    "valve lift [mm]",
                );
                c.series.push(Series::line(
                    "φ = 150°",
                    (0..=360).map(|i| (f64::from(i), 0.0)).collect(),
                ));
                c
            }),
            ("one_point", {
                let mut c = Chart::new("One point", "duration [degCA]", "maximum valve lift [mm]");
                c.series
                    .push(Series::line("φ = 105°", vec![(298.178, 9.0)]));
                c
            }),
            ("one_phase", {
                let mut c = Chart::new("One phase", "cam angle [deg]", "valve lift [mm]");
                c.series.push(Series::line(
                    "φ = 105°",
                    (0..=360)
                        .map(|i| {
                            let x = f64::from(i);
                            (x, 9.0 * (x.to_radians()).sin().max(0.0))
                        })
                        .collect(),
                ));
                c
            }),
            ("empty_series", {
                let mut c = Chart::new("No data", "cam angle [deg]", "valve lift [mm]");
                c.series.push(Series::line("φ = 150°", vec![]));
                c.series
                    .push(Series::line("φ = 160°", vec![(f64::NAN, 1.0)]));
                c
            }),
        ];
        for (name, chart) in cases {
            let svg = render_svg(&chart, 900, 560).expect(name);
            maybe_save(name, &svg);
            tests::check_balanced(&svg);
            let ts = check_texts(&svg, 900.0, 560.0);
            let texts: Vec<&str> = ts.iter().map(|t| t.text.as_str()).collect();
            match name {
                "zero_lift" => {
                    assert!(texts.contains(&"(constant 0 mm)"), "{texts:?}");
                    assert_eq!(texts.iter().filter(|t| **t == "0").count(), 2, "{texts:?}");
                }
                "one_point" => {
                    assert!(
                        texts.contains(&"(x constant 298.178 degCA; y constant 9.000 mm)"),
                        "{texts:?}"
                    );
                    // The single point is drawn (as a marker), not dropped.
                    let group = &svg[svg.find("<g class=\"series\"").expect("g")..];
                    assert!(group[..group.find("</g>").expect("end")].contains("<circle"));
                }
                "one_phase" => {
                    assert!(!texts.iter().any(|t| t.contains("constant")), "{texts:?}");
                    assert!(texts.contains(&"φ = 105°"));
                }
                _ => {
                    assert!(texts.contains(&"φ = 150° (no data)"), "{texts:?}");
                    assert!(texts.contains(&"φ = 160° (no data)"), "{texts:?}");
                }
            }
        }
    }

    #[test]
    fn long_titles_wrap_and_one_font_size() {
        let mut c = family_chart_long_title();
        let svg = render_svg(&c, 600, 400).expect("render");
        maybe_save("long_title", &svg);
        let ts = check_texts(&svg, 600.0, 400.0);
        let titles: Vec<&TextEl> = ts.iter().filter(|t| is_size(t, TITLE_FONT_PX)).collect();
        assert_eq!(titles.len(), 2, "{titles:?}");
        for t in &titles {
            let (a, b) = extent(t);
            assert!(b - a < 600.0 - 24.0 + 1e-9, "{t:?}");
        }
        // Every chart uses the same sizes: title, tick, axis and legend fonts only.
        c.title = "Short".into();
        for svg in [svg, render_svg(&c, 900, 560).expect("short")] {
            for t in texts(&svg) {
                assert!(
                    [
                        TITLE_FONT_PX,
                        SUBTITLE_FONT_PX,
                        TICK_FONT_PX,
                        AXIS_FONT_PX,
                        LEGEND_FONT_PX
                    ]
                    .iter()
                    .any(|&s| is_size(&t, s)),
                    "{t:?}"
                );
            }
        }
    }

    fn family_chart_long_title() -> Chart {
        let mut c = tests::family_chart();
        c.title = "Working-curve comb: the rocker roller's contact normals along the working \
                   curve of the intermediate lever, every 5 degrees of cam angle, reference design"
            .into();
        c.series[0].name =
            "a legend name far too long for the legend strip of a small chart".into();
        c
    }

    #[test]
    fn label_numbers_without_noise() {
        assert_eq!(label_number(105.00000000000001), "105");
        assert_eq!(label_number(0.1 + 0.2), "0.3");
        assert_eq!(label_number(2.5), "2.5");
        assert_eq!(label_number(-0.0), "0");
        assert_eq!(label_number(1e-7), "0.0000001");
        assert_eq!(label_number(-25.9), "-25.9");
        assert_eq!(label_number(65.0 + 8.0 * 5.0), "105");
        assert_eq!(label_number(378.17800000000005), "378.178");
        assert_eq!(label_number(f64::NAN), "NaN");
        assert_eq!(constant_label(9.0 - 6e-11), "9.000");
        assert_eq!(constant_label(0.000123456), "0.0001235");
        assert_eq!(constant_label(378.178), "378.178");
        assert_eq!(unit_of("valve lift [mm]"), Some("mm"));
        assert_eq!(unit_of("ratio"), None);
    }
}
