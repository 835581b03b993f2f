//! What comes back from the test bench and the shop: measured lift files and CMM point files
//! read, the measured-against-simulated comparison and the inspection rendered.
//!
//! Errors from the readers name the line of the file (`line N: …`); the binary prefixes the
//! file's path.

use crate::plot::{render_svg, Chart, Series};
use crate::ExportError;
use hvvt_geometry::Point;
use hvvt_kinematics::asmade::{PhaseDeviation, Registration};
use hvvt_kinematics::measured::{MeasuredComparison, MeasuredLift};

/// Most data rows read from a measured-lift or points file.
pub const MAX_ROWS: usize = 100_000;

/// Most points of a CMM point file (docs/spec.md "Bounds": 200 000 a part; registration and
/// rebuild are linear in the points). It was the measured lift's row bound, 100 000.
pub const MAX_POINTS: usize = 200_000;

/// What the angle column holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AngleUnit {
    /// Cam degrees (converted to crank degrees: × 2).
    CamDeg,
    /// Crank degrees.
    CrankDeg,
    /// Seconds (needs the cam speed).
    Seconds,
    /// Milliseconds (needs the cam speed).
    Milliseconds,
}

impl AngleUnit {
    /// The unit named on the command line: `cam-deg`, `crank-deg`, `s`, `ms`.
    pub fn parse(s: &str) -> Option<AngleUnit> {
        match s {
            "cam-deg" => Some(AngleUnit::CamDeg),
            "crank-deg" => Some(AngleUnit::CrankDeg),
            "s" => Some(AngleUnit::Seconds),
            "ms" => Some(AngleUnit::Milliseconds),
            _ => None,
        }
    }

    /// The unit a header name states by its suffix: `cam…_deg`, `crank…_deg`, `…_s`, `…_ms`.
    fn of_header(name: &str) -> Option<AngleUnit> {
        let n = name.trim().to_ascii_lowercase();
        if n.ends_with("_deg") && n.starts_with("cam") {
            Some(AngleUnit::CamDeg)
        } else if n.ends_with("_deg") && n.starts_with("crank") {
            Some(AngleUnit::CrankDeg)
        } else if n.ends_with("_ms") {
            Some(AngleUnit::Milliseconds)
        } else if n.ends_with("_s") {
            Some(AngleUnit::Seconds)
        } else {
            None
        }
    }
}

/// How to read a measured-lift CSV.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeasuredColumns {
    /// Header of the angle (or time) column; default the first column whose name starts
    /// with `crank`, `cam` or `time`.
    pub angle: Option<String>,
    /// Header of the lift column; default the first column whose name starts with `lift`.
    pub lift: Option<String>,
    /// Unit of the angle column; default from its header's suffix.
    pub angle_unit: Option<AngleUnit>,
    /// Lift unit: true for µm; default from the header's suffix (`_mm`, `_um`).
    pub lift_um: Option<bool>,
    /// Cam speed, rpm, for a time column.
    pub cam_rpm: Option<f64>,
}

