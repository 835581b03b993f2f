//! The round trip of a synthesis (what every command that synthesises runs before it goes on):
//! the forward solve along the motions the disks were synthesised from, against the input
//! curves; prints the largest lift difference of each leg and where.
//!
//!     cargo run --example round_trip [SPEC …]     (default: profiles/opening-duration.toml)

use hvvt::spec::Loaded;
use hvvt_kinematics::roundtrip::{round_trip, TOLERANCE};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut specs: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    if specs.is_empty() {
        specs.push(PathBuf::from("profiles/opening-duration.toml"));
    }
    for spec in specs {
        let loaded = Loaded::read(&spec)?;
        let design = loaded.synthesize()?;
        let trip = round_trip(&design, TOLERANCE)?;
        let leg = |l: hvvt_kinematics::roundtrip::Leg, disk: &str, held: &str| {
            format!(
                "{disk} {:.2e} mm at {disk} angle {:.1}° ({held} {:.1}°)",
                l.worst_mm, l.at_deg, l.held_deg
            )
        };
        let held = if loaded.is_static() {
            "control angle"
        } else {
            "eccentric angle"
        };
        let mut line = leg(trip.cam, "cam", held);
        if let Some(e) = trip.eccentric {
            line += &format!("; {}", leg(e, "eccentric", "cam angle"));
        }
        println!(
            "{}: round trip {line}; {} solves (tolerance {TOLERANCE:.0e} mm)",
            spec.display(),
            trip.solves
        );
    }
    Ok(())
}
