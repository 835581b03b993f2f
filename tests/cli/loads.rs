//! `hvvt loads` end to end, its JSON, located `[loads]` errors, and the load rows of
//! `hvvt check` on the reference and on the two load fixtures.

use crate::{hvvt, profile, root, variant};

fn fixture(name: &str) -> String {
    root()
        .join("tests/fixtures")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn check_json(spec: &str) -> (Option<i32>, serde_json::Value) {
    let out = hvvt(&["check", spec, "--json"]);
    let v = serde_json::from_slice(&out.stdout).expect("check --json is JSON");
    (out.status.code(), v)
}

fn row<'a>(v: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == name)
        .unwrap_or_else(|| panic!("no row {name}"))
}

fn failing(v: &serde_json::Value) -> Vec<String> {
    v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| l["pass"] == false)
        .map(|l| l["name"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn loads_command_prints_the_summary_and_writes_every_run() {
    let dir = tempfile::tempdir().unwrap();
    let spec = profile("opening-duration.toml");
    let out = hvvt(&[
        "loads",
        spec.to_str().unwrap(),
        "--phase",
        "65:115:50",
        "--rpm",
        "1000:2500:1500",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    // The README's figures: limit speed of phase 115°, set by the eccentric roller.
    assert!(
        text.contains("limit speed 2756.2 cam rpm (5512 engine rpm): the eccentric contact"),
        "{text}"
    );
    assert!(text.contains("wrote 6 files"), "{text}");
    for name in [
        "loads_phase_65.0_rpm_1000.csv",
        "loads_phase_115.0_rpm_2500.csv",
        "loads.json",
        "loads.txt",
    ] {
        assert!(dir.path().join(name).exists(), "{name}");
    }
    let csv = std::fs::read_to_string(dir.path().join("loads_phase_65.0_rpm_2500.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "cam_angle_deg",
        "pad_n",
        "cam_n",
        "eccentric_n",
        "rocker_n",
        "guide_n",
        "lever_spring_1",
        "stress_eccentric_mpa",
        "cam_torque_nm",
        "total_torque_nm",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
    assert_eq!(csv.lines().count(), 3601);
}

#[test]
fn loads_json_has_every_figure() {
    let dir = tempfile::tempdir().unwrap();
    let spec = profile("opening-duration.toml");
    let out = hvvt(&[
        "loads",
        spec.to_str().unwrap(),
        "--phase",
        "65",
        "--json",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["sweep"], "phase");
    assert_eq!(v["eccentric_rotates"], true);
    let lim = v["limit"]["rpm"].as_f64().unwrap();
    assert!((lim - 2767.0).abs() < 1.0, "{lim}");
    assert_eq!(v["limit"]["contact"], "eccentric");
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1, "default speed: the top of loads.speed");
    let r = &runs[0];
    assert_eq!(r["rpm"], 2500.0);
    for c in ["pad", "cam", "eccentric", "rocker", "guide"] {
        assert!(r["min_force"][c]["value"].is_number(), "{c}");
    }
    for c in ["cam", "eccentric", "rocker", "pad"] {
        let p = r["max_stress"][c]["value"].as_f64().unwrap();
        assert!(p > 300.0 && p < 1500.0, "{c}: {p}");
    }
    for s in ["cam", "eccentric", "total"] {
        assert!(r["torque"][s]["mean"].is_number(), "{s}");
        assert!(r["torque"][s]["max"]["at_deg"].is_number(), "{s}");
    }
    // Friction is the only mean drive torque (the frictionless mean vanishes, docs/loads.md).
    let fr = r["torque"]["total"]["mean"].as_f64().unwrap();
    assert!(fr > 0.1 && fr < 0.3, "{fr}");
    assert!(r["separation"].is_null());
    let cb = r["coil_bind_margin_mm"].as_f64().unwrap();
    assert!((cb - 3.0).abs() < 1e-9, "{cb}");
}

#[test]
fn bad_loads_fields_are_located_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let outdir = dir.path().join("out");
    for (from, to, want) in [
        (
            "valve_mass = 0.045",
            "valve_mass = -0.045",
            ":143:14: loads.valve.valve_mass: must be finite, > 0 and at most 1e6 kg",
        ),
        (
            "preload = -200.0, rate = 8.0",
            "preload = -200.0, rate = -8.0",
            "loads.lever_springs[1].rate: must be finite, ≥ 0 and at most 1e6 N/mm",
        ),
        (
            "pad = 6.0",
            "pad = 0.0",
            "loads.widths.pad: must be a contact width of 0.01 mm",
        ),
        (
            "speed = [500.0, 2500.0]",
            "speed = [2500.0, 500.0]",
            "loads.speed: [2500, 500] must be a finite range",
        ),
        (
            "stress_pad = 1500.0",
            "stress_pad = nan",
            "loads.limits.stress_pad: must be a positive stress in MPa",
        ),
        (
            "min_force = 50.0",
            "min_force = -1.0",
            "loads.limits.min_force: must be finite, ≥ 0 and at most 1e6 N",
        ),
        (
            "spring = { preload = 250.0, rate = 30.0 }",
            "spring = { preload = 250.0 }",
            "loads.valve.spring.preload: needs rate",
        ),
        (
            "[loads.widths]",
            "[loads.widths]\nroller = 3.0",
            "unknown field `roller`",
        ),
    ] {
        let spec = variant(dir.path(), from, to);
        for cmd in ["loads", "check"] {
            let out = if cmd == "loads" {
                hvvt(&[cmd, spec.to_str().unwrap(), "-o", outdir.to_str().unwrap()])
            } else {
                hvvt(&[cmd, spec.to_str().unwrap()])
            };
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd} {to}: {err}");
            assert!(err.contains(want), "{cmd} {to}: {err}");
            assert!(err.contains("variant.toml:"), "{err}");
        }
        assert!(!outdir.exists(), "nothing written for {to}");
    }
}

#[test]
fn a_spec_without_loads_is_refused_by_loads_and_checked_without_load_rows() {
    let spec = fixture("check-acc-max.toml");
    let out = hvvt(&["loads", &spec]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no [loads] section"));
    let (_, v) = check_json(&spec);
    assert!(v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .all(|l| !l["name"].as_str().unwrap().starts_with("stress.")));
}

#[test]
fn reference_passes_the_load_rows() {
    let (code, v) = check_json(profile("opening-duration.toml").to_str().unwrap());
    assert_eq!(code, Some(0), "{:?}", failing(&v));
    for name in [
        "stress.cam",
        "stress.eccentric",
        "stress.rocker",
        "stress.pad",
        "min_force.pad",
        "min_force.cam",
        "min_force.eccentric",
        "min_force.rocker",
        "limit_speed",
        "coil_bind",
    ] {
        assert_eq!(row(&v, name)["pass"], true, "{name}");
    }
    let lim = row(&v, "limit_speed");
    assert!(
        (lim["value"].as_f64().unwrap() - 2756.2248).abs() < 1e-3,
        "{lim}"
    );
    assert_eq!(lim["limit"], 2500.0);
    assert!(lim["where"].as_str().unwrap().contains("eccentric contact"));
    let st = row(&v, "stress.eccentric");
    assert!(
        (st["value"].as_f64().unwrap() - 1166.95).abs() < 0.01,
        "{st}"
    );
    assert!(st["where"].as_str().unwrap().ends_with("2500 rpm"));
}

#[test]
fn load_fixtures_fail_their_limits() {
    let (code, v) = check_json(&fixture("loads-separation.toml"));
    assert_eq!(code, Some(1));
    assert_eq!(failing(&v), ["min_force.eccentric", "limit_speed"]);
    let lim = row(&v, "limit_speed")["value"].as_f64().unwrap();
    assert!((lim - 2756.2248).abs() < 1e-3, "separates at {lim}");
    assert!(row(&v, "min_force.eccentric")["where"]
        .as_str()
        .unwrap()
        .ends_with("3000 rpm"));
    let (code, v) = check_json(&fixture("loads-stress.toml"));
    assert_eq!(code, Some(1));
    assert_eq!(failing(&v), ["stress.eccentric"]);
    let p = row(&v, "stress.eccentric")["value"].as_f64().unwrap();
    assert!((p - 1166.9549 * (8.0f64 / 3.0).sqrt()).abs() < 0.01, "{p}");
}

#[test]
fn compare_prints_the_drive_torque_ratio() {
    let dir = tempfile::tempdir().unwrap();
    let out = hvvt(&[
        "compare",
        profile("opening-duration.toml").to_str().unwrap(),
        profile("univalve.toml").to_str().unwrap(),
        "-o",
        dir.path().to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let t = &v["drive_torque"];
    assert_eq!(t["rpm"], 2500.0);
    let r = t["ratio_mean_b_over_a"].as_f64().unwrap();
    assert!(
        r > 0.0 && r < 1.0,
        "UniValve draws less friction torque: {r}"
    );
}
