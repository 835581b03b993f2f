//! The tolerance stack of the lift-reduction profile at its smallest lift (phase 140°): the
//! sensitivities of the maximum lift, the worst-case and RSS stacks, a seeded Monte Carlo
//! population, and the tolerances scaled to hold ±5 % of the lift (docs/tolerances.md).
//!
//! `cargo run --release --example tolerance_stack`

use hvvt::spec::Loaded;
use hvvt_kinematics::Mechanism;
use hvvt_tolerance::{
    allocate, study_phase, Dim, FigureOptions, Nominal, StudyOptions, Tolerances,
};
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/lift-reduction.toml");
    let loaded = Loaded::read(&path)?;
    let nominal = Nominal {
        mechanism: Mechanism::from_design(&loaded.synthesize()?),
        lash: 0.0,
    };
    // The documented defaults, with a tighter eccentric contour set in code.
    let mut t = Tolerances::default();
    t.0[Dim::EccentricProfile.index()] = 0.003;
    let opts = StudyOptions {
        figures: FigureOptions::default(),
        samples: 200,
        seed: 1,
    };
    let study = study_phase(&nominal, &t, 140.0, &opts)?;
    let lift = study.nominal[0].ok_or("the valve opens")?;
    let stack = study.stacks[0].ok_or("a defined stack")?;
    println!("maximum lift {lift:.6} mm at phase 140°");
    println!("dimension             tolerance  d(max lift)  share of RSS");
    for d in Dim::ALL {
        let s = study.sensitivity[0][d.index()].unwrap_or(f64::NAN);
        let share = (s * t.get(d)).powi(2) / (stack.rss * stack.rss);
        println!(
            "{:<20} ±{:<9.4} {:>+11.4}  {:>6.1} %",
            d.key(),
            t.get(d),
            s,
            100.0 * share
        );
    }
    let pop = study.population.as_ref().ok_or("a population")?;
    let mc = pop.spread[0].ok_or("a spread")?;
    println!(
        "worst case ±{:.4} mm, RSS ±{:.4} mm, Monte Carlo 3σ {:.4} ± {:.4} mm ({} assemblies)",
        stack.worst_case,
        stack.rss,
        3.0 * mc.sigma,
        9.0 * mc.sigma_error,
        pop.samples
    );
    let a = allocate(&nominal, &study, &t, 0.05, &opts)?;
    let check = a
        .check
        .as_ref()
        .and_then(|c| c.spread[0])
        .ok_or("a check")?;
    println!(
        "±5 % ({:.4} mm): every tolerance × {:.3}; sampled 3σ {:.4} mm",
        a.target(),
        a.scale,
        3.0 * check.sigma
    );
    Ok(())
}
