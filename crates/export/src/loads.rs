//! Loads (docs/loads.md) as text, CSV and JSON: the summary `hvvt loads` prints per phase and
//! speed, the per-run table (cam angle; every force, stress and torque), the JSON document,
//! and the drive-torque comparison of `hvvt compare`.

use crate::table::{to_json, Table};
use hvvt_kinematics::loads::{
    Contact, Extreme, LoadsFamily, LoadsRun, LoadsSummary, LoadsSweep, TorqueComparison,
    TorquePoint,
};
use hvvt_kinematics::Swept;
use serde_json::{json, Value};

/// `loads_phase_65.0_rpm_3000.csv` (`loads_control_…` for a static eccentric).
pub fn run_file_name(swept: Swept, deg: f64, rpm: f64) -> String {
    format!("loads_{}_{deg:.1}_rpm_{rpm}.csv", swept.name())
}

/// One run at one speed as a table: cam and crank angle, lift, every contact force, the valve
/// spring and lever springs, the Hertz stresses, the shaft torques, friction and total.
pub fn run_table(run: &LoadsRun, sweep: &LoadsSweep) -> Table {
    let mut header: Vec<String> = [
        "cam_angle_deg",
        "crank_angle_deg",
        "lift_mm",
        "pad_n",
        "valve_spring_n",
        "cam_n",
        "eccentric_n",
        "rocker_n",
        "guide_n",
    ]
    .map(String::from)
    .to_vec();
    for k in 0..run.lever_spring_count {
        header.push(format!("lever_spring_{k}"));
    }
    header.extend(
        [
            "stress_cam_mpa",
            "stress_eccentric_mpa",
            "stress_rocker_mpa",
            "stress_pad_mpa",
            "cam_torque_nm",
            "eccentric_torque_nm",
            "friction_torque_nm",
            "total_torque_nm",
        ]
        .map(String::from),
    );
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = Table::new(&names);
    for i in 0..run.cam_angle.len() {
        let th = run.cam_angle[i].to_degrees();
        let f = &sweep.forces[i];
        let s = &sweep.stress[i];
        let mut row = vec![
            th,
            2.0 * th,
            run.lift[i],
            f.pad,
            f.valve_spring,
            f.cam,
            f.eccentric,
            f.rocker,
            f.guide,
        ];
        row.extend((0..run.lever_spring_count).map(|k| run.lever_spring(i, k)));
        row.extend([
            s.cam,
            s.eccentric,
            s.rocker,
            s.pad,
            f.cam_torque,
            f.eccentric_torque,
            sweep.friction_torque[i],
            sweep.total_torque[i],
        ]);
        t.push(row);
    }
    t
}

fn at(e: Extreme) -> String {
    if e.at_deg.is_finite() {
        format!("{:.1}", e.at_deg)
    } else {
        "-".into()
    }
}

/// The smallest one-sided contact force of a summary: (contact, value, where).
fn smallest(s: &LoadsSummary) -> (Contact, Extreme) {
    let f = &s.min_force;
    let mut best = (Contact::Pad, f.pad);
    for (c, e) in [
        (Contact::Cam, f.cam),
        (Contact::Eccentric, f.eccentric),
        (Contact::Rocker, f.rocker),
    ] {
        if e.value < best.1.value {
            best = (c, e);
        }
    }
    best
}

fn rpm_text(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.0}")
    } else {
        "∞".into()
    }
}

