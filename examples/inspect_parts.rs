//! The parts as made, checked before mounting: the cam disc's and the lever's drawings (as they
//! go to the EDM shop) read back, each registered to its nominal contour (the lever's working
//! curve about the guide point, in the lever frame), rebuilt to a pitch curve and simulated in
//! place of the synthesised parts, the cam alone and then cam and lever together; prints the
//! registrations and the worst lift deviations.
//!
//!     cargo run --example inspect_parts [SPEC]
//!     (default: profiles/opening-duration.toml)

use hvvt::spec::Loaded;
use hvvt_export::design_files::{drawings, DrawingSettings};
use hvvt_export::dxf::{DxfOptions, DxfVersion};
use hvvt_export::dxf_read::{outline, working_path};
use hvvt_export::part::Keyway;
use hvvt_export::shop::lever_registration_line;
use hvvt_kinematics::asmade::{as_made, lift_deviation, nominal_contour, register, register_lever};
use hvvt_kinematics::{Mechanism, RunOptions};
use hvvt_synthesis::lever_rebuild::{pitch_from_working, working_points, WorkingDatum};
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
        part_notes: Vec::new(),
        lever_body: Some(loaded.lever_body()),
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
    let made = as_made(&mech, Some(&pitch), None, None)?;
    for d in lift_deviation(&mech, &made, &[85.0, 120.0], &RunOptions::default())? {
        println!(
            "cam as made, phase {:.0}°: worst |Δlift| {:.3e} mm at cam angle {:.1}°",
            d.phase_deg, d.worst, d.at_cam_deg
        );
    }
    // The lever: its WORKING layer as points, those on the working curve registered about G.
    let (_, lever_dxf) = parts
        .files
        .iter()
        .find(|(name, _)| name == "lever.dxf")
        .ok_or("no lever.dxf among the drawings")?;
    let text = String::from_utf8(lever_dxf.clone())?;
    let points = working_path(&text)?.points(0.005, 200_000)?;
    let span = design.working.zero_lift_span(&design.layout)?;
    let datum = WorkingDatum::new(&design.working, span);
    let (on, left_out) = working_points(&points, &datum, 0.5);
    let reg = register_lever(&on, &datum, 1e-9)?;
    println!("{}", lever_registration_line(on.len(), left_out, &reg));
    let moved: Vec<_> = on.iter().map(|p| reg.motion.apply(*p)).collect();
    let lever = pitch_from_working(&moved, &datum, 0.005, 1e-9)?;
    let made = as_made(&mech, Some(&pitch), None, Some(&lever))?;
    for d in lift_deviation(&mech, &made, &[85.0, 120.0], &RunOptions::default())? {
        println!(
            "cam and lever as made, phase {:.0}°: worst |Δlift| {:.3e} mm at cam angle {:.1}°",
            d.phase_deg, d.worst, d.at_cam_deg
        );
    }
    Ok(())
}
