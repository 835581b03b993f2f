//! The limit check as text and JSON: the aligned table `hvvt check` prints, its cells for the
//! report, and the JSON document.

use crate::summary::{events_json, events_table};
use crate::table::{not_a_number, to_json};
use hvvt_kinematics::{Bound, EngineTiming, Evaluation, LimitRow, Swept};
use serde_json::json;

/// A cell: `-` for nothing to check, and words for a worst value that is not a number (a
/// contact stress at a cusp of an undercut contour is infinite), not `inf`.
fn num(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() && v.abs() >= 1e4 => format!("{v:.4e}"),
        Some(v) if v.is_finite() => format!("{v:.4}"),
        Some(v) => not_a_number(v).into(),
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
        Some(v) => json!(not_a_number(v)),
        None => serde_json::Value::Null,
    }
}

/// The check as JSON: `{design, pass, phases_deg, limits: [{name, description, value, limit,
/// bound, margin, unit, where, pass}], events: [{phase_deg, events: [...]}]}` (the events of
/// every run, docs/events.md). `value` and `margin` are numbers, `null` where there is nothing
/// to check, or the strings `"unbounded"`/`"-unbounded"`/`"undefined"` where the worst value
/// is not finite (such a row fails).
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

#[cfg(test)]
mod tests {
    use super::*;

    fn row(value: Option<f64>) -> LimitRow {
        // An infinite worst value of a lower bound is minus infinity.
        let bound = if value == Some(f64::NEG_INFINITY) {
            Bound::Min
        } else {
            Bound::Max
        };
        LimitRow {
            name: "stress.cam".into(),
            description: String::new(),
            value,
            limit: 1500.0,
            bound,
            unit: "MPa",
            at: "cam angle 186.0°".into(),
        }
    }

    #[test]
    fn a_value_that_is_not_a_number_reads_as_words_and_fails() {
        for (v, word) in [
            (f64::INFINITY, "unbounded"),
            (f64::NEG_INFINITY, "-unbounded"),
            (f64::NAN, "undefined"),
        ] {
            let (_, cells) = table_cells(&[row(Some(v))]);
            assert_eq!(cells[0][1], word);
            assert_eq!(cells[0][6], "FAIL");
            assert!(
                cells[0]
                    .iter()
                    .all(|c| !c.contains("inf") && !c.contains("NaN")),
                "{:?}",
                cells[0]
            );
            assert_eq!(json_value(Some(v)), json!(word));
        }
        let (_, cells) = table_cells(&[row(Some(1234.5)), row(None)]);
        assert_eq!(
            (cells[0][1].as_str(), cells[1][1].as_str()),
            ("1234.5000", "-")
        );
        assert_eq!(json_value(Some(2.5)), json!(2.5));
    }
}
