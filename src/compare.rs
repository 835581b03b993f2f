//! `hvvt compare A.toml B.toml`: the families of two designs on the same axes (the paper's
//! Figure 13) — maximum lift against opening duration, closing acceleration against maximum
//! lift — and the durations at equal partial lift with their ratio.
//!
//! Each design sweeps its own family: the phase range (`simulation.phase`) of an HVVT design,
//! the control-angle range (`eccentric.control`) of a static eccentric (UniValve). Durations
//! are at each design's `simulation.threshold` (0.3 mm by default); the closing acceleration is
//! [`analysis::closing_acceleration`]: the largest acceleration from the maximum lift until the
//! valve seats.

use crate::app::{commit, simulate, synthesize, AppError, SimSettings, Sweep};
use crate::spec::Loaded;
use hvvt_export::plot::{render_svg, Chart, LimitLine, Series};
use hvvt_export::table::{to_json, Outputs, Table};
use hvvt_kinematics::{analysis, Mechanism};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// One member of a design's family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FamilyPoint {
    /// Phase or control angle, degrees.
    pub angle_deg: f64,
    /// Maximum valve lift, mm.
    pub max_lift: f64,
    /// Opening duration at the threshold, degCA.
    pub duration_degca: f64,
    /// Closing acceleration, mm/rad² (`None` when the valve stays shut).
    pub closing_acc: Option<f64>,
}

/// A design's family.
#[derive(Clone, Debug)]
pub struct Family {
    /// The spec file.
    pub path: PathBuf,
    /// The design id.
    pub id: String,
    /// What the family sweeps.
    pub sweep: Sweep,
    /// Duration threshold, mm.
    pub threshold: f64,
    /// The members in sweep order.
    pub points: Vec<FamilyPoint>,
}

impl Family {
    /// The label of the design in tables, plots and JSON: id and system.
    pub fn label(&self) -> String {
        let system = match self.sweep {
            Sweep::Phase => "HVVT, phase",
            Sweep::Control => "UniValve, control angle",
        };
        format!("{} ({system})", self.id)
    }
}

/// Synthesises and simulates a spec over its own range.
///
/// # Errors
///
/// Bad input or a failed synthesis or solve, located in the spec.
pub fn family(loaded: &Loaded) -> Result<Family, AppError> {
    let settings = SimSettings::resolve(loaded, None, None, None)?;
    let design = synthesize(loaded)?;
    let mech = Mechanism::from_design(&design);
    let runs = simulate(&design, &mech, &settings)?;
    let points = runs
        .iter()
        .map(|r| FamilyPoint {
            angle_deg: r.summary.phase_deg,
            max_lift: r.summary.max_lift,
            duration_degca: r.summary.duration_degca,
            closing_acc: analysis::closing_acceleration(r).map(|(a, _)| a),
        })
        .collect();
    Ok(Family {
        path: loaded.path.clone(),
        id: loaded.design_id(),
        sweep: Sweep::of(loaded),
        threshold: settings.options.threshold,
        points,
    })
}

/// The opening duration at maximum lift `lift`, degCA, interpolated linearly between the two
/// neighbouring family members whose maximum lifts bracket it (the first such pair in sweep
/// order). `None` when the family does not reach `lift` or only touches it with equal lifts.
pub fn duration_at_lift(points: &[FamilyPoint], lift: f64) -> Option<f64> {
    if let Some(p) = points.iter().find(|p| p.max_lift == lift) {
        return Some(p.duration_degca);
    }
    points.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        let (da, db) = (a.max_lift - lift, b.max_lift - lift);
        if da.signum() != db.signum() && a.max_lift != b.max_lift {
            let t = da / (da - db);
            Some(a.duration_degca + t * (b.duration_degca - a.duration_degca))
        } else {
            None
        }
    })
}

/// The comparison of two families at partial lift `at_lift`.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The two families, A then B.
    pub families: [Family; 2],
    /// The partial lift compared, mm.
    pub at_lift: f64,
    /// The durations at that lift, degCA.
    pub durations: [Option<f64>; 2],
}

