//! The valve-train dynamics of the reference design over a speed range at a few phases: lift
//! loss, timing shift, seating velocity, bounce and spring surge per run (docs/dynamics.md).
//!
//! `cargo run --release --example dynamics_map`

use hvvt::spec::Loaded;
use hvvt_kinematics::dynamics::{Dynamics, DynamicsFamily, DynamicsInput};
use hvvt_kinematics::loads::Kinetostatics;
use hvvt_kinematics::Mechanism;
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/opening-duration.toml");
    let loaded = Loaded::read(&path)?;
    let loads = loaded.loads()?.ok_or("the reference has [loads]")?;
    let mech = Mechanism::from_design(&loaded.synthesize()?);
    let ks = Kinetostatics::new(&mech, &loads.input)?;
    let dynamics = Dynamics::new(ks, DynamicsInput::default())?;
    // The train stiffness is derived at each phase from its own positions.
    if let Some(p) = dynamics.at(100f64.to_radians())?.stiffness {
        println!(
            "train stiffness at phase 100°: {:.0} N/mm at the valve (contacts {:.0?} N/mm, ratios {:.3?})",
            p.reduced, p.contacts, p.ratios
        );
    }
    let surge = dynamics.surge_frequencies();
    println!(
        "first surge mode {:.1} Hz",
        surge.first().copied().unwrap_or(f64::NAN)
    );
    let phases = [65.0, 100.0, 140.0];
    let speeds = [500.0, 1000.0, 1500.0, 2000.0, 2500.0];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let t = std::time::Instant::now();
    let fam = DynamicsFamily::compute(&dynamics, &phases, &speeds, 0.3, threads)?;
    let elapsed = t.elapsed();
    println!("phase  rpm   loss_mm  open_deg  close_deg  seat_m/s  bounces  surge_mm  periodic");
    for (p, runs) in fam.phases_deg.iter().zip(&fam.runs) {
        for r in runs {
            let s = &r.summary;
            println!(
                "{p:5.0} {:5.0} {:8.4} {:9.3} {:10.3} {:9.3} {:8} {:9.4} {:>9}",
                r.rpm,
                s.lift_loss,
                s.opening_shift_deg.unwrap_or(f64::NAN),
                s.closing_shift_deg.unwrap_or(f64::NAN),
                s.seating_velocity.map_or(f64::NAN, |v| v.value),
                s.bounces,
                s.surge_amplitude,
                r.periodic
            );
        }
    }
    println!(
        "{} runs in {elapsed:.2?} on {threads} threads",
        phases.len() * speeds.len()
    );
    Ok(())
}
