//! `hvvt dynamics` end to end on the reference and the weak-spring fixture, the dynamics rows
//! of `hvvt check` (only with a `[dynamics]` section), and located `[dynamics]` errors.

use crate::{hvvt, profile, root};
use std::path::{Path, PathBuf};

fn reference() -> String {
    profile("opening-duration.toml")
        .to_string_lossy()
        .into_owned()
}

fn weak() -> String {
    root()
        .join("tests/fixtures/dynamics-weak-spring.toml")
        .to_string_lossy()
        .into_owned()
}

/// The reference with `section` appended, in `dir`.
fn with_section(dir: &Path, section: &str) -> PathBuf {
    let src = std::fs::read_to_string(profile("opening-duration.toml")).unwrap();
    let p = dir.join("variant.toml");
    std::fs::write(&p, format!("{src}\n{section}")).unwrap();
    p
}

fn json_runs(args: &[&str]) -> Vec<serde_json::Value> {
    let out = hvvt(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    v["runs"].as_array().unwrap().clone()
}

fn check(spec: &str) -> (Option<i32>, serde_json::Value) {
    let out = hvvt(&["check", spec, "--json"]);
    (
        out.status.code(),
        serde_json::from_slice(&out.stdout).expect("check --json is JSON"),
    )
}

fn rows(v: &serde_json::Value) -> Vec<&serde_json::Value> {
    v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["name"].as_str().unwrap().starts_with("dynamics."))
        .collect()
}

#[test]
fn reference_follows_its_cam_and_seats_within_the_limits_to_its_top_speed() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    let runs = json_runs(&[
        "dynamics",
        &reference(),
        "--rpm",
        "500:2500:1000",
        "--phase",
        "65:140:75",
        "-o",
        out_dir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(runs.len(), 6);
    let files = std::fs::read_dir(&out_dir).unwrap().count();
    assert_eq!(files, 6 + 2, "one CSV per run, the text and the JSON");
    let mut last_seat = [0.0f64; 2];
    for r in &runs {
        let at = format!("phase {} at {} rpm", r["angle_deg"], r["rpm"]);
        assert_eq!(r["event_separation_deg"], 0.0, "{at}: {r}");
        let seat = r["seating_velocity_m_s"].as_f64().unwrap();
        assert!(seat > 0.0 && seat <= 1.0, "{at}: seats at {seat} m/s");
        assert!(r["bounce_height_mm"].as_f64().unwrap() <= 0.05, "{at}");
        let loss = r["lift_loss_mm"].as_f64().unwrap();
        assert!(loss > 0.0 && loss <= 0.3, "{at}: lift loss {loss}");
        assert!(r["error_estimate_mm"].as_f64().unwrap() <= 1e-3, "{at}");
        // The dynamic contact forces stay above the loads margin.
        for c in ["cam", "eccentric", "rocker"] {
            let f = r["min_contact_n"][c].as_f64().unwrap();
            assert!(f > -1e-9, "{at}: {c} force {f} N");
        }
        // Seating velocity grows with speed.
        let k = usize::from(r["angle_deg"].as_f64().unwrap() > 100.0);
        assert!(seat > last_seat[k], "{at}");
        last_seat[k] = seat;
    }
    let csv = std::fs::read_to_string(out_dir.join("dynamics_phase_65.0_rpm_2500.csv")).unwrap();
    assert!(csv.starts_with("cam_angle_deg,kinematic_lift_mm,lift_mm,velocity_m_s,pad_n"));
    assert_eq!(csv.lines().count(), 3601);
}

#[test]
fn check_gains_the_dynamics_rows_only_with_a_dynamics_section() {
    let (code, v) = check(&reference());
    assert_eq!(code, Some(0));
    assert!(rows(&v).is_empty(), "no [dynamics], no dynamics rows");
    let dir = tempfile::tempdir().unwrap();
    let spec = with_section(
        dir.path(),
        "[dynamics]\nspeed = [1500.0, 2500.0]\nspeed_step = 1000.0\n",
    );
    let (code, v) = check(spec.to_str().unwrap());
    let r = rows(&v);
    let names: Vec<&str> = r.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "dynamics.seating_velocity",
            "dynamics.bounce_height",
            "dynamics.lift_loss",
            "dynamics.separation"
        ]
    );
    assert!(r.iter().all(|r| r["pass"] == true), "{r:?}");
    assert_eq!(code, Some(0));
    // The worst seating is at the top speed.
    assert!(
        r[0]["where"].as_str().unwrap().contains("2500 cam rpm"),
        "{}",
        r[0]
    );
}

