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

#[test]
fn export_writes_contour_points_at_the_chord_spacing_asked_for() {
    let d = tempfile::tempdir().unwrap();
    let spec = profile("opening-duration.toml");
    let o = hvvt(&[
        "synth",
        spec.to_str().unwrap(),
        "-o",
        d.path().to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let o = hvvt(&[
        "export",
        spec.to_str().unwrap(),
        "--dxf",
        d.path().join("dxf").to_str().unwrap(),
        "--point-spacing",
        "0.05",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = |p: std::path::PathBuf| -> Vec<(f64, f64)> {
        let mut r = csv::Reader::from_path(p).unwrap();
        r.records()
            .map(|rec| {
                let rec = rec.unwrap();
                (rec[0].parse().unwrap(), rec[1].parse().unwrap())
            })
            .collect()
    };
    let points = read(d.path().join("dxf/cam_points.csv"));
    // Independent truth: the contour CSV (synthesis samples every 0.1°, exact points on the
    // contour); every listed point lies on the polyline through them within its chord sag.
    let contour = read(d.path().join("cam_contour.csv"));
    let near = |p: (f64, f64)| -> f64 {
        (0..contour.len())
            .map(|k| {
                let (a, b) = (contour[k], contour[(k + 1) % contour.len()]);
                let (abx, aby, apx, apy) = (b.0 - a.0, b.1 - a.1, p.0 - a.0, p.1 - a.1);
                let t = ((apx * abx + apy * aby) / (abx * abx + aby * aby)).clamp(0.0, 1.0);
                (apx - t * abx).hypot(apy - t * aby)
            })
            .fold(f64::INFINITY, f64::min)
    };
    let worst = points.iter().map(|&p| near(p)).fold(0.0, f64::max);
    let mut chords: Vec<f64> = points
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .collect();
    let closing =
        (points[0].0 - points.last().unwrap().0).hypot(points[0].1 - points.last().unwrap().1);
    eprintln!(
        "cam points: {} at 0.05 mm, off the contour polyline by {worst:.2e} mm, closing chord {closing:.4} mm",
        points.len()
    );
    assert!(worst < 5e-5, "{worst}");
    assert!(closing <= 0.05 + 1e-9);
    chords.sort_by(f64::total_cmp);
    assert!((chords[0] - 0.05).abs() < 1e-9 && (chords[chords.len() - 1] - 0.05).abs() < 1e-9);
    for f in ["eccentric_points.csv", "working_curve_points.csv"] {
        assert!(d.path().join("dxf").join(f).is_file(), "{f}");
    }
    // A bad spacing is refused, nothing written.
    let bad = d.path().join("bad");
    let o = hvvt(&[
        "export",
        spec.to_str().unwrap(),
        "--dxf",
        bad.to_str().unwrap(),
        "--point-spacing=0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--point-spacing"));
    assert!(!bad.exists());
}

/// `profiles/exhaust-second-event.toml`: what its top says `hvvt check` finds — every default
/// limit passing (polynomial flanks: the main event within +70/−26, a regular disk under the
/// seating ramp), with the values it states, the main event unchanged within 1 µm, the second
/// event in the intake stroke once cut — pinned so that the statement stays true.
#[test]
fn exhaust_second_event_check_is_what_its_top_says() {
    let o = hvvt(&[
        "check",
        profile("exhaust-second-event.toml").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v["limits"].as_array().unwrap();
    // 14 and the drawn lever body's two clearance rows (docs/lever.md).
    assert_eq!(rows.len(), 16);
    assert!(rows.iter().all(|r| r["pass"].as_bool().unwrap()));
    let value = |name: &str| {
        let r = rows.iter().find(|r| r["name"] == name).unwrap();
        r["value"].as_f64().unwrap()
    };
    for (name, want) in [
        ("acc_max", 67.5931),
        ("acc_min", -25.4918),
        ("jerk_max", 777.569),
        ("cam.undercut", 9.11095),
        ("eccentric.undercut", 10.2729),
        ("pressure_angle.cam", 28.5770),
        ("pressure_angle.eccentric", 29.1906),
        ("pressure_angle.rocker", 25.7021),
    ] {
        let got = value(name);
        assert!(
            (got - want).abs() <= 1e-3 * want.abs(),
            "{name}: {got} vs {want}"
        );
    }
    assert!(value("main_event.unchanged") < 1e-3);
    // Engine timing: the main event from 191.7 degCA before TDC to 5.7 after it at every phase;
    // the second event at full lift at phase 34°, closing in the intake stroke from 60° on.
    for run in v["events"].as_array().unwrap() {
        let main = &run["events"][0];
        assert!((main["opening_crank_atdc_deg"].as_f64().unwrap() + 191.74).abs() < 0.01);
        assert!((main["closing_crank_atdc_deg"].as_f64().unwrap() - 5.74).abs() < 0.01);
        let phase = run["phase_deg"].as_f64().unwrap();
        if phase == 34.0 {
            let lift = run["events"][1]["max_lift_mm"].as_f64().unwrap();
            assert!((lift - 2.0).abs() < 1e-3, "phase {phase}: {lift}");
        }
        if phase == 80.0 {
            assert_eq!(run["events"][1]["strokes"], "intake");
        }
    }
}

/// `profiles/second-event.toml`: the seven limits its top says it trades, with their values,
/// and nothing else failing.
#[test]
fn second_event_check_is_what_its_top_says() {
    let o = hvvt(&[
        "check",
        profile("second-event.toml").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v["limits"].as_array().unwrap();
    // 23 and the drawn lever body's two clearance rows (docs/lever.md).
    assert_eq!(rows.len(), 25);
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| !r["pass"].as_bool().unwrap())
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    let traded = [
        ("acc_max", 1268.95),
        ("acc_min", -197.970),
        ("jerk_max", 5.9348e4),
        ("pressure_angle.cam", 31.7728),
        ("pressure_angle.eccentric", 34.2915),
        ("stress.cam", 2469.72),
        ("stress.eccentric", 2065.92),
    ];
    assert_eq!(failed, traded.map(|t| t.0));
    for (name, want) in traded {
        let r = rows.iter().find(|r| r["name"] == name).unwrap();
        let got = r["value"].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-3 * want.abs(),
            "{name}: {got} vs {want}"
        );
    }
}

#[test]
fn a_closed_stdout_ends_the_output_without_a_panic() {
    // `hvvt check … | head -1`: the reader goes away before the table is written. The command
    // used to panic in `println!` ("failed printing to stdout: Broken pipe", exit 101); now
    // the rest of the output is dropped and the check's own exit code stands (1 here: the
    // second-event profile trades limits).
    use std::process::{Command, Stdio};
    for (spec, code) in [("opening-duration.toml", 0), ("second-event.toml", 1)] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_hvvt"))
            .args(["check", crate::profile(spec).to_str().unwrap(), "--json"])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("hvvt runs");
        // Close the read end before the command has printed anything.
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("hvvt ends");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{spec}: {err}");
        assert_eq!(out.status.code(), Some(code), "{spec}: {err}");
    }
}

/// `hvvt report … -o /dev/null` run as root replaced the device node with a regular file (the
/// all-or-nothing writer renames a staged file over its target), and every later `> /dev/null`
/// on the machine wrote into that file: cargo's target-info probe read it as its source and CI
/// failed. A device, pipe or socket where an output goes is now refused, exit 2, and kept; a
/// Unix socket stands in for the device here.
#[cfg(unix)]
#[test]
fn an_output_onto_a_device_pipe_or_socket_is_refused_and_the_node_kept() {
    use std::os::unix::fs::FileTypeExt;
    let d = tempfile::tempdir().unwrap();
    let sock = d.path().join("report.html");
    let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
    let o = hvvt(&[
        "report",
        profile("opening-duration.toml").to_str().unwrap(),
        "-o",
        sock.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("not a regular file"), "{err}");
    assert!(std::fs::symlink_metadata(&sock)
        .unwrap()
        .file_type()
        .is_socket());
}
