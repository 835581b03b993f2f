//! The limit check as text and JSON: the aligned table `hvvt check` prints, its cells for the
//! report, and the JSON document.

use crate::summary::{events_json, events_table};
use crate::table::to_json;
use hvvt_kinematics::{Bound, EngineTiming, Evaluation, LimitRow, Swept};
use serde_json::json;

fn num(x: Option<f64>) -> String {
    match x {
        Some(v) if v.abs() >= 1e4 => format!("{v:.4e}"),
        Some(v) => format!("{v:.4}"),
        None => "-".into(),
    }
}

/// The check as text cells: limit, value, limit, margin, unit, where, status.
pub fn table_cells(rows: &[LimitRow]) -> (Vec<String>, Vec<Vec<String>>) {
    let header = [
        "limit", "value", "bound", "margin", "unit", "where", "status",
    ]
    .map(String::from)
    .to_vec();
    let cells = rows
        .iter()
        .map(|r| {
            let op = match r.bound {
                Bound::Max => "≤",
                Bound::Min => "≥",
            };
            vec![
                r.name.clone(),
                num(r.value),
                format!("{op} {}", num(Some(r.limit))),
                num(r.margin()),
                r.unit.to_string(),
                r.at.clone(),
                if r.pass() { "ok" } else { "FAIL" }.to_string(),
            ]
        })
        .collect();
    (header, cells)
}

/// The check as an aligned text table.
pub fn text_table(rows: &[LimitRow]) -> String {
    let (header, cells) = table_cells(rows);
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in &cells {
        for (w, c) in width.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |row: &[String]| -> String {
        let mut s = String::new();
        for (k, (c, w)) in row.iter().zip(&width).enumerate() {
            let pad = w - c.chars().count();
            // Numbers right-aligned, text left-aligned.
            if (1..=3).contains(&k) {
                s += &" ".repeat(pad);
                s += c;
            } else {
                s += c;
                s += &" ".repeat(pad);
            }
            s += "  ";
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(&header);
    for row in &cells {
        out += &line(row);
    }
    out
}

fn json_value(x: Option<f64>) -> serde_json::Value {
    match x {
        Some(v) if v.is_finite() => json!(v),
        Some(v) => json!(v.to_string()),
        None => serde_json::Value::Null,
    }
}

/// The check as JSON: `{design, pass, phases_deg, limits: [{name, description, value, limit,
/// bound, margin, unit, where, pass}], events: [{phase_deg, events: [...]}]}` (the events of
/// every run, docs/events.md).
pub fn json_report(design_id: &str, ev: &Evaluation, timing: Option<&EngineTiming>) -> String {
    let limits: Vec<_> = ev
        .rows
        .iter()
        .map(|r| {
            json!({
                "name": r.name,
                "description": r.description,
                "value": json_value(r.value),
                "limit": r.limit,
                "bound": match r.bound { Bound::Max => "max", Bound::Min => "min" },
                "margin": json_value(r.margin()),
                "unit": r.unit,
                "where": r.at,
                "pass": r.pass(),
            })
        })
        .collect();
    let v = json!({
        "design": design_id,
        "pass": ev.pass(),
        "phases_deg": ev.phases_deg,
        "cam_angle_step_deg": ev.options.step.to_degrees(),
        "limits": limits,
        "events": ev.runs.iter().map(|r| json!({
            "phase_deg": r.summary.phase_deg,
            "events": events_json(r, timing),
        })).collect::<Vec<_>>(),
    });
    to_json(&v).unwrap_or_default()
}

/// The check as `hvvt check` prints it: a header naming the range and step, the table, a
/// closing line saying whether every limit holds, then the events of every run
/// ([`events_table`]).
pub fn check_text(design_id: &str, ev: &Evaluation, timing: Option<&EngineTiming>) -> String {
    let phases = &ev.phases_deg;
    let (over, unit) = match ev.swept() {
        Swept::Control => ("control angle", "control angles"),
        Swept::Phase => ("phase", "phases"),
    };
    let deg = |x: f64| format!("{x:.1}°");
    let mut out = format!(
        "{design_id}: limits over {over} {}..{} ({} {unit}), cam-angle step {}°\n",
        deg(phases.first().copied().unwrap_or(0.0)),
        deg(phases.last().copied().unwrap_or(0.0)),
        phases.len(),
        ev.options.step.to_degrees()
    );
    out += &text_table(&ev.rows);
    let failed: Vec<&str> = ev.failed().iter().map(|r| r.name.as_str()).collect();
    if failed.is_empty() {
        out += &format!("all {} limits hold\n", ev.rows.len());
    } else {
        out += &format!(
            "{} of {} limits exceeded: {}\n",
            failed.len(),
            ev.rows.len(),
            failed.join(", ")
        );
    }
    out += "\n";
    out += &events_table(&ev.runs, ev.options.threshold, ev.swept(), timing);
    out
}
