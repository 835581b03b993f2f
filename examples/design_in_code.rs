//! Build a design from code, without a spec file: the reference layout with 4-5-6-7 flanks,
//! synthesised, and its derived values printed.
//!
//!     cargo run --example design_in_code

use hvvt_geometry::{Point, Vec2};
use hvvt_synthesis::law::Law;
use hvvt_synthesis::lift::{LiftCurve, Segment};
use hvvt_synthesis::{Design, DesignInput, Disk, LayoutInput, Rocker, Sense, Transfer};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // One event per disk: 93° 4-5-6-7 flanks around a 120° plateau (all angles in degrees of
    // the disk's own angle; the durations tile the revolution).
    let event = |name: &str| {
        LiftCurve::from_segments(
            name,
            9.0,
            &[
                Segment::Rise {
                    law: Law::Poly4567,
                    duration_deg: 93.0,
                    to_mm: None,
                },
                Segment::Plateau {
                    duration_deg: 120.0,
                },
                Segment::Fall {
                    law: Law::Poly4567,
                    duration_deg: 93.0,
                    to_mm: None,
                },
                Segment::Dwell { duration_deg: 54.0 },
            ],
        )
    };
    let layout = LayoutInput {
        cam: Disk {
            center: Point::new(-2.0, 53.0),
            sense: Sense::Ccw,
            base_radius: 16.0,
            max_lift: 8.0,
            roller_radius: 8.0,
        },
        eccentric: Disk {
            center: Point::new(45.182219831, 26.788342918),
            sense: Sense::Cw,
            base_radius: 16.0,
            // Derived from the zero-lift corners (eccentric_max_lift: None).
            max_lift: f64::NAN,
            roller_radius: 8.0,
        },
        eccentric_max_lift: None,
        p1: Point::new(22.0, 53.0),
        p2: Point::new(22.0, 33.0),
        guide_point: None,
        guide_center: None,
        guide_radius: None,
        rocker: Rocker {
            pivot: Point::new(0.0, 12.0),
            roller_center: Point::new(22.0, 8.0),
            roller_radius: 8.0,
            pad_center: Point::new(40.0, 0.0),
            pad_radius: 10.0,
        },
        valve_direction: Vec2::new(0.0, -1.0),
        valve_max_lift: 9.0,
        transfer: Transfer::Ramp { u_r: 0.1 },
        static_eccentric: None,
    };
    let design = Design::synthesize(&DesignInput {
        layout,
        cam_lift: event("cam")?,
        eccentric_lift: event("eccentric")?,
        step: 0.1f64.to_radians(),
        working_intervals: 400,
    })?;
    for d in &design.derivations {
        println!("{} = {:.6} {}", d.field, d.value, d.unit);
    }
    println!(
        "cam: {} pitch points, smallest convex pitch radius of curvature {:.3} mm",
        design.cam.samples.len(),
        design.cam.min_convex_pitch_radius.0
    );
    Ok(())
}
