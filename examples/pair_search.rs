//! Shape both input curves of a two-disk design together (the pair optimiser of
//! `hvvt optimise --pair`) with a small budget, and print the objective and the constraints
//! that bind, with where.
//!
//!     cargo run --example pair_search [SPEC]     (default: profiles/lift-reduction.toml)

use hvvt::spec::Loaded;
use hvvt_kinematics::pair_optimise::{PairOptions, PairProblem};
use hvvt_kinematics::RunOptions;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = std::env::args().nth(1).map_or_else(
        || PathBuf::from("profiles/lift-reduction.toml"),
        PathBuf::from,
    );
    let loaded = Loaded::read(&spec)?;
    let design = loaded.synthesize()?;
    // Five phases over the lift-reduction range at a 0.5° cam step: a quick look, not a design.
    let problem = PairProblem::new(
        design,
        loaded.spec.synthesis.step.to_radians(),
        vec![75.0, 95.0, 115.0, 125.0, 135.0],
        RunOptions {
            step: 0.5f64.to_radians(),
            ..RunOptions::default()
        },
        loaded.limits(),
    );
    let options = PairOptions {
        max_evaluations: 40,
        ..PairOptions::default()
    };
    let found = problem.optimise(problem.start(), &options, &mut |_| {})?;
    let best = &found.best;
    println!(
        "{} evaluations in {:.1} s; {}; feasible: {}",
        found.evaluations,
        found.elapsed.as_secs_f64(),
        match best.objective {
            Some((acc, phase)) => {
                format!("closing acceleration {acc:.2} mm/rad² at its worst, phase {phase}°")
            }
            None => "no closing acceleration: no phase reaches the lift floor".to_string(),
        },
        if best.feasible() { "yes" } else { "no" }
    );
    for r in best.active(0.02) {
        println!(
            "  {:<22} {:>10.4} {} (limit {}) at {}",
            r.name,
            r.value.unwrap_or(f64::NAN),
            r.unit,
            r.limit,
            r.at
        );
    }
    Ok(())
}
