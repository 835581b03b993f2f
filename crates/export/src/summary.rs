//! Runs and their summaries as files and text: the per-phase lift CSV, the summary table and
//! its JSON.

use crate::table::{to_json, Table};
use hvvt_kinematics::{from_main, EngineTiming, Event, Run, Stroke, Summary, Swept};
use hvvt_synthesis::Design;
use serde_json::json;

/// The CSV file name of a run: `lift_phase_<φ>.csv`, for a static eccentric
/// `lift_control_<angle>.csv` (one decimal).
pub fn run_file_name(swept: Swept, deg: f64) -> String {
    match swept {
        Swept::Phase => format!("lift_phase_{deg:.1}.csv"),
        Swept::Control => format!("lift_control_{deg:.1}.csv"),
    }
}

/// A run as a table: cam angle and crank angle (degrees), lift (mm), velocity, acceleration and
/// jerk (per cam radian); with engine timing a last column `crank_atdc_deg`, the crank angle
/// from gas-exchange TDC ([`EngineTiming::crank_deg`]).
pub fn run_table(r: &Run, timing: Option<&EngineTiming>) -> Table {
    let mut head = vec![
        "cam_angle_deg",
        "crank_angle_deg",
        "lift_mm",
        "velocity_mm_per_rad",
        "acceleration_mm_per_rad2",
        "jerk_mm_per_rad3",
    ];
    if timing.is_some() {
        head.push("crank_atdc_deg");
    }
    let mut t = Table::new(&head);
    for i in 0..r.lift.len() {
        let cam = r.cam_angle[i].to_degrees();
        let mut row = vec![
            cam,
            r.crank_angle_deg(i),
            r.lift[i],
            r.velocity[i],
            r.acceleration[i],
            r.jerk[i],
        ];
        if let Some(t) = timing {
            row.push(t.crank_deg(cam));
        }
        t.push(row);
    }
    t
}

/// The name of a stroke in tables and JSON.
pub fn stroke_name(s: Stroke) -> &'static str {
    match s {
        Stroke::Power => "power",
        Stroke::Exhaust => "exhaust",
        Stroke::Intake => "intake",
        Stroke::Compression => "compression",
    }
}

/// Where an event sits in the cycle: the stroke that holds it whole, else `opening→closing`
/// strokes.
pub fn event_strokes(t: &EngineTiming, e: &Event) -> String {
    if !e.closes {
        return "all".into();
    }
    for s in [
        Stroke::Power,
        Stroke::Exhaust,
        Stroke::Intake,
        Stroke::Compression,
    ] {
        if t.event_within(e, s) {
            return stroke_name(s).into();
        }
    }
    format!(
        "{}→{}",
        stroke_name(t.stroke(e.opening_deg)),
        stroke_name(t.stroke(e.closing_deg))
    )
}

/// One event as JSON (schema: docs/events.md). `number` counts from 1, the main event;
/// `lift` is the run's lift (for the crossings at the engine's timing lift; an empty slice
/// when the run is not at hand: the crank angles are then at the threshold).
pub fn event_json(
    number: usize,
    e: &Event,
    timing: Option<&EngineTiming>,
    lift: &[f64],
) -> serde_json::Value {
    let mut v = json!({
        "event": number,
        "main": number == 1,
        "closes": e.closes,
        "max_lift_mm": e.max_lift,
        "max_lift_at_cam_deg": e.max_lift_at_deg,
        "opening_cam_deg": e.opening_deg,
        "closing_cam_deg": e.closing_deg,
        "duration_degca": e.duration_degca,
        "acc_max_mm_per_rad2": e.acc_max,
        "acc_min_mm_per_rad2": e.acc_min,
        "jerk_max_mm_per_rad3": e.jerk_max,
        "lifted_cam_deg": [e.lifted_deg.0, e.lifted_deg.1],
        "seat_acc_open_mm_per_rad2": e.seat_acc_open,
        "seat_acc_close_mm_per_rad2": e.seat_acc_close,
    });
    if let Some(t) = timing {
        let crank = if lift.is_empty() {
            Some(t.event_crank_deg(e))
        } else {
            t.timing_crank_deg(lift, e)
        };
        v["timing_lift_mm"] = json!(t.timing_lift);
        v["opening_crank_atdc_deg"] = json!(crank.map(|c| c.0));
        v["closing_crank_atdc_deg"] = json!(crank.map(|c| c.1));
        v["max_lift_crank_atdc_deg"] = json!(t.crank_deg(e.max_lift_at_deg));
        v["strokes"] = json!(event_strokes(t, e));
        v["in_intake_stroke"] = json!(t.in_intake_stroke(e));
    }
    v
}