/// Reads a measured lift (CSV with a header row) as crank degrees and mm.
///
/// # Errors
///
/// A missing column or unit, a field that is not a finite number (with its line), too many
/// rows, a time column without a positive cam speed.
pub fn read_measured(text: &str, cols: &MeasuredColumns) -> Result<MeasuredLift, ExportError> {
    let bad = |m: String| ExportError::InvalidArgument(m);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, head) = lines
        .next()
        .ok_or_else(|| bad("line 1: empty file (a header row is needed)".into()))?;
    let names: Vec<String> = head.split(',').map(|s| s.trim().to_string()).collect();
    let find = |want: &Option<String>,
                prefixes: &[&str],
                what: &str|
     -> Result<usize, ExportError> {
        match want {
            Some(w) => names.iter().position(|n| n == w).ok_or_else(|| {
                bad(format!("line 1: no column {w:?} (the header has {names:?})"))
            }),
            None => names
                .iter()
                .position(|n| {
                    let l = n.to_ascii_lowercase();
                    prefixes.iter().any(|p| l.starts_with(p))
                })
                .ok_or_else(|| {
                    bad(format!(
                        "line 1: no {what} column (a header starting with {prefixes:?}, or name it with the option)"
                    ))
                }),
        }
    };
    let ia = find(&cols.angle, &["crank", "cam", "time"], "angle")?;
    let il = find(&cols.lift, &["lift"], "lift")?;
    let unit = cols
        .angle_unit
        .or_else(|| AngleUnit::of_header(&names[ia]))
        .ok_or_else(|| {
            bad(format!(
                "line 1: column {:?}: units missing (name it crank_angle_deg, cam_angle_deg, time_s or time_ms, or give --angle-unit)",
                names[ia]
            ))
        })?;
    let lift_um = match cols.lift_um {
        Some(u) => u,
        None => {
            let l = names[il].to_ascii_lowercase();
            if l.ends_with("_mm") {
                false
            } else if l.ends_with("_um") {
                true
            } else {
                return Err(bad(format!(
                    "line 1: column {:?}: units missing (name it lift_mm or lift_um, or give --lift-unit)",
                    names[il]
                )));
            }
        }
    };
    let to_crank = match unit {
        AngleUnit::CamDeg => 2.0,
        AngleUnit::CrankDeg => 1.0,
        AngleUnit::Seconds | AngleUnit::Milliseconds => {
            let rpm = cols
                .cam_rpm
                .filter(|r| r.is_finite() && *r > 0.0)
                .ok_or_else(|| {
                    bad(format!(
                        "column {:?} is a time: give the cam speed with --rpm (a positive cam rpm)",
                        names[ia]
                    ))
                })?;
            // 720 crank degrees per cam revolution.
            let per_s = 720.0 * rpm / 60.0;
            if unit == AngleUnit::Seconds {
                per_s
            } else {
                per_s / 1000.0
            }
        }
    };
    let mut out = MeasuredLift {
        crank_deg: Vec::new(),
        lift: Vec::new(),
    };
    for (i, line) in lines {
        if out.lift.len() >= MAX_ROWS {
            return Err(bad(format!("line {}: more than {MAX_ROWS} rows", i + 1)));
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |k: usize| -> Result<f64, ExportError> {
            let v = fields.get(k).ok_or_else(|| {
                bad(format!(
                    "line {}: {} fields, column {:?} missing",
                    i + 1,
                    fields.len(),
                    names[k]
                ))
            })?;
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "line {}: {}: {:?} is not a finite number",
                        i + 1,
                        names[k],
                        crate::quote::short(v)
                    ))
                })
        };
        let a = get(ia)? * to_crank;
        let v = get(il)?;
        if let Some(&prev) = out.crank_deg.last() {
            if !(a > prev) {
                return Err(bad(format!(
                    "line {}: {}: the angle does not increase ({a} degCA after {prev})",
                    i + 1,
                    names[ia]
                )));
            }
        }
        out.crank_deg.push(a);
        out.lift.push(if lift_um { v / 1000.0 } else { v });
    }
    Ok(out)
}

/// Reads CMM points: a CSV of `x, y` in mm (part frame), with or without a header row.
///
/// # Errors
///
/// A row without two finite numbers (with its line), too many rows, no rows.
pub fn read_points(text: &str) -> Result<Vec<Point>, ExportError> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        let num = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok());
        match (num(0), num(1)) {
            (Some(x), Some(y)) if x.is_finite() && y.is_finite() => out.push(Point::new(x, y)),
            _ if out.is_empty() && i == 0 => {} // a header row
            _ => {
                return Err(ExportError::InvalidArgument(format!(
                    "line {}: {:?} is not two finite numbers x, y (mm)",
                    i + 1,
                    crate::quote::short(l)
                )))
            }
        }
        if out.len() > MAX_POINTS {
            return Err(ExportError::InvalidArgument(format!(
                "line {}: more than {MAX_POINTS} points",
                i + 1
            )));
        }
    }
    if out.is_empty() {
        return Err(ExportError::InvalidArgument("no points".into()));
    }
    Ok(out)
}

