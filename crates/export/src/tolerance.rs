//! A tolerance study rendered (docs/tolerances.md): the text table, JSON, the CSV tables of
//! sensitivities and stacks, the spread plot (SVG) and the drawing notes of the allocation.

use crate::plot::{render_svg, Chart, Series};
use crate::ExportError;
use hvvt_tolerance::{Dim, Output, PhaseStudy, Report, Tolerances, OUTPUTS};
use serde_json::{json, Value};
use std::fmt::Write;

fn num(v: Option<f64>, prec: usize) -> String {
    v.map_or_else(|| "n/a".into(), |v| format!("{v:.prec$}"))
}

fn precision(o: Output) -> usize {
    match o {
        Output::MaxLift => 6,
        _ => 3,
    }
}

/// The 3σ of a figure's Monte Carlo population at a phase.
fn mc(p: &PhaseStudy, o: usize) -> (Option<f64>, Option<f64>) {
    match p.population.as_ref().and_then(|pop| pop.spread[o]) {
        Some(s) => (Some(s.mean), Some(3.0 * s.sigma)),
        None => (None, None),
    }
}

/// The tolerances, one line each: key, ± value, unit, whether from the spec.
fn tolerance_lines(s: &mut String, t: &Tolerances, given: Option<&[bool]>) {
    for d in Dim::ALL {
        let src = match given {
            Some(g) if g[d.index()] => "  [tolerances]",
            Some(_) => "  default",
            None => "",
        };
        let _ = writeln!(
            s,
            "  {:<20} ±{:<9} {}{src}",
            d.key(),
            format!("{:.4}", t.get(d)),
            d.unit()
        );
    }
}

/// The study as text: the tolerances, per phase every figure's nominal value with its
/// worst-case and RSS stacks and the Monte Carlo mean and 3σ, the smallest lift called out
/// with its sensitivities, and the allocation. `given` says which tolerances the spec set.
pub fn tolerance_text(id: &str, r: &Report, given: &[bool]) -> String {
    let mut s = String::new();
    let (a, b) = (
        r.phases.first().map_or(0.0, |p| p.phase.phase_deg),
        r.phases.last().map_or(0.0, |p| p.phase.phase_deg),
    );
    let mc_what = match r.options.samples {
        0 => "no Monte Carlo".to_string(),
        n => format!(
            "Monte Carlo {n} assemblies per phase, seed {}",
            r.options.seed
        ),
    };
    let _ = writeln!(
        s,
        "{id}: tolerance study over {} phase(s) ({a:.2}°..{b:.2}°); each tolerance a ±3σ band; {mc_what}; \
         nominal lash {:.3} mm",
        r.phases.len(),
        r.lash
    );
    let _ = writeln!(s, "dimensions (± tolerance):");
    tolerance_lines(&mut s, &r.tolerances, Some(given));
    let _ = writeln!(
        s,
        "\n   phase° figure            nominal    worst ±      RSS ±    MC mean      MC 3σ  unit"
    );
    for (k, p) in r.phases.iter().enumerate() {
        for (o, out) in Output::ALL.iter().enumerate() {
            let pr = precision(*out);
            let (m, m3) = mc(p, o);
            let st = p.stacks[o];
            let mark = if k == r.smallest && o == 0 {
                "  ◀ smallest lift"
            } else {
                ""
            };
            let _ = writeln!(
                s,
                "{:>9} {:<13} {:>11} {:>10} {:>10} {:>10} {:>10}  {}{mark}",
                if o == 0 {
                    format!("{:.2}", p.phase.phase_deg)
                } else {
                    String::new()
                },
                out.key(),
                num(p.nominal[o], pr),
                num(st.map(|x| x.worst_case), pr),
                num(st.map(|x| x.rss), pr),
                num(m, pr),
                num(m3, pr),
                out.unit()
            );
        }
        if let Some(pop) = &p.population {
            if pop.failed.0 > 0 {
                let _ = writeln!(
                    s,
                    "          {} of {} assemblies jam and are left out: {}",
                    pop.failed.0,
                    pop.samples,
                    pop.failed.1.as_deref().unwrap_or("")
                );
            }
        }
    }
    let p = &r.phases[r.smallest];
    let lift = p.nominal[0].unwrap_or(0.0);
    let rss = p.stacks[0].map_or(0.0, |x| x.rss);
    let wc = p.stacks[0].map_or(0.0, |x| x.worst_case);
    let (_, m3) = mc(p, 0);
    let pct = |v: f64| 100.0 * v / lift;
    let _ = writeln!(
        s,
        "\nsmallest lift: {lift:.6} mm at phase {:.2}°: RSS ±{rss:.6} mm ({:.2} %), worst case \
         ±{wc:.6} mm ({:.2} %){}",
        p.phase.phase_deg,
        pct(rss),
        pct(wc),
        m3.map_or(String::new(), |m| format!(
            ", Monte Carlo 3σ {m:.6} mm ({:.2} %)",
            pct(m)
        ))
    );
    let _ = writeln!(
        s,
        "sensitivities there (per mm; assembly_angle per degree) and each dimension's share of \
         the max-lift RSS:"
    );
    let _ = write!(s, "  {:<20}", "dimension");
    for o in Output::ALL {
        let _ = write!(s, " {:>12}", o.key());
    }
    let _ = writeln!(s, " {:>8}", "share %");
    for d in Dim::ALL {
        let _ = write!(s, "  {:<20}", d.key());
        for o in 0..OUTPUTS {
            let _ = write!(s, " {:>12}", num(p.sensitivity[o][d.index()], 4));
        }
        let share = p.sensitivity[0][d.index()].map(|v| {
            100.0 * (v * r.tolerances.get(d)).powi(2) / (rss * rss).max(f64::MIN_POSITIVE)
        });
        let _ = writeln!(s, " {:>8}", num(share, 1));
    }
    let al = &r.allocation;
    let _ = writeln!(
        s,
        "\nallocation: every tolerance × {:.4} holds ±{:.2} % (±{:.6} mm, RSS) of the {:.6} mm \
         lift at phase {:.2}°",
        al.scale,
        100.0 * al.fraction,
        al.target(),
        al.lift,
        al.phase_deg
    );
    if let Some(c) = al.check.as_ref().and_then(|c| c.spread[0]) {
        let _ = writeln!(
            s,
            "  sampled ({} assemblies, seed {}): 3σ {:.6} mm ± {:.6} (3 standard errors), \
             range {:.6}..{:.6} mm",
            al.check.as_ref().map_or(0, |c| c.samples),
            r.options.seed,
            3.0 * c.sigma,
            9.0 * c.sigma_error,
            c.range.0,
            c.range.1
        );
    }
    tolerance_lines(&mut s, &al.tolerances, None);
    s
}

