//! The speed regression check (docs/performance.md): times the forward solve, a phase sweep and
//! a whole sweep's CSV text on the reference design, each divided by a calibration loop timed
//! in the same run (so a busy or slow machine moves both), and compares those ratios with the
//! recorded baseline.
//!
//!     cargo run --release --example perf_check [BASELINE] [--record]
//!
//! BASELINE defaults to docs/perf-baseline.txt. `--record` writes the ratios of this run there.
//! Exit 1 when a ratio is more than `FACTOR` times its baseline (a generous factor: these
//! machines are shared and noisy); the figures go to stdout either way.

use hvvt::spec::Loaded;
use hvvt_export::summary::run_table;
use hvvt_kinematics::{simulate_family, Mechanism, RunOptions};
use std::hint::black_box;
use std::time::Instant;

/// How much slower than the baseline a ratio may be before the check fails.
const FACTOR: f64 = 2.0;

/// The best of `n` timings of `f`, seconds (the least disturbed run).
fn best<R>(n: usize, mut f: impl FnMut() -> R) -> f64 {
    (0..n)
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// A fixed scalar floating-point workload (trig, square roots, divisions: what a solve does).
fn calibration() -> f64 {
    let mut acc = 0.0f64;
    let mut x = 0.1f64;
    for _ in 0..2_000_000 {
        let (s, c) = x.sin_cos();
        acc += (s * s + 2.0 * c * c).sqrt() / (1.0 + x);
        x = (x + 0.618_034) % 6.0;
    }
    acc
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let record = args.iter().any(|a| a == "--record");
    let path = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .cloned()
        .unwrap_or_else(|| "docs/perf-baseline.txt".into());
    let loaded = Loaded::read(std::path::Path::new("profiles/opening-duration.toml"))?;
    let design = loaded.synthesize()?;
    let mech = Mechanism::from_design(&design);
    let cal = best(7, calibration);
    // One revolution at 0.1° with continuation, one core: 3600 solves.
    let solve = best(15, || {
        let mut hint = mech.reference_hint();
        let phase = 100f64.to_radians();
        (0..3600)
            .map(|k| {
                let theta = f64::from(k) * std::f64::consts::TAU / 3600.0;
                mech.solve(theta, phase, &mut hint)
                    .map_or(0.0, |s| s.contact.lift)
            })
            .sum::<f64>()
    });
    // 36 phases at 0.1° on every core, and their CSV text.
    let phases: Vec<f64> = (0..36).map(|k| 60.0 + 2.0 * f64::from(k)).collect();
    let opts = RunOptions::default();
    let sweep = best(5, || simulate_family(&design, &mech, &phases, &opts));
    let runs = simulate_family(&design, &mech, &phases, &opts)?;
    let csv = best(5, || {
        runs.iter()
            .map(|r| run_table(r, None).to_csv().len())
            .sum::<usize>()
    });
    let figures = [
        ("solve_revolution", solve / cal),
        ("sweep_36_phases", sweep / cal),
        ("csv_36_phases", csv / cal),
    ];
    println!("calibration loop: {:.2} ms", cal * 1e3);
    println!(
        "forward solve: {:.1} ns per position ({:.2} M/s, one core)",
        solve / 3600.0 * 1e9,
        3600.0 / solve / 1e6
    );
    println!(
        "36-phase sweep at 0.1°: {:.1} ms ({:.2} M positions/s, {} threads)",
        sweep * 1e3,
        36.0 * 3600.0 / sweep / 1e6,
        rayon_threads()
    );
    println!("its CSV text: {:.1} ms", csv * 1e3);
    if record {
        let text: String = figures
            .iter()
            .map(|(n, r)| format!("{n} {r:.4}\n"))
            .collect();
        std::fs::write(&path, text)?;
        println!("recorded {path}");
        return Ok(());
    }
    let baseline = std::fs::read_to_string(&path)?;
    let mut failed = false;
    for (name, ratio) in figures {
        let base: f64 = baseline
            .lines()
            .find_map(|l| l.strip_prefix(name)?.trim().parse().ok())
            .ok_or_else(|| format!("{path}: no baseline for {name}"))?;
        let slower = ratio / base;
        let verdict = if slower > FACTOR { "SLOWER" } else { "ok" };
        failed |= slower > FACTOR;
        println!(
            "{name}: {ratio:.4} of the calibration, {slower:.2} × baseline {base:.4}: {verdict}"
        );
    }
    if failed {
        std::process::exit(1);
    }
    Ok(())
}

/// The threads the sweeps run on (`RAYON_NUM_THREADS`, else one per core).
fn rayon_threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|s| s.parse().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}
