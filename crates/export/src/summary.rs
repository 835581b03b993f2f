//! Runs and their summaries as files and text: the per-phase lift CSV, the summary table and
//! its JSON.

use crate::table::{to_json, Table};
use hvvt_kinematics::{Run, Summary, Swept};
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
/// jerk (per cam radian).
pub fn run_table(r: &Run) -> Table {
    let mut t = Table::new(&[
        "cam_angle_deg",
        "crank_angle_deg",
        "lift_mm",
        "velocity_mm_per_rad",
        "acceleration_mm_per_rad2",
        "jerk_mm_per_rad3",
    ]);
    for i in 0..r.lift.len() {
        t.push(vec![
            r.cam_angle[i].to_degrees(),
            r.crank_angle_deg(i),
            r.lift[i],
            r.velocity[i],
            r.acceleration[i],
            r.jerk[i],
        ]);
    }
    t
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
            "note: the working curve has a {:.3}° corner at the transition point (linear transfer law; set working_curve.transfer = \"ramp\" to blend it)",
            design.working.corner.to_degrees()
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