fn opt(v: Option<f64>) -> Value {
    v.map_or(Value::Null, |v| json!(v))
}

/// The study as JSON: every phase's nominal figures, sensitivities, stacks and population, the
/// tolerances, the smallest lift and the allocation.
pub fn tolerance_json(id: &str, r: &Report) -> String {
    let tol = |t: &Tolerances| {
        Value::Object(
            Dim::ALL
                .iter()
                .map(|d| (d.key().to_string(), json!(t.get(*d))))
                .collect(),
        )
    };
    let phases: Vec<Value> = r
        .phases
        .iter()
        .map(|p| {
            let figures: serde_json::Map<String, Value> = Output::ALL
                .iter()
                .enumerate()
                .map(|(o, out)| {
                    let sens: serde_json::Map<String, Value> = Dim::ALL
                        .iter()
                        .map(|d| (d.key().to_string(), opt(p.sensitivity[o][d.index()])))
                        .collect();
                    let spread = p.population.as_ref().and_then(|pop| pop.spread[o]);
                    (
                        out.key().to_string(),
                        json!({
                            "unit": out.unit(),
                            "nominal": opt(p.nominal[o]),
                            "worst_case": opt(p.stacks[o].map(|x| x.worst_case)),
                            "rss": opt(p.stacks[o].map(|x| x.rss)),
                            "mc_mean": opt(spread.map(|x| x.mean)),
                            "mc_sigma": opt(spread.map(|x| x.sigma)),
                            "mc_sigma_error": opt(spread.map(|x| x.sigma_error)),
                            "mc_min": opt(spread.map(|x| x.range.0)),
                            "mc_max": opt(spread.map(|x| x.range.1)),
                            "sensitivity": sens,
                        }),
                    )
                })
                .collect();
            json!({
                "phase_deg": p.phase.phase_deg,
                "lash_datum_cam_deg": p.phase.datum_deg,
                "failed_samples": p.population.as_ref().map_or(0, |x| x.failed.0),
                "figures": figures,
            })
        })
        .collect();
    let al = &r.allocation;
    let check = al.check.as_ref().and_then(|c| c.spread[0]);
    json!({
        "design": id,
        "tolerance_band": "each tolerance is ±3σ of a centred normal process",
        "samples": r.options.samples,
        "seed": r.options.seed,
        "nominal_lash_mm": r.lash,
        "tolerances": tol(&r.tolerances),
        "phases": phases,
        "smallest_lift_phase_deg": r.phases[r.smallest].phase.phase_deg,
        "allocation": {
            "phase_deg": al.phase_deg,
            "lift_mm": al.lift,
            "spread_fraction": al.fraction,
            "target_mm": al.target(),
            "scale": al.scale,
            "tolerances": tol(&al.tolerances),
            "check_3sigma_mm": opt(check.map(|c| 3.0 * c.sigma)),
            "check_sigma_error_mm": opt(check.map(|c| c.sigma_error)),
        },
    })
    .to_string()
}

