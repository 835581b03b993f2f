//! The parts as made, checked before mounting: the cam disc's drawing (as it goes to the EDM
//! shop) read back, registered to the nominal contour, rebuilt to a pitch curve and simulated
//! in place of the synthesised cam; prints the registration and the worst lift deviation.
//!
//!     cargo run --example inspect_parts [SPEC]
//!     (default: profiles/opening-duration.toml)

use hvvt::spec::Loaded;
use hvvt_export::design_files::{drawings, DrawingSettings};
use hvvt_export::dxf::{DxfOptions, DxfVersion};
use hvvt_export::dxf_read::outline;
use hvvt_export::part::Keyway;
use hvvt_kinematics::asmade::{as_made, lift_deviation, nominal_contour, register};
use hvvt_kinematics::{Mechanism, RunOptions};
use hvvt_synthesis::rebuild::pitch_from_contour;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "profiles/opening-duration.toml".into());
    let loaded = Loaded::read(std::path::Path::new(&spec))?;
    let design = loaded.synthesize()?;
    let settings = DrawingSettings {
        design_id: loaded.design_id(),
        dxf: DxfOptions {
            version: DxfVersion::R12,
            polylines: false,
        },
        tolerance: 0.0005,
        point_spacing: None,
        cam_bore: Some(17.0),
        eccentric_bore: Some(17.0),
        cam_keyway: Keyway::Din6885,
        eccentric_keyway: Keyway::Din6885,
        lever_bore: loaded.spec.lever.axle_bore_diameter,
    };
    let parts = drawings(&design, &settings)?;
    let (_, cam_dxf) = parts
        .files
        .iter()
        .find(|(name, _)| name == "cam_disc.dxf")
        .ok_or("no cam_disc.dxf among the drawings")?;
    let text = String::from_utf8(cam_dxf.clone())?;
    // The drawing's CONTOUR as points 5 µm apart, as `hvvt inspect` takes it.
    let points = outline(&text)?.points(0.005, 200_000)?;
    let r = design.cam.roller_radius;
    let nominal = nominal_contour(&design.cam.pitch, r, 36_000)?;
    let reg = register(&points, &nominal, 1e-9)?;
    println!(
        "cam: {} points, registration {:+.3e}° / ({:+.3e}, {:+.3e}) mm, residual RMS {:.3e} mm",
        points.len(),
        reg.motion.rot.angle().to_degrees(),
        reg.motion.trans.x,
        reg.motion.trans.y,
        reg.rms
    );
    let moved: Vec<_> = points.iter().map(|p| reg.motion.apply(*p)).collect();
    let pitch = pitch_from_contour(&moved, r, 36_000)?;
    let mech = Mechanism::from_design(&design);
    let made = as_made(&mech, Some(&pitch), None)?;
    for d in lift_deviation(&mech, &made, &[85.0, 120.0], &RunOptions::default())? {
        println!(
            "phase {:.0}°: worst |Δlift| {:.3e} mm at cam angle {:.1}°",
            d.phase_deg, d.worst, d.at_cam_deg
        );
    }
    Ok(())
}
