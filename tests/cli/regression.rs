//! End-to-end runs of the binary, pinned to figures measured on the reference design.

use crate::{hvvt, profile};

#[test]
fn simulate_json_has_the_documented_shape_and_figures() {
    let d = tempfile::tempdir().unwrap();
    let o = hvvt(&[
        "simulate",
        profile("opening-duration.toml").to_str().unwrap(),
        "--phase",
        "80:140:30",
        "-o",
        d.path().to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let phases = v["phases"].as_array().unwrap();
    assert_eq!(phases.len(), 3);
    for (p, want_phase, want_duration) in
        [(0, 80.0, 348.178), (1, 110.0, 288.178), (2, 140.0, 228.178)]
    {
        let x = &phases[p];
        assert_eq!(x["phase_deg"].as_f64().unwrap(), want_phase);
        assert!((x["max_lift_mm"].as_f64().unwrap() - 9.0).abs() < 1e-6);
        assert!(
            (x["duration_degca"].as_f64().unwrap() - want_duration).abs() < 0.01,
            "{x}"
        );
        for k in [
            "acc_max_mm_per_rad2",
            "acc_min_mm_per_rad2",
            "unwanted_lift_mm",
        ] {
            assert!(x[k].is_number(), "{k} in {x}");
        }
    }
    // One CSV per phase with the documented columns.
    let csv = std::fs::read_to_string(d.path().join("lift_phase_110.0.csv")).unwrap();
    assert!(csv.starts_with("cam_angle_deg,crank_angle_deg,lift_mm,velocity_mm_per_rad,acceleration_mm_per_rad2,jerk_mm_per_rad3\n"));
    assert_eq!(csv.lines().count(), 3601);
}

#[test]
fn demo_writes_every_output() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path().join("demo");
    let o = hvvt(&["demo", "-o", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "cam_contour.csv",
        "eccentric_contour.csv",
        "working_curve.csv",
        "cam_input.csv",
        "eccentric_input.csv",
        "layout.json",
        "summary.json",
        "lift_phase_65.0.csv",
        "lift_phase_140.0.csv",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let layout: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("layout.json")).unwrap()).unwrap();
    assert_eq!(layout["conventions"]["phase"], "theta_e = theta + phase");
    let h2 = layout["eccentric"]["max_lift_mm"].as_f64().unwrap();
    assert!((h2 - 4.334_130_94).abs() < 1e-6, "H2 = {h2}");
    // No temporary files are left behind.
    for e in std::fs::read_dir(&dir).unwrap() {
        let n = e.unwrap().file_name();
        assert!(!n.to_string_lossy().starts_with(".hvvt-"), "{n:?}");
    }
}

#[test]
fn cam_contour_is_the_pitch_curve_offset_by_the_roller_radius() {
    // Independent check of the written contour: every contour point lies exactly r1 inside its
    // pitch point along the written normal, and the base circle has radius R_c0.
    let d = tempfile::tempdir().unwrap();
    let o = hvvt(&[
        "synth",
        profile("opening-duration.toml").to_str().unwrap(),
        "-o",
        d.path().to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let mut r = csv::Reader::from_path(d.path().join("cam_contour.csv")).unwrap();
    let mut min_r = f64::INFINITY;
    for rec in r.records() {
        let rec = rec.unwrap();
        let f = |i: usize| rec[i].parse::<f64>().unwrap();
        let (x, y, px, py, nx, ny) = (f(0), f(1), f(4), f(5), f(6), f(7));
        assert!(((px - x) - 8.0 * nx).abs() < 1e-9 && ((py - y) - 8.0 * ny).abs() < 1e-9);
        min_r = min_r.min(x.hypot(y));
    }
    assert!((min_r - 16.0).abs() < 1e-6, "base circle radius {min_r}");
}
