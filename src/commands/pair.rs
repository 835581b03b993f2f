//! `hvvt optimise SPEC --pair`: both input curves shaped together so that the simulated valve
//! motion meets `[limits]` at every phase of the spec's range and the closing acceleration of
//! the reduced lifts is as high as allowed (`hvvt_kinematics::pair_optimise`, docs/optimise.md).
//!
//! The search simulates at a cam step of [`SEARCH_STEP_DEG`] (or the spec's, if coarser) and the
//! spec's phase range at a step of at most [`SEARCH_PHASE_STEP_DEG`]; the best shape, its durations rounded to 1e-6°, is evaluated again at the
//! spec's own cam step, and that evaluation is what is printed and pasted.

use super::kin_error;
use crate::error::AppError;
use crate::settings::SimSettings;
use crate::spec::{Loaded, SegmentSpec};
use hvvt_kinematics::pair_optimise::{
    PairEvaluation, PairOptions, PairProblem, PairProgress, PairShape,
};
use hvvt_kinematics::RunOptions;
use hvvt_synthesis::law::Law;
use serde_json::json;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Cam step of the search, degrees (the final evaluation uses the spec's). 0.1°, the shipped
/// profiles' step: on the lift-reduction profile a search at 0.25° left the closing
/// acceleration 0.13 mm/rad² above +70 at 0.1° (a peak of the branch between the coarser
/// samples), so the search runs on the grid its result is reported on.
pub const SEARCH_STEP_DEG: f64 = 0.1;

/// Largest phase step of the search and the result, degrees: the closing acceleration dips
/// between phases 5° apart (on the lift-reduction profile by 2 mm/rad² between 125° and 130°)
/// and a search on 2.5° left a member between its phases above its acceleration bound (phase
/// 134°), so the spec's range is resampled at this step when its own is coarser.
pub const SEARCH_PHASE_STEP_DEG: f64 = 1.0;

/// Softness of the smooth minimum the search maximises, mm/rad²
/// (`hvvt_kinematics::pair_optimise::Objective::softness`).
pub const SEARCH_SOFTNESS: f64 = 0.5;

/// Default and largest `--evaluations` (docs/spec.md, "Bounds").
pub const DEFAULT_EVALUATIONS: usize = 1000;
/// The largest `--evaluations`: about 10 minutes on one core at the lift-reduction profile.
pub const MAX_EVALUATIONS: usize = 5000;

/// Progress is shown only for a search that runs longer than this.
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

/// Relative margin under which a constraint is reported active.
const ACTIVE_FRACTION: f64 = 0.02;

/// Micro-degrees per degree: pasted durations are exact decimals of 1e-6°.
const MICRO: f64 = 1e6;

/// Rounds the durations to 1e-6° (what the pasted segments say).
fn rounded(s: PairShape) -> PairShape {
    let r = |x: f64| (x * MICRO).round() / MICRO;
    let mut s = s;
    s.cam_rise.duration_deg = r(s.cam_rise.duration_deg);
    s.eccentric_fall.duration_deg = r(s.eccentric_fall.duration_deg);
    s
}

/// Runs `hvvt optimise SPEC --pair`.
///
/// # Errors
///
/// Bad input (a spec, `--evaluations`, a static eccentric), a spec design or start that cannot
/// be simulated, a best shape that fails to re-evaluate.
pub fn run(spec: &Path, evaluations: Option<usize>, json: bool) -> Result<ExitCode, AppError> {
    let max_evaluations = evaluations.unwrap_or(DEFAULT_EVALUATIONS);
    if !(1..=MAX_EVALUATIONS).contains(&max_evaluations) {
        return Err(AppError(format!(
            "--evaluations {max_evaluations}: must be 1..={MAX_EVALUATIONS} (each is one \
             simulation of the whole phase range)"
        )));
    }
    let loaded = &Loaded::read(spec)?;
    if loaded.is_static() {
        return Err(AppError::from(loaded.error(
            "eccentric.kind",
            "a static eccentric has one input curve: use `hvvt optimise` without --pair",
        )));
    }
    // The pair search writes both curves anew, dwell to dwell: ramps would be dropped.
    let curves = [
        ("cam", Some(&loaded.spec.cam.lift)),
        ("eccentric", loaded.spec.eccentric.lift.as_ref()),
    ];
    for (name, lift) in curves {
        let segs = lift.and_then(|l| l.segments.as_deref()).unwrap_or_default();
        if let Some(k) = segs.iter().position(|s| {
            matches!(
                s,
                SegmentSpec::Rise { ramp: Some(_), .. } | SegmentSpec::Fall { ramp: Some(_), .. }
            )
        }) {
            return Err(AppError::from(loaded.error(
                &format!("{name}.lift.segments[{k}].ramp"),
                "the pair search shapes dwell-to-dwell flanks: search without the ramps, then add \
                 them back (docs/spec.md, \"Ramps\")",
            )));
        }
    }
    let settings = SimSettings::resolve(loaded, None, None, None)?;
    let design = loaded.synthesize()?;
    let synthesis_step = loaded.spec.synthesis.step.to_radians();
    let final_options = settings.options;
    let search_step = final_options.step.max(SEARCH_STEP_DEG.to_radians());
    // The search step must divide the revolution like every run step.
    let search_step = 360f64.to_radians() / (360f64.to_radians() / search_step).round();
    let phases = search_phases(&settings.phases_deg);
    let mut problem = PairProblem::new(
        design,
        synthesis_step,
        phases,
        RunOptions {
            step: search_step,
            ..final_options
        },
        loaded.limits(),
    );
    problem.objective.softness = SEARCH_SOFTNESS;
    let start = problem.start();
    let options = PairOptions {
        max_evaluations,
        ..PairOptions::default()
    };
    let t0 = Instant::now();
    let mut progress = |p: PairProgress| {
        if p.done || p.elapsed < PROGRESS_AFTER {
            return;
        }
        let feasible = p
            .best_feasible
            .map_or("none yet".to_string(), |b| format!("{b:.3} mm/rad²"));
        eprintln!(
            "pair: {} evaluations, {:.1} s, best feasible closing acceleration {feasible}",
            p.evaluations,
            p.elapsed.as_secs_f64()
        );
    };
    let found = problem
        .optimise(start, &options, &mut progress)
        .map_err(|e| kin_error(loaded, e))?;
    // The reported result: the best shape, rounded as pasted, at the spec's own step.
    problem.options = final_options;
    let best_shape = rounded(found.best.shape);
    let best = problem
        .evaluate(&best_shape)
        .map_err(|e| kin_error(loaded, e))?;
    let start_ev = problem.evaluate(&start).map_err(|e| kin_error(loaded, e))?;
    let elapsed = t0.elapsed();
    let segments = paste(&problem, &best)?;
    let text = if json {
        json_output(
            &start_ev,
            &best,
            &segments,
            found.evaluations,
            found.converged,
            elapsed,
        )
    } else {
        text_output(
            &problem,
            &start_ev,
            &best,
            &segments,
            found.evaluations,
            found.converged,
            elapsed,
        )
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .map_err(|e| AppError(format!("stdout: {e}")))?;
    Ok(ExitCode::SUCCESS)
}

/// The spec's phase range at its own step, or at [`SEARCH_PHASE_STEP_DEG`] where that is
/// finer (equal steps from the first phase to the last).
fn search_phases(spec: &[f64]) -> Vec<f64> {
    let (Some(&a), Some(&b)) = (spec.first(), spec.last()) else {
        return spec.to_vec();
    };
    let coarsest = spec.windows(2).map(|w| w[1] - w[0]).fold(0.0f64, f64::max);
    if coarsest <= SEARCH_PHASE_STEP_DEG {
        return spec.to_vec();
    }
    let n = ((b - a) / SEARCH_PHASE_STEP_DEG).ceil() as usize;
    (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect()
}

/// One pasted segment: kind, law, duration in micro-degrees, valve acceleration shape and knots.
struct Paste {
    kind: &'static str,
    micro: i64,
    law: Option<(Vec<f64>, Vec<f64>, &'static str)>,
}

impl Paste {
    fn flank(kind: &'static str, law: &Law, micro: i64, fall: bool) -> Paste {
        let law = law.as_acceleration().map(|a| {
            // A fall's law is s″ = −(valve shape): the spec writes the valve's.
            let shape = a
                .controls()
                .iter()
                .map(|&c| if fall { -c } else { c } + 0.0)
                .collect();
            let ends = match a.ends() {
                hvvt_synthesis::law::EndJerk::Zero => "zero",
                hvvt_synthesis::law::EndJerk::Free => "free",
            };
            (shape, a.knots().to_vec(), ends)
        });
        Paste { kind, micro, law }
    }

    fn toml(&self) -> String {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| {
                    let s = format!("{x}");
                    if s.contains(['.', 'e']) {
                        s
                    } else {
                        format!("{s}.0")
                    }
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let d = format!("{}.{:06}", self.micro / 1_000_000, self.micro % 1_000_000);
        match &self.law {
            Some((a, k, e)) => format!(
                "{{ kind = \"{}\", law = \"acceleration\", duration = {d}, acceleration = [{}], knots = [{}], end_jerk = \"{e}\" }}",
                self.kind,
                list(a),
                list(k)
            ),
            None => format!("{{ kind = \"{}\", duration = {d} }}", self.kind),
        }
    }
}

/// Both curves' segments, durations in micro-degrees adding to exactly 360°.
fn paste(problem: &PairProblem, ev: &PairEvaluation) -> Result<[Vec<Paste>; 2], AppError> {
    let curve = |lift: &hvvt_synthesis::lift::LiftCurve,
                 beta: f64,
                 plateau: f64|
     -> Result<Vec<Paste>, AppError> {
        let segs = lift
            .segments()
            .ok_or_else(|| AppError("pair: a candidate curve without segments".into()))?;
        let law = |i: usize| match &segs[i] {
            hvvt_synthesis::lift::Segment::Rise { law, .. }
            | hvvt_synthesis::lift::Segment::Fall { law, .. } => Ok(law.clone()),
            _ => Err(AppError("pair: a candidate curve out of order".into())),
        };
        let b = (beta * MICRO).round() as i64;
        let p = (plateau * MICRO).round() as i64;
        let dwell = 360_000_000 - 2 * b - p;
        Ok(vec![
            Paste::flank("rise", &law(0)?, b, false),
            Paste {
                kind: "plateau",
                micro: p,
                law: None,
            },
            Paste::flank("fall", &law(2)?, b, true),
            Paste {
                kind: "dwell",
                micro: dwell,
                law: None,
            },
        ])
    };
    let s = ev.shape;
    Ok([
        curve(
            &ev.design.cam_lift,
            s.cam_rise.duration_deg,
            problem.plateaus_deg[0],
        )?,
        curve(
            &ev.design.eccentric_lift,
            s.eccentric_fall.duration_deg,
            problem.plateaus_deg[1],
        )?,
    ])
}

fn segments_toml(segs: &[Paste]) -> String {
    let mut s = "segments = [\n".to_string();
    for g in segs {
        s += &format!("  {},\n", g.toml());
    }
    s + "]\n"
}

fn family_table(ev: &PairEvaluation) -> String {
    let mut s = String::from(
        "    phase°  max lift mm  dur@thr degCA  closing acc mm/rad²  at cam angle°\n",
    );
    for (p, at) in ev.family.points.iter().zip(&ev.closing_at_deg) {
        let acc = p.closing_acc.map_or("-".into(), |a| format!("{a:.3}"));
        let at = at.map_or("-".into(), |a| format!("{a:.1}"));
        let _ = writeln!(
            s,
            "{:>10.2} {:>12.6} {:>14.3} {:>20} {:>14}",
            p.angle_deg, p.max_lift, p.duration_degca, acc, at
        );
    }
    s
}

fn objective_line(ev: &PairEvaluation, floor: f64) -> String {
    match ev.objective {
        Some((a, p)) => format!(
            "smallest closing acceleration at or above {floor} mm: {a:.3} mm/rad² (phase {p:.1}°)"
        ),
        None => format!("no member reaches {floor} mm"),
    }
}

fn text_output(
    problem: &PairProblem,
    start: &PairEvaluation,
    best: &PairEvaluation,
    segs: &[Vec<Paste>; 2],
    evaluations: usize,
    converged: bool,
    elapsed: Duration,
) -> String {
    let ob = problem.objective;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "pair optimisation: cam rise and eccentric fall shaped together over {} phases ({:.1}°..{:.1}°)",
        problem.phases_deg.len(),
        problem.phases_deg.first().copied().unwrap_or(0.0),
        problem.phases_deg.last().copied().unwrap_or(0.0),
    );
    let _ = writeln!(
        s,
        "objective: maximise the smallest closing acceleration at max lift ≥ {} mm; constraint: duration at {} mm ≤ {} degCA and every limit",
        ob.lift_floor, ob.duration_lift, ob.duration_max
    );
    let _ = writeln!(
        s,
        "{evaluations} evaluations in {:.1} s ({}); result evaluated at cam step {:.2}°",
        elapsed.as_secs_f64(),
        if converged {
            "converged"
        } else {
            "evaluation budget spent, not converged"
        },
        problem.options.step.to_degrees()
    );
    for (name, ev) in [("start", start), ("best", best)] {
        let f = |x: hvvt_kinematics::pair_optimise::Flank| {
            format!(
                "{:.6}° (lobes to {:.4}, from {:.4}; positive lobe {:.4?}, negative lobe {:.4?})",
                x.duration_deg, x.t1, x.t2, x.positive, x.negative
            )
        };
        let _ = writeln!(
            s,
            "\n{name}: cam rise {}, eccentric fall {}",
            f(ev.shape.cam_rise),
            f(ev.shape.eccentric_fall)
        );
        let _ = writeln!(
            s,
            "{}; duration at {} mm: {}; {}",
            objective_line(ev, ob.lift_floor),
            ob.duration_lift,
            ev.duration
                .map_or("not reached".into(), |d| format!("{d:.1} degCA")),
            if ev.feasible() {
                "all constraints hold"
            } else {
                "INFEASIBLE"
            }
        );
        s += &family_table(ev);
    }
    s += "\nconstraints of the best (active: within 2 % of the limit)\n";
    s += "limit                         value        bound    margin  unit     where\n";
    let active: Vec<&str> = best
        .active(ACTIVE_FRACTION)
        .iter()
        .map(|r| r.name.as_str())
        .collect();
    for r in &best.constraints {
        let v = r.value.map_or("-".into(), |v| format!("{v:.4}"));
        let m = r.margin().map_or("-".into(), |m| format!("{m:.4}"));
        let bound = match r.bound {
            hvvt_kinematics::Bound::Max => format!("≤ {:.4}", r.limit),
            hvvt_kinematics::Bound::Min => format!("≥ {:.4}", r.limit),
        };
        let status = if !r.pass() {
            "FAIL"
        } else if active.contains(&r.name.as_str()) {
            "active"
        } else {
            "ok"
        };
        let _ = writeln!(
            s,
            "{:<24} {:>10} {:>12} {:>9}  {:<8} {}  {status}",
            r.name, v, bound, m, r.unit, r.at
        );
    }
    s += "\n[cam.lift]\n";
    s += &segments_toml(&segs[0]);
    s += "\n[eccentric.lift]\n";
    s += &segments_toml(&segs[1]);
    s
}

fn json_output(
    start: &PairEvaluation,
    best: &PairEvaluation,
    segs: &[Vec<Paste>; 2],
    evaluations: usize,
    converged: bool,
    elapsed: Duration,
) -> String {
    let ev_json = |ev: &PairEvaluation| {
        let flank = |f: hvvt_kinematics::pair_optimise::Flank| json!({"duration_deg": f.duration_deg, "t1": f.t1, "t2": f.t2, "positive": f.positive, "negative": f.negative});
        json!({
            "cam_rise": flank(ev.shape.cam_rise),
            "eccentric_fall": flank(ev.shape.eccentric_fall),
            "objective": ev.objective.map(|o| json!({"closing_acc": o.0, "phase_deg": o.1})),
            "duration_degca": ev.duration,
            "feasible": ev.feasible(),
            "family": ev.family.points.iter().zip(&ev.closing_at_deg).map(|(p, at)| json!({
                "phase_deg": p.angle_deg,
                "max_lift": p.max_lift,
                "duration_degca": p.duration_degca,
                "closing_acc": p.closing_acc,
                "closing_at_deg": at,
            })).collect::<Vec<_>>(),
            "constraints": ev.constraints.iter().map(|r| json!({
                "name": r.name,
                "value": r.value,
                "limit": r.limit,
                "margin": r.margin(),
                "unit": r.unit,
                "at": r.at,
                "active": r.margin().is_some_and(|m| m < ACTIVE_FRACTION * r.limit.abs().max(1e-9)),
                "pass": r.pass(),
            })).collect::<Vec<_>>(),
        })
    };
    let v = json!({
        "evaluations": evaluations,
        "converged": converged,
        "seconds": elapsed.as_secs_f64(),
        "start": ev_json(start),
        "best": ev_json(best),
        "cam_segments": segments_toml(&segs[0]),
        "eccentric_segments": segments_toml(&segs[1]),
    });
    format!(
        "{}\n",
        serde_json::to_string_pretty(&v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    )
}
