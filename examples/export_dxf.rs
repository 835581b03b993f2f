//! Synthesise a spec and write its EDM drawings (cam disc, eccentric disc, lever: DXF R12 and
//! SVG) into a directory, all files or none.
//!
//!     cargo run --example export_dxf [SPEC] [DIR]
//!     (defaults: profiles/opening-duration.toml, a temporary directory removed at the end)

use hvvt::spec::Loaded;
use hvvt_export::design_files::{drawings, DrawingSettings};
use hvvt_export::dxf::{DxfOptions, DxfVersion};
use hvvt_export::part::Keyway;
use hvvt_export::table::Outputs;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let spec = args.next().map_or_else(
        || PathBuf::from("profiles/opening-duration.toml"),
        PathBuf::from,
    );
    // Without DIR the files go into a temporary directory removed when the example ends
    // (nothing left behind); give DIR to keep them.
    let scratch = tempfile::tempdir()?;
    let dir = args
        .next()
        .map_or_else(|| scratch.path().to_path_buf(), PathBuf::from);
    let loaded = Loaded::read(&spec)?;
    let design = loaded.synthesize()?;
    let settings = DrawingSettings {
        design_id: loaded.design_id(),
        dxf: DxfOptions {
            version: DxfVersion::R12,
            polylines: false,
        },
        // 0.5 µm: inside the ±2 µm the shop holds.
        tolerance: 0.0005,
        point_spacing: None,
        cam_bore: Some(17.0),
        eccentric_bore: Some(17.0),
        // DIN 6885-1 from the bore: 5 × 2.3 mm for a 17 mm shaft.
        cam_keyway: Keyway::Din6885,
        eccentric_keyway: Keyway::Din6885,
        lever_bore: loaded.spec.lever.axle_bore_diameter,
        part_notes: Vec::new(),
        lever_body: Some(loaded.lever_body()),
    };
    let parts = drawings(&design, &settings)?;
    for line in &parts.fits {
        println!("{line}");
    }
    let mut out = Outputs::new();
    for (name, data) in parts.files {
        out.add(dir.join(name), data);
    }
    let written = out
        .commit()
        .map_err(|(p, e)| format!("{}: {e}", p.display()))?;
    println!("wrote {} files to {}:", written.len(), dir.display());
    for p in &written {
        let bytes = std::fs::metadata(p)?.len();
        println!(
            "  {:<24} {bytes:>9} bytes",
            p.file_name().unwrap_or_default().to_string_lossy()
        );
    }
    Ok(())
}