/// The summary `hvvt loads` prints: one row per phase and speed — smallest contact force and
/// where, largest stress per contact and where, mean and peak torque per shaft and in total,
/// the run's limit speed — then the design's limit speed.
pub fn summary_text(fam: &LoadsFamily, swept: Swept) -> String {
    let ang = match swept {
        Swept::Phase => "phase°",
        Swept::Control => "control°",
    };
    let ecc = if fam.eccentric_rotates {
        "T_ecc"
    } else {
        "T_hold"
    };
    let mut out = format!(
        "{ang:>9} {:>7} {:>9} {:>9} {:>6} | {:>8} {:>6} {:>8} {:>6} {:>8} {:>6} {:>8} {:>6} | {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} | {:>8} {:>9}\n",
        "cam rpm", "min F N", "contact", "at θ°",
        "p_cam", "at θ°", "p_ecc", "at θ°", "p_rock", "at θ°", "p_pad", "at θ°",
        "T_cam", "peak", ecc, "peak", "T_tot", "peak",
        "limit", "contact",
    );
    out += &format!(
        "{:>9} {:>7} {:>9} {:>9} {:>6} | {:>8} {:>6} {:>8} {:>6} {:>8} {:>6} {:>8} {:>6} | {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} | {:>8} {:>9}\n",
        "", "", "", "", "", "MPa", "", "MPa", "", "MPa", "", "MPa", "",
        "mean N·m", "", "mean", "", "mean", "", "cam rpm", "",
    );
    for (p, row) in fam.phases_deg.iter().zip(&fam.summaries) {
        for (rpm, s) in fam.speeds_rpm.iter().zip(row) {
            let (c, e) = smallest(s);
            let st = &s.max_stress;
            let (lc, _) = s.limit.overall;
            out += &format!(
                "{p:>9.2} {rpm:>7.0} {:>9} {:>9} {:>6} | {:>8} {:>6} {:>8} {:>6} {:>8} {:>6} {:>8} {:>6} | {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} | {:>8} {:>9}\n",
                fixed(e.value, 2), c.name(), at(e),
                fixed(st.cam.value, 1), at(st.cam), fixed(st.eccentric.value, 1), at(st.eccentric),
                fixed(st.rocker.value, 1), at(st.rocker), fixed(st.pad.value, 1), at(st.pad),
                fixed(s.cam_torque.mean, 3), fixed(s.cam_torque.max.value, 3),
                fixed(s.eccentric_torque.mean, 3), fixed(s.eccentric_torque.max.value, 3),
                fixed(s.total_torque.mean, 3), fixed(s.total_torque.max.value, 3),
                rpm_text(s.limit.overall.1.value), lc.name(),
            );
        }
    }
    if let Some(l) = fam.limit() {
        if l.speed.value.is_finite() {
            out += &format!(
                "limit speed {:.1} cam rpm ({:.0} engine rpm): the {} contact force falls to the margin at cam angle {:.1}°, {} {}°\n",
                l.speed.value,
                2.0 * l.speed.value,
                l.contact.name(),
                l.speed.at_deg,
                swept.noun(),
                fam.phases_deg[l.phase_index]
            );
        } else {
            out += "limit speed: none (no contact force falls with speed)\n";
        }
    }
    if let Some(r) = fam.runs.first() {
        if let Some(m) = r.coil_bind_margin {
            out += &format!("valve spring: {m:.3} mm from coil bind at maximum lift\n");
        }
    }
    out
}

/// `x` to `prec` decimals, or in words where it is not finite (`table::not_a_number`).
fn fixed(x: f64, prec: usize) -> String {
    if x.is_finite() {
        format!("{x:.prec$}")
    } else {
        crate::table::not_a_number(x).into()
    }
}

fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn ext(e: Extreme) -> Value {
    json!({ "value": num(e.value), "at_deg": num(e.at_deg) })
}

/// The loads as JSON: `{"sweep", "eccentric_rotates", "limit": {"rpm", "engine_rpm",
/// "contact", "at_deg", "angle_deg"}, "runs": [{"angle_deg", "rpm", "min_force": {pad, cam,
/// eccentric, rocker, guide}, "max_stress": {cam, eccentric, rocker, pad}, "torque": {cam,
/// eccentric, total: {"mean", "max", "min"}}, "separation", "limit_speed": {pad, cam,
/// eccentric, rocker, overall}, "coil_bind_margin_mm"}]}`; each extreme `{"value", "at_deg"}`,
/// `null` where infinite or absent.
pub fn summary_json(fam: &LoadsFamily, swept: Swept) -> String {
    let torque = |t: &hvvt_kinematics::loads::TorqueStats| json!({ "mean": num(t.mean), "max": ext(t.max), "min": ext(t.min) });
    let mut runs = Vec::new();
    for (p, row) in fam.phases_deg.iter().zip(&fam.summaries) {
        for (rpm, s) in fam.speeds_rpm.iter().zip(row) {
            let f = &s.min_force;
            let st = &s.max_stress;
            let l = &s.limit;
            runs.push(json!({
                "angle_deg": p,
                "rpm": rpm,
                "min_force": {
                    "pad": ext(f.pad), "cam": ext(f.cam), "eccentric": ext(f.eccentric),
                    "rocker": ext(f.rocker), "guide": ext(f.guide),
                },
                "max_stress": {
                    "cam": ext(st.cam), "eccentric": ext(st.eccentric),
                    "rocker": ext(st.rocker), "pad": ext(st.pad),
                },
                "torque": {
                    "cam": torque(&s.cam_torque),
                    "eccentric": torque(&s.eccentric_torque),
                    "total": torque(&s.total_torque),
                },
                "separation": s.separation.map(|(c, e)| json!({
                    "contact": c.name(), "force": num(e.value), "at_deg": num(e.at_deg),
                })),
                "limit_speed": {
                    "pad": ext(l.pad), "cam": ext(l.cam), "eccentric": ext(l.eccentric),
                    "rocker": ext(l.rocker),
                    "overall": { "contact": l.overall.0.name(), "rpm": num(l.overall.1.value), "at_deg": num(l.overall.1.at_deg) },
                },
                "coil_bind_margin_mm": s.coil_bind_margin,
            }));
        }
    }
    let limit = fam.limit().map(|l| {
        json!({
            "rpm": num(l.speed.value),
            "engine_rpm": num(2.0 * l.speed.value),
            "contact": l.contact.name(),
            "at_deg": num(l.speed.at_deg),
            "angle_deg": fam.phases_deg[l.phase_index],
        })
    });
    to_json(&json!({
        "sweep": swept.name(),
        "eccentric_rotates": fam.eccentric_rotates,
        "limit": limit,
        "runs": runs,
    }))
    .unwrap_or_default()
}

