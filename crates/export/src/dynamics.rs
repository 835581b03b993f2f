//! Valve-train dynamics (docs/dynamics.md) as text, CSV and JSON: the summary `hvvt dynamics`
//! prints per phase and speed, the per-run table and the JSON document.

use hvvt_kinematics::dynamics::{DynamicsFamily, DynamicsRun};
use hvvt_kinematics::Swept;
use serde_json::{json, Value};

use crate::table::Table;

/// `dynamics_phase_65.0_rpm_2500.csv` (`dynamics_control_…` for a static eccentric).
pub fn run_file_name(swept: Swept, deg: f64, rpm: f64) -> String {
    format!("dynamics_{}_{deg:.1}_rpm_{rpm}.csv", swept.name())
}

/// One periodic revolution as a table: cam angle (0..360), kinematic and dynamic lift, valve
/// velocity, train (pad), seat and spring force, surge deviation, and the cam, eccentric and
/// rocker-roller forces with the dynamic pad force.
pub fn run_table(run: &DynamicsRun) -> Table {
    let mut t = Table::new(&[
        "cam_angle_deg",
        "kinematic_lift_mm",
        "lift_mm",
        "velocity_m_s",
        "pad_n",
        "seat_n",
        "spring_n",
        "surge_mm",
        "cam_n",
        "eccentric_n",
        "rocker_n",
    ]);
    for i in 0..run.cam_angle.len() {
        let c = run.contact_forces.as_ref().map_or([f64::NAN; 3], |c| c[i]);
        t.push(vec![
            run.cam_angle[i].to_degrees().rem_euclid(360.0),
            run.kinematic_lift[i],
            run.lift[i],
            run.velocity[i],
            run.train_force[i],
            run.seat_force[i],
            run.spring_force[i],
            run.surge[i],
            c[0],
            c[1],
            c[2],
        ]);
    }
    t
}

fn opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.digits$}"),
        _ => "-".into(),
    }
}

fn separated_deg(run: &DynamicsRun) -> f64 {
    let h = run
        .cam_angle
        .get(1)
        .map_or(0.0, |a| a - run.cam_angle[0])
        .to_degrees();
    run.summary
        .separations
        .iter()
        .map(|s| (s.end_deg - s.start_deg).rem_euclid(360.0) + h)
        .fold(0.0, |a, b| a + b)
}

/// The train stiffness line(s): one number when given, else the derivation at each phase.
fn stiffness_lines(fam: &DynamicsFamily, swept: Swept) -> String {
    let mut out = String::new();
    let name = swept.name();
    for ((p, k), parts) in fam
        .phases_deg
        .iter()
        .zip(&fam.train_stiffness)
        .zip(&fam.stiffness_parts)
    {
        match parts {
            Some(q) => out += &format!(
                "train stiffness {k:.0} N/mm at the valve, {name} {p:.2}° (derived at cam {:.1}°: contacts cam {:.0}, eccentric {:.0}, rocker {:.0}, pad {:.0} N/mm; rocker {:.0}, lever {:.0} N/mm)\n",
                q.at_deg, q.contacts[0], q.contacts[1], q.contacts[2], q.contacts[3], q.rocker, q.lever
            ),
            None => {
                out += &format!("train stiffness {k:.0} N/mm at the valve (given)\n");
                break;
            }
        }
    }
    out
}

