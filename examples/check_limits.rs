//! Check a design against limits set in code (stricter than the spec's) and print the rows
//! that fail, with value, bound, margin and where.
//!
//!     cargo run --example check_limits [SPEC]     (default: profiles/opening-duration.toml)

use hvvt::spec::Loaded;
use hvvt_kinematics::{Bound, Evaluation, Limits, RunOptions};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = std::env::args().nth(1).map_or_else(
        || PathBuf::from("profiles/opening-duration.toml"),
        PathBuf::from,
    );
    let loaded = Loaded::read(&spec)?;
    let design = loaded.synthesize()?;
    // A stricter shop: pressure angles to 28°, acceleration to −20 mm/rad².
    let limits = Limits {
        pressure_angle_cam: 28.0,
        pressure_angle_eccentric: 28.0,
        acc_min: -20.0,
        ..Limits::default()
    };
    let ev = Evaluation::evaluate(
        design,
        vec![65.0, 100.0, 140.0],
        RunOptions::default(),
        &limits,
        &loaded.outlines(),
    )?;
    println!(
        "{} of {} limits hold",
        ev.rows.len() - ev.failed().len(),
        ev.rows.len()
    );
    for r in ev.failed() {
        let op = match r.bound {
            Bound::Max => "≤",
            Bound::Min => "≥",
        };
        println!(
            "FAIL {:<26} {:>10.4} {op} {:<10} margin {:>9.4} {}  at {}",
            r.name,
            r.value.unwrap_or(f64::NAN),
            r.limit,
            r.margin().unwrap_or(f64::NAN),
            r.unit,
            r.at
        );
    }
    Ok(())
}
