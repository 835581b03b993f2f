//! The second-event strategy from Rust: the phase windows of a design (where the main event
//! stays unchanged, where the second event runs from full lift to zero), then the events of
//! one run inside the window with their crank angles from gas-exchange TDC.
//!
//!     cargo run --example second_event [SPEC]     (default: profiles/second-event.toml)

use hvvt::spec::Loaded;
use hvvt_kinematics::{
    from_main, phase_windows, EngineTiming, Mechanism, Run, RunOptions, Side, WindowOptions,
};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = std::env::args().nth(1).map_or_else(
        || PathBuf::from("profiles/second-event.toml"),
        PathBuf::from,
    );
    let loaded = Loaded::read(&spec)?;
    let design = loaded.synthesize()?;
    let mech = Mechanism::from_design(&design);
    let run = RunOptions {
        event: design.event_window(),
        ..RunOptions::default()
    };
    // Search 50°..130° in 5° steps; edges to 0.01°, lifts to 1 µm.
    let w = phase_windows(
        &mech,
        &WindowOptions {
            range_deg: (50.0, 130.0),
            coarse_step_deg: 5.0,
            tolerance_deg: 0.01,
            reference_deg: 50.0,
            main_tolerance_mm: 0.001,
            lift_tolerance_mm: 0.001,
            unwanted_limit_mm: 0.01,
            run,
        },
    )?;
    println!(
        "main event unchanged within 1 µm over phase {:.2}°..{:.2}°",
        w.main.from_deg, w.main.to_deg
    );
    for e in &w.others {
        println!(
            "event at cam {:.1}°..{:.1}°: full {:.3} mm up to phase {:.2}°, zero from {:.2}°",
            e.region_deg.0, e.region_deg.1, e.full_lift_mm, e.full_deg, e.zero_deg
        );
    }
    // One run in the middle of the second event's window, events with engine timing (an
    // exhaust shaft whose gas-exchange TDC is at cam 120°).
    let timing = EngineTiming {
        tdc_cam_deg: 120.0,
        timing_lift: None,
        side: Side::Exhaust,
    };
    let mid = w
        .others
        .first()
        .map_or(w.main.from_deg, |e| 0.5 * (e.full_deg + e.zero_deg));
    let r = Run::simulate(&mech, mid.to_radians(), &run)?;
    for (k, e) in from_main(&r.events).iter().enumerate() {
        let (open, close) = timing.event_crank_deg(e);
        println!(
            "phase {mid:.2}°, event {}: {:.3} mm, {:.1} degCA, {open:.1}..{close:.1} degCA from TDC{}",
            k + 1,
            e.max_lift,
            e.duration_degca,
            if timing.in_intake_stroke(e) { " (intake stroke)" } else { "" }
        );
    }
    Ok(())
}