impl Comparison {
    /// Duration of B over duration of A at the partial lift.
    pub fn ratio(&self) -> Option<f64> {
        match self.durations {
            [Some(a), Some(b)] if a > 0.0 => Some(b / a),
            _ => None,
        }
    }
}

/// Builds the comparison of two loaded specs.
///
/// # Errors
///
/// As [`family`].
pub fn compare(a: &Loaded, b: &Loaded, at_lift: f64) -> Result<Comparison, AppError> {
    let fa = family(a)?;
    let fb = family(b)?;
    let durations = [
        duration_at_lift(&fa.points, at_lift),
        duration_at_lift(&fb.points, at_lift),
    ];
    Ok(Comparison {
        families: [fa, fb],
        at_lift,
        durations,
    })
}

fn fmt_opt(x: Option<f64>, prec: usize) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.prec$}"))
}

/// The printed tables: one per design, then the durations at the partial lift and the ratio.
pub fn table_text(c: &Comparison) -> String {
    let mut out = String::new();
    for (tag, f) in ["A", "B"].iter().zip(&c.families) {
        out += &format!(
            "{tag}: {} — {} ({} sweep)\n",
            f.path.display(),
            f.label(),
            f.sweep.name()
        );
        out += &format!(
            "{:>10} {:>12} {:>16} {:>20}\n",
            match f.sweep {
                Sweep::Phase => "phase°",
                Sweep::Control => "control°",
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
            let (lo, hi) = f
                .points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.max_lift), hi.max(p.max_lift))
                });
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
    let designs: Vec<_> = ["A", "B"]
        .iter()
        .zip(&c.families)
        .map(|(tag, f)| {
            json!({
                "label": tag,
                "name": f.label(),
                "path": f.path.display().to_string(),
                "id": f.id,
                "sweep": f.sweep.name(),
                "threshold_mm": f.threshold,
                "points": f.points.iter().map(|p| json!({
                    "angle_deg": p.angle_deg,
                    "max_lift_mm": p.max_lift,
                    "duration_degca": p.duration_degca,
                    "closing_acc_mm_per_rad2": p.closing_acc,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    to_json(&json!({
        "at_lift": {
            "lift_mm": c.at_lift,
            "duration_degca": c.durations,
            "ratio_b_over_a": c.ratio(),
        },
        "designs": designs,
    }))
    .unwrap_or_default()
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

fn csv_table(c: &Comparison) -> Table {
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
                if f.sweep == Sweep::Control { 1.0 } else { 0.0 },
                p.angle_deg,
                p.max_lift,
                p.duration_degca,
                p.closing_acc.unwrap_or(f64::NAN),
            ]);
        }
    }
    t
}

/// Runs `hvvt compare`.
///
/// # Errors
///
/// Bad input (a spec, `--at-lift`), a failed synthesis or solve, or a write failure; nothing is
/// written then.
pub fn run(
    a: &Path,
    b: &Path,
    output: &Path,
    json: bool,
    at_lift: f64,
) -> Result<ExitCode, AppError> {
    if !(at_lift.is_finite() && at_lift > 0.0) {
        return Err(AppError(format!(
            "--at-lift: {at_lift} mm must be a positive lift"
        )));
    }
    let la = Loaded::read(a)?;
    let lb = Loaded::read(b)?;
    let c = compare(&la, &lb, at_lift)?;
    let [ca, cb] = charts(&c, Some(la.spec.limits.acc_max));
    let mut out = Outputs::new();
    for (name, ch) in [
        ("compare_lift_duration.svg", &ca),
        ("compare_closing_acceleration.svg", &cb),
    ] {
        let svg = render_svg(ch, 900, 560).map_err(|e| AppError(format!("{name}: plot: {e}")))?;
        out.add(output.join(name), svg);
    }
    out.add(output.join("compare.csv"), csv_table(&c).to_csv());
    let text = table_text(&c);
    out.add(output.join("compare.txt"), text.clone());
    out.add(output.join("compare.json"), json_text(&c));
    let written = commit(out)?;
    if json {
        println!("{}", json_text(&c));
    } else {
        print!("{text}");
        println!("wrote {} files to {}", written, output.display());
    }
    Ok(ExitCode::SUCCESS)
}
