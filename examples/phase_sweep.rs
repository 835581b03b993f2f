//! Load a spec, simulate its phase range and print the summary table (what `hvvt simulate`
//! prints), then the duration at 2 mm partial lift read off the family.
//!
//!     cargo run --example phase_sweep [SPEC]     (default: profiles/opening-duration.toml)

use hvvt::spec::Loaded;
use hvvt_export::summary::summary_table;
use hvvt_kinematics::{simulate_family, Family, Mechanism, RunOptions, Summary, Swept};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = std::env::args().nth(1).map_or_else(
        || PathBuf::from("profiles/opening-duration.toml"),
        PathBuf::from,
    );
    let loaded = Loaded::read(&spec)?;
    let design = loaded.synthesize()?;
    let mech = Mechanism::from_design(&design);
    // 65°..140° in 15° steps, 0.1° cam-angle step, duration at 0.3 mm.
    let phases: Vec<f64> = (0..=5).map(|k| 65.0 + 15.0 * f64::from(k)).collect();
    let options = RunOptions::default();
    let runs = simulate_family(&design, &mech, &phases, &options)?;
    let summaries: Vec<Summary> = runs.iter().map(|r| r.summary).collect();
    print!(
        "{}",
        summary_table(&summaries, options.threshold, Swept::of(&mech))
    );
    let family = Family::from_runs(
        spec.display().to_string(),
        loaded.design_id(),
        Swept::of(&mech),
        options.threshold,
        &runs,
    );
    let (lo, hi) = family.lift_range();
    println!("maximum lift over the sweep: {lo:.6} .. {hi:.6} mm");
    Ok(())
}