/// A run's events as a JSON array, the main event first ([`from_main`]).
pub fn events_json(r: &Run, timing: Option<&EngineTiming>) -> serde_json::Value {
    json!(from_main(&r.events)
        .iter()
        .enumerate()
        .map(|(k, e)| event_json(k + 1, e, timing, &r.lift))
        .collect::<Vec<_>>())
}

/// Events already in [`from_main`] order as a JSON array, numbered from 1 (no engine timing).
pub fn ordered_events_json(events: &[Event]) -> serde_json::Value {
    json!(events
        .iter()
        .enumerate()
        .map(|(k, e)| event_json(k + 1, e, None, &[]))
        .collect::<Vec<_>>())
}

/// The events of every run as a text table: one row per event, the main event (1) first, then
/// the others in cam-angle order; angles in cam degrees, durations in degCA, never across a
/// closed interval. With engine timing, opening and closing in degCA from gas-exchange TDC and
/// the strokes the event lies in.
pub fn events_table(
    runs: &[Run],
    threshold: f64,
    swept: Swept,
    timing: Option<&EngineTiming>,
) -> String {
    let mut out = format!(
        "events above {threshold} mm (1 = main event; cam angles in degrees; a closing below the opening wraps through 0°)\n"
    );
    out += &format!(
        "{:>9} {:>5} {:>12} {:>8} {:>10} {:>11} {:>10} {:>14} {:>14} {:>14}",
        match swept {
            Swept::Phase => "phase°",
            Swept::Control => "control°",
        },
        "event",
        "max lift mm",
        "at cam°",
        "opens cam°",
        "closes cam°",
        "dur degCA",
        "a_max mm/rad²",
        "a_min mm/rad²",
        "|j| mm/rad³"
    );
    if let Some(t) = timing {
        out += &format!(" {:>11} {:>12}  {}", "opens ATDC", "closes ATDC", "stroke");
        if let Some(at) = t.timing_lift {
            out += &format!(" (ATDC columns at {at} mm lift)");
        }
    }
    out += "\n";
    for r in runs {
        let events = from_main(&r.events);
        if events.is_empty() {
            out += &format!("{:>9.2} {:>5}\n", r.summary.phase_deg, "none");
        }
        for (k, e) in events.iter().enumerate() {
            out += &format!(
                "{:>9.2} {:>5} {:>12.6} {:>8.2} {:>10.3} {:>11.3} {:>10.3} {:>14.3} {:>14.3} {:>14.4e}",
                r.summary.phase_deg,
                k + 1,
                e.max_lift,
                e.max_lift_at_deg,
                e.opening_deg,
                e.closing_deg,
                e.duration_degca,
                e.acc_max,
                e.acc_min,
                e.jerk_max
            );
            if let Some(t) = timing {
                match t.timing_crank_deg(&r.lift, e) {
                    Some((open, close)) => out += &format!(" {open:>11.2} {close:>12.2}"),
                    None => out += &format!(" {:>11} {:>12}", "-", "-"),
                }
                out += &format!("  {}", event_strokes(t, e));
            }
            out += "\n";
        }
    }
    out
}

/// The runs as JSON: the summary of each (as [`summary_json`]) with its `events`
/// ([`events_json`]).
pub fn runs_json(runs: &[Run], swept: Swept, timing: Option<&EngineTiming>) -> String {
    let (key, angle) = match swept {
        Swept::Phase => ("phases", "phase_deg"),
        Swept::Control => ("control_angles", "control_deg"),
    };
    let phases: Vec<_> = runs
        .iter()
        .map(|r| {
            let x = &r.summary;
            json!({
                angle: x.phase_deg,
                "max_lift_mm": x.max_lift,
                "duration_degca": x.duration_degca,
                "acc_max_mm_per_rad2": x.acc_max,
                "acc_min_mm_per_rad2": x.acc_min,
                "unwanted_lift_mm": x.unwanted_lift,
                "events": events_json(r, timing),
            })
        })
        .collect();
    to_json(&json!({ key: phases })).unwrap_or_default()
}