#[test]
fn weak_spring_bounces_at_2000_rpm_and_fails_check() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o");
    let runs = json_runs(&[
        "dynamics",
        &weak(),
        "--phase",
        "100",
        "-o",
        o.to_str().unwrap(),
        "--json",
    ]);
    let (slow, fast) = (&runs[0], &runs[1]);
    assert_eq!(
        (slow["rpm"].as_f64(), fast["rpm"].as_f64()),
        (Some(1500.0), Some(2000.0))
    );
    assert_eq!(slow["bounces"], 0);
    assert!(slow["separations"].as_array().unwrap().is_empty());
    assert!(fast["bounces"].as_u64().unwrap() >= 2, "{fast}");
    assert!(fast["bounce_height_mm"].as_f64().unwrap() > 0.1, "{fast}");
    assert!(
        fast["event_separation_deg"].as_f64().unwrap() > 5.0,
        "{fast}"
    );
    let (code, v) = check(&weak());
    assert_eq!(code, Some(1));
    let failed: Vec<&str> = rows(&v)
        .iter()
        .filter(|r| r["pass"] == false)
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    assert!(
        failed.contains(&"dynamics.bounce_height") && failed.contains(&"dynamics.separation"),
        "{failed:?}"
    );
}

#[test]
fn bad_dynamics_input_is_located() {
    let dir = tempfile::tempdir().unwrap();
    for (section, field) in [
        (
            "[dynamics]\nseat_stiffness = -5.0\n",
            "dynamics.seat_stiffness",
        ),
        (
            "[dynamics]\nspring_masses = 1000\n",
            "dynamics.spring_masses",
        ),
        ("[dynamics]\nstep = 0.7\n", "dynamics.step"),
        ("[dynamics]\ntolerance = 0.0\n", "dynamics.tolerance"),
        (
            "[dynamics]\ntrain_stiffness = 5000.0\nrocker_stiffness = 1.0\n",
            "dynamics.rocker_stiffness",
        ),
        (
            "[dynamics.limits]\nseating_velocity = nan\n",
            "dynamics.limits.seating_velocity",
        ),
    ] {
        let spec = with_section(dir.path(), section);
        let src = std::fs::read_to_string(&spec).unwrap();
        let key = field.rsplit('.').next().unwrap();
        let head = src.find("\n[dynamics").unwrap();
        let off = head + src[head..].find(&format!("\n{key}")).unwrap() + 1;
        let line = src[..off].matches('\n').count() + 1;
        for cmd in ["dynamics", "check"] {
            let out = hvvt(&[
                cmd,
                spec.to_str().unwrap(),
                "-o",
                dir.path().join("o").to_str().unwrap(),
            ]);
            let err = String::from_utf8_lossy(&out.stderr);
            if cmd == "check" && err.contains("unexpected argument") {
                let out = hvvt(&[cmd, spec.to_str().unwrap()]);
                let err = String::from_utf8_lossy(&out.stderr);
                assert_eq!(out.status.code(), Some(2), "{err}");
                assert!(
                    err.contains(&format!("variant.toml:{line}:")) && err.contains(field),
                    "{err}"
                );
                continue;
            }
            assert_eq!(out.status.code(), Some(2), "{cmd} {section}: {err}");
            assert!(
                err.contains(&format!("variant.toml:{line}:")) && err.contains(field),
                "{cmd} {section}: {err}"
            );
            assert!(!dir.path().join("o").exists(), "nothing written");
        }
    }
    let out = hvvt(&[
        "dynamics",
        &reference(),
        "--rpm",
        "0",
        "-o",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--rpm 0"));
}

/// The report shows the dynamics (dynamic over kinematic lift, lift loss and seating velocity
/// against speed) only for a spec with `[dynamics]`.
#[test]
fn the_report_draws_the_dynamics_only_with_a_dynamics_section() {
    let d = tempfile::tempdir().unwrap();
    let html = d.path().join("weak.html");
    let o = hvvt(&["report", &weak(), "-o", html.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(&html).unwrap();
    for needle in [
        "Dynamics at speed",
        "Dynamic and kinematic lift at phase",
        "Lift loss at maximum against cam speed",
        "Seating velocity against cam speed",
    ] {
        assert!(text.contains(needle), "{needle} missing");
    }
    let plain = d.path().join("plain.html");
    let o = hvvt(&["report", &reference(), "-o", plain.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!std::fs::read_to_string(&plain)
        .unwrap()
        .contains("Dynamics at speed"));
}