fn csv_of(header: &[&str], rows: Vec<Vec<String>>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing to a Vec cannot fail.
    let _ = w.write_record(header);
    for r in rows {
        let _ = w.write_record(r);
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

fn cell(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// `tolerance_sensitivity.csv`: one row per phase and dimension, the tolerance and the
/// sensitivity of every figure (empty where undefined).
pub fn sensitivity_csv(r: &Report) -> String {
    let mut header = vec!["phase_deg", "dimension", "unit", "tolerance"];
    let keys: Vec<String> = Output::ALL
        .iter()
        .map(|o| format!("d_{}_{}", o.key(), o.unit()))
        .collect();
    header.extend(keys.iter().map(String::as_str));
    let mut rows = Vec::new();
    for p in &r.phases {
        for d in Dim::ALL {
            let mut row = vec![
                p.phase.phase_deg.to_string(),
                d.key().to_string(),
                d.unit().to_string(),
                r.tolerances.get(d).to_string(),
            ];
            row.extend((0..OUTPUTS).map(|o| cell(p.sensitivity[o][d.index()])));
            rows.push(row);
        }
    }
    csv_of(&header, rows)
}

/// `tolerance_stacks.csv`: one row per phase and figure: nominal, worst case, RSS, Monte Carlo
/// mean, σ, its standard error, smallest and largest.
pub fn stacks_csv(r: &Report) -> String {
    let header = [
        "phase_deg",
        "figure",
        "unit",
        "nominal",
        "worst_case",
        "rss",
        "mc_mean",
        "mc_sigma",
        "mc_sigma_error",
        "mc_min",
        "mc_max",
    ];
    let mut rows = Vec::new();
    for p in &r.phases {
        for (o, out) in Output::ALL.iter().enumerate() {
            let sp = p.population.as_ref().and_then(|pop| pop.spread[o]);
            rows.push(vec![
                p.phase.phase_deg.to_string(),
                out.key().to_string(),
                out.unit().to_string(),
                cell(p.nominal[o]),
                cell(p.stacks[o].map(|x| x.worst_case)),
                cell(p.stacks[o].map(|x| x.rss)),
                cell(sp.map(|x| x.mean)),
                cell(sp.map(|x| x.sigma)),
                cell(sp.map(|x| x.sigma_error)),
                cell(sp.map(|x| x.range.0)),
                cell(sp.map(|x| x.range.1)),
            ]);
        }
    }
    csv_of(&header, rows)
}

/// The spread chart: the maximum-lift spread (± % of the lift) over the phases — worst case,
/// RSS and the Monte Carlo 3σ.
pub fn spread_chart(id: &str, r: &Report) -> Chart {
    let mut c = Chart::new(
        format!("{id}: maximum-lift spread of a population of cylinders"),
        "phase [deg]",
        "± spread [% of the maximum lift]",
    );
    let pct = |p: &PhaseStudy, v: Option<f64>| match (p.nominal[0], v) {
        (Some(l), Some(v)) if l > 0.0 => 100.0 * v / l,
        _ => f64::NAN,
    };
    let series = |f: &dyn Fn(&PhaseStudy) -> Option<f64>| -> Vec<(f64, f64)> {
        r.phases
            .iter()
            .map(|p| (p.phase.phase_deg, pct(p, f(p))))
            .collect()
    };
    c.series.push(Series::line(
        "worst case",
        series(&|p| p.stacks[0].map(|x| x.worst_case)),
    ));
    c.series.push(Series::line(
        "RSS (3σ)",
        series(&|p| p.stacks[0].map(|x| x.rss)),
    ));
    if r.options.samples > 0 {
        c.series
            .push(Series::markers("Monte Carlo 3σ", series(&|p| mc(p, 0).1)));
    }
    c
}

/// The spread chart as SVG.
///
/// # Errors
///
/// The chart cannot be drawn ([`ExportError::Plot`]).
pub fn spread_svg(id: &str, r: &Report) -> Result<String, ExportError> {
    render_svg(&spread_chart(id, r), 900, 500).map_err(|source| ExportError::Plot {
        name: "tolerance spread".into(),
        source,
    })
}

/// The drawing notes of the allocation, per part: the cam disc, the eccentric disc and the
/// lever get their contour's profile tolerance and what it holds.
pub fn drawing_notes(r: &Report) -> [(&'static str, String); 3] {
    let al = &r.allocation;
    let note = |d: Dim| {
        format!(
            "PROFILE TOLERANCE +/-{:.4} MM NORMAL TO THE CONTOUR (HOLDS +/-{:.1} % LIFT AT PHASE {:.1} DEG, RSS)",
            al.tolerances.get(d),
            100.0 * al.fraction,
            al.phase_deg
        )
    };
    [
        ("cam_disc", note(Dim::CamProfile)),
        ("eccentric_disc", note(Dim::EccentricProfile)),
        ("lever", note(Dim::LeverProfile)),
    ]
}
