//! Lift tables for engine simulation (docs/lift-tables.md): plain CSV, the OpenWAM valve
//! lift block, a two-column angle–lift table of the kind GT-POWER and Ricardo WAVE import,
//! and a phase-family CSV (one column per phase); the side file `lift_tables.json` with the
//! crank-angle origin and direction, the opening and closing at each threshold and the
//! maximum lift of every table.

use crate::table::{to_json, Table};
use hvvt_kinematics::lift_table::{CrankOrigin, LiftTable};
use hvvt_kinematics::Swept;
use serde_json::json;

/// Decimals of the angle in the fixed-point formats (OpenWAM, GT).
pub const ANGLE_DECIMALS: usize = 4;
/// Decimals of the lift (mm) in the fixed-point formats: 1 nm.
pub const LIFT_DECIMALS: usize = 6;

/// The formats of `hvvt lift-table`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LiftFormat {
    /// `crank_angle_deg,lift_mm`, full precision, one file per phase.
    Csv,
    /// The OpenWAM valve lift block: point count, angle step and opening angle, then the
    /// lifts at equal steps from the opening, one per line; one file per phase.
    OpenWam,
    /// Two whitespace-separated columns, crank angle and lift, no header; one file per phase.
    Gt,
    /// One CSV: crank angle, then one lift column per phase.
    Family,
}

impl LiftFormat {
    /// The format named on the command line.
    pub fn parse(s: &str) -> Option<LiftFormat> {
        match s {
            "csv" => Some(LiftFormat::Csv),
            "openwam" => Some(LiftFormat::OpenWam),
            "gt" => Some(LiftFormat::Gt),
            "family" => Some(LiftFormat::Family),
            _ => None,
        }
    }

    /// The name as the command line and the side file write it.
    pub fn name(self) -> &'static str {
        match self {
            LiftFormat::Csv => "csv",
            LiftFormat::OpenWam => "openwam",
            LiftFormat::Gt => "gt",
            LiftFormat::Family => "family",
        }
    }
}

fn angle_key(swept: Swept) -> &'static str {
    match swept {
        Swept::Phase => "phase",
        Swept::Control => "control",
    }
}

/// The file of one table: `lift_<phase|control>_<φ>.<csv|txt|dat>` (one decimal).
pub fn table_file_name(format: LiftFormat, swept: Swept, deg: f64) -> String {
    let ext = match format {
        LiftFormat::Csv | LiftFormat::Family => "csv",
        LiftFormat::OpenWam => "txt",
        LiftFormat::Gt => "dat",
    };
    format!("lift_{}_{deg:.1}.{ext}", angle_key(swept))
}

/// The files of `tables` in `format`, each as (file name, contents), and the side file last.
pub fn lift_table_files(
    tables: &[LiftTable],
    format: LiftFormat,
    swept: Swept,
) -> Vec<(String, String)> {
    let mut out = Vec::new();
    match format {
        LiftFormat::Csv => {
            for t in tables {
                let mut tab = Table::new(&["crank_angle_deg", "lift_mm"]);
                for (a, v) in t.crank_deg.iter().zip(&t.lift) {
                    tab.push(vec![*a, *v]);
                }
                out.push((table_file_name(format, swept, t.phase_deg), tab.to_csv()));
            }
        }
        LiftFormat::OpenWam => {
            for t in tables {
                out.push((table_file_name(format, swept, t.phase_deg), openwam(t)));
            }
        }
        LiftFormat::Gt => {
            for t in tables {
                let mut s = String::new();
                for (a, v) in t.crank_deg.iter().zip(&t.lift) {
                    s += &format!("{a:.ANGLE_DECIMALS$}\t{v:.LIFT_DECIMALS$}\n");
                }
                out.push((table_file_name(format, swept, t.phase_deg), s));
            }
        }
        LiftFormat::Family => {
            if let Some(first) = tables.first() {
                let names: Vec<String> = tables
                    .iter()
                    .map(|t| format!("lift_{}_{:.1}_mm", angle_key(swept), t.phase_deg))
                    .collect();
                let mut header = vec!["crank_angle_deg"];
                header.extend(names.iter().map(String::as_str));
                let mut tab = Table::new(&header);
                for (i, a) in first.crank_deg.iter().enumerate() {
                    let mut row = vec![*a];
                    row.extend(tables.iter().map(|t| t.lift[i]));
                    tab.push(row);
                }
                out.push((
                    format!("lift_family_{}.csv", angle_key(swept)),
                    tab.to_csv(),
                ));
            }
        }
    }
    let files: Vec<String> = out.iter().map(|f| f.0.clone()).collect();
    out.push((
        "lift_tables.json".into(),
        side_file(tables, format, swept, &files),
    ));
    out
}

/// The event's span in whole steps: from the last zero sample before the lift rises to the
/// first zero sample after it falls, taken around the largest sample and wrapped over the
/// cycle; the whole cycle when the lift never returns to zero.
fn event_span(t: &LiftTable) -> (usize, usize) {
    let n = t.lift.len();
    let peak = (0..n)
        .max_by(|&a, &b| t.lift[a].total_cmp(&t.lift[b]))
        .unwrap_or(0);
    let mut lo = 0;
    while lo < n && t.lift[(peak + n - lo) % n] > 0.0 {
        lo += 1;
    }
    if lo >= n {
        return (0, n);
    }
    let mut hi = 0;
    while t.lift[(peak + hi) % n] > 0.0 {
        hi += 1;
    }
    ((peak + n - lo) % n, lo + hi + 1)
}

/// The OpenWAM lift block: `points angle_step opening_angle` on the first line (crank
/// degrees), then the lifts (mm) from the opening angle at equal steps, one per line.
fn openwam(t: &LiftTable) -> String {
    let (start, count) = event_span(t);
    let n = t.lift.len();
    let step = t.step_deg();
    let opening = t.crank_deg[start];
    let mut s = format!("{count} {step:.ANGLE_DECIMALS$} {opening:.ANGLE_DECIMALS$}\n");
    for k in 0..count {
        s += &format!("{:.LIFT_DECIMALS$}\n", t.lift[(start + k) % n]);
    }
    s
}

fn side_file(tables: &[LiftTable], format: LiftFormat, swept: Swept, files: &[String]) -> String {
    let origin = |o: CrankOrigin| {
        match o {
        CrankOrigin::CamZero => "cam zero (the zero of the cam's lift-curve input): crank angle = 2 × cam angle, in [0, 720)",
        CrankOrigin::GasExchangeTdc => "gas-exchange TDC: crank angle = 2 × (cam angle − TDC cam angle), in [-360, 360)",
    }
    };
    let list: Vec<_> = tables
        .iter()
        .map(|t| {
            let timings: Vec<_> = t
                .timings
                .iter()
                .map(|x| {
                    json!({
                        "threshold_mm": x.threshold,
                        "opening_deg": x.opening_deg,
                        "closing_deg": x.closing_deg,
                        "duration_degca": x.duration_degca,
                    })
                })
                .collect();
            let key = format!("{}_deg", angle_key(swept));
            json!({
                key: t.phase_deg,
                "crank_step_deg": t.step_deg(),
                "max_lift_mm": t.max_lift,
                "max_lift_at_deg": t.max_lift_at_deg,
                "timings": timings,
            })
        })
        .collect();
    let origin_text = tables.first().map_or("", |t| origin(t.origin));
    to_json(&json!({
        "format": format.name(),
        "files": files,
        "angle": "crank degrees, increasing with rotation (the cam turns once per 720)",
        "origin": origin_text,
        "lift_unit": "mm",
        "tables": list,
    }))
    .unwrap_or_default()
}
