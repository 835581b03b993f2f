//! Two families compared (the paper's Figure 13): the printed tables, the JSON document, the
//! CSV table and the two charts.

use crate::plot::{Chart, LimitLine, Series};
use crate::table::{to_json, Table};
use hvvt_kinematics::{Comparison, Swept};
use serde_json::json;

fn fmt_opt(x: Option<f64>, prec: usize) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.prec$}"))
}

/// The printed tables: one per design, then the durations at the partial lift and the ratio.
pub fn table_text(c: &Comparison) -> String {
    let mut out = String::new();
    for (tag, f) in ["A", "B"].iter().zip(&c.families) {
        out += &format!(
            "{tag}: {} — {} ({} sweep)\n",
            f.source,
            f.label(),
            f.swept.name()
        );
        out += &format!(
            "{:>10} {:>12} {:>16} {:>20}\n",
            match f.swept {
                Swept::Phase => "phase°",
                Swept::Control => "control°",
            },
            "max lift mm",
            format!("dur@{}mm degCA", f.threshold),
            "closing acc mm/rad²"
        );
        for p in &f.points {
            out += &format!(
                "{:>10.2} {:>12.6} {:>16.3} {:>20}\n",
                p.angle_deg,
                p.max_lift,
                p.duration_degca,
                fmt_opt(p.closing_acc, 3)
            );
        }
        out += "\n";
    }
    out += &format!(
        "duration at {} mm partial lift: A {} degCA, B {} degCA; B/A = {}\n",
        c.at_lift,
        fmt_opt(c.durations[0], 1),
        fmt_opt(c.durations[1], 1),
        fmt_opt(c.ratio(), 3)
    );
    for (tag, (f, d)) in ["A", "B"].iter().zip(c.families.iter().zip(c.durations)) {
        if d.is_none() {
            let (lo, hi) = f.lift_range();
            out += &format!(
                "note: {tag}'s family does not reach {} mm (its maximum lift runs {lo:.3}..{hi:.3} mm)\n",
                c.at_lift
            );
        }
    }
    if c.families[0].threshold != c.families[1].threshold {
        out += &format!(
            "note: the durations are at different thresholds: A {} mm, B {} mm\n",
            c.families[0].threshold, c.families[1].threshold
        );
    }
    out
}

/// The comparison as JSON: `{"at_lift": {"lift_mm", "duration_degca": [A, B], "ratio_b_over_a"},
/// "designs": [{"label", "path", "id", "sweep", "threshold_mm", "points": [{"angle_deg",
/// "max_lift_mm", "duration_degca", "closing_acc_mm_per_rad2"}]}]}` (null where not reached).
pub fn json_text(c: &Comparison) -> String {
    to_json(&json_value(c)).unwrap_or_default()
}

/// The comparison as a JSON value (the document of [`json_text`]).
pub fn json_value(c: &Comparison) -> serde_json::Value {
    let designs: Vec<_> = ["A", "B"]
        .iter()
        .zip(&c.families)
        .map(|(tag, f)| {
            json!({
                "label": tag,
                "name": f.label(),
                "path": f.source.to_string(),
                "id": f.id,
                "sweep": f.swept.name(),
                "threshold_mm": f.threshold,
                "points": f.points.iter().enumerate().map(|(k, p)| json!({
                    "angle_deg": p.angle_deg,
                    "max_lift_mm": p.max_lift,
                    "duration_degca": p.duration_degca,
                    "closing_acc_mm_per_rad2": p.closing_acc,
                    "events": crate::summary::ordered_events_json(
                        f.events.get(k).map_or(&[][..], |v| v.as_slice()),
                    ),
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "at_lift": {
            "lift_mm": c.at_lift,
            "duration_degca": c.durations,
            "ratio_b_over_a": c.ratio(),
        },
        "designs": designs,
    })
}

/// The two Figure-13 charts.
pub fn charts(c: &Comparison, acc_max: Option<f64>) -> [Chart; 2] {
    let th = c.families[0].threshold;
    let mut a = Chart::new(
        "Maximum lift against opening duration",
        format!("opening duration at {th} mm [degCA]"),
        "maximum valve lift [mm]",
    );
    let mut b = Chart::new(
        "Closing acceleration against maximum lift",
        "maximum valve lift [mm]",
        "closing acceleration [mm/rad²]",
    );
    for f in &c.families {
        a.series.push(Series::line(
            f.label(),
            f.points
                .iter()
                .map(|p| (p.duration_degca, p.max_lift))
                .collect(),
        ));
        b.series.push(Series::line(
            f.label(),
            f.points
                .iter()
                .filter_map(|p| p.closing_acc.map(|acc| (p.max_lift, acc)))
                .collect(),
        ));
    }
    a.limits.push(LimitLine::horizontal(
        format!("compared at {} mm", c.at_lift),
        c.at_lift,
    ));
    if let Some(m) = acc_max {
        b.limits
            .push(LimitLine::horizontal(format!("a_max = {m} mm/rad²"), m));
    }
    [a, b]
}

/// The comparison as a table: design (0 = A, 1 = B), whether it has a static eccentric,
/// angle, maximum lift, duration and closing acceleration (NaN where the valve stays shut).
pub fn csv_table(c: &Comparison) -> Table {
    let mut t = Table::new(&[
        "design",
        "static_eccentric",
        "angle_deg",
        "max_lift_mm",
        "duration_degca",
        "closing_acc_mm_per_rad2",
    ]);
    for (k, f) in c.families.iter().enumerate() {
        for p in &f.points {
            t.push(vec![
                k as f64,
                if f.swept == Swept::Control { 1.0 } else { 0.0 },
                p.angle_deg,
                p.max_lift,
                p.duration_degca,
                p.closing_acc.unwrap_or(f64::NAN),
            ]);
        }
    }
    t
}
