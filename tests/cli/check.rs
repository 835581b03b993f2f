//! `hvvt check`: every fixture built to violate a limit makes it exit 1 and name that limit;
//! the reference profile passes every default limit.

use crate::{hvvt, profile, root};

fn fixture(name: &str) -> String {
    root()
        .join("tests/fixtures")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn failing(out: &std::process::Output) -> Vec<String> {
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("check --json is JSON");
    v["limits"]
        .as_array()
        .expect("limits array")
        .iter()
        .filter(|l| l["pass"] == false)
        .map(|l| l["name"].as_str().expect("name").to_string())
        .collect()
}

#[test]
fn reference_profile_passes_every_limit() {
    let spec = profile("opening-duration.toml");
    let out = hvvt(&["check", spec.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    // 25 rows and the drawn lever body's two: the rocker roller, the cam shaft (the eccentric
    // shaft cannot share the body's plane: docs/lever.md).
    assert!(text.contains("all 27 limits hold"), "{text}");
    assert!(text.contains("clearance.cam_lever"), "{text}");
    assert!(
        text.contains("clearance.rocker_roller_lever_body"),
        "{text}"
    );
    assert!(text.contains("clearance.cam_shaft_lever_body"), "{text}");
    assert!(
        !text.contains("clearance.eccentric_shaft_lever_body"),
        "{text}"
    );
    let json = hvvt(&["check", spec.to_str().unwrap(), "--json"]);
    assert_eq!(json.status.code(), Some(0));
    assert!(failing(&json).is_empty());
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["phases_deg"].as_array().unwrap().len(), 16);
    // The binding limit of the reference is acc_min: its flanks were optimised for -25.9.
    let acc_min = v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == "acc_min")
        .unwrap();
    assert!(
        (acc_min["value"].as_f64().unwrap() + 25.9).abs() < 1e-3,
        "{acc_min}"
    );
    assert!(acc_min["where"].as_str().unwrap().contains("phase"));
}

#[test]
fn each_violating_fixture_names_its_limit() {
    for (file, limit) in [
        ("check-acc-max.toml", "acc_max"),
        ("check-acc-min.toml", "acc_min"),
        ("check-jerk.toml", "jerk_max"),
        ("check-unwanted-lift.toml", "unwanted_lift"),
        ("check-undercut.toml", "cam.undercut"),
        ("check-concave.toml", "working_curve.concave"),
        ("check-pressure-angle.toml", "pressure_angle.rocker"),
        ("check-pressure-angle.toml", "pressure_angle.eccentric"),
        ("check-clearance.toml", "clearance.cam_lever"),
    ] {
        let out = hvvt(&["check", &fixture(file)]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(1), "{file}: {text}");
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{limit} ")))
            .unwrap_or_else(|| panic!("{file}: no row {limit}: {text}"));
        assert!(line.ends_with("FAIL"), "{file}: {line}");
        let json = hvvt(&["check", &fixture(file), "--json"]);
        assert_eq!(json.status.code(), Some(1), "{file}");
        assert!(failing(&json).iter().any(|n| n == limit), "{file}");
    }
}

/// Distance from `p` to the segment `a`–`b`.
fn to_segment(p: hvvt_geometry::Point, a: hvvt_geometry::Point, b: hvvt_geometry::Point) -> f64 {
    let (ab, ap) = (b - a, p - a);
    let t = (ap.dot(ab) / ab.dot(ab)).clamp(0.0, 1.0);
    (ap - ab * t).length()
}

#[test]
fn clearance_matches_a_brute_force_polygon_distance() {
    // Second method for the parry2d figure: vertex-to-segment distances both ways (exact for
    // two polygons that do not cross), at every 0.1° of cam at the phase the check names.
    let out = hvvt(&[
        "check",
        profile("opening-duration.toml").to_str().unwrap(),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let row = v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == "clearance.cam_lever")
        .unwrap()
        .clone();
    let reported = row["value"].as_f64().unwrap();
    // "cam angle 26.1°, phase 75.0°": the phase the check names.
    let at = row["where"].as_str().unwrap();
    let phase: f64 = at
        .split("phase ")
        .nth(1)
        .and_then(|p| p.trim_end_matches('°').parse().ok())
        .unwrap_or_else(|| panic!("no phase in {at}"));
    let (design, mech) = crate::reference();
    let loaded = hvvt::spec::Loaded::read(&profile("opening-duration.toml")).unwrap();
    let body = loaded.outlines().lever.unwrap();
    let cam: Vec<_> = design
        .cam
        .samples
        .iter()
        .step_by(5)
        .map(|s| design.cam.contour_point(s.psi))
        .collect();
    let sweep =
        hvvt_kinematics::analysis::sweep(mech, phase.to_radians(), 0.1f64.to_radians()).unwrap();
    let l = &mech.layout;
    let mut brute = f64::INFINITY;
    for (&theta, state) in sweep.cam_angle.iter().zip(&sweep.states) {
        let turn = l.cam.sense.sign() * theta;
        let disk: Vec<_> = cam
            .iter()
            .map(|p| l.cam.center + p.to_vec2().rotate(turn))
            .collect();
        let b: Vec<_> = body.iter().map(|&p| state.pose.apply(p)).collect();
        for (poly, other) in [(&disk, &b), (&b, &disk)] {
            for &p in poly.iter() {
                for k in 0..other.len() {
                    brute = brute.min(to_segment(p, other[k], other[(k + 1) % other.len()]));
                }
            }
        }
    }
    eprintln!("clearance cam/lever: check {reported:.6} mm, brute force {brute:.6} mm");
    assert!((reported - brute).abs() < 1e-6, "{reported} vs {brute}");
}