/// The comparison as text: offset, scale, lift loss, timing shifts, RMS and largest
/// difference.
pub fn measured_report(c: &MeasuredComparison) -> String {
    let mut s = format!(
        "alignment: offset {:+.6} degCA (measured later by this), lift scale {:.6} ({} iterations)\n",
        c.offset_deg, c.scale, c.iterations
    );
    s += &format!(
        "max lift: simulated {:.6} mm, measured peak {:.6} mm; lift loss at maximum {:.6} mm (from the scale)\n",
        c.simulated_max, c.measured_max, c.lift_loss
    );
    s += &format!(
        "{:>9} {:>12} {:>12} {:>12} {:>12} {:>10} {:>10}\n",
        "thresh mm", "sim open", "sim close", "meas open", "meas close", "Δopen", "Δclose"
    );
    let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
    for t in &c.timings {
        let sh = t.shift();
        s += &format!(
            "{:>9} {:>12} {:>12} {:>12} {:>12} {:>10} {:>10}\n",
            t.threshold,
            f(t.simulated.map(|x| x.0)),
            f(t.simulated.map(|x| x.1)),
            f(t.measured.map(|x| x.0)),
            f(t.measured.map(|x| x.1)),
            f(sh.map(|x| x.0)),
            f(sh.map(|x| x.1)),
        );
    }
    s += &format!(
        "after alignment: RMS difference {:.6} mm, largest {:.6} mm at {:.3} degCA\n",
        c.rms, c.max_difference.0, c.max_difference.1
    );
    s
}

/// The plot of measured against simulated lift, aligned, as SVG.
///
/// # Errors
///
/// The chart cannot be rendered ([`ExportError::Plot`]).
pub fn measured_svg(c: &MeasuredComparison) -> Result<String, ExportError> {
    let mut chart = Chart::new(
        format!(
            "Measured vs simulated lift (offset {:+.3} degCA)",
            c.offset_deg
        ),
        "crank angle (simulation), degCA",
        "valve lift, mm",
    );
    chart.series.push(Series::line(
        "simulated",
        c.aligned.iter().map(|a| (a.0, a.2)).collect(),
    ));
    chart.series.push(Series::markers(
        "measured (aligned)",
        c.aligned.iter().map(|a| (a.0, a.1)).collect(),
    ));
    render_svg(&chart, 900, 500).map_err(|e| ExportError::Plot {
        name: "measured_vs_simulated".into(),
        source: e,
    })
}

/// One part's registration as a line of text.
pub fn registration_line(part: &str, points: usize, r: &Registration) -> String {
    format!(
        "{part}: {points} points registered: rotation {:+.6}°, translation ({:+.6}, {:+.6}) mm; normal distance RMS {:.6} mm (before {:.6} mm), largest {:.6} mm at polar angle {:.2}°",
        r.motion.rot.angle().to_degrees(),
        r.motion.trans.x,
        r.motion.trans.y,
        r.rms,
        r.rms_before,
        r.max.0,
        r.max.1
    )
}

/// The registration of the lever's working curve, as the discs' but about the guide point G
/// (the rotation about G, the translation of G) and located by the nominal working-curve
/// parameter; with the points the file held off the working curve.
pub fn lever_registration_line(points: usize, left_out: usize, r: &Registration) -> String {
    let moved = r.motion.apply(r.pivot) - r.pivot;
    let at = if r.max.1 < 0.0 {
        format!(
            "on the zero-lift arc, {:.3} of its span before the transition",
            -r.max.1
        )
    } else {
        format!("on the lift area at u = h1/H1 = {:.4}", r.max.1)
    };
    format!(
        "lever: {points} points registered ({left_out} off the working curve left out): rotation about the guide point {:+.6}°, translation ({:+.6}, {:+.6}) mm; normal distance RMS {:.6} mm (before {:.6} mm), largest {:.6} mm {at}",
        r.motion.rot.angle().to_degrees(),
        moved.x,
        moved.y,
        r.rms,
        r.rms_before,
        r.max.0,
    )
}

/// The inspection table: lift deviation per phase, then the worst.
pub fn inspect_table(rows: &[PhaseDeviation], tolerance: f64) -> String {
    let mut s = format!(
        "{:>9} {:>14} {:>10} {:>12} {:>12} {:>12}\n",
        "phase°", "|Δlift| mm", "at cam°", "lift there", "max nominal", "max as made"
    );
    for r in rows {
        s += &format!(
            "{:>9.2} {:>14.6e} {:>10.1} {:>12.6} {:>12.6} {:>12.6}\n",
            r.phase_deg, r.worst, r.at_cam_deg, r.nominal_lift, r.max_lift.0, r.max_lift.1
        );
    }
    if let Some(w) = rows.iter().max_by(|a, b| a.worst.total_cmp(&b.worst)) {
        s += &format!(
            "worst lift deviation {:.6e} mm at phase {:.2}°, cam angle {:.1}° (tolerance {tolerance} mm): {}\n",
            w.worst,
            w.phase_deg,
            w.at_cam_deg,
            if w.worst <= tolerance { "ok" } else { "EXCEEDED" }
        );
    }
    s
}