fn point_line(p: &TorquePoint) -> String {
    format!(
        "{:>10.2} {:>12.6} {:>14.4} {:>14.4} {:>12.4}\n",
        p.angle_deg, p.max_lift, p.mean_abs, p.mean, p.peak
    )
}

fn ratio(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.3}"))
}

/// The drive-torque comparison `hvvt compare` prints: each member's mean |total torque|, mean
/// total torque (friction) and peak at the same speed, then the full-lift members' ratios B/A.
pub fn torque_comparison_text(c: &TorqueComparison, labels: [&str; 2]) -> String {
    let mut out = format!(
        "drive torque at {} cam rpm ({} engine rpm), total of both shafts (the cam alone with a static eccentric):\n",
        c.rpm,
        2.0 * c.rpm
    );
    for (tag, (pts, label)) in ["A", "B"].iter().zip(c.points.iter().zip(labels)) {
        out += &format!("{tag}: {label}\n");
        out += &format!(
            "{:>10} {:>12} {:>14} {:>14} {:>12}\n",
            "angle°", "max lift mm", "mean|T| N·m", "mean T N·m", "peak N·m"
        );
        for p in pts {
            out += &point_line(p);
        }
    }
    let [a, b] = c.full_lift();
    let fmt = |p: Option<TorquePoint>| {
        p.map_or("-".into(), |p| {
            format!(
                "{:.4} N·m mean|T|, {:.4} N·m mean T at {:.1}°",
                p.mean_abs, p.mean, p.angle_deg
            )
        })
    };
    out += &format!(
        "drive torque at full lift: A {}; B {}; B/A mean|T| = {}, B/A mean T (friction) = {}\n",
        fmt(a),
        fmt(b),
        ratio(c.ratio_mean_abs()),
        ratio(c.ratio_mean())
    );
    out
}

/// The drive-torque comparison as JSON: `{"rpm", "designs": [[{"angle_deg", "max_lift_mm",
/// "mean_abs_torque_nm", "mean_torque_nm", "peak_torque_nm"}], …], "ratio_mean_abs_b_over_a",
/// "ratio_mean_b_over_a"}`.
pub fn torque_comparison_json(c: &TorqueComparison) -> Value {
    let pts = |v: &Vec<TorquePoint>| {
        v.iter()
            .map(|p| {
                json!({
                    "angle_deg": p.angle_deg,
                    "max_lift_mm": p.max_lift,
                    "mean_abs_torque_nm": p.mean_abs,
                    "mean_torque_nm": p.mean,
                    "peak_torque_nm": num(p.peak),
                })
            })
            .collect::<Vec<_>>()
    };
    json!({
        "rpm": c.rpm,
        "designs": [pts(&c.points[0]), pts(&c.points[1])],
        "ratio_mean_abs_b_over_a": c.ratio_mean_abs(),
        "ratio_mean_b_over_a": c.ratio_mean(),
    })
}