/// The summary `hvvt dynamics` prints: the model's stiffness (at each phase when derived) and
/// surge frequency, then one row per phase and speed.
pub fn summary_text(fam: &DynamicsFamily, swept: Swept, surge_hz: Option<f64>) -> String {
    let mut out = stiffness_lines(fam, swept);
    match surge_hz {
        Some(f) => out += &format!("first spring surge mode {f:.1} Hz (fixed-fixed)\n"),
        None => out += "massless valve spring (no surge modes)\n",
    }
    let ang = match swept {
        Swept::Phase => "phase°",
        Swept::Control => "control°",
    };
    out += &format!(
        "{ang:>9} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7} {:>8} {:>8} {:>8} {:>9}\n",
        "cam rpm",
        "max mm",
        "loss mm",
        "open Δ°",
        "close Δ°",
        "sep °",
        "seat m/s",
        "bounces",
        "bounce",
        "surge mm",
        "error mm",
        "periodic"
    );
    for (p, runs) in fam.phases_deg.iter().zip(&fam.runs) {
        for r in runs {
            let s = &r.summary;
            out += &format!(
                "{p:>9.2} {:>7.0} {:>8.4} {:>8.4} {:>8} {:>8} {:>8.1} {:>8} {:>7} {:>8.4} {:>8.4} {:>8.1e} {:>9}\n",
                r.rpm,
                s.max_lift.value,
                s.lift_loss,
                opt(s.opening_shift_deg, 3),
                opt(s.closing_shift_deg, 3),
                separated_deg(r),
                opt(s.seating_velocity.map(|e| e.value), 3),
                s.bounces,
                s.bounce_height,
                s.surge_amplitude,
                r.error_estimate,
                if r.periodic { "yes" } else { "no" },
            );
        }
    }
    out
}

fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// The dynamics as JSON: `{"sweep", "surge_hz", "runs": [{"angle_deg", "train_stiffness_n_mm"
/// (at that phase), "rpm", "max_lift_mm", "max_kinematic_lift_mm", "lift_loss_mm", "opening_shift_deg",
/// "closing_shift_deg", "event_separation_deg", "separations": [{"start_deg", "end_deg"}], "seating_velocity_m_s",
/// "seating_at_deg", "bounces", "bounce_height_mm", "surge_amplitude_mm", "min_contact_n":
/// {cam, eccentric, rocker}, "error_estimate_mm", "periodic_residual", "periodic",
/// "revolutions", "substeps"}]}`; `null` where absent.
pub fn summary_json(fam: &DynamicsFamily, swept: Swept, surge_hz: Option<f64>) -> String {
    let mut runs = Vec::new();
    for ((p, rs), k) in fam
        .phases_deg
        .iter()
        .zip(&fam.runs)
        .zip(&fam.train_stiffness)
    {
        for r in rs {
            let s = &r.summary;
            runs.push(json!({
                "angle_deg": p,
                "train_stiffness_n_mm": num(*k),
                "rpm": r.rpm,
                "max_lift_mm": num(s.max_lift.value),
                "max_kinematic_lift_mm": num(s.max_kinematic_lift),
                "lift_loss_mm": num(s.lift_loss),
                "opening_shift_deg": s.opening_shift_deg.map(num),
                "closing_shift_deg": s.closing_shift_deg.map(num),
                "event_separation_deg": num(s.event_separation_deg),
                "separations": s.separations.iter().map(|i| json!({"start_deg": num(i.start_deg), "end_deg": num(i.end_deg)})).collect::<Vec<_>>(),
                "seating_velocity_m_s": s.seating_velocity.map(|e| num(e.value)),
                "seating_at_deg": s.seating_velocity.map(|e| num(e.at_deg)),
                "bounces": s.bounces,
                "bounce_height_mm": num(s.bounce_height),
                "surge_amplitude_mm": num(s.surge_amplitude),
                "min_contact_n": s.min_contact.map(|c| json!({
                    "cam": num(c[0].value),
                    "eccentric": num(c[1].value),
                    "rocker": num(c[2].value),
                })),
                "error_estimate_mm": num(r.error_estimate),
                "periodic_residual": num(r.periodic_residual),
                "periodic": r.periodic,
                "revolutions": r.revolutions,
                "substeps": r.substeps,
            }));
        }
    }
    let doc = json!({
        "sweep": swept.name(),
        "surge_hz": surge_hz.map(num),
        "runs": runs,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}
