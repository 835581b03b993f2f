//! Phase windows ([`hvvt_kinematics::windows::phase_windows`]) as text and JSON: what
//! `hvvt windows` prints, with the `simulation.phase` lines a profile can take from them.

use crate::table::to_json;
use hvvt_kinematics::{PhaseWindows, WindowOptions};
use serde_json::json;

fn range_line(a: f64, b: f64) -> String {
    format!("[{a:.2}, {b:.2}]")
}

/// The windows as text: the main event's window, each other event's full-to-zero window, the
/// phases with unwanted lift, and the phase ranges to paste into `[simulation]`.
pub fn windows_text(design_id: &str, w: &PhaseWindows, o: &WindowOptions) -> String {
    let m = &w.main;
    let mut out = format!(
        "{design_id}: phase windows over {:.2}°..{:.2}° (coarse step {}°, edges within {}°; reference phase {:.2}°)\n",
        o.range_deg.0, o.range_deg.1, o.coarse_step_deg, o.tolerance_deg, o.reference_deg
    );
    out += &format!(
        "main event: {:.6} mm at cam {:.2}°, lifted over cam {:.2}°..{:.2}°; unchanged within {} mm over phase {:.2}°..{:.2}° (largest deviation at the sweep's phases inside: {:.3e} mm)\n",
        m.reference.max_lift,
        m.reference.max_lift_at_deg,
        m.reference.lifted_deg.0,
        m.reference.lifted_deg.1,
        o.main_tolerance_mm,
        m.from_deg,
        m.to_deg,
        m.max_deviation_mm
    );
    if w.others.is_empty() {
        out += "other events: none that runs from full lift to zero over the range\n";
    }
    for e in &w.others {
        out += &format!(
            "event at cam {:.2}°..{:.2}°: full {:.6} mm (within {} mm) up to phase {:.2}°, zero from phase {:.2}°: {:.2}° from full to zero\n",
            e.region_deg.0,
            e.region_deg.1,
            e.full_lift_mm,
            o.lift_tolerance_mm,
            e.full_deg,
            e.zero_deg,
            e.width_deg
        );
    }
    if o.run.event.is_none() {
        out += "unwanted lift: not checked (no intended event)\n";
    } else if w.unwanted_deg.is_empty() {
        out += &format!("unwanted lift above {} mm: none\n", o.unwanted_limit_mm);
    } else {
        let list: Vec<String> = w
            .unwanted_deg
            .iter()
            .map(|&(a, b)| format!("{a:.2}°..{b:.2}°"))
            .collect();
        out += &format!(
            "unwanted lift above {} mm at phases {}\n",
            o.unwanted_limit_mm,
            list.join(", ")
        );
    }
    out += &format!(
        "phase = {}   # [simulation]: the main event unchanged\n",
        range_line(m.from_deg, m.to_deg)
    );
    for e in &w.others {
        let (a, b) = (e.full_deg.min(e.zero_deg), e.full_deg.max(e.zero_deg));
        let (a, b) = (a.max(m.from_deg), b.min(m.to_deg));
        if a <= b {
            out += &format!(
                "phase = {}   # [simulation]: the event at cam {:.1}° from full to zero, main event unchanged\n",
                range_line(a, b),
                e.region_deg.0
            );
        }
    }
    out
}

/// The windows as JSON (schema in docs/windows.md).
pub fn windows_json(design_id: &str, w: &PhaseWindows, o: &WindowOptions) -> String {
    let m = &w.main;
    let v = json!({
        "design": design_id,
        "range_deg": [o.range_deg.0, o.range_deg.1],
        "coarse_step_deg": o.coarse_step_deg,
        "edge_tolerance_deg": o.tolerance_deg,
        "reference_phase_deg": o.reference_deg,
        "main": {
            "max_lift_mm": m.reference.max_lift,
            "max_lift_at_cam_deg": m.reference.max_lift_at_deg,
            "lifted_cam_deg": [m.reference.lifted_deg.0, m.reference.lifted_deg.1],
            "tolerance_mm": o.main_tolerance_mm,
            "from_deg": m.from_deg,
            "to_deg": m.to_deg,
            "max_deviation_mm": m.max_deviation_mm,
        },
        "others": w.others.iter().map(|e| json!({
            "region_cam_deg": [e.region_deg.0, e.region_deg.1],
            "full_lift_mm": e.full_lift_mm,
            "lift_tolerance_mm": o.lift_tolerance_mm,
            "full_deg": e.full_deg,
            "zero_deg": e.zero_deg,
            "width_deg": e.width_deg,
        })).collect::<Vec<_>>(),
        "unwanted": if o.run.event.is_some() {
            json!({
                "limit_mm": o.unwanted_limit_mm,
                "phases_deg": w.unwanted_deg.iter().map(|&(a, b)| json!([a, b])).collect::<Vec<_>>(),
            })
        } else {
            serde_json::Value::Null
        },
        "sweep": w.sweep.iter().map(|(p, dev, others, unwanted)| json!({
            "phase_deg": p,
            "main_deviation_mm": dev,
            "other_lifts_mm": others,
            "unwanted_lift_mm": unwanted,
        })).collect::<Vec<_>>(),
    });
    to_json(&v).unwrap_or_default()
}
