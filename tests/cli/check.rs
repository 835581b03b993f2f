//! `hvvt check`: every fixture built to violate a limit makes it exit 1 and name that limit;
//! the passing fixture exits 0. (The reference profile itself fails acc_min and the pressure
//! angles: see tests/fixtures/check-pass.toml for the design that passes.)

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
fn passing_fixture_exits_zero() {
    let out = hvvt(&["check", &fixture("check-pass.toml")]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(text.contains("all 13 limits hold"), "{text}");
    let json = hvvt(&["check", &fixture("check-pass.toml"), "--json"]);
    assert_eq!(json.status.code(), Some(0));
    assert!(failing(&json).is_empty());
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

#[test]
fn reference_profile_reports_what_it_fails() {
    // Honest state of the reference: symmetric 60° 4-5-6-7 flanks give −61.7 mm/rad² against
    // the −26 limit, and its layout's pressure angles exceed the default limits.
    let out = hvvt(&[
        "check",
        profile("opening-duration.toml").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let acc_min = v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == "acc_min")
        .unwrap();
    assert!((acc_min["value"].as_f64().unwrap() + 61.66).abs() < 0.05);
    assert!(acc_min["where"].as_str().unwrap().contains("phase"));
    assert_eq!(v["phases_deg"].as_array().unwrap().len(), 9);
}