/// The summary as JSON: `{"phases": [{"phase_deg": …, …}]}`, for a static eccentric
/// `{"control_angles": [{"control_deg": …, …}]}`.
pub fn summary_json(s: &[Summary], swept: Swept) -> String {
    let (key, angle) = match swept {
        Swept::Phase => ("phases", "phase_deg"),
        Swept::Control => ("control_angles", "control_deg"),
    };
    let phases: Vec<_> = s
        .iter()
        .map(|x| {
            json!({
                angle: x.phase_deg,
                "max_lift_mm": x.max_lift,
                "duration_degca": x.duration_degca,
                "acc_max_mm_per_rad2": x.acc_max,
                "acc_min_mm_per_rad2": x.acc_min,
                "unwanted_lift_mm": x.unwanted_lift,
            })
        })
        .collect();
    to_json(&json!({ key: phases })).unwrap_or_default()
}

/// The summary table at duration threshold `threshold` (mm); the first column is the phase or,
/// for a static eccentric, the control angle.
pub fn summary_table(s: &[Summary], threshold: f64, swept: Swept) -> String {
    let mut out = format!(
        "{:>9} {:>12} {:>16} {:>14} {:>14} {:>14}\n",
        match swept {
            Swept::Phase => "phase°",
            Swept::Control => "control°",
        },
        "max lift mm",
        format!("dur@{threshold}mm degCA"),
        "a_max mm/rad²",
        "a_min mm/rad²",
        "unwanted mm"
    );
    for x in s {
        let unwanted = x
            .unwanted_lift
            .map_or("-".to_string(), |u| format!("{u:.6}"));
        out += &format!(
            "{:>9.2} {:>12.6} {:>16.3} {:>14.3} {:>14.3} {:>14}\n",
            x.phase_deg, x.max_lift, x.duration_degca, x.acc_max, x.acc_min, unwanted
        );
    }
    out
}

/// What the synthesis of a design derived and found worth a note, one line each (the binary
/// prints them to stderr): every derived or checked value, a static eccentric's circle, a
/// corner left at the working curve's transition, an undercut of a disk.
pub fn synthesis_notes(design: &Design) -> Vec<String> {
    let mut lines = Vec::new();
    for d in &design.derivations {
        match d.given {
            Some(g) => lines.push(format!(
                "{} = {:.6} {u} (given {:.6}, checked within {:e} {u})",
                d.field,
                d.value,
                g,
                d.tolerance,
                u = d.unit
            )),
            None => lines.push(format!("{} = {:.6} {} (derived)", d.field, d.value, d.unit)),
        }
    }
    if let Some(se) = &design.layout.static_eccentric {
        lines.push(format!(
            "static eccentric: circle radius {:.6} mm, eccentricity {:.6} mm, control range {:.3}°..{:.3}° (0° = full lift)",
            se.radius,
            se.eccentricity(),
            se.control.0.to_degrees(),
            se.control.1.to_degrees()
        ));
    }
    if design.working.corner > 1e-9 {
        lines.push(format!(
            "note: the working curve has a {:.3}° corner at the transition point ({} transfer law; set working_curve.transfer = \"ramp\" to blend it)",
            design.working.corner.to_degrees(),
            design.layout.transfer.name()
        ));
    }
    for p in [&design.cam, &design.eccentric] {
        for (a, b) in &p.undercut {
            lines.push(format!(
                "warning: {} undercut from {:.1}° to {:.1}°: pitch radius of curvature below the roller radius {} mm (minimum {:.3} mm)",
                p.which.name(),
                a.to_degrees(),
                b.to_degrees(),
                p.roller_radius,
                p.min_convex_pitch_radius.0
            ));
        }
    }
    lines
}
