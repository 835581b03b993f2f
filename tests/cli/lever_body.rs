//! The lever body end to end: `export` draws it, the drawing read back gives the mass
//! properties `loads` uses when the spec has no `[loads.lever]` (and says so), and a spec
//! with `[loads.lever]` keeps its hand-typed figures.

use crate::{hvvt, variant};
use hvvt_export::dxf_read::outline;

const LEVER: &str =
    "[loads.lever]                  # intermediate lever with both rollers and axles
mass = 0.12                    # kg
centroid = [22.0, 36.0]        # mm
inertia = 25.0                 # kg·mm² about the centroid
";

/// The "lever mass … kg, centroid (x, y) mm, inertia … kg·mm² about it: from …" line.
fn lever_line(stderr: &[u8]) -> String {
    String::from_utf8_lossy(stderr)
        .lines()
        .find(|l| l.starts_with("lever mass "))
        .expect("loads says where the lever's mass comes from")
        .to_string()
}

fn numbers(line: &str) -> Vec<f64> {
    line.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .filter_map(|t| t.parse().ok())
        .collect()
}

/// Area and centroid of a closed polygon (shoelace).
fn shoelace(p: &[hvvt_geometry::Point]) -> (f64, f64, f64) {
    let (mut a, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let (u, v) = (p[i], p[(i + 1) % p.len()]);
        let c = u.x * v.y - v.x * u.y;
        a += 0.5 * c;
        sx += c * (u.x + v.x) / 6.0;
        sy += c * (u.y + v.y) / 6.0;
    }
    (a, sx, sy)
}

#[test]
fn loads_take_the_mass_of_the_drawn_body_unless_the_spec_types_it() {
    let dir = tempfile::tempdir().unwrap();
    let spec = variant(dir.path(), LEVER, "");
    let s = spec.to_string_lossy().into_owned();
    let out = dir.path().join("out");
    let o = hvvt(&["loads", &s, "-o", &out.to_string_lossy()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let line = lever_line(&o.stderr);
    assert!(line.contains("from the lever body"), "{line}");
    let n = numbers(&line);
    let (mass, cx, cy) = (n[0], n[1], n[2]);

    // Second method: the drawing read back, its outline sampled as a polygon, the two Ø6
    // bores taken out; plate 10 mm steel plus two solid rollers r 8 × 8 mm at the axles.
    let dxf = dir.path().join("dxf");
    let e = hvvt(&["export", &s, "--dxf", &dxf.to_string_lossy()]);
    assert_eq!(e.status.code(), Some(0));
    let text = std::fs::read_to_string(dxf.join("lever.dxf")).unwrap();
    let pts = outline(&text).unwrap().points(0.005, 1_000_000).unwrap();
    let (a, sx, sy) = shoelace(&pts);
    // Counter-clockwise or not, the region's integrals share the area's sign.
    let k = a.signum();
    let (a, sx, sy) = (k * a, k * sx, k * sy);
    let hole = std::f64::consts::PI * 9.0;
    let rho_t = 7850e-9 * 10.0;
    let plate = rho_t * (a - 2.0 * hole);
    let roller = 7850e-9 * std::f64::consts::PI * 64.0 * 8.0;
    let m = plate + 2.0 * roller;
    assert!((m - mass).abs() < 1e-4 * m, "drawn {m} kg, loads {mass} kg");
    // First moments: outline minus bores at (22, 53) and (22, 33), rollers at the same axles.
    let gx = (rho_t * (sx - hole * 44.0) + roller * 44.0) / m;
    let gy = (rho_t * (sy - hole * 86.0) + roller * 86.0) / m;
    assert!(
        (gx - cx).abs() < 2e-3 && (gy - cy).abs() < 2e-3,
        "({gx}, {gy}) vs ({cx}, {cy})"
    );

    // With [loads.lever] the hand-typed figures stay.
    let o = hvvt(&[
        "loads",
        &crate::profile("opening-duration.toml").to_string_lossy(),
        "-o",
        &dir.path().join("out2").to_string_lossy(),
    ]);
    let line = lever_line(&o.stderr);
    assert!(
        line.contains("0.120000 kg") && line.contains("from [loads.lever]"),
        "{line}"
    );
}

#[test]
fn body_rows_hold_their_closed_form_and_bad_body_fields_are_located() {
    // At full lift the roller touches the working contour's end; the flank begins after the
    // straight runout, √(r3² + runout²) − r3 from the roller: 0.944 mm for 8 mm and 4 mm.
    let spec = crate::profile("opening-duration.toml");
    let o = hvvt(&["check", &spec.to_string_lossy(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let row = |name: &str| {
        v["limits"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"] == name)
            .unwrap_or_else(|| panic!("no row {name}"))
            .clone()
    };
    let gap = row("clearance.rocker_roller_lever_body")["value"]
        .as_f64()
        .unwrap();
    let want = (64.0f64 + 16.0).sqrt() - 8.0;
    assert!((gap - want).abs() < 1e-6, "{gap} vs {want}");
    assert!(
        row("clearance.cam_shaft_lever_body")["value"]
            .as_f64()
            .unwrap()
            > 0.5
    );

    let dir = tempfile::tempdir().unwrap();
    for (to, field) in [
        ("wall = -1.0\n", "lever.wall"),
        ("fillet = nan\n", "lever.fillet"),
        ("density = 1e9\n", "lever.density"),
        // Bosses so large that they swallow the working contour: no simple outline.
        ("wall = 40.0\n", "lever.wall"),
    ] {
        let spec = variant(
            dir.path(),
            "eccentric_roller = [22.0, 33.0] # P2",
            &format!("{to}eccentric_roller = [22.0, 33.0] # P2"),
        );
        let out = dir.path().join("x");
        let o = hvvt(&[
            "synth",
            &spec.to_string_lossy(),
            "-o",
            &out.to_string_lossy(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(field), "{to}: {err}");
        assert!(!out.exists(), "{to}: partial output");
    }
}
